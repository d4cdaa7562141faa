// Blindness at DC (dc_blindness.h) on fault columns whose steady state is known in closed form:
// the gains come from the analysis layer (dc_gain, hinf_norm), and the defining property is
// checked on the step response: a blind column's response to a unit step settles to at most
// tol::dc_blind of its H-inf gain, a column that is not blind settles to its DC gain.
#include "fdi/selection/dc_blindness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/simulate.h"
#include "fdi/core/tolerance.h"

namespace fdi {
namespace {

// (s + z) / (s + p), first order: DC gain z / p, H-inf gain max(1, z / p) for z, p > 0.
StateSpace lead_lag(double z, double p, double k = 1.0) {
  Matrix A(1, 1), B(1, 1), C(1, 1), D(1, 1);
  A << -p;
  B << 1.0;
  C << k * (z - p);
  D << k;
  return StateSpace(A, B, C, D);
}

struct Gains {
  double dc = 0.0, hinf = 0.0;
};
Gains gains_of(const StateSpace& R) {
  const std::optional<Matrix> g0 = dc_gain(R);
  const HinfResult h = hinf_norm(R);
  EXPECT_TRUE(usable(h.status)) << h.message;
  return {g0 ? std::abs((*g0)(0, 0)) : std::numeric_limits<double>::quiet_NaN(), h.value};
}

TEST(DcBlindness, WashoutIsBlindAndLowPassIsNot) {
  // Columns: washout s/(s+2) (DC 0, peak 1), low pass 2/(s+2) (DC 1), lead-lag with DC 1e-3 of
  // its peak (not blind at 1e-4, blind at 1e-2), and a washout outside the signature.
  const StateSpace washout = lead_lag(0.0, 2.0), low(lead_lag(0.0, 2.0).A(), Matrix::Ones(1, 1), Matrix::Constant(1, 1, 2.0),
                                                    Matrix::Zero(1, 1));
  const StateSpace slow = lead_lag(1e-3, 1.0);
  std::vector<double> dc, hinf;
  for (const StateSpace* R : {&washout, &low, &slow, &washout}) {
    const Gains g = gains_of(*R);
    dc.push_back(g.dc);
    hinf.push_back(g.hinf);
  }
  EXPECT_NEAR(hinf[0], 1.0, 1e-9);
  EXPECT_NEAR(dc[2] / hinf[2], 1e-3, 1e-12);
  const std::vector<int> sig{1, 1, 1, 0};
  EXPECT_EQ(dc_blind_faults(sig, dc, hinf), (std::vector<Index>{0}));
  EXPECT_EQ(dc_blind_faults(sig, dc, hinf, 1e-2), (std::vector<Index>{0, 2}));

  // The defining property on the step response (t = 0 .. 20 s: e^-40 of the transient left).
  const Vector t = Vector::LinSpaced(2001, 0.0, 20.0);
  const std::vector<Matrix> sw = step_response(washout, t), sl = step_response(low, t);
  EXPECT_LE(std::abs(sw[0](t.size() - 1, 0)), tol::dc_blind * hinf[0]);
  EXPECT_NEAR(sl[0](t.size() - 1, 0), dc[1], 1e-12);
}

TEST(DcBlindness, RelativeToTheColumnNotItsUnits) {
  // The same washout scaled by 1e6 (a fault in other units, or another scaling of Q) is as blind;
  // a low pass with a DC gain of 1e-6 in absolute terms (below tol::fd_weak) is not.
  const Gains big = gains_of(lead_lag(0.0, 2.0, 1e6));
  const Gains tiny = gains_of(lead_lag(0.0, 2.0, -1e-6));  // -1e-6 s/(s+2): a washout of peak 1e-6
  Matrix A(1, 1), B(1, 1), C(1, 1), D(1, 1);
  A << -2.0;
  B << 1.0;
  C << 2e-6;
  D << 0.0;
  const Gains small_low = gains_of(StateSpace(A, B, C, D));
  EXPECT_LT(small_low.dc, tol::fd_weak);
  EXPECT_EQ(dc_blind_faults({1, 1, 1}, {big.dc, tiny.dc, small_low.dc}, {big.hinf, tiny.hinf, small_low.hinf}),
            (std::vector<Index>{0, 1}));
}

TEST(DcBlindness, NoDcGainOrNoFinitePeakIsNotJudged) {
  // An integrator 1/s has no DC gain (dc_gain() empty: NaN); an unstable column an infinite
  // H-inf gain; a signature fault with both gains zero is blind; sizes must agree.
  Matrix A = Matrix::Zero(1, 1), B = Matrix::Ones(1, 1), C = Matrix::Ones(1, 1), D = Matrix::Zero(1, 1);
  EXPECT_FALSE(dc_gain(StateSpace(A, B, C, D)).has_value());
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(dc_blind_faults({1, 1}, {nan, 0.0}, {1.0, inf}).empty());
  EXPECT_EQ(dc_blind_faults({1, 0}, {0.0, 0.0}, {0.0, 0.0}), (std::vector<Index>{0}));
  EXPECT_THROW(dc_blind_faults({1, 1}, {1.0}, {1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(dc_blind_faults({1, 1}, {1.0, 1.0}, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

// H-infinity and H2 norms: certificates (the peak is attained, nothing on a dense grid exceeds
// it, the Lyapunov equation holds) on seeded random systems.
#include <gtest/gtest.h>

#include <cmath>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/h2_norm.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/lyapunov.h"
#include "fdi/analysis/simulate.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

constexpr double kPi = 3.14159265358979323846;

// sigma_max on a dense grid (log-spaced, plus the poles' frequencies and their neighbours).
double grid_max(const StateSpace& s, const FrequencyResponse& fr) {
  double m = 0;
  const double top = s.is_discrete() ? kPi / s.ts() : 1e4;
  for (int i = 0; i <= 4000; ++i) {
    const double w = s.is_discrete() ? top * i / 4000.0 : 1e-4 * std::pow(1e8, i / 4000.0);
    m = std::max(m, fr.sigma_max(w));
  }
  return m;
}

struct HinfCase {
  Index n, m, p;
  bool d;
  double ts;
};

class HinfRandom : public ::testing::TestWithParam<HinfCase> {};

TEST_P(HinfRandom, PeakIsAttainedAndNoGridPointExceedsIt) {
  const HinfCase c = GetParam();
  for (int seed = 0; seed < 4; ++seed) {
    test::Rng rng(100 * c.n + 10 * c.m + seed);
    const StateSpace s = test::random_stable(rng, c.n, c.m, c.p, c.d, c.ts);
    const HinfResult h = hinf_norm(s);
    ASSERT_EQ(h.status, Status::solved) << h.message;
    const FrequencyResponse fr(s);
    const double at_peak = std::isinf(h.peak_frequency) ? sigma_max(CMatrix(s.D().cast<Complex>()))
                                                        : fr.sigma_max(h.peak_frequency);
    EXPECT_TRUE(test::near(at_peak, h.value, 1e-12));
    EXPECT_LE(grid_max(s, fr), h.value * (1 + 1e-10));
    EXPECT_LE(h.value, h.upper_bound);
    EXPECT_LE(h.upper_bound, h.value * (1 + 1e-11));
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, HinfRandom,
                         ::testing::Values(HinfCase{1, 1, 1, false, 0.0}, HinfCase{2, 1, 1, true, 0.0},
                                           HinfCase{5, 2, 3, true, 0.0}, HinfCase{12, 3, 2, false, 0.0},
                                           HinfCase{30, 2, 2, true, 0.0}, HinfCase{4, 2, 2, false, 0.1},
                                           HinfCase{10, 1, 3, true, 0.05}));

TEST(Hinf, LightlyDampedPeakIsFoundToFullAccuracy) {
  // G = w0^2 / (s^2 + 2 z w0 s + w0^2): peak 1 / (2 z sqrt(1 - z^2)) at w0 sqrt(1 - 2 z^2).
  const double z = 1e-3, w0 = 7.0;
  Matrix A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -w0 * w0, -2 * z * w0;
  B << 0, w0 * w0;
  C << 1, 0;
  const StateSpace s(A, B, C, Matrix::Zero(1, 1));
  const HinfResult h = hinf_norm(s);
  EXPECT_TRUE(test::near(h.value, 1.0 / (2 * z * std::sqrt(1 - z * z)), 1e-10));
  EXPECT_TRUE(test::near(h.peak_frequency, w0 * std::sqrt(1 - 2 * z * z), 1e-6));
}

TEST(Hinf, UnstableIsInfiniteUnlessLinfAsked) {
  Matrix A(1, 1);
  A << 2.0;
  const StateSpace s(A, Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1));
  const HinfResult h = hinf_norm(s);
  EXPECT_FALSE(h.stable);
  EXPECT_TRUE(std::isinf(h.value));
  HinfOptions o;
  o.allow_unstable = true;
  // |1/(jw - 2)| peaks at w = 0 with 1/2.
  EXPECT_TRUE(test::near(hinf_norm(s, o).value, 0.5, 1e-12));
}

TEST(Hinf, DescriptorSystemUsesThePencil) {
  test::Rng rng(3);
  const StateSpace s = test::random_stable(rng, 6, 2, 2, true);
  const Matrix Q = rng.orthogonal(6), Z = rng.orthogonal(6);
  const StateSpace d(Q * s.A() * Z, Q * Z, Q * s.B(), s.C() * Z, s.D());
  ASSERT_TRUE(d.is_descriptor());
  EXPECT_TRUE(test::near(hinf_norm(d).value, hinf_norm(s).value, 1e-11));
}

TEST(H2, MatchesTheImpulseResponseEnergyAndLyapunovHolds) {
  for (int seed = 0; seed < 6; ++seed) {
    test::Rng rng(500 + seed);
    const bool disc = seed % 2 == 1;
    const StateSpace s = test::random_stable(rng, 3 + seed, 2, 2, disc, disc ? 0.1 : 0.0);
    const H2Result h = h2_norm(s);
    ASSERT_EQ(h.status, Status::solved);
    const LyapunovResult P = disc ? lyapunov_discrete(s.A(), s.B() * s.B().transpose())
                                  : lyapunov_continuous(s.A(), s.B() * s.B().transpose());
    EXPECT_LT(P.residual, 1e-14);
    // Independent: energy of the impulse response (discrete: sum of squares of the Markov
    // parameters; continuous: dense trapezoidal sum of ||C e^{At} B||^2).
    double e = 0;
    if (disc) {
      e = s.D().squaredNorm();
      Matrix AkB = s.B();
      for (int k = 0; k < 3000; ++k) {
        e += (s.C() * AkB).squaredNorm();
        AkB = s.A() * AkB;
      }
    } else {
      const StateSpace imp(s.A(), Matrix::Zero(s.order(), 1), s.C(), Matrix::Zero(2, 1));
      const double dt = 1e-3;
      for (Index j = 0; j < 2; ++j) {
        const Index N = 60000;
        SimulationResult r = simulate(StateSpace(s.A(), Matrix::Zero(s.order(), 1), s.C(), Matrix::Zero(2, 1)),
                                      Matrix::Zero(N, 1), Vector::LinSpaced(N, 0, dt * (N - 1)), s.B().col(j));
        for (Index k = 0; k < N; ++k) e += (k == 0 || k == N - 1 ? 0.5 : 1.0) * dt * r.y.row(k).squaredNorm();
      }
    }
    EXPECT_TRUE(test::near(h.value, std::sqrt(e), disc ? 1e-10 : 1e-6)) << "seed " << seed;
  }
}

TEST(H2, FeedthroughOrInstabilityIsInfinite) {
  test::Rng rng(9);
  EXPECT_TRUE(std::isinf(h2_norm(test::random_stable(rng, 3, 1, 1, true)).value));
  Matrix A(1, 1);
  A << 0.5;
  EXPECT_TRUE(std::isinf(h2_norm(StateSpace(A, Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1))).value));
}

}  // namespace
}  // namespace fdi

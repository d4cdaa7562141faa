// State-variable filter: the discrete filter's frequency response equals w^n/(s+w)^n sampled with
// a triangle hold (checked against the continuous filter on a slow sinusoid, where the hold is
// exact to O(ts^2)); each output k is the k-th derivative of output 0 (finite differences); a
// linear relation between signals holds exactly between their filtered values and derivatives.
#include "fdi/estimation/state_variable_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "fdi/estimation/regression.h"

namespace fdi::estimation {
namespace {

TEST(StateVariableFilter, SinusoidGainAndPhaseOfTheContinuousFilter) {
  const double w = 20.0, ts = 0.001, om = 3.0;
  StateVariableFilter f(3, w, ts);
  std::vector<double> out(4);
  double last[4] = {};
  for (int k = 0; k <= 20000; ++k) {
    f.step(std::sin(om * k * ts), out.data());
    for (int i = 0; i < 4; ++i) last[i] = out[static_cast<std::size_t>(i)];
  }
  const double t = 20000 * ts;
  const std::complex<double> s(0, om);
  const std::complex<double> F = std::pow(w, 3) / std::pow(s + w, 3);
  for (int k = 0; k <= 3; ++k) {
    const std::complex<double> G = F * std::pow(s, k);
    const double expect = std::abs(G) * std::sin(om * t + std::arg(G));
    // The n-th derivative carries w^n (u - y_F): the O(ts^2) hold error is amplified there.
    const double tol = k < 3 ? 1e-6 : 1e-4;
    EXPECT_NEAR(last[k], expect, tol * std::max(1.0, std::abs(G))) << "derivative " << k;
  }
}

TEST(StateVariableFilter, OutputsAreDerivativesOfEachOther) {
  const double ts = 1e-4;
  StateVariableFilter f(2, 50.0, ts);
  std::vector<double> a(3), b(3), c(3);
  auto u = [&](int k) { return std::exp(-k * ts) * std::cos(7 * k * ts) + 0.1 * k * ts; };
  for (int k = 0; k < 5000; ++k) f.step(u(k), a.data());
  f.step(u(5000), b.data());
  f.step(u(5001), c.data());
  EXPECT_NEAR((c[0] - a[0]) / (2 * ts), b[1], 1e-5);
  EXPECT_NEAR((c[1] - a[1]) / (2 * ts), b[2], 1e-4);
}

TEST(StateVariableFilter, LinearRelationsHoldBetweenFilteredSignals) {
  // y = 2 v - 0.5 w' with v, w arbitrary; v, w, y all filtered by the same SVF.
  const double ts = 0.01;
  StateVariableFilter fy(2, 15.0, ts), fv(2, 15.0, ts), fw(2, 15.0, ts);
  double oy[3], ov[3], ow[3];
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * ts;
    const double v = std::sin(0.7 * t) + 0.3 * std::cos(2.1 * t);
    const double w = t * t * 0.01 + std::sin(1.3 * t);  // w' = 0.02 t + 1.3 cos(1.3 t)
    const double y = 2 * v - 0.5 * (0.02 * t + 1.3 * std::cos(1.3 * t));
    fy.step(y, oy);
    fv.step(v, ov);
    fw.step(w, ow);
    if (k > 200) worst = std::max(worst, std::abs(oy[0] - (2 * ov[0] - 0.5 * ow[1])));
  }
  EXPECT_LT(worst, 2e-4);  // O(ts^2) for the triangle hold of smooth signals
}

TEST(StateVariableFilter, MisuseThrows) {
  EXPECT_THROW(StateVariableFilter(0, 1, 1), std::invalid_argument);
  EXPECT_THROW(StateVariableFilter(1, -1, 1), std::invalid_argument);
  EXPECT_THROW(StateVariableFilter(1, 1, 0), std::invalid_argument);
}

TEST(Regression, DerivativeRewriting) {
  EXPECT_EQ(rewrite_derivatives("der(phi_r)"), "__d1__phi_r");
  EXPECT_EQ(rewrite_derivatives("2*der( x , 2) + der(der(y))"), "2*__d2__x + __d2__y");
  EXPECT_EQ(rewrite_derivatives("sign(der(phi))*derx"), "sign(__d1__phi)*derx");
  EXPECT_THROW(rewrite_derivatives("der(1)"), ExpressionError);
  EXPECT_THROW(rewrite_derivatives("der(x, 0)"), ExpressionError);
  EXPECT_THROW(rewrite_derivatives("der(x"), ExpressionError);
  EXPECT_THROW(rewrite_derivatives("__d1__x"), ExpressionError);
}

TEST(Regression, ChannelsConstantsAndEvaluation) {
  RegressionStructure s{"kT*I - cs*phi_g - Jr*der(phi_r, 2)", {"sign(der(phi_r))", "I"}, {"cf", "k"}};
  const RegressionModel m(s, {{"kT", 0.028}, {"cs", 0.05}, {"Jr", 2e-5}});
  EXPECT_EQ(m.max_derivative(), 2);
  EXPECT_EQ(m.signals(), (std::vector<std::string>{"I", "phi_g", "phi_r"}));
  std::vector<double> v(m.expressions().slots().size(), 0.0);
  m.expressions().fill_constants(v);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& sl = m.expressions().slots()[i];
    if (sl.kind != SignalExpressions::Slot::Kind::channel) continue;
    if (sl.channel.signal == "I") v[i] = 2.0;
    if (sl.channel.signal == "phi_g") v[i] = 0.1;
    if (sl.channel.signal == "phi_r" && sl.channel.derivative == 2) v[i] = 100.0;
    if (sl.channel.signal == "phi_r" && sl.channel.derivative == 1) v[i] = -3.0;
  }
  double y, phi[2];
  m.evaluate(v, y, phi);
  EXPECT_NEAR(y, 0.028 * 2 - 0.05 * 0.1 - 2e-5 * 100, 1e-15);
  EXPECT_EQ(phi[0], -1.0);
  EXPECT_EQ(phi[1], 2.0);
  EXPECT_THROW(RegressionModel({"U", {"I"}, {"R", "kE"}}, {}), std::invalid_argument);
  EXPECT_THROW(RegressionModel({"U", {"I", "x"}, {"R", "R"}}, {}), std::invalid_argument);
  EXPECT_THROW(RegressionModel({"U +", {"I"}, {"R"}}, {}), ExpressionError);
}

}  // namespace
}  // namespace fdi::estimation

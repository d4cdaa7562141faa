// Reconstruction error (reconstruction_error.h) of a first-order-lag estimate of a step, whose
// error, RMS, maximum and 90 % delay are known in closed form: f_hat = s (1 - e^{-(t - t0)/tau})
// inside the step [t0, t1], equal to the truth elsewhere.
#include "fdi/evaluation/reconstruction_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fdi {
namespace {

TEST(ReconstructionError, FirstOrderLagOfAStepInClosedForm) {
  const double ts = 0.01, tau = 0.3, s = -2.0;
  const Index k0 = 100, k1 = 300, n = 500;  // step on [1, 3) s of 5 s
  ScenarioFault f;
  f.name = "f1";
  f.size = s;
  f.start = k0 * ts;
  f.end = (k1 - 1) * ts;
  ScenarioFault other = f;  // another fault: not counted
  other.name = "f2";
  Vector t(n), e(n);
  for (Index k = 0; k < n; ++k) {
    t(k) = static_cast<double>(k) * ts;
    e(k) = (k >= k0 && k < k1) ? s * (1.0 - std::exp(-static_cast<double>(k - k0) * ts / tau)) : 0.0;
  }
  e(n - 1) = std::nan("");  // a missing sample is left out
  const ReconstructionError r = reconstruction_error(t, e, {other, f}, "f1");
  EXPECT_EQ(r.samples, static_cast<std::size_t>(n - 1));
  // e_k = -s q^(k/2) on the step's N samples, q = e^{-2 ts / tau}: sum e^2 = s^2 (1 - q^N) / (1 - q).
  const double q = std::exp(-2.0 * ts / tau);
  const double sum = s * s * (1.0 - std::pow(q, static_cast<double>(k1 - k0))) / (1.0 - q);
  EXPECT_NEAR(r.rms, std::sqrt(sum / static_cast<double>(n - 1)), 1e-12);
  EXPECT_NEAR(r.max_abs, std::abs(s), 1e-12);  // at the onset sample
  ASSERT_EQ(r.delay90.size(), 1u);
  // The first sample with 1 - e^{-k ts / tau} >= 0.9: k = ceil(tau ln 10 / ts).
  EXPECT_NEAR(r.delay90[0], std::ceil(tau * std::log(10.0) / ts) * ts, 1e-12);
  // Too slow to reach 90 % within the step: NaN.
  Vector slow = e;
  for (Index k = k0; k < k1; ++k) slow(k) = 0.5 * e(k);
  EXPECT_TRUE(std::isnan(reconstruction_error(t, slow, {f}, "f1").delay90[0]));
  // Exact reconstruction: no error.
  Vector exact(n);
  for (Index k = 0; k < n; ++k) exact(k) = f.at(t(k));
  const ReconstructionError z = reconstruction_error(t, exact, {f}, "f1");
  EXPECT_EQ(z.rms, 0.0);
  EXPECT_EQ(z.delay90[0], 0.0);
  EXPECT_THROW(reconstruction_error(t, Vector(3), {f}, "f1"), std::invalid_argument);
}

// The filtered estimate of a step through filter:0,g,g is the sampled first-order lag
// s (1 - e^{-g j ts}) one sample late (J[k] = xi[k] reads the samples before k), so its delay to 90 %
// is the first j with e^{-g j ts} <= 0.1; with alpha > 0 it is normalised to unit DC gain; a missing
// sample keeps the filter's memory.
TEST(ReconstructionError, FilteredEstimateIsTheEvaluationFilterOnTheSignedEstimateWithUnitDcGain) {
  const double ts = 0.01, g = 0.7, s = 0.03;
  const Index k0 = 100, n = 1000;
  ScenarioFault f;
  f.name = "f1";
  f.size = s;
  f.start = k0 * ts;
  f.end = (n - 1) * ts;
  Vector t(n), v(n);
  for (Index k = 0; k < n; ++k) {
    t(k) = static_cast<double>(k) * ts;
    v(k) = k >= k0 ? s : 0.0;
  }
  const Vector y = filtered_estimate(v, 0.0, g, g, ts);
  for (Index k = 0; k < n; ++k) {
    const double j = static_cast<double>(std::max<Index>(k - k0, 0));
    EXPECT_NEAR(y(k), s * -std::expm1(-g * j * ts), 1e-14) << k;
  }
  const ReconstructionError r = reconstruction_error(t, y, {f}, "f1");
  ASSERT_EQ(r.delay90.size(), 1u);
  EXPECT_NEAR(r.delay90[0], std::ceil(std::log(10.0) / (g * ts)) * ts, 1e-12);  // 329 samples
  // The raw step reaches 90 % at once: the filter is what the delay measures.
  EXPECT_EQ(reconstruction_error(t, v, {f}, "f1").delay90[0], 0.0);
  // alpha > 0: unit DC gain, (alpha v + beta v / gamma) / (alpha + beta / gamma) -> v.
  const Vector c = filtered_estimate(Vector::Constant(n, 2.5), 1.0, 2.0, 4.0, ts);
  EXPECT_NEAR(c(n - 1), 2.5, 1e-12);
  EXPECT_NEAR(c(0), 2.5 / 1.5, 1e-15);
  // A NaN sample gives NaN and leaves the memory: the rest equals the filter of the series without it.
  Vector gap = v, cut(n - 1);
  gap(500) = std::nan("");
  for (Index k = 0, i = 0; k < n; ++k)
    if (k != 500) cut(i++) = v(k);
  const Vector yg = filtered_estimate(gap, 0.0, g, g, ts), yc = filtered_estimate(cut, 0.0, g, g, ts);
  EXPECT_TRUE(std::isnan(yg(500)));
  for (Index k = 501; k < n; ++k) EXPECT_EQ(yg(k), yc(k - 1));
  EXPECT_THROW(filtered_estimate(v, 0.0, 1.0, 0.0, ts), std::invalid_argument);  // gamma = 0: no DC gain
  EXPECT_THROW(filtered_estimate(v, 0.0, 0.0, 1.0, ts), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

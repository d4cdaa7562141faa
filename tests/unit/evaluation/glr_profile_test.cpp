// The GLR of a fault signature (issue 19; fdi/evaluation/glr_profile.h, runtime kind "glr" with a
// "profile"): the profile is the plant's fault response through the generator (checked against the
// ZOH recursion it must satisfy); on seeded unit white noise with a step of known size the size
// and onset estimates lie within their standard errors; the engine's replay equals the runtime's
// evaluator on the written file bit for bit; the false-alarm rate at the Bonferroni threshold is at
// most P over 2 x 10^5 samples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fdi/core/tolerance.h"
#include "fdi/evaluation/change_detection.h"
#include "fdi/evaluation/glr_profile.h"
#include "fdi/evaluation/replay.h"
#include "fdi/export/design_file.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/load_design.h"

namespace fdi {
namespace {

constexpr double kGlrTs = 0.1;
constexpr double kGlrFeedthrough = 0.5;  // y = x + 0.5 f + e

// The plant x' = -x + u + f, y = x + 0.5 f (continuous), and the residual r = y: unit white noise
// on y makes r N(0, 1) and white, the whitened residual the GLR assumes.
StateSpace glr_test_plant() {
  Matrix A(1, 1), B(1, 2), C(1, 1), D(1, 2);
  A << -1.0;
  B << 1.0, 1.0;
  C << 1.0;
  D << 0.0, kGlrFeedthrough;
  StateSpace p(A, B, C, D);
  p.set_inputs({{"u", "u", ""}, {"f1", "f", ""}});
  p.set_outputs({{"y1", "y", ""}});
  return p;
}
StateSpace glr_test_generator() {
  Matrix D(1, 2);
  D << 1.0, 0.0;  // r = y1 (u read, weight 0)
  StateSpace q = StateSpace::gain(D, kGlrTs);
  q.set_inputs({{"y1", "y", ""}, {"u", "u", ""}});
  q.set_outputs({{"r", "r", ""}});
  return q;
}

DesignSpec glr_test_design(const Matrix& profile, const std::string& shape, double threshold) {
  DesignSpec d;
  d.model.name = "glr test plant";
  d.model.domain = Domain::continuous;
  d.outputs = {{"y1", "y", ""}};
  d.controls = {{"u", "u", ""}};
  d.faults = {"f1"};
  ResidualGeneratorSpec g;
  g.name = "r";
  g.signature = {1};
  g.system = glr_test_generator();
  g.evaluation = ResidualEvaluation::glr_signature(profile, "f1", shape);
  g.threshold = threshold;
  d.generators.push_back(g);
  d.sample_time = kGlrTs;
  return d;
}

// The step profile over W samples (into g) and the compiled design with the threshold for P.
std::shared_ptr<const runtime::CompiledDesign> glr_step_design(std::size_t W, double P, Matrix& g) {
  g = glr_fault_profile(glr_test_generator(), glr_test_plant(), "f1", FaultShape::step, W, kGlrTs);
  return compile_design(glr_test_design(g, "step", glr_threshold(P, W, 1)));
}
Vector glr_test_time(Index K) {
  Vector time(K);
  for (Index k = 0; k < K; ++k) time(k) = kGlrTs * static_cast<double>(k);
  return time;
}

// The profile satisfies the ZOH recursion of the plant: x_{k+1} = a x_k + (1 - a) f_k, a = e^-ts,
// g_k = x_k + 0.5 f_k, with f_k = 1 (step) or k ts (ramp) from x_0 = 0.
TEST(GlrProfile, IsThePlantsZohFaultResponseThroughTheGenerator) {
  const std::size_t W = 60;
  const double a = std::exp(-kGlrTs);
  for (FaultShape shape : {FaultShape::step, FaultShape::ramp}) {
    const Matrix g = glr_fault_profile(glr_test_generator(), glr_test_plant(), "f1", shape, W, kGlrTs);
    ASSERT_EQ(g.rows(), static_cast<Index>(W));
    ASSERT_EQ(g.cols(), 1);
    double x = 0, worst = 0;
    for (std::size_t k = 0; k < W; ++k) {
      const double f = shape == FaultShape::ramp ? static_cast<double>(k) * kGlrTs : 1.0;
      worst = std::max(worst, std::fabs(g(static_cast<Index>(k), 0) - (x + kGlrFeedthrough * f)));
      x = a * x + (1 - a) * f;
    }
    EXPECT_LT(worst, 1e-13) << to_string(shape);
    EXPECT_FALSE(fault_profile_is_zero(g, glr_fault_profile_scale(glr_test_generator(), glr_test_plant(), "f1", shape, W, kGlrTs)));
  }
  // A generator that does not read y1 sees nothing of the fault (scale 0).
  Matrix D(1, 2);
  D << 0.0, 1.0;
  StateSpace blind = StateSpace::gain(D, kGlrTs);
  blind.set_inputs({{"y1", "y", ""}, {"u", "u", ""}});
  const double blind_scale = glr_fault_profile_scale(blind, glr_test_plant(), "f1", FaultShape::step, W, kGlrTs);
  EXPECT_EQ(blind_scale, 0.0);
  EXPECT_TRUE(fault_profile_is_zero(glr_fault_profile(blind, glr_test_plant(), "f1", FaultShape::step, W, kGlrTs), blind_scale));
  EXPECT_THROW(glr_fault_profile(glr_test_generator(), glr_test_plant(), "f9", FaultShape::step, W, kGlrTs),
               std::invalid_argument);
  EXPECT_THROW(glr_fault_profile(glr_test_generator(), glr_test_plant(), "f1", FaultShape::step, 0, kGlrTs),
               std::invalid_argument);
}

// 400 seeded runs of y1 = nu g_{k-k0} + e (e ~ N(0, 1), nu = 0.8, onset k0 = 200, W = 40, the
// threshold for P = 1e-3); at sample k0 + W - 1, when the true onset is the window's oldest, the
// size estimate of a run in alarm has the standard error se = 1 / sqrt(sum_{k<W} g_k^2) at the true
// onset (0.124 here). The estimate lies within its standard error: the mean error is below se (it
// is positive, 0.054 measured = 0.43 se: the onset is the maximizer of c^2 / D, which favours the
// onsets whose noise adds to the fit), the sample deviation within [0.8, 1.5] se (0.140 measured,
// the estimated onset widens it), at least 55 % of the runs within 1 se (246 of 397 measured); the
// onset errs by a few samples (mean |error| 2.37 measured, under W / 8).
TEST(GlrProfile, SizeAndOnsetOfASimulatedStepWithinTheirStandardErrors) {
  const std::size_t W = 40;
  const Index K = 260, k0 = 200;
  const double nu = 0.8, P = 1e-3;
  Matrix g;
  const auto cd = glr_step_design(W, P, g);
  const double se = 1.0 / g.norm();
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> z;
  Matrix samples = Matrix::Zero(K, static_cast<Index>(cd->desc().n_signals));  // y1 (u unread: dropped)
  const Vector time = glr_test_time(K);
  ReplayScratch scratch;
  double err = 0, err2 = 0, onset_abs = 0;
  std::size_t n = 0, within = 0, runs = 400;
  for (std::size_t run = 0; run < runs; ++run) {
    for (Index k = 0; k < K; ++k) samples(k, 0) = z(rng) + (k >= k0 ? nu * g(k - k0, 0) : 0.0);
    const ReplayResult r = replay_samples(*cd, time, samples, true, scratch);
    const Index at = k0 + static_cast<Index>(W) - 1;
    if (!(r.trace.value(at, 0) > r.thresholds[0])) continue;  // not in alarm there: no estimate of that sample
    const double e = r.trace.fault_size(at, 0) - nu;
    err += e;
    err2 += e * e;
    within += std::fabs(e) <= se;
    onset_abs += std::fabs(r.trace.change_time(at, 0) - time(k0)) / kGlrTs;
    ++n;
  }
  ASSERT_GT(n, runs * 9 / 10);  // the step of 9 se is detected in almost every run
  const double N = static_cast<double>(n), mean = err / N, sd = std::sqrt((err2 - N * mean * mean) / (N - 1));
  std::printf("GLR step: size error mean %.4g, sd %.4g against se %.4g, %zu within 1 se; onset mean |error| %.3g "
              "samples; %zu of %zu runs in alarm\n", mean, sd, se, within, onset_abs / N, n, runs);
  EXPECT_LT(std::fabs(mean), se);
  EXPECT_GE(static_cast<double>(within), 0.55 * N);
  EXPECT_GT(sd, 0.8 * se);
  EXPECT_LT(sd, 1.5 * se);
  EXPECT_LT(onset_abs / N, static_cast<double>(W) / 8);
}

// The engine's replay and the runtime's evaluator on the written file (its own loader): J, bits,
// onsets and sizes bit for bit, a ramp profile with alarms.
TEST(GlrProfile, EngineAndRuntimeLoadedDesignAgreeBitForBit) {
  const std::size_t W = 30;
  const Matrix g = glr_fault_profile(glr_test_generator(), glr_test_plant(), "f1", FaultShape::ramp, W, kGlrTs);
  const DesignSpec spec = glr_test_design(g, "ramp", glr_threshold(1e-2, W, 1));
  const std::string path = FDI_BINARY_DIR "/tests/unit/evaluation/glr_ramp_copy.json";
  write_design(spec, path);
  const DesignSpec back = read_design(path);
  ASSERT_EQ(back.generators[0].evaluation, spec.generators[0].evaluation);
  const auto engine = compile_design(back);
  const runtime::CompiledDesign loaded(runtime::load_design(path));
  runtime::HostedEvaluator ev(loaded.desc());
  const Index K = 3000;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z;
  Matrix samples(K, static_cast<Index>(loaded.desc().n_signals));
  Vector time(K);
  for (Index k = 0; k < K; ++k) {
    time(k) = kGlrTs * static_cast<double>(k);
    samples(k, 0) = z(rng) + (k >= 1000 && k < 1100 ? 0.05 * static_cast<double>(k - 1000) : 0.0);
    if (samples.cols() > 1) samples(k, 1) = std::sin(time(k));
  }
  ReplayScratch scratch;
  const ReplayResult r = replay_samples(*engine, time, samples, true, scratch);
  ASSERT_EQ(r.signature_rows, std::vector<std::uint8_t>{1});
  long fired = 0;
  std::vector<double> s(static_cast<std::size_t>(samples.cols()));
  for (Index k = 0; k < K; ++k) {
    for (Index i = 0; i < samples.cols(); ++i) s[static_cast<std::size_t>(i)] = samples(k, i);
    const auto& out = ev->step(time(k), s.data());
    const double v = r.trace.value(k, 0), c = r.trace.change_time(k, 0), m = r.trace.fault_size(k, 0);
    ASSERT_EQ(std::memcmp(&v, &out.value[0], sizeof v), 0) << k;
    ASSERT_EQ(std::memcmp(&c, &ev->change_time()[0], sizeof c), 0) << k;
    ASSERT_EQ(std::memcmp(&m, &ev->fault_size()[0], sizeof m), 0) << k;
    ASSERT_EQ(r.trace.bit(k, 0), out.bit[0]);
    fired += out.raw_bit[0];
  }
  EXPECT_GT(fired, 20);
  // The trace log has the row's onset column (change_r) as a CUSUM row's.
  EXPECT_GE(r.trace_log().column("change_r"), 0);
}

// Without a fault, at the threshold chi2_quantile_sf(P / W, 1): the alarm samples over 2 x 10^5
// samples are at most P (Bonferroni's bound; the measured fraction is far below it, the onsets'
// statistics being positively correlated).
TEST(GlrProfile, FalseAlarmRateAtMostTheBonferroniBound) {
  const std::size_t W = 40;
  const Index K = 200000;
  const double P = 1e-3;
  Matrix g;
  const auto cd = glr_step_design(W, P, g);
  std::mt19937_64 rng(424242);
  std::normal_distribution<double> z;
  Matrix samples = Matrix::Zero(K, static_cast<Index>(cd->desc().n_signals));  // y1 (u unread: dropped)
  const Vector time = glr_test_time(K);
  for (Index k = 0; k < K; ++k) samples(k, 0) = z(rng);
  ReplayScratch scratch;
  const ReplayResult r = replay_samples(*cd, time, samples, true, scratch);
  long alarms = 0;
  for (Index k = 0; k < K; ++k) alarms += r.trace.value(k, 0) > r.thresholds[0];
  const double rate = static_cast<double>(alarms) / static_cast<double>(K);
  std::printf("GLR step, W %zu, threshold %.6g: %ld alarm samples of %ld (%.3g per sample), theory at most %g\n", W,
              r.thresholds[0], alarms, static_cast<long>(K), rate, P);
  EXPECT_LE(rate, P);
  EXPECT_GT(alarms, 0);  // the threshold is not out of reach
}

// The zero-profile test is relative: the same fault in units 1e6 times larger (its column of B
// and D times 1e-6) has a profile below tol::fd_weak in absolute terms (an absolute test called
// it unseen), yet the ratio to the scale is unchanged and the generator sees it.
TEST(GlrProfile, ZeroTestIsIndependentOfTheFaultsUnits) {
  const std::size_t W = 40;
  StateSpace micro = glr_test_plant();
  Matrix B = micro.B(), D = micro.D();
  B(0, 1) *= 1e-6;
  D(0, 1) *= 1e-6;
  StateSpace p(micro.A(), B, micro.C(), D);
  p.set_inputs(micro.inputs());
  p.set_outputs(micro.outputs());
  for (FaultShape shape : {FaultShape::step, FaultShape::ramp}) {
    const Matrix g = glr_fault_profile(glr_test_generator(), p, "f1", shape, W, kGlrTs);
    const double scale = glr_fault_profile_scale(glr_test_generator(), p, "f1", shape, W, kGlrTs);
    const Matrix g1 = glr_fault_profile(glr_test_generator(), glr_test_plant(), "f1", shape, W, kGlrTs);
    const double scale1 = glr_fault_profile_scale(glr_test_generator(), glr_test_plant(), "f1", shape, W, kGlrTs);
    EXPECT_LE(g.cwiseAbs().maxCoeff(), tol::fd_weak) << to_string(shape);  // the case an absolute test got wrong
    EXPECT_FALSE(fault_profile_is_zero(g, scale)) << to_string(shape);
    EXPECT_NEAR(g.cwiseAbs().maxCoeff() / scale, g1.cwiseAbs().maxCoeff() / scale1, 1e-12) << to_string(shape);
  }
}

// A generator decoupled from the fault by cancellation: two sensors read the same x + 0.5 f, and
// r = y1 - y2 sees nothing (profile 0 while the scale, the two channels' responses, is not);
// r = y1 + y2 sees it.
TEST(GlrProfile, ZeroTestDetectsCancellationAcrossOutputs) {
  const std::size_t W = 30;
  const StateSpace one = glr_test_plant();
  Matrix C(2, 1), D(2, 2);
  C << 1.0, 1.0;
  D << 0.0, kGlrFeedthrough, 0.0, kGlrFeedthrough;
  StateSpace p(one.A(), one.B(), C, D);
  p.set_inputs(one.inputs());
  p.set_outputs({{"y1", "y", ""}, {"y2", "y", ""}});
  for (double sign : {-1.0, 1.0}) {
    Matrix Q(1, 3);
    Q << 1.0, sign, 0.0;
    StateSpace q = StateSpace::gain(Q, kGlrTs);
    q.set_inputs({{"y1", "y", ""}, {"y2", "y", ""}, {"u", "u", ""}});
    q.set_outputs({{"r", "r", ""}});
    const Matrix g = glr_fault_profile(q, p, "f1", FaultShape::step, W, kGlrTs);
    const double scale = glr_fault_profile_scale(q, p, "f1", FaultShape::step, W, kGlrTs);
    EXPECT_GT(scale, 0.5);
    EXPECT_EQ(fault_profile_is_zero(g, scale), sign < 0) << sign;
  }
}

}  // namespace
}  // namespace fdi

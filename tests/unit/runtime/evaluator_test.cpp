// The evaluator against independent computations: state-space recursions, the evaluation
// filter's exact solution, the moving RMS, missing samples.
#include "fdi/runtime/evaluator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <utility>

#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/load_design.h"
#include "fdi/runtime/write_design.h"
#include "runtime_test_util.h"

namespace fdi::runtime {
namespace {

using test::empty_design;
using test::mat;
using test::static_generator;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A stable 3rd-order generator reading (u1, y2) with 2 outputs, and a 2nd-order one reading y1.
Design dynamic_design() {
  Design d = empty_design({"y1", "y2", "u1"}, {"f1", "f2"}, 0.01);
  ResidualGenerator g;
  g.name = "g3";
  g.order = 3;
  g.inputs = {"u1", "y2"};
  g.ts = 0.01;
  g.A = mat(3, 3, {0.9, 0.1, 0.0, -0.05, 0.8, 0.2, 0.0, 0.0, 0.5});
  g.B = mat(3, 2, {1.0, -0.5, 0.0, 0.25, 0.3, 0.0});
  g.C = mat(2, 3, {1.0, 0.0, -1.0, 0.5, 2.0, 0.0});
  g.D = mat(2, 2, {0.1, 0.0, 0.0, -0.2});
  g.signature = {1, 1};
  d.generators.push_back(g);
  ResidualGenerator h;
  h.name = "g2";
  h.order = 2;
  h.inputs = {"y1"};
  h.ts = 0.01;
  h.A = mat(2, 2, {0.0, 1.0, -0.5, 1.2});
  h.B = mat(2, 1, {0.0, 1.0});
  h.C = mat(1, 2, {0.3, -0.7});
  h.D = mat(1, 1, {1.0});
  h.signature = {1, 0};
  d.generators.push_back(h);
  return d;
}

// x[k+1] = A x + B v, r = C x + D v, written out plainly.
struct Reference {
  const ResidualGenerator& g;
  std::vector<double> x;
  explicit Reference(const ResidualGenerator& gen) : g(gen), x(gen.order, 0.0) {}
  std::vector<double> step(const std::vector<double>& v) {
    const std::size_t n = g.order, p = g.C.rows, m = v.size();
    std::vector<double> r(p, 0.0), xn(n, 0.0);
    for (std::size_t i = 0; i < p; ++i) {
      for (std::size_t j = 0; j < n; ++j) r[i] += g.C(i, j) * x[j];
      for (std::size_t j = 0; j < m; ++j) r[i] += g.D(i, j) * v[j];
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) xn[i] += g.A(i, j) * x[j];
      for (std::size_t j = 0; j < m; ++j) xn[i] += g.B(i, j) * v[j];
    }
    x = xn;
    return r;
  }
};

TEST(Evaluator, ResidualsEqualAnIndependentRecursion) {
  CompiledDesign cd(dynamic_design());
  HostedEvaluator ev(cd.desc());
  Reference r3(cd.design().generators[0]), r2(cd.design().generators[1]);
  std::mt19937 rng(42);
  std::normal_distribution<double> nd;
  for (int k = 0; k < 2000; ++k) {
    const double y1 = nd(rng), y2 = nd(rng), u1 = std::sin(0.01 * k);
    const double sample[3] = {y1, y2, u1};
    const auto& out = ev->step(0.01 * k, sample);
    const auto a = r3.step({u1, y2});
    const auto b = r2.step({y1});
    ASSERT_EQ(out.n_residual_values, 3u);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(out.residual[i], a[i], 1e-12 * (1 + std::fabs(a[i])));
    EXPECT_NEAR(out.residual[2], b[0], 1e-12 * (1 + std::fabs(b[0])));
    EXPECT_NEAR(out.norm[0], std::hypot(a[0], a[1]), 1e-12 * (1 + std::hypot(a[0], a[1])));
    EXPECT_EQ(ev->residual(1).size(), 1u);
    EXPECT_EQ(ev->residual(1)[0], out.residual[2]);
    EXPECT_EQ(out.flags, 0u);
  }
  // reset() starts over: the same inputs give the same residuals.
  ev->reset();
  Reference again(cd.design().generators[1]);
  for (int k = 0; k < 10; ++k) {
    const double sample[3] = {1.0 + k, 0.0, 0.0};
    EXPECT_DOUBLE_EQ(ev->step(0.01 * k, sample).residual[2], again.step({1.0 + k})[0]);
  }
}

// r = y (0-order), filter xi' = -g xi + b |r|, J = xi + a |r|: for a constant |r| = c from t = 0
// the exact solution at t_k = k ts is xi = b c (1 - e^{-g t_k}) / g (b c t_k when g = 0).
void check_filter(double alpha, double beta, double gamma) {
  const double ts = 0.01, c = -0.7;
  Design d = empty_design({"y"}, {"f"}, ts);
  auto g = static_generator("r", {"y"}, {1.0}, {1}, ts);
  g.evaluation = {EvaluationKind::filter, alpha, beta, gamma, 1};
  d.generators.push_back(g);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  for (int k = 0; k < 5000; ++k) {
    const double t = k * ts;
    const double xi = gamma > 0 ? beta * std::fabs(c) * -std::expm1(-gamma * t) / gamma : beta * std::fabs(c) * t;
    const double J = xi + alpha * std::fabs(c);
    const auto& out = ev->step(t, &c);
    ASSERT_NEAR(out.value[0], J, 1e-12 * std::fabs(J)) << "k = " << k << " gamma = " << gamma;
  }
}

TEST(Evaluator, LargeUnitsUseTheGenericKernelWithTheSameResults) {
  // n = 6, m = 14, p = 3 is beyond the size-specialised kernels.
  std::vector<std::string> names;
  for (int i = 0; i < 14; ++i) names.push_back("s" + std::to_string(i));
  Design d = empty_design(names, {"f"}, 0.01);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ResidualGenerator g;
  g.name = "big";
  g.order = 6;
  g.inputs = {names.rbegin(), names.rend()};  // reversed: gathered, not read in place
  g.ts = 0.01;
  g.A = Matrix(6, 6);
  for (std::size_t i = 0; i < 6; ++i) g.A(i, i) = 0.5 + 0.05 * static_cast<double>(i);
  g.A(0, 5) = 0.1;
  g.B = Matrix(6, 14);
  for (double& x : g.B.data) x = u(rng);
  g.C = Matrix(3, 6);
  for (double& x : g.C.data) x = u(rng);
  g.D = Matrix(3, 14);
  for (double& x : g.D.data) x = u(rng);
  g.signature = {1};
  d.generators.push_back(g);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  Reference ref(cd.design().generators[0]);
  for (int k = 0; k < 500; ++k) {
    std::vector<double> s(14), v(14);
    for (int i = 0; i < 14; ++i) s[i] = std::sin(0.01 * k * (i + 1));
    for (int i = 0; i < 14; ++i) v[i] = s[13 - i];
    const auto& out = ev->step(0.01 * k, s.data());
    const auto r = ref.step(v);
    ASSERT_EQ(out.n_residual_values, 3u);
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(out.residual[i], r[i], 1e-12 * (1 + std::fabs(r[i])));
  }
}

TEST(Evaluator, ObserverWithSeveralOutputsHasARowEach) {
  const double ts = 0.1;
  Design d = empty_design({"y1", "y2"}, {"f1", "f2", "f3"}, ts);
  Observer o;
  o.name = "obs";
  o.inputs = {"y1", "y2"};
  o.outputs = {"f3", "f1"};
  o.ts = ts;
  o.A = Matrix(0, 0);
  o.B = Matrix(0, 2);
  o.C = Matrix(2, 0);
  o.D = mat(2, 2, {1.0, 0.0, 0.0, 1.0});  // fhat = (y1, y2)
  o.thresholds = {0.5, 0.2};
  d.observers.push_back(o);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  EXPECT_EQ(fdi_row_count(&cd.desc()), 2u);
  const double s[2] = {0.1, 0.3};  // only the second output (fault f1) fires
  const auto& out = ev->step(0, s);
  EXPECT_EQ(out.bit[0], 0);
  EXPECT_EQ(out.bit[1], 1);
  EXPECT_TRUE(out.isolated);
  EXPECT_EQ(out.isolated_set[0], 1);  // f1
  EXPECT_EQ(out.isolated_set[2], 0);
  EXPECT_EQ(ev->fhat(0)[1], 0.3);
}

TEST(Evaluator, FilterMatchesItsExactSolution) {
  check_filter(0.5, 2.0, 3.0);
  check_filter(0.0, 1.0, 1.0);   // pole of 1 (Ho & Ossmann)
  check_filter(1.0, 0.5, 0.0);   // gamma = 0: a pure integrator
  check_filter(2.0, 0.0, 5.0);   // beta = 0: J = alpha |r|
}

TEST(Evaluator, FilterOfAVaryingResidualIsTheZohDiscretization) {
  // |r| piecewise constant between samples: xi[k+1] = e^{-g ts} xi[k] + (1-e^{-g ts})/g b |r[k]|.
  const double ts = 0.02, a = 0.3, b = 1.5, g = 4.0;
  Design d = empty_design({"y"}, {"f"}, ts);
  auto gen = static_generator("r", {"y"}, {2.0}, {1}, ts);
  gen.evaluation = {EvaluationKind::filter, a, b, g, 1};
  d.generators.push_back(gen);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  long double xi = 0;
  const long double phi = std::exp(-(long double)g * ts), psi = (1 - phi) / g * b;
  for (int k = 0; k < 3000; ++k) {
    const double y = std::sin(0.05 * k) + 0.2 * std::cos(0.31 * k);
    const long double r = std::fabs(2.0L * y);
    const long double J = xi + a * r;
    xi = phi * xi + psi * r;
    ASSERT_NEAR(ev->step(k * ts, &y).value[0], (double)J, 1e-12 * (1 + (double)std::fabs(J)));
  }
}

TEST(Evaluator, MovingRmsOverTheWindow) {
  const double ts = 0.1;
  Design d = empty_design({"y"}, {"f"}, ts);
  auto g = static_generator("r", {"y"}, {1.0}, {1}, ts);
  g.evaluation.kind = EvaluationKind::rms;
  g.evaluation.window = 7;
  d.generators.push_back(g);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  std::vector<double> hist;
  for (int k = 0; k < 500; ++k) {
    const double y = std::sin(0.3 * k) * (k % 11);
    hist.push_back(y);
    double s = 0;
    const std::size_t n = std::min<std::size_t>(hist.size(), 7);
    for (std::size_t i = hist.size() - n; i < hist.size(); ++i) s += hist[i] * hist[i];
    const double expected = std::sqrt(s / n);
    ASSERT_NEAR(ev->step(k * ts, &y).value[0], expected, 1e-12 * (1 + expected)) << k;
  }
}

// The residual r = diag(1, -2) y of two signals, evaluated by `e` with threshold th.
Design two_entry_design(const Evaluation& e, std::optional<double> th) {
  const double ts = 0.1;
  Design d = empty_design({"y1", "y2"}, {"f"}, ts);
  ResidualGenerator g = static_generator("r", {"y1", "y2"}, {1.0, 0.0}, {1}, ts);
  g.C = Matrix(2, 0);
  g.D = Matrix(2, 2);
  g.D(0, 0) = 1.0;
  g.D(1, 1) = -2.0;
  g.evaluation = e;
  g.threshold = th;
  d.generators.push_back(g);
  return d;
}
std::array<double, 2> two_entry_input(int k) {
  return {0.8 * std::sin(0.3 * k) * (k % 7) + 0.4, 0.3 * std::cos(0.11 * k) - 0.05 * (k % 5)};
}

// chi2: J = the sum of |r|^2 over the last min(k+1, N) samples of a vector residual (issue 19), the
// window sum the statistic's chi-square law refers to; the design file round trip keeps the kind.
TEST(Evaluator, ChiSquareWindowSumOfAVectorResidual) {
  const double ts = 0.1;
  const std::size_t N = 9;
  Evaluation e;
  e.kind = EvaluationKind::chi2;
  e.window = N;
  Design d = two_entry_design(e, std::nullopt);
  const Design back = parse_design(to_json(d));
  ASSERT_EQ(back.generators[0].evaluation.kind, EvaluationKind::chi2);
  ASSERT_EQ(back.generators[0].evaluation.window, N);
  CompiledDesign cd(back);
  HostedEvaluator ev(cd.desc());
  std::vector<double> sq;
  for (int k = 0; k < 400; ++k) {
    const std::array<double, 2> y = {std::sin(0.3 * k) * (k % 7), 0.1 * std::cos(0.11 * k)};
    sq.push_back(y[0] * y[0] + 4.0 * y[1] * y[1]);
    double s = 0;
    const std::size_t n = std::min<std::size_t>(sq.size(), N);
    for (std::size_t i = sq.size() - n; i < sq.size(); ++i) s += sq[i];
    ASSERT_NEAR(ev->step(k * ts, y.data()).value[0], s, 1e-12 * (1 + s)) << k;
  }
  Design bad = d;
  bad.generators[0].evaluation.window = 0;
  EXPECT_THROW(validate(bad), DesignError);
}

// cusum (issue 19): per entry g+ = max(0, g+ + r - nu/2), g- = max(0, g- - r - nu/2), J = the
// largest, every g back to 0 after a sample with J > threshold; the recursion written out here in
// long double; the file round trip keeps kind and nu; nu <= 0 or NaN refused.
TEST(Evaluator, CusumIsTheTwoSidedRecursionRestartedAfterAnAlarm) {
  Evaluation e;
  e.kind = EvaluationKind::cusum;
  e.nu = 0.7;
  const double th = 6.0;
  const Design d = two_entry_design(e, th);
  const Design back = parse_design(to_json(d));
  ASSERT_EQ(back.generators[0].evaluation, e);
  CompiledDesign cd(back);
  HostedEvaluator ev(cd.desc());
  long double gp[2] = {0, 0}, gm[2] = {0, 0};
  int alarms = 0, both_signs = 0;
  for (int k = 0; k < 2000; ++k) {
    const std::array<double, 2> y = two_entry_input(k);
    const long double r[2] = {y[0], -2.0L * y[1]};
    long double J = 0;
    for (int i = 0; i < 2; ++i) {
      gp[i] = std::max(0.0L, gp[i] + r[i] - 0.35L);
      gm[i] = std::max(0.0L, gm[i] - r[i] - 0.35L);
      J = std::max({J, gp[i], gm[i]});
      both_signs += gm[i] > 0;
    }
    const auto& out = ev->step(k * 0.1, y.data());
    ASSERT_NEAR(out.value[0], (double)J, 1e-12 * (1 + (double)J)) << k;
    ASSERT_EQ(out.raw_bit[0], J > th ? 1 : 0) << k;
    if (J > th) {
      ++alarms;
      gp[0] = gp[1] = gm[0] = gm[1] = 0;
    }
  }
  EXPECT_GT(alarms, 20);       // the restart was exercised
  EXPECT_GT(both_signs, 100);  // and the lower sum
  for (double nu : {0.0, -1.0, kNaN}) {
    Design bad = d;
    bad.generators[0].evaluation.nu = nu;
    EXPECT_THROW(validate(bad), DesignError) << nu;
  }
}

// The CUSUM's change-time estimate (issue 19): at each alarm, the time of the first sample of the
// positive run of the one-sided sum that attains J, i.e. the sample after that sum's last 0; the
// recursion and the run starts written out here; it stays until the next alarm, is NaN before the
// first alarm and after reset, NaN for a row of another kind, and the C entry point returns it.
TEST(Evaluator, CusumChangeTimeIsTheStartOfTheAlarmingSumsPositiveRun) {
  Evaluation e;
  e.kind = EvaluationKind::cusum;
  e.nu = 0.7;
  const double th = 6.0, ts = 0.1;
  CompiledDesign cd(parse_design(to_json(two_entry_design(e, th))));
  HostedEvaluator ev(cd.desc());
  ASSERT_TRUE(std::isnan(ev->change_time()[0]));
  double g[4] = {0, 0, 0, 0}, start[4] = {0, 0, 0, 0}, expected = kNaN;
  int alarms = 0, lower = 0, later = 0;
  for (int k = 0; k < 2000; ++k) {
    const std::array<double, 2> y = two_entry_input(k);
    const double t = k * ts, r[2] = {y[0], -2.0 * y[1]};
    double J = 0, at = 0;
    int side = -1;
    for (int i = 0; i < 2; ++i)
      for (int s = 0; s < 2; ++s) {
        const int q = 2 * i + s;
        const double next = std::max(0.0, g[q] + (s ? -r[i] : r[i]) - 0.35);
        if (next > 0 && g[q] == 0) start[q] = t;
        g[q] = next;
        if (next > J) {
          J = next;
          at = start[q];
          side = s;
        }
      }
    const auto& out = ev->step(t, y.data());
    ASSERT_EQ(out.value[0], J) << k;
    if (J > th) {
      ++alarms;
      expected = at;
      lower += side == 1;
      later += at < t;
      for (double& x : g) x = 0;
    }
    if (alarms == 0) {
      ASSERT_TRUE(std::isnan(ev->change_time()[0])) << k;
    } else {
      ASSERT_EQ(ev->change_time()[0], expected) << k;
    }
    // The estimate is a time at which some one-sided sum was positive, before or at the alarm.
    if (alarms) {
      ASSERT_LE(ev->change_time()[0], t) << k;
    }
  }
  EXPECT_GT(alarms, 20);
  EXPECT_GT(later, 10);  // the run started before the alarm's sample
  EXPECT_GT(lower, 0);   // the lower sum's start was taken at least once
  fdi_evaluator* c = reinterpret_cast<fdi_evaluator*>(&*ev);
  EXPECT_EQ(fdi_change_time(c)[0], expected);
  EXPECT_EQ(fdi_change_time(nullptr), nullptr);
  ev->reset();
  EXPECT_TRUE(std::isnan(ev->change_time()[0]));
  // Another kind: always NaN.
  Evaluation a;
  a.kind = EvaluationKind::rms;
  a.window = 5;
  CompiledDesign cr(parse_design(to_json(two_entry_design(a, 0.1))));
  HostedEvaluator er(cr.desc());
  int fired = 0;
  for (int k = 0; k < 50; ++k) {
    const std::array<double, 2> y = two_entry_input(k);
    fired += er->step(k * ts, y.data()).raw_bit[0];
    ASSERT_TRUE(std::isnan(er->change_time()[0]));
  }
  EXPECT_GT(fired, 0);
}

// glr (issue 19): J = max over L = 1 .. min(k + 1, W) of |sum of the last L residual vectors|^2 / L,
// by brute force here; the round trip keeps kind and window; window 0 refused.
TEST(Evaluator, GlrIsTheLargestWindowedMeanStatistic) {
  Evaluation e;
  e.kind = EvaluationKind::glr;
  e.window = 13;
  const Design d = two_entry_design(e, 1e300);
  const Design back = parse_design(to_json(d));
  ASSERT_EQ(back.generators[0].evaluation, e);
  CompiledDesign cd(back);
  HostedEvaluator ev(cd.desc());
  std::vector<std::array<long double, 2>> hist;
  std::size_t short_best = 0, long_best = 0;
  for (int k = 0; k < 600; ++k) {
    const std::array<double, 2> y = two_entry_input(k);
    hist.push_back({y[0], -2.0L * y[1]});
    long double J = 0, s0 = 0, s1 = 0;
    std::size_t best = 0;
    for (std::size_t L = 1; L <= std::min<std::size_t>(hist.size(), 13); ++L) {
      s0 += hist[hist.size() - L][0];
      s1 += hist[hist.size() - L][1];
      const long double g = (s0 * s0 + s1 * s1) / L;
      if (g > J) J = g, best = L;
    }
    short_best += best < 4;
    long_best += best > 9;
    ASSERT_NEAR(ev->step(k * 0.1, y.data()).value[0], (double)J, 1e-12 * (1 + (double)J)) << k;
  }
  EXPECT_GT(short_best, 20u);  // the maximum is attained at short and at long windows
  EXPECT_GT(long_best, 20u);
  Design bad = d;
  bad.generators[0].evaluation.window = 0;
  EXPECT_THROW(validate(bad), DesignError);
}

// glr with a fault-signature profile (issue 19): J = max over onsets m samples back (m < min(k + 1,
// W)) of (sum_{j<=m} g_j' r_{k-m+j})^2 / sum_{j<=m} |g_j|^2, by brute force here in long double; an
// onset whose energy is 0 (g_0 = 0 below) is skipped. At each alarm sample the onset's time and the
// size c / D are latched (NaN before the first alarm and after reset). The document and the C
// description keep profile, fault and shape; bad profiles are refused.
TEST(Evaluator, GlrProfileIsTheLeastSquaresFitOverOnsets) {
  const std::size_t W = 11;
  const double ts = 0.1, th = 6.0;
  Evaluation e;
  e.kind = EvaluationKind::glr;
  e.window = W;
  e.fault = "f";
  e.shape = "ramp";
  e.profile = Matrix(W, 2);
  for (std::size_t k = 1; k < W; ++k) {  // row 0 stays 0: no feedthrough of the fault
    e.profile(k, 0) = 1.0 - std::pow(0.8, static_cast<double>(k));
    e.profile(k, 1) = -0.5 * std::pow(0.7, static_cast<double>(k));
  }
  const Design d = two_entry_design(e, th);
  const Design back = parse_design(to_json(d));
  ASSERT_EQ(back.generators[0].evaluation, e);
  CompiledDesign cd(back);
  ASSERT_EQ(from_desc(cd.desc()).generators[0].evaluation, e);
  HostedEvaluator ev(cd.desc());
  std::vector<std::array<long double, 2>> hist;
  double onset = kNaN, size = kNaN;
  int alarms = 0;
  std::vector<int> onsets_seen(W, 0);
  for (int k = 0; k < 800; ++k) {
    const std::array<double, 2> y = two_entry_input(k);
    hist.push_back({y[0], -2.0L * y[1]});
    long double J = 0, c_best = 0, D_best = 1;
    std::size_t best = W;
    for (std::size_t m = 0; m < std::min<std::size_t>(hist.size(), W); ++m) {
      long double c = 0, D = 0;
      for (std::size_t j = 0; j <= m; ++j) {
        const auto& r = hist[hist.size() - 1 - m + j];
        c += e.profile(j, 0) * r[0] + e.profile(j, 1) * r[1];
        D += e.profile(j, 0) * e.profile(j, 0) + e.profile(j, 1) * e.profile(j, 1);
      }
      if (D > 0 && c * c / D > J) J = c * c / D, c_best = c, D_best = D, best = m;
    }
    const double t = k * ts;
    const auto& out = ev->step(t, y.data());
    ASSERT_NEAR(out.value[0], (double)J, 1e-12 * (1 + (double)J)) << k;
    if (J > th) {
      ++alarms;
      onset = (k - static_cast<int>(best)) * ts;
      size = (double)(c_best / D_best);
      onsets_seen[best] = 1;
    }
    if (alarms == 0) {
      ASSERT_TRUE(std::isnan(ev->change_time()[0])) << k;
      ASSERT_TRUE(std::isnan(ev->fault_size()[0])) << k;
    } else {
      ASSERT_EQ(ev->change_time()[0], onset) << k;
      ASSERT_NEAR(ev->fault_size()[0], size, 1e-12 * (1 + std::fabs(size))) << k;
    }
  }
  EXPECT_GT(alarms, 20);
  EXPECT_GE(std::count(onsets_seen.begin(), onsets_seen.end(), 1), 3);  // the maximizing onset moves in the window
  fdi_evaluator* c = reinterpret_cast<fdi_evaluator*>(&*ev);
  EXPECT_EQ(fdi_fault_size(c)[0], ev->fault_size()[0]);
  EXPECT_EQ(fdi_fault_size(nullptr), nullptr);
  ev->reset();
  EXPECT_TRUE(std::isnan(ev->change_time()[0]));
  EXPECT_TRUE(std::isnan(ev->fault_size()[0]));
  // The mean-change GLR keeps no size.
  Evaluation mean;
  mean.kind = EvaluationKind::glr;
  mean.window = W;
  CompiledDesign cm(parse_design(to_json(two_entry_design(mean, 0.1))));
  HostedEvaluator em(cm.desc());
  for (int k = 0; k < 50; ++k) {
    const std::array<double, 2> y = two_entry_input(k);
    em->step(k * ts, y.data());
    ASSERT_TRUE(std::isnan(em->fault_size()[0]));
  }
  // Bad profiles: all zero, rows other than the window, a fault not among faults, a shape, a
  // profile on another kind.
  const auto refused = [&](auto edit) {
    Design bad = d;
    edit(bad.generators[0].evaluation);
    EXPECT_THROW(validate(bad), DesignError);
  };
  refused([](Evaluation& x) { std::fill(x.profile.data.begin(), x.profile.data.end(), 0.0); });
  refused([](Evaluation& x) { x.window = 10; });
  refused([](Evaluation& x) { x.fault = "g"; });
  refused([](Evaluation& x) { x.shape = "sine"; });
  refused([](Evaluation& x) { x.kind = EvaluationKind::chi2; });
  Evaluation orphan = mean;
  orphan.fault = "f";
  EXPECT_THROW(validate(two_entry_design(orphan, 1.0)), DesignError);
}

TEST(Evaluator, MissingSamplesAreFlaggedHeldAndRecovered) {
  CompiledDesign cd(dynamic_design());
  HostedEvaluator ev(cd.desc()), ref(cd.desc());
  const auto input = [](int k) {
    return std::array<double, 3>{std::sin(0.1 * k), std::cos(0.07 * k), 0.5 * std::sin(0.02 * k)};
  };
  std::array<double, 3> held = input(0);
  for (int k = 0; k < 400; ++k) {
    auto s = input(k);
    const bool gap = k >= 100 && k < 110;
    if (gap) s[1] = kNaN;             // y2: read by g3 only
    if (k == 200) s[0] = std::numeric_limits<double>::infinity();  // y1: read by g2
    const auto& out = k == 300 ? ev->step(k * 0.01, nullptr) : ev->step(k * 0.01, s.data());
    // The reference sees the documented policy: the last valid value stands in.
    for (int i = 0; i < 3; ++i)
      if (std::isfinite(s[i]) && k != 300) held[i] = s[i];
    const auto& r = ref->step(k * 0.01, held.data());
    for (std::size_t i = 0; i < out.n_residual_values; ++i) {
      ASSERT_TRUE(std::isfinite(out.residual[i]));
      ASSERT_NEAR(out.residual[i], r.residual[i], 1e-14 * (1 + std::fabs(r.residual[i])));
    }
    const bool g3_invalid = gap || k == 300, g2_invalid = k == 200 || k == 300;
    EXPECT_EQ(out.valid[0], g3_invalid ? 0 : 1) << k;
    EXPECT_EQ(out.valid[1], g2_invalid ? 0 : 1) << k;
    EXPECT_EQ((out.flags & FDI_FLAG_MISSING) != 0, gap || k == 200 || k == 300) << k;
    EXPECT_EQ((out.flags & FDI_FLAG_INVALID) != 0, g3_invalid || g2_invalid) << k;
    EXPECT_EQ(out.missing[1], (gap || k == 300) ? 1 : 0);
  }
}

TEST(Evaluator, FrozenEvaluationDuringAGap) {
  const double ts = 0.01;
  Design d = empty_design({"y"}, {"f"}, ts);
  auto g = static_generator("r", {"y"}, {1.0}, {1}, ts);
  g.evaluation = {EvaluationKind::filter, 1.0, 1.0, 1.0, 1};
  g.threshold = 0.5;
  d.generators.push_back(g);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  double y = 1.0;
  for (int k = 0; k < 50; ++k) ev->step(k * ts, &y);
  const double J = ev->output().value[0];
  const unsigned char bit = ev->output().bit[0];
  for (int k = 50; k < 60; ++k) {
    const auto& out = ev->step(k * ts, nullptr);
    EXPECT_EQ(out.value[0], J);
    EXPECT_EQ(out.raw_bit[0], bit);
  }
  y = 0.0;
  const auto& out = ev->step(0.6, &y);
  EXPECT_EQ(out.valid[0], 1);
  EXPECT_LT(out.value[0], J + 1e-15);  // filter resumed from its memory
}

TEST(Evaluator, DivergedUnitRestartsInsteadOfSpreadingNaN) {
  const double ts = 0.01;
  Design d = empty_design({"y"}, {"f"}, ts);
  ResidualGenerator g;
  g.name = "unstable";
  g.order = 1;
  g.inputs = {"y"};
  g.ts = ts;
  g.A = mat(1, 1, {1e10});
  g.B = mat(1, 1, {1.0});
  g.C = mat(1, 1, {1.0});
  g.D = mat(1, 1, {0.0});
  g.signature = {1};
  g.threshold = 1.0;
  d.generators.push_back(g);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  bool flagged = false;
  for (int k = 0; k < 200; ++k) {
    const double y = 1.0;
    const auto& out = ev->step(k * ts, &y);
    ASSERT_TRUE(std::isfinite(out.residual[0])) << k;
    ASSERT_TRUE(std::isfinite(out.value[0])) << k;
    flagged |= (out.flags & FDI_FLAG_INVALID) != 0;
  }
  EXPECT_TRUE(flagged);
}

TEST(Evaluator, ObserverReconstructsAFault) {
  // Plant y = u + f (sensor fault); observer xhat[k+1] = 0.6 xhat + 0.4 (y - u), fhat = xhat:
  // fhat follows a ramp fault with the lag of a first-order filter.
  const double ts = 0.01;
  Design d = empty_design({"y", "u"}, {"f"}, ts);
  Observer o;
  o.name = "obs";
  o.inputs = {"y", "u"};
  o.outputs = {"f"};
  o.ts = ts;
  o.A = mat(1, 1, {0.6});
  o.B = mat(1, 2, {0.4, -0.4});
  o.C = mat(1, 1, {1.0});
  o.D = mat(1, 2, {0.0, 0.0});
  o.thresholds = {0.3};
  d.observers.push_back(o);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  long double x = 0;
  bool isolated = false;
  for (int k = 0; k < 1000; ++k) {
    const double f = k < 200 ? 0.0 : 0.001 * (k - 200);  // incipient
    const double u = std::sin(0.01 * k);
    const double s[2] = {u + f, u};
    const auto& out = ev->step(k * ts, s);
    const long double fhat = x;
    x = 0.6L * x + 0.4L * ((long double)(u + f) - u);
    ASSERT_NEAR(out.fhat[0], (double)fhat, 1e-12);
    ASSERT_EQ(out.n_rows, 1u);
    if (k > 300) {
      EXPECT_NEAR(out.fhat[0], f, 0.0026);
    }  // ramp lag (0.6/0.4 + 1 samples) * 0.001
    if (out.events & FDI_EVENT_ISOLATED) {
      isolated = true;
      EXPECT_EQ(out.isolated_set[0], 1);
      EXPECT_NEAR(k, 503, 1);  // |fhat| > 0.3 when f ~ 0.3025
    }
  }
  EXPECT_TRUE(isolated);
  EXPECT_EQ(ev->fhat(0).size(), 1u);
}

TEST(Evaluator, IrregularTimeIsFlagged) {
  Design d = empty_design({"y"}, {"f"}, 0.1);
  d.generators.push_back(static_generator("r", {"y"}, {1.0}, {1}, 0.1));
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  const double y = 0;
  EXPECT_EQ(ev->step(0.0, &y).flags, 0u);
  EXPECT_EQ(ev->step(0.1, &y).flags, 0u);
  EXPECT_EQ(ev->step(0.3, &y).flags, FDI_FLAG_TIME_IRREGULAR);
  EXPECT_EQ(ev->step(0.4, &y).flags, 0u);
}

TEST(Evaluator, WorkspaceIsCallerMemoryOfAnyAlignment) {
  CompiledDesign cd(dynamic_design());
  const std::size_t size = Evaluator::workspace_size(cd.desc());
  ASSERT_GT(size, 0u);
  std::vector<unsigned char> buf(size + 1);
  int st = -1;
  EXPECT_EQ(Evaluator::create(cd.desc(), buf.data() + 1, size - 1, &st), nullptr);
  EXPECT_EQ(st, FDI_ERR_MEMORY);
  Evaluator* ev = Evaluator::create(cd.desc(), buf.data() + 1, size, &st);
  ASSERT_NE(ev, nullptr);
  EXPECT_EQ(st, FDI_OK);
  HostedEvaluator ref(cd.desc());
  for (int k = 0; k < 100; ++k) {
    const double s[3] = {std::sin(k * 0.1), 1.0, -1.0};
    EXPECT_EQ(ev->step(k * 0.01, s).residual[2], ref->step(k * 0.01, s).residual[2]);
  }
}

// The evaluator stays in its workspace when its host moves: the moved-to host continues the run
// exactly where it was, and the moved-from one holds none.
TEST(Evaluator, HostedEvaluatorMovesWithItsState) {
  CompiledDesign cd(dynamic_design());
  HostedEvaluator a(cd.desc()), ref(cd.desc());
  const auto sample = [](int k) { return std::array<double, 3>{std::sin(k * 0.1), 1.0, -1.0}; };
  for (int k = 0; k < 50; ++k) {
    a->step(k * 0.01, sample(k).data());
    ref->step(k * 0.01, sample(k).data());
  }
  const Evaluator* before = &*a;
  HostedEvaluator b(std::move(a));
  EXPECT_EQ(&*b, before);
  EXPECT_EQ(a.operator->(), nullptr);  // NOLINT(bugprone-use-after-move): the state of a moved-from host
  HostedEvaluator c(cd.desc());
  c = std::move(b);
  for (int k = 50; k < 100; ++k) {
    const fdi_step_output& o = c->step(k * 0.01, sample(k).data());
    const fdi_step_output& r = ref->step(k * 0.01, sample(k).data());
    for (std::size_t i = 0; i < o.n_residual_values; ++i) EXPECT_EQ(o.residual[i], r.residual[i]) << k;
    EXPECT_EQ(o.value[0], r.value[0]) << k;
  }
  EXPECT_EQ(c->residual(0).data(), c->output().residual);
}

TEST(Evaluator, HostedEvaluatorRejectsANullDesign) {
  EXPECT_THROW(HostedEvaluator(std::shared_ptr<const CompiledDesign>{}), std::invalid_argument);
  HostedEvaluator h(std::make_shared<const CompiledDesign>(dynamic_design()));
  EXPECT_EQ(h->desc().n_generators, CompiledDesign(dynamic_design()).desc().n_generators);
}

}  // namespace
}  // namespace fdi::runtime

// CUSUM and GLR thresholds from theory (fdi/evaluation/change_detection.h, issue 19):
//  - the one-sided ARL by the integral equation against NumPy/SciPy's solution of the same equation
//    (tests/reference/cusum/, make_cusum_reference.py with /usr/bin/python3), Siegmund's
//    approximation against both;
//  - the runtime's CUSUM (kind "cusum") on white N(0, I) residuals with h from cusum_threshold:
//    the measured mean time between alarms (a renewal process: the CUSUM restarts after each alarm)
//    has a 99 % confidence interval that contains the ARL asked for (h by Page's integral equation,
//    the default); a planted wrong h (0.6 lower) is rejected by the same check, and so is Siegmund's
//    h at nu = 2 with 3 entries (5 % short of the target);
//  - the runtime's GLR (kind "glr") with h from glr_threshold: the measured false-alarm rate per
//    sample is at most P (its 99 % batch-means interval below P); a planted threshold without the
//    Bonferroni factor (the chi-square quantile of P alone) exceeds P and is rejected.
#include "fdi/evaluation/change_detection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fdi/evaluation/chi_square.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/design.h"
#include "fdi/runtime/evaluator.h"

namespace fdi {
namespace {

TEST(CusumArl, IntegralEquationAgreesWithScipyAndSiegmundIsClose) {
  std::ifstream f(FDI_SOURCE_DIR "/tests/reference/cusum/cusum_reference.txt");
  ASSERT_TRUE(f);
  std::string line;
  int n = 0;
  double worst_integral = 0, worst_siegmund = 0;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    if (line.rfind("mc ", 0) == 0) {  // NumPy Monte Carlo: mean and its standard error
      std::string tag;
      double nu, h, mu, mean, sem;
      in >> tag >> nu >> h >> mu >> mean >> sem;
      EXPECT_NEAR(cusum_arl_integral(nu, h, mu), mean, 3.3 * sem) << line;
      continue;
    }
    double nu, h, mu, ref;
    in >> nu >> h >> mu >> ref;
    const double L = cusum_arl_integral(nu, h, mu);
    const double e = std::abs(L - ref) / ref;
    worst_integral = std::max(worst_integral, e);
    // I - K is near singular for a long ARL (its condition number grows like the ARL): both
    // solutions agree to about ARL x 1e-14 relative (SciPy's own 200/400/800-node values do too).
    EXPECT_LT(e, 1e-9 + 1e-14 * ref) << line;
    if (nu <= 2 && h >= 2) {  // Siegmund's approximation: a few percent there (25 % at nu = 3)
      const double s = std::abs(cusum_arl_siegmund(nu, h, mu) - ref) / ref;
      worst_siegmund = std::max(worst_siegmund, s);
      EXPECT_LT(s, 0.10) << line;
    }
    ++n;
  }
  EXPECT_EQ(n, 40);
  std::printf("cusum ARL: integral equation vs SciPy worst relative %.3g; Siegmund (nu <= 2, h >= 2) %.3g\n",
              worst_integral, worst_siegmund);
}

TEST(CusumArl, ThresholdInvertsTheArl) {
  for (double nu : {0.5, 1.0, 2.0})
    for (std::size_t p : {1u, 3u})
      for (double T : {100.0, 1e4, 1e7}) {
        const double h = cusum_threshold(nu, T, p);
        // To the integral equation's accuracy (1e-9 + 1e-14 x the one-sided ARL, about 2 p T).
        EXPECT_NEAR(std::log(cusum_arl(nu, h, p)), std::log(T), 1e-9 + 1e-14 * 2.0 * static_cast<double>(p) * T)
            << nu << " " << p << " " << T;
        const double hs = cusum_threshold(nu, T, p, CusumArlRule::siegmund);
        EXPECT_NEAR(std::log(cusum_arl_siegmund(nu, hs) / (2.0 * static_cast<double>(p))), std::log(T), 1e-9);
      }
  // Inside the integral equation's range the default is the integral equation; beyond it Siegmund's.
  EXPECT_EQ(cusum_arl_rule_used(1.0, 5.0), CusumArlRule::integral);
  // The race of the two one-sided tests: below half the one-sided ARL (a run from 0 is not geometric:
  // its first samples almost never alarm) and above Siegmund's race for this h.
  EXPECT_GT(cusum_arl(1.0, 5.0, 1), cusum_arl_integral(1.0, 5.0) / 2);
  EXPECT_LT(cusum_arl(1.0, 5.0, 1), cusum_arl_integral(1.0, 5.0));
  EXPECT_EQ(cusum_arl_rule_used(0.05, 60.0), CusumArlRule::siegmund);  // h above 50
  EXPECT_EQ(cusum_arl_rule_used(3.0, 9.0), CusumArlRule::siegmund);    // one-sided ARL above 1e10
  EXPECT_EQ(cusum_arl(3.0, 9.0, 1), cusum_arl_siegmund(3.0, 9.0) / 2);
  EXPECT_THROW(cusum_threshold(1.0, 1.0, 1), std::invalid_argument);  // below the ARL at h = 0
  EXPECT_THROW(cusum_threshold(0.0, 100.0, 1), std::invalid_argument);
  EXPECT_THROW(glr_threshold(1e-3, 0, 1), std::invalid_argument);
}

// The runtime's design: one generator r = y (p entries, order 0) evaluated by `e` with threshold th.
runtime::Design white_design(std::size_t p, const runtime::Evaluation& e, double th) {
  runtime::Design d;
  d.model_name = "white";
  d.model_domain = "discrete";
  d.model_ts = 1.0;
  d.sample_time = 1.0;
  d.faults = {"f"};
  runtime::ResidualGenerator g;
  g.name = "r";
  g.signature = {1};
  g.order = 0;
  g.ts = 1.0;
  g.A = runtime::Matrix(0, 0);
  g.B = runtime::Matrix(0, p);
  g.C = runtime::Matrix(p, 0);
  g.D = runtime::Matrix(p, p);
  for (std::size_t i = 0; i < p; ++i) {
    d.outputs.push_back({"y" + std::to_string(i + 1), ""});
    g.inputs.push_back("y" + std::to_string(i + 1));
    g.D(i, i) = 1.0;
  }
  g.evaluation = e;
  g.threshold = th;
  d.generators.push_back(g);
  return d;
}

struct Measured {
  double mean = 0, lo = 0, hi = 0;  // mean time between alarms [samples] and its 99 % interval
  double rate = 0, rate_lo = 0, rate_hi = 0;  // alarm samples per sample, 99 % batch-means interval
  long alarms = 0;
};

Measured run_white(const runtime::Design& d, std::size_t p, long samples, std::uint64_t seed) {
  runtime::CompiledDesign cd(d);
  runtime::HostedEvaluator ev(cd.desc());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z;
  std::vector<double> y(p);
  std::vector<double> gaps;
  constexpr int kBatches = 100;
  std::vector<double> batch(kBatches, 0.0);
  long last = 0;
  Measured m;
  for (long k = 1; k <= samples; ++k) {
    for (auto& v : y) v = z(rng);
    if (ev->step(static_cast<double>(k), y.data()).raw_bit[0]) {
      gaps.push_back(static_cast<double>(k - last));
      last = k;
      ++m.alarms;
      batch[static_cast<std::size_t>((k - 1) * kBatches / samples)] += 1;
    }
  }
  const double n = static_cast<double>(gaps.size());
  double s = 0, s2 = 0;
  for (double g : gaps) s += g;
  m.mean = n > 0 ? s / n : 0;
  for (double g : gaps) s2 += (g - m.mean) * (g - m.mean);
  const double half = n > 1 ? 2.576 * std::sqrt(s2 / (n - 1) / n) : 0;
  m.lo = m.mean - half;
  m.hi = m.mean + half;
  double bs = 0, bs2 = 0;
  const double per = static_cast<double>(samples) / kBatches;
  for (double& b : batch) b /= per, bs += b;
  m.rate = bs / kBatches;
  for (double b : batch) bs2 += (b - m.rate) * (b - m.rate);
  const double rh = 2.576 * std::sqrt(bs2 / (kBatches - 1) / kBatches);
  m.rate_lo = m.rate - rh;
  m.rate_hi = m.rate + rh;
  return m;
}

// The 99 % interval of the measured mean time between alarms lies within 20 % of the target.
bool arl_within_20_percent(const Measured& m, double target) { return m.lo >= 0.8 * target && m.hi <= 1.2 * target; }
// ... and contains it.
bool arl_in_interval(const Measured& m, double target) { return m.lo <= target && target <= m.hi; }

TEST(CusumArl, MonteCarloMeanTimeBetweenAlarmsMeetsTheTarget) {
  struct Case {
    double nu;
    std::size_t p;
    double arl;
    long samples;
  };
  for (const Case& c : {Case{1.0, 1, 500.0, 1500000}, Case{0.5, 2, 300.0, 900000}, Case{2.0, 3, 1000.0, 3000000}}) {
    runtime::Evaluation e;
    e.kind = runtime::EvaluationKind::cusum;
    e.nu = c.nu;
    const double h = cusum_threshold(c.nu, c.arl, c.p);
    const Measured m = run_white(white_design(c.p, e, h), c.p, c.samples, 19);
    std::printf("cusum nu %g, %zu entries, h %.6g: ARL asked %g, measured %.4g (99 %% [%.4g, %.4g], %ld alarms)\n",
                c.nu, c.p, h, c.arl, m.mean, m.lo, m.hi, m.alarms);
    EXPECT_TRUE(arl_within_20_percent(m, c.arl)) << c.nu << " " << c.p;
    EXPECT_TRUE(arl_in_interval(m, c.arl)) << c.nu << " " << c.p;
    // The same check rejects a threshold 0.6 too low (the planted error).
    const Measured bad = run_white(white_design(c.p, e, h - 0.6), c.p, c.samples / 3, 20);
    std::printf("  planted h %.6g: measured %.4g (99 %% [%.4g, %.4g]) -> rejected\n", h - 0.6, bad.mean, bad.lo, bad.hi);
    EXPECT_FALSE(arl_within_20_percent(bad, c.arl)) << c.nu << " " << c.p;
    EXPECT_FALSE(arl_in_interval(bad, c.arl)) << c.nu << " " << c.p;
  }
  // Siegmund's threshold at nu = 2, 3 entries, ARL 1000 (3.53 against the integral's 3.56): its
  // measured ARL's interval excludes the target, so the interval check tells the two rules apart.
  runtime::Evaluation e;
  e.kind = runtime::EvaluationKind::cusum;
  e.nu = 2.0;
  const double hs = cusum_threshold(2.0, 1000.0, 3, CusumArlRule::siegmund);
  const Measured s = run_white(white_design(3, e, hs), 3, 3000000, 19);
  std::printf("cusum nu 2, 3 entries, Siegmund's h %.6g: ARL asked 1000, measured %.4g (99 %% [%.4g, %.4g])\n", hs, s.mean,
              s.lo, s.hi);
  EXPECT_FALSE(arl_in_interval(s, 1000.0));
}

TEST(GlrThreshold, BonferroniBoundHoldsAndIsNeeded) {
  const double P = 2e-3;
  for (const auto& [W, p] : {std::pair<std::size_t, std::size_t>{10, 1}, {25, 2}}) {
    const double h = glr_threshold(P, W, p);
    // The defining property: W times the chi-square tail at h is P.
    EXPECT_NEAR(static_cast<double>(W) * chi2_sf(h, static_cast<double>(p)), P, 1e-12 * P);
    runtime::Evaluation e;
    e.kind = runtime::EvaluationKind::glr;
    e.window = W;
    const Measured m = run_white(white_design(p, e, h), p, 600000, 7);
    std::printf("glr window %zu, %zu entries, h %.6g: false-alarm rate per sample %.4g (99 %% [%.4g, %.4g]), bound %g\n",
                W, p, h, m.rate, m.rate_lo, m.rate_hi, P);
    EXPECT_LT(m.rate_hi, P);
    EXPECT_GT(m.rate, 0.0);
    // Without the Bonferroni factor the rate exceeds P: the bound is needed, and the check can fail.
    const double naive = chi2_quantile_sf(P, static_cast<double>(p));
    const Measured bad = run_white(white_design(p, e, naive), p, 200000, 8);
    std::printf("  planted h %.6g (no Bonferroni factor): rate %.4g (99 %% [%.4g, %.4g]) -> rejected\n", naive, bad.rate,
                bad.rate_lo, bad.rate_hi);
    EXPECT_GT(bad.rate_lo, P);
  }
}

}  // namespace
}  // namespace fdi

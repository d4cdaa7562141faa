// The paired kernels (two same-shape units reading the same signals, one vector lane each) and
// the step's fast path (every sample finite, every product finite: no validity pass, the
// vectorized row pass) against independent computations: a long-double recursion of each
// generator on the held inputs, the evaluation filter and the hold logic written out plainly.
// Runs switch between the fast and the slow path (missing samples in one signal of a pair, a
// missing sample, a diverging lane) and back; and the bit words of many rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "runtime_test_util.h"

namespace fdi::runtime {
namespace {

using test::empty_design;
using test::mat;

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
constexpr double kTs = 0.01;
constexpr double kRelTol = 1e-12;  // residuals and values vs the long-double references

ResidualGenerator generator(std::string name, std::size_t n, std::vector<std::string> inputs,
                            std::mt19937& rng, double rho) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ResidualGenerator g;
  g.name = std::move(name);
  g.order = n;
  g.ts = kTs;
  const std::size_t m = inputs.size();
  g.inputs = std::move(inputs);
  g.A = Matrix(n, n);
  for (std::size_t i = 0; i < n; ++i)  // rho on the diagonal, small coupling: stable for rho < 1
    for (std::size_t j = 0; j < n; ++j) g.A(i, j) = i == j ? rho : 0.05 * u(rng);
  g.B = Matrix(n, m);
  for (double& x : g.B.data) x = 0.3 * u(rng);
  g.C = Matrix(1, n);
  for (double& x : g.C.data) x = u(rng);
  g.D = Matrix(1, m);
  for (double& x : g.D.data) x = 0.2 * u(rng);
  g.evaluation = {EvaluationKind::filter, 0.5, 1.0, 2.0, 1};
  return g;
}

// x[k+1] = A x + B v, r = C x + D v in long double, on the held inputs of the generator.
struct LongRef {
  const ResidualGenerator* g;
  std::vector<long double> x;
  bool overflow = false;  // the last product left the double range (the runtime's guard trips)
  explicit LongRef(const ResidualGenerator& gen) : g(&gen), x(gen.order, 0.0L) {}
  long double step(const std::vector<double>& v) {
    const std::size_t n = g->order, m = v.size();
    std::vector<long double> xn(n, 0.0L);
    long double r = 0.0L, sum = 0.0L;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) xn[i] += static_cast<long double>(g->A(i, j)) * x[j];
      for (std::size_t j = 0; j < m; ++j) xn[i] += static_cast<long double>(g->B(i, j)) * v[j];
      sum += xn[i];
      overflow = overflow || std::fabs(xn[i]) > DBL_MAX;
    }
    for (std::size_t j = 0; j < n; ++j) r += static_cast<long double>(g->C(0, j)) * x[j];
    for (std::size_t j = 0; j < m; ++j) r += static_cast<long double>(g->D(0, j)) * v[j];
    sum += r;
    overflow = std::fabs(r) > DBL_MAX || std::fabs(sum) > DBL_MAX || overflow;
    x = xn;
    return r;
  }
  void restart() {
    for (long double& xi : x) xi = 0.0L;
    overflow = false;
  }
};

// One decision row as docs/design_file.md says: J = xi + alpha |r|, xi' = phi xi + psi |r| on a
// valid sample, J, xi and the raw bit kept on an invalid one; held bit = raw, or for hold samples
// after the last raw bit.
struct RowRef {
  long double xi = 0.0L, J = 0.0L, phi, psi, alpha;
  double th;
  long hold_samples, hold = 0;
  bool raw = false, bit = false;
  RowRef(const ResidualGenerator& g, long hold_n)
      : phi(std::exp(-static_cast<long double>(g.evaluation.gamma) * kTs)),
        psi(-std::expm1(-static_cast<long double>(g.evaluation.gamma) * kTs) / g.evaluation.gamma *
            g.evaluation.beta),
        alpha(g.evaluation.alpha), th(*g.threshold), hold_samples(hold_n) {}
  // runtime_J: the runtime's value, for the bits (so that a J within rounding of the threshold
  // cannot make the bit comparison flaky; J itself is compared with this reference's).
  void step(bool valid, long double r, double runtime_J) {
    if (valid) {
      J = xi + alpha * std::fabs(r);
      xi = phi * xi + psi * std::fabs(r);
      raw = runtime_J > th;
    }
    bit = raw || hold > 0;
    hold = raw ? hold_samples : (hold > 0 ? hold - 1 : 0);
  }
};

bool close(double got, long double want) {
  return std::fabs(static_cast<long double>(got) - want) <= kRelTol * std::fmax(1.0L, std::fabs(want));
}

// Signals y1 y2 y3 u1. Pair A: g0, g1 (order 2) read y1 y2 y3 (consecutive: read in place);
// pair B: g2, g3 (order 1) read u1 y1 (gathered); g4 (order 3, alone) reads y2.
Design bank() {
  std::mt19937 rng(11);
  Design d = empty_design({"y1", "y2", "y3", "u1"}, {"f1", "f2", "f3"}, kTs);
  d.decision.method = DecisionMethod::hamming;
  d.decision.hold_time = 0.05;
  d.generators.push_back(generator("g0", 2, {"y1", "y2", "y3"}, rng, 0.9));
  d.generators.push_back(generator("g1", 2, {"y1", "y2", "y3"}, rng, 0.8));
  d.generators.push_back(generator("g2", 1, {"u1", "y1"}, rng, 0.7));
  d.generators.push_back(generator("g3", 1, {"u1", "y1"}, rng, 0.95));
  d.generators.push_back(generator("g4", 3, {"y2"}, rng, 0.85));
  const std::vector<std::vector<std::uint8_t>> sig = {{1, 1, 0}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}, {0, 1, 0}};
  for (std::size_t g = 0; g < d.generators.size(); ++g) {
    d.generators[g].signature = sig[g];
    d.generators[g].threshold = 0.8;
  }
  return d;
}

// Sample k: smooth signals with noise, an offset on y1 over 1200..1400 (bits fire and clear);
// missing: y2 over 500..520 and every 97th sample (one signal of pair A and g4's only input),
// y3 every 131st, u1 (inf) every 211th (one signal of pair B), the whole sample at 900.
std::vector<double> sample_at(int k, std::mt19937& rng, bool& all_missing) {
  std::normal_distribution<double> nd(0.0, 0.05);
  std::vector<double> s(4);
  for (int i = 0; i < 4; ++i) s[i] = std::sin(0.013 * k * (i + 1)) + nd(rng);
  if (k >= 1200 && k < 1400) s[0] += 1.5;
  if ((k >= 500 && k <= 520) || k % 97 == 0) s[1] = kMissing;
  if (k % 131 == 0) s[2] = kMissing;
  if (k % 211 == 0) s[3] = std::numeric_limits<double>::infinity();
  all_missing = k == 900;
  return s;
}

TEST(PairedPath, MissingSamplesAndPathSwitchesMatchIndependentRecursions) {
  const Design d = bank();
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  const std::size_t G = d.generators.size();
  std::vector<LongRef> ref;
  std::vector<RowRef> rows;
  for (const auto& g : d.generators) {
    ref.emplace_back(g);
    rows.emplace_back(g, 5);
  }
  const std::vector<std::string> names = d.signal_names();
  std::vector<double> held(names.size(), 0.0);
  std::mt19937 rng(3);
  long slow = 0, fast_after_slow = 0, fired = 0, invalid_rows = 0;
  bool previous_slow = false;
  for (int k = 0; k < 3000; ++k) {
    bool all_missing = false;
    const std::vector<double> s = sample_at(k, rng, all_missing);
    std::vector<bool> missing(names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
      missing[i] = all_missing || !std::isfinite(s[i]);
      if (!missing[i]) held[i] = s[i];
    }
    const auto& out = ev->step(k * kTs, all_missing ? nullptr : s.data());
    bool any_missing = false, any_invalid = false;
    for (std::size_t i = 0; i < names.size(); ++i) {
      ASSERT_EQ(out.missing[i] != 0, missing[i]) << "sample " << k << " signal " << names[i];
      any_missing = any_missing || missing[i];
    }
    for (std::size_t g = 0; g < G; ++g) {
      const auto& gen = d.generators[g];
      std::vector<double> v;
      bool valid = true;
      for (const auto& name : gen.inputs) {
        const std::size_t i = static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
        v.push_back(held[i]);
        valid = valid && !missing[i];
      }
      const long double r = ref[g].step(v);
      ASSERT_TRUE(close(out.residual[g], r)) << "sample " << k << " generator " << g << ": " << out.residual[g]
                                             << " vs " << static_cast<double>(r);
      ASSERT_EQ(out.valid[g] != 0, valid) << "sample " << k << " generator " << g;
      rows[g].step(valid, r, out.value[g]);
      ASSERT_TRUE(close(out.value[g], rows[g].J)) << "sample " << k << " row " << g;
      ASSERT_EQ(out.raw_bit[g] != 0, rows[g].raw) << "sample " << k << " row " << g;
      ASSERT_EQ(out.bit[g] != 0, rows[g].bit) << "sample " << k << " row " << g;
      any_invalid = any_invalid || !valid;
      fired += rows[g].raw;
      invalid_rows += !valid;
    }
    EXPECT_EQ((out.flags & FDI_FLAG_MISSING) != 0, any_missing) << k;
    EXPECT_EQ((out.flags & FDI_FLAG_INVALID) != 0, any_invalid) << k;
    slow += any_missing;
    fast_after_slow += previous_slow && !any_missing;
    previous_slow = any_missing;
  }
  // The run did switch paths many times, fire and clear bits, and invalidate single rows.
  EXPECT_GT(slow, 60);
  EXPECT_GT(fast_after_slow, 40);
  EXPECT_GT(fired, 100);
  EXPECT_GT(invalid_rows, 100);
}

// A lane's results do not depend on its partner: g1 evaluated alone (single kernel) and as the
// second lane of a pair with g0 give the same doubles, bit for bit.
TEST(PairedPath, ALaneEqualsTheUnitAlone) {
  const Design d = bank();
  Design alone = empty_design({"y1", "y2", "y3", "u1"}, {"f1", "f2", "f3"}, kTs);
  alone.generators = {d.generators[1], d.generators[3]};
  CompiledDesign cd_pair(d), cd_alone(alone);
  HostedEvaluator pair(cd_pair.desc()), single(cd_alone.desc());
  std::mt19937 rng_a(5), rng_b(5);
  for (int k = 0; k < 1500; ++k) {
    bool all_a = false, all_b = false;
    const std::vector<double> a = sample_at(k, rng_a, all_a), b = sample_at(k, rng_b, all_b);
    const auto& p = pair->step(k * kTs, all_a ? nullptr : a.data());
    const auto& s = single->step(k * kTs, all_b ? nullptr : b.data());
    ASSERT_EQ(p.residual[1], s.residual[0]) << k;  // lane 1 of pair A
    ASSERT_EQ(p.residual[3], s.residual[1]) << k;  // lane 1 of pair B (gathered inputs)
    ASSERT_EQ(p.value[1], s.value[0]) << k;
    ASSERT_EQ(p.value[3], s.value[1]) << k;
    ASSERT_EQ(p.valid[3], s.valid[1]) << k;
  }
}

// One lane of a pair diverges (eigenvalues 2 and 1.9, positive coefficients and inputs: the
// partial sums grow monotonically, so the double product overflows exactly when the long-double
// one leaves the double range): its guard trips on those samples only (state and residual to
// zero, row invalid, the flag), it restarts from zero; the other lane is never disturbed; after a
// reset both start again from zero.
TEST(PairedPath, OneLaneDivergesTheOtherContinues) {
  Design d = empty_design({"y1", "y2"}, {"f1", "f2"}, kTs);
  std::mt19937 rng(17);
  ResidualGenerator bad = generator("unstable", 2, {"y1", "y2"}, rng, 0.0);
  bad.A = mat(2, 2, {2.0, 0.0, 0.0, 1.9});
  bad.B = mat(2, 2, {0.5, 0.25, 0.125, 0.5});
  bad.C = mat(1, 2, {0.5, 0.5});
  bad.D = mat(1, 2, {0.1, 0.1});
  ResidualGenerator good = generator("stable", 2, {"y1", "y2"}, rng, 0.9);
  bad.signature = {1, 0};
  good.signature = {0, 1};
  bad.threshold = good.threshold = 1e300;
  d.generators = {bad, good};
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  LongRef rb(d.generators[0]), rg(d.generators[1]);
  long trips = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < 2500; ++k) {
      const double s[2] = {1.0 + 0.5 * std::sin(0.01 * k), 1.0 + 0.5 * std::cos(0.02 * k)};
      const std::vector<double> v(s, s + 2);
      const auto& out = ev->step(k * kTs, s);
      const long double r_good = rg.step(v), r_bad = rb.step(v);
      ASSERT_TRUE(close(out.residual[1], r_good)) << "pass " << pass << " sample " << k;
      ASSERT_EQ(out.valid[1], 1) << "pass " << pass << " sample " << k;
      if (rb.overflow) {  // the guard: the runtime restarts the unit from zero
        ++trips;
        ASSERT_EQ(out.residual[0], 0.0) << k;
        ASSERT_EQ(out.valid[0], 0) << k;
        ASSERT_NE(out.flags & FDI_FLAG_INVALID, 0u) << k;
        rb.restart();
      } else {
        ASSERT_TRUE(close(out.residual[0], r_bad)) << "pass " << pass << " sample " << k;
        ASSERT_EQ(out.valid[0], 1) << k;
        ASSERT_EQ(out.flags & FDI_FLAG_INVALID, 0u) << k;
      }
    }
    ev->reset();
    rb.restart();
    rg.restart();
  }
  EXPECT_GE(trips, 4);  // ~1000 samples to overflow from zero: two trips per pass
}

// 131 rows: three bit words (the last with 3 rows, the vector row pass ending on an odd row),
// ABS rows through the fast path (value == |y| exactly), hold and latch on the words, missing
// samples in single rows, the indicators over all words; every row against the logic written
// out, on every sample.
TEST(FastPath, ManyRowsAcrossWords) {
  constexpr std::size_t kRows = 131, kFaults = 3;
  std::mt19937 rng(23);
  std::vector<std::vector<std::uint8_t>> structure(kRows, std::vector<std::uint8_t>(kFaults));
  for (auto& row : structure)
    for (auto& b : row) b = static_cast<std::uint8_t>(rng() % 2);
  for (const bool latch : {false, true}) {
    Design d = test::table_design(structure, {"f1", "f2", "f3"});  // r_h = y_h, threshold 0.5
    d.decision.hold_time = 0.3;                                     // 3 samples at ts 0.1
    d.decision.latch = latch;
    CompiledDesign cd(d);
    HostedEvaluator ev(cd.desc());
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> value(kRows, 0.0);
    std::vector<long> hold(kRows, 0);
    std::vector<bool> raw(kRows, false), bit(kRows, false);
    long fired = 0, held_only = 0;
    for (int k = 0; k < 400; ++k) {
      std::vector<double> y(kRows);
      for (double& x : y) x = u(rng) * (k % 50 < 25 ? 0.55 : 0.45);  // quiet stretches: bits clear
      if (k % 5 == 0) y[(k * 7) % kRows] = kMissing;
      const auto& out = ev->step(0.1 * k, y.data());
      for (std::size_t h = 0; h < kRows; ++h) {
        const bool valid = std::isfinite(y[h]);
        if (valid) {
          value[h] = std::fabs(y[h]);
          raw[h] = value[h] > 0.5;
        }
        const bool b = raw[h] || (latch && bit[h]) || hold[h] > 0;
        hold[h] = raw[h] ? 3 : (hold[h] > 0 ? hold[h] - 1 : 0);
        held_only += b && !raw[h];
        bit[h] = b;
        fired += raw[h];
        ASSERT_EQ(out.valid[h] != 0, valid) << "sample " << k << " row " << h;
        ASSERT_EQ(out.value[h], value[h]) << "sample " << k << " row " << h;
        ASSERT_EQ(out.raw_bit[h] != 0, raw[h]) << "sample " << k << " row " << h;
        ASSERT_EQ(out.bit[h] != 0, bit[h]) << "latch " << latch << " sample " << k << " row " << h;
      }
      for (std::size_t f = 0; f < kFaults; ++f) {  // winding paper: 1 - Hamming distance / rows
        std::size_t dist = 0;
        for (std::size_t h = 0; h < kRows; ++h) dist += bit[h] != (structure[h][f] != 0);
        ASSERT_NEAR(out.indicator[f], 1.0 - static_cast<double>(dist) / kRows, 1e-15) << k << " " << f;
      }
    }
    EXPECT_GT(fired, 1000);
    EXPECT_GT(held_only, 500);
  }
}

}  // namespace
}  // namespace fdi::runtime

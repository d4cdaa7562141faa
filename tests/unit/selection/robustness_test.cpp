// gamma of vehicle generators (Ho & Ossmann, vehicle dynamics FDI, 2014, eq. 9): never below the values at 1000 seeded random
// points of the box, attained at the reported maximiser, and the batch is independent of the
// number of threads and of sharding.
#include "fdi/selection/robustness.h"

#include <gtest/gtest.h>

#include <random>

#include "fdi/analysis/hinf_norm.h"
#include "fdi/selection/candidate_batch.h"
#include "fdi/selection/generator_tuning.h"
#include "fdi/selection/residual_selection.h"
#include "fdi/synthesis/achievable_signatures.h"

namespace fdi {
namespace {

const Model& vehicle() {
  static const Model m = Model::load(std::string(FDI_SOURCE_DIR "/designs/vehicle/model.toml"));
  return m;
}

BatchOptions small_budget() {
  BatchOptions o;
  o.robustness.budget = 60;
  o.robustness.polish_budget = 20;
  return o;
}

// 24 uncertain parameters: 2^24 vertices. The lower bound evaluates a fixed sample of
// max_grid_points of them (issue 18 item 5: was 2^20 evaluations whatever the budget), says so,
// and the whole search stays within vertices + centre + budget + polish evaluations.
TEST(Robustness, ManyParametersSampleTheVerticesWithinTheLimit) {
  std::string toml = "format = \"fdi-model/1\"\nstates = [\"x\"]\noutputs = [\"y\"]\n[inputs]\nu = [\"u\"]\n[parameters]\n";
  std::string sum;
  for (int i = 1; i <= 24; ++i) {
    toml += "p" + std::to_string(i) + " = { nominal = 1.0, min = 0.5, max = 1.5 }\n";
    sum += (i > 1 ? "+p" : "p") + std::to_string(i);
  }
  toml += "[matrices]\nA = [[\"-(" + sum + ")/24\"]]\nBu = [[1]]\nC = [[1]]\n";
  const Model m = Model::parse(toml, "many.toml");
  ASSERT_EQ(m.parameters().num_uncertain(), 24u);
  // r = y - x^, x^' = -x^ + u: the nominal model copy; its output depends on every parameter.
  const StateSpace Q(Matrix::Constant(1, 1, -1.0), (Matrix(1, 2) << 0.0, 1.0).finished(), Matrix::Constant(1, 1, -1.0),
                     (Matrix(1, 2) << 1.0, 0.0).finished());
  RobustnessOptions o;
  o.budget = 20;
  o.polish_budget = 5;
  const RobustnessResult r = robustness_gamma(m, Q, o);
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_LE(r.evaluations, o.max_grid_points + 1 + o.budget + o.polish_budget);
  EXPECT_GE(r.evaluations, o.max_grid_points);
  EXPECT_NE(r.message.find("4096 of the 2^24 vertices"), std::string::npos) << r.message;
  EXPECT_GT(r.lower_bound, 0.0);
  EXPECT_GE(r.gamma, r.lower_bound);
}

// x' = x + b u, y1 = x + f1, y2 = x + f2, b in [0.9, 1.1]: the unstable mode is fixed, only the
// input gain is uncertain. Q = [(s - 1)/(s + l), 0, -b0/(s + l)] on [y1 y2 u] cancels the plant's
// pole, so G_rD(b) = (b - b0)/(s + l): stable, ||.||_inf = |b - b0|/l at w = 0, gamma = 0.1/l.
// Without the minimal realization of the series connection the unstable (unobservable) plant
// state made every norm infinite; and an infinite scale (unstable plant) must not mark a
// nonzero gamma exact.
TEST(Robustness, CancelledUnstablePlantModeGivesTheFiniteGamma) {
  const Model m = Model::parse(
      "format = \"fdi-model/1\"\nstates = [\"x\"]\noutputs = [\"y1\", \"y2\"]\n[inputs]\nu = [\"u\"]\n"
      "f = [\"f1\", \"f2\"]\n[parameters]\nb = { nominal = 1.0, min = 0.9, max = 1.1 }\n"
      "[matrices]\nA = [[1]]\nBu = [[\"b\"]]\nC = [[1], [1]]\n"
      "[[faults]]\nname = \"f1\"\nsensor = \"y1\"\n[[faults]]\nname = \"f2\"\nsensor = \"y2\"\n",
      "unstable_bu.toml");
  const double l = 2.0, b0 = 1.0;
  const StateSpace Q(Matrix::Constant(1, 1, -l), (Matrix(1, 3) << -(1.0 + l), 0.0, -b0).finished(),
                     Matrix::Constant(1, 1, 1.0), (Matrix(1, 3) << 1.0, 0.0, 0.0).finished());
  for (double b : {0.9, 1.1}) {
    const HinfResult h = hinf_norm(uncertainty_map(m, Q, Vector::Constant(1, b)));
    ASSERT_TRUE(usable(h.status)) << h.message;
    EXPECT_TRUE(h.stable);
    EXPECT_NEAR(h.value, std::abs(b - b0) / l, 1e-12);
  }
  RobustnessOptions o;
  o.budget = 30;
  o.polish_budget = 10;
  const RobustnessResult r = robustness_gamma(m, Q, o);
  ASSERT_EQ(r.status, Status::solved) << r.message;
  EXPECT_NEAR(r.gamma, 0.1 / l, 1e-9);
  EXPECT_NEAR(std::abs(r.maximiser(0) - b0), 0.1, 1e-6);
  EXPECT_NEAR(r.nominal, 0.0, 1e-12);
  EXPECT_TRUE(std::isinf(r.scale));  // the unstable plant's [Gu Gd; I 0]
  EXPECT_FALSE(r.exact);
}

TEST(Robustness, NeverBelowRandomPointsAndAttained) {
  const Model& m = vehicle();
  const FaultPlant fp = fault_plant(m.evaluate());
  const auto S = achievable_signatures(fp).signatures;
  ASSERT_EQ(S.size(), 67u);
  const ParameterSet& ps = m.parameters();
  ASSERT_EQ(ps.num_uncertain(), 3u);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (Index k : {Index{0}, Index{30}, Index{66}}) {
    const CandidateResult c = compute_candidate(m, fp, S[static_cast<std::size_t>(k)], k, small_budget());
    ASSERT_TRUE(usable(c.status)) << c.message;
    const RobustnessResult& r = c.robustness;
    double sampled = 0.0;
    for (int t = 0; t < 1000; ++t) {
      Vector d(3);
      for (Index i = 0; i < 3; ++i) d(i) = ps.lower()(i) + u01(rng) * (ps.upper()(i) - ps.lower()(i));
      sampled = std::max(sampled, hinf_norm(uncertainty_map(m, c.generator.Q, d)).value);
    }
    // Rounding level of the map: 1e-12 of its size without cancellation.
    const double noise = 1e-12 * r.scale;
    ASSERT_GT(r.scale, 0.0);
    EXPECT_GE(r.gamma, sampled - noise) << "candidate " << k;
    EXPECT_GE(r.gamma, r.lower_bound);
    EXPECT_LE(r.nominal, noise);  // exact decoupling at the nominal point
    // 000001110 reads a_y = v (beta' + r) only: kinematic, free of m, cF, cR.
    EXPECT_EQ(r.exact, k == 66) << "candidate " << k << " gamma " << r.gamma;
    // The maximiser is in the box and reproduces gamma.
    ASSERT_EQ(r.maximiser.size(), 3);
    for (Index i = 0; i < 3; ++i) {
      EXPECT_GE(r.maximiser(i), ps.lower()(i));
      EXPECT_LE(r.maximiser(i), ps.upper()(i));
    }
    const double again = hinf_norm(uncertainty_map(m, c.generator.Q, r.maximiser)).value;
    EXPECT_LE(r.evaluations, 27 + 60 + 20);
    ASSERT_GE(r.dominant_input, 0);
    EXPECT_EQ(r.input_groups[static_cast<std::size_t>(r.dominant_input)], "u");
    if (r.exact) continue;
    EXPECT_NEAR(again, r.gamma, 1e-9 * r.gamma);
  }
}

void expect_same(const BatchResult& a, const BatchResult& b) {
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t k = 0; k < a.candidates.size(); ++k) {
    const CandidateResult &x = a.candidates[k], &y = b.candidates[k];
    ASSERT_EQ(x.computed, y.computed) << k;
    EXPECT_EQ(x.signature, y.signature);
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.robustness.gamma, y.robustness.gamma) << k;  // bit for bit
    EXPECT_EQ(x.robustness.maximiser, y.robustness.maximiser) << k;
    EXPECT_EQ(x.robustness.evaluations, y.robustness.evaluations);
    EXPECT_EQ(x.generator.Q.C(), y.generator.Q.C());
    EXPECT_EQ(x.generator.Q.D(), y.generator.Q.D());
  }
}

TEST(Batch, SameForOneAndTwoThreadsAndShards) {
  const Model& m = vehicle();
  const FaultPlant fp = fault_plant(m.evaluate());
  auto S = achievable_signatures(fp).signatures;
  S.resize(6);
  BatchOptions o = small_budget();
  o.robustness.budget = 30;
  o.robustness.polish_budget = 0;
  const BatchResult one = run_batch(m, fp, S, o);
  o.threads = 2;
  const BatchResult two = run_batch(m, fp, S, o);
  expect_same(one, two);
  for (const auto& c : one.candidates) {
    EXPECT_TRUE(c.computed);
    EXPECT_TRUE(usable(c.status)) << c.message;
  }
  // Two shards, merged by index.
  o.shards = 2;
  o.shard = 1;
  BatchResult merged = run_batch(m, fp, S, o);
  o.shard = 2;
  const BatchResult second = run_batch(m, fp, S, o);
  for (std::size_t k = 0; k < S.size(); ++k) {
    EXPECT_EQ(merged.candidates[k].computed, k % 2 == 0);
    EXPECT_EQ(second.candidates[k].computed, k % 2 == 1);
    if (second.candidates[k].computed) merged.candidates[k] = second.candidates[k];
  }
  expect_same(one, merged);
}

TEST(Batch, CancelledBeforeStartComputesNothing) {
  const Model& m = vehicle();
  const FaultPlant fp = fault_plant(m.evaluate());
  auto S = achievable_signatures(fp).signatures;
  std::atomic<bool> stop{true};
  BatchOptions o = small_budget();
  o.cancel = &stop;
  const BatchResult r = run_batch(m, fp, S, o);
  EXPECT_TRUE(r.cancelled);
  for (const auto& c : r.candidates) EXPECT_FALSE(c.computed);
  EXPECT_THROW(run_batch(m, fp, S, [] { BatchOptions b; b.shard = 3; b.shards = 2; return b; }()), std::invalid_argument);
}

TEST(Tuning, RatioDoesNotIncreaseAndDecouplingKept) {
  const Model& m = vehicle();
  const FaultPlant fp = fault_plant(m.evaluate());
  const auto S = achievable_signatures(fp).signatures;
  for (Index k : {Index{0}, Index{28}}) {
    const auto& sig = S[static_cast<std::size_t>(k)];
    BatchOptions bo = small_budget();
    const CandidateResult c = compute_candidate(m, fp, sig, k, bo);
    ASSERT_TRUE(usable(c.status));
    TuningOptions to;
    to.budget = 80;
    const TuningResult t = tune_generator(fp, c.generator, sig, candidate_options(fp, sig, k, bo.detection, bo.seed), to);
    EXPECT_LE(t.ratio_after, t.ratio_before);
    EXPECT_EQ(t.generator.signature, sig);
    EXPECT_EQ(t.generator.order(), c.generator.order());
    EXPECT_LT(t.generator.decoupling_residual, 1e-8);
    EXPECT_NEAR(gain_ratio(t.generator.fault_gain, sig), t.ratio_after, 1e-9 * t.ratio_after);
  }
}

}  // namespace
}  // namespace fdi

namespace fdi {
namespace {

// Ho & Ossmann Fig. 4: the isolation matrix of the selected residuals is diagonal except the disc
// brake f_DB and the x-acceleration sensor f_axbar, which enter only the axbar output equation
// (Df column 2 ax_w resp. 1, Bf column 0), so every residual sees both or neither.
TEST(VehicleSelection, IsolationAsThePaperAndSelectionInvariants) {
  const Model& m = vehicle();
  const FaultPlant fp = fault_plant(m.evaluate());
  const auto S = achievable_signatures(fp).signatures;
  const std::size_t nf = fp.faults.size();
  const BoolMatrix all = isolation_matrix(S, nf);
  const std::size_t db = 4, ax = 8;
  ASSERT_EQ(fp.faults[db], "f_DB");
  ASSERT_EQ(fp.faults[ax], "f_axbar");
  for (std::size_t i = 0; i < nf; ++i)
    for (std::size_t j = 0; j < nf; ++j) {
      const bool pair = (i == db || i == ax) && (j == db || j == ax);
      EXPECT_EQ(all[i][j], i == j || pair ? 1 : 0) << fp.faults[i] << " as " << fp.faults[j];
    }
  // The batch at a small budget, then both selections.
  BatchOptions o;
  o.threads = 2;
  o.robustness.budget = 20;
  o.robustness.polish_budget = 0;
  o.robustness.grid = 2;
  const BatchResult b = run_batch(m, fp, S, o);
  std::vector<double> gamma;
  for (const auto& c : b.candidates) {
    ASSERT_TRUE(usable(c.status)) << c.message;
    gamma.push_back(c.robustness.gamma);
  }
  const SelectionResult rob = robust_selection(S, gamma), gr = greedy_selection(S, gamma);
  EXPECT_EQ(rob.isolation, all);  // the selected set isolates as well as all 67
  EXPECT_EQ(gr.isolation, all);
  EXPECT_LE(gr.selected.size(), rob.selected.size());
  // The most robust candidate is the kinematic a_y = v (beta' + r) residual (f_beta f_r f_ay),
  // free of m, cF, cR; the scan always keeps the first candidate that splits a pair.
  EXPECT_EQ(rob.ranking.front(), 66);
  EXPECT_EQ(rob.selected.front(), 66);
  EXPECT_TRUE(b.candidates[66].robustness.exact);
  const auto cls = isolability_classes(rob.isolation);
  EXPECT_EQ(cls.size(), nf - 1);
}

}  // namespace
}  // namespace fdi

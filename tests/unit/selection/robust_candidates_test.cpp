// Robust LMI filters as selection candidates (robust_candidates.h, fdi select --include robust-lmi).
// On tests/cli/data/plant.toml (x' = -a x + u, y1 = x + f1, y2 = x + f2, a in [0.9, 1.1]) the gamma
// of every robust candidate is recomputed here without the library's series connection or H-inf
// norm: Q(jw) [1/(jw + a); 1/(jw + a); 1] by hand on a frequency grid and a grid of a. It must be
// attained (the selection's gamma is that worst case) and never above the LMI's gamma_guaranteed
// (certified for every a of the box). The candidates are scaled as the nullspace ones (smallest fault
// gain over the signature 1) and ranked with them by gamma; a plant whose SDP fails gives attempts,
// no candidate, and the selection still runs; the work cap refuses before any solve.
#include "fdi/selection/robust_candidates.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include "fdi/core/input_error.h"
#include "fdi/selection/select_study.h"
#include "fdi/synthesis/achievable_signatures.h"

namespace fdi {
namespace {

const Model& small_plant() {
  static const Model m = Model::load(FDI_SOURCE_DIR "/tests/cli/data/plant.toml");
  return m;
}

SelectOptions quick_options() {
  SelectOptions o;
  o.batch.robustness.budget = 40;
  o.batch.robustness.polish_budget = 10;
  o.tune_budget = 0;
  return o;
}

// max over w of |Q(jw) [1/(jw + a); 1/(jw + a); 1]| (one residual row or several: the 2-norm of the
// column), from Q's matrices alone.
double hand_gain(const StateSpace& Q, double a, double peak_hint) {
  std::vector<double> ws{0.0, peak_hint};
  for (int k = 0; k <= 3000; ++k) ws.push_back(std::pow(10.0, -4.0 + 8.0 * k / 3000.0));
  const Index n = Q.order();
  double best = 0.0;
  for (double w : ws) {
    const std::complex<double> s(0.0, w);
    Eigen::VectorXcd v(3);
    v << 1.0 / (s + a), 1.0 / (s + a), 1.0;
    Eigen::VectorXcd r = Q.D().cast<std::complex<double>>() * v;
    if (n > 0) {
      const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - Q.A().cast<std::complex<double>>();
      r += Q.C().cast<std::complex<double>>() * M.partialPivLu().solve(Q.B().cast<std::complex<double>>() * v);
    }
    best = std::max(best, r.norm());
  }
  return best;
}

struct RobustCase {
  FaultPlant fp;
  BatchResult batch;  // nullspace candidates, then the robust ones
  std::size_t nullspace = 0;
  RobustCandidates robust;
};

const RobustCase& plant_case() {
  static const RobustCase c = [] {
    RobustCase k;
    k.fp = selection_plant(small_plant(), {});
    const auto S = achievable_signatures(k.fp).signatures;
    k.batch = run_batch(small_plant(), k.fp, S, quick_options().batch);
    k.nullspace = k.batch.candidates.size();
    const RobustCandidatePlan plan = plan_robust_candidates(small_plant());
    k.robust = robust_lmi_candidates(small_plant(), k.fp, plan, static_cast<Index>(k.nullspace), quick_options().batch);
    for (const auto& x : k.robust.candidates) k.batch.candidates.push_back(x);
    return k;
  }();
  return c;
}

TEST(RobustCandidates, PlanIsAllFaultsThenOnePerFault) {
  const RobustCandidatePlan plan = plan_robust_candidates(small_plant());
  ASSERT_EQ(plan.subsets.size(), 3u);
  EXPECT_EQ(plan.subsets[0], (std::vector<int>{1, 1}));
  EXPECT_EQ(plan.subsets[1], (std::vector<int>{1, 0}));
  EXPECT_EQ(plan.subsets[2], (std::vector<int>{0, 1}));
  EXPECT_GT(plan.work_per_filter, 0.0);
  EXPECT_DOUBLE_EQ(plan.work, 3.0 * plan.work_per_filter);
}

TEST(RobustCandidates, WorkAboveTheCapIsRefusedBeforeAnySolve) {
  RobustCandidateOptions o;
  o.max_work = 100.0;  // below the 3 SDPs of the plant
  try {
    (void)plan_robust_candidates(small_plant(), o);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("parameters"), std::string::npos) << m;
    EXPECT_NE(m.find("3 SDPs"), std::string::npos) << m;
  }
}

TEST(RobustCandidates, GammaIsTheWorstCaseRecomputedByHandAndBelowTheGuarantee) {
  const RobustCase& k = plant_case();
  ASSERT_EQ(k.robust.attempts.size(), 3u);
  // The {f1} and {f2} filters fire on both faults (signature 11, as the all-faults filter): dropped
  // with a note, not candidates (before: candidates scaled over the other fault too, gamma 9).
  ASSERT_EQ(k.robust.candidates.size(), 1u) << k.robust.attempts[1].message;
  EXPECT_EQ(k.robust.attempts[0].candidate, k.robust.candidates[0].index);
  for (std::size_t i = 1; i < 3; ++i) {
    const RobustCandidateAttempt& at = k.robust.attempts[i];
    EXPECT_LT(at.candidate, 0);
    EXPECT_EQ(at.status, Status::no_solution);
    EXPECT_NE(at.message.find("has the all-faults filter's signature"), std::string::npos) << at.message;
    EXPECT_EQ(at.sdp_status, "solved");
  }
  for (const CandidateResult& c : k.robust.candidates) {
    SCOPED_TRACE(c.message);
    ASSERT_TRUE(c.robust_lmi.has_value());
    ASSERT_TRUE(usable(c.status));
    EXPECT_EQ(c.signature, c.generator.signature);
    // Scaled as the nullspace candidates: the smallest gain over the designed faults is 1.
    double gmin = 1e300;
    for (std::size_t j = 0; j < c.signature.size(); ++j)
      if (c.signature[j] && c.robust_lmi->detected[j]) gmin = std::min(gmin, c.generator.fault_gain[j]);
    EXPECT_NEAR(gmin, 1.0, 1e-9);
    const double gamma = c.robustness.gamma, bound = c.robust_lmi->gamma_guaranteed;
    ASSERT_GT(gamma, 0.0);
    EXPECT_LE(gamma, bound);
    double worst = 0.0;
    for (int i = 0; i <= 20; ++i) {
      const double a = 0.9 + 0.2 * i / 20.0;
      const double g = hand_gain(c.generator.Q, a, c.robustness.peak_frequency);
      EXPECT_LE(g, bound) << "a = " << a;  // the LMI's guarantee, at every point of the box
      worst = std::max(worst, g);
    }
    // The selection's gamma is the worst case (attained: the hand sweep is a lower bound of each norm).
    EXPECT_NEAR(worst, gamma, 1e-3 * gamma);
    const double at_max = hand_gain(c.generator.Q, c.robustness.maximiser(0), c.robustness.peak_frequency);
    EXPECT_NEAR(at_max, gamma, 1e-3 * gamma);
  }
}

TEST(RobustCandidates, RankedWithTheNullspaceCandidatesByTheSameGamma) {
  const RobustCase& k = plant_case();
  const SelectStudy st = select_study(small_plant(), k.fp, k.batch, quick_options());
  ASSERT_EQ(st.status, Status::solved) << st.message;
  bool robust_ranked = false;
  for (std::size_t i = 0; i < st.ranking.size(); ++i) {
    const CandidateResult& c = k.batch.candidates[static_cast<std::size_t>(st.ranking[i])];
    robust_ranked = robust_ranked || c.robust_lmi.has_value();
    if (i > 0) {
      EXPECT_LE(k.batch.candidates[static_cast<std::size_t>(st.ranking[i - 1])].robustness.gamma, c.robustness.gamma);
    }
  }
  EXPECT_TRUE(robust_ranked);
  // A robust candidate the study selects keeps the batch's generator (not tuned).
  for (std::size_t s = 0; s < st.selected.size(); ++s) {
    const CandidateResult& c = k.batch.candidates[static_cast<std::size_t>(st.selected[s])];
    if (!c.robust_lmi) continue;
    EXPECT_FALSE(st.tuning[s].tuned);
    EXPECT_TRUE(st.generators[s].Q.D().isApprox(c.generator.Q.D()));
  }
}

TEST(RobustCandidates, FailedSdpIsAnAttemptAndTheSelectionStillRuns) {
  const Model m = Model::load(FDI_SOURCE_DIR "/tests/cli/data/select_robust_unstable.toml");
  const FaultPlant fp = selection_plant(m, {});
  BatchResult b = run_batch(m, fp, achievable_signatures(fp).signatures, quick_options().batch);
  const RobustCandidates rc =
      robust_lmi_candidates(m, fp, plan_robust_candidates(m), static_cast<Index>(b.candidates.size()), quick_options().batch);
  ASSERT_EQ(rc.attempts.size(), 3u);
  EXPECT_TRUE(rc.candidates.empty());
  for (const auto& at : rc.attempts) {
    EXPECT_FALSE(usable(at.status));
    EXPECT_EQ(at.candidate, -1);
    EXPECT_FALSE(at.message.empty());
  }
  const SelectStudy st = select_study(m, fp, b, quick_options());
  EXPECT_EQ(st.status, Status::solved) << st.message;
  EXPECT_FALSE(st.selected.empty());
}

}  // namespace
}  // namespace fdi

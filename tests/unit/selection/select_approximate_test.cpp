// The selection study with approximate candidates (candidate_batch.h BatchOptions::approximate,
// select_study.h rank gap; `fdi select --method approximate`) on the wheel drive of Touati et al.
// (its three measurement errors as w): what must hold whatever the numbers are. Every designed
// candidate's figures are those of its generator measured again (performance.h), the standard ones
// reach their bound with Rw co-inner (gamma_w = 1), the ranking is by descending gap with gamma
// the second key, the selected generators are the batch's (deterministic re-design, not tuned),
// and rank gap goes with approximate candidates only.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fdi/selection/select_study.h"
#include "fdi/synthesis/achievable_signatures.h"
#include "fdi/synthesis/performance.h"

namespace fdi {
namespace {

const Model& wheel_drive() {
  static const Model m = Model::load(FDI_SOURCE_DIR "/designs/wheel_drive/model.toml");
  return m;
}

SelectOptions approximate_options() {
  SelectOptions o;
  o.batch.robustness.budget = 20;
  o.batch.robustness.polish_budget = 0;
  o.batch.robustness.grid = 2;
  o.batch.approximate = true;
  o.rank = SelectRank::gap;
  return o;
}

struct ApproxCase {
  FaultPlant fp;
  std::vector<std::vector<int>> S;
  BatchResult batch;
};

const ApproxCase& approx_case() {
  static const ApproxCase c = [] {
    ApproxCase k;
    k.fp = selection_plant(wheel_drive(), {});
    k.S = achievable_signatures(k.fp).signatures;
    k.batch = run_batch(wheel_drive(), k.fp, k.S, approximate_options().batch);
    return k;
  }();
  return c;
}

bool close_rel(double a, double b, double rel) { return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)); }

TEST(SelectApproximate, CandidateFiguresAreTheMeasuresOfTheirGenerators) {
  const ApproxCase& k = approx_case();
  int designed = 0;
  for (const CandidateResult& c : k.batch.candidates) {
    if (c.order < 0) continue;
    ++designed;
    ASSERT_TRUE(c.figures.has_value()) << "candidate " << c.index + 1;
    const ApproximateFigures& f = *c.figures;
    const PerformanceResult p = generator_performance(k.fp, c.generator.Q, c.signature);
    ASSERT_TRUE(p.stable) << "candidate " << c.index + 1;
    EXPECT_TRUE(close_rel(p.beta, f.beta, 1e-9)) << p.beta << " vs " << f.beta;
    EXPECT_TRUE(close_rel(p.gamma_w, f.gamma_w, 1e-9)) << p.gamma_w << " vs " << f.gamma_w;
    EXPECT_TRUE(close_rel(f.gap, f.beta / f.gamma_w, 1e-12));
    // Exact part: u, d (and the faults outside the signature) do not reach the residual.
    EXPECT_LE(p.exact_u, 1e-9 * p.q_norm);
    EXPECT_LE(p.exact_d, 1e-9 * p.q_norm);
    if (f.kind == "standard" && f.rdim == f.basis_rows) {
      EXPECT_TRUE(close_rel(f.gamma_w, 1.0, 1e-9)) << "Rw co-inner: gamma_w " << f.gamma_w;
      EXPECT_TRUE(close_rel(f.gap, f.gap_bound, 1e-8)) << "candidate " << c.index + 1 << ": gap " << f.gap
                                                       << " below its bound " << f.gap_bound;
    }
  }
  EXPECT_GE(designed, 3);
}

TEST(SelectApproximate, RankedByDescendingGapThenGamma) {
  const ApproxCase& k = approx_case();
  const SelectStudy st = select_study(wheel_drive(), k.fp, k.batch, approximate_options());
  ASSERT_EQ(st.status, Status::solved) << st.message;
  ASSERT_FALSE(st.ranking.empty());
  for (std::size_t r = 1; r < st.ranking.size(); ++r) {
    const CandidateResult& a = k.batch.candidates[static_cast<std::size_t>(st.ranking[r - 1])];
    const CandidateResult& b = k.batch.candidates[static_cast<std::size_t>(st.ranking[r])];
    ASSERT_GE(a.figures->gap, b.figures->gap) << "rank " << r;
    if (a.figures->gap == b.figures->gap) {
      EXPECT_LE(a.robustness.gamma, b.robustness.gamma) << "rank " << r;
    }
  }
  // The selected generators: the batch's filters again (deterministic), untuned, one figure each.
  ASSERT_EQ(st.generators.size(), st.selected.size());
  ASSERT_EQ(st.figures.size(), st.selected.size());
  for (std::size_t s = 0; s < st.selected.size(); ++s) {
    const CandidateResult& c = k.batch.candidates[static_cast<std::size_t>(st.selected[s])];
    EXPECT_EQ(st.generators[s].name, "r" + std::to_string(s + 1));
    EXPECT_EQ(st.generators[s].signature, c.signature);
    EXPECT_FALSE(st.tuning[s].tuned);
    EXPECT_TRUE(close_rel(st.figures[s].gap, c.figures->gap, 1e-12));
    EXPECT_EQ(st.tuning[s].margin_after, st.figures[s].gap);
    const StateSpace& q = st.generators[s].Q;
    EXPECT_EQ(q.order(), c.generator.Q.order());
    EXPECT_LE((q.D() - c.generator.Q.D()).norm(), 1e-12 * (1.0 + c.generator.Q.D().norm()));
  }
}

TEST(SelectApproximate, RankGapGoesWithApproximateCandidatesOnly) {
  const ApproxCase& k = approx_case();
  SelectOptions exact_rank = approximate_options();
  exact_rank.rank = SelectRank::gamma;
  EXPECT_THROW(select_study(wheel_drive(), k.fp, k.batch, exact_rank), std::invalid_argument);
  SelectOptions gap_of_exact = approximate_options();
  gap_of_exact.batch.approximate = false;
  EXPECT_THROW(select_study(wheel_drive(), k.fp, k.batch, gap_of_exact), std::invalid_argument);
  EXPECT_EQ(select_rank_from_string("gap"), SelectRank::gap);
  EXPECT_EQ(to_string(SelectRank::gap), "gap");
}

}  // namespace
}  // namespace fdi

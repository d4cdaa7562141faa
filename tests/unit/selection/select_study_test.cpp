// The selection study (select_study.h) on a small uncertain plant with three sensor faults:
// what must hold whatever the numbers are. The selected set isolates exactly as well as all
// ranked candidates together, the ranking is the one asked for, the generators are the selected
// candidates' (named r1, r2, ...), the study of merged shards is the study of one batch, and the
// numerical failures come back as a status.
#include "fdi/selection/select_study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fdi/selection/isolation_matrix.h"
#include "fdi/synthesis/achievable_signatures.h"

#include "three_sensors.h"

namespace fdi {
namespace {

const Model& plant_model() { return test::three_sensors(); }

SelectOptions small_options() {
  SelectOptions o;
  o.batch.robustness.budget = 30;
  o.batch.robustness.polish_budget = 10;
  o.batch.robustness.grid = 2;
  o.tune_budget = 20;
  return o;
}

struct Case {
  FaultPlant fp;
  std::vector<std::vector<int>> S;
  BatchResult batch;
};

const Case& the_case() {
  static const Case c = [] {
    Case k;
    k.fp = selection_plant(plant_model(), {});
    k.S = achievable_signatures(k.fp).signatures;
    k.batch = run_batch(plant_model(), k.fp, k.S, small_options().batch);
    return k;
  }();
  return c;
}

std::vector<Signature> signatures_of(const BatchResult& b, const std::vector<Index>& idx) {
  std::vector<Signature> r;
  for (Index i : idx) r.push_back(b.candidates[static_cast<std::size_t>(i)].signature);
  return r;
}

TEST(SelectStudy, SelectedSetIsolatesAsWellAsAllRankedCandidates) {
  const Case& k = the_case();
  ASSERT_GE(k.S.size(), 3u);
  const SelectStudy st = select_study(plant_model(), k.fp, k.batch, small_options());
  ASSERT_EQ(st.status, Status::solved) << st.message;
  std::vector<Index> ranked;
  for (const auto& c : k.batch.candidates)
    if (ranked_candidate(c)) ranked.push_back(c.index);
  const std::size_t nf = k.fp.faults.size();
  EXPECT_EQ(st.isolation, isolation_matrix(signatures_of(k.batch, st.selected), nf));
  EXPECT_EQ(st.isolation, isolation_matrix(signatures_of(k.batch, ranked), nf));
  EXPECT_EQ(st.greedy_isolation, st.isolation);
  EXPECT_LE(st.greedy_selected.size(), st.selected.size());
  // The ranking holds every ranked candidate once, by ascending gamma; rank_of inverts it.
  std::vector<Index> sorted = st.ranking;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, ranked);
  for (std::size_t i = 0; i + 1 < st.ranking.size(); ++i) {
    const double g0 = k.batch.candidates[static_cast<std::size_t>(st.ranking[i])].robustness.gamma;
    const double g1 = k.batch.candidates[static_cast<std::size_t>(st.ranking[i + 1])].robustness.gamma;
    if (std::isfinite(g1)) {
      EXPECT_LE(g0, g1);
    }
  }
  for (std::size_t i = 0; i < st.ranking.size(); ++i)
    EXPECT_EQ(st.rank_of[static_cast<std::size_t>(st.ranking[i])], static_cast<Index>(i));
  // Removed candidates are not selected; the isolability classes partition the faults.
  for (Index r : st.removed) EXPECT_EQ(std::count(st.selected.begin(), st.selected.end(), r), 0);
  std::size_t in_classes = 0;
  for (const auto& cl : st.classes) in_classes += cl.size();
  EXPECT_EQ(in_classes, nf);
}

TEST(SelectStudy, GeneratorsAreTheSelectedCandidatesTuned) {
  const Case& k = the_case();
  const SelectStudy st = select_study(plant_model(), k.fp, k.batch, small_options());
  ASSERT_EQ(st.status, Status::solved) << st.message;
  ASSERT_EQ(st.generators.size(), st.selected.size());
  ASSERT_EQ(st.tuning.size(), st.selected.size());
  for (std::size_t s = 0; s < st.selected.size(); ++s) {
    const CandidateResult& c = k.batch.candidates[static_cast<std::size_t>(st.selected[s])];
    const ResidualGenerator& g = st.generators[s];
    EXPECT_EQ(g.name, "r" + std::to_string(s + 1));
    EXPECT_EQ(g.signature, c.signature);
    EXPECT_EQ(g.order(), c.order);
    const SelectTuning& t = st.tuning[s];
    EXPECT_EQ(t.candidate, c.index);
    EXPECT_TRUE(t.tuned);
    EXPECT_EQ(t.gamma_before, c.robustness.gamma);
    EXPECT_GE(t.gamma_after, 0.0);
    // A tuning is kept only when it does not worsen the max/min gain ratio.
    if (t.improved) {
      EXPECT_LE(t.ratio_after, t.ratio_before * (1 + 1e-12));
    } else {
      EXPECT_EQ(t.ratio_after, t.ratio_before);
    }
  }
}

TEST(SelectStudy, NoTuningKeepsTheCandidates) {
  const Case& k = the_case();
  SelectOptions o = small_options();
  o.tune_budget = 0;
  const SelectStudy st = select_study(plant_model(), k.fp, k.batch, o);
  ASSERT_EQ(st.status, Status::solved) << st.message;
  for (std::size_t s = 0; s < st.tuning.size(); ++s) {
    EXPECT_FALSE(st.tuning[s].tuned);
    EXPECT_FALSE(st.tuning[s].improved);
    EXPECT_EQ(st.tuning[s].ratio_after, st.tuning[s].ratio_before);
    const CandidateResult& c = k.batch.candidates[static_cast<std::size_t>(st.selected[s])];
    EXPECT_EQ(st.generators[s].fault_gain, c.generator.fault_gain);
  }
}

TEST(SelectStudy, MarginRankingIsByDescendingMargin) {
  const Case& k = the_case();
  SelectOptions o = small_options();
  o.rank = SelectRank::margin;
  const SelectStudy st = select_study(plant_model(), k.fp, k.batch, o);
  ASSERT_EQ(st.status, Status::solved) << st.message;
  for (std::size_t i = 0; i + 1 < st.ranking.size(); ++i) {
    const double m0 = st.margin[static_cast<std::size_t>(st.ranking[i])];
    const double m1 = st.margin[static_cast<std::size_t>(st.ranking[i + 1])];
    if (!std::isnan(m1)) {
      EXPECT_GE(m0, m1);
    }
  }
  for (const auto& c : k.batch.candidates)
    if (ranked_candidate(c)) {
      EXPECT_EQ(st.margin[static_cast<std::size_t>(c.index)], candidate_margin(c));
    }
  // Ranked by margin, the tuning never lowers the margin.
  for (const SelectTuning& t : st.tuning)
    if (t.improved) {
      EXPECT_GE(t.margin_after, t.margin_before);
    }
}

TEST(SelectStudy, CandidateBlindAtDcIsNotRankedUnlessKept) {
  // Plant a candidate whose DC gain for a fault of its signature is 1e-9 of that column's H-inf
  // gain (dc_blindness.h): not ranked by default, the selection isolating exactly as well as
  // every other ranked candidate together; ranked again with keep_dc_blind.
  const Case& k = the_case();
  const SelectStudy before = select_study(plant_model(), k.fp, k.batch, small_options());
  for (const auto& blind : before.dc_blind) ASSERT_TRUE(blind.empty());  // the plant's own candidates: none blind
  BatchResult b = k.batch;
  Index planted = -1;
  for (auto& c : b.candidates) {
    if (!ranked_candidate(c)) continue;
    for (std::size_t j = 0; j < c.signature.size(); ++j)
      if (c.signature[j]) {
        c.generator.fault_dc_gain[j] = 1e-9 * c.generator.fault_gain[j];
        planted = c.index;
        break;
      }
    if (planted >= 0) break;
  }
  ASSERT_GE(planted, 0);
  const auto p = static_cast<std::size_t>(planted);
  SelectOptions o = small_options();
  const SelectStudy st = select_study(plant_model(), k.fp, b, o);
  ASSERT_EQ(st.status, Status::solved) << st.message;
  EXPECT_EQ(st.dc_blind[p].size(), 1u);
  EXPECT_EQ(st.rank_of[p], -1);
  EXPECT_EQ(std::count(st.selected.begin(), st.selected.end(), planted), 0);
  std::vector<Signature> others;
  for (const auto& c : b.candidates)
    if (ranked_candidate(c) && c.index != planted) others.push_back(c.signature);
  EXPECT_EQ(st.isolation, isolation_matrix(others, k.fp.faults.size()));
  o.keep_dc_blind = true;
  const SelectStudy kept = select_study(plant_model(), k.fp, b, o);
  ASSERT_EQ(kept.status, Status::solved) << kept.message;
  EXPECT_EQ(kept.dc_blind[p].size(), 1u);  // still reported
  EXPECT_GE(kept.rank_of[p], 0);
}

TEST(SelectStudy, MergedShardsGiveTheStudyOfOneBatch) {
  const Case& k = the_case();
  SelectOptions o = small_options();
  BatchResult merged;
  merged.faults = k.fp.faults;
  merged.candidates.resize(k.S.size());
  for (int shard = 1; shard <= 2; ++shard) {
    BatchOptions bo = o.batch;
    bo.shard = shard;
    bo.shards = 2;
    const BatchResult part = run_batch(plant_model(), k.fp, k.S, bo);
    for (const auto& c : part.candidates)
      if (c.computed) merged.candidates[static_cast<std::size_t>(c.index)] = c;
  }
  const SelectStudy one = select_study(plant_model(), k.fp, k.batch, o);
  const SelectStudy two = select_study(plant_model(), k.fp, merged, o);
  ASSERT_EQ(one.status, Status::solved);
  ASSERT_EQ(two.status, Status::solved);
  EXPECT_EQ(one.ranking, two.ranking);
  EXPECT_EQ(one.selected, two.selected);
  EXPECT_EQ(one.isolation, two.isolation);
  ASSERT_EQ(one.generators.size(), two.generators.size());
  for (std::size_t s = 0; s < one.generators.size(); ++s) {
    EXPECT_TRUE(one.generators[s].Q.A() == two.generators[s].Q.A());
    EXPECT_TRUE(one.generators[s].Q.D() == two.generators[s].Q.D());
  }
}

TEST(SelectStudy, NoiseMarginRanksByNu) {
  const Case& k = the_case();
  SelectOptions o = small_options();
  o.rank = SelectRank::noise_margin;
  o.noise.ts = 0.01;
  o.noise.noise_std = {0.01, 0.02, 0.005};
  o.noise.input_peak = {{"u", 1.0}};
  o.noise.fault_size = {0.5, 0.5, 0.5};
  o.noise.fault_unit = {1.0, 1.0, 1.0};
  const SelectStudy st = select_study(plant_model(), k.fp, k.batch, o);
  ASSERT_EQ(st.status, Status::solved) << st.message;
  for (const auto& c : k.batch.candidates) {
    if (!ranked_candidate(c)) continue;
    const auto i = static_cast<std::size_t>(c.index);
    ASSERT_TRUE(st.noise[i].has_value()) << st.noise_error[i];
    EXPECT_EQ(st.margin[i], st.noise[i]->margin.weakest);
    EXPECT_GT(st.noise[i]->noise_std, 0.0);  // every generator reads a noisy output
  }
  for (std::size_t i = 0; i + 1 < st.ranking.size(); ++i)
    EXPECT_GE(st.margin[static_cast<std::size_t>(st.ranking[i])], st.margin[static_cast<std::size_t>(st.ranking[i + 1])]);
}

TEST(SelectStudy, NoNoiseMarginAtAllIsAFailedStatus) {
  const Case& k = the_case();
  SelectOptions o = small_options();
  o.rank = SelectRank::noise_margin;
  o.noise.ts = 0.01;
  o.noise.noise_std = {0.01, 0.01, 0.01};
  o.noise.fault_size = {1, 1, 1};
  o.noise.fault_unit = {1, 1, 1};
  // Every candidate's generator unstable (a pole at +1): infinite noise variance, a numerical
  // outcome of each candidate, so the study fails with the first reason.
  BatchResult unstable = k.batch;
  for (auto& c : unstable.candidates) {
    const StateSpace& Q = c.generator.Q;
    ASSERT_GT(Q.num_inputs(), 0);
    c.generator.Q = StateSpace(Matrix::Identity(1, 1), Matrix::Ones(1, Q.num_inputs()), Matrix::Ones(Q.num_outputs(), 1),
                               Matrix::Zero(Q.num_outputs(), Q.num_inputs()));
  }
  const SelectStudy st = select_study(plant_model(), k.fp, unstable, o);
  EXPECT_EQ(st.status, Status::failed);
  EXPECT_TRUE(st.noise_margin_unavailable);
  EXPECT_NE(st.message.find("no candidate has a noise margin (candidate 1: residual_noise_std: the generator is not stable)"),
            std::string::npos)
      << st.message;
  EXPECT_EQ(st.noise_error[0], "residual_noise_std: the generator is not stable");
  EXPECT_TRUE(st.generators.empty());
  // Misuse of the options is not a numerical outcome: it throws.
  o.noise.ts = 0.0;
  EXPECT_THROW(select_study(plant_model(), k.fp, k.batch, o), std::invalid_argument);
}

TEST(SelectStudy, NothingRankedIsAFailedStatus) {
  const Case& k = the_case();
  BatchResult none = k.batch;
  for (auto& c : none.candidates) c.order = -1;  // as if no candidate could be designed
  const SelectStudy st = select_study(plant_model(), k.fp, none, small_options());
  EXPECT_EQ(st.status, Status::failed);
  EXPECT_FALSE(st.noise_margin_unavailable);
  EXPECT_EQ(st.message, "no candidate could be designed and ranked");
  // A study that was never run does not read solved either.
  EXPECT_EQ(SelectStudy{}.status, Status::failed);
}

TEST(SelectStudy, SelectionPlantChecksTheOutputScales) {
  EXPECT_THROW(selection_plant(plant_model(), {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(selection_plant(plant_model(), {1.0, 0.0, 1.0}), std::invalid_argument);
  const FaultPlant scaled = selection_plant(plant_model(), {2.0, 2.0, 2.0});
  const FaultPlant raw = selection_plant(plant_model(), {});
  EXPECT_EQ(scaled.faults, raw.faults);
  EXPECT_TRUE(scaled.plant.A() == raw.plant.A());  // only the fault columns change
}

TEST(SelectStudy, RankNamesRoundTrip) {
  for (SelectRank r : {SelectRank::gamma, SelectRank::margin, SelectRank::noise_margin})
    EXPECT_EQ(select_rank_from_string(to_string(r)), r);
  EXPECT_FALSE(select_rank_from_string("noise_margin").has_value());
}

TEST(SelectStudy, PoleNote) {
  PoleSpec p;
  EXPECT_EQ(pole_note(p), "");
  p.poles = {Complex(-5, 0), Complex(-6, 1)};
  p.sdeg = -2;
  EXPECT_EQ(pole_note(p), ", poles -5,-6+1j, sdeg -2");
}

}  // namespace
}  // namespace fdi

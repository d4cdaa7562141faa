// Selection and the isolation matrix with partial firing on hand-built signature sets whose
// answers are worked out in the comments (entry (i, j) dies when a residual has j and not i).
#include "fdi/selection/residual_selection.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace fdi {
namespace {

TEST(IsolationMatrix, PartialFiringIsAsymmetric) {
  // r1 = [1 1 0], r2 = [1 0 0]: s1 = (1,1), s2 = (1,0), s3 = (0,0).
  // f1 can be seen as f2 (s2 <= s1), not the reverse; f3 is seen by nothing, so every fault can
  // be taken for it (it stays below threshold), and it for no other.
  const BoolMatrix M = isolation_matrix({{1, 1, 0}, {1, 0, 0}}, 3);
  const BoolMatrix want = {{1, 1, 1}, {0, 1, 1}, {0, 0, 1}};
  EXPECT_EQ(M, want);
  EXPECT_EQ(count_ones(M), 6);
  const auto cls = isolability_classes(M);
  ASSERT_EQ(cls.size(), 3u);  // asymmetric entries do not merge classes
}

TEST(IsolationMatrix, IdenticalColumnsFormAClass) {
  // The seed's disc brake / x-acceleration situation: f2 and f3 enter only together.
  // Rows: [1 0 0], [0 1 1], [1 1 1]: s1 = (1,0,1), s2 = s3 = (0,1,1).
  const BoolMatrix M = isolation_matrix({{1, 0, 0}, {0, 1, 1}, {1, 1, 1}}, 3);
  const BoolMatrix want = {{1, 0, 0}, {0, 1, 1}, {0, 1, 1}};
  EXPECT_EQ(M, want);
  const auto cls = isolability_classes(M);
  ASSERT_EQ(cls.size(), 2u);
  EXPECT_EQ(cls[0], (std::vector<Index>{0}));
  EXPECT_EQ(cls[1], (std::vector<Index>{1, 2}));
}

TEST(IsolationMatrix, EmptySetAndBadRows) {
  const BoolMatrix M = isolation_matrix(std::vector<Signature>{}, 2);
  EXPECT_EQ(M, (BoolMatrix{{1, 1}, {1, 1}}));  // no residual: nothing is told apart
  EXPECT_THROW(isolation_matrix({{1, 0, 1}}, 2), std::invalid_argument);
  EXPECT_THROW(isolation_matrix({{1, 2}}, 2), std::invalid_argument);
}

TEST(Selection, RedundancyRemovalDropsAnEarlyResidual) {
  // By gamma: X = 110 kills (3,1),(3,2); Y = 100 adds (2,1); Z = 010 adds (1,2); W = 001 adds
  // (1,3),(2,3). After the scan X is covered by Y ((3,1)) and Z ((3,2)): removed.
  const std::vector<Signature> S = {{0, 0, 1}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}};  // W X Z Y
  const std::vector<double> g = {0.4, 0.1, 0.3, 0.2};
  const SelectionResult r = robust_selection(S, g);
  EXPECT_EQ(r.ranking, (std::vector<Index>{1, 3, 2, 0}));
  EXPECT_EQ(r.scanned, (std::vector<Index>{1, 3, 2, 0}));
  EXPECT_EQ(r.removed, (std::vector<Index>{1}));
  EXPECT_EQ(r.selected, (std::vector<Index>{3, 2, 0}));
  EXPECT_EQ(r.ones, 3);
}

TEST(Selection, SkipsCandidatesThatAddNothing) {
  // Singletons first isolate everything; the pairs after them add no pair.
  const std::vector<Signature> S = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}};
  const SelectionResult r = robust_selection(S, {0.1, 0.2, 0.3, 5, 6});
  EXPECT_EQ(r.selected, (std::vector<Index>{0, 1, 2}));
  EXPECT_TRUE(r.removed.empty());
  EXPECT_EQ(r.ones, 3);
}

TEST(Selection, GreedyPrefersResidualsThatSplitMore) {
  // 4 faults: the robust singletons (0-3) isolate with 4 residuals; the greedy baseline takes the
  // two-fault residuals, each removing 4 entries: 1100, 0011, then 1010, 0101 (2 each).
  const std::vector<Signature> S = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1},
                                    {1, 1, 0, 0}, {0, 0, 1, 1}, {1, 0, 1, 0}, {0, 1, 0, 1}};
  const std::vector<double> g = {0.1, 0.2, 0.3, 0.4, 5, 6, 7, 8};
  const SelectionResult rob = robust_selection(S, g);
  EXPECT_EQ(rob.selected, (std::vector<Index>{0, 1, 2, 3}));
  const SelectionResult gr = greedy_selection(S, g);
  EXPECT_EQ(gr.scanned, (std::vector<Index>{4, 5, 6, 7}));
  EXPECT_EQ(gr.selected, (std::vector<Index>{4, 5, 6, 7}));
  EXPECT_EQ(gr.ones, 4);
  EXPECT_EQ(rob.isolation, gr.isolation);
}

TEST(Selection, GreedyCanNeedFewerResiduals) {
  // 5 faults. Singletons (gamma 0.1..0.5) isolate all with 5 residuals, so the robust scan takes
  // exactly those. 4 residuals suffice: columns f1..f5 = 1100, 1010, 1001, 0110, 0101 (pairwise
  // incomparable) are the rows 11100, 10011, 01010, 00101 (gamma 5..8); each removes 6 entries
  // against 4 for a singleton, so the greedy baseline takes them.
  const std::vector<Signature> S = {{1, 0, 0, 0, 0}, {0, 1, 0, 0, 0}, {0, 0, 1, 0, 0}, {0, 0, 0, 1, 0},
                                    {0, 0, 0, 0, 1}, {1, 1, 1, 0, 0}, {1, 0, 0, 1, 1}, {0, 1, 0, 1, 0},
                                    {0, 0, 1, 0, 1}};
  const std::vector<double> g = {0.1, 0.2, 0.3, 0.4, 0.5, 5, 6, 7, 8};
  const SelectionResult rob = robust_selection(S, g);
  EXPECT_EQ(rob.selected, (std::vector<Index>{0, 1, 2, 3, 4}));
  EXPECT_EQ(rob.ones, 5);
  const SelectionResult gr = greedy_selection(S, g);
  EXPECT_EQ(gr.selected, (std::vector<Index>{5, 6, 7, 8}));
  EXPECT_EQ(gr.ones, 5);
}

TEST(Selection, RankingPutsNonFiniteLast) {
  EXPECT_EQ(rank_by_gamma({2.0, std::numeric_limits<double>::infinity(), 1.0, 1.0}),
            (std::vector<Index>{2, 3, 0, 1}));
  EXPECT_THROW(robust_selection({{1}}, {1.0, 2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

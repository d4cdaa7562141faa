// Detection margin and the margin-ordered selection on hand-built cases whose answers are
// worked out in the comments.
#include "fdi/selection/detection_margin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fdi/selection/residual_selection.h"

namespace fdi {
namespace {

TEST(DetectionMargin, WeakestFaultOfTheSignature) {
  // DC gains 2, 0.5, 9 (the last decoupled): mu = (1, 0.25, 0) at gamma 2, weakest the second.
  const DetectionMargin m = detection_margin({2.0, 0.5, 9.0}, {1, 1, 0}, 2.0, false);
  EXPECT_DOUBLE_EQ(m.per_fault[0], 1.0);
  EXPECT_DOUBLE_EQ(m.per_fault[1], 0.25);
  EXPECT_DOUBLE_EQ(m.per_fault[2], 0.0);
  EXPECT_DOUBLE_EQ(m.weakest, 0.25);
  EXPECT_EQ(m.weakest_fault, 1);
}

TEST(DetectionMargin, ScaleInvariantExactAndErrors) {
  // Scaling Q scales the gains and gamma alike.
  EXPECT_DOUBLE_EQ(detection_margin({3.0, 1.0}, {1, 1}, 4.0, false).weakest,
                   detection_margin({30.0, 10.0}, {1, 1}, 40.0, false).weakest);
  // No uncertainty reaches it: infinite margin for a fault seen at DC, 0 for one seen only in transients.
  const DetectionMargin e = detection_margin({1.0, 0.0}, {1, 1}, 1e-14, true);
  EXPECT_TRUE(std::isinf(e.per_fault[0]));
  EXPECT_EQ(e.weakest, 0.0);
  EXPECT_EQ(detection_margin({1.0}, {0}, 1.0, false).weakest_fault, -1);
  EXPECT_THROW(detection_margin({1.0}, {1, 0}, 1.0, false), std::invalid_argument);
  EXPECT_THROW(detection_margin({1.0}, {1}, -1.0, false), std::invalid_argument);
}

TEST(MarginSelection, PrefersTheResidualWithRoomOverTheMostRobust) {
  // Faults f1, f2. Candidates: c0 [1 0] gamma 1, margin 0.1; c1 [1 0] gamma 2, margin 5;
  // c2 [0 1] gamma 3, margin 1. By gamma the scan takes c0 then c2 (c1 adds nothing after c0);
  // by margin it takes c1 then c2, and c0 adds nothing.
  const std::vector<Signature> S = {{1, 0}, {1, 0}, {0, 1}};
  const std::vector<double> gamma = {1, 2, 3}, margin = {0.1, 5, 1};
  EXPECT_EQ(robust_selection(S, gamma).selected, (std::vector<Index>{0, 2}));
  const SelectionResult m = margin_selection(S, margin, gamma);
  EXPECT_EQ(m.ranking, (std::vector<Index>{1, 2, 0}));
  EXPECT_EQ(m.selected, (std::vector<Index>{1, 2}));
  EXPECT_EQ(m.isolation, robust_selection(S, gamma).isolation);
}

TEST(MarginSelection, TiesByGammaNanLastAndBadRankings) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  // c0 and c2 tie at +inf (exact residuals): the smaller gamma first; NaN (not designed) last.
  EXPECT_EQ(rank_by_margin({inf, nan, inf, 2.0}, {0.5, 0.1, 0.2, 1.0}), (std::vector<Index>{2, 0, 3, 1}));
  EXPECT_THROW(rank_by_margin({1.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(ranked_selection({{1, 0}, {0, 1}}, {0, 0}), std::invalid_argument);
  EXPECT_THROW(ranked_selection({{1, 0}, {0, 1}}, {0}), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

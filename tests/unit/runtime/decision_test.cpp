// Signature, decision and events: exact match, Hamming indicators (IAR
// winding-process paper, c. 1998), hold time, latching, isolation delay.
#include <gtest/gtest.h>

#include <cmath>

#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/events.h"
#include "runtime_test_util.h"

namespace fdi::runtime {
namespace {

using test::table_design;

// The winding paper's Table 2: rows T1, Omega2, T3, u1, u2, u3; columns Es1..Es5.
const std::vector<std::string> kWindingFaults = {"T1", "Omega2", "T3", "u1", "u2", "u3"};
const std::vector<std::vector<int>> kTable2 = {
    {1, 0, 0, 1, 0}, {1, 1, 1, 0, 0}, {0, 0, 1, 0, 1}, {1, 0, 0, 1, 0}, {0, 1, 0, 1, 1}, {0, 0, 1, 0, 1}};

// Structure row h (one residual generator per estimation set) = column h of the table.
std::vector<std::vector<std::uint8_t>> structure_of(const std::vector<std::vector<int>>& table, std::size_t sets) {
  std::vector<std::vector<std::uint8_t>> s(sets, std::vector<std::uint8_t>(table.size()));
  for (std::size_t n = 0; n < table.size(); ++n)
    for (std::size_t h = 0; h < sets; ++h) s[h][n] = static_cast<std::uint8_t>(table[n][h]);
  return s;
}

TEST(Decision, HammingIndicatorsOfWindingTable2) {
  Design d = table_design(structure_of(kTable2, 5), kWindingFaults);
  d.decision.method = DecisionMethod::hamming;
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  const double U[5] = {1, 1, 1, 0, 0};  // an Omega2 fault: sets Es1, Es2, Es3 disturbed
  const auto& out = ev->step(0.0, U);
  const double F[6] = {0.4, 1.0, 0.4, 0.4, 0.2, 0.4};
  const double Fm[6] = {0.5, 1.0, 0.5, 0.5, 1.0 / 3.0, 0.5};
  for (int n = 0; n < 6; ++n) {
    EXPECT_NEAR(out.indicator[n], F[n], 1e-15) << kWindingFaults[n];
    EXPECT_NEAR(out.multi_indicator[n], Fm[n], 1e-15) << kWindingFaults[n];
    EXPECT_EQ(out.candidate[n], n == 1) << kWindingFaults[n];
  }
  EXPECT_TRUE(out.detected);
  EXPECT_TRUE(out.isolated);
  EXPECT_EQ(out.n_candidates, 1u);
  EXPECT_EQ(out.events, FDI_EVENT_DETECTED | FDI_EVENT_ISOLATED);
}

TEST(Decision, HammingIndicatorsOfWindingTable1) {
  Design d = table_design(structure_of(kTable2, 3), kWindingFaults);  // Es1..Es3 = Table 1
  d.decision.method = DecisionMethod::hamming;
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  const double U[3] = {1, 1, 1};
  const auto& out = ev->step(0.0, U);
  for (int n = 0; n < 6; ++n) {
    EXPECT_NEAR(out.indicator[n], n == 1 ? 1.0 : 1.0 / 3.0, 1e-15) << kWindingFaults[n];
    EXPECT_NEAR(out.multi_indicator[n], 1.0, 1e-15) << kWindingFaults[n];  // "not isolable"
  }
  EXPECT_EQ(out.n_candidates, 1u);
  EXPECT_EQ(out.candidate[1], 1);
}

TEST(Decision, IndistinguishableFaultsAreIsolatedTogether) {
  // T1 and u1 have identical signatures in Table 2: an exact match names both.
  Design d = table_design(structure_of(kTable2, 5), kWindingFaults);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  EventLog log(cd.desc());
  const double none[5] = {0, 0, 0, 0, 0}, t1[5] = {1, 0, 0, 1, 0};
  log.add(ev->step(0.0, none));
  const auto& out = ev->step(0.1, t1);
  log.add(out);
  EXPECT_EQ(out.n_candidates, 2u);
  EXPECT_EQ(out.candidate[0], 1);
  EXPECT_EQ(out.candidate[3], 1);
  ASSERT_EQ(log.events().size(), 2u);
  EXPECT_EQ(log.events()[1].kind, "isolated");
  EXPECT_EQ(log.events()[1].faults, (std::vector<std::string>{"T1", "u1"}));
  EXPECT_EQ(log.to_json(),
            "{\"events\": [{\"time\": 0.10000000000000001, \"kind\": \"detected\"}, {\"time\": "
            "0.10000000000000001, \"kind\": \"isolated\", \"faults\": [\"T1\", \"u1\"]}]}");
}

TEST(Decision, ExactMatchOrUnknownSignature) {
  Design d = table_design(structure_of(kTable2, 5), kWindingFaults);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  const double partial[5] = {1, 1, 0, 0, 0};  // matches no column
  const auto& out = ev->step(0.0, partial);
  EXPECT_TRUE(out.detected);
  EXPECT_FALSE(out.isolated);
  EXPECT_EQ(out.n_candidates, 0u);
  EXPECT_EQ(out.events, FDI_EVENT_DETECTED);
  const double omega[5] = {1, 1, 1, 0, 0};
  const auto& o2 = ev->step(0.1, omega);
  EXPECT_EQ(o2.events, FDI_EVENT_ISOLATED);
  EXPECT_EQ(o2.isolated_set[1], 1);
}

TEST(Decision, RowsWithoutThresholdNeverFireAndAreLeftOut) {
  Design d = table_design(structure_of(kTable2, 5), kWindingFaults);
  d.generators[4].threshold.reset();  // Es5 not thresholded yet: the decision uses Es1..Es4
  d.decision.method = DecisionMethod::hamming;
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  const double U[5] = {1, 1, 1, 0, 1};
  const auto& out = ev->step(0.0, U);
  EXPECT_EQ(out.bit[4], 0);
  EXPECT_EQ(out.value[4], 1.0);  // still evaluated
  EXPECT_NEAR(out.indicator[1], 1.0, 1e-15);          // over 4 rows: Omega2 = (1,1,1,0)
  EXPECT_NEAR(out.indicator[4], 1.0 - 3.0 / 4.0, 1e-15);  // u2 = (0,1,0,1)
}

TEST(Decision, HoldTimeKeepsBitsThenClears) {
  Design d = table_design({{1}}, {"f"}, 0.01);
  d.decision.hold_time = 0.05;  // 5 samples
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  EventLog log(cd.desc());
  for (int k = 0; k < 20; ++k) {
    const double y = (k == 3 || k == 4) ? 1.0 : 0.0;
    const auto& out = ev->step(k * 0.01, &y);
    log.add(out);
    EXPECT_EQ(out.raw_bit[0], (k == 3 || k == 4) ? 1 : 0) << k;
    EXPECT_EQ(out.bit[0], (k >= 3 && k <= 9) ? 1 : 0) << k;  // last raw bit at 4, held 5 samples
  }
  ASSERT_EQ(log.events().size(), 3u);
  EXPECT_EQ(log.events()[0].kind, "detected");
  EXPECT_DOUBLE_EQ(log.events()[0].time, 0.03);
  EXPECT_EQ(log.events()[1].kind, "isolated");
  EXPECT_EQ(log.events()[2].kind, "cleared");
  EXPECT_DOUBLE_EQ(log.events()[2].time, 0.10);
}

TEST(Decision, LatchHoldsUntilReset) {
  Design d = table_design(structure_of(kTable2, 5), kWindingFaults);
  d.decision.latch = true;
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  const double a[5] = {1, 0, 0, 1, 0}, b[5] = {0, 0, 0, 0, 0};
  ev->step(0.0, a);
  for (int k = 1; k < 100; ++k) {
    const auto& out = ev->step(0.1 * k, b);
    ASSERT_TRUE(out.detected);
    ASSERT_TRUE(out.isolated);
    ASSERT_EQ(out.events, 0u);
    ASSERT_EQ(out.bit[0] + out.bit[3], 2);
  }
  ev->reset();
  const auto& out = ev->step(0.0, b);
  EXPECT_FALSE(out.detected);
  EXPECT_EQ(out.bit[0], 0);
}

TEST(Decision, IsolationDelayRequiresAStableCandidateSet) {
  Design d = table_design(structure_of(kTable2, 5), kWindingFaults, 0.1);
  d.decision.isolation_delay = 0.2;  // the candidate set must persist 2 more samples
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());
  // Residual Es1 fires first, then Es4: the first partial signature matches no fault; the full
  // one is T1/u1 and is isolated 2 samples after it appears.
  const double s0[5] = {1, 0, 0, 0, 0}, s1[5] = {1, 0, 0, 1, 0};
  EXPECT_EQ(ev->step(0.0, s0).events, FDI_EVENT_DETECTED);
  EXPECT_EQ(ev->step(0.1, s1).events, 0u);
  EXPECT_EQ(ev->step(0.2, s1).events, 0u);
  const auto& out = ev->step(0.3, s1);
  EXPECT_EQ(out.events, FDI_EVENT_ISOLATED);
  EXPECT_EQ(out.isolated_set[0] + out.isolated_set[3], 2);
  EXPECT_EQ(ev->step(0.4, s1).events, 0u);  // reported once
}

}  // namespace
}  // namespace fdi::runtime

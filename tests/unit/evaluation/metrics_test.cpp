// Metrics on hand-made decision timelines whose answers are known: detection delay, missed
// detections, false alarms and their rate, the confusion matrix with isolability classes, and
// sets held over from an earlier episode not counted again.
#include "fdi/evaluation/metrics.h"

#include <gtest/gtest.h>

namespace fdi {
namespace {

// 0 .. 10 s at 0.1 s; `alarm` and `iso` give [from, to) intervals of samples.
LabelledRun timeline(std::vector<FaultLabel> labels, std::vector<std::pair<int, int>> alarm,
                     std::vector<std::tuple<int, int, std::vector<int>>> iso) {
  LabelledRun r;
  r.labels = std::move(labels);
  const Index N = 101;
  r.time = Vector::LinSpaced(N, 0.0, 10.0);
  r.detected.assign(N, 0);
  r.isolated.assign(N, 0);
  r.isolated_set = Matrix::Zero(N, 3);
  for (auto [a, b] : alarm)
    for (int k = a; k < b; ++k) r.detected[static_cast<std::size_t>(k)] = 1;
  for (auto& [a, b, set] : iso)
    for (int k = a; k < b; ++k) {
      r.isolated[static_cast<std::size_t>(k)] = 1;
      for (int f : set) r.isolated_set(k, f) = 1;
    }
  return r;
}

TEST(Metrics, DelaysMissesFalseAlarmsAndConfusion) {
  const std::vector<std::string> faults = {"fa", "fb", "fc"};
  std::vector<LabelledRun> runs;
  // Run 0: fa on [2, 4] detected at 2.3, isolated {fa} at 2.5; a false alarm at 7.0.
  runs.push_back(timeline({{"fa", 2.0, 4.0}}, {{23, 41}, {70, 72}}, {{25, 41, {0}}}));
  // Run 1: fb on [1, 2] detected at 1.5, isolated as the class {fb, fc} at 1.8.
  runs.push_back(timeline({{"fb", 1.0, 2.0}}, {{15, 25}}, {{18, 25, {1, 2}}}));
  // Run 2: fc on [5, 6] missed.
  runs.push_back(timeline({{"fc", 5.0, 6.0}}, {}, {}));
  // Run 3: fa on [1, 2] isolated as fb, then fc on [3, 4] while the alarm and the set {fb} are
  // still held: the held set is not fc's isolation.
  runs.push_back(timeline({{"fa", 1.0, 2.0}, {"fc", 3.0, 4.0}}, {{10, 45}}, {{12, 45, {1}}}));
  const Metrics m = evaluate_runs(faults, runs);
  EXPECT_EQ(m.labels, 5u);
  EXPECT_EQ(m.detected, 4u);
  EXPECT_EQ(m.missed, 1u);
  EXPECT_NEAR(m.outcomes[0].delay, 0.3, 1e-12);
  EXPECT_NEAR(m.outcomes[0].isolation_delay, 0.5, 1e-12);
  EXPECT_TRUE(m.outcomes[0].exact);
  EXPECT_TRUE(m.outcomes[1].correct);
  EXPECT_FALSE(m.outcomes[1].exact);
  EXPECT_FALSE(m.outcomes[2].detected);
  EXPECT_FALSE(m.outcomes[3].correct);
  EXPECT_EQ(m.outcomes[4].delay, 0.0);  // the alarm was already on
  EXPECT_TRUE(m.outcomes[4].isolated.empty());
  EXPECT_NEAR(m.mean_delay, (0.3 + 0.5 + 0.0 + 0.0) / 4, 1e-12);
  EXPECT_NEAR(m.max_delay, 0.5, 1e-12);
  EXPECT_EQ(m.correct, 2u);
  EXPECT_EQ(m.exact, 1u);
  // Confusion: rows fa, fb, fc; columns fa, fb, fc, none.
  const std::vector<std::vector<std::size_t>> expect = {{1, 1, 0, 0}, {0, 1, 1, 0}, {0, 0, 0, 2}};
  EXPECT_EQ(m.confusion, expect);
  // False alarms: the one of run 0; the alarm of run 3 outside [3, 4] after 4 s (4.1..4.4) is
  // not an onset. Fault-free time: 10 s per run minus the windows (the last sample adds none).
  EXPECT_EQ(m.false_alarms, 1u);
  EXPECT_EQ(m.false_alarm_runs, 1u);
  EXPECT_NEAR(m.fault_free_time, 4 * 10.0 - (2.0 + 1.0 + 1.0 + 2.0) - 0.4, 0.25);
  EXPECT_NEAR(m.false_alarm_rate, 1.0 / m.fault_free_time, 1e-15);
}

TEST(Metrics, GraceExtendsTheWindow) {
  const std::vector<std::string> faults = {"fa", "fb", "fc"};
  const std::vector<LabelledRun> runs = {timeline({{"fa", 2.0, 3.0}}, {{32, 40}}, {{34, 40, {0}}})};
  EXPECT_EQ(evaluate_runs(faults, runs).missed, 1u);
  EXPECT_EQ(evaluate_runs(faults, runs).false_alarms, 1u);
  MetricsOptions o;
  o.grace = 0.5;
  const Metrics m = evaluate_runs(faults, runs, o);
  EXPECT_EQ(m.missed, 0u);
  EXPECT_EQ(m.false_alarms, 0u);
  EXPECT_TRUE(m.outcomes[0].exact);
}

TEST(Metrics, Misuse) {
  const std::vector<std::string> faults = {"fa", "fb", "fc"};
  EXPECT_THROW(evaluate_runs(faults, {timeline({{"fz", 1.0, 2.0}}, {}, {})}), std::invalid_argument);
  LabelledRun bad = timeline({}, {}, {});
  bad.detected.pop_back();
  EXPECT_THROW(evaluate_runs(faults, {bad}), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

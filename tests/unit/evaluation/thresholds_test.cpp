// Thresholds: the same for 1 and 2 threads (bit for bit), each equal to margin x the largest
// value that an independent replay of the same fault-free runs gives, and the same from logs.
#include "fdi/evaluation/thresholds.h"

#include <gtest/gtest.h>

#include "fdi/core/input_error.h"
#include "fdi/evaluation/replay.h"
#include "fdi/evaluation/simulation.h"
#include "hand_designs.h"

namespace fdi {
namespace {

const std::string kThresholdDesigns = std::string(FDI_SOURCE_DIR "/designs/");

struct Bench {
  Model model = Model::load(kThresholdDesigns + "vehicle/model.toml");
  Scenario scenario = load_scenario(kThresholdDesigns + "vehicle/scenario_faultfree.toml");
  DesignSpec design;
  Bench() {
    ExportOptions ex;
    ex.ts = 0.01;
    design = discretize_design(test::vehicle_design(model), ex);
  }
};

TEST(Thresholds, DeterministicForOneAndTwoThreads) {
  const Bench s;
  ThresholdOptions o;
  o.runs = 12;
  o.margin = 1.25;
  o.threads = 1;
  const ThresholdResult one = monte_carlo_thresholds(s.design, s.model, s.scenario, o);
  o.threads = 2;
  std::size_t calls = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_LE(done, total);
  };
  const ThresholdResult two = monte_carlo_thresholds(s.design, s.model, s.scenario, o);
  EXPECT_EQ(calls, 12u);
  EXPECT_EQ(one.peak, two.peak);
  EXPECT_EQ(one.thresholds, two.thresholds);
  EXPECT_EQ(one.peak_run, two.peak_run);
  EXPECT_EQ(one.peak_time, two.peak_time);
  EXPECT_EQ(one.seed, s.scenario.seed);

  // Independently: replay each run (same seeds) and take the maxima.
  const auto compiled = compile_design(s.design);
  std::vector<double> peak(one.rows.size(), 0.0);
  for (std::uint64_t r = 0; r < 12; ++r) {
    ScenarioRunOptions so;
    so.faults = false;
    so.parameters = ParameterChoice::random;
    so.seed = run_seed(s.scenario.seed, r);
    ReplayOptions ro;
    ro.trace = true;
    const ReplayResult res = replay(*compiled, simulate_scenario(s.model, s.scenario, so).log, ro);
    for (std::size_t h = 0; h < peak.size(); ++h) peak[h] = std::max(peak[h], res.trace.value.col(static_cast<Index>(h)).maxCoeff());
  }
  EXPECT_EQ(peak, one.peak);
  for (std::size_t h = 0; h < peak.size(); ++h) EXPECT_DOUBLE_EQ(one.thresholds[h], 1.25 * peak[h]);

  const DesignSpec with = apply_thresholds(s.design, one);
  for (std::size_t h = 0; h < with.generators.size(); ++h) EXPECT_EQ(with.generators[h].threshold, one.thresholds[h]);
}

TEST(Thresholds, FromLogsEqualsTheMonteCarloOfTheSameRuns) {
  const Bench s;
  std::vector<Log> logs;
  for (std::uint64_t r = 0; r < 3; ++r) {
    ScenarioRunOptions so;
    so.faults = false;
    so.parameters = ParameterChoice::random;
    so.seed = run_seed(s.scenario.seed, r);
    logs.push_back(simulate_scenario(s.model, s.scenario, so).log);
  }
  ThresholdOptions o;
  o.runs = 3;
  const ThresholdResult mc = monte_carlo_thresholds(s.design, s.model, s.scenario, o);
  const ThresholdResult fl = log_thresholds(s.design, logs, o);
  EXPECT_EQ(mc.peak, fl.peak);
  EXPECT_EQ(fl.runs, 3u);
}

TEST(Thresholds, SkipLeavesOutTheStart) {
  const Bench s;
  ThresholdOptions o;
  o.runs = 2;
  const ThresholdResult all = monte_carlo_thresholds(s.design, s.model, s.scenario, o);
  o.skip = 14.0;  // only the last second, where the inputs are zero
  const ThresholdResult tail = monte_carlo_thresholds(s.design, s.model, s.scenario, o);
  for (std::size_t h = 0; h < all.peak.size(); ++h) {
    EXPECT_LE(tail.peak[h], all.peak[h]);
    EXPECT_GE(tail.peak_time[h], 14.0);
  }
}

TEST(Thresholds, MisuseAndMismatch) {
  const Bench s;
  ThresholdOptions o;
  o.margin = 0.9;
  EXPECT_THROW(monte_carlo_thresholds(s.design, s.model, s.scenario, o), std::invalid_argument);
  o = {};
  o.runs = 0;
  EXPECT_THROW(monte_carlo_thresholds(s.design, s.model, s.scenario, o), std::invalid_argument);
  // A scenario at another sample time than the design's.
  Scenario other = s.scenario;
  other.ts = 0.02;
  o = {};
  o.runs = 1;
  EXPECT_THROW(monte_carlo_thresholds(s.design, s.model, other, o), InputError);
  // A row that never leaves zero is reported.
  DesignSpec dead = test::vehicle_design(s.model);
  const Signals inputs = dead.generators[0].system.inputs();
  dead.generators[0].system = StateSpace::gain(Matrix::Zero(1, 8), 0.01);
  dead.generators[0].system.set_inputs(inputs);
  ExportOptions keep;
  keep.ts = 0.01;
  keep.drop_unused_inputs = false;
  const ThresholdResult z = monte_carlo_thresholds(discretize_design(dead, keep), s.model, s.scenario, o);
  EXPECT_EQ(z.status, Status::solved_inaccurate);
  EXPECT_NE(z.message.find("r_kin"), std::string::npos);
}

}  // namespace
}  // namespace fdi

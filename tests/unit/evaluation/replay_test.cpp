// Replay on a hand-built design whose events are known, and the bad logs: missing columns,
// wrong sample time, irregular steps, NaN cells (missing samples, flagged), truncated files,
// non-numeric cells, time not increasing. Also the log CSV round trip.
#include "fdi/evaluation/replay.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fdi/core/input_error.h"

namespace fdi {
namespace {

// r1 = y1 - u (signature [1 0]), r2 = y2 - u ([0 1]), thresholds 0.5, ts = 0.1.
DesignSpec two_sensor_design() {
  DesignSpec d;
  d.outputs = {{"y1", "y", "V"}, {"y2", "y", "V"}};
  d.controls = {{"u", "u", "V"}};
  d.faults = {"f1", "f2"};
  for (int i = 0; i < 2; ++i) {
    ResidualGeneratorSpec g;
    g.name = i == 0 ? "r1" : "r2";
    g.signature = {i == 0, i == 1};
    Matrix D(1, 2);
    D << 1, -1;
    g.system = StateSpace::gain(D, 0.1);
    g.system.set_inputs({d.outputs[static_cast<std::size_t>(i)], d.controls[0]});
    g.threshold = 0.5;
    d.generators.push_back(std::move(g));
  }
  return d;
}

// u = 1; y1 = u + f1 with f1 = 1 on [1, 2] s; y2 = u + f2 with f2 = 2 on [3, 3.5] s; 0..5 s.
std::string log_text(double ts = 0.1, int skip_row = -1, bool nan_row = false) {
  std::string s = "time,u,y2,y1,extra\n";  // any column order, extra columns ignored
  for (int k = 0; k * ts <= 5.0 + 1e-9; ++k) {
    if (k == skip_row) continue;
    const double t = k * ts;
    const double f1 = (t >= 1.0 - 1e-9 && t <= 2.0 + 1e-9) ? 1.0 : 0.0;
    const double f2 = (t >= 3.0 - 1e-9 && t <= 3.5 + 1e-9) ? 2.0 : 0.0;
    char b[128];
    if (nan_row && k == 42)
      std::snprintf(b, sizeof b, "%.10g,1,nan,,7\n", t);
    else
      std::snprintf(b, sizeof b, "%.10g,1,%.10g,%.10g,7\n", t, 1 + f2, 1 + f1);
    s += b;
  }
  return s;
}

using Events = std::vector<runtime::Event>;

TEST(Replay, EventsOfAHandBuiltDesign) {
  const auto design = compile_design(two_sensor_design());
  ReplayOptions opt;
  opt.trace = true;
  const ReplayResult r = replay(*design, parse_log(log_text(), "log.csv"), opt);
  EXPECT_EQ(r.samples, 51);
  EXPECT_EQ(r.missing_samples, 0);
  const Events expect = {{1.0, "detected", {}}, {1.0, "isolated", {"f1"}}, {2.1, "cleared", {}},
                         {3.0, "detected", {}}, {3.0, "isolated", {"f2"}}, {3.6, "cleared", {}}};
  ASSERT_EQ(r.events.size(), expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    EXPECT_NEAR(r.events[i].time, expect[i].time, 1e-12) << i;
    EXPECT_EQ(r.events[i].kind, expect[i].kind) << i;
    EXPECT_EQ(r.events[i].faults, expect[i].faults) << i;
  }
  EXPECT_EQ(r.rows, (std::vector<std::string>{"r1", "r2"}));
  EXPECT_EQ(r.trace.residual(15, 0), 1.0);
  EXPECT_EQ(r.trace.residual(15, 1), 0.0);
  EXPECT_EQ(r.trace.detected[15], 1);
  EXPECT_EQ(r.trace.isolated_set(15, 0), 1.0);
  // The per-sample CSV of fdi replay -o.
  const Log out = r.trace_log();
  EXPECT_EQ(out.names, (std::vector<std::string>{"r1", "r2", "J_r1", "threshold_r1", "bit_r1", "J_r2", "threshold_r2",
                                                 "bit_r2", "detected", "isolated", "iso_f1", "iso_f2", "flags"}));
  EXPECT_EQ(out.values(15, out.column("threshold_r1")), 0.5);
  const Log back = parse_log(log_csv(out), "out.csv");
  EXPECT_EQ(back.values, out.values);
}

TEST(Replay, NanCellsAreMissingSamplesFlaggedNotFatal) {
  const auto design = compile_design(two_sensor_design());
  ReplayOptions opt;
  opt.trace = true;
  const ReplayResult r = replay(*design, parse_log(log_text(0.1, -1, true), "log.csv"), opt);
  EXPECT_EQ(r.missing_samples, 1);
  EXPECT_EQ(r.invalid_samples, 1);
  EXPECT_TRUE(r.trace.flags[42] & FDI_FLAG_MISSING);
  EXPECT_FALSE(r.trace.flags[43] & FDI_FLAG_MISSING);
  EXPECT_EQ(r.events.size(), 6u);  // the evaluator recovers: same events
}

void expect_input_error(const std::function<void()>& f, const std::string& key, const std::string& problem) {
  try {
    f();
    ADD_FAILURE() << "accepted; expected " << key << ": " << problem;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "log.csv");
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
  }
}

TEST(Replay, BadLogs) {
  const auto design = compile_design(two_sensor_design());
  auto run = [&](const std::string& text, bool resample = false) {
    ReplayOptions o;
    o.resample = resample;
    return replay(*design, parse_log(text, "log.csv"), o);
  };
  // Missing column.
  std::string no_y2 = log_text();
  for (std::size_t p = no_y2.find(",y2"); p != std::string::npos; p = std::string::npos) no_y2.replace(p, 3, ",q2");
  expect_input_error([&] { run(no_y2); }, "line 1", "missing column \"y2\" that the design reads");
  // Wrong sample time, rejected unless resampled.
  expect_input_error([&] { run(log_text(0.2)); }, "time", "sample time 0.2 s differs from the design's 0.1 s");
  const ReplayResult rs = run(log_text(0.2), true);
  EXPECT_TRUE(rs.resampled);
  EXPECT_EQ(rs.samples, 51);
  EXPECT_EQ(rs.events.front().kind, "detected");
  // A gap (a dropped row) is an irregular step.
  expect_input_error([&] { run(log_text(0.1, 20)); }, "time, row 21", "time step 0.2 s");
  EXPECT_NO_THROW(run(log_text(0.1, 20), true));
  // Truncated file: the last line cut short.
  std::string cut = log_text();
  cut.resize(cut.size() - 6);
  expect_input_error([&] { run(cut); }, "line 52", "the file is truncated");
  // Non-numeric cell.
  std::string word = log_text();
  word.replace(word.find("\n0.3,1,") + 7, 1, "x");
  expect_input_error([&] { run(word); }, "line 5, column \"y2\"", "not a number");
  // Time not increasing, time not first, no rows.
  expect_input_error([&] { parse_log("time,y1\n0,1\n0,2\n", "log.csv"); }, "line 3, column \"time\"", "time must increase");
  expect_input_error([&] { parse_log("y1,time\n0,1\n", "log.csv"); }, "line 1", "first column must be \"time\"");
  expect_input_error([&] { parse_log("", "log.csv"); }, "line 1", "empty");
  expect_input_error([&] { parse_log("time,y1,y1\n0,1,1\n", "log.csv"); }, "line 1", "appears twice");
  expect_input_error([&] { run("time,u,y1,y2\n"); }, "line 2", "no samples");
}

TEST(Replay, TheToleranceOfTheSampleTimeIsAnOption) {
  const auto design = compile_design(two_sensor_design());
  const Log log = parse_log(log_text(0.1002), "log.csv");  // 0.2 % slow
  EXPECT_THROW(replay(*design, log), InputError);
  ReplayOptions o;
  o.ts_tolerance = 0.005;
  EXPECT_NO_THROW(replay(*design, log, o));
}

}  // namespace
}  // namespace fdi

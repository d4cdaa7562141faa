// The derived options of fdi pipeline (pipeline_defaults.h) on plants whose answers are known in
// closed form: output peaks of first-order lags driven by a constant input (exact under ZOH at the
// samples), the pole rule -5/T and its ts limit, and DC fault gains of hand-built generators
// (a static gain, a washout s/(s+1) that is blind at DC, a sensor difference).
#include "fdi/evaluation/pipeline_defaults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fdi/core/input_error.h"
#include "fdi/model/model_file.h"

namespace fdi {
namespace {

// x1' = -x1 + u, x2' = -2 x2 + 3 u; y1 = x1, y2 = x2 (unit m), y3 = f3 only (unit given per test).
Model plant(const std::string& y3_unit) {
  return Model::parse(R"toml(
format  = "fdi-model/1"
name    = "pipeline defaults test plant"
states  = ["x1", "x2"]
outputs = ["y1", "y2", "y3"]
[inputs]
u = ["u"]
f = ["f1", "f3"]
[matrices]
A  = [[-1, 0], [0, -2]]
Bu = [[1], [3]]
C  = [[1, 0], [0, 1], [0, 0]]
Df = [[1, 0], [0, 0], [0, 1]]
[units]
y1 = "m"
y2 = "m"
y3 = ")toml" + y3_unit + "\"\n",
                      "plant.toml");
}

// u = 1 over 20 s at ts = 0.01; f1 a step over [2, 3] (T = 1 s), f3 a ramp rising over 4 s.
const char* kScenario = R"toml(
format   = "fdi-scenario/1"
duration = 20.0
ts       = 0.01
seed     = 1
[inputs]
u = "1"
[[faults]]
name  = "f1"
shape = "step"
size  = 0.5
start = 2.0
end   = 3.0
[noise]
y1 = 0.01
[[faults]]
name  = "f3"
shape = "ramp"
size  = 1.0
start = 5.0
end   = 9.0
)toml";

TEST(PipelineDefaults, OutputScalesArePeaksOfNormalOperationAndAnOutputAtRestTakesItsUnitsPeak) {
  const Model m = plant("m");
  const Scenario s = parse_scenario(kScenario, "s.toml");
  check_scenario(s, m);
  const PipelineDefaults d = pipeline_defaults(m, s);
  ASSERT_EQ(d.output_scale.size(), 3u);
  // y1(t) = 1 - e^{-t}, y2(t) = 1.5 (1 - e^{-2t}) (no fault, no noise, nominal): peaks at t = 20.
  EXPECT_NEAR(d.output_scale[0], 1.0 - std::exp(-20.0), 1e-12);
  EXPECT_NEAR(d.output_scale[1], 1.5 * (1.0 - std::exp(-40.0)), 1e-12);
  EXPECT_EQ(d.output_scale[2], d.output_scale[1]);  // y3 at rest: the largest peak in metres
  EXPECT_EQ(d.scale_from[2], "y2");
  EXPECT_EQ(d.scale_from[0], "peak");
  // No active output in volts: the faults are not normalised.
  const Model mv = plant("V");
  EXPECT_TRUE(pipeline_defaults(mv, s).output_scale.empty());
}

TEST(PipelineDefaults, PolesSettleWithinTheShortestEpisodeAndTheDecisionTimesFollowThem) {
  const Model m = plant("m");
  const Scenario s = parse_scenario(kScenario, "s.toml");
  const PipelineDefaults d = pipeline_defaults(m, s);
  EXPECT_DOUBLE_EQ(d.fault_time_scale, 1.0);
  EXPECT_EQ(d.time_scale_from, "f1");
  EXPECT_FALSE(d.step_faults);  // f3 is a ramp
  // The defining property: a residual mode decays to <= 1 % within one episode T.
  EXPECT_LE(std::exp(d.pole * d.fault_time_scale), 0.01 * (1 + 1e-12));
  EXPECT_DOUBLE_EQ(d.sdeg, -5.0);
  EXPECT_DOUBLE_EQ(d.filter_gamma, 3.0);
  EXPECT_DOUBLE_EQ(d.hold, 0.2);
  EXPECT_DOUBLE_EQ(d.isolation_delay, 0.4);
  // Every derived option is listed with a reason.
  for (const DerivedOption& o : d.options) EXPECT_FALSE(o.why.empty()) << o.option;

  // A 50 ms episode at ts = 10 ms: the pole stops at 0.1/ts (ten samples per time constant).
  Scenario fast = s;
  fast.faults.resize(1);
  fast.faults[0].end = 2.05;
  const PipelineDefaults f = pipeline_defaults(m, fast);
  EXPECT_NEAR(f.fault_time_scale, 0.05, 1e-12);
  EXPECT_TRUE(f.step_faults);
  EXPECT_DOUBLE_EQ(f.pole, -10.0);
  EXPECT_DOUBLE_EQ(f.filter_gamma, 10.0);  // 3/T = 60 limited by |p|
  EXPECT_DOUBLE_EQ(f.hold, 0.1);
  // Without faults, T is the duration.
  Scenario none = s;
  none.faults.clear();
  EXPECT_DOUBLE_EQ(pipeline_defaults(m, none).fault_time_scale, 20.0);
  EXPECT_FALSE(step_faults(none));
}

// The evaluation filter of a reconstruction observer: gamma = sigma / 5 with sigma the slowest
// decay rate of its poles (1/gamma is five of the observer's slowest time constants), the same for
// the observer sampled at ts (z = exp(p ts)), at most 3 / T for faults of episode T and 0.1 / ts;
// 0.1 / ts without a state.
TEST(PipelineDefaults, ObserverFilterAveragesFiveOfTheObserversSlowestTimeConstants) {
  // Poles -2 +- 5j and -10: sigma = 2.
  const Matrix A = (Matrix(3, 3) << -2, 5, 0, -5, -2, 0, 0, 0, -10).finished();
  const StateSpace obs(A, Matrix::Identity(3, 1), Matrix::Ones(1, 3), Matrix::Zero(1, 1));
  const double ts = 0.01;
  const ObserverFilter f = observer_filter(obs, ts);
  EXPECT_NEAR(f.decay, 2.0, 1e-12);
  EXPECT_NEAR(f.gamma, 0.4, 1e-12);
  EXPECT_NEAR(std::exp(-f.decay * 5.0 / f.gamma), std::exp(-25.0), 1e-20);  // five time constants of the slowest mode
  EXPECT_FALSE(f.why.empty());
  EXPECT_NEAR(f.hold, 0.5, 1e-12);  // the slowest time constant 1 / sigma
  // Sampled (ZOH: Ad = exp(A ts), here in closed form): the same sigma from -ln|z| / ts.
  const double c = std::cos(5 * ts), s = std::sin(5 * ts), e2 = std::exp(-2 * ts);
  const Matrix Ad = (Matrix(3, 3) << e2 * c, e2 * s, 0, -e2 * s, e2 * c, 0, 0, 0, std::exp(-10 * ts)).finished();
  const ObserverFilter fd = observer_filter(StateSpace(Ad, Matrix::Identity(3, 1), Matrix::Ones(1, 3), Matrix::Zero(1, 1), ts), ts);
  EXPECT_NEAR(fd.decay, 2.0, 1e-10);
  EXPECT_NEAR(fd.gamma, 0.4, 1e-10);
  // A scenario's fault episode of T = 20 s: gamma <= 3 / T.
  EXPECT_DOUBLE_EQ(observer_filter(obs, ts, 20.0).gamma, 0.15);
  EXPECT_NEAR(observer_filter(obs, ts, 1.0).gamma, 0.4, 1e-12);  // 3/T = 3 does not bind
  // A fast observer: the filter stops at 0.1 / ts.
  const StateSpace fast(Matrix::Constant(1, 1, -1000.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1));
  EXPECT_DOUBLE_EQ(observer_filter(fast, ts).gamma, 10.0);
  // A static reconstruction (no state): 0.1 / ts.
  const ObserverFilter st = observer_filter(StateSpace::gain(Matrix::Ones(1, 2)), ts);
  EXPECT_DOUBLE_EQ(st.gamma, 10.0);
  EXPECT_EQ(st.decay, 0.0);
  EXPECT_DOUBLE_EQ(st.hold, 2 * ts);
  // No bandwidth: an unstable or marginal observer; no sample time.
  EXPECT_THROW(observer_filter(StateSpace(Matrix::Constant(1, 1, 0.5), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1)), ts),
               std::invalid_argument);
  EXPECT_THROW(observer_filter(StateSpace(Matrix::Zero(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1)), ts),
               std::invalid_argument);
  EXPECT_THROW(observer_filter(obs, 0.0), std::invalid_argument);
}

// Plant x' = -x + f1, y1 = x, y2 = u + f2.
FaultPlant dc_plant() {
  StateSpace p(Matrix::Constant(1, 1, -1.0), (Matrix(1, 3) << 0, 1, 0).finished(), (Matrix(2, 1) << 1, 0).finished(),
               (Matrix(2, 3) << 0, 0, 0, 1, 0, 1).finished());
  p.set_inputs({{"u", "u", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  p.set_outputs({{"y1", "y", ""}, {"y2", "y", ""}});
  return fault_plant(p);
}

TEST(PipelineDefaults, DcFaultGainsOfHandBuiltGeneratorsAndTheBlindOne) {
  const FaultPlant fp = dc_plant();
  StateSpace q1 = StateSpace::gain(Matrix::Constant(1, 1, 2.0));  // 2 y1
  q1.set_inputs({{"y1", "y", ""}});
  StateSpace q2(Matrix::Constant(1, 1, -1.0), Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, -1.0),
                Matrix::Constant(1, 1, 1.0));  // s/(s+1) y1: zero at DC
  q2.set_inputs({{"y1", "y", ""}});
  StateSpace q3 = StateSpace::gain((Matrix(1, 2) << 1, -1).finished());  // y2 - u
  q3.set_inputs({{"y2", "y", ""}, {"u", "u", ""}});
  const std::vector<double> g1 = dc_fault_gain(q1, fp), g2 = dc_fault_gain(q2, fp), g3 = dc_fault_gain(q3, fp);
  EXPECT_NEAR(g1[0], 2.0, 1e-14);
  EXPECT_EQ(g1[1], 0.0);
  EXPECT_LE(g2[0], 1e-14);
  EXPECT_NEAR(g3[1], 1.0, 1e-14);
  EXPECT_EQ(g3[0], 0.0);
  const std::vector<BlindFault> b = dc_blind_faults({{1, 0}, {1, 0}, {0, 1}}, {g1, g2, g3});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].generator, 1u);
  EXPECT_EQ(b[0].fault, 0u);
  // A fault outside the signature may be zero.
  EXPECT_TRUE(dc_blind_faults({{1, 0}}, {g1}).empty());
  EXPECT_TRUE(dc_blind_faults({{1, 1}}, {{std::nan(""), 1.0}}).empty());  // no DC gain: not blind
  EXPECT_THROW(dc_blind_faults({{1, 0}}, {g1, g2}), std::invalid_argument);
  StateSpace q4 = StateSpace::gain(Matrix::Constant(1, 1, 1.0));
  q4.set_inputs({{"z", "y", ""}});
  EXPECT_THROW(dc_fault_gain(q4, fp), std::invalid_argument);
}

TEST(PipelineDefaults, TheFaultFreeCopyDropsTheFaultTablesAndKeepsEverythingElse) {
  const std::string copy = fault_free_scenario_text(kScenario, "s.toml", "");
  const Scenario s = parse_scenario(copy, "s.toml");
  EXPECT_TRUE(s.faults.empty());
  EXPECT_EQ(s.noise.at("y1"), 0.01);  // the table after a [[faults]] is kept
  ASSERT_EQ(s.inputs.size(), 1u);
  EXPECT_EQ(s.inputs[0].source, "1");
  EXPECT_EQ(s.duration, 20.0);
  try {
    fault_free_scenario_text(
        "format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\nfaults = [{name = \"f1\", shape = \"step\", size = 1.0, start = 0.5}]\n",
        "inline.toml", "");
    ADD_FAILURE() << "an inline fault array was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "inline.toml");
    EXPECT_EQ(e.key(), "faults");
  }
}

}  // namespace
}  // namespace fdi

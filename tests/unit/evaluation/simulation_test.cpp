// Scenario simulation: reproducible from the seed, faults through the f inputs exactly, noise of
// the given standard deviation, parameters from the box or a table, exact ZOH against an
// independent c2d recursion, discrete models as they are.
#include "fdi/evaluation/simulation.h"

#include <gtest/gtest.h>

#include "fdi/analysis/discretize.h"
#include "fdi/core/input_error.h"
#include "fdi/model/model_file.h"
#include "matrix_compare.h"

namespace fdi {
namespace {

const std::string kSimulationDesigns = std::string(FDI_SOURCE_DIR "/designs/");

struct VehicleFiles {
  Model model = Model::load(kSimulationDesigns + "vehicle/model.toml");
  Scenario scenario = load_scenario(kSimulationDesigns + "vehicle/scenario.toml");
};

TEST(Simulation, SameSeedSameLogOtherSeedOtherLog) {
  const VehicleFiles v;
  const ScenarioRun a = simulate_scenario(v.model, v.scenario);
  const ScenarioRun b = simulate_scenario(v.model, v.scenario);
  EXPECT_EQ(a.log.values, b.log.values);  // bit for bit
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(log_csv(a.log), log_csv(b.log));
  ScenarioRunOptions o;
  o.seed = 2;
  const ScenarioRun c = simulate_scenario(v.model, v.scenario, o);
  EXPECT_NE(a.log.values, c.log.values);
  EXPECT_NE(a.parameters, c.parameters);
  EXPECT_EQ(a.log.names, (std::vector<std::string>{"beta_m", "r_m", "ay_m", "axbar_m", "deltaF", "deltaR", "MwL", "MwR"}));
  EXPECT_EQ(a.log.samples(), 1501);
  // Parameters drawn within the box.
  const ParameterSet& ps = v.model.parameters();
  for (Index i = 0; i < a.parameters.size(); ++i) {
    EXPECT_GE(a.parameters(i), ps.lower()(i));
    EXPECT_LE(a.parameters(i), ps.upper()(i));
  }
}

TEST(Simulation, FaultsEnterThroughTheFaultInputs) {
  const VehicleFiles v;
  ScenarioRunOptions o;
  o.noise = false;
  const ScenarioRun with = simulate_scenario(v.model, v.scenario, o);
  o.faults = false;
  const ScenarioRun without = simulate_scenario(v.model, v.scenario, o);
  // The yaw-rate sensor offset of 0.1 on [2.5, 3.5] s is additive on r_m and nowhere else before
  // the torque fault at 6.5 s (a sensor fault does not enter the dynamics).
  const Matrix d = with.log.values - without.log.values;
  for (Index k = 0; k < 650; ++k) {
    const double t = with.log.time(k);
    const double expect = (t >= 2.5 - 1e-9 && t <= 3.5 + 1e-9) ? 0.1 : 0.0;
    EXPECT_NEAR(d(k, 1), expect, 1e-15) << t;
    EXPECT_EQ(d(k, 0), 0.0) << t;
    EXPECT_EQ(d(k, 2), 0.0) << t;
  }
  // The torque offset: axbar_m jumps by 160/(m rw) while it lasts.
  const double axw = v.model.evaluate(with.parameters).D()(3, 2);
  EXPECT_NEAR(d(700, 3), 160 * axw, 1e-12);
  EXPECT_NE(d(700, 1), 0.0);  // and it turns the car
  // Controls are logged as commanded: the fault does not change them.
  EXPECT_EQ(d.rightCols(4).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Simulation, NoiseHasTheGivenStandardDeviation) {
  const VehicleFiles v;
  ScenarioRunOptions o;
  o.faults = false;
  const ScenarioRun noisy = simulate_scenario(v.model, v.scenario, o);
  o.noise = false;
  const ScenarioRun clean = simulate_scenario(v.model, v.scenario, o);
  EXPECT_EQ(noisy.parameters, clean.parameters);  // the parameters are drawn before the noise
  const Matrix n = noisy.log.values - clean.log.values;
  const double sd[] = {0.1 * 3.14159265358979 / 180, 0.005, 0.05, 0.05};
  for (Index j = 0; j < 4; ++j) {
    const double mean = n.col(j).mean();
    const double s = std::sqrt((n.col(j).array() - mean).square().sum() / static_cast<double>(n.rows() - 1));
    // 1501 samples: the sample standard deviation is within 4 % of sigma with probability > 0.99.
    EXPECT_NEAR(s / sd[j], 1.0, 0.04) << j;
    EXPECT_LT(std::abs(mean), 4 * sd[j] / std::sqrt(static_cast<double>(n.rows()))) << j;
  }
}

TEST(Simulation, ContinuousPlantIsExactForHeldInputs) {
  // The fault-free, noise-free log equals the recursion on c2d of the plant at the same
  // parameters, with the inputs held over each sample (independent of fdi::simulate).
  const VehicleFiles v;
  ScenarioRunOptions o;
  o.faults = false;
  o.noise = false;
  const ScenarioRun run = simulate_scenario(v.model, v.scenario, o);
  const StateSpace plant = v.model.evaluate(run.parameters).input_group("u");
  const StateSpace d = c2d(plant, v.scenario.ts);
  const Matrix u = run.log.values.rightCols(4);
  Vector x = Vector::Zero(2);
  Matrix y(u.rows(), 4);
  for (Index k = 0; k < u.rows(); ++k) {
    y.row(k) = (d.C() * x + d.D() * u.row(k).transpose()).transpose();
    x = d.A() * x + d.B() * u.row(k).transpose();
  }
  EXPECT_TRUE(test::near(run.log.values.leftCols(4), y, 1e-12));
}

TEST(Simulation, ParameterTableAndNominal) {
  const VehicleFiles v;
  Scenario s = v.scenario;
  s.parameters = ParameterChoice::table;
  s.parameter_values = {{"m", 1100.0}};
  const ScenarioRun r = simulate_scenario(v.model, s);
  EXPECT_EQ(r.parameters(0), 1100.0);
  EXPECT_EQ(r.parameters(1), 63000.0);  // cF nominal
  ScenarioRunOptions o;
  o.parameters = ParameterChoice::nominal;
  EXPECT_EQ(simulate_scenario(v.model, v.scenario, o).parameters, v.model.parameters().nominal());
}

TEST(Simulation, DiscreteModelRunsItsRecursion) {
  const Model m = Model::load(kSimulationDesigns + "winding/model.toml");
  const Scenario s = load_scenario(kSimulationDesigns + "winding/scenario.toml");
  ScenarioRunOptions o;
  o.noise = false;
  o.faults = false;
  const ScenarioRun r = simulate_scenario(m, s, o);
  EXPECT_EQ(r.log.samples(), 501);
  const StateSpace p = m.evaluate().input_group("u");
  const Matrix u = r.log.values.rightCols(3);
  Vector x = Vector::Zero(p.order());
  for (Index k = 0; k < u.rows(); ++k) {
    const Vector y = p.C() * x + p.D() * u.row(k).transpose();
    EXPECT_TRUE(test::near(Vector(r.log.values.row(k).head(3).transpose()), y, 1e-13, 1e-15)) << k;
    x = p.A() * x + p.B() * u.row(k).transpose();
  }
}

TEST(Simulation, ScenarioThatDoesNotFitTheModelIsAnInputError) {
  const VehicleFiles v;
  const Scenario s = load_scenario(kSimulationDesigns + "pendulum/scenario.toml");
  EXPECT_THROW(simulate_scenario(v.model, s), InputError);
}

}  // namespace
}  // namespace fdi

// Closed-loop scenarios ([controller]): the simulation equals the open-loop simulation of the
// closed-loop interconnection built here from the plant's ZOH discretization (static and dynamic
// controllers, a sensor fault acting through the loop, measurement noise fed back), the logged u
// satisfies the control law sample by sample (also through an algebraic loop), and bad
// controllers are refused naming the key.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "fdi/analysis/discretize.h"
#include "fdi/analysis/simulate.h"
#include "fdi/core/input_error.h"
#include "fdi/evaluation/simulation.h"
#include "fdi/model/model_file.h"
#include "matrix_compare.h"

namespace fdi {
namespace {

// A stable-in-closed-loop, unstable-in-open-loop plant: 3 states, one control u, one
// disturbance d, a sensor fault on y1 (D column), an actuator fault through B.
constexpr const char* kPlant = R"toml(
format = "fdi-model/1"
name = "closed-loop test plant"
domain = "continuous"
states = ["x1", "x2", "x3"]
outputs = ["y1", "y2"]
[inputs]
u = ["u1"]
d = ["d1"]
f = ["fs", "fa"]
[matrices]
A  = [[0.5, 1.0, 0.0], [0.0, -1.0, 2.0], [0.3, 0.0, -2.0]]
Bu = [[0.0], [1.0], [0.5]]
Bd = [[0.2], [0.0], [1.0]]
Bf = [[0.0, 0.0], [0.0, 1.0], [0.0, 0.5]]
C  = [[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]]
Df = [[1.0, 0.0], [0.0, 0.0]]
)toml";

constexpr const char* kHead = R"toml(
format = "fdi-scenario/1"
duration = 6.0
ts = 0.01
seed = 11
[inputs]
u1 = "0.5*(t >= 1)"
d1 = "0.3*sin(2*t)"
[noise]
y1 = 0.01
y2 = 0.02
[[faults]]
name = "fs"
shape = "step"
size = 0.2
start = 2.0
[[faults]]
name = "fa"
shape = "ramp"
size = 0.4
start = 3.0
end = 5.0
)toml";

Scenario scenario(const std::string& controller) {
  return parse_scenario(std::string(kHead) + controller, "cl.toml");
}

// The closed loop as one discrete system with inputs [r; v; n] (r the reference of u1, v the
// other inputs d1, fs, fa in the model's order, n the noise of y1, y2) and outputs [y_m; u]:
//   u = r - Cc xc - Dc y_m,  y_m = C x + Dv v + n  (no feedthrough from u in this plant),
//   x+ = Ad x + Bu u + Bv v,  xc+ = Ac xc + Bc y_m.
StateSpace interconnection(const StateSpace& d, const ScenarioController& c) {
  const Index n = d.order(), nk = c.order(), p = d.num_outputs();
  const Matrix Bu = d.B().leftCols(1), Bv = d.B().rightCols(3), Dv = d.D().rightCols(3);
  const Matrix& C = d.C();
  Matrix A(n + nk, n + nk), B(n + nk, 1 + 3 + p), Cy(p + 1, n + nk), Dy(p + 1, 1 + 3 + p);
  A << d.A() - Bu * c.Dc * C, -Bu * c.Cc, c.Bc * C, c.Ac;
  B << Bu, Bv - Bu * c.Dc * Dv, -Bu * c.Dc, Matrix::Zero(nk, 1), c.Bc * Dv, c.Bc;
  Cy << C, Matrix::Zero(p, nk), -c.Dc * C, -c.Cc;
  Dy << Matrix::Zero(p, 1), Dv, Matrix::Identity(p, p), Matrix::Identity(1, 1), -c.Dc * Dv, -c.Dc;
  return StateSpace(A, B, Cy, Dy, d.ts());
}

// Compares the closed-loop run with the interconnection driven by the same r, v and noise.
void expect_equals_interconnection(const Model& model, const Scenario& s) {
  const ScenarioRun cl = simulate_scenario(model, s);
  // The noise the run used: the open-loop run with and without noise (same stream).
  Scenario open = s;
  open.controller.reset();
  const ScenarioRun noisy = simulate_scenario(model, open);
  ScenarioRunOptions quiet;
  quiet.noise = false;
  const ScenarioRun clean = simulate_scenario(model, open, quiet);
  const Index N = cl.log.samples();
  const Matrix noise = noisy.log.values.leftCols(2) - clean.log.values.leftCols(2);

  const StateSpace d = c2d(model.evaluate(model.parameters().nominal()), s.ts);
  Matrix in(N, 1 + 3 + 2);
  for (Index k = 0; k < N; ++k) {
    const double t = cl.log.time(k);
    in(k, 0) = s.input("u1")->at(t);
    in(k, 1) = s.input("d1")->at(t);
    in(k, 2) = s.faults[0].at(t);
    in(k, 3) = s.faults[1].at(t);
    in(k, 4) = noise(k, 0);
    in(k, 5) = noise(k, 1);
  }
  const SimulationResult ref = simulate(interconnection(d, *s.controller), in);
  EXPECT_EQ(cl.log.names, (std::vector<std::string>{"y1", "y2", "u1"}));
  EXPECT_TRUE(test::near(cl.log.values, ref.y, 1e-12, 1e-14));
  // The plant does move (the test is not comparing zeros).
  EXPECT_GT(cl.log.values.col(2).cwiseAbs().maxCoeff(), 0.1);
}

TEST(ClosedLoop, StaticFeedbackEqualsTheInterconnection) {
  const Model model = Model::parse(kPlant, "plant.toml");
  const Scenario s = scenario("[controller]\nK = [[2.0, 1.5]]\n");
  ASSERT_TRUE(s.controller);
  EXPECT_EQ(s.controller->order(), 0);
  expect_equals_interconnection(model, s);
}

TEST(ClosedLoop, DynamicControllerEqualsTheInterconnection) {
  const Model model = Model::parse(kPlant, "plant.toml");
  // An integrating controller on y1 plus a proportional part.
  const Scenario s = scenario(
      "[controller]\nAc = [[1.0]]\nBc = [[0.01, 0.0]]\nCc = [[0.5]]\nDc = [[2.0, 1.5]]\n");
  ASSERT_TRUE(s.controller);
  EXPECT_EQ(s.controller->order(), 1);
  expect_equals_interconnection(model, s);
}

TEST(ClosedLoop, TheLoggedControlSatisfiesTheLawThroughAnAlgebraicLoop) {
  // y2 sees u directly (D != 0): u solves u = r - K (C x + D u + ...) at every sample.
  std::string plant = kPlant;
  plant += "Du = [[0.0], [0.7]]\n";
  const Model model = Model::parse(plant, "plant.toml");
  const Scenario s = scenario("[controller]\nK = [[2.0, 1.5]]\n");
  const ScenarioRun r = simulate_scenario(model, s);
  double worst = 0.0;
  for (Index k = 0; k < r.log.samples(); ++k) {
    const double ref = s.input("u1")->at(r.log.time(k));
    const double law = ref - (2.0 * r.log.values(k, 0) + 1.5 * r.log.values(k, 1));
    worst = std::max(worst, std::abs(r.log.values(k, 2) - law) / (1.0 + std::abs(law)));
  }
  EXPECT_LT(worst, 1e-13);
}

TEST(ClosedLoop, BadControllersAreRefusedNamingTheKey) {
  const Model model = Model::parse(kPlant, "plant.toml");
  auto key_of = [&](const std::string& controller) -> std::string {
    try {
      simulate_scenario(model, scenario(controller));
    } catch (const InputError& e) {
      return e.key();
    }
    return "(accepted)";
  };
  EXPECT_EQ(key_of("[controller]\nK = [[2.0, 1.5, 1.0]]\n"), "controller.K");          // 3 columns, 2 outputs
  EXPECT_EQ(key_of("[controller]\nK = [[2.0], [1.5]]\n"), "controller.K");             // 2 rows, 1 control
  EXPECT_EQ(key_of("[controller]\nK = [[2.0, 1.5]]\nmeasured = [\"y3\"]\n"), "controller.measured[1]");
  EXPECT_EQ(key_of("[controller]\nK = [[2.0, 1.5]]\ncontrols = [\"d1\"]\n"), "controller.controls[1]");
  EXPECT_EQ(key_of("[controller]\nK = [[2.0, 1.5]]\nAc = [[1.0]]\n"), "controller.K");  // both forms
  EXPECT_EQ(key_of("[controller]\nAc = [[1.0]]\nBc = [[0.0, 1.0]]\n"), "controller.Cc");
  EXPECT_EQ(key_of("[controller]\nAc = [[1.0, 0.0]]\nBc = [[0.0, 1.0]]\nCc = [[1.0]]\n"), "controller.Ac");
  EXPECT_EQ(key_of("[controller]\nK = [[2.0, \"x\"]]\n"), "controller.K[1][2]");
  EXPECT_EQ(key_of("[controller]\nK = [[2.0, 1.5]]\ngain = 3\n"), "controller.gain");
  // No feedback: the open-loop plant is unstable (A has the eigenvalue 0.64).
  EXPECT_EQ(key_of("[controller]\nK = [[0.0, 0.0]]\n"), "controller");
  // An ill-posed loop: 1 + K D = 0.
  std::string plant = kPlant;
  plant += "Du = [[0.0], [1.0]]\n";
  const Model ill = Model::parse(plant, "plant.toml");
  try {
    simulate_scenario(ill, scenario("[controller]\nK = [[0.0, -1.0]]\n"));
    ADD_FAILURE() << "an ill-posed loop was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "controller.K");
    EXPECT_EQ(e.file(), "cl.toml");
  }
}

TEST(ClosedLoop, AnUnstableLoopRunsWhenAllowed) {
  const Model model = Model::parse(kPlant, "plant.toml");
  const ScenarioRun r = simulate_scenario(model, scenario("[controller]\nK = [[0.0, 0.0]]\nallow_unstable = true\n"));
  EXPECT_EQ(r.log.samples(), 601);
  EXPECT_TRUE(r.log.values.allFinite());
}

TEST(ClosedLoop, PendulumSensorFaultActsThroughTheLoop) {
  const std::string dir = FDI_SOURCE_DIR "/designs/pendulum/";
  const std::pair<const char*, const char*> runs[] = {{"model.toml", "scenario_closed_loop.toml"},
                                                      {"model_phys.toml", "scenario_phys_closed_loop.toml"}};
  for (const auto& [m, sc] : runs) {
    SCOPED_TRACE(sc);
    const Model model = Model::load(dir + m);
    const Scenario s = load_scenario(dir + sc);
    ScenarioRunOptions o;
    o.noise = false;
    const ScenarioRun with = simulate_scenario(model, s, o);
    o.faults = false;
    const ScenarioRun without = simulate_scenario(model, s, o);
    // Fault-free and noise-free with V_ref = 0 the loop stays at rest; the angle-sensor fault
    // (0.03 rad peak) makes the controller move the cart and drive the voltage.
    EXPECT_EQ(without.log.values.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_GT(with.log.values.col(0).cwiseAbs().maxCoeff(), 0.01);  // x_m
    EXPECT_GT(with.log.values.col(4).cwiseAbs().maxCoeff(), 1e-3);  // V as applied
    EXPECT_TRUE(with.log.values.allFinite());
  }
  // The rig gain sampled at 100 Hz does not stabilise the loop.
  Scenario fast = load_scenario(dir + "scenario_phys_closed_loop.toml");
  fast.ts = 0.01;
  try {
    simulate_scenario(Model::load(dir + "model_phys.toml"), fast);
    ADD_FAILURE() << "the unstable sampled loop was simulated";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "controller");
    EXPECT_NE(e.problem().find("unstable"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdi

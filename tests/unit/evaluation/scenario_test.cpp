// Scenario files: every file in designs/ loads and fits its model; the fault shapes and input
// signals give the documented values; every bad input is an InputError naming its key.
#include "fdi/evaluation/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fdi/core/input_error.h"
#include "fdi/model/model_file.h"

namespace fdi {
namespace {

const std::string kScenarioDesigns = std::string(FDI_SOURCE_DIR "/designs/");

TEST(Scenario, EveryDesignScenarioLoadsAndFitsItsModel) {
  const std::pair<const char*, const char*> files[] = {
      {"vehicle/model.toml", "vehicle/scenario.toml"},         {"vehicle/model.toml", "vehicle/scenario_faultfree.toml"},
      {"pendulum/model.toml", "pendulum/scenario.toml"},       {"pendulum/model.toml", "pendulum/scenario_ramp.toml"},
      {"pendulum/model.toml", "pendulum/scenario_closed_loop.toml"},
      {"pendulum/model_phys.toml", "pendulum/scenario_phys_closed_loop.toml"},
      {"winding/model.toml", "winding/scenario.toml"},         {"dc_motor/model.toml", "dc_motor/scenario.toml"},
      {"wheel_drive/model.toml", "wheel_drive/scenario.toml"},
  };
  for (const auto& [m, s] : files) {
    SCOPED_TRACE(s);
    const Model model = Model::load(kScenarioDesigns + m);
    const Scenario sc = load_scenario(kScenarioDesigns + s);
    EXPECT_NO_THROW(check_scenario(sc, model));
  }
  const Scenario v = load_scenario(kScenarioDesigns + "vehicle/scenario.toml");
  EXPECT_EQ(v.samples(), 1501u);
  EXPECT_EQ(v.parameters, ParameterChoice::random);
  EXPECT_EQ(v.seed, 1u);
  ASSERT_EQ(v.faults.size(), 2u);
  EXPECT_EQ(v.faults[1].name, "f_TML");
  EXPECT_EQ(v.inputs[0].name, "deltaF");  // file order
  // deltaF = 0.12 * 0.29 sin(2 pi 0.4 (t - 0.5)) on [0.5, 3]
  EXPECT_NEAR(v.input("deltaF")->at(1.125), 0.12 * 0.29, 1e-15);
  EXPECT_EQ(v.input("deltaF")->at(0.25), 0.0);
  EXPECT_EQ(v.noise.at("r_m"), 0.005);
}

Scenario parse(const std::string& body) {
  return parse_scenario("format = \"fdi-scenario/1\"\nduration = 10.0\nts = 0.01\n" + body, "s.toml");
}

TEST(Scenario, FaultShapes) {
  const Scenario s = parse(R"toml(
[[faults]]
name = "a"
shape = "step"
size = 2.0
start = 2.5
end = 3.5
[[faults]]
name = "b"
shape = "ramp"
size = 1.0
start = 1.0
end = 5.0
[[faults]]
name = "c"
shape = "ramp"
size = 1.0
start = 1.0
rise = 2.0
[[faults]]
name = "d"
shape = "intermittent"
size = 3.0
start = 1.0
end = 9.0
period = 2.0
duty = 0.25
[[faults]]
name = "e"
shape = "expression"
value = "0.03*sin(2*pi*(t-2)/4)"
size = 0.03
start = 2.0
end = 6.0
)toml");
  ASSERT_EQ(s.faults.size(), 5u);
  const auto& a = s.faults[0];
  EXPECT_EQ(a.at(s.time(249)), 0.0);
  EXPECT_EQ(a.at(s.time(250)), 2.0);  // 250 * 0.01 is 2.5 only within the time tolerance
  EXPECT_EQ(a.at(s.time(350)), 2.0);
  EXPECT_EQ(a.at(s.time(351)), 0.0);
  const auto& b = s.faults[1];
  EXPECT_EQ(b.at(0.5), 0.0);
  EXPECT_DOUBLE_EQ(b.at(3.0), 0.5);
  EXPECT_DOUBLE_EQ(b.at(5.0), 1.0);
  EXPECT_EQ(b.at(5.5), 0.0);
  const auto& c = s.faults[2];  // rises over 2 s, then holds to the end of the run
  EXPECT_DOUBLE_EQ(c.at(2.0), 0.5);
  EXPECT_DOUBLE_EQ(c.at(9.0), 1.0);
  const auto& d = s.faults[3];  // on for 0.5 s of every 2 s from t = 1
  EXPECT_EQ(d.at(1.0), 3.0);
  EXPECT_EQ(d.at(1.49), 3.0);
  EXPECT_EQ(d.at(1.51), 0.0);
  EXPECT_EQ(d.at(3.2), 3.0);
  EXPECT_EQ(d.at(4.0), 0.0);
  EXPECT_EQ(d.at(9.5), 0.0);
  const auto& e = s.faults[4];
  EXPECT_NEAR(e.at(3.0), 0.03, 1e-15);
  EXPECT_EQ(e.at(7.0), 0.0);
}

TEST(Scenario, InputsFromExpressionsNumbersAndCsv) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "fdi_scenario_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "in.csv") << "time,u,w\n0,0,5\n1,2,5\n2,2,5\n";
  const std::string text = R"toml(format = "fdi-scenario/1"
duration = 3.0
ts = 0.5
[inputs]
a = "(t >= 1)*(t < 2) + 0.5*(t > 2.5)"
b = 4
c = { file = "in.csv", column = "u" }
d = { file = "in.csv", column = "u", interpolation = "previous" }
)toml";
  const Scenario s = parse_scenario(text, "s.toml", dir.string());
  EXPECT_EQ(s.input("a")->at(0.5), 0.0);
  EXPECT_EQ(s.input("a")->at(1.0), 1.0);
  EXPECT_EQ(s.input("a")->at(2.0), 0.0);
  EXPECT_EQ(s.input("a")->at(3.0), 0.5);
  EXPECT_EQ(s.input("b")->at(7.0), 4.0);
  EXPECT_DOUBLE_EQ(s.input("c")->at(0.5), 1.0);  // linear
  EXPECT_EQ(s.input("c")->at(9.0), 2.0);         // held after the table
  EXPECT_EQ(s.input("d")->at(0.5), 0.0);         // previous
  EXPECT_EQ(s.input("d")->at(1.0), 2.0);
  std::filesystem::remove_all(dir);
}

// Each bad input: the key and a fragment of the problem.
struct Bad {
  const char* body;
  const char* key;
  const char* problem;
};

TEST(Scenario, BadFilesNameTheKey) {
  const std::string head = "format = \"fdi-scenario/1\"\nduration = 10.0\nts = 0.01\n";
  const Bad cases[] = {
      {"format = \"fdi-model/1\"\nduration = 1.0\nts = 0.1\n", "format", "expected \"fdi-scenario/1\""},
      {"duration = 1.0\nts = 0.1\n", "format", "missing"},
      {"format = \"fdi-scenario/1\"\nts = 0.1\n", "duration", "missing"},
      {"format = \"fdi-scenario/1\"\nduration = -1.0\nts = 0.1\n", "duration", "must be > 0"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 2.0\n", "ts", "longer than the duration"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = \"fast\"\n", "ts", "expected a number"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\nseed = -3\n", "seed", "integer >= 0"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\nsede = 3\n", "sede", "unknown key (did you mean 'seed'?)"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\nparameters = \"worst\"\n", "parameters", "expected \"nominal\""},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\nparameters = { m = \"x\" }\n", "parameters.m", "expected a number"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[inputs]\nu = \"sin(2*pi*x)\"\n", "inputs.u", "unknown name 'x'"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[inputs]\nu = \"sin(t\"\n", "inputs.u", "column"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[inputs]\nu = true\n", "inputs.u", "expected an expression"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[inputs]\nu = { file = \"/nonexistent.csv\" }\n", "inputs.u.file", "cannot use"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[inputs]\nu = { file = \"a.csv\", colum = \"u\" }\n", "inputs.u.colum", "unknown key"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[noise]\ny = -0.1\n", "noise.y", "must be >= 0"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nshape = \"step\"\nsize = 1.0\n", "faults[1].name", "missing"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nname = \"f\"\nshape = \"spike\"\nsize = 1.0\n", "faults[1].shape", "expected step, ramp"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nname = \"f\"\nshape = \"step\"\n", "faults[1].size", "missing"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nname = \"f\"\nsize = 1.0\nstart = 2.0\nend = 1.0\n", "faults[1].end", "before it starts"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nname = \"f\"\nsize = 1.0\nperiod = 1.0\n", "faults[1].period", "only for shape = \"intermittent\""},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nname = \"f\"\nshape = \"intermittent\"\nsize = 1.0\n", "faults[1].period", "missing"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nname = \"f\"\nshape = \"intermittent\"\nsize = 1.0\nperiod = 1.0\nduty = 1.5\n", "faults[1].duty", "(0, 1]"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nname = \"f\"\nshape = \"expression\"\n", "faults[1].value", "missing"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nname = \"f\"\nshape = \"ramp\"\nsize = 1.0\n", "faults[1].end", "a ramp needs an end"},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]]\nname = \"f\"\nsize = 1.0\nrise = 1.0\n", "faults[1].rise", "only for shape = \"ramp\""},
      {"format = \"fdi-scenario/1\"\nduration = 1.0\nts = 0.1\n[[faults]\n", "", "TOML syntax error at line 4"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.body);
    try {
      parse_scenario(c.body, "bad.toml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.toml");
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_NE(e.problem().find(c.problem), std::string::npos) << e.what();
    }
  }
  (void)head;
}

TEST(Scenario, NamesAreCheckedAgainstTheModel) {
  const Model vehicle = Model::load(kScenarioDesigns + "vehicle/model.toml");
  const Model winding = Model::load(kScenarioDesigns + "winding/model.toml");
  const Bad cases[] = {
      {"[inputs]\ndeltaX = \"0\"\n", "inputs.deltaX", "has no input \"deltaX\" (did you mean 'deltaF'?)"},
      {"[inputs]\nf_r = \"0\"\n", "inputs.f_r", "is a fault: give it in [[faults]]"},
      {"[inputs]\nr_m = \"0\"\n", "inputs.r_m", "is an output of the model"},
      {"[noise]\nr = 0.1\n", "noise.r", "has no output \"r\""},
      {"[[faults]]\nname = \"f_q\"\nsize = 1.0\n", "faults[1].name", "has no fault \"f_q\""},
      {"parameters = { v = 12 }\n", "parameters.v", "not an uncertain parameter"},
      {"parameters = { mass = 12 }\n", "parameters.mass", "has no parameter"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.body);
    try {
      check_scenario(parse(c.body), vehicle);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_NE(e.problem().find(c.problem), std::string::npos) << e.what();
    }
  }
  // A discrete model needs the scenario at its sample time.
  try {
    check_scenario(parse(""), winding);
    ADD_FAILURE() << "accepted ts = 0.01 for a model at 0.1";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "ts");
  }
}

}  // namespace
}  // namespace fdi

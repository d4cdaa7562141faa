// Every way a model file can be wrong gives an InputError "<file>: <key>: <problem>" that names
// the key (CONTRACTS.md section 1). Each test edits the CONTRACTS pendulum (or loads a bad file
// from data/) and checks the key and the essential part of the problem.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "fdi/core/input_error.h"
#include "fdi/model/model_file.h"

namespace fdi {
namespace {

const std::string kData = FDI_SOURCE_DIR "/tests/unit/model/data/";

const std::string& pendulum_text() {
  static const std::string text = [] {
    std::ifstream in(kData + "pendulum_contracts.toml", std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}

// `text` with the first `from` replaced by `to` (the test's premise: `from` is there).
std::string edit(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("edit: '" + from + "' not in the text");
  return text.substr(0, at) + to + text.substr(at + from.size());
}
std::string edit(const std::string& from, const std::string& to) {
  return edit(pendulum_text(), from, to);
}

testing::AssertionResult check(const InputError& e, const std::string& file, const std::string& key,
                               const std::string& part) {
  const std::string what = e.what();
  if (e.file() != file) return testing::AssertionFailure() << "file '" << e.file() << "': " << what;
  if (e.key() != key)
    return testing::AssertionFailure()
           << "key '" << e.key() << "', expected '" << key << "': " << what;
  if (e.problem().find(part) == std::string::npos)
    return testing::AssertionFailure() << "problem lacks \"" << part << "\": " << what;
  const std::string expected = file + (key.empty() ? "" : ": " + key) + ": " + e.problem();
  if (what != expected) return testing::AssertionFailure() << "format: " << what;
  return testing::AssertionSuccess() << what;
}

// Parsing `text` as "bad.toml" fails with this key and a problem containing `part`.
testing::AssertionResult fails(const std::string& text, const std::string& key,
                               const std::string& part) {
  try {
    Model::parse(text, "bad.toml");
  } catch (const InputError& e) {
    return check(e, "bad.toml", key, part);
  }
  return testing::AssertionFailure() << "parsed without an error";
}

testing::AssertionResult load_fails(const std::string& file, const std::string& key,
                                    const std::string& part) {
  try {
    Model::load(kData + file);
  } catch (const InputError& e) {
    return check(e, kData + file, key, part);
  }
  return testing::AssertionFailure() << "loaded without an error";
}

TEST(ModelFileErrors, ThePendulumItselfIsFine) {
  EXPECT_NO_THROW(Model::parse(pendulum_text(), "ok.toml"));
}

TEST(ModelFileErrors, TomlSyntaxWithLineAndColumn) {
  EXPECT_TRUE(load_fails("bad_syntax.toml", "", "TOML syntax error at line 5, column"));
}

TEST(ModelFileErrors, UnreadableFile) {
  try {
    Model::load("/nonexistent/model.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/model.toml");
    EXPECT_NE(e.problem().find("cannot read the file"), std::string::npos) << e.what();
  }
}

TEST(ModelFileErrors, FormatMissing) {
  EXPECT_TRUE(fails(edit("format = \"fdi-model/1\"\n", ""), "format", "missing"));
}

TEST(ModelFileErrors, FormatWrong) {
  EXPECT_TRUE(fails(edit("\"fdi-model/1\"", "\"fdi-model/2\""), "format",
                    "is \"fdi-model/2\", expected \"fdi-model/1\" (line 2)"));
  EXPECT_TRUE(
      fails(edit("\"fdi-model/1\"", "\"fdi-scenario/1\""), "format", "another kind of fdi file"));
  EXPECT_TRUE(fails(edit("\"fdi-model/1\"", "1"), "format", "expected the string"));
}

TEST(ModelFileErrors, UnknownTopLevelKeyIsAnErrorWithSuggestion) {
  EXPECT_TRUE(load_fails("misspelt_key.toml", "paramters",
                         "unknown key (did you mean 'parameters'?) (line 6)"));
  EXPECT_TRUE(fails(edit("domain =", "domian ="), "domian", "did you mean 'domain'?"));
  EXPECT_TRUE(fails("zzz = 1\n" + pendulum_text(), "zzz", "unknown key (line 1)"));
}

TEST(ModelFileErrors, UnknownKeysInsideTables) {
  EXPECT_TRUE(fails(edit("Bw = ", "Bww = "), "matrices.Bww", "unknown key (did you mean 'Bw'?)"));
  EXPECT_TRUE(fails(edit("w = [\"xi\"]", "wn = [\"xi\"]"), "inputs.wn", "did you mean 'w'?"));
  EXPECT_TRUE(fails(edit("Bu = ", "B = "), "matrices.B", "unknown key (did you mean 'Bu'?)"));
  EXPECT_TRUE(fails(edit("{ nominal = 1.12,", "{ nominl = 1.12,"), "parameters.mc.nominl",
                    "did you mean 'nominal'?"));
  EXPECT_TRUE(fails(edit("sensor = ", "sensr = "), "faults[1].sensr", "did you mean 'sensor'?"));
}

TEST(ModelFileErrors, WrongNumberOfRows) {
  EXPECT_TRUE(
      load_fails("wrong_rows.toml", "matrices.A", "has 1 row, expected 2 (one per state: x1, x2)"));
  EXPECT_TRUE(fails(edit("C  = [[1, 0, 0, 0], ", "C  = ["), "matrices.C",
                    "has 3 rows, expected 4 (one per output: x_m, theta_m, xdot_m, thetadot_m)"));
}

TEST(ModelFileErrors, WrongNumberOfColumns) {
  EXPECT_TRUE(fails(edit("[0, \"mu*g/J\", \"-l*fc/J\", 0]]", "[0, \"mu*g/J\", \"-l*fc/J\"]]"),
                    "matrices.A[4]",
                    "has 3 entries, expected 4 (one per state: x, theta, xdot, thetadot)"));
  EXPECT_TRUE(fails(edit("Bu = [[0], ", "Bu = [[0, 1], "), "matrices.Bu[1]",
                    "has 2 entries, expected 1 (one per name in inputs.u: V)"));
  EXPECT_TRUE(fails(edit("Bw = ", "Bd = [[1], [0], [0], [0]]\nBw = "), "matrices.Bd[1]",
                    "expected 0 (inputs.d is empty)"));
}

TEST(ModelFileErrors, IllTypedEntries) {
  EXPECT_TRUE(fails(edit("A  = [[0, 0, 1, 0],", "A  = [[true, 0, 1, 0],"), "matrices.A[1][1]",
                    "expected a number or an expression string, found a boolean"));
  EXPECT_TRUE(fails(edit("A  = [[0, 0, 1, 0],", "A  = [[nan, 0, 1, 0],"), "matrices.A[1][1]",
                    "nan is not a finite number"));
  EXPECT_TRUE(fails(edit("A  = [[0, 0, 1, 0],", "A  = [5,"), "matrices.A[1]",
                    "expected a row (an array), found an integer"));
  EXPECT_TRUE(
      fails(edit("C  = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", "C = \"eye(4)\""),
            "matrices.C", "expected an array of rows"));
  EXPECT_TRUE(fails(edit("states  = [\"x\", ", "states  = [1, "), "states[1]",
                    "expected a name (a string), found an integer"));
  EXPECT_TRUE(fails(edit("l  = 0.402", "l  = true"), "parameters.l",
                    "expected a number, an expression string or a table"));
  EXPECT_TRUE(
      fails(edit("min = 1.0,", "min = \"1.0\","), "parameters.mc.min", "expected a number"));
  EXPECT_TRUE(fails(edit("name   = \"inverted", "name   = 3 #"), "name", "expected a string"));
}

TEST(ModelFileErrors, InvalidSignalName) {
  EXPECT_TRUE(fails(edit("[\"x\", \"theta\"", "[\"x 1\", \"theta\""), "states[1]",
                    "'x 1' is not a valid name"));
}

TEST(ModelFileErrors, UnknownParameterInAMatrixEntry) {
  EXPECT_TRUE(fails(edit("\"l*mu*g/J\"", "\"l*mu*gg/J\""), "matrices.A[3][2]",
                    "in \"l*mu*gg/J\": unknown parameter 'gg' (did you mean 'g'?)"));
}

TEST(ModelFileErrors, SignalNameInAMatrixEntry) {
  EXPECT_TRUE(fails(edit("\"mu*g/J\"", "\"mu*g/J*theta\""), "matrices.A[4][2]",
                    "'theta' is a state, not a parameter"));
}

TEST(ModelFileErrors, UnknownFunctionInAMatrixEntry) {
  EXPECT_TRUE(
      fails(edit("\"mu*g/J\"", "\"sqr(mu)\""), "matrices.A[4][2]", "unknown function 'sqr'"));
}

TEST(ModelFileErrors, ExpressionThatDoesNotParse) {
  EXPECT_TRUE(
      fails(edit("\"l*mu*g/J\"", "\"l*mu*g/\""), "matrices.A[3][2]",
            "in \"l*mu*g/\": column 8: expected a number, a name or '(', found the end of the "
            "expression (line "));
}

TEST(ModelFileErrors, NaNAtNominal) {
  EXPECT_TRUE(
      load_fails("nan_at_nominal.toml", "matrices.A[1][2]",
                 "\"sqrt(m - 1)\" evaluates to nan at the nominal parameter values (line 10)"));
}

TEST(ModelFileErrors, InfAtNominal) {
  EXPECT_TRUE(
      fails(edit("\"mu*g/J\"", "\"mu*g/(J - J)\""), "matrices.A[4][2]", "evaluates to inf"));
  EXPECT_TRUE(fails(edit("\"mu*g/J\"", "\"1/0\""), "matrices.A[4][2]", "evaluates to inf"));
}

TEST(ModelFileErrors, DerivedParameterNaNAtNominal) {
  EXPECT_TRUE(fails(edit("kv = \"2.5/17.463\"", "kv = \"log(-g)\""), "parameters.kv",
                    "evaluates to nan at the nominal parameter values"));
}

TEST(ModelFileErrors, UndefinedParameter) {
  EXPECT_TRUE(fails(edit("\"l^2 + J/(mc+mp)\"", "\"l^2 + JJ/(mc+mp)\""), "parameters.a",
                    "unknown parameter 'JJ' (did you mean 'J'?)"));
}

TEST(ModelFileErrors, CyclicParameters) {
  const std::string text = edit(edit("\"l^2 + J/(mc+mp)\"", "\"l^2 + J/(mc+mp) + 0*mu\""),
                                "\"l*(mc+mp)\"", "\"l*(mc+mp)*a/a\"");
  EXPECT_TRUE(fails(text, "parameters.a", "cyclic definition a -> mu -> a (line "));
}

TEST(ModelFileErrors, MinGreaterThanMax) {
  EXPECT_TRUE(fails(edit("min = 1.0,", "min = 1.3,"), "parameters.mc",
                    "min = 1.3 is greater than max = 1.25"));
}

TEST(ModelFileErrors, NominalOutsideInterval) {
  EXPECT_TRUE(fails(edit("nominal = 1.12", "nominal = 1.5"), "parameters.mc",
                    "nominal = 1.5 is outside [min, max] = [1, 1.25]"));
}

TEST(ModelFileErrors, UncertainParameterIncomplete) {
  EXPECT_TRUE(fails(edit(", max = 1.25 }", " }"), "parameters.mc", "missing max"));
  EXPECT_TRUE(
      fails(edit("l  = 0.402", "l  = { value = 0.402, min = 0.3 }"), "parameters.l", "not both"));
}

TEST(ModelFileErrors, DomainNotContinuousOrDiscrete) {
  EXPECT_TRUE(fails(edit("\"continuous\"", "\"continous\""), "domain",
                    "expected \"continuous\" or \"discrete\" (did you mean 'continuous'?)"));
}

TEST(ModelFileErrors, DiscreteWithoutTs) {
  EXPECT_TRUE(
      fails(edit("\"continuous\"", "\"discrete\""), "ts", "missing: a discrete-time model needs"));
}

TEST(ModelFileErrors, TsNotPositive) {
  const std::string discrete = edit("\"continuous\"", "\"discrete\"");
  EXPECT_TRUE(fails(edit(discrete, "# ts   = 0.01", "ts = 0"), "ts",
                    "is 0; the sample time must be a finite number > 0"));
  EXPECT_TRUE(
      fails(edit(discrete, "# ts   = 0.01", "ts = -0.01"), "ts", "must be a finite number > 0"));
  EXPECT_TRUE(
      fails(edit(discrete, "# ts   = 0.01", "ts = inf"), "ts", "must be a finite number > 0"));
  EXPECT_TRUE(fails(edit(discrete, "# ts   = 0.01", "ts = \"0.01\""), "ts", "expected a number"));
}

TEST(ModelFileErrors, TsForAContinuousModel) {
  EXPECT_TRUE(fails(edit("# ts   = 0.01", "ts = 0.01"), "ts", "domain is \"continuous\""));
}

TEST(ModelFileErrors, DuplicateNames) {
  EXPECT_TRUE(fails(edit("\"xdot\", ", "\"x\", "), "states[3]",
                    "'x' is already the name of a state (states[1])"));
  EXPECT_TRUE(
      fails(edit("[\"x_m\",", "[\"x\","), "outputs[1]", "already the name of a state (states[1])"));
  EXPECT_TRUE(fails(edit("u = [\"V\"]", "u = [\"x_m\"]"), "inputs.u[1]",
                    "already the name of an output (outputs[1])"));
  EXPECT_TRUE(fails(edit("w = [\"xi\"]", "w = [\"V\"]"), "inputs.w[1]",
                    "already the name of an input in inputs.u"));
}

TEST(ModelFileErrors, ParameterNamedLikeASignal) {
  EXPECT_TRUE(
      fails(edit("l  = 0.402", "l  = 0.402\nV = 1"), "parameters.V",
            "'V' is already the name of an input in inputs.u (inputs.u[1]); parameters and signals "
            "need distinct names"));
}

TEST(ModelFileErrors, FaultWithoutDefinition) {
  const std::string no_faults = pendulum_text().substr(0, pendulum_text().find("[[faults]]"));
  EXPECT_TRUE(fails(no_faults, "inputs.f[1]", "fault 'f_theta' has no definition"));
  EXPECT_TRUE(fails(edit("f = [\"f_theta\"]", "f = [\"f_theta\", \"f_x\"]"), "inputs.f[2]",
                    "fault 'f_x' has no definition"));
}

TEST(ModelFileErrors, FaultEntryNotInInputsF) {
  EXPECT_TRUE(fails(edit("name   = \"f_theta\"", "name   = \"f_thet\""), "faults[1].name",
                    "'f_thet' is not in inputs.f (did you mean 'f_theta'?)"));
}

TEST(ModelFileErrors, MixingMatricesWithFaultEntries) {
  EXPECT_TRUE(fails(edit("C  = [[1,", "Df = [[0], [1], [0], [0]]\nC  = [[1,"), "faults",
                    "the fault columns are given twice: by matrices.Df and by [[faults]]"));
}

TEST(ModelFileErrors, FaultEntryProblems) {
  EXPECT_TRUE(fails(pendulum_text() + "\n[[faults]]\nname = \"f_theta\"\nsensor = \"x_m\"\n",
                    "faults[2].name", "fault 'f_theta' is already defined by faults[1]"));
  EXPECT_TRUE(fails(edit("sensor = \"theta_m\"", "sensor = \"theta_m\"\nactuator = \"V\""),
                    "faults[1]", "either sensor or actuator, not both"));
  EXPECT_TRUE(fails(edit("sensor = \"theta_m\"", ""), "faults[1]", "missing sensor"));
  EXPECT_TRUE(fails(edit("name   = \"f_theta\"", ""), "faults[1]", "missing name"));
}

TEST(ModelFileErrors, UnknownSensor) {
  EXPECT_TRUE(fails(edit("sensor = \"theta_m\"", "sensor = \"theta\""), "faults[1].sensor",
                    "'theta' is not an output (did you mean 'theta_m'?)"));
}

TEST(ModelFileErrors, UnknownActuator) {
  EXPECT_TRUE(fails(edit("sensor = \"theta_m\"", "actuator = \"U\""), "faults[1].actuator",
                    "'U' is not a control input (inputs.u: V)"));
}

TEST(ModelFileErrors, UnknownNameInUnits) {
  EXPECT_TRUE(fails(pendulum_text() + "\n[units]\nthetaa = \"rad\"\n", "units.thetaa",
                    "'thetaa' is not a state, output, input or parameter (did you mean 'theta'?)"));
  EXPECT_TRUE(
      fails(pendulum_text() + "\n[units]\ntheta = 1\n", "units.theta", "expected a unit (a string)"));
}

TEST(ModelFileErrors, UnitGivenTwiceDifferently) {
  EXPECT_TRUE(
      fails(edit("l  = 0.402", "l  = { value = 0.402, unit = \"m\" }") + "\n[units]\nl = \"cm\"\n",
            "units.l", "\"cm\" differs from parameters.l.unit = \"m\""));
}

TEST(ModelFileErrors, UnknownNameInMeasurementBounds) {
  EXPECT_TRUE(
      fails(pendulum_text() + "\n[measurement_bounds]\ntheta = 0.01\n", "measurement_bounds.theta",
            "'theta' is not an output (bounds are per measured output) (did you mean 'theta_m'?)"));
}

TEST(ModelFileErrors, NegativeMeasurementBound) {
  EXPECT_TRUE(fails(pendulum_text() + "\n[measurement_bounds]\nx_m = -0.001\n", "measurement_bounds.x_m",
                    "is -0.001; a bound is the largest absolute measurement error, >= 0"));
  EXPECT_TRUE(fails(pendulum_text() + "\n[measurement_bounds]\nx_m = \"log(0)\"\n",
                    "measurement_bounds.x_m", "not a finite number"));
  EXPECT_TRUE(fails(pendulum_text() + "\n[measurement_bounds]\nx_m = \"2*pii\"\n",
                    "measurement_bounds.x_m", "unknown parameter 'pii'"));
}

TEST(ModelFileErrors, MissingRequiredParts) {
  EXPECT_TRUE(
      fails(edit("states  = [\"x\", \"theta\", \"xdot\", \"thetadot\"]", ""), "states", "missing"));
  EXPECT_TRUE(fails(edit("outputs = [", "outputz = ["), "outputz", "did you mean 'outputs'?"));
  const std::string no_a =
      edit(edit(edit(edit(edit("A  = [[0, 0, 1, 0],", ""), "      [0, 0, 0, 1],\n", ""),
                     "      [0, \"l*mu*g/J\", \"-a*fc/J\", 0],\n", ""),
                "      [0, \"mu*g/J\", \"-l*fc/J\", 0]]\n", ""),
           "", "");
  EXPECT_TRUE(fails(no_a, "matrices.A", "missing (the model has 4 states)"));
}

}  // namespace
}  // namespace fdi

// The spec file fdi-estimation/1: every error names the file, the key and the problem; defaults;
// derived sets; constants and derivatives in regression sets.
#include "fdi/estimation/estimation_spec.h"

#include <gtest/gtest.h>

#include "fdi/core/input_error.h"

namespace fdi::estimation {
namespace {

const std::string kHead = "format = \"fdi-estimation/1\"\nts = 0.1\nfaults = [\"y\", \"u\"]\n";
const std::string kSet = "[[sets]]\nname = \"s\"\noutput = \"y\"\nna = 1\ninputs = [{ signal = \"u\" }]\n";

void expect_error(const std::string& text, const std::string& message) {
  try {
    EstimationSpec::parse(text, "spec.toml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), "spec.toml");
  }
}

TEST(EstimationSpec, DefaultsAndParameterNames) {
  const EstimationSpec s = EstimationSpec::parse(kHead + kSet, "spec.toml");
  EXPECT_EQ(s.options().long_forgetting, 1.0);
  EXPECT_EQ(s.options().short_forgetting, 0.99);
  EXPECT_EQ(s.options().method, Method::els);
  EXPECT_EQ(s.options().rls.anti_windup, AntiWindup::information_floor);
  ASSERT_EQ(s.sets().size(), 1u);
  EXPECT_EQ(s.sets()[0].parameter_names(Method::els), (std::vector<std::string>{"a1", "b_u_0"}));
  EXPECT_EQ(s.sets()[0].symptom_parameters, (std::vector<std::string>{"a1", "b_u_0"}));
  EXPECT_EQ(s.signature_table().D, (std::vector<std::vector<int>>{{1}, {1}}));
  EXPECT_EQ(s.signals(), (std::vector<std::string>{"y", "u"}));
}

// Numbers are checked where read (issue 18): integers on their 64-bit value (4294967298 = 2^32 + 2
// was read as na = 2), der() orders without std::stoi (4294967297 threw out_of_range, exit 1),
// der(der(...)) of 10^5 levels without recursing, durations bounded in samples of ts (1e300 s was
// exported as -2^63 samples).
TEST(EstimationSpec, NumbersCheckedWhereRead) {
  const std::string set = "[[sets]]\nname = \"s\"\noutput = \"y\"\n";
  expect_error(kHead + set + "na = 4294967298\ninputs = [{ signal = \"u\" }]\n", "sets[1].na: must be in 0 .. 50");
  expect_error(kHead + set + "na = 1\nnc = -4294967296\ninputs = [{ signal = \"u\" }]\n", "sets[1].nc: must be in 0 .. 50");
  expect_error(kHead + set + "na = 1\ninputs = [{ signal = \"u\", nb = 4294967297 }]\n",
               "sets[1].inputs[1].nb: must be in 1 .. 50");
  expect_error(kHead + set + "na = 1\ninputs = [{ signal = \"u\", delay = 9223372036854775807 }]\n",
               "sets[1].inputs[1].delay: must be in 0 .. 1000");
  const std::string reg = "[[sets]]\nname = \"r\"\nkind = \"regression\"\noutput = \"y\"\nparameters = [\"p\"]\n";
  expect_error(kHead + reg + "regressors = [\"der(u, 4294967297)\"]\n", "der(x, k): k must be between 1 and 9");
  expect_error(kHead + reg + "regressors = [\"der(u, 00000000000000000000010)\"]\n", "k must be between 1 and 9");
  std::string nested;
  for (int i = 0; i < 100'000; ++i) nested += "der(";  // unclosed: never read past order 9
  nested += "u";
  expect_error(kHead + reg + "regressors = [\"" + nested + "\"]\n", "derivatives of order at most 9");
  expect_error(kHead + "isolation_delay = 1e300\n" + kSet, "isolation_delay: is 1e+300 s, more than 1e+12 samples of ts");
  expect_error(kHead + "warmup = 1e12\n" + kSet, "warmup: is 1e+12 s, more than 1e+12 samples");
  EXPECT_EQ(EstimationSpec::parse(kHead + "isolation_delay = 1e11\n" + kSet, "spec.toml").options().isolation_delay, 1e11);
  const auto ok = EstimationSpec::parse(kHead + reg + "regressors = [\"der(u, 09)\"]\n", "spec.toml");
  EXPECT_EQ(ok.sets().size(), 1u);
}

TEST(EstimationSpec, ErrorsNameTheKey) {
  expect_error("ts = 0.1\n", "format: missing");
  expect_error("format = \"fdi-model/1\"\n", "format: is \"fdi-model/1\", expected \"fdi-estimation/1\"");
  expect_error(kHead + "short_forgeting = 0.9\n" + kSet, "short_forgeting: unknown key (did you mean 'short_forgetting'?)");
  expect_error(kHead + "short_forgetting = 1.2\n" + kSet, "short_forgetting: is 1.2; a forgetting factor is in (0, 1]");
  expect_error("format = \"fdi-estimation/1\"\nfaults = [\"y\"]\n" + kSet, "ts: missing");
  expect_error(kHead, "sets: missing");
  expect_error(kHead + "[[sets]]\nname = \"s\"\noutput = \"y\"\nna = 1\ninputs = [{ signal = \"u\", nb = 0 }]\n",
               "sets[1].inputs[1].nb: must be in 1 .. 50");
  expect_error(kHead + "[[sets]]\nname = \"s\"\noutput = \"y\"\nna = 1\ninputs = [{ signal = \"y\" }]\n",
               "sets[1]: ARMAX set: signal y is the output and an input");
  expect_error(kHead + kSet + kSet, "sets[2].name: set s is defined twice");
  expect_error(kHead + "[[sets]]\nname = \"s\"\noutput = \"y\"\nna = 1\nsymptom_parameters = [\"a2\"]\n",
               "sets[1].symptom_parameters[1]: set s has no parameter a2");
  expect_error(kHead + "[[sets]]\nname = \"s\"\noutput = \"y\"\nna = 1\nsignature = [1]\n",
               "sets[1].signature: 1 entries for 2 faults");
  expect_error(kHead + "[[sets]]\nname = \"r\"\nkind = \"regression\"\noutput = \"y\"\nregressors = [\"u +\"]\nparameters = [\"p\"]\n",
               "sets[1].regressors[1]: \"u +\"");
  expect_error(kHead + "[[sets]]\nname = \"r\"\nkind = \"regression\"\noutput = \"y\"\nregressors = [\"der(u, 0)\"]\nparameters = [\"p\"]\n",
               "der(x, k): k must be between 1 and 9");
  expect_error(kHead + "[[sets]]\nname = \"r\"\nkind = \"regression\"\noutput = \"y\"\nregressors = [\"u\", \"y\"]\nparameters = [\"p\"]\n",
               "one parameter name per regressor");
  expect_error(kHead + kSet + "[[sets]]\nname = \"d\"\nderive = { from = \"s\", using = \"nope\" }\n",
               "sets[2].derive.using: unknown set \"nope\"");
  expect_error(kHead + kSet + "[[sets]]\nname = \"d\"\nderive = { from = \"s\", using = \"s\" }\n",
               "both sets have the output y");
  expect_error(kHead + "faults = [\"y\"]\n" + kSet, "TOML syntax error");
  expect_error(kHead + "[svf]\norder = 1\n[[sets]]\nname = \"r\"\nkind = \"regression\"\noutput = \"y\"\nregressors = [\"der(u, 2)\"]\nparameters = [\"p\"]\n",
               "svf.order: is 1 but a derivative of order 2 is used");
  expect_error(kHead + kSet + "[[residuals]]\nname = \"r1\"\nexpression = \"y - q*u\"\n[[residuals]]\nname = \"r1\"\nexpression = \"y\"\n",
               "residuals[2].name: residual r1 is defined twice");
}

TEST(EstimationSpec, RegressionSetsWithConstantsAndDerivatives) {
  const std::string text = kHead + "[constants]\nk = 2.5\n[[sets]]\nname = \"r\"\nkind = \"regression\"\n"
                                   "output = \"y - k*der(u)\"\nregressors = [\"u\", \"sign(der(y, 2))\"]\nparameters = [\"p\", \"q\"]\n";
  const EstimationSpec s = EstimationSpec::parse(text, "spec.toml");
  EXPECT_EQ(s.sets()[0].signals(), (std::vector<std::string>{"y", "u"}));  // k is a constant, not a signal
  EXPECT_EQ(s.constants().at("k"), 2.5);
  EXPECT_EQ(s.sets()[0].symptom_parameters, (std::vector<std::string>{"p", "q"}));
}

TEST(EstimationSpec, SetDerivedFromTheModelFile) {
  const std::string text = R"toml(format = "fdi-estimation/1"
ts = 0.1
faults = ["T1_m", "u1", "u2"]
[[sets]]
name = "Es4"
derive = { model = "model.toml", output = "T1_m", signals = ["u2", "u1"], neglect = [["Omega2", "T1"], ["Omega2", "T3"]] }
nc = 3
)toml";
  const EstimationSpec s = EstimationSpec::parse(text, "spec.toml", FDI_SOURCE_DIR "/designs/winding");
  const ArmaxStructure& a = s.sets()[0].armax;
  EXPECT_EQ(a.na, 3);
  EXPECT_EQ(a.nc, 3);
  EXPECT_EQ(a.inputs, (std::vector<ArmaxInput>{{"u2", 2, 2}, {"u1", 2, 2}}));
  EXPECT_NE(s.sets()[0].derived_from.find("model.toml"), std::string::npos);
  // Without the neglected couplings Omega2 depends on T3 (and so on u3): named.
  std::string bad = text;
  bad.replace(bad.find(", neglect"), bad.find(" }") - bad.find(", neglect"), "");
  try {
    EstimationSpec::parse(bad, "spec.toml", FDI_SOURCE_DIR "/designs/winding");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sets[1].derive: derive_set: T1_m depends on"), std::string::npos) << e.what();
  }
}

TEST(EstimationSpec, WithSetsSelectsAndRejectsUnknownNames) {
  const EstimationSpec s = EstimationSpec::load(FDI_SOURCE_DIR "/designs/winding/estimation.toml");
  EXPECT_EQ(s.with_sets({"Es2", "Es1"}).sets()[0].name, "Es2");
  EXPECT_THROW(s.with_sets({"Es9"}), std::invalid_argument);
  EXPECT_EQ(s.sets()[3].derived_from, "Es1 with Omega2_m eliminated by Es2");
}

}  // namespace
}  // namespace fdi::estimation

#include "fdi/model/model_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "fdi/core/input_error.h"
#include "fdi/core/status.h"
#include "fdi/model/sha256.h"
#include "matrix_compare.h"

namespace fdi {
namespace {

const std::string kModelData = FDI_SOURCE_DIR "/tests/unit/model/data/";

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Matrix rows(std::initializer_list<std::initializer_list<double>> r) {
  Matrix m(static_cast<Index>(r.size()), static_cast<Index>(r.begin()->size()));
  Index i = 0;
  for (const auto& row : r) {
    Index j = 0;
    for (double x : row) m(i, j++) = x;
    ++i;
  }
  return m;
}

// Each entry agrees with a number printed to 6 significant digits: |x - printed| <= half a unit
// in the 6th digit (plus a tiny absolute slack for printed zeros).
testing::AssertionResult matches_printed(const Matrix& x, const Matrix& printed) {
  if (x.rows() != printed.rows() || x.cols() != printed.cols())
    return testing::AssertionFailure() << "size " << x.rows() << "x" << x.cols();
  for (Index i = 0; i < x.rows(); ++i)
    for (Index j = 0; j < x.cols(); ++j) {
      const double p = printed(i, j);
      const double half_unit =
          p == 0 ? 1e-12 : 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(p))) - 5);
      if (std::abs(x(i, j) - p) > half_unit * (1 + 1e-9))
        return testing::AssertionFailure()
               << "(" << i << "," << j << "): " << x(i, j) << " vs printed " << p;
    }
  return testing::AssertionSuccess();
}

Model pendulum() { return Model::load(kModelData + "pendulum_contracts.toml"); }

// A small text model for the variants below.
std::string small(const std::string& extra_inputs, const std::string& extra_matrices,
                  const std::string& tail = "", const std::string& header = "") {
  return "format = \"fdi-model/1\"\nname = \"small\"\n" + header +
         "states = [\"x1\", \"x2\"]\noutputs = [\"y1\", \"y2\"]\n[inputs]\nu = [\"u1\", \"u2\"]\n" +
         extra_inputs +
         "[parameters]\nk = { nominal = 2, min = 1, max = 4 }\nc = \"3*k\"\n"
         "[matrices]\nA = [[0, 1], [\"-k\", \"-c\"]]\nBu = [[1, 0], [0, \"k\"]]\n"
         "C = [[1, 0], [0, 1]]\nDu = [[0, 0], [\"c\", 0]]\n" +
         extra_matrices + tail;
}

TEST(ModelFile, ContractsPendulumMatchesPrintedNumbers) {
  const Model m = pendulum();
  const StateSpace s = m.evaluate();
  // The derived numbers of designs/pendulum/README.md.
  EXPECT_TRUE(matches_printed(
      s.A(),
      rows({{0, 0, 1, 0}, {0, 0, 0, 1}, {0, 143.38, -0.634783, 0}, {0, 356.666, -1.47794, 0}})));
  const auto u = s.input_indices("u");
  ASSERT_EQ(u.size(), 1u);
  EXPECT_TRUE(matches_printed(s.B().col(u[0]), rows({{0}, {0}, {1.81751}, {4.23164}})));
  EXPECT_TRUE(
      matches_printed(s.B().col(s.input_index("xi")), rows({{0}, {0}, {1.81751}, {4.23164}})));
  EXPECT_EQ(s.C(), Matrix::Identity(4, 4));
  EXPECT_FALSE(s.is_descriptor());
  EXPECT_FALSE(s.is_discrete());
}

TEST(ModelFile, ContractsPendulumSignalsAndGroups) {
  const Model m = pendulum();
  EXPECT_EQ(m.name(), "inverted pendulum on a cart, angle-sensor fault (Tan & Habib)");
  EXPECT_EQ(m.domain(), Domain::continuous);
  EXPECT_EQ(m.states(), (std::vector<std::string>{"x", "theta", "xdot", "thetadot"}));
  EXPECT_EQ(m.inputs("u"), std::vector<std::string>{"V"});
  EXPECT_TRUE(m.inputs("d").empty());
  EXPECT_EQ(m.input_names(), (std::vector<std::string>{"V", "xi", "f_theta"}));
  EXPECT_THROW(m.inputs("q"), std::invalid_argument);
  const StateSpace s = m.evaluate();
  ASSERT_EQ(s.num_inputs(), 3);
  EXPECT_EQ(s.inputs()[0], (Signal{"V", "u", ""}));
  EXPECT_EQ(s.inputs()[1], (Signal{"xi", "w", ""}));
  EXPECT_EQ(s.inputs()[2], (Signal{"f_theta", "f", ""}));
  EXPECT_EQ(s.outputs()[1], (Signal{"theta_m", "y", ""}));
  EXPECT_EQ(s.states()[3], (Signal{"thetadot", "x", ""}));
  EXPECT_EQ(m.parameters().uncertain_names(), std::vector<std::string>{"mc"});
}

TEST(ModelFile, SensorFaultColumnIsAUnitVector) {
  const Model m = pendulum();
  ASSERT_EQ(m.faults().size(), 1u);
  EXPECT_EQ(m.faults()[0].kind, FaultDefinition::Kind::sensor);
  EXPECT_EQ(m.faults()[0].target, "theta_m");
  const StateSpace s = m.evaluate();
  const Index f = s.input_index("f_theta");
  EXPECT_EQ(s.B().col(f), Vector::Zero(4));
  EXPECT_EQ(s.D().col(f), (Vector(4) << 0, 1, 0, 0).finished());
}

TEST(ModelFile, EvaluatesAtANonNominalPoint) {
  const Model m = pendulum();
  const double l = 0.402, g = 9.81, mp = 0.11, fc = 0.05, J = 0.0136, kv = 2.5 / 17.463;
  for (double mc : {1.0, 1.2, 1.25}) {
    const StateSpace s = m.evaluate((Vector(1) << mc).finished());
    const double mu = l * (mc + mp), a = l * l + J / (mc + mp);
    EXPECT_DOUBLE_EQ(s.A()(2, 1), l * mu * g / J) << mc;
    EXPECT_DOUBLE_EQ(s.A()(3, 1), mu * g / J) << mc;
    EXPECT_DOUBLE_EQ(s.A()(2, 2), -a * fc / J) << mc;
    EXPECT_DOUBLE_EQ(s.A()(3, 2), -l * fc / J) << mc;  // does not depend on mc
    EXPECT_DOUBLE_EQ(s.B()(2, 0), kv * a / J) << mc;
  }
  EXPECT_THROW(m.evaluate(Vector(2)), std::invalid_argument);
}

TEST(ModelFile, NonFiniteEntryAwayFromNominalIsADomainError) {
  const Model m = Model::parse(
      "format = \"fdi-model/1\"\nstates = [\"x1\"]\noutputs = [\"y1\"]\n"
      "[parameters]\nm = { nominal = 1.5, min = 0.5, max = 2 }\n"
      "[matrices]\nA = [[\"-sqrt(m - 1)\"]]\nC = [[1]]\n",
      "sqrt.toml");
  EXPECT_NO_THROW(m.evaluate((Vector(1) << 1.0).finished()));
  try {
    m.evaluate((Vector(1) << 0.7).finished());
    FAIL() << "no NumericalError";
  } catch (const NumericalError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("sqrt.toml: matrices.A[1][1]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("evaluates to nan at m = 0.7"), std::string::npos) << msg;
  }
}

TEST(ModelFile, ActuatorAndSensorFaultColumns) {
  const Model m = Model::parse(small("f = [\"fa\", \"fs\", \"fb\"]\n", "",
                                     "[[faults]]\nname = \"fa\"\nactuator = \"u1\"\n"
                                     "[[faults]]\nname = \"fs\"\nsensor = \"y2\"\n"
                                     "[[faults]]\nname = \"fb\"\nactuator = \"u2\"\n"),
                               "act.toml");
  for (double k : {2.0, 3.5}) {
    const StateSpace s = m.evaluate((Vector(1) << k).finished());
    const Index u1 = s.input_index("u1"), u2 = s.input_index("u2");
    const Index fa = s.input_index("fa"), fs = s.input_index("fs"), fb = s.input_index("fb");
    EXPECT_EQ(s.B().col(fa), s.B().col(u1));
    EXPECT_EQ(s.D().col(fa), s.D().col(u1));
    EXPECT_EQ(s.D()(1, fa), 3 * k);  // Du[2][1] = c = 3k
    EXPECT_EQ(s.B().col(fb), s.B().col(u2));
    EXPECT_EQ(s.B()(1, fb), k);
    EXPECT_EQ(s.B().col(fs), Vector::Zero(2));
    EXPECT_EQ(s.D().col(fs), (Vector(2) << 0, 1).finished());
  }
  EXPECT_EQ(m.faults()[0].kind, FaultDefinition::Kind::actuator);
  EXPECT_EQ(m.faults()[2].target, "u2");
  EXPECT_FALSE(m.given("Bf"));
  EXPECT_EQ(m.matrix("Bf").cols(), 3);
}

TEST(ModelFile, FaultColumnsFromMatrices) {
  const Model m = Model::parse(small("f = [\"f1\"]\n", "Bf = [[0], [\"2*k\"]]\n"), "bf.toml");
  const StateSpace s = m.evaluate();
  const Index f = s.input_index("f1");
  EXPECT_EQ(s.B().col(f), (Vector(2) << 0, 4).finished());
  EXPECT_EQ(s.D().col(f), Vector::Zero(2));  // Df absent: zero
  EXPECT_EQ(m.faults()[0].kind, FaultDefinition::Kind::matrix);
  EXPECT_TRUE(m.given("Bf"));
  EXPECT_FALSE(m.given("Df"));
}

TEST(ModelFile, InputOrderIsUThenDThenWThenF) {
  const Model m = Model::parse(
      "format = \"fdi-model/1\"\nstates = [\"x1\"]\noutputs = [\"y1\"]\n"
      "[inputs]\nf = [\"f1\"]\nw = [\"w1\"]\nd = [\"d1\", \"d2\"]\nu = [\"u1\"]\n"
      "[matrices]\nA = [[-1]]\nBu = [[1]]\nBd = [[2, 3]]\nBw = [[4]]\nBf = [[5]]\nC = [[1]]\n"
      "Dd = [[0, 6]]\n",
      "order.toml");
  const StateSpace s = m.evaluate();
  EXPECT_EQ(s.input_names(), (std::vector<std::string>{"u1", "d1", "d2", "w1", "f1"}));
  EXPECT_EQ(s.B(), rows({{1, 2, 3, 4, 5}}));
  EXPECT_EQ(s.D(), rows({{0, 0, 6, 0, 0}}));
  EXPECT_EQ(s.input_indices("d"), (std::vector<Index>{1, 2}));
}

TEST(ModelFile, DescriptorE) {
  const Model m = Model::parse(small("", "E = [[1, 0], [0, 0]]\n"), "desc.toml");
  EXPECT_TRUE(m.has_descriptor());
  const StateSpace s = m.evaluate();
  EXPECT_TRUE(s.is_descriptor());
  EXPECT_EQ(s.E(), rows({{1, 0}, {0, 0}}));
  // Without E: the identity, a standard system.
  const StateSpace t = Model::parse(small("", ""), "std.toml").evaluate();
  EXPECT_FALSE(t.is_descriptor());
  EXPECT_EQ(t.E(), Matrix::Identity(2, 2));
}

TEST(ModelFile, DiscreteModel) {
  const Model m =
      Model::parse(small("", "", "", "domain = \"discrete\"\nts = 0.05\n"), "disc.toml");
  EXPECT_EQ(m.domain(), Domain::discrete);
  EXPECT_EQ(m.ts(), 0.05);
  const StateSpace s = m.evaluate();
  EXPECT_TRUE(s.is_discrete());
  EXPECT_EQ(s.ts(), 0.05);
}

TEST(ModelFile, UnitsAndMeasurementBounds) {
  const Model m = Model::parse(small("", "",
                                     "[units]\nx1 = \"m\"\nu1 = \"V\"\nc = \"N/m\"\n"
                                     "[measurement_bounds]\ny1 = 0.001\ny2 = \"2*pi/5000\"\n"),
                               "units.toml");
  EXPECT_EQ(m.unit("x1"), "m");
  EXPECT_EQ(m.unit("c"), "N/m");
  EXPECT_EQ(m.unit("x2"), "");
  EXPECT_EQ(m.measurement_bound("y1"), 0.001);
  EXPECT_DOUBLE_EQ(*m.measurement_bound("y2"), 2 * std::numbers::pi / 5000);
  EXPECT_FALSE(m.measurement_bound("x1"));
  const StateSpace s = m.evaluate();
  EXPECT_EQ(s.states()[0].unit, "m");
  EXPECT_EQ(s.inputs()[0].unit, "V");
}

TEST(ModelFile, ParameterTableForms) {
  const Model m = Model::parse(
      "format = \"fdi-model/1\"\nstates = [\"x1\"]\noutputs = [\"y1\"]\n"
      "[parameters]\nR = { value = 1.5, unit = \"ohm\" }\nL = { value = \"2*R\" }\n"
      "J = { nominal = 1, min = 0.5, max = 2, unit = \"kg m^2\" }\n"
      "[matrices]\nA = [[\"-R/L/J\"]]\nC = [[1]]\n",
      "forms.toml");
  EXPECT_EQ(m.unit("R"), "ohm");
  EXPECT_EQ(m.unit("J"), "kg m^2");
  EXPECT_DOUBLE_EQ(m.evaluate().A()(0, 0), -1.5 / 3.0);
  EXPECT_EQ(m.parameters().uncertain_names(), std::vector<std::string>{"J"});
}

TEST(ModelFile, DefaultsForNameAndDomain) {
  const Model m = Model::parse(
      "format = \"fdi-model/1\"\nstates = []\noutputs = [\"y\"]\n[inputs]\nu = [\"u\"]\n"
      "[matrices]\nDu = [[2]]\n",
      "some/dir/static_gain.toml");
  EXPECT_EQ(m.name(), "static_gain");
  EXPECT_EQ(m.domain(), Domain::continuous);
  const StateSpace s = m.evaluate();
  EXPECT_EQ(s.order(), 0);
  EXPECT_EQ(s.D(), rows({{2}}));
}

TEST(ModelFile, ProvenanceSourceAndSha256) {
  const std::string path = kModelData + "pendulum_contracts.toml";
  const Model m = Model::load(path);
  EXPECT_EQ(m.source(), path);
  EXPECT_EQ(m.sha256(), sha256_hex(read(path)));
  EXPECT_EQ(m.sha256().size(), 64u);
  const Model p = Model::parse(read(path), "label");
  EXPECT_EQ(p.source(), "label");
  EXPECT_EQ(p.sha256(), m.sha256());
}

TEST(ModelFile, MatricesAsExpressionGrids) {
  const Model m = pendulum();
  const ExpressionMatrix& A = m.matrix("A");
  EXPECT_EQ(A.rows(), 4);
  EXPECT_TRUE(A(0, 2).is_constant());
  EXPECT_EQ(A(2, 1).text(), "l*mu*g/J");
  // A depends on mc (through mu and a) only via derived parameters: the entries list those.
  const auto& p = m.parameters();
  const auto vars = A.variables();
  EXPECT_NE(std::find(vars.begin(), vars.end(), *p.index("mu")), vars.end());
  EXPECT_TRUE(m.matrix("Bd").cols() == 0 && m.matrix("Bd").rows() == 4);
  EXPECT_TRUE(m.matrix("E").evaluate({}).isIdentity());
  EXPECT_THROW(m.matrix("B"), std::invalid_argument);
}

// Re-evaluation over the uncertainty box is cheap and reuses the result storage; a benchmark
// can time the same loop (no timing assertion here).
TEST(ModelFile, ManyEvaluationsReuseStorage) {
  const Model m = pendulum();
  const auto& p = m.parameters();
  ModelMatrices out;
  m.evaluate(p.nominal(), out);
  const double* a = out.A.data();
  const double* b = out.B.data();
  const double* q = out.parameters.data();
  Vector mc(1);
  double sum = 0;
  constexpr int kRuns = 10000;
  for (int k = 0; k < kRuns; ++k) {
    mc[0] = p.lower()[0] + (p.upper()[0] - p.lower()[0]) * k / (kRuns - 1);
    m.evaluate(mc, out);
    sum += out.A(3, 1);
  }
  EXPECT_EQ(out.A.data(), a);
  EXPECT_EQ(out.B.data(), b);
  EXPECT_EQ(out.parameters.data(), q);
  EXPECT_DOUBLE_EQ(out.A(3, 1), 0.402 * (1.25 + 0.11) * 9.81 / 0.0136);  // mu*g/J at mc = max
  EXPECT_GT(sum, 0);
  // The same count of full StateSpace results (signals included).
  Index states = 0;
  for (int k = 0; k < kRuns; ++k) states += m.evaluate(mc).order();
  EXPECT_EQ(states, 4 * kRuns);
}

TEST(ModelFile, UncertaintyBoxFollowsTheFileOrderNotTheAlphabet) {
  const Model m = Model::parse(
      "format = \"fdi-model/1\"\nstates = [\"x1\"]\noutputs = [\"y1\"]\n"
      "[parameters]\nzeta = { nominal = 1, min = 0, max = 2 }\nk = 3\n"
      "alpha = { nominal = 5, min = 4, max = 6 }\nmid = { nominal = 0, min = -1, max = 1 }\n"
      "[matrices]\nA = [[\"-zeta*alpha + mid\"]]\nC = [[1]]\n",
      "order.toml");
  EXPECT_EQ(m.parameters().uncertain_names(), (std::vector<std::string>{"zeta", "alpha", "mid"}));
  EXPECT_EQ(m.parameters().names(), (std::vector<std::string>{"zeta", "k", "alpha", "mid"}));
  EXPECT_EQ(m.evaluate((Vector(3) << 2, 4, 1).finished()).A()(0, 0), -7.0);
}

// Every plant model of designs/ (designs/<plant>/model*.toml) loads and evaluates, at the
// nominal point and at the two extreme corners of its box.
TEST(ModelFile, AllDesignModelsLoad) {
  namespace fs = std::filesystem;
  const fs::path designs = fs::path(FDI_SOURCE_DIR) / "designs";
  if (!fs::is_directory(designs)) GTEST_SKIP() << "no designs/";
  int count = 0;
  for (const auto& plant : fs::directory_iterator(designs)) {
    if (!plant.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(plant.path())) {
      const std::string name = file.path().filename().string();
      if (name.rfind("model", 0) != 0 || file.path().extension() != ".toml") continue;
      SCOPED_TRACE(file.path().string());
      try {
        const Model m = Model::load(file.path().string());
        const auto& p = m.parameters();
        for (const Vector& point : {p.nominal(), p.lower(), p.upper()}) {
          const StateSpace s = m.evaluate(point);
          EXPECT_TRUE(s.A().allFinite() && s.B().allFinite() && s.C().allFinite() &&
                      s.D().allFinite());
          EXPECT_EQ(s.order(), static_cast<Index>(m.states().size()));
        }
        ++count;
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
      }
    }
  }
  EXPECT_GT(count, 0);
}

}  // namespace
}  // namespace fdi

// Sigma plots: the curves are the singular values of the maps they name, by their definition
// evaluated another way (pointwise products of frequency responses, no series connection or
// minimal realization; analytic values for a diagonal system); the frequency range follows its
// rule; bad input names the file and key; the SVG has a panel and a titled group per curve.
#include "fdi/evaluation/sigma_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fdi/analysis/frequency_response.h"
#include "fdi/core/input_error.h"
#include "fdi/selection/robustness.h"
#include "fdi/synthesis/performance.h"

namespace fdi {
namespace {

// Two states, every group, one uncertain parameter in A and Bu.
const char* const kPlant = R"(format = "fdi-model/1"
domain = "continuous"
states = ["x1", "x2"]
outputs = ["y1", "y2"]
[inputs]
u = ["u1"]
d = ["d1"]
w = ["w1"]
f = ["f1", "f2"]
[parameters]
k = { nominal = 1.5, min = 1.0, max = 2.0 }
[matrices]
A  = [[-1, 0.5], [0, "-2*k"]]
Bu = [[1], ["k"]]
Bd = [[0], [1]]
Bw = [[0.2], [0.1]]
C  = [[1, 0], [0, 1]]
[[faults]]
name = "f1"
sensor = "y1"
[[faults]]
name = "f2"
actuator = "u1"
)";

StateSpace generator(Matrix A, Matrix B, Matrix C, Matrix D, std::vector<std::string> names) {
  StateSpace Q(std::move(A), std::move(B), std::move(C), std::move(D));
  Signals in;
  for (const auto& n : names) in.push_back({n, n[0] == 'u' ? "u" : "y", ""});
  Q.set_inputs(in);
  Q.set_output_group("r");
  return Q;
}

DesignSpec design_of(const StateSpace& Q) {
  DesignSpec d;
  d.faults = {"f1", "f2"};
  ResidualGeneratorSpec g;
  g.name = "r1";
  g.signature = {1, 1};
  g.system = Q;
  d.generators.push_back(g);
  return d;
}

// Reads y2, u1, y1 (not in the plant's order): Q(s) = (s + 3)^-1 [1 -1 0.5] + [0.3 0.1 0].
StateSpace hand_q() {
  Matrix A(1, 1), B(1, 3), C(1, 1), D(1, 3);
  A << -3;
  B << 1, -1, 0.5;
  C << 1;
  D << 0.3, 0.1, 0;
  return generator(A, B, C, D, {"y2", "u1", "y1"});
}

// Q(jw) applied to [G_cols(jw); U] with Q's inputs matched by name (y1, y2 outputs, u1 the control).
CMatrix product(const StateSpace& Q, const CMatrix& G, const CMatrix& U, double w) {
  const CMatrix Qw = FrequencyResponse(Q).at_frequency(w);
  CMatrix M(3, G.cols());
  M.row(0) = G.row(1);
  M.row(1) = U.row(0);
  M.row(2) = G.row(0);
  return Qw * M;
}

double smax(const CMatrix& M) { return Eigen::JacobiSVD<CMatrix>(M).singularValues()(0); }

TEST(SigmaPlot, SingularValuesOfADiagonalSystemAreItsGains) {
  // G = diag(1/(s+1), 2/(s+10)): sigma = the two gains, larger first.
  Matrix A(2, 2), B = Matrix::Identity(2, 2), C(2, 2), D = Matrix::Zero(2, 2);
  A << -1, 0, 0, -10;
  C << 1, 0, 0, 2;
  const Vector w = (Vector(4) << 0.01, 1.0, 3.0, 100.0).finished();
  const Matrix s = singular_values(StateSpace(A, B, C, D), w);
  ASSERT_EQ(s.rows(), 2);
  for (Index i = 0; i < w.size(); ++i) {
    const double g1 = 1 / std::hypot(w(i), 1.0), g2 = 2 / std::hypot(w(i), 10.0);
    EXPECT_NEAR(s(0, i), std::max(g1, g2), 1e-15);
    EXPECT_NEAR(s(1, i), std::min(g1, g2), 1e-15);
  }
}

TEST(SigmaPlot, FrequencyRangeIsOneDecadeBeyondThePolesAndZeros) {
  // Poles 0 (an integrator: left out), -0.5 and -200; zero at -3000.
  Matrix A = Matrix::Zero(3, 3), B(3, 1), C(1, 3), D = Matrix::Zero(1, 1);
  A(1, 1) = -0.5;
  A(2, 2) = -200;
  B << 1, 1, 1;
  C << 1, 1, 1;
  const StateSpace G(A, B, C, D);
  const auto [lo, hi] = sigma_frequency_range({G}, {});
  EXPECT_DOUBLE_EQ(lo, 0.01);  // 10^(floor(log10 0.5) - 1)
  EXPECT_DOUBLE_EQ(hi, 1e4);   // 10^(ceil(log10 200) + 1)
  // Zero of (s + 3000) / (s + 1): the fast zero widens the range.
  Matrix a1(1, 1), b1(1, 1), c1(1, 1), d1(1, 1);
  a1 << -1;
  b1 << 1;
  c1 << 2999;
  d1 << 1;
  const StateSpace Z(a1, b1, c1, d1);
  EXPECT_DOUBLE_EQ(sigma_frequency_range({Z}, {Z}).second, 1e5);
  EXPECT_DOUBLE_EQ(sigma_frequency_range({Z}, {}).second, 10.0);
  // Discrete at ts = 0.1: capped at the Nyquist frequency pi / ts.
  const StateSpace Gd(Matrix::Constant(1, 1, 0.5), b1, c1, d1, 0.1);
  const auto [dlo, dhi] = sigma_frequency_range({Gd}, {});
  EXPECT_DOUBLE_EQ(dhi, std::numbers::pi / 0.1);
  EXPECT_DOUBLE_EQ(dlo, 0.1);  // |log 0.5| / 0.1 = 6.93: 10^(0 - 1), below w_max / 100
  EXPECT_LT(dlo, dhi);
}

TEST(SigmaPlot, PlantCurvesAreTheGroupsSingularValues) {
  const Model model = Model::parse(kPlant, "plant.toml");
  SigmaOptions o;
  o.points = 25;
  const SigmaData d = plant_sigma(model, o);
  ASSERT_EQ(d.panels.size(), 4u);
  const StateSpace G = model.evaluate();
  const char* groups[] = {"u", "d", "w", "f"};
  for (std::size_t p = 0; p < 4; ++p) {
    const SigmaCurve& c = d.panels[p].curves.at(0);
    EXPECT_EQ(c.map, std::string("G") + groups[p]);
    const FrequencyResponse fr(G.input_group(groups[p]));
    for (Index i = 0; i < d.freqs.size(); ++i) {
      const Vector s = Eigen::JacobiSVD<CMatrix>(fr.at_frequency(d.freqs(i))).singularValues();
      ASSERT_EQ(c.sigma.rows(), s.size());
      for (Index r = 0; r < s.size(); ++r) EXPECT_NEAR(c.sigma(r, i), s(r), 1e-12 * s(0));
    }
  }
  // Poles -1, -3 and the zeros: [0.1, 100] at least, log-spaced with both ends.
  EXPECT_LE(d.freqs(0), 0.1);
  EXPECT_GE(d.freqs(d.freqs.size() - 1), 100.0);
  for (Index i = 1; i + 1 < d.freqs.size(); ++i)
    EXPECT_NEAR(std::log(d.freqs(i + 1) / d.freqs(i)), std::log(d.freqs(i) / d.freqs(i - 1)), 1e-12);
}

TEST(SigmaPlot, DesignCurvesAreTheInternalFormAndTheLeakTheWorstVertex) {
  const Model model = Model::parse(kPlant, "plant.toml");
  const StateSpace Q = hand_q();
  SigmaOptions o;
  o.points = 30;
  const SigmaData d = design_sigma(design_of(Q), "design.json", model, o);
  ASSERT_EQ(d.panels.size(), 1u);
  const SigmaPanel& p = d.panels[0];
  ASSERT_EQ(p.curves.size(), 5u);  // Rf f1, Rf f2, Rw, Rd, leak
  EXPECT_EQ(p.curves[0].label, "Rf f1");
  EXPECT_EQ(p.curves[1].label, "Rf f2");
  EXPECT_EQ(p.curves[2].map, "Rw");
  EXPECT_EQ(p.curves[3].map, "Rd");
  EXPECT_EQ(p.curves[4].map, "leak");
  const StateSpace G = model.evaluate();
  const FrequencyResponse Gf(G.input_group("f")), Gw(G.input_group("w")), Gd(G.input_group("d"));
  const double lo = model.parameters().lower()(0), hi = model.parameters().upper()(0);
  const StateSpace G_lo = model.evaluate(Vector::Constant(1, lo)), G_hi = model.evaluate(Vector::Constant(1, hi));
  double leak_above_nominal = 0;
  for (Index i = 0; i < d.freqs.size(); ++i) {
    const double w = d.freqs(i);
    const CMatrix F = Gf.at_frequency(w);
    for (Index j = 0; j < 2; ++j) {
      const CMatrix R = product(Q, F.col(j), CMatrix::Zero(1, 1), w);
      EXPECT_NEAR(p.curves[static_cast<std::size_t>(j)].sigma(0, i), R.norm(), 1e-12 * (1 + R.norm()));
    }
    const CMatrix Rw = product(Q, Gw.at_frequency(w), CMatrix::Zero(1, 1), w);
    EXPECT_NEAR(p.curves[2].sigma(0, i), Rw.norm(), 1e-12 * (1 + Rw.norm()));
    const CMatrix Rd = product(Q, Gd.at_frequency(w), CMatrix::Zero(1, 1), w);
    EXPECT_NEAR(p.curves[3].sigma(0, i), Rd.norm(), 1e-12 * (1 + Rd.norm()));
    // Leak: max over the two vertices of sigma_max(Q [Gu Gd; I 0]).
    auto at_vertex = [&](const StateSpace& Gv) {
      CMatrix Gud(2, 2), U = CMatrix::Zero(1, 2);
      Gud.col(0) = FrequencyResponse(Gv.input_group("u")).at_frequency(w);
      Gud.col(1) = FrequencyResponse(Gv.input_group("d")).at_frequency(w);
      U(0, 0) = 1;
      return smax(product(Q, Gud, U, w));
    };
    const double want = std::max(at_vertex(G_lo), at_vertex(G_hi));
    EXPECT_NEAR(p.curves[4].sigma(0, i), want, 1e-12 * want);
    CMatrix Gud(2, 2), U = CMatrix::Zero(1, 2);
    Gud.col(0) = FrequencyResponse(G.input_group("u")).at_frequency(w);
    Gud.col(1) = Gd.at_frequency(w);
    U(0, 0) = 1;
    leak_above_nominal = std::max(leak_above_nominal, p.curves[4].sigma(0, i) - smax(product(Q, Gud, U, w)));
  }
  EXPECT_GT(leak_above_nominal, 0.0);  // the vertices are not the nominal point
}

TEST(SigmaPlot, MoreVerticesThanTheLimitTakeAFixedStride) {
  // max_vertices = 1 of the 2: the stride keeps vertex 0 (every parameter at its lower bound).
  const Model model = Model::parse(kPlant, "plant.toml");
  const StateSpace Q = hand_q();
  SigmaOptions o;
  o.points = 12;
  o.maps = {"leak"};
  o.max_vertices = 1;
  const SigmaData d = design_sigma(design_of(Q), "design.json", model, o);
  ASSERT_EQ(d.panels.at(0).curves.size(), 1u);
  EXPECT_EQ(d.panels[0].notes.at(0), "leak: max over 1 of the 2 vertices of the box");
  const Matrix lo = singular_values(uncertainty_map(model, generator_on_reads(fault_plant(model.evaluate()), Q),
                                                    model.parameters().lower()),
                                    d.freqs);
  for (Index i = 0; i < d.freqs.size(); ++i) EXPECT_EQ(d.panels[0].curves[0].sigma(0, i), lo(0, i));
}

TEST(SigmaPlot, BadInputNamesTheFileAndKey) {
  const Model model = Model::parse(kPlant, "plant.toml");
  Matrix B(1, 3);
  B << 1, 2, 3;
  const StateSpace bad = generator(Matrix::Constant(1, 1, -1), B, Matrix::Ones(1, 1), Matrix::Zero(1, 3), {"y1", "y9", "u1"});
  try {
    design_sigma(design_of(bad), "design.json", model);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "design.json");
    EXPECT_EQ(e.key(), "residual_generators[0].inputs[1]");
  }
  DesignSpec none = design_of(hand_q());
  none.generators.clear();
  EXPECT_THROW(design_sigma(none, "design.json", model), InputError);
  // A model without the group asked for.
  const Model mw = Model::parse(R"(format = "fdi-model/1"
domain = "continuous"
states = ["x1"]
outputs = ["y1", "y2"]
[inputs]
u = ["u1"]
f = ["f1", "f2"]
[matrices]
A = [[-1]]
Bu = [[1]]
C = [[1], [2]]
Bf = [[0, 1]]
Df = [[1, 0], [0, 0]]
)", "no_w.toml");
  SigmaOptions o;
  o.maps = {"Rw"};
  try {
    design_sigma(design_of(hand_q()), "design.json", mw, o);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "no_w.toml");
    EXPECT_EQ(e.key(), "inputs.w");
  }
  o.maps = {"Gw"};
  EXPECT_THROW(plant_sigma(mw, o), InputError);
  o.maps = {"Gq"};
  EXPECT_THROW(plant_sigma(model, o), std::invalid_argument);
}

TEST(SigmaPlot, SvgHasAPanelPerGeneratorAndATitledGroupPerCurve) {
  const Model model = Model::parse(kPlant, "plant.toml");
  SigmaOptions o;
  o.points = 40;
  const SigmaData d = design_sigma(design_of(hand_q()), "design.json", model, o);
  const std::string svg = sigma_svg(d);
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto p = svg.find(what); p != std::string::npos; p = svg.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<title>r1: "), 5u);
  EXPECT_EQ(count("<title>r1: Rf f1</title>"), 1u);
  EXPECT_EQ(count(">frequency [rad/s]</text>"), 1u);
  EXPECT_EQ(count(">singular value</text>"), 1u);
  EXPECT_GE(count("<polyline"), 5u);
  EXPECT_EQ(count("stroke=\"#333\""), 1u);  // one panel frame
}

}  // namespace
}  // namespace fdi

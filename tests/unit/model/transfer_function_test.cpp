// Transfer-function models: expressions of s (z) become fractions; the exact realization
// reproduces every entry at sampled points (certificate: C (l E - A)^-1 B + D = G(l) to 1e-12
// relative); [transfer] in model files, with the errors naming the key.
#include "fdi/model/transfer_function.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <string>

#include "fdi/core/input_error.h"
#include "fdi/core/status.h"
#include "fdi/model/model_file.h"

namespace fdi {
namespace {

// The expression compiled with s in slot 0 and k in slot 1.
RationalFunction fraction(const std::string& text, double k = 2.0) {
  const Expression e = Expression::compile(text, [](std::string_view n) -> std::optional<std::size_t> {
    if (n == "s") return 0;
    if (n == "k") return 1;
    return std::nullopt;
  });
  const double values[2] = {0.0, k};
  return evaluate_rational(e, values, 0);
}

// The transfer matrix of a realization at l (an independent evaluation: an LU solve).
CMatrix response(const Matrix& A, const Matrix& E, const Matrix& B, const Matrix& C,
                 const Matrix& D, Complex l) {
  if (A.rows() == 0) return D.cast<Complex>();
  const CMatrix P = l * E.cast<Complex>() - A.cast<Complex>();
  return C.cast<Complex>() * P.partialPivLu().solve(B.cast<Complex>()) + D.cast<Complex>();
}

const Complex kPoints[] = {{0.3, 0.7}, {-1.1, 2.0}, {0.0, 2.5}, {4.0, -1.0}, {-0.5, 0.0}};

// Worst relative difference between the realization and the entries over kPoints.
double realization_error(const ExactRealization& r, const std::vector<RationalFunction>& g,
                         Index rows, Index cols) {
  double worst = 0.0;
  for (Complex l : kPoints) {
    const CMatrix R = response(r.A, r.E, r.B, r.C, r.D, l);
    CMatrix G(rows, cols);
    for (Index j = 0; j < cols; ++j)
      for (Index i = 0; i < rows; ++i) G(i, j) = evaluate_at(g[static_cast<std::size_t>(j * rows + i)], l);
    worst = std::max(worst, (R - G).norm() / std::max(G.norm(), 1e-300));
  }
  return worst;
}

TEST(TransferFunction, ExpressionsBecomeFractions) {
  const RationalFunction a = fraction("(s+1)/(s-2)");
  EXPECT_EQ(a.num, (Polynomial{1.0, 1.0}));
  EXPECT_EQ(a.den, (Polynomial{-2.0, 1.0}));
  const RationalFunction b = fraction("2*s^2 + k");
  EXPECT_EQ(b.num, (Polynomial{2.0, 0.0, 2.0}));
  EXPECT_EQ(b.den, (Polynomial{1.0}));
  const RationalFunction c = fraction("k/(s + k)", 3.0);
  EXPECT_EQ(c.num, (Polynomial{3.0}));
  EXPECT_EQ(c.den, (Polynomial{3.0, 1.0}));
  const RationalFunction d = fraction("s^-2");
  EXPECT_EQ(d.num, (Polynomial{1.0}));
  EXPECT_EQ(d.den, (Polynomial{0.0, 0.0, 1.0}));
  // Functions of parameters only: the expression layer's values.
  const RationalFunction e = fraction("sqrt(k)*s + max(k, 1) - (k > 1)", 4.0);
  EXPECT_EQ(e.num, (Polynomial{3.0, 2.0}));
  // The leading coefficient cancelled by a difference is zero: s/(s+1) - 1 is proper.
  const RationalFunction f = fraction("s/(s+1) - 1");
  EXPECT_EQ(f.num.size(), 1u);
  EXPECT_EQ(f.num[0], -1.0);
  EXPECT_EQ(fraction("s - s").num, (Polynomial{0.0}));
}

// The TransferError of `text` ("no error" when there is none).
std::string problem(const std::string& text) {
  try {
    (void)fraction(text);
  } catch (const TransferError& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

TEST(TransferFunction, ProblemsOfAnEntryAreNamed) {
  EXPECT_EQ(problem("sqrt(s)"), "the variable inside sqrt");
  EXPECT_EQ(problem("s < 1"), "the variable inside <");
  EXPECT_EQ(problem("1/(s - s)"), "division by zero");
  EXPECT_EQ(problem("k^s"), "the variable in an exponent");
  EXPECT_NE(problem("s^0.5").find("integer exponent"), std::string::npos);
  EXPECT_NE(problem("s^65").find("at most 64"), std::string::npos);
  EXPECT_EQ(problem("(s+1)*(1/0)"), "a coefficient is not finite");
}

TEST(TransferFunction, DegreesAndOrderWithinTransferLimits) {
  // The degree is checked at each product: s^64 is accepted, s^64*s and s^64*s^64*... are
  // refused at the first product above the limit, as are denominators and sums that grow there.
  EXPECT_EQ(fraction("s^64").num.size(), 65u);
  const std::string above = "above the limit 64 (TransferLimits::max_degree)";
  EXPECT_EQ(problem("s^64*s"), "a polynomial of degree 65, " + above);
  EXPECT_EQ(problem("s^64*s^64*s^64*s^64*s^64*s^64*s^64*s^64*s^64*s^64"),
            "a polynomial of degree 128, " + above);
  EXPECT_EQ(problem("1/((s+1)^40*(s+2)^40)"), "a polynomial of degree 80, " + above);
  EXPECT_NE(problem("1/(s+1)^40 + 1/(s+2)^40").find(above), std::string::npos);
  EXPECT_EQ(problem("0*s^64*s^64"), "no error");  // the zero product has no degree
  // The order: n states for a denominator of degree n, k + 1 more for a polynomial part of degree k.
  EXPECT_EQ(realization_order(fraction("1/(s+1)^3")), 3u);
  EXPECT_EQ(realization_order(fraction("s^3/(s+1)")), 1u + 3u);
  EXPECT_EQ(realization_order(fraction("0")), 0u);
  const int limit = TransferLimits::max_realization_order;
  std::vector<RationalFunction> g(static_cast<std::size_t>(limit), fraction("1/(s+1)"));
  EXPECT_EQ(realize_transfer(g, limit, 1).A.rows(), limit);
  g.push_back(fraction("1/(s+1)"));
  try {
    (void)realize_transfer(g, limit + 1, 1);
    ADD_FAILURE() << "no error at order " << limit + 1;
  } catch (const TransferError& e) {
    EXPECT_EQ(std::string(e.what()), "an exact realization of order " + std::to_string(limit + 1) +
                                         ", above the limit " + std::to_string(limit) +
                                         " (TransferLimits::max_realization_order)");
  }
}

TEST(TransferFunction, RealizationReproducesEveryEntry) {
  // Proper, strictly proper, polynomial (s^3), improper rational, zero and constant entries.
  const std::vector<std::string> texts = {"(s+1)/(s-2)", "s^3 - 2*s + 1", "0",
                                          "(s^2+3)/(s+2)", "1/((s+1)*(s^2+s+4))", "5"};
  std::vector<RationalFunction> g;
  for (const auto& t : texts) g.push_back(fraction(t));
  const ExactRealization r = realize_transfer(g, 3, 2);
  EXPECT_FALSE(r.proper);
  // Orders: 1 + (3 + 1) + 0 + (1 + 2) + 3 + 0 states.
  EXPECT_EQ(r.A.rows(), 1 + 4 + 0 + 3 + 3);
  EXPECT_LE(realization_error(r, g, 3, 2), 1e-12);
  // A proper matrix gives E = I.
  const std::vector<RationalFunction> p = {fraction("(s+1)/(s-2)"), fraction("(s+2)/(s-3)")};
  const ExactRealization rp = realize_transfer(p, 2, 1);
  EXPECT_TRUE(rp.proper);
  EXPECT_TRUE(rp.E.isIdentity(0.0));
  EXPECT_LE(realization_error(rp, p, 2, 1), 1e-12);
  EXPECT_THROW((void)realize_transfer(p, 2, 2), std::invalid_argument);
}

const char* const kExample54 = R"toml(format = "fdi-model/1"
name = "Varga Example 5.4"
domain = "continuous"
outputs = ["y1", "y2"]
[inputs]
u = ["u1"]
d = ["d1"]
f = ["f1", "f2"]
[parameters]
a = { nominal = 2.0, min = 1.5, max = 2.5 }
[transfer]
u = [["(s+1)/(s-a)"], ["(s+2)/(s-3)"]]
d = [["(s-1)/(s+2)"], ["0"]]
f = [["(s+1)/(s-a)", 0], ["(s+2)/(s-3)", 1]]
)toml";

TEST(TransferModel, EvaluatesAtEveryParameterPoint) {
  const Model m = Model::parse(kExample54, "ex54.toml");
  ASSERT_TRUE(m.is_transfer());
  EXPECT_TRUE(m.states().empty());
  EXPECT_EQ(m.transfer_key(1, 0), "transfer.u[2][1]");
  EXPECT_EQ(m.transfer_key(0, 3), "transfer.f[1][2]");
  for (double a : {2.0, 1.5, 2.5}) {
    const StateSpace s = m.evaluate(Vector::Constant(1, a));
    EXPECT_FALSE(s.is_descriptor());
    EXPECT_EQ(s.input_names(), (std::vector<std::string>{"u1", "d1", "f1", "f2"}));
    EXPECT_EQ(s.output_names(), (std::vector<std::string>{"y1", "y2"}));
    const std::vector<RationalFunction> g = m.transfer_at(Vector::Constant(1, a));
    ExactRealization r{s.A(), s.E(), s.B(), s.C(), s.D(), true};
    EXPECT_LE(realization_error(r, g, 2, 4), 1e-12);
    EXPECT_EQ(evaluate_at(g[0], 0.0), Complex(-1.0 / a, 0.0));
  }
  EXPECT_THROW((void)m.matrix("A"), InputError);
  ModelMatrices mm;
  EXPECT_THROW(m.evaluate(m.parameters().nominal(), mm), InputError);
}

TEST(TransferModel, FaultColumnsFromFaultEntries) {
  std::string text = kExample54;
  text = text.substr(0, text.find("f = [[\"(s+1)"));
  text += "\n[[faults]]\nname = \"f1\"\nactuator = \"u1\"\n[[faults]]\nname = \"f2\"\nsensor = \"y2\"\n";
  const Model m = Model::parse(text, "ex54f.toml");
  EXPECT_EQ(m.transfer_entry(0, 2).text(), "(s+1)/(s-a)");
  EXPECT_EQ(m.transfer_key(1, 2), "transfer.u[2][1]");
  EXPECT_EQ(m.transfer_key(1, 3), "faults[2].sensor");
  const std::vector<RationalFunction> g = m.transfer_at(Vector::Constant(1, 2.0));
  EXPECT_EQ(evaluate_at(g[7], 0.5), Complex(1.0, 0.0));
  EXPECT_EQ(evaluate_at(g[6], 0.5), Complex(0.0, 0.0));
}

TEST(TransferModel, ImproperEntriesGiveADescriptorSystem) {
  const Model m = Model::parse(R"toml(format = "fdi-model/1"
outputs = ["y"]
inputs = { u = ["u"] }
transfer = { u = [["s"]] }
)toml", "derivative.toml");
  const StateSpace s = m.evaluate();
  EXPECT_TRUE(s.is_descriptor());
  EXPECT_EQ(s.order(), 2);
  const CMatrix G = response(s.A(), s.E(), s.B(), s.C(), s.D(), Complex(0.0, 3.0));
  EXPECT_NEAR(std::abs(G(0, 0) - Complex(0.0, 3.0)), 0.0, 1e-15);
}

std::string tf_error_of(const std::string& text) {
  try {
    (void)Model::parse(text, "m.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string edited(const std::string& from, const std::string& to) {
  std::string t = kExample54;
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return t.replace(at, from.size(), to);
}

TEST(TransferModel, ErrorsNameTheFileAndTheKey) {
  EXPECT_EQ(tf_error_of(edited("[\"0\"]]", "[\"sqrt(s)\"]]")),
            "m.toml: transfer.d[2][1]: \"sqrt(s)\": the variable inside sqrt at the nominal "
            "parameter values (line 13)");
  EXPECT_EQ(tf_error_of(edited("[\"0\"]]", "[\"1/(a-2)\"]]")),
            "m.toml: transfer.d[2][1]: \"1/(a-2)\": division by zero at the nominal parameter "
            "values (line 13)");
  EXPECT_NE(tf_error_of(edited("[\"0\"]]", "[\"1/(s-a\"]]")).find("m.toml: transfer.d[2][1]: in \"1/(s-a\""),
            std::string::npos);
  EXPECT_NE(tf_error_of(edited("[\"0\"]]", "[\"q*s\"]]")).find("transfer.d[2][1]: in \"q*s\": unknown parameter 'q'"),
            std::string::npos);
  EXPECT_NE(tf_error_of(edited("d = [[\"(s-1)/(s+2)\"], [\"0\"]]", "d = [[\"(s-1)/(s+2)\"]]")).find("m.toml: transfer.d: has 1 row, expected 2"),
            std::string::npos);
  EXPECT_NE(tf_error_of(edited("[transfer]", "[transfer]\nx = 1")).find("m.toml: transfer.x"), std::string::npos);
  EXPECT_NE(tf_error_of(edited("outputs =", "states = [\"x1\"]\noutputs =")).find("m.toml: states: a transfer-function model"),
            std::string::npos);
  EXPECT_NE(tf_error_of(edited("[transfer]", "[matrices]\nC = [[1], [1]]\n[transfer]")).find("m.toml: matrices: give the plant either"),
            std::string::npos);
  EXPECT_NE(tf_error_of(edited("a = {", "s = 1\na = {")).find("m.toml: parameters.s: 's' is the frequency variable"),
            std::string::npos);
  EXPECT_NE(tf_error_of(edited("f = [[\"(s+1)/(s-a)\", 0], [\"(s+2)/(s-3)\", 1]]\n",
                            "f = [[\"(s+1)/(s-a)\", 0], [\"(s+2)/(s-3)\", 1]]\n[[faults]]\nname = \"f1\"\nsensor = \"y1\"\n"))
                .find("given twice: by transfer.f and by [[faults]]"),
            std::string::npos);
  // TransferLimits at the nominal point: the key and the limit are named.
  EXPECT_EQ(tf_error_of(edited("[\"0\"]]", "[\"s^64*s^64\"]]")),
            "m.toml: transfer.d[2][1]: \"s^64*s^64\": a polynomial of degree 128, above the limit "
            "64 (TransferLimits::max_degree) at the nominal parameter values (line 13)");
  EXPECT_EQ(tf_error_of("format = \"fdi-model/1\"\noutputs = [\"y1\", \"y2\"]\n"
                     "inputs = { u = [\"u\"] }\ntransfer = { u = [[\"s^64\"], [\"s^64\"]] }\n"),
            "m.toml: transfer.u[2][1]: the exact realization of the entries up to this one has "
            "order 130, above the limit 128 (TransferLimits::max_realization_order) (line 4)");
  // A problem only away from the nominal point is a numerical outcome there.
  const Model m = Model::parse(edited("[\"0\"]]", "[\"1/(a - 2.5 + s - s)\"]]"), "m.toml");
  try {
    (void)m.evaluate(Vector::Constant(1, 2.5));
    ADD_FAILURE() << "no error at a = 2.5";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("m.toml: transfer.d[2][1] = "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a = 2.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdi

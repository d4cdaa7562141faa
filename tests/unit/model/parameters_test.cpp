#include "fdi/model/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fdi/core/input_error.h"
#include "fdi/core/status.h"

namespace fdi {
namespace {

using Kind = ParameterSpec::Kind;

ParameterSpec known(std::string name, double v) {
  return {std::move(name), Kind::known, v, 0, 0, "", "", 0};
}
ParameterSpec uncertain(std::string name, double nominal, double lo, double hi) {
  return {std::move(name), Kind::uncertain, nominal, lo, hi, "", "", 0};
}
ParameterSpec derived(std::string name, std::string e) {
  return {std::move(name), Kind::derived, 0, 0, 0, std::move(e), "", 0};
}

// The pendulum's parameters (CONTRACTS.md section 1), derived ones first: order must not matter.
std::vector<ParameterSpec> pendulum_parameters() {
  return {derived("mu", "l*(mc+mp)"), derived("a", "l^2 + J/(mc+mp)"),
          known("l", 0.402),          uncertain("mc", 1.12, 1.0, 1.25),
          known("mp", 0.11),          known("J", 0.0136),
          derived("kv", "2.5/17.463")};
}

double value(const ParameterSet& p, const Vector& all, const std::string& name) {
  return all[static_cast<Index>(*p.index(name))];
}

InputError error_of(std::vector<ParameterSpec> specs) {
  try {
    ParameterSet p(std::move(specs), "model.toml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return InputError("", "", "");
}

TEST(Parameters, DerivedValuesInAnyOrder) {
  const ParameterSet p(pendulum_parameters());
  const Vector& v = p.nominal_values();
  EXPECT_DOUBLE_EQ(value(p, v, "mu"), 0.402 * (1.12 + 0.11));
  EXPECT_DOUBLE_EQ(value(p, v, "a"), 0.402 * 0.402 + 0.0136 / (1.12 + 0.11));
  EXPECT_DOUBLE_EQ(value(p, v, "kv"), 2.5 / 17.463);
  // The same set declared in the opposite order gives the same values.
  auto specs = pendulum_parameters();
  std::reverse(specs.begin(), specs.end());
  const ParameterSet q(specs);
  for (const auto& name : p.names())
    EXPECT_DOUBLE_EQ(value(p, v, name), value(q, q.nominal_values(), name)) << name;
}

TEST(Parameters, EvaluationOrderPutsEachAfterWhatItUses) {
  const ParameterSet p({derived("c", "b + 1"), derived("b", "a*2"), known("a", 1)});
  const auto& order = p.evaluation_order();
  ASSERT_EQ(order.size(), 2u);
  EXPECT_EQ(p.names()[order[0]], "b");
  EXPECT_EQ(p.names()[order[1]], "c");
  EXPECT_EQ(value(p, p.nominal_values(), "c"), 3.0);
}

TEST(Parameters, UncertaintyBoxInDeclarationOrder) {
  const ParameterSet p({uncertain("z", 2, 1, 3), known("k", 5), uncertain("a", 0.5, 0, 1)});
  EXPECT_EQ(p.uncertain_names(), (std::vector<std::string>{"z", "a"}));
  EXPECT_EQ(p.num_uncertain(), 2u);
  EXPECT_EQ(p.nominal(), Vector::Map(std::vector<double>{2, 0.5}.data(), 2));
  EXPECT_EQ(p.lower(), Vector::Map(std::vector<double>{1, 0}.data(), 2));
  EXPECT_EQ(p.upper(), Vector::Map(std::vector<double>{3, 1}.data(), 2));
}

TEST(Parameters, EvaluateAtAPointOfTheBox) {
  const ParameterSet p(pendulum_parameters());
  Vector mc(1);
  mc << 1.25;
  const Vector v = p.evaluate(mc);
  EXPECT_EQ(value(p, v, "mc"), 1.25);
  EXPECT_DOUBLE_EQ(value(p, v, "mu"), 0.402 * (1.25 + 0.11));
  EXPECT_DOUBLE_EQ(value(p, v, "a"), 0.402 * 0.402 + 0.0136 / (1.25 + 0.11));
  EXPECT_EQ(value(p, v, "l"), 0.402);
  // Into a preallocated vector: same values, same storage.
  Vector all(static_cast<Index>(p.size()));
  const double* data = all.data();
  p.evaluate(mc, all);
  EXPECT_EQ(all, v);
  EXPECT_EQ(all.data(), data);
}

TEST(Parameters, WrongNumberOfUncertainValuesIsMisuse) {
  const ParameterSet p(pendulum_parameters());
  EXPECT_THROW(p.evaluate(Vector(2)), std::invalid_argument);
}

TEST(Parameters, NonFiniteDerivedValueAwayFromNominalIsADomainError) {
  const ParameterSet p({uncertain("m", 1.5, 0.5, 2), derived("s", "sqrt(m - 1)")});
  Vector m(1);
  m << 0.7;
  try {
    p.evaluate(m);
    FAIL() << "no NumericalError";
  } catch (const NumericalError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("parameter 's'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("m = 0.7"), std::string::npos) << msg;
  }
}

TEST(ParametersErrors, CycleIsNamed) {
  const auto e = error_of({known("k", 1), derived("a", "b + k"), derived("b", "2*a")});
  EXPECT_EQ(e.key(), "parameters.a");
  EXPECT_NE(e.problem().find("cyclic definition a -> b -> a"), std::string::npos) << e.what();
  const auto self = error_of({derived("x", "x + 1")});
  EXPECT_NE(self.problem().find("x -> x"), std::string::npos) << self.what();
  const auto three = error_of({derived("p", "q"), derived("q", "r"), derived("r", "p*2")});
  EXPECT_NE(three.problem().find("p -> q -> r -> p"), std::string::npos) << three.what();
}

// A chain of 50,000 parameters, each defined before the one it uses (the depth-first search is
// 50,000 levels deep: it crashed when it recursed), resolves in order: p[i] = p[i+1] + 1 and
// p[n-1] = 0 give p[i] = n-1-i exactly; and closed into a cycle, the cycle is named by its start,
// its length and first members.
TEST(Parameters, LongReverseChainAndLongCycle) {
  constexpr std::size_t n = 50'000;
  std::vector<ParameterSpec> chain;
  for (std::size_t i = 0; i + 1 < n; ++i)
    chain.push_back(derived("p" + std::to_string(i), "p" + std::to_string(i + 1) + " + 1"));
  chain.push_back(known("p" + std::to_string(n - 1), 0.0));
  const ParameterSet p(chain, "model.toml");
  ASSERT_EQ(p.evaluation_order().size(), n - 1);
  std::vector<bool> evaluated(n, false);
  evaluated[n - 1] = true;
  for (std::size_t i : p.evaluation_order()) {
    for (std::size_t j : p.expression(i).variables()) EXPECT_TRUE(evaluated[j]) << i << " before " << j;
    evaluated[i] = true;
  }
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < n; ++i)
    wrong += p.nominal_values()[static_cast<Index>(i)] != static_cast<double>(n - 1 - i);
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(p.index("p49999"), std::optional<std::size_t>(n - 1));
  EXPECT_EQ(p.index("p"), std::nullopt);

  chain.back() = derived("p" + std::to_string(n - 1), "p0 * 2");
  const auto e = error_of(chain);
  EXPECT_EQ(e.key(), "parameters.p0");
  EXPECT_NE(e.problem().find("cyclic definition of 50000 parameters p0 -> p1 -> p2 -> p3 -> p4 -> p5 -> p6 -> "
                             "p7 -> ... -> p49999 -> p0"),
            std::string::npos)
      << e.what();
}

TEST(ParametersErrors, DuplicateNamesTheFirstDefinition) {
  std::vector<ParameterSpec> s{known("a", 1), known("b", 2), known("a", 3), known("b", 4)};
  s[0].line = 3;
  s[2].line = 7;
  const auto e = error_of(s);
  EXPECT_EQ(e.key(), "parameters.a");
  EXPECT_NE(e.problem().find("defined twice (line 3)"), std::string::npos) << e.what();
}

TEST(ParametersErrors, UndefinedNameWithSuggestion) {
  const auto e = error_of({known("mass", 1), derived("w", "9.81*mas")});
  EXPECT_EQ(e.key(), "parameters.w");
  EXPECT_STREQ(
      e.what(),
      "model.toml: parameters.w: in \"9.81*mas\": unknown parameter 'mas' (did you mean 'mass'?)");
}

TEST(ParametersErrors, ExpressionSyntax) {
  const auto e = error_of({derived("w", "2*(1+")});
  EXPECT_EQ(e.key(), "parameters.w");
  EXPECT_NE(e.problem().find("column 6"), std::string::npos) << e.what();
}

TEST(ParametersErrors, MinGreaterThanMax) {
  const auto e = error_of({uncertain("m", 1, 2, 0.5)});
  EXPECT_EQ(e.key(), "parameters.m");
  EXPECT_NE(e.problem().find("min = 2 is greater than max = 0.5"), std::string::npos) << e.what();
}

TEST(ParametersErrors, NominalOutsideInterval) {
  const auto e = error_of({uncertain("m", 3, 1, 2)});
  EXPECT_EQ(e.key(), "parameters.m");
  EXPECT_NE(e.problem().find("nominal = 3 is outside [min, max] = [1, 2]"), std::string::npos)
      << e.what();
}

TEST(ParametersErrors, NonFiniteNumbers) {
  EXPECT_EQ(error_of({known("k", std::nan(""))}).key(), "parameters.k");
  EXPECT_EQ(error_of({uncertain("k", 1, 0, INFINITY)}).key(), "parameters.k");
}

TEST(ParametersErrors, NaNAtNominalIsABadFile) {
  auto spec = derived("s", "log(k - 1)");
  spec.line = 12;
  const auto e = error_of({known("k", 0.5), spec});
  EXPECT_EQ(e.key(), "parameters.s");
  EXPECT_NE(e.problem().find("evaluates to nan at the nominal parameter values (line 12)"),
            std::string::npos)
      << e.what();
}

TEST(ParametersErrors, DuplicateReservedAndInvalidNames) {
  EXPECT_NE(error_of({known("k", 1), known("k", 2)}).problem().find("defined twice"),
            std::string::npos);
  EXPECT_NE(error_of({known("pi", 3)}).problem().find("built-in constant"), std::string::npos);
  const auto e = error_of({known("2k", 1)});
  EXPECT_EQ(e.key(), "parameters.2k");
  EXPECT_NE(e.problem().find("not a valid name"), std::string::npos);
}

TEST(Parameters, EmptySet) {
  const ParameterSet p;
  EXPECT_EQ(p.size(), 0u);
  EXPECT_EQ(p.evaluate(Vector(0)).size(), 0);
}

}  // namespace
}  // namespace fdi

#include "fdi/model/expression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace fdi {
namespace {

// Variables x (slot 0), y (slot 1), t (slot 2).
std::optional<std::size_t> xyt(std::string_view name) {
  if (name == "x") return 0;
  if (name == "y") return 1;
  if (name == "t") return 2;
  return std::nullopt;
}

double eval(const std::string& text, double x = 0.0, double y = 0.0, double t = 0.0) {
  const std::vector<double> v{x, y, t};
  return Expression::compile(text, xyt).evaluate(v);
}

ExpressionError expression_error_of(const std::string& text) {
  try {
    Expression::compile(text, xyt);
  } catch (const ExpressionError& e) {
    return e;
  }
  ADD_FAILURE() << "\"" << text << "\" compiled";
  return ExpressionError(0, "");
}

TEST(Expression, Numbers) {
  EXPECT_EQ(eval("2"), 2.0);
  EXPECT_EQ(eval("0.25"), 0.25);
  EXPECT_EQ(eval(".5"), 0.5);
  EXPECT_EQ(eval("1e-3"), 1e-3);
  EXPECT_EQ(eval("2.5E+1"), 25.0);
  EXPECT_EQ(eval("  7 "), 7.0);
}

TEST(Expression, PrecedenceAndAssociativity) {
  EXPECT_EQ(eval("1 + 2*3"), 7.0);
  EXPECT_EQ(eval("(1 + 2)*3"), 9.0);
  EXPECT_EQ(eval("1 - 2 - 3"), -4.0);  // left-associative
  EXPECT_EQ(eval("8/4/2"), 1.0);       // left-associative
  EXPECT_EQ(eval("2^3^2"), 512.0);     // right-associative: 2^(3^2)
  EXPECT_EQ(eval("2*3^2"), 18.0);      // ^ before *
  EXPECT_EQ(eval("-2^2"), -4.0);       // -(2^2), as in mathematics
  EXPECT_EQ(eval("-x^2", 3.0), -9.0);
  EXPECT_EQ(eval("2^-1"), 0.5);         // a signed exponent
  EXPECT_EQ(eval("2^-x^2", 1.0), 0.5);  // 2^(-(x^2))
  EXPECT_EQ(eval("--3"), 3.0);
  EXPECT_EQ(eval("+3 - -x", 1.0), 4.0);
  EXPECT_EQ(eval("x*y - y/x", 2.0, 4.0), 6.0);
}

TEST(Expression, Functions) {
  EXPECT_DOUBLE_EQ(eval("sqrt(16)"), 4.0);
  EXPECT_DOUBLE_EQ(eval("exp(0) + log(exp(2))"), 3.0);
  EXPECT_DOUBLE_EQ(eval("log10(1000)"), 3.0);
  EXPECT_DOUBLE_EQ(eval("sin(pi/2) + cos(0) + tan(pi/4)"), 3.0);
  EXPECT_DOUBLE_EQ(eval("asin(1)"), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(eval("acos(1) + atan(1)"), std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(eval("atan2(1, -1)"), 3 * std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(eval("tanh(0) + cosh(0) + sinh(0)"), 1.0);
  EXPECT_EQ(eval("abs(-3)"), 3.0);
  EXPECT_EQ(eval("sign(-2) + sign(0) + 2*sign(x)", 5.0), 1.0);
  EXPECT_EQ(eval("floor(2.7) + ceil(2.2)"), 5.0);
  EXPECT_EQ(eval("min(3, x, 2)", 1.0), 1.0);
  EXPECT_EQ(eval("max(3, x, 2)", 1.0), 3.0);
  EXPECT_EQ(eval("pi"), std::numbers::pi);
  EXPECT_EQ(eval("sqrt (4)"), 2.0);  // space before '('
}

TEST(Expression, ComparisonsGiveOneOrZeroAtLowestPrecedence) {
  EXPECT_EQ(eval("t >= 0.5", 0, 0, 0.5), 1.0);
  EXPECT_EQ(eval("t >= 0.5", 0, 0, 0.4), 0.0);
  EXPECT_EQ(eval("t > 0.5", 0, 0, 0.5), 0.0);
  EXPECT_EQ(eval("t < 1", 0, 0, 0.5), 1.0);
  EXPECT_EQ(eval("t <= 0.5", 0, 0, 0.5), 1.0);
  EXPECT_EQ(eval("x == y", 2, 2), 1.0);
  EXPECT_EQ(eval("x != y", 2, 2), 0.0);
  EXPECT_EQ(eval("1 + 1 < 3"), 1.0);  // (1 + 1) < 3
  EXPECT_EQ(eval("2*(x > 0) - 1", -1.0), -1.0);
}

TEST(Expression, ScenarioSignalOfContracts) {
  const auto e = Expression::compile("0.03*sin(2*pi*0.4*(t-0.5))*(t>=0.5)*(t<=3)",
                                     [](std::string_view n) -> std::optional<std::size_t> {
                                       if (n == "t") return 0;
                                       return std::nullopt;
                                     });
  for (double t : {0.0, 0.49, 0.5, 1.0, 2.2, 3.0, 3.01, 10.0}) {
    const double expected =
        (t >= 0.5 && t <= 3) ? 0.03 * std::sin(2 * std::numbers::pi * 0.4 * (t - 0.5)) : 0.0;
    EXPECT_DOUBLE_EQ(e.evaluate(std::span<const double>(&t, 1)), expected) << "t = " << t;
  }
  EXPECT_EQ(e.variables(), std::vector<std::size_t>{0});
}

TEST(Expression, ListsTheVariablesItUses) {
  const auto e = Expression::compile("y*x + x^2", xyt);
  EXPECT_EQ(e.variables(), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(e.slot_count(), 2u);
  EXPECT_FALSE(e.is_constant());
  EXPECT_TRUE(Expression::compile("2*pi + 1", xyt).is_constant());
}

TEST(Expression, FoldsConstants) {
  const auto c = Expression::compile("2.5/17.463 * (1 + 2^2)", xyt);
  ASSERT_EQ(c.program().size(), 1u);
  EXPECT_DOUBLE_EQ(c.evaluate({}), 2.5 / 17.463 * 5);
  const auto e = Expression::compile("x*(2*3)", xyt);
  EXPECT_EQ(e.program().size(), 3u);  // x 6 *
  EXPECT_EQ(e.evaluate(std::vector<double>{2.0}), 12.0);
}

TEST(Expression, NonFiniteResultsAreReturnedForTheCallerToReport) {
  EXPECT_TRUE(std::isnan(eval("sqrt(x)", -1.0)));
  EXPECT_TRUE(std::isinf(eval("1/x", 0.0)));
  EXPECT_TRUE(std::isnan(eval("min(x, 1)", std::nan(""))));  // NaN is not hidden by min
  EXPECT_TRUE(std::isnan(eval("max(1, x)", std::nan(""))));
}

TEST(Expression, DeepNestingStillEvaluates) {
  std::string text, close;
  for (int i = 0; i < 60; ++i) {
    text += "1+(";
    close += ")";
  }
  text += "x" + close;  // stack depth ~ 61, beyond the inline stack
  EXPECT_EQ(eval(text, 1.0), 61.0);
}

TEST(Expression, TooFewValuesIsMisuse) {
  const auto e = Expression::compile("x + y", xyt);
  EXPECT_THROW(e.evaluate(std::vector<double>{1.0}), std::invalid_argument);
}

TEST(Expression, ConstantFactory) {
  EXPECT_EQ(Expression().evaluate({}), 0.0);
  EXPECT_EQ(Expression::constant(-2.5).evaluate({}), -2.5);
}

TEST(ExpressionErrors, MissingOperandAtEnd) {
  const auto e = expression_error_of("1 +");
  EXPECT_EQ(e.column(), 4u);
  EXPECT_STREQ(e.what(),
               "column 4: expected a number, a name or '(', found the end of the expression");
}

TEST(ExpressionErrors, UnbalancedParenthesis) {
  const auto e = expression_error_of("(1 + x");
  EXPECT_EQ(e.column(), 7u);
  EXPECT_NE(std::string(e.what()).find("expected ')'"), std::string::npos);
  EXPECT_EQ(expression_error_of("1 + x)").column(), 6u);
}

TEST(ExpressionErrors, UnknownNameByName) {
  const auto e = expression_error_of("2*x + speed");
  EXPECT_EQ(e.column(), 7u);
  EXPECT_EQ(e.unknown_name(), "speed");
  EXPECT_NE(std::string(e.what()).find("unknown name 'speed'"), std::string::npos);
}

TEST(ExpressionErrors, UnknownFunctionAndArity) {
  EXPECT_NE(std::string(expression_error_of("sqr(2)").what()).find("unknown function 'sqr'"),
            std::string::npos);
  EXPECT_NE(std::string(expression_error_of("atan2(1)").what()).find("atan2() takes 2 arguments, given 1"),
            std::string::npos);
  EXPECT_NE(std::string(expression_error_of("sin(1, 2)").what()).find("takes 1 argument"), std::string::npos);
  EXPECT_NE(std::string(expression_error_of("max(1)").what()).find("at least 2"), std::string::npos);
  EXPECT_NE(std::string(expression_error_of("sin 2").what()).find("'sin' is a function: write sin(...)"),
            std::string::npos);
}

TEST(ExpressionErrors, BadTokens) {
  EXPECT_EQ(expression_error_of("").column(), 1u);
  EXPECT_EQ(expression_error_of("x $ y").column(), 3u);
  EXPECT_NE(std::string(expression_error_of("x $ y").what()).find("found '$'"), std::string::npos);
  EXPECT_NE(std::string(expression_error_of("2x").what()).find("expected an operator after the number"),
            std::string::npos);
  EXPECT_NE(std::string(expression_error_of("1e").what()).find("exponent"), std::string::npos);
  EXPECT_NE(std::string(expression_error_of("1..2").what()).find("expected an operator"), std::string::npos);
  EXPECT_NE(std::string(expression_error_of("x = 1").what()).find("'=='"), std::string::npos);
  EXPECT_NE(std::string(expression_error_of("* 2").what()).find("found '*'"), std::string::npos);
}

TEST(ExpressionErrors, ComparisonsDoNotChain) {
  const auto e = expression_error_of("0 < t < 1");
  EXPECT_EQ(e.column(), 7u);
  EXPECT_NE(std::string(e.what()).find("do not chain"), std::string::npos);
}

// ExpressionLimits::max_depth levels compile and evaluate; one more is an error naming the limit,
// for every construct that nests (the parser recurses once per level, so a deeper text could
// exhaust the stack: 100,000 unclosed parentheses did).
TEST(ExpressionLimits, NestingDepthIsBounded) {
  const int n = ExpressionLimits::max_depth;
  auto nest = [](const std::string& open, const std::string& inner, const std::string& close, int k) {
    std::string s;
    for (int i = 0; i < k; ++i) s += open;
    s += inner;
    for (int i = 0; i < k; ++i) s += close;
    return s;
  };
  const std::vector<double> v{0.5, 2.0, 0.0};
  EXPECT_EQ(Expression::compile(nest("(", "x", ")", n), xyt).evaluate(v), 0.5);
  EXPECT_EQ(Expression::compile(nest("-", "x", "", n), xyt).evaluate(v), 0.5);  // n even
  EXPECT_DOUBLE_EQ(Expression::compile(nest("abs(", "x", ")", n), xyt).evaluate(v), 0.5);
  for (const std::string& deep : {nest("(", "x", ")", n + 1), nest("(", "", "", 100'000), nest("-", "x", "", n + 1),
                                  nest("sin(", "x", ")", n + 1), nest("x^", "x", "", n + 1),
                                  nest("max(x,", "x", ")", n + 1)}) {
    const auto e = expression_error_of(deep);
    EXPECT_NE(std::string(e.what()).find("nested deeper than 256 levels"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ExpressionLimits::max_depth"), std::string::npos);
  }
  // The column is just after the parenthesis that opens the level beyond the limit.
  EXPECT_EQ(expression_error_of(nest("(", "x", ")", n + 1)).column(), static_cast<std::size_t>(n + 2));
}

TEST(ExpressionLimits, LengthIsBounded) {
  std::string sum = "x";
  while (sum.size() <= ExpressionLimits::max_length) sum += "+x";
  const auto e = expression_error_of(sum);
  EXPECT_EQ(e.column(), 1u);
  EXPECT_NE(std::string(e.what()).find("ExpressionLimits::max_length"), std::string::npos);
  const std::string name(ExpressionLimits::max_name_length, 'n');
  EXPECT_EQ(expression_error_of("1 + " + name).unknown_name(), name);
  const auto long_name = expression_error_of("1 + " + name + "n");
  EXPECT_EQ(long_name.column(), 5u);
  EXPECT_NE(std::string(long_name.what()).find("ExpressionLimits::max_name_length"), std::string::npos);
  sum.resize(ExpressionLimits::max_length - 1);  // ends on "x": valid, about 2^19 terms
  EXPECT_EQ(Expression::compile(sum, xyt).evaluate(std::vector<double>{1.0, 0.0, 0.0}),
            static_cast<double>(ExpressionLimits::max_length / 2));
}

}  // namespace
}  // namespace fdi

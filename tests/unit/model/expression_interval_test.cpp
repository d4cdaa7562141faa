// The interval interpreter of expression.h: enclosures at every sampled point of random boxes,
// the special cases (division by an interval holding 0, domain errors, critical points inside).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "fdi/model/expression.h"

namespace fdi {
namespace {

std::optional<std::size_t> xy(std::string_view name) {
  if (name == "x") return 0;
  if (name == "y") return 1;
  return std::nullopt;
}

Interval ieval(const std::string& text, Interval x, Interval y = 0.0) {
  const std::vector<Interval> v{x, y};
  return Expression::compile(text, xy).evaluate_interval(v);
}

TEST(ExpressionInterval, EnclosesEverySampledPoint) {
  // Boxes in which every expression is defined (x, y > 0.1); the point value (rounded to
  // nearest) must lie in the enclosure of the exact values, which is outward rounded.
  const std::vector<std::string> exprs{
      "x + y", "x - y", "x * y", "x / y", "1/(x*y)", "x^2 - 3*x*y", "x^-3", "x^y", "x^0.5 + y^-1.5", "-x^2",
      "sqrt(x) * exp(-y)", "log(x) + log10(y)", "sin(7*x) * cos(5*y)", "tan(x / 10)", "atan(x - y) + atan2(y - 1, x - 1)",
      "asin(1/(1 + x)) - acos(1/(1 + y))", "sinh(x - y) + cosh(x - y) - tanh(3*(x - y))", "abs(x - y) + sign(x - 1)",
      "floor(3*x) + ceil(2*y)", "min(x, y, 1) * max(x, 2*y)", "(x < y) + (x >= 1)", "x*x*x - x*y*y + 2^x",
  };
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> lo(0.1, 3.0), w(0.0, 1.5), u(0.0, 1.0);
  for (const auto& text : exprs) {
    const Expression e = Expression::compile(text, xy);
    for (int box = 0; box < 60; ++box) {
      const double x0 = lo(gen), y0 = lo(gen), wx = box % 5 == 0 ? 0.0 : w(gen), wy = w(gen);
      const std::vector<Interval> b{Interval(x0, x0 + wx), Interval(y0, y0 + wy)};
      const Interval r = e.evaluate_interval(b);
      ASSERT_TRUE(r.valid()) << text;
      for (int k = 0; k < 200; ++k) {
        // Corners first, then uniform interior points.
        const double px = k < 4 ? (k & 1 ? b[0].hi : b[0].lo) : b[0].lo + u(gen) * wx;
        const double py = k < 4 ? (k & 2 ? b[1].hi : b[1].lo) : b[1].lo + u(gen) * wy;
        const std::vector<double> p{px, py};
        const double v = e.evaluate(std::span<const double>(p));
        EXPECT_TRUE(r.lo <= v && v <= r.hi) << text << " at (" << px << ", " << py << "): " << v << " not in [" << r.lo
                                            << ", " << r.hi << "]";
      }
    }
  }
}

TEST(ExpressionInterval, ArithmeticIsTightAndRoundedOutward) {
  const Interval s = ieval("x^2", Interval(-2, 3));
  EXPECT_EQ(s.lo, 0.0);  // the even power of an interval holding 0
  EXPECT_GE(s.hi, 9.0);
  EXPECT_LE(s.hi, 9.0 * (1 + 1e-14));
  const Interval xx = ieval("x*x", Interval(-2, 3));  // no dependency tracking: [-6, 9]
  EXPECT_LE(xx.lo, -6.0);
  const Interval third = ieval("x/3", 1.0);
  EXPECT_LT(third.lo, third.hi);  // 1/3 is not a double: the enclosure has width
  EXPECT_LE(third.lo, 1.0 / 3.0);
  EXPECT_GE(third.hi, 1.0 / 3.0);
  EXPECT_EQ(ieval("x + 1", Interval(1, 2)).lo, std::nextafter(2.0, 0.0));
  EXPECT_EQ(ieval("x + y", 0.1, 0.2).hi, std::nextafter(0.1 + 0.2, 1.0));  // inexact: widened
}

TEST(ExpressionInterval, SingularitiesAndDomains) {
  const double inf = std::numeric_limits<double>::infinity();
  const Interval d = ieval("1/x", Interval(-1, 1));
  EXPECT_EQ(d.lo, -inf);
  EXPECT_EQ(d.hi, inf);
  EXPECT_FALSE(ieval("sqrt(x)", Interval(-1, 1)).valid());
  EXPECT_FALSE(ieval("log(x)", Interval(-1, 1)).valid());
  EXPECT_FALSE(ieval("asin(x)", Interval(0, 1.5)).valid());
  EXPECT_FALSE(ieval("x^0.5", Interval(-1, 1)).valid());
  EXPECT_FALSE(ieval("sqrt(x) + 1", Interval(-1, 1)).valid());  // propagates
  EXPECT_EQ(ieval("tan(x)", Interval(1.5, 1.6)).hi, inf);      // pi/2 inside
  EXPECT_EQ(ieval("x^-2", Interval(-1, 1)).hi, inf);
  // Critical points inside: sin reaches 1 at pi/2, cos -1 at pi, cosh 1 at 0.
  EXPECT_EQ(ieval("sin(x)", Interval(1, 2)).hi, 1.0);
  EXPECT_EQ(ieval("cos(x)", Interval(3, 3.3)).lo, -1.0);
  EXPECT_EQ(ieval("cosh(x)", Interval(-1, 2)).lo, 1.0);
  EXPECT_EQ(ieval("abs(x)", Interval(-1, 2)).lo, 0.0);
  // 0 * an unbounded interval is 0 (the ends are limits of reals), rounded outward.
  const Interval z = ieval("x * y", 0.0, Interval(-inf, inf));
  EXPECT_EQ(z.lo, 0.0);
  EXPECT_EQ(z.hi, 0.0);
  EXPECT_EQ(ieval("x + y", 0.25, 0.5).lo, 0.75);  // exact sums are not widened
  // The dependency problem: y/(1+y) over [0.1, 1.6] encloses values above 1, so acos is refused.
  EXPECT_FALSE(ieval("acos(y/(1 + y))", 0.0, Interval(0.1, 1.6)).valid());
  const Interval c = ieval("x < y", Interval(0, 1), Interval(0.5, 2));
  EXPECT_EQ(c.lo, 0.0);
  EXPECT_EQ(c.hi, 1.0);
  EXPECT_EQ(ieval("x < y", Interval(0, 1), Interval(2, 3)).lo, 1.0);
}

}  // namespace
}  // namespace fdi

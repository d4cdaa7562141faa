// A small compiler for the arithmetic expressions of model and scenario files: an expression
// string is compiled once into a postfix program (constants folded), then evaluated many times
// against a vector of variable values, without allocation.
//
// Grammar (lowest precedence first):
//
//     expression  := sum [ ("<" | "<=" | ">" | ">=" | "==" | "!=") sum ]
//     sum         := product { ("+" | "-") product }
//     product     := unary { ("*" | "/") unary }
//     unary       := ("-" | "+") unary | power
//     power       := primary [ "^" unary ]                 (right-associative)
//     primary     := number | name | name "(" expression { "," expression } ")"
//                  | "(" expression ")"
//
// so -x^2 = -(x^2), 2^-1 = 0.5, a^b^c = a^(b^c), as in mathematics. A comparison gives 1 or 0
// (== and != compare exactly); comparisons do not chain (write (a < b)*(b < c)). Numbers are
// decimal with an optional fraction and exponent (2, 0.5, .5, 1e-3, 2.5E+4).
//
// Functions: sqrt exp log (natural) log10 sin cos tan asin acos atan sinh cosh tanh abs
// sign (-1, 0, 1) floor ceil, atan2(y, x), min(a, b, ...) and max(a, b, ...). The constant pi.
// A name followed by "(" is a function; any other name is resolved at compile time by the
// caller's resolver to a variable slot (parameters, or t in a scenario), except `pi`.
//
// Limits (ExpressionLimits): an expression of at most 1 MiB of text, names of at most 255
// characters, nested at most 256 levels
// (each parenthesis, call argument, exponent and sign is one level); the parser recurses once per
// level, so no text can exhaust the stack. Beyond a limit: an ExpressionError naming it.
//
// Evaluation follows IEEE arithmetic: sqrt(-1), log(0) or 1/0 give NaN or Inf, which the
// caller detects (it knows which matrix entry or signal the expression is).
//
// Interval evaluation (evaluate_interval) encloses the values of the expression,
// in exact real arithmetic on the constants of its program (as folded at compile time), at every point of a box of variable values
// (used for sound ARR bounds, fdi/arr/interval_bound.h). Every operation rounds its ends outward:
// + - * / by one ulp (nextafter; IEEE rounds them correctly), the library functions (exp, log,
// pow, sin, ...) by 4 ulps (more than glibc's documented errors), after taking the extremes the
// function attains on the interval (ends of monotone pieces; the critical points of sin, cos,
// cosh, abs inside it; poles of tan). Division by an interval holding 0, tan across a pole and
// pow of a base interval holding 0 with a negative exponent give [-inf, inf]. An interval where
// some point is outside the domain (sqrt or log of a negative part, asin/acos beyond [-1, 1],
// a non-integer power of a negative part) gives the invalid interval (NaN ends): the caller
// treats it as "not enclosed". Comparisons give [0, 1] unless decided on the whole box.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fdi {

// A syntax error or an unknown name in an expression. what() reads
// "column 7: expected ')' or ',', found end of expression"; column() is 1-based in the
// expression text; unknown_name() is the offending name for an unknown-name error, else empty.
class ExpressionError : public std::invalid_argument {
 public:
  ExpressionError(std::size_t column, std::string problem, std::string unknown_name = "");
  std::size_t column() const noexcept { return column_; }
  const std::string& problem() const noexcept { return problem_; }
  const std::string& unknown_name() const noexcept { return unknown_name_; }

 private:
  std::size_t column_;
  std::string problem_, unknown_name_;
};

// Limits of one expression (documented constants; see the header comment).
struct ExpressionLimits {
  static constexpr std::size_t max_length = std::size_t{1} << 20;  // characters of text
  static constexpr int max_depth = 256;                            // nesting levels
  static constexpr std::size_t max_name_length = 255;              // characters of one name
};

// Maps a name to a variable slot (an index into the values passed to evaluate()), or to
// std::nullopt if the name is unknown.
using NameResolver = std::function<std::optional<std::size_t>(std::string_view name)>;

// A closed interval [lo, hi] of reals (lo = -inf or hi = inf: unbounded); NaN ends: invalid.
struct Interval {
  double lo = 0.0, hi = 0.0;
  constexpr Interval() = default;
  constexpr Interval(double v) : lo(v), hi(v) {}  // NOLINT: a point (implicit, as for double)
  constexpr Interval(double l, double h) : lo(l), hi(h) {}
  bool valid() const { return lo <= hi; }  // false for NaN ends
  bool contains(double x) const { return lo <= x && x <= hi; }
  double mid() const { return lo == hi ? lo : 0.5 * lo + 0.5 * hi; }
  double width() const { return hi - lo; }
  double mag() const;  // max |x| over the interval
  double mig() const;  // min |x| over the interval
  Interval& operator+=(const Interval& b);
  Interval& operator-=(const Interval& b);
};
// Outward-rounded arithmetic (one ulp per operation).
Interval operator+(const Interval& a, const Interval& b);
Interval operator-(const Interval& a, const Interval& b);
Interval operator-(const Interval& a);
Interval operator*(const Interval& a, const Interval& b);
Interval operator/(const Interval& a, const Interval& b);  // [-inf, inf] if b holds 0
// Hull and intersection (invalid if empty).
Interval hull(const Interval& a, const Interval& b);
Interval intersect(const Interval& a, const Interval& b);
// The next double below / above x (x itself for -inf / +inf).
double round_down(double x);
double round_up(double x);

class Expression {
 public:
  // The constant 0.
  Expression();
  // A constant expression.
  static Expression constant(double value);
  // Compiles `text`; throws ExpressionError on a syntax error or an unknown name.
  static Expression compile(std::string_view text, const NameResolver& resolve);

  // The value at `values` (values[slot] for each variable). No allocation unless the program
  // needs a stack deeper than 32 (a pathological nesting). Throws std::invalid_argument if
  // `values` is shorter than slot_count().
  double evaluate(std::span<const double> values) const;
  // An enclosure of the values at every point of the box `values` (see the header comment); the
  // same size rule and no allocation unless the stack is deeper than 32.
  Interval evaluate_interval(std::span<const Interval> values) const;

  // The variable slots the expression uses, sorted, without repetition.
  const std::vector<std::size_t>& variables() const { return variables_; }
  // One more than the largest slot used (0 for a constant expression).
  std::size_t slot_count() const { return variables_.empty() ? 0 : variables_.back() + 1; }
  bool is_constant() const { return variables_.empty(); }
  // The source text ("" for constant()).
  const std::string& text() const { return text_; }

  enum class Op : std::uint8_t {
    constant,
    variable,
    neg,
    add,
    sub,
    mul,
    div,
    pow,
    lt,
    le,
    gt,
    ge,
    eq,
    ne,
    sqrt,
    exp,
    log,
    log10,
    sin,
    cos,
    tan,
    asin,
    acos,
    atan,
    sinh,
    cosh,
    tanh,
    abs,
    sign,
    floor,
    ceil,
    atan2,
    min,
    max,
  };
  struct Instruction {
    Op op;
    std::uint32_t slot;  // Op::variable
    double value;        // Op::constant
  };
  // The postfix program (for inspection and tests).
  const std::vector<Instruction>& program() const { return program_; }

 private:
  friend class ExpressionParser;
  std::vector<Instruction> program_;
  std::vector<std::size_t> variables_;
  std::size_t max_depth_ = 1;
  std::string text_;
};

}  // namespace fdi

#include "fdi/model/expression.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <limits>
#include <cmath>
#include <numbers>

namespace fdi {

ExpressionError::ExpressionError(std::size_t column, std::string problem, std::string unknown_name)
    : std::invalid_argument("column " + std::to_string(column) + ": " + problem),
      column_(column),
      problem_(std::move(problem)),
      unknown_name_(std::move(unknown_name)) {}

namespace {

using Op = Expression::Op;
using Instruction = Expression::Instruction;

struct Function {
  std::string_view name;
  Op op;
  int min_args, max_args;  // max_args < 0: any number >= min_args
};

constexpr std::array<Function, 20> kFunctions{{
    {"sqrt", Op::sqrt, 1, 1},   {"exp", Op::exp, 1, 1},   {"log", Op::log, 1, 1},
    {"log10", Op::log10, 1, 1}, {"sin", Op::sin, 1, 1},   {"cos", Op::cos, 1, 1},
    {"tan", Op::tan, 1, 1},     {"asin", Op::asin, 1, 1}, {"acos", Op::acos, 1, 1},
    {"atan", Op::atan, 1, 1},   {"sinh", Op::sinh, 1, 1}, {"cosh", Op::cosh, 1, 1},
    {"tanh", Op::tanh, 1, 1},   {"abs", Op::abs, 1, 1},   {"sign", Op::sign, 1, 1},
    {"floor", Op::floor, 1, 1}, {"ceil", Op::ceil, 1, 1}, {"atan2", Op::atan2, 2, 2},
    {"min", Op::min, 2, -1},    {"max", Op::max, 2, -1},
}};

int arity(Op op) {
  switch (op) {
    case Op::constant:
    case Op::variable: return 0;
    case Op::add:
    case Op::sub:
    case Op::mul:
    case Op::div:
    case Op::pow:
    case Op::lt:
    case Op::le:
    case Op::gt:
    case Op::ge:
    case Op::eq:
    case Op::ne:
    case Op::atan2:
    case Op::min:
    case Op::max: return 2;
    default: return 1;
  }
}

double apply1(Op op, double a) {
  switch (op) {
    case Op::neg: return -a;
    case Op::sqrt: return std::sqrt(a);
    case Op::exp: return std::exp(a);
    case Op::log: return std::log(a);
    case Op::log10: return std::log10(a);
    case Op::sin: return std::sin(a);
    case Op::cos: return std::cos(a);
    case Op::tan: return std::tan(a);
    case Op::asin: return std::asin(a);
    case Op::acos: return std::acos(a);
    case Op::atan: return std::atan(a);
    case Op::sinh: return std::sinh(a);
    case Op::cosh: return std::cosh(a);
    case Op::tanh: return std::tanh(a);
    case Op::abs: return std::abs(a);
    case Op::sign: return a > 0 ? 1.0 : (a < 0 ? -1.0 : a);  // sign(NaN) = NaN
    case Op::floor: return std::floor(a);
    case Op::ceil: return std::ceil(a);
    default: return std::nan("");
  }
}

// min/max propagate NaN (std::fmin would hide it, and a NaN must reach the caller's check).
double apply2(Op op, double a, double b) {
  switch (op) {
    case Op::add: return a + b;
    case Op::sub: return a - b;
    case Op::mul: return a * b;
    case Op::div: return a / b;
    case Op::pow: return std::pow(a, b);
    case Op::lt: return a < b ? 1.0 : 0.0;
    case Op::le: return a <= b ? 1.0 : 0.0;
    case Op::gt: return a > b ? 1.0 : 0.0;
    case Op::ge: return a >= b ? 1.0 : 0.0;
    case Op::eq: return a == b ? 1.0 : 0.0;
    case Op::ne: return a != b ? 1.0 : 0.0;
    case Op::atan2: return std::atan2(a, b);
    case Op::min: return (std::isnan(a) || std::isnan(b)) ? std::nan("") : std::min(a, b);
    case Op::max: return (std::isnan(a) || std::isnan(b)) ? std::nan("") : std::max(a, b);
    default: return std::nan("");
  }
}

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

// Recursive descent over the grammar of expression.h, emitting postfix code; an operation
// whose operands are all constants is folded at once.
class ExpressionParser {
 public:
  ExpressionParser(std::string_view text, const NameResolver& resolve)
      : s_(text), resolve_(resolve) {}

  Expression run() {
    if (s_.size() > ExpressionLimits::max_length)
      fail("longer than " + std::to_string(ExpressionLimits::max_length) +
               " characters (ExpressionLimits::max_length)",
           0);
    skip_space();
    if (pos_ == s_.size()) fail("expected an expression, found nothing");
    comparison();
    skip_space();
    if (pos_ != s_.size()) {
      if (comparison_op_length() > 0) fail("comparisons do not chain; write e.g. (a < b)*(b < c)");
      if (s_[pos_] == '=') fail("'=' is not an operator; compare with '=='");
      fail("expected an operator or the end of the expression, found " + found());
    }
    Expression e;
    e.program_ = std::move(code_);
    std::sort(vars_.begin(), vars_.end());
    vars_.erase(std::unique(vars_.begin(), vars_.end()), vars_.end());
    e.variables_ = std::move(vars_);
    e.text_ = std::string(s_);
    // The stack depth the program needs.
    std::size_t depth = 0, peak = 1;
    for (const auto& ins : e.program_) {
      const int a = arity(ins.op);
      depth = depth + 1 - static_cast<std::size_t>(a);
      peak = std::max(peak, depth);
    }
    e.max_depth_ = peak;
    return e;
  }

 private:
  [[noreturn]] void fail(std::string problem, std::size_t at, std::string name = "") const {
    throw ExpressionError(at + 1, std::move(problem), std::move(name));
  }
  [[noreturn]] void fail(std::string problem) const { fail(std::move(problem), pos_); }

  std::string found() const {
    if (pos_ >= s_.size()) return "the end of the expression";
    if (is_name_start(s_[pos_])) {
      std::size_t e = pos_;
      while (e < s_.size() && is_name_char(s_[e])) ++e;
      return "'" + std::string(s_.substr(pos_, e - pos_)) + "'";
    }
    return "'" + std::string(1, s_[pos_]) + "'";
  }

  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  std::size_t comparison_op_length() const {
    if (pos_ >= s_.size()) return 0;
    const char c = s_[pos_];
    const bool eq_next = pos_ + 1 < s_.size() && s_[pos_ + 1] == '=';
    if (c == '<' || c == '>') return eq_next ? 2 : 1;
    if ((c == '=' || c == '!') && eq_next) return 2;
    return 0;
  }

  void emit(Instruction ins) {
    const int a = arity(ins.op);
    if (ins.op != Op::constant && ins.op != Op::variable && static_cast<int>(code_.size()) >= a &&
        std::all_of(code_.end() - a, code_.end(),
                    [](const Instruction& x) { return x.op == Op::constant; })) {
      const double v = a == 1 ? apply1(ins.op, code_.back().value)
                              : apply2(ins.op, code_[code_.size() - 2].value, code_.back().value);
      code_.resize(code_.size() - static_cast<std::size_t>(a));
      code_.push_back({Op::constant, 0, v});
      return;
    }
    code_.push_back(ins);
  }
  void emit(Op op) { emit(Instruction{op, 0, 0.0}); }

  void comparison() {
    sum();
    skip_space();
    const std::size_t len = comparison_op_length();
    if (len == 0) return;
    const std::string_view tok = s_.substr(pos_, len);
    pos_ += len;
    sum();
    if (tok == "<")
      emit(Op::lt);
    else if (tok == "<=")
      emit(Op::le);
    else if (tok == ">")
      emit(Op::gt);
    else if (tok == ">=")
      emit(Op::ge);
    else if (tok == "==")
      emit(Op::eq);
    else
      emit(Op::ne);
  }

  void sum() {
    product();
    for (;;) {
      if (accept('+')) {
        product();
        emit(Op::add);
      } else if (accept('-')) {
        product();
        emit(Op::sub);
      } else
        return;
    }
  }

  void product() {
    unary();
    for (;;) {
      if (accept('*')) {
        unary();
        emit(Op::mul);
      } else if (accept('/')) {
        unary();
        emit(Op::div);
      } else
        return;
    }
  }

  // Every nested construct (a parenthesis, a call's argument, an exponent, a sign) passes through
  // unary(), so its depth bounds the recursion of the whole parser.
  void unary() {
    if (++depth_ > ExpressionLimits::max_depth)
      fail("nested deeper than " + std::to_string(ExpressionLimits::max_depth) +
           " levels of parentheses, calls, signs and exponents (ExpressionLimits::max_depth)");
    unary_body();
    --depth_;
  }
  void unary_body() {
    if (accept('-')) {
      unary();
      emit(Op::neg);
    } else if (accept('+')) {
      unary();
    } else {
      power();
    }
  }

  void power() {
    primary();
    if (accept('^')) {
      unary();
      emit(Op::pow);
    }
  }

  void primary() {
    skip_space();
    if (pos_ >= s_.size())
      fail("expected a number, a name or '(', found the end of the expression");
    const char c = s_[pos_];
    if (is_digit(c) || c == '.') return number();
    if (is_name_start(c)) return name();
    if (c == '(') {
      ++pos_;
      comparison();
      if (!accept(')')) fail("expected ')', found " + found());
      return;
    }
    fail("expected a number, a name or '(', found " + found());
  }

  void number() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && is_digit(s_[pos_])) ++pos_;
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      while (pos_ < s_.size() && is_digit(s_[pos_])) ++pos_;
    }
    if (pos_ - start == 1 && s_[start] == '.') fail("expected a digit after '.'", start);
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      std::size_t p = pos_ + 1;
      if (p < s_.size() && (s_[p] == '+' || s_[p] == '-')) ++p;
      if (p >= s_.size() || !is_digit(s_[p])) fail("expected the digits of an exponent", p);
      while (p < s_.size() && is_digit(s_[p])) ++p;
      pos_ = p;
    }
    double v = 0.0;
    const auto r = std::from_chars(s_.data() + start, s_.data() + pos_, v);
    if (r.ec != std::errc() || r.ptr != s_.data() + pos_)
      fail("number '" + std::string(s_.substr(start, pos_ - start)) + "' is out of range", start);
    if (pos_ < s_.size() && (is_name_char(s_[pos_]) || s_[pos_] == '.'))
      fail("expected an operator after the number, found " + found());
    emit(Instruction{Op::constant, 0, v});
  }

  void name() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && is_name_char(s_[pos_])) ++pos_;
    if (pos_ - start > ExpressionLimits::max_name_length)
      fail("a name longer than " + std::to_string(ExpressionLimits::max_name_length) +
               " characters (ExpressionLimits::max_name_length)",
           start);
    const std::string_view id = s_.substr(start, pos_ - start);
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == '(') return call(id, start);
    if (id == "pi") return emit(Instruction{Op::constant, 0, std::numbers::pi});
    const auto slot = resolve_ ? resolve_(id) : std::nullopt;
    if (!slot) {
      if (std::any_of(kFunctions.begin(), kFunctions.end(),
                      [&](const Function& f) { return f.name == id; }))
        fail("'" + std::string(id) + "' is a function: write " + std::string(id) + "(...)", start);
      fail("unknown name '" + std::string(id) + "'", start, std::string(id));
    }
    vars_.push_back(*slot);
    emit(Instruction{Op::variable, static_cast<std::uint32_t>(*slot), 0.0});
  }

  void call(std::string_view id, std::size_t start) {
    const auto f = std::find_if(kFunctions.begin(), kFunctions.end(),
                                [&](const Function& x) { return x.name == id; });
    if (f == kFunctions.end())
      fail("unknown function '" + std::string(id) + "'", start, std::string(id));
    ++pos_;  // '('
    int args = 0;
    skip_space();
    if (!(pos_ < s_.size() && s_[pos_] == ')')) {
      for (;;) {
        comparison();
        ++args;
        if (args >= 2 && f->max_args < 0) emit(f->op);  // min/max fold pairwise
        if (!accept(',')) break;
      }
    }
    if (!accept(')'))
      fail("expected ')' or ',' in the call of " + std::string(id) + ", found " + found());
    const bool ok = args >= f->min_args && (f->max_args < 0 || args <= f->max_args);
    if (!ok) {
      std::string want =
          f->max_args < 0 ? "at least " + std::to_string(f->min_args) : std::to_string(f->min_args);
      fail(std::string(id) + "() takes " + want + " argument" + (f->min_args == 1 ? "" : "s") +
               ", given " + std::to_string(args),
           start);
    }
    if (f->max_args >= 0) emit(f->op);
  }

  std::string_view s_;
  const NameResolver& resolve_;
  std::size_t pos_ = 0;
  int depth_ = -1;  // nesting level: 0 in the outermost unary()
  std::vector<Instruction> code_;
  std::vector<std::size_t> vars_;
};

Expression::Expression() : program_{{Op::constant, 0, 0.0}} {}

Expression Expression::constant(double value) {
  Expression e;
  e.program_[0].value = value;
  return e;
}

Expression Expression::compile(std::string_view text, const NameResolver& resolve) {
  return ExpressionParser(text, resolve).run();
}

double Expression::evaluate(std::span<const double> values) const {
  if (values.size() < slot_count())
    throw std::invalid_argument("Expression::evaluate: " + std::to_string(values.size()) +
                                " values given, the expression uses slot " +
                                std::to_string(slot_count() - 1));
  if (program_.size() == 1 && program_[0].op == Op::constant) return program_[0].value;
  constexpr std::size_t kInline = 32;
  std::array<double, kInline> inline_stack{};
  std::vector<double> heap_stack;
  double* stack = inline_stack.data();
  if (max_depth_ > kInline) {
    heap_stack.resize(max_depth_);
    stack = heap_stack.data();
  }
  std::size_t top = 0;  // number of values on the stack
  for (const Instruction& ins : program_) {
    switch (ins.op) {
      case Op::constant: stack[top++] = ins.value; break;
      case Op::variable: stack[top++] = values[ins.slot]; break;
      case Op::add:
        --top;
        stack[top - 1] += stack[top];
        break;
      case Op::sub:
        --top;
        stack[top - 1] -= stack[top];
        break;
      case Op::mul:
        --top;
        stack[top - 1] *= stack[top];
        break;
      case Op::div:
        --top;
        stack[top - 1] /= stack[top];
        break;
      default:
        if (arity(ins.op) == 1) {
          stack[top - 1] = apply1(ins.op, stack[top - 1]);
        } else {
          --top;
          stack[top - 1] = apply2(ins.op, stack[top - 1], stack[top]);
        }
    }
  }
  return stack[0];
}

}  // namespace fdi

// ---------------------------------------------------------------------------------------------
// Interval arithmetic and the interval interpreter (expression.h, "Interval evaluation").

namespace fdi {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const Interval kEntire{-kInf, kInf};
const Interval kInvalid{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
constexpr int kLibUlps = 4;  // outward steps after a library function (glibc: <= 2 ulps documented)

double lib_down(double x) {
  for (int i = 0; i < kLibUlps; ++i) x = round_down(x);
  return x;
}
double lib_up(double x) {
  for (int i = 0; i < kLibUlps; ++i) x = round_up(x);
  return x;
}
// [f(lo), f(hi)] of a nondecreasing library function, widened.
template <class F>
Interval increasing(const Interval& a, F f) {
  return {lib_down(f(a.lo)), lib_up(f(a.hi))};
}
Interval clamp(Interval r, double lo, double hi) { return {std::max(r.lo, lo), std::min(r.hi, hi)}; }

// Whether c + k p lies in [lo, hi] for some integer k, deciding generously (a margin of 1e-9 of
// the period and of the magnitude covers the rounding of the quotient and of p = 2 pi).
bool hits(double lo, double hi, double c, double p) {
  const double margin = 1e-9 * (1.0 + std::max(std::abs(lo), std::abs(hi)) / p);
  const double k = std::ceil((lo - c) / p - margin);
  return c + k * p <= hi + margin * p;
}

// sin over a (finite, narrower than 2 pi): the ends, and +-1 where a critical point may be inside.
Interval interval_sin_cos(const Interval& a, bool cosine) {
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || a.width() >= 2 * std::numbers::pi) return {-1.0, 1.0};
  const auto f = [cosine](double x) { return cosine ? std::cos(x) : std::sin(x); };
  const double fl = f(a.lo), fh = f(a.hi);
  Interval r{lib_down(std::min(fl, fh)), lib_up(std::max(fl, fh))};
  const double pi = std::numbers::pi, two_pi = 2 * pi;
  if (hits(a.lo, a.hi, cosine ? 0.0 : pi / 2, two_pi)) r.hi = 1.0;
  if (hits(a.lo, a.hi, cosine ? pi : -pi / 2, two_pi)) r.lo = -1.0;
  return clamp(r, -1.0, 1.0);
}

Interval interval_pow(const Interval& a, const Interval& b) {
  if (!a.valid() || !b.valid()) return kInvalid;
  const bool integer = b.lo == b.hi && std::isfinite(b.lo) && b.lo == std::floor(b.lo) && std::abs(b.lo) < 0x1p31;
  if (integer) {
    const double n = b.lo;
    if (n == 0) return {1.0, 1.0};
    if (n < 0 && a.contains(0.0)) return kEntire;
    const bool even = std::fmod(n, 2.0) == 0;
    double lo = std::pow(a.lo, n), hi = std::pow(a.hi, n);
    if (lo > hi) std::swap(lo, hi);
    if (even && a.contains(0.0)) return {0.0, lib_up(std::max(std::pow(a.lo, n), std::pow(a.hi, n)))};
    return {lib_down(lo), lib_up(hi)};
  }
  if (a.lo < 0) return kInvalid;  // a non-integer power of a negative number
  if (a.lo == 0 && b.lo < 0) return kEntire;
  // x^y is monotone in x for fixed y and in y for fixed x > 0: extremes at the corners.
  double lo = kInf, hi = -kInf;
  for (double x : {a.lo, a.hi})
    for (double y : {b.lo, b.hi}) {
      const double v = std::pow(x, y);
      if (std::isnan(v)) return kEntire;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return {std::max(0.0, lib_down(lo)), lib_up(hi)};
}

Interval interval_atan2(const Interval& y, const Interval& x) {
  const double pi_up = lib_up(std::numbers::pi);
  // The box meets the origin or the cut along the negative x axis: the whole range.
  if (x.lo <= 0 && y.contains(0.0)) return {-pi_up, pi_up};
  double lo = kInf, hi = -kInf;
  for (double yy : {y.lo, y.hi})
    for (double xx : {x.lo, x.hi}) {
      const double v = std::atan2(yy, xx);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return {lib_down(lo), lib_up(hi)};
}

Interval interval_compare(Op op, const Interval& a, const Interval& b) {
  const Interval maybe{0.0, 1.0};
  switch (op) {
    case Op::lt: return a.hi < b.lo ? 1.0 : (a.lo >= b.hi ? 0.0 : maybe);
    case Op::le: return a.hi <= b.lo ? 1.0 : (a.lo > b.hi ? 0.0 : maybe);
    case Op::gt: return a.lo > b.hi ? 1.0 : (a.hi <= b.lo ? 0.0 : maybe);
    case Op::ge: return a.lo >= b.hi ? 1.0 : (a.hi < b.lo ? 0.0 : maybe);
    case Op::eq:
      if (a.lo == a.hi && b.lo == b.hi && a.lo == b.lo) return 1.0;
      return (a.hi < b.lo || b.hi < a.lo) ? 0.0 : maybe;
    default:  // ne
      if (a.lo == a.hi && b.lo == b.hi && a.lo == b.lo) return 0.0;
      return (a.hi < b.lo || b.hi < a.lo) ? 1.0 : maybe;
  }
}

Interval interval_apply1(Op op, const Interval& a) {
  if (!a.valid()) return kInvalid;
  const double pi = std::numbers::pi;
  switch (op) {
    case Op::neg: return -a;
    case Op::sqrt:
      if (a.lo < 0) return kInvalid;
      return {a.lo == 0 ? 0.0 : round_down(std::sqrt(a.lo)), round_up(std::sqrt(a.hi))};
    case Op::exp: return clamp(increasing(a, [](double x) { return std::exp(x); }), 0.0, kInf);
    case Op::log:
      if (a.lo < 0) return kInvalid;
      return increasing(a, [](double x) { return std::log(x); });
    case Op::log10:
      if (a.lo < 0) return kInvalid;
      return increasing(a, [](double x) { return std::log10(x); });
    case Op::sin: return interval_sin_cos(a, false);
    case Op::cos: return interval_sin_cos(a, true);
    case Op::tan:
      if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || a.width() >= pi || hits(a.lo, a.hi, pi / 2, pi)) return kEntire;
      return increasing(a, [](double x) { return std::tan(x); });
    case Op::asin:
      if (a.lo < -1 || a.hi > 1) return kInvalid;
      return increasing(a, [](double x) { return std::asin(x); });
    case Op::acos:
      if (a.lo < -1 || a.hi > 1) return kInvalid;
      return {std::max(0.0, lib_down(std::acos(a.hi))), lib_up(std::acos(a.lo))};
    case Op::atan: return increasing(a, [](double x) { return std::atan(x); });
    case Op::sinh: return increasing(a, [](double x) { return std::sinh(x); });
    case Op::cosh: return {std::max(1.0, lib_down(std::cosh(a.mig()))), lib_up(std::cosh(a.mag()))};
    case Op::tanh: return clamp(increasing(a, [](double x) { return std::tanh(x); }), -1.0, 1.0);
    case Op::abs: return {a.mig(), a.mag()};
    case Op::sign: return {apply1(Op::sign, a.lo), apply1(Op::sign, a.hi)};
    case Op::floor: return {std::floor(a.lo), std::floor(a.hi)};
    case Op::ceil: return {std::ceil(a.lo), std::ceil(a.hi)};
    default: return kInvalid;
  }
}

Interval interval_apply2(Op op, const Interval& a, const Interval& b) {
  if (!a.valid() || !b.valid()) return kInvalid;
  switch (op) {
    case Op::add: return a + b;
    case Op::sub: return a - b;
    case Op::mul: return a * b;
    case Op::div: return a / b;
    case Op::pow: return interval_pow(a, b);
    case Op::atan2: return interval_atan2(a, b);
    case Op::min: return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)};
    case Op::max: return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
    case Op::lt:
    case Op::le:
    case Op::gt:
    case Op::ge:
    case Op::eq:
    case Op::ne: return interval_compare(op, a, b);
    default: return kInvalid;
  }
}

}  // namespace

double round_down(double x) { return std::nextafter(x, -kInf); }
double round_up(double x) { return std::nextafter(x, kInf); }

double Interval::mag() const { return std::max(std::abs(lo), std::abs(hi)); }
double Interval::mig() const { return contains(0.0) ? 0.0 : std::min(std::abs(lo), std::abs(hi)); }
Interval& Interval::operator+=(const Interval& b) { return *this = *this + b; }
Interval& Interval::operator-=(const Interval& b) { return *this = *this - b; }

namespace {
bool is_point(const Interval& a, double v) { return a.lo == v && a.hi == v; }
// a + b of doubles when it is exact (Knuth's TwoSum error is 0), else NaN.
double exact_sum(double a, double b) {
  const double s = a + b, bb = s - a;
  return std::isfinite(s) && (a - (s - bb)) + (b - bb) == 0 ? s : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

// Exact cases are not widened (a structural zero of a model matrix stays [0, 0]).
Interval operator+(const Interval& a, const Interval& b) {
  if (is_point(b, 0.0)) return a;
  if (is_point(a, 0.0)) return b;
  if (a.lo == a.hi && b.lo == b.hi) {
    const double s = exact_sum(a.lo, b.lo);
    if (!std::isnan(s)) return s;
  }
  return {round_down(a.lo + b.lo), round_up(a.hi + b.hi)};
}
Interval operator-(const Interval& a) { return {-a.hi, -a.lo}; }
Interval operator-(const Interval& a, const Interval& b) { return a + (-b); }

Interval operator*(const Interval& a, const Interval& b) {
  if (!a.valid() || !b.valid()) return kInvalid;
  if (is_point(a, 0.0) || is_point(b, 0.0)) return 0.0;
  if (is_point(a, 1.0)) return b;
  if (is_point(b, 1.0)) return a;
  if (is_point(a, -1.0)) return -b;
  if (is_point(b, -1.0)) return -a;
  // An infinite end stands for unbounded reals, so 0 * inf is 0 (IEEE 1788).
  double lo = kInf, hi = -kInf;
  for (double x : {a.lo, a.hi})
    for (double y : {b.lo, b.hi}) {
      double v = x * y;
      if (std::isnan(v)) v = 0.0;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return {round_down(lo), round_up(hi)};
}

Interval operator/(const Interval& a, const Interval& b) {
  if (!a.valid() || !b.valid()) return kInvalid;
  if (b.contains(0.0)) return kEntire;
  double lo = kInf, hi = -kInf;
  for (double x : {a.lo, a.hi})
    for (double y : {b.lo, b.hi}) {
      const double v = x / y;
      if (std::isnan(v)) return kEntire;  // inf / inf
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return {round_down(lo), round_up(hi)};
}

Interval hull(const Interval& a, const Interval& b) {
  if (!a.valid() || !b.valid()) return kInvalid;
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}

Interval intersect(const Interval& a, const Interval& b) {
  const Interval r{std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
  return r.valid() ? r : kInvalid;
}

Interval Expression::evaluate_interval(std::span<const Interval> values) const {
  if (values.size() < slot_count())
    throw std::invalid_argument("Expression::evaluate_interval: " + std::to_string(values.size()) +
                                " intervals given, the expression uses slot " + std::to_string(slot_count() - 1));
  constexpr std::size_t kInline = 32;
  std::array<Interval, kInline> inline_stack{};
  std::vector<Interval> heap_stack;
  Interval* stack = inline_stack.data();
  if (max_depth_ > kInline) {
    heap_stack.resize(max_depth_);
    stack = heap_stack.data();
  }
  std::size_t top = 0;
  for (const Instruction& ins : program_) {
    if (ins.op == Op::constant) {
      stack[top++] = Interval(ins.value);
    } else if (ins.op == Op::variable) {
      stack[top++] = values[ins.slot];
    } else if (arity(ins.op) == 1) {
      stack[top - 1] = interval_apply1(ins.op, stack[top - 1]);
    } else {
      --top;
      stack[top - 1] = interval_apply2(ins.op, stack[top - 1], stack[top]);
    }
  }
  return stack[0];
}

}  // namespace fdi

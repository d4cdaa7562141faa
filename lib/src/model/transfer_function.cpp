#include "fdi/model/transfer_function.h"

#include <cmath>
#include <limits>

namespace fdi {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMaxPower = 64;  // a larger integer power of the variable is refused
constexpr std::size_t kMaxDegree = TransferLimits::max_degree;

// A polynomial with, per coefficient, a bound of the magnitudes it was computed from (for the
// decision "this leading coefficient is rounding noise").
struct Poly {
  Polynomial c;
  Polynomial mag;
};

Poly poly(Polynomial c) {
  Polynomial m(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) m[k] = std::abs(c[k]);
  return {std::move(c), std::move(m)};
}

void trim_exact(Polynomial& p) {
  while (p.size() > 1 && p.back() == 0.0) p.pop_back();
}

Poly mul(const Polynomial& a, const Polynomial& b) {
  // The degree of the product (exact zeros trimmed, so a nonzero product has degree
  // deg a + deg b), checked before the work.
  if (a.size() + b.size() - 2 > kMaxDegree && !(a.size() == 1 && a[0] == 0.0) &&
      !(b.size() == 1 && b[0] == 0.0))
    throw TransferError("a polynomial of degree " + std::to_string(a.size() + b.size() - 2) +
                        ", above the limit " + std::to_string(kMaxDegree) +
                        " (TransferLimits::max_degree)");
  Poly r{Polynomial(a.size() + b.size() - 1, 0.0), Polynomial(a.size() + b.size() - 1, 0.0)};
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      r.c[i + j] += a[i] * b[j];
      r.mag[i + j] += std::abs(a[i] * b[j]);
    }
  trim_exact(r.c);
  r.mag.resize(r.c.size());
  return r;
}

// a + sign b; leading coefficients within the rounding error of their terms are zero.
Polynomial add(const Poly& a, const Poly& b, double sign) {
  const std::size_t n = std::max(a.c.size(), b.c.size());
  Polynomial r(n, 0.0), m(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    if (k < a.c.size()) r[k] += a.c[k], m[k] += a.mag[k];
    if (k < b.c.size()) r[k] += sign * b.c[k], m[k] += b.mag[k];
  }
  while (r.size() > 1 && std::abs(r.back()) <= 4 * kEps * m[r.size() - 1]) r.pop_back();
  if (r.size() == 1 && std::abs(r[0]) <= 4 * kEps * m[0]) r[0] = 0.0;
  return r;
}

bool is_zero(const Polynomial& p) { return p.size() == 1 && p[0] == 0.0; }
bool is_constant(const RationalFunction& r) { return r.num.size() == 1 && r.den.size() == 1; }
double value_of(const RationalFunction& r) { return r.num[0] / r.den[0]; }
RationalFunction constant(double v) { return {{v}, {1.0}}; }

RationalFunction plus(const RationalFunction& a, const RationalFunction& b, double sign) {
  if (a.den == b.den) return {add(poly(a.num), poly(b.num), sign), a.den};
  Polynomial num = add(mul(a.num, b.den), mul(b.num, a.den), sign);
  if (is_zero(num)) return constant(0.0);
  return {std::move(num), mul(a.den, b.den).c};
}

RationalFunction times(const RationalFunction& a, const RationalFunction& b) {
  if (is_zero(a.num) || is_zero(b.num)) return constant(0.0);
  return {mul(a.num, b.num).c, mul(a.den, b.den).c};
}

RationalFunction divide(const RationalFunction& a, const RationalFunction& b) {
  if (is_zero(b.num)) throw TransferError("division by zero");
  if (is_zero(a.num)) return constant(0.0);
  return {mul(a.num, b.den).c, mul(a.den, b.num).c};
}

RationalFunction power(const RationalFunction& a, const RationalFunction& e) {
  if (!is_constant(e)) throw TransferError("the variable in an exponent");
  const double x = value_of(e);
  if (is_constant(a)) return constant(std::pow(value_of(a), x));
  if (x != std::floor(x) || std::abs(x) > kMaxPower)
    throw TransferError("a power of the variable must have an integer exponent of at most " +
                        std::to_string(kMaxPower) + " in magnitude, found " +
                        std::to_string(x));
  RationalFunction r = constant(1.0);
  for (int k = 0; k < static_cast<int>(std::abs(x)); ++k) r = times(r, a);
  return x < 0 ? divide(constant(1.0), r) : r;
}

bool binary(Expression::Op op) {
  using Op = Expression::Op;
  switch (op) {
    case Op::add: case Op::sub: case Op::mul: case Op::div: case Op::pow: case Op::lt:
    case Op::le: case Op::gt: case Op::ge: case Op::eq: case Op::ne: case Op::atan2:
    case Op::min: case Op::max: return true;
    default: return false;
  }
}

const char* name_of(Expression::Op op) {
  using Op = Expression::Op;
  switch (op) {
    case Op::lt: return "<";
    case Op::le: return "<=";
    case Op::gt: return ">";
    case Op::ge: return ">=";
    case Op::eq: return "==";
    case Op::ne: return "!=";
    case Op::atan2: return "atan2";
    case Op::min: return "min";
    case Op::max: return "max";
    case Op::sqrt: return "sqrt";
    case Op::exp: return "exp";
    case Op::log: return "log";
    case Op::log10: return "log10";
    case Op::sin: return "sin";
    case Op::cos: return "cos";
    case Op::tan: return "tan";
    case Op::asin: return "asin";
    case Op::acos: return "acos";
    case Op::atan: return "atan";
    case Op::sinh: return "sinh";
    case Op::cosh: return "cosh";
    case Op::tanh: return "tanh";
    case Op::abs: return "abs";
    case Op::sign: return "sign";
    case Op::floor: return "floor";
    case Op::ceil: return "ceil";
    default: return "an operation";
  }
}

// A function or comparison of constant arguments, with the expression layer's own semantics: the
// one-operation expression "f(a)" ("a < b", "atan2(a, b)") compiled and evaluated on the values.
double scalar(Expression::Op op, double a, double b) {
  const std::string f = name_of(op);
  const bool infix = f.find_first_of("<>=!") != std::string::npos;
  const std::string text = infix ? "a " + f + " b" : binary(op) ? f + "(a, b)" : f + "(a)";
  const Expression e = Expression::compile(text, [](std::string_view n) -> std::optional<std::size_t> {
    return n == "a" ? 0 : 1;
  });
  const double v[2] = {a, b};
  return e.evaluate(v);
}

}  // namespace

RationalFunction evaluate_rational(const Expression& e, std::span<const double> values,
                                   std::size_t variable) {
  using Op = Expression::Op;
  std::vector<RationalFunction> stack;
  for (const Expression::Instruction& ins : e.program()) {
    switch (ins.op) {
      case Op::constant: stack.push_back(constant(ins.value)); continue;
      case Op::variable:
        if (ins.slot == variable) {
          stack.push_back({{0.0, 1.0}, {1.0}});
        } else {
          if (ins.slot >= values.size())
            throw std::invalid_argument("evaluate_rational: no value for slot " +
                                        std::to_string(ins.slot));
          stack.push_back(constant(values[ins.slot]));
        }
        continue;
      case Op::neg:
        for (double& c : stack.back().num) c = -c;
        continue;
      default: break;
    }
    if (binary(ins.op)) {
      const RationalFunction b = stack.back();
      stack.pop_back();
      RationalFunction& a = stack.back();
      switch (ins.op) {
        case Op::add: a = plus(a, b, 1.0); break;
        case Op::sub: a = plus(a, b, -1.0); break;
        case Op::mul: a = times(a, b); break;
        case Op::div: a = divide(a, b); break;
        case Op::pow: a = power(a, b); break;
        default:
          if (!is_constant(a) || !is_constant(b))
            throw TransferError(std::string("the variable inside ") + name_of(ins.op));
          a = constant(scalar(ins.op, value_of(a), value_of(b)));
      }
    } else {
      RationalFunction& a = stack.back();
      if (!is_constant(a)) throw TransferError(std::string("the variable inside ") + name_of(ins.op));
      a = constant(scalar(ins.op, value_of(a), 0.0));
    }
  }
  RationalFunction r = stack.empty() ? constant(0.0) : stack.back();
  for (const Polynomial* p : {&r.num, &r.den})
    for (double c : *p)
      if (!std::isfinite(c)) throw TransferError("a coefficient is not finite");
  return r;
}

Complex evaluate_at(const RationalFunction& g, Complex l) {
  auto horner = [l](const Polynomial& p) {
    Complex v = 0.0;
    for (std::size_t k = p.size(); k-- > 0;) v = v * l + p[k];
    return v;
  };
  return horner(g.num) / horner(g.den);
}

std::size_t realization_order(const RationalFunction& g) {
  if (is_zero(g.num)) return 0;
  const std::size_t n = g.den.size() - 1, m = g.num.size() - 1;
  return n + (m > n ? m - n + 1 : 0);
}

ExactRealization realize_transfer(const std::vector<RationalFunction>& entries, Index rows,
                                  Index cols) {
  if (static_cast<Index>(entries.size()) != rows * cols)
    throw std::invalid_argument("realize_transfer: " + std::to_string(entries.size()) +
                                " entries for a " + std::to_string(rows) + " x " +
                                std::to_string(cols) + " matrix");
  std::size_t order = 0;
  for (const RationalFunction& g : entries) order += realization_order(g);
  if (order > static_cast<std::size_t>(TransferLimits::max_realization_order))
    throw TransferError("an exact realization of order " + std::to_string(order) +
                        ", above the limit " +
                        std::to_string(TransferLimits::max_realization_order) +
                        " (TransferLimits::max_realization_order)");
  // One block per entry part: its A, E, B (column), C (row).
  struct Block {
    Matrix A, E;
    Vector b, c;
    Index row, col;
  };
  std::vector<Block> blocks;
  ExactRealization out;
  out.D = Matrix::Zero(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) {
      const RationalFunction& g = entries[static_cast<std::size_t>(j * rows + i)];
      if (is_zero(g.num)) continue;
      const double lead = g.den.back();
      Polynomial d = g.den, r = g.num;
      for (double& x : d) x /= lead;
      for (double& x : r) x /= lead;
      const std::size_t n = d.size() - 1;
      // Polynomial division r = q d + remainder (d monic).
      Polynomial q(r.size() > n ? r.size() - n : 1, 0.0);
      for (std::size_t k = r.size(); k-- > n;) {
        const double t = r[k];
        q[k - n] = t;
        for (std::size_t m = 0; m <= n; ++m) r[k - n + m] -= t * d[m];
      }
      r.resize(std::max<std::size_t>(n, 1), 0.0);
      if (n == 0) r.assign(1, 0.0);
      out.D(i, j) += q[0];
      bool remainder = false;
      for (std::size_t k = 0; k < n; ++k) remainder = remainder || r[k] != 0.0;
      if (remainder) {
        const auto nn = static_cast<Index>(n);
        Block b{Matrix::Zero(nn, nn), Matrix::Identity(nn, nn), Vector::Zero(nn), Vector::Zero(nn), i, j};
        for (Index k = 0; k + 1 < nn; ++k) b.A(k, k + 1) = 1.0;
        for (Index k = 0; k < nn; ++k) {
          b.A(nn - 1, k) = -d[static_cast<std::size_t>(k)];
          b.c(k) = r[static_cast<std::size_t>(k)];
        }
        b.b(nn - 1) = 1.0;
        blocks.push_back(std::move(b));
      }
      const auto k = static_cast<Index>(q.size()) - 1;
      if (k >= 1) {
        out.proper = false;
        Block b{Matrix::Identity(k + 1, k + 1), Matrix::Zero(k + 1, k + 1), Vector::Zero(k + 1),
                Vector::Zero(k + 1), i, j};
        for (Index m = 0; m < k; ++m) b.E(m, m + 1) = 1.0;
        b.b(k) = 1.0;
        for (Index p = 1; p <= k; ++p) b.c(k - p) = -q[static_cast<std::size_t>(p)];
        blocks.push_back(std::move(b));
      }
    }
  Index n = 0;
  for (const Block& b : blocks) n += b.A.rows();
  out.A = Matrix::Zero(n, n);
  out.E = Matrix::Zero(n, n);
  out.B = Matrix::Zero(n, cols);
  out.C = Matrix::Zero(rows, n);
  Index o = 0;
  for (const Block& b : blocks) {
    const Index k = b.A.rows();
    out.A.block(o, o, k, k) = b.A;
    out.E.block(o, o, k, k) = b.E;
    out.B.block(o, b.col, k, 1) = b.b;
    out.C.block(b.row, o, 1, k) = b.c.transpose();
    o += k;
  }
  return out;
}

}  // namespace fdi

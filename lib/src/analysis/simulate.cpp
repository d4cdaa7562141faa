#include "fdi/analysis/simulate.h"

#include <cmath>
#include <map>
#include <stdexcept>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <unsupported/Eigen/MatrixFunctions>
#pragma GCC diagnostic pop

#include "fdi/analysis/poles.h"
#include "fdi/analysis/standardize.h"
#include "fdi/core/status.h"
#include "fdi/core/text_format.h"

namespace fdi {
namespace {

struct StepMatrices {
  Matrix Phi, G1, G2;  // x+ = Phi x + G1 u_k + G2 (u_{k+1} - u_k)
};

StepMatrices step_matrices(const Matrix& A, const Matrix& B, double h, InputHold hold) {
  const Index n = A.rows(), m = B.cols();
  StepMatrices s;
  if (hold == InputHold::zoh) {
    Matrix M = Matrix::Zero(n + m, n + m);
    M.topLeftCorner(n, n) = A * h;
    M.topRightCorner(n, m) = B * h;
    const Matrix X = M.exp();
    s.Phi = X.topLeftCorner(n, n);
    s.G1 = X.topRightCorner(n, m);
    s.G2 = Matrix::Zero(n, m);
  } else {
    Matrix M = Matrix::Zero(n + 2 * m, n + 2 * m);
    M.topLeftCorner(n, n) = A * h;
    M.block(0, n, n, m) = B * h;
    M.block(n, n + m, m, m) = Matrix::Identity(m, m);
    const Matrix X = M.exp();
    s.Phi = X.topLeftCorner(n, n);
    s.G1 = X.block(0, n, n, m);
    s.G2 = X.block(0, n + m, n, m);
  }
  return s;
}

// A matrix of the plant with an entry that is not a finite double (a parameter too large).
void check_finite(const Matrix& M, const char* name) {
  for (Index j = 0; j < M.cols(); ++j)
    for (Index i = 0; i < M.rows(); ++i)
      if (!std::isfinite(M(i, j)))
        throw NumericalError(std::string("simulate: the plant's matrix ") + name + "(" + std::to_string(i + 1) + "," +
                             std::to_string(j + 1) + ") is " + format_double("%g", M(i, j)) +
                             " (a parameter too large for double precision?)");
}

// The state or output left the doubles at time t: a numerical failure naming the cause, not rows
// of inf. The cause is instability when a pole lies outside the stability region, else the size
// of the inputs or the initial state.
[[noreturn]] void overflowed(const StateSpace& sys, double t) {
  const std::string at = format_double("%.10g", t);
  const Poles p = poles(sys);
  if (usable(p.status) && p.finite.size() > 0 && !is_stable(p, sys.is_discrete())) {
    const Complex worst = p.finite(0);  // largest real part (continuous) or modulus (discrete)
    const std::string where = sys.is_discrete() ? "|z| = " + format_double("%.6g", std::abs(worst))
                                                : "Re = " + format_double("%.6g", worst.real());
    throw NumericalError("simulate: the plant is unstable and the simulation overflowed at t = " + at +
                         " s (pole with " + where + ")");
  }
  throw NumericalError("simulate: the simulation overflowed at t = " + at +
                       " s (the inputs or the initial state too large for double precision)");
}

}  // namespace

SimulationResult simulate(const StateSpace& sys0, const Matrix& u, const Vector& t,
                          const Vector& x0, const SimulationOptions& opt) {
  const Standardized st = standardize(sys0);
  if (!usable(st.status)) throw NumericalError("simulate: " + st.message);
  const StateSpace& sys = st.system;
  const Index n = sys.order(), m = sys.num_inputs(), p = sys.num_outputs(), N = u.rows();
  if (u.cols() != m) throw std::invalid_argument("simulate: u must have one column per input");
  if (x0.size() != 0 && x0.size() != n) throw std::invalid_argument("simulate: x0 has wrong size");
  if (sys0.is_descriptor() && x0.size() != 0 && n != sys0.order())
    throw std::invalid_argument("simulate: x0 of a singular descriptor system is not supported");
  check_finite(sys.A(), "A");
  check_finite(sys.B(), "B");
  check_finite(sys.C(), "C");
  check_finite(sys.D(), "D");
  SimulationResult r;
  r.y.resize(N, p);
  if (opt.keep_states) r.x.resize(N, n);
  Vector x = x0.size() ? x0 : Vector::Zero(n);
  if (sys.is_discrete()) {
    r.t = Vector::LinSpaced(N, 0.0, sys.ts() * static_cast<double>(N - 1));
    for (Index k = 0; k < N; ++k) {
      const Vector uk = u.row(k).transpose();
      r.y.row(k) = (sys.C() * x + sys.D() * uk).transpose();
      if (!x.allFinite() || !r.y.row(k).allFinite()) overflowed(sys, r.t(k));
      if (opt.keep_states) r.x.row(k) = x.transpose();
      x = sys.A() * x + sys.B() * uk;
    }
    return r;
  }
  if (t.size() != N) throw std::invalid_argument("simulate: t must have one entry per input sample");
  for (Index k = 0; k + 1 < N; ++k)
    if (!(t(k + 1) > t(k))) throw std::invalid_argument("simulate: t must be increasing");
  r.t = t;
  std::map<double, StepMatrices> cache;  // keyed by the step length rounded to 1e-12 relative
  for (Index k = 0; k < N; ++k) {
    const Vector uk = u.row(k).transpose();
    r.y.row(k) = (sys.C() * x + sys.D() * uk).transpose();
    if (!x.allFinite() || !r.y.row(k).allFinite()) overflowed(sys, t(k));
    if (opt.keep_states) r.x.row(k) = x.transpose();
    if (k + 1 == N) break;
    const double h = t(k + 1) - t(k);
    const double key = std::round(h / (t(N - 1) - t(0)) * 1e12);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, step_matrices(sys.A(), sys.B(), h, opt.hold)).first;
    const StepMatrices& s = it->second;
    x = s.Phi * x + s.G1 * uk;
    if (opt.hold == InputHold::linear) x += s.G2 * (u.row(k + 1).transpose() - uk);
  }
  return r;
}

std::vector<Matrix> step_response(const StateSpace& sys, const Vector& t) {
  std::vector<Matrix> out;
  const Index N = t.size();
  for (Index j = 0; j < sys.num_inputs(); ++j) {
    Matrix u = Matrix::Zero(N, sys.num_inputs());
    u.col(j).setOnes();
    out.push_back(simulate(sys, u, t).y);
  }
  return out;
}

}  // namespace fdi

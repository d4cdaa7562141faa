#include "fdi/analysis/riccati.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/analysis/lyapunov.h"
#include "fdi/core/lapack.h"
#include "fdi/core/tolerance.h"

namespace fdi {
namespace {

enum class Kind { discrete, continuous };

struct Data {
  Matrix A, B, Q, R, S, E;  // S and E filled in (zero, identity) when absent
  bool has_e = false;
};

Data check(const char* who, const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
           const Matrix& S, const Matrix& E) {
  const std::string w(who);
  const Index n = A.rows(), m = B.cols();
  if (A.cols() != n) throw std::invalid_argument(w + ": A must be square");
  if (B.rows() != n) throw std::invalid_argument(w + ": B must have as many rows as A");
  if (Q.rows() != n || Q.cols() != n) throw std::invalid_argument(w + ": Q must be n x n");
  if (R.rows() != m || R.cols() != m) throw std::invalid_argument(w + ": R must be m x m");
  if (S.size() != 0 && (S.rows() != n || S.cols() != m))
    throw std::invalid_argument(w + ": S must be n x m");
  if (E.size() != 0 && (E.rows() != n || E.cols() != n))
    throw std::invalid_argument(w + ": E must be n x n");
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite() || !S.allFinite() ||
      !E.allFinite())
    throw std::invalid_argument(w + ": the data must be finite");
  Data d{A, B, 0.5 * (Q + Q.transpose()), 0.5 * (R + R.transpose()),
         S.size() != 0 ? S : Matrix::Zero(n, m), E.size() != 0 ? E : Matrix::Identity(n, n),
         E.size() != 0};
  return d;
}

bool stable_eigenvalue(Kind kind, Complex alpha, double beta) {
  if (beta <= 0.0) return false;  // infinite (dgges returns beta >= 0)
  if (kind == Kind::discrete) return std::abs(alpha) < beta;
  return alpha.real() < 0.0;
}

// On the stability boundary to tol::riccati_boundary (a finite eigenvalue alpha / beta).
bool boundary_eigenvalue(Kind kind, Complex alpha, double beta) {
  if (beta <= 0.0) return false;
  const Complex l = alpha / beta;
  if (kind == Kind::discrete) return std::abs(std::abs(l) - 1.0) <= tol::riccati_boundary;
  return std::abs(l.real()) <= tol::riccati_boundary * std::max(1.0, std::abs(l));
}

bool closed_loop_stable(Kind kind, const CVector& lambda) {
  for (const Complex& l : lambda) {
    if (!std::isfinite(l.real()) || !std::isfinite(l.imag())) return false;
    if (kind == Kind::discrete ? std::abs(l) >= 1.0 - tol::stability_margin(1.0)
                               : l.real() >= -tol::stability_margin(std::abs(l)))
      return false;
  }
  return true;
}

// Gain, residual and closed loop of a candidate X (the certificate); `res` the equation's value.
void certify(Kind kind, const Data& d, RiccatiResult& r, Matrix* res_out = nullptr) {
  const Matrix& X = r.X;
  Matrix G, M, T1a, T1b;
  if (kind == Kind::discrete) {
    G = d.A.transpose() * X * d.B + d.S;
    M = d.R + d.B.transpose() * X * d.B;
    T1a = d.A.transpose() * X * d.A;
    T1b = -(d.E.transpose() * X * d.E);
  } else {
    G = d.E.transpose() * X * d.B + d.S;
    M = d.R;
    T1a = d.A.transpose() * X * d.E;
    T1b = T1a.transpose();
  }
  const Eigen::PartialPivLU<Matrix> lu(M);
  r.K = lu.solve(G.transpose());
  const Matrix T3 = G * r.K;
  const Matrix res = T1a + T1b - T3 + d.Q;
  const double size = T1a.norm() + T1b.norm() + T3.norm() + d.Q.norm();
  r.residual = size > 0 ? res.norm() / size : res.norm();
  if (res_out) *res_out = res;
  if (!std::isfinite(r.residual)) r.residual = std::numeric_limits<double>::infinity();
  const Matrix Acl = d.A - d.B * r.K;
  if (d.has_e) {
    CVector alpha;
    Vector beta;
    lapack::generalized_eigenvalues(Acl, d.E, alpha, beta);
    r.closed_loop.resize(alpha.size());
    for (Index i = 0; i < alpha.size(); ++i)
      r.closed_loop(i) = beta(i) != 0.0 ? alpha(i) / beta(i)
                                        : Complex(std::numeric_limits<double>::infinity(), 0.0);
  } else {
    lapack::eigenvalues(Acl, r.closed_loop);
  }
}

// Newton steps on an ill-conditioned solution (Kleinman 1968 for the CARE, Hewer 1971 for the
// DARE): with the closed loop F = E^-1 (A - B K) the correction Delta = E^-T Y E^-1 solves
//     F' Y + Y F = -Res   (CARE),   F' Y F - Y = -Res   (DARE),
// the Lyapunov / Stein equation of lyapunov.h. Taken while the residual exceeds `accept` and
// decreases (at most kMaxNewtonSteps); the better iterate is kept.
constexpr int kMaxNewtonSteps = 3;
void refine(Kind kind, const Data& d, RiccatiResult& r, Matrix res, double accept) {
  for (int step = 0; step < kMaxNewtonSteps && !(r.residual <= accept); ++step) {
    const Matrix Acl = d.A - d.B * r.K;
    const Eigen::PartialPivLU<Matrix> e(d.E);
    const Matrix F = d.has_e ? Matrix(e.solve(Acl)) : Acl;
    const LyapunovResult ly = kind == Kind::discrete ? lyapunov_discrete(F.transpose(), res)
                                                     : lyapunov_continuous(F.transpose(), res);
    if (!usable(ly.status)) return;
    Matrix delta = ly.X;
    if (d.has_e) {
      const Eigen::PartialPivLU<Matrix> et(d.E.transpose());
      const Matrix t = et.solve(delta);                     // E^-T Y
      delta = et.solve(t.transpose()).transpose();          // E^-T (E^-T Y)' transposed: E^-T Y E^-1
    }
    RiccatiResult next = r;
    next.X = r.X + 0.5 * (delta + delta.transpose());
    Matrix next_res;
    certify(kind, d, next, &next_res);
    if (!(next.residual < r.residual)) return;
    next.refinement_steps = r.refinement_steps + 1;
    r = std::move(next);
    res = std::move(next_res);
  }
}

RiccatiResult solve(Kind kind, const Data& d, const RiccatiOptions& options) {
  RiccatiResult r;
  const Index n = d.A.rows(), m = d.B.cols();
  if (n == 0) {
    r.X = Matrix(0, 0);
    r.K = Matrix(m, 0);
    r.status = Status::solved;
    return r;
  }
  // The extended pencil H - lambda J, (2n + m) square.
  const Index N = 2 * n + m;
  Matrix H = Matrix::Zero(N, N), J = Matrix::Zero(N, N);
  H.block(0, 0, n, n) = d.A;
  H.block(0, 2 * n, n, m) = d.B;
  H.block(n, 0, n, n) = -d.Q;
  H.block(n, 2 * n, n, m) = -d.S;
  H.block(2 * n, 0, m, n) = d.S.transpose();
  H.block(2 * n, 2 * n, m, m) = d.R;
  J.block(0, 0, n, n) = d.E;
  if (kind == Kind::discrete) {
    H.block(n, n, n, n) = d.E.transpose();
    J.block(n, n, n, n) = d.A.transpose();
    J.block(2 * n, n, m, n) = -d.B.transpose();
  } else {
    H.block(n, n, n, n) = -d.A.transpose();
    H.block(2 * n, n, m, n) = d.B.transpose();
    J.block(n, n, n, n) = d.E.transpose();
  }
  // Compression: the orthogonal complement of the last m columns' range (QR, no R^-1).
  Matrix Hc, Jc;
  if (m > 0) {
    const Eigen::HouseholderQR<Matrix> qr(H.rightCols(m));
    const Matrix Qf = qr.householderQ() * Matrix::Identity(N, N);
    const Matrix Q2 = Qf.rightCols(2 * n);
    Hc = Q2.transpose() * H.leftCols(2 * n);
    Jc = Q2.transpose() * J.leftCols(2 * n);
  } else {
    Hc = H;
    Jc = J;
  }
  Matrix Sq, Tq, Qq, Zq;
  if (!lapack::qz(Hc, Jc, Sq, Tq, Qq, Zq)) {
    r.status = Status::failed;
    r.message = "the QZ algorithm did not converge on the Riccati pencil";
    return r;
  }
  CVector alpha;
  Vector beta;
  lapack::qz_eigenvalues(Sq, Tq, alpha, beta);
  std::vector<int> select(static_cast<std::size_t>(2 * n), 0);
  Index stable = 0, boundary = 0;
  for (Index i = 0; i < 2 * n;) {
    const bool pair = i + 1 < 2 * n && Sq(i + 1, i) != 0.0;
    if (boundary_eigenvalue(kind, alpha(i), beta(i))) ++boundary;
    const bool s = stable_eigenvalue(kind, alpha(i), beta(i));
    const Index width = pair ? 2 : 1;
    for (Index k = 0; k < width; ++k) select[static_cast<std::size_t>(i + k)] = s ? 1 : 0;
    if (s) stable += width;
    i += width;
  }
  if (stable != n || boundary > 0) {
    r.status = Status::no_solution;
    r.message = std::string("the Riccati pencil has ") + std::to_string(stable) + " stable eigenvalues of " +
                std::to_string(2 * n) + " (" + std::to_string(boundary) + " on the boundary): eigenvalues on the " +
                (kind == Kind::discrete ? "unit circle" : "imaginary axis") +
                " (the pair is not stabilizable/detectable) or infinite ones (R singular)";
    return r;
  }
  if (!lapack::reorder_qz(Sq, Tq, Qq, Zq, select)) {
    r.status = Status::failed;
    r.message = "reordering the generalized Schur form failed (eigenvalues too close to swap)";
    return r;
  }
  const Matrix U1 = d.E * Zq.topLeftCorner(n, n);
  const Matrix U2 = Zq.bottomLeftCorner(n, n);
  const Eigen::PartialPivLU<Matrix> lu(U1.transpose());
  const double rcond = lu.rcond();
  if (!(rcond > tol::eps)) {
    r.status = Status::no_solution;
    r.message = "the stable deflating subspace is not a graph (its leading block is singular)";
    return r;
  }
  const Matrix X = lu.solve(U2.transpose()).transpose();
  const double xn = X.norm();
  r.symmetry = xn > 0 ? (X - X.transpose()).norm() / xn : 0.0;
  r.X = 0.5 * (X + X.transpose());
  Matrix res;
  certify(kind, d, r, &res);
  const double accept = tol::resolve(options.residual_tol, tol::riccati_residual(n, m));
  refine(kind, d, r, res, accept);
  if (!closed_loop_stable(kind, r.closed_loop)) {
    r.status = Status::solved_inaccurate;
    r.message = "the closed loop is not stable to the stability margin";
  } else if (!(r.residual <= accept)) {
    r.status = Status::solved_inaccurate;
    char text[96];
    std::snprintf(text, sizeof text, "the Riccati residual %.3g exceeds %.3g", r.residual, accept);
    r.message = text;
  } else {
    r.status = Status::solved;
  }
  return r;
}

}  // namespace

RiccatiResult solve_dare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                         const Matrix& S, const Matrix& E, const RiccatiOptions& options) {
  return solve(Kind::discrete, check("solve_dare", A, B, Q, R, S, E), options);
}

RiccatiResult solve_care(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                         const Matrix& S, const Matrix& E, const RiccatiOptions& options) {
  return solve(Kind::continuous, check("solve_care", A, B, Q, R, S, E), options);
}

}  // namespace fdi

#include "fdi/analysis/poles.h"

#include <Eigen/SVD>
#include <algorithm>
#include <vector>

#include "fdi/core/lapack.h"
#include "fdi/core/tolerance.h"

namespace fdi {
namespace {

// Splits off the infinite eigenvalues of A - lambda E by orthogonal transformations, while E is
// singular: its left null space (SVD) is rotated to the last k rows, where the pencil is the
// constant [A21 A22]; a column compression (SVD) makes those rows [0 R], R k x k invertible for
// a regular pencil, and the trailing block R - lambda 0 (k infinite eigenvalues) is dropped.
// QZ alone classifies by |beta| <= tol |alpha|, which misses the infinite eigenvalues of a
// nilpotent block of index k (perturbed to size eps^(1/k), i.e. "poles" near 1e4 for k = 4).
// Returns the number split off; (A, E) become the leading block. Stops early (the rest to QZ)
// when the constant rows lose rank (a singular pencil).
Index deflate_infinite(Matrix& A, Matrix& E) {
  const double tol = tol::rank(A.rows(), A.rows(), tol::scale_of(A, E));
  Index count = 0;
  while (A.rows() > 0) {
    const Index n = A.rows();
    const Eigen::JacobiSVD<Matrix> se(E, Eigen::ComputeFullU);
    Index r = 0;
    while (r < n && se.singularValues()(r) > tol) ++r;
    if (r == n) break;
    const Index k = n - r;
    A = (se.matrixU().transpose() * A).eval();
    E = (se.matrixU().transpose() * E).eval();
    E.bottomRows(k).setZero();
    const Eigen::JacobiSVD<Matrix> sm(A.bottomRows(k), Eigen::ComputeFullV);
    if (sm.singularValues()(k - 1) <= tol) break;
    Matrix Z(n, n);
    Z << sm.matrixV().rightCols(n - k), sm.matrixV().leftCols(k);
    A = (A * Z).eval();
    E = (E * Z).eval();
    A = A.topLeftCorner(r, r).eval();
    E = E.topLeftCorner(r, r).eval();
    count += k;
  }
  return count;
}

}  // namespace

Poles poles(const StateSpace& sys) {
  Poles r;
  const Index n = sys.order();
  std::vector<Complex> v;
  if (!sys.is_descriptor()) {
    CVector lam;
    r.status = lapack::eigenvalues(sys.A(), lam) ? Status::solved : Status::failed;
    v.assign(lam.data(), lam.data() + lam.size());
  } else {
    Matrix A = sys.A(), E = sys.E();
    r.infinite = deflate_infinite(A, E);
    CVector alpha;
    Vector beta;
    r.status = A.rows() == 0 || lapack::generalized_eigenvalues(A, E, alpha, beta) ? Status::solved
                                                                                     : Status::failed;
    const double t = tol::infinite_eigenvalue(n);
    for (Index i = 0; i < A.rows(); ++i) {
      if (std::abs(beta(i)) <= t * std::abs(alpha(i)) || beta(i) == 0.0)
        ++r.infinite;
      else
        v.push_back(alpha(i) / beta(i));
    }
  }
  const bool disc = sys.is_discrete();
  std::sort(v.begin(), v.end(), [disc](const Complex& a, const Complex& b) {
    const double ka = disc ? std::abs(a) : a.real(), kb = disc ? std::abs(b) : b.real();
    if (ka != kb) return ka > kb;
    return a.imag() > b.imag();
  });
  r.finite.resize(static_cast<Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) r.finite(static_cast<Index>(i)) = v[i];
  return r;
}

bool is_stable(const Poles& p, bool discrete, double margin) {
  for (Index i = 0; i < p.finite.size(); ++i) {
    const Complex z = p.finite(i);
    if (discrete) {
      const double m = margin > 0 ? margin : tol::stability_margin(1.0);
      if (!(std::abs(z) < 1.0 - m)) return false;
    } else {
      const double m = margin > 0 ? margin : tol::stability_margin(std::abs(z));
      if (!(z.real() < -m)) return false;
    }
  }
  return true;
}

bool is_stable(const StateSpace& sys, double margin) {
  return is_stable(poles(sys), sys.is_discrete(), margin);
}

}  // namespace fdi

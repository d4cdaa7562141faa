#include "fdi/analysis/standardize.h"

#include <Eigen/QR>
#include <Eigen/SVD>

#include "fdi/core/tolerance.h"

namespace fdi {

namespace {
double cond_estimate(const Eigen::ColPivHouseholderQR<Matrix>& qr) {
  const Vector d = qr.matrixR().diagonal().cwiseAbs();
  if (d.size() == 0) return 1.0;
  return d.minCoeff() > 0 ? d.maxCoeff() / d.minCoeff() : std::numeric_limits<double>::infinity();
}
}  // namespace

Standardized standardize(const StateSpace& sys, double tol) {
  Standardized r;
  if (!sys.is_descriptor()) {
    r.system = sys;
    r.status = Status::solved;
    return r;
  }
  const Index n = sys.order();
  const double t = tol > 0 ? tol : tol::rank(n, n, tol::scale_of(sys.E()));
  // The full-rank case (the common one) needs the rank only, not U and V. A divide-and-conquer
  // SVD without vectors (~1 % of the Jacobi SVD with both at n = 200, bench/nullspace) decides
  // it when its smallest singular value clears t by twice a backward-error bound of either SVD,
  // 10 n eps ||E|| (Weyl: each method's values lie within its backward error of the exact
  // ones): then the Jacobi values decide the same, and the result is the same bit for bit.
  // Otherwise the Jacobi SVD with U and V as before.
  const Vector sv = n > 0 ? Vector(Eigen::BDCSVD<Matrix>(sys.E()).singularValues()) : Vector();
  Index rk = n;
  Eigen::JacobiSVD<Matrix> svd;
  if (!(n > 0 && sv(n - 1) > t + 2.0 * 10.0 * static_cast<double>(n) * tol::eps * sv(0))) {
    svd.compute(sys.E(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    rk = 0;
    while (rk < n && svd.singularValues()(rk) > t) ++rk;
  }
  if (rk == n) {
    Eigen::ColPivHouseholderQR<Matrix> qr(sys.E());
    r.condition = cond_estimate(qr);
    r.system = sys.with_matrices(qr.solve(sys.A()), Matrix::Identity(n, n), qr.solve(sys.B()),
                                 sys.C(), sys.D());
    r.status = Status::solved;
    if (r.condition > 1.0 / (n * tol::eps)) {
      r.status = Status::solved_inaccurate;
      r.message = "E is ill-conditioned";
    }
    return r;
  }
  const Matrix& U = svd.matrixU();
  const Matrix& V = svd.matrixV();
  const Matrix A = U.transpose() * sys.A() * V, B = U.transpose() * sys.B(), C = sys.C() * V;
  const Index k = n - rk;
  const Matrix A22 = A.bottomRightCorner(k, k);
  Eigen::ColPivHouseholderQR<Matrix> qr(A22);
  // Absolute rank decision, scaled to the pencil: a relative one (the QR's default) takes an A22
  // of rounding noise (no non-dynamic mode: an improper system) for an invertible block.
  const double ta = tol > 0 ? tol : tol::rank(n, n, tol::scale_of(sys.A(), sys.E()));
  const Vector sa = Eigen::JacobiSVD<Matrix>(A22).singularValues();
  if (sa(k - 1) <= ta) {
    r.status = Status::failed;
    r.message = "the descriptor system is not proper (impulsive modes or index > 1)";
    return r;
  }
  r.condition = cond_estimate(qr);
  const Matrix X = qr.solve(A.bottomLeftCorner(k, rk)), Y = qr.solve(B.bottomRows(k));
  const Vector sinv = svd.singularValues().head(rk).cwiseInverse();
  Matrix As = sinv.asDiagonal() * (A.topLeftCorner(rk, rk) - A.topRightCorner(rk, k) * X);
  Matrix Bs = sinv.asDiagonal() * (B.topRows(rk) - A.topRightCorner(rk, k) * Y);
  Matrix Cs = C.leftCols(rk) - C.rightCols(k) * X;
  Matrix Ds = sys.D() - C.rightCols(k) * Y;
  r.system = sys.with_matrices(std::move(As), Matrix::Identity(rk, rk), std::move(Bs),
                               std::move(Cs), std::move(Ds), numbered_signals("z", rk, "x"));
  r.status = Status::solved;
  return r;
}

}  // namespace fdi

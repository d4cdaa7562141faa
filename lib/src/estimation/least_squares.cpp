#include "fdi/estimation/least_squares.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fdi/estimation/defaults.h"

namespace fdi::estimation {

Vector inverse_gram_diagonal(const Matrix& R) {
  const Index p = R.rows();
  if (R.cols() != p) throw std::invalid_argument("inverse_gram_diagonal: R must be square");
  // R^-1 is upper triangular; row i of R^-1 solves R' z = e_i ... computed column by column:
  // column j of R^-1 by back substitution, accumulating the squared row norms.
  Vector d = Vector::Zero(p);
  Vector col(p);
  for (Index j = 0; j < p; ++j) {
    col.setZero();
    for (Index i = j; i >= 0; --i) {
      double s = (i == j) ? 1.0 : 0.0;
      for (Index k = i + 1; k <= j; ++k) s -= R(i, k) * col(k);
      col(i) = s / R(i, i);
    }
    for (Index i = 0; i <= j; ++i) d(i) += col(i) * col(i);
  }
  return d;
}

LeastSquaresResult least_squares(const Matrix& X, const Vector& y, const LeastSquaresOptions& opt) {
  const Index N = X.rows(), p = X.cols();
  if (y.size() != N) throw std::invalid_argument("least_squares: y must have one entry per row of X");
  if (!X.allFinite() || !y.allFinite()) throw std::invalid_argument("least_squares: X and y must be finite");
  if (!opt.names.empty() && static_cast<Index>(opt.names.size()) != p)
    throw std::invalid_argument("least_squares: options.names must have one name per column of X");
  LeastSquaresResult r;
  r.theta = Vector::Zero(p);
  r.variance = Vector::Constant(p, std::numeric_limits<double>::infinity());
  if (p == 0) {
    r.status = Status::solved;
    r.rss = y.squaredNorm();
    r.sigma2 = N > 0 ? r.rss / static_cast<double>(N) : std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  double scale = 0.0;
  for (Index j = 0; j < p; ++j) scale = std::max(scale, X.col(j).norm());
  const double tol = opt.rank_tolerance > 0 ? opt.rank_tolerance : defaults::ls_rank(N, p, scale);

  Eigen::ColPivHouseholderQR<Matrix> qr(X);
  const Matrix& QR = qr.matrixQR();
  const Index kmax = std::min(N, p);
  Index rank = 0;
  while (rank < kmax && std::abs(QR(rank, rank)) > tol) ++rank;
  r.rank = rank;
  r.condition = rank > 0 ? std::abs(QR(0, 0)) / std::abs(QR(rank - 1, rank - 1)) : 0.0;

  // Q'y, then the leading rank x rank triangle.
  Vector qty = y;
  qty.applyOnTheLeft(qr.householderQ().transpose());
  const Matrix R = QR.topLeftCorner(rank, rank).triangularView<Eigen::Upper>();
  Vector z = R.triangularView<Eigen::Upper>().solve(qty.head(rank));
  Vector theta_perm = Vector::Zero(p);
  theta_perm.head(rank) = z;
  r.theta = qr.colsPermutation() * theta_perm;
  r.rss = (X * r.theta - y).squaredNorm();
  r.sigma2 = N > p ? r.rss / static_cast<double>(N - p) : std::numeric_limits<double>::quiet_NaN();
  const Vector dg = inverse_gram_diagonal(R);
  const auto& perm = qr.colsPermutation().indices();
  for (Index k = 0; k < rank; ++k) r.variance(perm(k)) = r.sigma2 * dg(k);

  if (rank < p) {
    r.status = Status::no_solution;
    r.message = "not identifiable from these data (rank " + std::to_string(rank) + " of " +
                std::to_string(p) + "):";
    for (Index k = rank; k < p; ++k) {
      const Index i = perm(k);
      r.message += " " + (opt.names.empty() ? "theta[" + std::to_string(i) + "]" : opt.names[static_cast<std::size_t>(i)]);
    }
  } else if (N <= p) {
    r.status = Status::solved_inaccurate;
    r.message = "as many parameters as samples: no residual left to estimate the variance";
  } else {
    r.status = Status::solved;
  }
  return r;
}

}  // namespace fdi::estimation

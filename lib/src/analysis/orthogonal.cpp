#include "orthogonal.h"

namespace fdi::detail {

Compression::Compression(const Matrix& basis, bool to_top)
    : rank_(basis.cols()), size_(basis.rows()), to_top_(to_top) {
  if (rank_ > 0) qr_.compute(basis);
}

Matrix Compression::dense() const {
  Matrix H = Matrix::Identity(size_, size_);
  apply_left(H);
  return H;
}

RankBases rank_bases(const Matrix& M, double tol) {
  RankBases r;
  if (M.size() == 0) {
    r.left = Matrix(M.rows(), 0);
    r.right = Matrix(M.cols(), 0);
    return r;
  }
  Eigen::BDCSVD<Matrix> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Vector& s = svd.singularValues();
  Index k = 0;
  while (k < s.size() && s(k) > tol) ++k;
  r.rank = k;
  r.left = svd.matrixU().leftCols(k);
  r.right = svd.matrixV().leftCols(k);
  r.smallest_kept = k > 0 ? s(k - 1) : 0.0;
  r.largest_discarded = k < s.size() ? s(k) : 0.0;
  return r;
}

Compression compress_rows(const Matrix& M, double tol, bool to_top) {
  return Compression(rank_bases(M, tol).left, to_top);
}

Compression compress_columns(const Matrix& M, double tol, bool to_end) {
  // M V = [0, X] with the last r columns spanning the row space: H = V' maps the row space
  // (as coordinates) to the last r positions, i.e. a row compression of M' to the bottom.
  return Compression(rank_bases(M, tol).right, !to_end);
}

}  // namespace fdi::detail

// Internal building blocks of the orthogonal reductions (staircase forms, Kronecker-like
// forms): rank-revealing compressions returned as short Householder sequences, so that the
// transformation of an n x n block by an r-dimensional compression costs O(n^2 r).
#pragma once

#include <Eigen/Householder>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "fdi/core/types.h"

namespace fdi::detail {

// An orthogonal H = P Q' where Q comes from a Householder QR of a k-column basis and P is either
// the identity or the row reversal. H maps the span of the basis to the first k coordinates
// (to_top) or to the last k coordinates (!to_top).
class Compression {
 public:
  Compression() = default;
  // basis: rows x k with orthonormal (or just independent) columns.
  Compression(const Matrix& basis, bool to_top);
  Index rank() const { return rank_; }
  Index size() const { return size_; }
  // X <- H X   (X has size() rows)
  template <typename D>
  void apply_left(Eigen::MatrixBase<D>& X) const;
  // X <- X H'  (X has size() columns)
  template <typename D>
  void apply_right_transpose(Eigen::MatrixBase<D>& X) const;
  // X <- X H   (X has size() columns)
  template <typename D>
  void apply_right(Eigen::MatrixBase<D>& X) const;
  Matrix dense() const;  // H as a matrix (for tests and diagnostics)

 private:
  Eigen::HouseholderQR<Matrix> qr_;
  Index rank_ = 0, size_ = 0;
  bool to_top_ = true;
};

// The numerical rank of M (singular values above tol) and orthonormal bases of its column
// space (left, rows x r) and row space (right, cols x r), by an SVD.
struct RankBases {
  Index rank = 0;
  Matrix left, right;
  double largest_discarded = 0.0;  // largest singular value treated as zero
  double smallest_kept = 0.0;      // smallest singular value treated as nonzero
};
RankBases rank_bases(const Matrix& M, double tol);

// Row compression: H with H M = [R; 0] (to_top) or [0; R] (!to_top), R with full row rank.
Compression compress_rows(const Matrix& M, double tol, bool to_top = true);
// Column compression: V (returned as H = V') with M V = [0, X] (to_end) or [X, 0] (!to_end).
// Apply as X <- X H' with apply_right_transpose.
Compression compress_columns(const Matrix& M, double tol, bool to_end = true);

// ---- template definitions ---------------------------------------------------------------
template <typename D>
void Compression::apply_left(Eigen::MatrixBase<D>& X) const {
  if (size_ == 0 || X.cols() == 0) return;
  if (rank_ > 0) X.applyOnTheLeft(qr_.householderQ().setLength(rank_).adjoint());
  if (!to_top_) X.colwise().reverseInPlace();
}

template <typename D>
void Compression::apply_right_transpose(Eigen::MatrixBase<D>& X) const {
  // X H' = X Q P'
  if (size_ == 0 || X.rows() == 0) return;
  if (rank_ > 0) X.applyOnTheRight(qr_.householderQ().setLength(rank_));
  if (!to_top_) X.rowwise().reverseInPlace();
}

template <typename D>
void Compression::apply_right(Eigen::MatrixBase<D>& X) const {
  // X H = X P Q'
  if (size_ == 0 || X.rows() == 0) return;
  if (!to_top_) X.rowwise().reverseInPlace();
  if (rank_ > 0) X.applyOnTheRight(qr_.householderQ().setLength(rank_).adjoint());
}

}  // namespace fdi::detail

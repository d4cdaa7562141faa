#include "fdi/analysis/staircase.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "fdi/core/tolerance.h"
#include "orthogonal.h"

namespace fdi {

using detail::Compression;  // orthogonal.h, this layer's internals
using detail::rank_bases;
using detail::RankBases;

Index observability_staircase_inplace(Matrix& A, Matrix& E, Matrix& C, bool standard,
                                      double tol, std::vector<Matrix*> rows_follow,
                                      std::vector<Matrix*> cols_follow,
                                      std::vector<Index>& blocks, double& margin) {
  const Index n = A.rows();
  blocks.clear();
  margin = std::numeric_limits<double>::infinity();
  Index nrem = n;              // unobserved columns (and rows) are 0 .. nrem-1
  Index rows_begin = -1;       // the last observed state rows; -1: the output rows C
  Index rows_count = C.rows();
  // The matrices each step transforms: the pencil's own, then the followers.
  std::vector<Matrix*> col_transformed{&A, &E, &C};
  col_transformed.insert(col_transformed.end(), cols_follow.begin(), cols_follow.end());
  std::vector<Matrix*> row_transformed{&A, &E};
  row_transformed.insert(row_transformed.end(), rows_follow.begin(), rows_follow.end());
  while (nrem > 0 && rows_count > 0) {
    const Matrix M = rows_begin < 0 ? Matrix(C.leftCols(nrem))
                                    : Matrix(A.block(rows_begin, 0, rows_count, nrem));
    const RankBases rb = rank_bases(M, tol);
    if (rb.rank > 0 && rb.largest_discarded > 0)
      margin = std::min(margin, rb.smallest_kept / rb.largest_discarded);
    const Index rho = rb.rank;
    if (rho == 0) break;
    // Column compression of the unobserved columns: M V = [0, X] (X in the last rho columns).
    const Compression V(rb.right, /*to_top=*/false);  // V = H', H maps row space to the end
    for (Matrix* f : col_transformed) {
      auto b = f->leftCols(nrem);
      V.apply_right_transpose(b);
    }
    // Restore E(new observed rows, new unobserved columns) = 0 by a transformation of the
    // unobserved rows: H = V' for a standard system, otherwise from a QR of E's columns.
    Compression H;
    if (standard) {
      H = V;
    } else {
      H = Compression(E.topLeftCorner(nrem, nrem - rho), /*to_top=*/true);
    }
    for (Matrix* f : row_transformed) {
      auto b = f->topRows(nrem);
      H.apply_left(b);
    }
    E.block(nrem - rho, 0, rho, nrem - rho).setZero();
    // The compressed block is exactly zero over the new unobserved columns.
    if (rows_begin < 0)
      C.leftCols(nrem - rho).setZero();
    else
      A.block(rows_begin, 0, rows_count, nrem - rho).setZero();
    blocks.push_back(rho);
    rows_begin = nrem - rho;
    rows_count = rho;
    nrem -= rho;
  }
  if (!std::isfinite(margin)) margin = 0.0;
  return nrem;
}

namespace {

double default_tol(const StateSpace& s, const StaircaseOptions& opt, bool obs) {
  const double scale = tol::scale_of(s.A(), s.E(), obs ? s.C() : s.B());
  return opt.tol > 0 ? opt.tol
                     : tol::rank(s.order() + (obs ? s.num_outputs() : s.num_inputs()), s.order(),
                                 scale);
}

void check_e(const StateSpace& s, const char* who) {
  if (!s.is_descriptor()) return;
  Eigen::ColPivHouseholderQR<Matrix> qr(s.E());
  if (qr.rank() < s.order())
    throw std::invalid_argument(std::string(who) + ": E is singular; the staircase forms need an "
                                                   "invertible E");
}

Signals permuted_states(const StateSpace& s) {
  // After orthogonal transformations states are combinations: name them by position.
  return numbered_signals("z", s.order(), "x");
}

}  // namespace

Staircase observability_staircase(const StateSpace& sys, const StaircaseOptions& opt) {
  check_e(sys, "observability_staircase");
  Staircase r;
  r.tol = default_tol(sys, opt, true);
  Matrix A = sys.A(), E = sys.E(), B = sys.B(), C = sys.C();
  const Index n = sys.order();
  r.Q = Matrix::Identity(n, n);
  r.Z = Matrix::Identity(n, n);
  const Index nuo = observability_staircase_inplace(
      A, E, C, !sys.is_descriptor(), r.tol, {&B, &r.Q}, {&r.Z}, r.blocks, r.margin);
  r.reduced_order = n - nuo;
  if (!sys.is_descriptor()) E = Matrix::Identity(n, n);
  r.system = sys.with_matrices(A, E, B, C, sys.D(), permuted_states(sys));
  return r;
}

Staircase controllability_staircase(const StateSpace& sys, const StaircaseOptions& opt) {
  check_e(sys, "controllability_staircase");
  Staircase r;
  r.tol = default_tol(sys, opt, false);
  const Index n = sys.order();
  // Dual: observability staircase of (A', E', B'); C' follows the (transposed) state rows.
  // Transformed: A' -> H A' V, so A -> V' A H' (Q = V', Z = H').
  Matrix At = sys.A().transpose(), Et = sys.E().transpose(), Bt = sys.B().transpose();
  Matrix Ct = sys.C().transpose();
  Matrix Ht = Matrix::Identity(n, n), Vc = Matrix::Identity(n, n);
  const Index nuc = observability_staircase_inplace(
      At, Et, Bt, !sys.is_descriptor(), r.tol, {&Ct, &Ht}, {&Vc}, r.blocks, r.margin);
  r.reduced_order = n - nuc;
  r.Q = Vc.transpose();
  r.Z = Ht.transpose();
  Matrix E = sys.is_descriptor() ? Matrix(Et.transpose()) : Matrix(Matrix::Identity(n, n));
  r.system = sys.with_matrices(At.transpose(), E, Bt.transpose(), Ct.transpose(), sys.D(),
                               permuted_states(sys));
  return r;
}

std::vector<Index> staircase_indices(const std::vector<Index>& blocks) {
  // Index k (1-based) counted blocks[k-1] times among the indices >= k.
  std::vector<Index> idx;
  if (blocks.empty()) return idx;
  for (Index j = 0; j < blocks.front(); ++j) {
    Index d = 0;
    for (Index b : blocks)
      if (b > j) ++d;
    idx.push_back(d);
  }
  std::sort(idx.begin(), idx.end());
  return idx;
}

}  // namespace fdi

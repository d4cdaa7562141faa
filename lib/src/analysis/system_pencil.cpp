#include "fdi/analysis/system_pencil.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "fdi/analysis/infinite_zeros.h"
#include "fdi/analysis/staircase.h"
#include "fdi/core/lapack.h"
#include "fdi/core/tolerance.h"
#include "orthogonal.h"

namespace fdi {
namespace {

// The working system of the reduction with the rows of Q that produce its rows.
struct Work {
  Matrix A, E, B, C, D;  // states x states, states x inputs, outputs x states, outputs x inputs
  Matrix Qs, Qo;         // rows of Q for the state rows and the output rows
};

void track_margin(double& margin, const detail::RankBases& rb) {
  if (rb.rank > 0 && rb.largest_discarded > 0)
    margin = std::min(margin, rb.smallest_kept / rb.largest_discarded);
}

// Splits a singular E (SVD) into an invertible part; algebraic rows join the outputs,
// algebraic columns join the inputs.
Work initial_work(const StateSpace& sys, double tol) {
  const Index n = sys.order(), p = sys.num_outputs(), m = sys.num_inputs();
  Work w;
  if (!sys.is_descriptor()) {
    w.A = sys.A();
    w.E = Matrix::Identity(n, n);
    w.B = sys.B();
    w.C = sys.C();
    w.D = sys.D();
    w.Qs = Matrix::Identity(n, n + p);
    w.Qo = Matrix::Zero(p, n + p);
    w.Qo.rightCols(p).setIdentity();
    return w;
  }
  Eigen::JacobiSVD<Matrix> svd(sys.E(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Index r = 0;
  while (r < n && svd.singularValues()(r) > tol) ++r;
  const Matrix& U = svd.matrixU();
  const Matrix& V = svd.matrixV();
  const Matrix A = U.transpose() * sys.A() * V, B = U.transpose() * sys.B(), C = sys.C() * V;
  const Index k = n - r;  // algebraic rows / columns
  w.A = A.topLeftCorner(r, r);
  w.E = svd.singularValues().head(r).asDiagonal();
  w.B.resize(r, m + k);
  w.B << B.topRows(r), A.topRightCorner(r, k);
  w.C.resize(k + p, r);
  w.C << A.bottomLeftCorner(k, r), C.leftCols(r);
  w.D.resize(k + p, m + k);
  w.D << B.bottomRows(k), A.bottomRightCorner(k, k), sys.D(), C.rightCols(k);
  w.Qs = Matrix::Zero(r, n + p);
  w.Qs.leftCols(n) = U.leftCols(r).transpose();
  w.Qo = Matrix::Zero(k + p, n + p);
  w.Qo.topLeftCorner(k, n) = U.rightCols(k).transpose();
  w.Qo.bottomRightCorner(p, p).setIdentity();
  return w;
}

// left_structure's reduction; `ranks`, when given, receives sigma, the rank of D, at each pass
// (infinite_zeros.h reads the infinite zero structure from it).
LeftStructure reduce_system_pencil(const StateSpace& sys, const PencilOptions& opt, std::vector<Index>* ranks) {
  const Index n0 = sys.order(), p0 = sys.num_outputs(), m0 = sys.num_inputs();
  LeftStructure res;
  const double scale = tol::scale_of(sys.A(), sys.E(), sys.B(), sys.C(), sys.D());
  res.tol = opt.tol > 0 ? opt.tol : tol::rank(n0 + p0, n0 + m0, scale);
  const double tol = res.tol;
  double margin = std::numeric_limits<double>::infinity();

  Work w = initial_work(sys, tol);
  for (;;) {
    const Index n = w.A.rows(), p = w.C.rows(), m = w.B.cols();
    if (m == 0) break;
    // (1) D W = [D1, 0], D1 of full column rank sigma.
    const detail::RankBases rd = detail::rank_bases(w.D, tol);
    track_margin(margin, rd);
    const Index sigma = rd.rank;
    if (ranks != nullptr) ranks->push_back(sigma);
    if (sigma > 0) {
      const detail::Compression W(rd.right, /*to_top=*/true);  // D W' ... see below
      // Column transformation of the inputs mapping the row space of D to the first sigma.
      W.apply_right_transpose(w.D);
      W.apply_right_transpose(w.B);
      w.D.rightCols(m - sigma).setZero();
      // (2a) U D1 = [0; D1~]: the range of D1 to the last sigma output rows.
      const detail::Compression U(detail::rank_bases(w.D.leftCols(sigma), 0.0).left.leftCols(sigma),
                                  /*to_top=*/false);
      U.apply_left(w.C);
      U.apply_left(w.D);
      U.apply_left(w.Qo);
      w.D.topLeftCorner(p - sigma, sigma).setZero();
      // (2b) An orthogonal H on [state rows; last sigma output rows] with H [B1; D1~] = [0; X].
      Matrix T(n + sigma, sigma);
      T << w.B.leftCols(sigma), w.D.bottomLeftCorner(sigma, sigma);
      const detail::Compression H(T, /*to_top=*/false);
      Matrix SA(n + sigma, n), SE(n + sigma, n), SB(n + sigma, m - sigma), SQ(n + sigma, n0 + p0);
      SA << w.A, w.C.bottomRows(sigma);
      SE << w.E, Matrix::Zero(sigma, n);
      SB << w.B.rightCols(m - sigma), w.D.bottomRightCorner(sigma, m - sigma);  // zero rows
      SQ << w.Qs, w.Qo.bottomRows(sigma);
      H.apply_left(SA);
      H.apply_left(SE);
      H.apply_left(SB);
      H.apply_left(SQ);
      // Drop the last sigma rows (with the first sigma input columns): an invertible block.
      w.A = SA.topRows(n);
      w.E = SE.topRows(n);
      w.B = SB.topRows(n);
      w.Qs = SQ.topRows(n);
      w.C = Matrix(w.C.topRows(p - sigma));
      w.D = Matrix::Zero(p - sigma, m - sigma);
      w.Qo = Matrix(w.Qo.topRows(p - sigma));
    }
    const Index mr = w.B.cols();
    if (mr == 0) break;
    // (3) D = 0 now. T' B = [Bbar; 0], rank rho; the first rho state rows go with the inputs.
    const detail::RankBases rb = detail::rank_bases(w.B, tol);
    track_margin(margin, rb);
    const Index rho = rb.rank;
    if (rho == 0) {  // the remaining inputs are zero columns (right indices 0)
      w.B.resize(n, 0);
      w.D.resize(w.C.rows(), 0);
      break;
    }
    const detail::Compression Tr(rb.left, /*to_top=*/true);
    Tr.apply_left(w.A);
    Tr.apply_left(w.E);
    Tr.apply_left(w.Qs);
    // Column transformation V of the states with E(rho:, 0:rho) = 0: the null space of
    // E(rho:, :) (rho-dimensional, E invertible) to the first rho columns.
    const Matrix Et = w.E.bottomRows(n - rho).transpose();  // n x (n - rho), full column rank
    const detail::Compression V(Et, /*to_top=*/false);      // H Et = [0; R]
    // E V with V = H': E(rho:, :) H' = (H Et)' = [0, R'] -> zero in the first rho columns.
    V.apply_right_transpose(w.E);
    V.apply_right_transpose(w.A);
    V.apply_right_transpose(w.C);
    const Index nn = n - rho;
    Work next;
    next.A = w.A.bottomRightCorner(nn, nn);
    next.E = w.E.bottomRightCorner(nn, nn);
    next.B = w.A.bottomLeftCorner(nn, rho);
    next.C = w.C.rightCols(nn);
    next.D = w.C.leftCols(rho);
    next.Qs = w.Qs.bottomRows(nn);
    next.Qo = w.Qo;
    w = std::move(next);
  }

  // Observability staircase of the remaining [A - lambda E; C]: unobservable part = zeros.
  const Index nf = w.A.rows();
  std::vector<Index> blocks;
  double sc_margin = 0.0;
  const Index nuo = observability_staircase_inplace(w.A, w.E, w.C, /*standard=*/false, tol,
                                                    {&w.Qs}, {}, blocks, sc_margin);
  if (sc_margin > 0) margin = std::min(margin, sc_margin);
  const Index nl = nf - nuo;
  res.Af = w.A.topLeftCorner(nuo, nuo);
  res.Ef = w.E.topLeftCorner(nuo, nuo);
  res.Al = w.A.bottomRightCorner(nl, nl);
  res.El = w.E.bottomRightCorner(nl, nl);
  res.Cl = w.C.rightCols(nl);
  res.Ql = w.Qs.bottomRows(nl);
  res.Qc = w.Qo;
  // Left indices: count(eta >= k) = blocks[k-1]; count(eta = 0) = rows(Cl) - blocks[0].
  const Index pl = w.C.rows();
  res.left_indices.assign(static_cast<std::size_t>(pl), 0);
  {
    std::vector<Index> pos = staircase_indices(blocks);  // the nonzero indices, ascending
    const Index zeros = pl - static_cast<Index>(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i) res.left_indices[static_cast<std::size_t>(zeros) + i] = pos[i];
  }
  res.normal_rank = p0 - pl;
  res.margin = std::isfinite(margin) ? margin : 0.0;
  return res;
}

}  // namespace

LeftStructure left_structure(const StateSpace& sys, const PencilOptions& opt) {
  return reduce_system_pencil(sys, opt, nullptr);
}

// infinite_zeros.h: sigma_0 = rank D, sigma_k (k >= 1) the infinite zeros of order k.
InfiniteZeroStructure infinite_zero_structure(const StateSpace& sys, const PencilOptions& opt) {
  if (sys.is_descriptor())
    throw std::invalid_argument("infinite_zero_structure: sys must be a standard system (E = I), not a descriptor");
  InfiniteZeroStructure res;
  const LeftStructure ls = reduce_system_pencil(sys, opt, &res.ranks);
  while (!res.ranks.empty() && res.ranks.back() == 0) res.ranks.pop_back();
  for (std::size_t k = 1; k < res.ranks.size(); ++k)
    res.orders.insert(res.orders.end(), static_cast<std::size_t>(res.ranks[k]), static_cast<Index>(k));
  res.max_order = res.ranks.empty() ? 0 : static_cast<Index>(res.ranks.size()) - 1;
  res.normal_rank = ls.normal_rank;
  res.tol = ls.tol;
  // left_structure reports 0 when no rank was decided (every singular value kept, or exactly zero);
  // here that is +inf, so that a small margin always means a close decision.
  res.margin = ls.margin > 0 ? ls.margin : std::numeric_limits<double>::infinity();
  return res;
}

CVector invariant_zeros(const StateSpace& sys, const PencilOptions& opt) {
  const LeftStructure ls = left_structure(sys, opt);
  CVector alpha;
  Vector beta;
  lapack::generalized_eigenvalues(ls.Af, ls.Ef, alpha, beta);
  std::vector<Complex> z;
  for (Index i = 0; i < alpha.size(); ++i)
    if (beta(i) != 0.0) z.push_back(alpha(i) / beta(i));
  std::sort(z.begin(), z.end(), [](const Complex& a, const Complex& b) {
    return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag());
  });
  CVector out(static_cast<Index>(z.size()));
  for (std::size_t i = 0; i < z.size(); ++i) out(static_cast<Index>(i)) = z[i];
  return out;
}

Index normal_rank(const StateSpace& sys, const PencilOptions& opt) {
  return left_structure(sys, opt).normal_rank;
}

}  // namespace fdi

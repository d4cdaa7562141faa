// The deflation method of simple_basis.h.
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "bases.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/pole_assignment.h"
#include "fdi/analysis/riccati.h"
#include "fdi/analysis/staircase.h"
#include "fdi/core/tolerance.h"

namespace fdi::detail {
namespace {

// One row of the basis: (A, B, c, d) with `degree` its left minimal index.
struct Row {
  Matrix A, B, c, d;  // c: 1 x n, d: 1 x m
  Index degree = 0;
};

// A system of rows whose C has full row rank and whose (A, C) is observable.
struct Level {
  Matrix A, B, C, D;
};

struct Deflation {
  double tol = 0.0;          // absolute rank tolerance (scaled to the basis)
  double residual = 0.0;     // largest relative invariance / decoupling residual seen
  std::vector<Row> rows;
  LeastDegreeLevel least;
  std::vector<Index> least_rows_local;  // positions in `rows` of the least level's rows
  std::string error;
};

// Orthonormal basis of the range of X (rank by tol), by a column-pivoted QR.
Matrix orth(const Matrix& X, double tol) {
  if (X.cols() == 0) return Matrix(X.rows(), 0);
  Eigen::ColPivHouseholderQR<Matrix> qr(X);
  qr.setThreshold(tol / std::max(X.norm(), tol));
  const Index r = qr.rank();
  return Matrix(qr.householderQ()).leftCols(r);
}

// Orthonormal basis of the left null space of X (r x w): the left singular vectors beyond its
// rank.
Matrix left_null(const Matrix& X, double tol) {
  const Index r = X.rows();
  if (X.cols() == 0) return Matrix::Identity(r, r);
  Eigen::JacobiSVD<Matrix> svd(X, Eigen::ComputeFullU);
  const Vector& s = svd.singularValues();
  Index rank = 0;
  while (rank < s.size() && s(rank) > tol) ++rank;
  return svd.matrixU().rightCols(r - rank);
}

// The Krylov subspace of A from v, `length` vectors (Arnoldi, two Gram-Schmidt passes).
// Returns false on a breakdown before `length` (the chain is shorter than the staircase says).
bool arnoldi(const Matrix& A, const Vector& v, Index length, double tol, Matrix& V) {
  const Index n = A.rows();
  V.resize(n, length);
  V.col(0) = v / v.norm();
  for (Index k = 0; k + 1 < length; ++k) {
    Vector w = A * V.col(k);
    for (int pass = 0; pass < 2; ++pass) w -= V.leftCols(k + 1) * (V.leftCols(k + 1).transpose() * w);
    const double h = w.norm();
    if (!(h > tol)) return false;
    V.col(k + 1) = w / h;
  }
  return true;
}

// The chains of `length` from the columns of Zs (start vectors), together: an orthonormal basis.
bool chain_space(const Matrix& A, const Matrix& Zs, Index length, double tol, Matrix& W) {
  Matrix all(A.rows(), Zs.cols() * length);
  for (Index j = 0; j < Zs.cols(); ++j) {
    Matrix V;
    if (!arnoldi(A, Zs.col(j), length, tol, V)) return false;
    all.middleCols(j * length, length) = V;
  }
  W = orth(all, tol);
  return W.cols() == all.cols();
}

// K with (I - W W') (A - K C) W = 0 (W orthonormal): K (C W) = (I - W W') A W in the
// least-squares sense; consistent in exact arithmetic when W is a sum of chains. The relative
// residual is recorded: it is the accuracy of dropping W.
Matrix invariance_injection(const Level& s, const Matrix& W, Deflation& d) {
  const Matrix CWt = (s.C * W).transpose();                      // w x r
  const Matrix Rt = (s.A * W - W * (W.transpose() * (s.A * W))).transpose();  // w x n
  Eigen::JacobiSVD<Matrix> svd(CWt, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(d.tol / std::max(CWt.norm(), d.tol));
  const Matrix Kt = svd.solve(Rt);                               // r x n
  d.residual = std::max(d.residual, (CWt * Kt - Rt).norm() / std::max(1.0, s.A.norm()));
  return Kt.transpose();
}

// The row t' N_K realized on the orthogonal complement of W, with K the injection that makes W
// invariant under A - K C (least squares; consistent in exact arithmetic).
Row quotient_row(const Level& s, const Matrix& W, const Vector& t, Index degree, Deflation& d) {
  const Index n = s.A.rows();
  const double cscale = std::max(1.0, s.C.norm());
  Matrix K = Matrix::Zero(n, s.C.rows()), Vp = Matrix::Identity(n, n);
  if (W.cols() > 0) {
    const Matrix CW = s.C * W;
    K = invariance_injection(s, W, d);
    d.residual = std::max(d.residual, (t.transpose() * CW).norm() / cscale);
    Eigen::HouseholderQR<Matrix> qr(W);
    Vp = Matrix(qr.householderQ()).rightCols(n - W.cols());
  }
  Row r;
  r.A = Vp.transpose() * (s.A - K * s.C) * Vp;
  r.B = Vp.transpose() * (s.B - K * s.D);
  r.c = t.transpose() * s.C * Vp;
  r.d = t.transpose() * s.D;
  r.degree = degree;
  return r;
}

// Start of staircase block k (1-based, block 1 seen by C) when the deepest block comes first.
Index block_start(const std::vector<Index>& blocks, std::size_t k) {
  Index off = 0;
  for (std::size_t j = k; j < blocks.size(); ++j) off += blocks[j];
  return off;
}

// The chains of the least level that t' C does not see: the start vectors z of the deepest
// block with (t' C A^(L-1)) z = 0, the product taken through the staircase's coupling blocks.
Matrix unseen_starts(const Level& s, const std::vector<Index>& blocks, const Vector& t, double tol) {
  const Index L = static_cast<Index>(blocks.size());
  Matrix g = t.transpose() * s.C.middleCols(block_start(blocks, 1), blocks[0]);
  for (std::size_t k = 1; k < blocks.size(); ++k) {
    g = g * s.A.block(block_start(blocks, k), block_start(blocks, k + 1), blocks[k - 1], blocks[k]);
    const double ng = g.norm();
    if (ng > 0) g /= ng;
  }
  (void)L;
  // Null space of the 1 x mu row g.
  const Index mu = blocks.back();
  Eigen::JacobiSVD<Matrix> svd(g, Eigen::ComputeFullV);
  Index rank = (svd.singularValues().size() > 0 && svd.singularValues()(0) > tol) ? 1 : 0;
  Matrix Z = Matrix::Zero(s.A.rows(), mu - rank);
  Z.topRows(mu) = svd.matrixV().rightCols(mu - rank);
  return Z;
}

bool to_staircase(Level& s, double tol, std::vector<Index>& blocks, std::string& error) {
  Matrix E = Matrix::Identity(s.A.rows(), s.A.rows());
  double margin = 0;
  const Index nuo = observability_staircase_inplace(s.A, E, s.C, true, tol, {&s.B}, {}, blocks, margin);
  if (nuo != 0 || blocks.empty() || blocks.front() != s.C.rows()) {
    error = "the basis realization is not observable with full-row-rank C at this level";
    return false;
  }
  return true;
}

// Splits off the level of the longest chains and recurses on the quotient.
bool deflate(Level s, Deflation& d) {
  std::vector<Index> blocks;
  if (!to_staircase(s, d.tol, blocks, d.error)) return false;
  const Index n = s.A.rows(), r = s.C.rows();
  const Index L = static_cast<Index>(blocks.size()), mu = blocks.back();
  std::vector<Matrix> chains(static_cast<std::size_t>(mu));
  for (Index i = 0; i < mu; ++i)
    if (!arnoldi(s.A, Vector::Unit(n, i), L, d.tol, chains[static_cast<std::size_t>(i)])) {
      d.error = "a chain broke down before its length (Arnoldi)";
      return false;
    }
  auto others = [&](Index j) {
    Matrix all(n, (mu - 1) * L);
    Index c = 0;
    for (Index i = 0; i < mu; ++i)
      if (i != j) all.middleCols(L * c++, L) = chains[static_cast<std::size_t>(i)];
    return orth(all, d.tol);
  };
  if (mu == r) {  // the least level: every chain has length L
    d.least.A = s.A;
    d.least.B = s.B;
    d.least.C = s.C;
    d.least.D = s.D;
    d.least.blocks = blocks;
    d.least.degree = L;
    for (Index j = 0; j < r; ++j) {
      const Matrix W = others(j);
      const Matrix N = left_null(s.C * W, d.tol * std::max(1.0, s.C.norm()));
      if (N.cols() != 1) {
        d.error = "the other chains of the least level are seen by more than one output direction";
        return false;
      }
      d.least_rows_local.push_back(static_cast<Index>(d.rows.size()));
      d.rows.push_back(quotient_row(s, W, N.col(0), L, d));
    }
    return true;
  }
  Matrix all(n, mu * L);
  for (Index i = 0; i < mu; ++i) all.middleCols(L * i, L) = chains[static_cast<std::size_t>(i)];
  const Matrix V = orth(all, d.tol);
  if (V.cols() != mu * L) {
    d.error = "the longest chains are not independent";
    return false;
  }
  const double cscale = std::max(1.0, s.C.norm());
  const Matrix Trest = left_null(s.C * V, d.tol * cscale);
  if (Trest.cols() != r - mu) {
    d.error = "the longest chains are seen by more output directions than there are chains";
    return false;
  }
  // The shorter rows: Trest' N_K0 on the quotient by all longest chains.
  {
    Level q;
    const Index nq = n - mu * L;
    const Matrix K = invariance_injection(s, V, d);
    Eigen::HouseholderQR<Matrix> qr(V);
    const Matrix Vp = Matrix(qr.householderQ()).rightCols(nq);
    q.A = Vp.transpose() * (s.A - K * s.C) * Vp;
    q.B = Vp.transpose() * (s.B - K * s.D);
    q.C = Trest.transpose() * s.C * Vp;
    q.D = Trest.transpose() * s.D;
    if (!deflate(std::move(q), d)) return false;
  }
  // The longest rows: not seen by the other longest chains (the shorter chains stay in).
  for (Index j = 0; j < mu; ++j) {
    const Matrix W = others(j);
    Matrix N = left_null(s.C * W, d.tol * cscale);
    N -= Trest * (Trest.transpose() * N);
    Eigen::JacobiSVD<Matrix> svd(N, Eigen::ComputeThinU);
    d.rows.push_back(quotient_row(s, W, svd.matrixU().col(0), L, d));
  }
  return true;
}

// Modes with Re < -kStableMargin (discrete: |z| < 1 - kStableMargin) count as stable: the
// initial stabilization of the basis keeps them, and the minimum-energy injection moves the
// others beyond that.
constexpr double kStableMargin = 1e-3;

// The minimum-energy stabilizing output injection of (A, C) (the filter Riccati equation
// with no process noise, Q = 0, R = 1, of A shifted by the margin): the stable modes stay, the
// others are mirrored into the stable region, and the gain is the smallest that does so (Kalman
// 1964, the inverse optimal control problem; the stabilizing solution by the Schur method of
// riccati.h, orthogonal up to one n x n solve). No eigenvector of A enters: a long Krylov-
// observable chain (Hessenberg subdiagonals of order 1) whose eigenvectors its output sees below
// sqrt(eps) is stabilized with a gain of the size of its couplings, where the Schur method of
// pole assignment cuts those modes (an O(sqrt(eps)) error in every row that contains them) or
// moves them with a gain of 1/sqrt(eps). None when the equation has no usable stabilizing
// solution (a mode on the shifted axis).
std::optional<Matrix> min_energy_injection(const Matrix& A, const Matrix& C, bool discrete) {
  const Index n = A.rows();
  const Matrix Q0 = Matrix::Zero(n, n), R1 = Matrix::Identity(C.rows(), C.rows());
  const RiccatiResult rr = discrete ? solve_dare(A.transpose() / (1.0 - kStableMargin), C.transpose(), Q0, R1)
                                    : solve_care(A.transpose() + kStableMargin * Matrix::Identity(n, n), C.transpose(), Q0, R1);
  if (rr.status != Status::solved || !rr.K.allFinite()) return std::nullopt;
  // Discrete: the gain of A / rho is that of A times rho.
  return Matrix((discrete ? 1.0 - kStableMargin : 1.0) * rr.K.transpose());
}

// An injection K (n x p) is large when moving the poles costs more than kMaxGain times the
// size of A (the rounding of A - K C and B - K D then exceeds eps kMaxGain relative; the limit
// of pole_assignment.h for moving a hidden mode).
bool large_injection(const Matrix& K, const Matrix& A, const Matrix& C) {
  constexpr double kMaxGain = 1e4;
  return K.norm() * C.norm() > kMaxGain * std::max(1.0, A.norm());
}

// Row poles by output injection (Schur method) and the row in the orthogonal coordinates of the
// closed loop. A row realized with exactly its degree (minimal in exact arithmetic) for which the
// Schur method would cut unstable modes that barely see its output, or would need a large gain,
// is stabilized by the minimum-energy injection instead (its poles then not assigned; `riccati`
// counts such rows).
bool place(Row& row, const PoleSpec& spec, bool discrete, double& worst, Index& kept, Index& cut,
           Index& riccati, std::string& error) {
  const Index n = row.A.rows();
  if (n == 0) return true;
  PoleAssignmentOptions po;
  po.tol = 0.0;  // relative to the row's output (tol is an absolute rank tolerance of the basis)
  po.keep_hidden_stable = true;
  po.cut_hidden_unstable = true;
  po.discrete = discrete;
  const PoleAssignment pa = assign_poles_by_injection(row.A, row.c, chain_poles(spec, n, discrete), po);
  if (usable(pa.status) && n == row.degree && (pa.cut > 0 || large_injection(pa.K, row.A, row.c)))
    if (const std::optional<Matrix> K = min_energy_injection(row.A, row.c, discrete)) {
      row.A -= *K * row.c;
      row.B -= *K * row.d;
      ++riccati;
      return true;
    }
  if (!usable(pa.status)) {
    error = "pole assignment: " + pa.message;
    return false;
  }
  worst = std::max(worst, pa.max_error);
  kept += pa.kept;
  cut += pa.cut;
  const Index o = n - pa.cut;
  row.B = (pa.Z.leftCols(o).transpose() * (row.B - pa.K * row.d)).eval();
  row.c = (row.c * pa.Z.leftCols(o)).eval();
  row.A = pa.T.topLeftCorner(o, o).transpose();
  return true;
}

// A row above the least level carries the shorter chains, which it may not all see; a long
// least-level row may have modes below the rank tolerance (a single-output chain of length ~100
// is numerically of lower order). So: the minimal realization (orthogonal staircases), the cut
// below the degree counted, then the poles.
bool finish_row(Row& row, const PoleSpec& spec, bool discrete, double tol, double& worst, Index& kept, Index& cut,
                Index& riccati, std::string& error) {
  StaircaseOptions so;
  so.tol = tol;
  const StateSpace mr = minimal_realization(StateSpace(row.A, row.B, row.c, row.d), so).system;
  row.A = mr.A();
  row.B = mr.B();
  row.c = mr.C();
  row.d = mr.D();
  if (row.A.rows() < row.degree) cut += row.degree - row.A.rows();
  return place(row, spec, discrete, worst, kept, cut, riccati, error);
}

}  // namespace

SimpleBasis simple_basis_deflation(const StateSpace& b, const PoleSpec& spec, double tol_in) {
  SimpleBasis r;
  r.method = SimpleBasisMethod::deflation;
  const Index n = b.order(), p = b.num_outputs(), m = b.num_inputs();
  const double scale = std::max(tol::scale_of(b.A(), b.C()), 1.0);
  Deflation d;
  d.tol = tol_in > 0 ? tol_in : tol::rank(n + p, n, scale);
  // Output compression: the rows beyond the rank of C have degree 0.
  Index r0 = 0;
  Matrix U = Matrix::Identity(p, p);
  if (n > 0 && p > 0) {
    Eigen::JacobiSVD<Matrix> svd(b.C(), Eigen::ComputeFullU);
    U = svd.matrixU();
    while (r0 < svd.singularValues().size() && svd.singularValues()(r0) > d.tol) ++r0;
  }
  if (r0 > 0) {
    Level top{b.A(), b.B(), U.leftCols(r0).transpose() * b.C(), U.leftCols(r0).transpose() * b.D()};
    // Stable first, with all outputs: a row later keeps, unassigned, the modes it does not see
    // (numerically unobservable ones of long chains), which must then be stable. An injection
    // keeps the basis minimal and its indices.
    {
      const double fallback = spec.sdeg != 0.0 ? spec.sdeg : (b.is_discrete() ? 0.5 : -1.0);
      PoleAssignmentOptions po;
      po.tol = 0.0;
      po.discrete = b.is_discrete();
      const double keep = b.is_discrete() ? 1.0 - kStableMargin : -kStableMargin;
      const PoleAssignment stab = stabilize_by_injection(top.A, top.C, keep, fallback, po);
      // A large Schur-method injection: the minimum-energy one (row by row below). Not tried when
      // the Schur method failed: it fails on an unstable mode whose output direction is below the
      // rank tolerance, i.e. (A, C) is not detectable at that tolerance, where the Q = 0 Riccati
      // equation has no stabilizing solution either (X = Y^-1 on the unstable block, Y the
      // Gramian of the unstable part, numerically singular). Measured on every plant so failing
      // (known-indices and random n = 50..200, bench/nullspace/README.md): the CARE failed each
      // time, at 8-30 SVDs; the rows then cut their hidden unstable modes, as they do now.
      std::optional<Matrix> K;
      if (usable(stab.status))
        K = large_injection(stab.K, top.A, top.C) ? min_energy_injection(top.A, top.C, b.is_discrete()) : stab.K;
      if (K) {  // else the rows cut their hidden unstable modes (below)
        top.A -= *K * top.C;
        top.B -= *K * top.D;
      }
    }
    if (!deflate(std::move(top), d)) {
      r.status = Status::failed;
      r.message = d.error;
      return r;
    }
  } else if (n > 0) {
    r.status = Status::failed;
    r.message = "the basis realization is not observable (C = 0)";
    return r;
  }
  double worst = 0.0;
  Index kept = 0, cut = 0, riccati = 0;
  for (Row& row : d.rows)
    if (!finish_row(row, spec, b.is_discrete(), d.tol, worst, kept, cut, riccati, r.message)) {
      r.status = Status::failed;
      return r;
    }
  // Assemble: chains first (in the order found), then the degree-0 rows.
  Index total = 0;
  for (const Row& row : d.rows) total += row.A.rows();
  Matrix A = Matrix::Zero(total, total), B(total, m), C = Matrix::Zero(p, total), D(p, m);
  Index off = 0, k = 0;
  for (const Row& row : d.rows) {
    const Index o = row.A.rows();
    A.block(off, off, o, o) = row.A;
    B.middleRows(off, o) = row.B;
    C.block(k, off, 1, o) = row.c;
    D.row(k) = row.d;
    r.degrees.push_back(row.degree);
    r.orders.push_back(o);
    r.offsets.push_back(off);
    off += o;
    ++k;
  }
  for (Index j = r0; j < p; ++j, ++k) {
    D.row(k) = U.col(j).transpose() * b.D();
    r.degrees.push_back(0);
    r.orders.push_back(0);
    r.offsets.push_back(off);
  }
  r.basis = named_basis(A, B, C, D, b);
  r.least = d.least;
  r.least.rows = d.least_rows_local;
  r.residual = d.residual;
  Index excess = 0;
  for (std::size_t i = 0; i < r.orders.size(); ++i) excess += std::max<Index>(r.orders[i] - r.degrees[i], 0);
  r.status = Status::solved;  // then marked down by each shortfall below
  if (cut > 0) {
    r.status = Status::solved_inaccurate;
    r.message = std::to_string(cut) + " states below the degrees cut as numerically unobservable (rank tolerance; "
                "unstable ones by the pole assignment)";
  }
  if (excess > 0) {
    r.status = Status::solved_inaccurate;
    r.message += std::string(r.message.empty() ? "" : "; ") + "rows above the least degree keep the shorter chains (" +
                 std::to_string(excess) + " states beyond the degrees)";
  }
  if (d.residual > 1e-8) {
    r.status = Status::solved_inaccurate;
    r.message += std::string(r.message.empty() ? "" : "; ") + "invariance residual " + std::to_string(d.residual);
  }
  if (kept > 0) {
    r.status = Status::solved_inaccurate;
    r.message += std::string(r.message.empty() ? "" : "; ") + std::to_string(kept) +
                 " stable modes that do not see their row kept at their place (poles not assigned)";
  }
  r.injected_rows = riccati;
  if (riccati > 0) {
    r.status = Status::solved_inaccurate;
    r.message += std::string(r.message.empty() ? "" : "; ") + std::to_string(riccati) +
                 " rows stabilized by the minimum-energy injection (poles not assigned)";
  }
  if (worst > 1e-6) {
    r.status = Status::solved_inaccurate;
    r.message += std::string(r.message.empty() ? "" : "; ") + "assigned poles met to " + std::to_string(worst);
  }
  return r;
}

}  // namespace fdi::detail

namespace fdi {

LeastCombination least_degree_combination(const SimpleBasis& sb, const Vector& h, const PoleSpec& spec, double tol) {
  const LeastDegreeLevel& lv = sb.least;
  if (sb.method != SimpleBasisMethod::deflation || lv.degree == 0)
    throw std::invalid_argument("least_degree_combination: not a deflation basis with a least level");
  if (h.size() != lv.C.rows()) throw std::invalid_argument("least_degree_combination: h has the wrong size");
  LeastCombination out;
  detail::Deflation d;
  const double scale = std::max(tol::scale_of(lv.A, lv.C), 1.0);
  d.tol = tol > 0 ? tol : tol::rank(lv.A.rows() + lv.C.rows(), lv.A.rows(), scale);
  const detail::Level s{lv.A, lv.B, lv.C, lv.D};
  const Vector t = h / h.norm();
  const Matrix Z = detail::unseen_starts(s, lv.blocks, t, d.tol);
  Matrix W(lv.A.rows(), 0);
  if (Z.cols() > 0 && !detail::chain_space(lv.A, Z, lv.degree, d.tol, W)) {
    out.status = Status::failed;
    out.message = "a chain of the combination broke down before its length";
    return out;
  }
  detail::Row row = detail::quotient_row(s, W, t, lv.degree, d);
  double worst = 0.0;
  Index kept = 0, cut = 0, riccati = 0;
  if (!detail::finish_row(row, spec, sb.basis.is_discrete(), d.tol, worst, kept, cut, riccati, out.message)) {
    out.status = Status::failed;
    return out;
  }
  out.row = StateSpace(row.A, row.B, row.c, row.d, sb.basis.ts());
  out.row.set_inputs(sb.basis.inputs());
  out.row.set_outputs(numbered_signals("r", 1, "r"));
  out.status = Status::solved;
  out.injected_rows = riccati;
  if (cut > 0 || kept > 0 || riccati > 0 || d.residual > 1e-8) {
    out.status = Status::solved_inaccurate;
    out.message = std::to_string(cut) + " states cut, " + std::to_string(kept) + " kept, invariance residual " +
                  std::to_string(d.residual) + (riccati > 0 ? ", stabilized by the minimum-energy injection (poles not assigned)" : "");
  }
  return out;
}

}  // namespace fdi

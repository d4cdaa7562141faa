#include "fdi/analysis/minimal_descriptor_realization.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <vector>

#include "fdi/core/tolerance.h"

namespace fdi {
namespace {

struct Work {
  Matrix A, E, B, C, D;
  Index n() const { return A.rows(); }
  // Keeps the trailing k states.
  void keep_trailing(Index k) {
    A = A.bottomRightCorner(k, k).eval();
    E = E.bottomRightCorner(k, k).eval();
    B = B.bottomRows(k).eval();
    C = C.rightCols(k).eval();
  }
};

// Steps 3 and 4: the leading block the outputs do not see, of the pencil A - lambda E (finite)
// or E - mu A (infinite), removed. Returns the number of states removed.
Index drop_unobservable(Work& w, bool infinite, double tol) {
  if (w.n() == 0) return 0;
  std::vector<Index> blocks;
  double margin = 0.0;
  const Index nuo = infinite ? observability_staircase_inplace(w.E, w.A, w.C, false, tol, {&w.B},
                                                               {}, blocks, margin)
                             : observability_staircase_inplace(w.A, w.E, w.C, false, tol, {&w.B},
                                                               {}, blocks, margin);
  w.keep_trailing(w.n() - nuo);
  return nuo;
}

// Steps 1 and 2, on the dual system (A', E', C', B'): its unobservable part is uncontrollable.
Index drop_uncontrollable(Work& w, bool infinite, double tol) {
  if (w.n() == 0) return 0;
  Work d{w.A.transpose(), w.E.transpose(), w.C.transpose(), w.B.transpose(), w.D.transpose()};
  const Index nuc = drop_unobservable(d, infinite, tol);
  w.A = d.A.transpose();
  w.E = d.E.transpose();
  w.B = d.C.transpose();
  w.C = d.B.transpose();
  return nuc;
}

// Step 5: the non-dynamic modes eliminated (see the header). Returns their number; leaves E
// diagonal when E was singular.
Index drop_nondynamic(Work& w, double tol) {
  const Index n = w.n();
  if (n == 0) return 0;
  const Eigen::JacobiSVD<Matrix> se(w.E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Index r = 0;
  while (r < n && se.singularValues()(r) > tol) ++r;
  if (r == n) return 0;
  const Matrix& U = se.matrixU();
  const Matrix& V = se.matrixV();
  w.A = (U.transpose() * w.A * V).eval();
  w.B = (U.transpose() * w.B).eval();
  w.C = (w.C * V).eval();
  w.E = Matrix::Zero(n, n);
  w.E.topLeftCorner(r, r) = se.singularValues().head(r).asDiagonal();
  const Index z = n - r;
  const Eigen::JacobiSVD<Matrix> sa(w.A.bottomRightCorner(z, z),
                                    Eigen::ComputeFullU | Eigen::ComputeFullV);
  Index r2 = 0;
  while (r2 < z && sa.singularValues()(r2) > tol) ++r2;
  if (r2 == 0) return 0;
  w.A.bottomRows(z) = (sa.matrixU().transpose() * w.A.bottomRows(z)).eval();
  w.A.rightCols(z) = (w.A.rightCols(z) * sa.matrixV()).eval();
  w.B.bottomRows(z) = (sa.matrixU().transpose() * w.B.bottomRows(z)).eval();
  w.C.rightCols(z) = (w.C.rightCols(z) * sa.matrixV()).eval();
  // States: 1 = [0, r) dynamic, 2 = [r, r + r2) non-dynamic (eliminated), 3 = the rest.
  const Index k = n - r2;
  std::vector<Index> keep;
  for (Index i = 0; i < n; ++i)
    if (i < r || i >= r + r2) keep.push_back(i);
  Matrix Ak(k, k), Ek(k, k), A2k(r2, k), Ak2(k, r2), Bk(k, w.B.cols()), Ck(w.C.rows(), k);
  for (Index a = 0; a < k; ++a) {
    const Index ia = keep[static_cast<std::size_t>(a)];
    for (Index b = 0; b < k; ++b) {
      Ak(a, b) = w.A(ia, keep[static_cast<std::size_t>(b)]);
      Ek(a, b) = w.E(ia, keep[static_cast<std::size_t>(b)]);
    }
    A2k.col(a) = w.A.block(r, ia, r2, 1);
    Ak2.row(a) = w.A.block(ia, r, 1, r2);
    Bk.row(a) = w.B.row(ia);
    Ck.col(a) = w.C.col(ia);
  }
  const Eigen::PartialPivLU<Matrix> lu(w.A.block(r, r, r2, r2));  // diag(S2) up to rounding
  // S2^-1 A2k and S2^-1 B2; an empty right-hand side (no state kept, no input) is not handed to
  // Eigen's triangular solve, which binds a reference to its null data (UBSan, issue 18's run).
  const Matrix X = k > 0 ? Matrix(lu.solve(A2k)) : Matrix(r2, 0);
  const Matrix Y = w.B.cols() > 0 ? Matrix(lu.solve(w.B.middleRows(r, r2))) : Matrix(r2, 0);
  const Matrix C2 = w.C.middleCols(r, r2);
  w.D = (w.D - C2 * Y).eval();
  w.A = Ak - Ak2 * X;
  w.B = Bk - Ak2 * Y;
  w.C = Ck - C2 * X;
  w.E = Ek;
  return r2;
}

Index rank_of(const Matrix& E, double tol) {
  if (E.size() == 0) return 0;
  const Vector s = Eigen::JacobiSVD<Matrix>(E).singularValues();
  Index r = 0;
  while (r < s.size() && s(r) > tol) ++r;
  return r;
}


double default_tol(const StateSpace& sys, const StaircaseOptions& opt) {
  const Index n = sys.order();
  return opt.tol > 0 ? opt.tol
                     : tol::rank(n + std::max(sys.num_inputs(), sys.num_outputs()), n,
                                 tol::scale_of(sys.A(), sys.E(), sys.B(), sys.C()));
}

}  // namespace

ControllablePart controllable_part(const StateSpace& sys, const StaircaseOptions& opt) {
  ControllablePart r;
  if (!sys.is_descriptor()) {
    const Staircase c = controllability_staircase(sys, opt);
    r.uncontrollable_finite = sys.order() - c.reduced_order;
    r.system = trailing_part(c.system, c.reduced_order);
    r.system.set_states(numbered_signals("z", c.reduced_order, "x"));
    r.tol = c.tol;
    return r;
  }
  r.tol = default_tol(sys, opt);
  Work w{sys.A(), sys.E(), sys.B(), sys.C(), sys.D()};
  r.uncontrollable_finite = drop_uncontrollable(w, false, r.tol);
  r.uncontrollable_infinite = drop_uncontrollable(w, true, r.tol);
  const Index k = w.n();
  r.system = sys.with_matrices(std::move(w.A), std::move(w.E), std::move(w.B), std::move(w.C),
                               std::move(w.D), numbered_signals("z", k, "x"));
  return r;
}

MinimalDescriptorRealization minimal_descriptor_realization(const StateSpace& sys,
                                                            const StaircaseOptions& opt) {
  MinimalDescriptorRealization r;
  if (!sys.is_descriptor()) {
    const MinimalRealization m = minimal_realization(sys, opt);
    r.system = m.system;
    r.uncontrollable_finite = m.uncontrollable;
    r.unobservable_finite = m.unobservable;
    r.tol = m.tol;
    r.rank_e = r.system.order();
    return r;
  }
  r.tol = default_tol(sys, opt);
  Work w{sys.A(), sys.E(), sys.B(), sys.C(), sys.D()};
  r.uncontrollable_finite = drop_uncontrollable(w, false, r.tol);
  r.uncontrollable_infinite = drop_uncontrollable(w, true, r.tol);
  r.unobservable_finite = drop_unobservable(w, false, r.tol);
  r.unobservable_infinite = drop_unobservable(w, true, r.tol);
  r.nondynamic = drop_nondynamic(w, r.tol);
  r.rank_e = rank_of(w.E, r.tol);
  r.proper = r.rank_e == w.n();
  const Index k = w.n();
  r.system = sys.with_matrices(std::move(w.A), std::move(w.E), std::move(w.B), std::move(w.C),
                               std::move(w.D), numbered_signals("z", k, "x"));
  return r;
}

bool is_proper(const StateSpace& sys, const StaircaseOptions& opt) {
  if (!sys.is_descriptor()) return true;
  const double t = opt.tol > 0 ? opt.tol
                               : tol::rank(sys.order(), sys.order(),
                                           tol::scale_of(sys.A(), sys.E(), sys.B(), sys.C()));
  if (rank_of(sys.E(), t) == sys.order()) return true;
  return minimal_descriptor_realization(sys, opt).proper;
}

}  // namespace fdi

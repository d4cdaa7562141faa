#include "fdi/synthesis/approximate_model_matching.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/h2_norm.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/infinite_zeros.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/analysis/riccati.h"
#include "fdi/analysis/standardize.h"
#include "fdi/analysis/system_pencil.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/interconnect.h"
#include "fdi/synthesis/nullspace_products.h"
#include "fdi/synthesis/structure_matrix.h"

#include "decoupled_products.h"
#include "matching_generator.h"
#include "output_injection.h"

namespace fdi {
namespace {

// Defaults of the options (header, steps 2 and 4).
constexpr double kAmmRelTol = 1e-4;
constexpr double kAmmRegularization = 1e-4;
// The decoupling certificate (relative, residual_generator.h) above which the design is
// solved_inaccurate, as for exact model matching.
constexpr double kAmmDecouplingBound = 1e-8;
// A level g counts as reached when the certified error is <= g (1 + kAmmLevelSlack): the H-inf
// norm's own relative accuracy is 2e-12 (hinf_norm.h).
constexpr double kAmmLevelSlack = 1e-10;

// The stacked output-estimation problem: z = F v (q rows), y = G~ v (p rows), states [xF; xG].
struct AmmProblem {
  Matrix AF, BF, CF, DF;  // F = [M Mr, 0 (, 0)]
  Matrix AG, BG, CG, DG;  // G~ = [Gf~ Gw~ (, eps I)]
  double ts = 0.0;
  Index q() const { return CF.rows(); }
  Index p() const { return CG.rows(); }
  Index nF() const { return AF.rows(); }
  Index nG() const { return AG.rows(); }
  Index m() const { return BG.cols(); }
  Matrix A() const {
    Matrix a = Matrix::Zero(nF() + nG(), nF() + nG());
    a.topLeftCorner(nF(), nF()) = AF;
    a.bottomRightCorner(nG(), nG()) = AG;
    return a;
  }
  Matrix B() const {
    Matrix b(nF() + nG(), m());
    b << BF, BG;
    return b;
  }
  Matrix Cy() const {
    Matrix c = Matrix::Zero(p(), nF() + nG());
    c.rightCols(nG()) = CG;
    return c;
  }
  Matrix Cz() const {
    Matrix c = Matrix::Zero(q(), nF() + nG());
    c.leftCols(nF()) = CF;
    return c;
  }
};

// An estimator Q1 (inputs y, outputs z^).
struct AmmEstimator {
  Matrix A, B, C, D;
  bool ok = false;
  std::string why;
};

RiccatiResult amm_filter_riccati(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, const Matrix& R,
                                 bool disc) {
  const Matrix Q = B * B.transpose(), S = B * D.transpose();
  return disc ? solve_dare(A.transpose(), C.transpose(), Q, R, S) : solve_care(A.transpose(), C.transpose(), Q, R, S);
}

// Step 3: the H2-optimal (Kalman) estimator of z from y.
AmmEstimator amm_h2_estimator(const AmmProblem& pr, bool disc) {
  AmmEstimator e;
  const Matrix A = pr.A(), B = pr.B(), Cy = pr.Cy(), Cz = pr.Cz();
  const Matrix& Dy = pr.DG;
  const Matrix& Dz = pr.DF;
  const Matrix Ry = Dy * Dy.transpose();
  Matrix L, De;
  if (A.rows() == 0) {
    L = Matrix::Zero(0, pr.p());
    const Eigen::ColPivHouseholderQR<Matrix> qr(Ry);
    if (qr.rank() < pr.p()) {
      e.why = "Dy Dy' is singular";
      return e;
    }
    De = qr.solve(Dy * Dz.transpose()).transpose();
  } else {
    const RiccatiResult rr = amm_filter_riccati(A, B, Cy, Dy, Ry, disc);
    if (!usable(rr.status)) {
      e.why = "filter Riccati equation: " + rr.message;
      return e;
    }
    L = rr.K.transpose();
    Matrix R0 = Ry, Nz = Dz * Dy.transpose();
    if (disc) {
      R0 += Cy * rr.X * Cy.transpose();
      Nz += Cz * rr.X * Cy.transpose();
    }
    const Eigen::ColPivHouseholderQR<Matrix> qr(0.5 * (R0 + R0.transpose()));
    De = qr.solve(Nz.transpose()).transpose();
  }
  e.A = A - L * Cy;
  e.B = L;
  e.C = Cz - De * Cy;
  e.D = De;
  e.ok = e.A.allFinite() && e.C.allFinite() && e.D.allFinite();
  if (!e.ok) e.why = "the estimator is not finite";
  return e;
}

// Step 4: the central estimator of level g from the J-spectral factor of Phi Phi~ - diag(g^2 I, 0).
AmmEstimator amm_central_estimator(const AmmProblem& pr, double g, bool disc) {
  AmmEstimator e;
  const Index q = pr.q(), p = pr.p(), n = pr.nF() + pr.nG();
  const Matrix A = pr.A(), B = pr.B();
  Matrix C(q + p, n), D(q + p, pr.m());
  C << pr.Cz(), pr.Cy();
  D << pr.DF, pr.DG;
  Matrix R = D * D.transpose();
  R.topLeftCorner(q, q) -= g * g * Matrix::Identity(q, q);
  Matrix H = Matrix::Zero(n, q + p), R0 = R;
  if (n > 0) {
    const RiccatiResult rr = amm_filter_riccati(A, B, C, D, R, disc);
    if (!usable(rr.status)) {
      e.why = rr.message;
      return e;
    }
    H = rr.K.transpose();
    if (disc) R0 += C * rr.X * C.transpose();
  }
  // R0 = D_W J D_W' with J = diag(-I_q, I_p): the inertia must be (q, p).
  const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (R0 + R0.transpose()));
  const Vector& lam = es.eigenvalues();  // ascending
  const double scale = std::max(lam.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  for (Index k = 0; k < q + p; ++k)
    if (!(std::abs(lam(k)) > tol::rank(q + p, q + p, scale)) || ((k < q) != (lam(k) < 0.0))) {
      e.why = "the J-spectral factor has the wrong inertia";
      return e;
    }
  const Matrix K = lam.cwiseAbs().cwiseSqrt().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();  // D_W^-1
  const Matrix K1 = K.topRows(q);
  const Matrix K11 = K1.leftCols(q), K12 = K1.rightCols(p);
  const Eigen::ColPivHouseholderQR<Matrix> qr(K11);
  if (qr.rank() < q) {
    e.why = "V11 is not invertible at infinity";
    return e;
  }
  const Matrix Cc = -K1 * C;  // the output matrix of W^-1's first rows
  const Matrix H1 = H.leftCols(q), H2 = H.rightCols(p);
  const Matrix KiC = qr.solve(Cc), KiK12 = qr.solve(K12);
  e.A = A - H * C - H1 * KiC;
  e.B = H2 - H1 * KiK12;
  e.C = -KiC;
  e.D = -KiK12;
  e.ok = e.A.allFinite() && e.B.allFinite() && e.C.allFinite() && e.D.allFinite();
  if (!e.ok) e.why = "the central estimator is not finite";
  return e;
}

// E = Q1 G~ - F on v: states [xG; xq; xF].
StateSpace amm_error_system(const AmmProblem& pr, const AmmEstimator& e) {
  const Index nG = pr.nG(), nq = e.A.rows(), nF = pr.nF();
  Matrix A = Matrix::Zero(nG + nq + nF, nG + nq + nF), B(nG + nq + nF, pr.m());
  A.topLeftCorner(nG, nG) = pr.AG;
  A.block(nG, 0, nq, nG) = e.B * pr.CG;
  A.block(nG, nG, nq, nq) = e.A;
  A.bottomRightCorner(nF, nF) = pr.AF;
  B << pr.BG, e.B * pr.DG, pr.BF;
  Matrix C(pr.q(), nG + nq + nF);
  C << e.D * pr.CG, e.C, -pr.CF;
  return StateSpace(A, B, C, e.D * pr.DG - pr.DF, pr.ts);
}

// The certified H-inf error of an estimator; +inf when it is unstable or the norm is not certified.
double amm_certified_error(const AmmProblem& pr, const AmmEstimator& e, double* peak = nullptr) {
  if (!e.ok) return std::numeric_limits<double>::infinity();
  if (e.A.rows() > 0 && !is_stable(StateSpace(e.A, e.B, e.C, e.D, pr.ts))) return std::numeric_limits<double>::infinity();
  const HinfResult h = hinf_norm(amm_error_system(pr, e));
  if (h.status != Status::solved || !h.stable) return std::numeric_limits<double>::infinity();
  if (peak) *peak = h.peak_frequency;
  return h.value;
}

// Step 5: max over the sampled frequencies of ||F (I - G~^+ G~)|| (unregularized F, G~).
double amm_pointwise_bound(const StateSpace& F, const StateSpace& G, const std::vector<double>& freqs) {
  const FrequencyResponse fF(F), fG(G);
  double lb = 0.0;
  for (double w : freqs) {
    const CMatrix Gv = fG.at_frequency(w), Fv = fF.at_frequency(w);
    if (!Gv.allFinite() || !Fv.allFinite()) continue;
    const Eigen::JacobiSVD<CMatrix> svd(Gv, Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    Index r = 0;
    const double t = tol::rank(Gv.rows(), Gv.cols(), sv.size() ? sv(0) : 0.0);
    while (r < sv.size() && sv(r) > t) ++r;
    const CMatrix V2 = svd.matrixV().rightCols(Gv.cols() - r);  // the kernel of G~(jw)
    if (V2.cols() == 0) continue;
    lb = std::max(lb, Eigen::JacobiSVD<CMatrix>(Fv * V2).singularValues()(0));
  }
  return lb;
}

std::vector<double> amm_grid(const StateSpace& s, double extra) {
  std::vector<double> w{0.0};
  if (s.is_discrete()) {
    const double pi = std::acos(-1.0);
    for (int k = 1; k <= 400; ++k) w.push_back(pi / s.ts() * k / 400.0);
  } else {
    double scale = 1.0;
    if (s.order() > 0) scale = std::max(1e-3, s.A().cwiseAbs().colwise().sum().maxCoeff());
    for (int k = 0; k <= 400; ++k) w.push_back(scale * std::pow(10.0, -4.0 + 8.0 * k / 400.0));
  }
  if (std::isfinite(extra) && extra > 0.0)
    for (int k = -20; k <= 20; ++k) w.push_back(extra * std::pow(10.0, 0.05 * k / 20.0));
  return w;
}

// The H2 norm of a cost system whose continuous-time feedthrough is zero up to rounding (the
// products of the internal form leave entries of order eps ||D||; h2_norm.h takes any nonzero D
// as an infinite norm): entries below tol::rank(q, m, scale) are set to zero first.
double amm_h2(const StateSpace& E, double scale) {
  if (E.is_discrete() || E.D().size() == 0) return h2_norm(E).value;
  Matrix D = E.D();
  const double t = tol::rank(D.rows(), D.cols(), scale);
  for (Index i = 0; i < D.rows(); ++i)
    for (Index j = 0; j < D.cols(); ++j)
      if (std::abs(D(i, j)) <= t) D(i, j) = 0.0;
  return h2_norm(StateSpace(E.A(), E.B(), E.C(), D, E.ts())).value;
}

// [A1 0; 0 A2]-style parallel of [Rf - MMr, Rw] (inputs [f; w]) for the H2 cost.
StateSpace amm_cost_system(const InternalForms& f, const StateSpace& MMr) {
  const StateSpace& Rf = f.Rf;
  const StateSpace& Rw = f.Rw;
  const Index n1 = Rf.order(), n2 = MMr.order(), n3 = Rw.order();
  const Index mf = Rf.num_inputs(), mw = Rw.num_inputs(), q = Rf.num_outputs();
  Matrix A = Matrix::Zero(n1 + n2 + n3, n1 + n2 + n3), B = Matrix::Zero(n1 + n2 + n3, mf + mw);
  A.topLeftCorner(n1, n1) = Rf.A();
  A.block(n1, n1, n2, n2) = MMr.A();
  A.bottomRightCorner(n3, n3) = Rw.A();
  B.topLeftCorner(n1, mf) = Rf.B();
  B.block(n1, 0, n2, mf) = MMr.B();
  if (mw > 0) B.bottomRightCorner(n3, mw) = Rw.B();
  Matrix C(q, n1 + n2 + n3), D(q, mf + mw);
  C << Rf.C(), -MMr.C(), (mw > 0 ? Rw.C() : Matrix::Zero(q, n3));
  D.leftCols(mf) = Rf.D() - MMr.D();
  if (mw > 0) D.rightCols(mw) = Rw.D();
  return StateSpace(A, B, C, D, Rf.ts());
}

// The updating factor M = diag(M_1, .., M_q), M_i = (a / (s + a))^(r_i) (a chain of r_i first-order
// lags, M_i(0) = 1 = ||M_i||_inf; the identity row when r_i = 0; continuous time).
StateSpace amm_updating_factor(const std::vector<int>& orders, double a, double ts) {
  const Index q = static_cast<Index>(orders.size());
  Index n = 0;
  for (int r : orders) n += r;
  Matrix Am = Matrix::Zero(n, n), Bm = Matrix::Zero(n, q), Cm = Matrix::Zero(q, n), Dm = Matrix::Zero(q, q);
  Index at = 0;
  for (Index i = 0; i < q; ++i) {
    const Index r = orders[static_cast<std::size_t>(i)];
    if (r == 0) {
      Dm(i, i) = 1.0;
      continue;
    }
    for (Index k = 0; k < r; ++k) {
      Am(at + k, at + k) = -a;
      if (k > 0) Am(at + k, at + k - 1) = a;
    }
    Bm(at, i) = a;
    Cm(i, at + r - 1) = 1.0;
    at += r;
  }
  return StateSpace(Am, Bm, Cm, Dm, ts);
}

// The pole order at infinity of the exact row X_i with X_i G~ = F_i = [Mr_i, 0 (noise)], when F_i
// lies in the rational row space of G~ (p x m, normal rank p); -1 when it does not. The p x p minors
// of [G~; F_i] are those of G~ and x_ik times those of G~ (F_i = sum_k x_ik G~_k), so the least
// valuation at infinity (deg den - deg num) of its minors, the sum of its infinite zero orders, is
// that of G~ minus d_i = max(0, -min_k v(x_ik)): d_i = sum orders(G~) - sum orders([G~; F_i]),
// both from the orthogonal reduction of the system pencil (infinite_zeros.h). The stacked
// realization (states [xG; xMr], Mr's states seen only by row i) is not minimal: hidden modes are
// finite zeros of the pencil and do not change its infinite structure in exact arithmetic, but the
// reduction of such a realization can lose an order: with fast modes on channel 1
// (SlowHighRelativeDegreeBesideFastModes..., n = 26) the tall [G~; F_1] reads d_1 = 2 and its
// transpose d_1 = 1 (the order by hand). A d_i that is too low leaves Q's row i improper in the
// limit (||Q|| grows as eps -> 0) and nothing downstream would say so. So d_i is returned only
// when both readings (the system and its transpose, whose reduction runs on other rows) agree and
// every rank decision of the four reductions (G~, [G~; F_i] and their transposes) is clear by
// kRowOrderMargin (InfiniteZeroStructure::margin); otherwise -1, and the row keeps r.
constexpr double kRowOrderMargin = 1e3;  // smallest kept / largest discarded singular value
int amm_row_order(const StateSpace& Gt, const InfiniteZeroStructure& iz, const StateSpace& Mr, Index i, double tol) {
  const Index n = Gt.order(), nm = Mr.order(), p = Gt.num_outputs(), m = Gt.num_inputs(), mf = Mr.num_inputs();
  Matrix A = Matrix::Zero(n + nm, n + nm), B = Matrix::Zero(n + nm, m), C = Matrix::Zero(p + 1, n + nm), D = Matrix::Zero(p + 1, m);
  A.topLeftCorner(n, n) = Gt.A();
  A.bottomRightCorner(nm, nm) = Mr.A();
  B.topRows(n) = Gt.B();
  B.bottomRows(nm).leftCols(mf) = Mr.B();
  C.topLeftCorner(p, n) = Gt.C();
  C.bottomRightCorner(1, nm) = Mr.C().row(i);
  D.topRows(p) = Gt.D();
  D.bottomRows(1).leftCols(mf) = Mr.D().row(i);
  auto order_sum = [](const InfiniteZeroStructure& s) {
    Index sum = 0;
    for (Index k : s.orders) sum += k;
    return sum;
  };
  const PencilOptions po{tol};
  const InfiniteZeroStructure ia = infinite_zero_structure(StateSpace(A, B, C, D, Gt.ts()), po);
  const InfiniteZeroStructure it =
      infinite_zero_structure(StateSpace(A.transpose(), C.transpose(), B.transpose(), D.transpose(), Gt.ts()), po);
  const InfiniteZeroStructure gt =
      infinite_zero_structure(StateSpace(Gt.A().transpose(), Gt.C().transpose(), Gt.B().transpose(), Gt.D().transpose(), Gt.ts()), po);
  if (ia.normal_rank != iz.normal_rank || it.normal_rank != iz.normal_rank || gt.normal_rank != iz.normal_rank) return -1;
  for (const InfiniteZeroStructure* s : {&iz, &ia, &it, &gt})
    if (!(s->margin >= kRowOrderMargin)) return -1;
  const Index direct = order_sum(iz) - order_sum(ia), transposed = order_sum(gt) - order_sum(it);
  if (direct != transposed) return -1;
  return static_cast<int>(direct);
}

}  // namespace

ApproximateModelMatchingResult approximate_model_matching(const FaultPlant& fp, const StateSpace& Mr0,
                                                          const ApproximateModelMatchingOptions& opt) {
  const StateSpace& P = fp.plant;
  const Index mf = fp.nf;
  if (!(opt.rel_tol >= 0.0) || !(opt.regularization >= 0.0) || opt.max_iterations < 1)
    throw std::invalid_argument("approximate_model_matching: rel_tol and regularization must be >= 0, max_iterations >= 1");
  const detail::MatchingReference ref = detail::matching_reference(P, Mr0, mf, "approximate_model_matching");
  const StateSpace& Mr = ref.Mr;
  const std::vector<int>& used = ref.used;
  std::string why;
  const bool disc = P.is_discrete();
  const Index q = Mr.num_outputs();
  const double rel_tol = opt.rel_tol > 0.0 ? opt.rel_tol : kAmmRelTol;
  const double reg = opt.regularization > 0.0 ? opt.regularization : kAmmRegularization;

  ApproximateModelMatchingResult res;
  auto stop = [&res](Status s, std::string m) {
    res.status = s;
    res.message = std::move(m);
    return res;
  };
  const std::vector<Index> dec = decoupled_columns(fp, {});
  const StateSpace G1 = plant_to_reads(fp, dec);
  const Index nr = G1.num_outputs();
  const std::vector<Index> wc = P.input_indices("w"), fc = P.input_indices("f");
  const Index mw = static_cast<Index>(wc.size());

  // Step 1: N and [N, Gw~, Gf~] on one state matrix, stabilized.
  const NullspaceProducts np = detail::decoupled_products(fp, dec, wc, fc, opt.tol);
  const Index p = np.rows;
  res.basis_rows = p;
  if (p == 0) return stop(Status::no_solution, "no residual decouples u and d (the left nullspace of [Gu Gd; I 0] is empty)");
  StateSpace S = np.stacked;
  if (!detail::matching_to_standard(S, opt.tol, why)) return stop(Status::failed, "the nullspace realization could not be standardized: " + why);
  Matrix A = S.A(), C = S.C();
  Matrix Bn = S.B().leftCols(nr), Bw = S.B().middleCols(nr, mw), Bf = S.B().rightCols(mf);
  Matrix Dn = S.D().leftCols(nr), Dw = S.D().middleCols(nr, mw), Df = S.D().rightCols(mf);
  const double target = opt.poles.sdeg != 0.0 ? opt.poles.sdeg : (disc ? 0.5 : -1.0);
  // Modes slower than the default stability degree are moved too, not only unstable ones: a slow
  // stable pole of the plant kept in N lies, after the regularization scales the Riccati pencil
  // (~1/eps^2), within its tolerance of the imaginary axis (designs/dc_motor: -0.0286).
  const double keep = disc ? 1.0 - tol::sdeg_discrete : -tol::sdeg_continuous;
  if (A.rows() > 0 && (opt.poles.sdeg != 0.0 || !opt.poles.poles.empty() || !is_stable(S, keep))) {
    const PoleAssignment k = detail::stabilize_realization(A, C, {{&Bn, &Dn}, {&Bw, &Dw}, {&Bf, &Df}}, opt.poles, disc,
                                                           opt.poles.sdeg != 0.0 ? opt.poles.sdeg
                                                                                 : (disc ? tol::sdeg_discrete : tol::sdeg_continuous),
                                                           target);
    if (!usable(k.status)) return stop(Status::failed, "stabilization of the nullspace basis: " + k.message);
  }
  const Index n = A.rows();
  Matrix BG(n, mf + mw), DG(p, mf + mw);
  BG << Bf, Bw;
  DG << Df, Dw;
  const StateSpace Gt(A, BG, C, DG, P.ts());

  // F = [M Mr, 0]; M = diag((a / (s + a))^(r_i)), a = -target (steps 3 and 4: the updating factor).
  auto reference = [&](const std::vector<int>& orders) {
    StateSpace M = amm_updating_factor(orders, -target, P.ts());
    M.set_inputs(numbered_signals("v", q));
    M.set_outputs(numbered_signals("r", q, "r"));
    return M;
  };
  auto any_order = [](const std::vector<int>& orders) { return std::any_of(orders.begin(), orders.end(), [](int r) { return r > 0; }); };
  auto problem = [&](const StateSpace& M, bool regularize) {
    const StateSpace MMr = M.order() == 0 ? Mr : series(Mr, M);
    const Index extra = regularize ? p : 0;
    AmmProblem pr;
    pr.ts = P.ts();
    pr.AF = MMr.A();
    pr.BF = Matrix::Zero(MMr.order(), mf + mw + extra);
    pr.BF.leftCols(mf) = MMr.B();
    pr.CF = MMr.C();
    pr.DF = Matrix::Zero(q, mf + mw + extra);
    pr.DF.leftCols(mf) = MMr.D();
    pr.AG = A;
    pr.BG = Matrix::Zero(n, mf + mw + extra);
    pr.BG.leftCols(mf + mw) = BG;
    pr.CG = C;
    pr.DG = Matrix::Zero(p, mf + mw + extra);
    pr.DG.leftCols(mf + mw) = DG;
    if (regularize) {
      const double gn = hinf_norm(Gt).value;
      pr.DG.rightCols(p) = reg * std::max(gn, std::numeric_limits<double>::min()) * Matrix::Identity(p, p);
    }
    return pr;
  };

  // Step 2: the standard case, or the regularized problem.
  const Eigen::JacobiSVD<Matrix> dsvd(DG);
  const double gt_scale = std::max(1.0, tol::scale_of(A, BG, C, DG));
  const bool full_row_rank_d = DG.cols() >= p && dsvd.singularValues().size() == p &&
                               dsvd.singularValues()(p - 1) > tol::rank(p, DG.cols(), gt_scale);
  // The updating factor at infinity (continuous time; step 4): a proper Q matches F at infinity
  // only within range(DG'). A row i whose target Mr_i(inf) leaves it (e.g. Mr = I with a strictly
  // proper G~) has, for every proper Q, an error >= the Parrott bound ||Mr_i(inf) (I - DG^+ DG)||
  // there (H-inf), no finite H2 cost, and an optimal row Q0_i = Y_i Go^-1 (Go the quasi-co-outer
  // factor of G~) with a pole of order r at infinity, r the largest order of the infinite zeros of
  // G~: M_i = (a / (s + a))^r makes it proper (the book's second updating factor M1). The other
  // rows keep M_i = 1.
  std::vector<int> orders(static_cast<std::size_t>(q), 0);
  if (!disc) {
    const Eigen::JacobiSVD<Matrix> s(DG, Eigen::ComputeFullV);
    Index r = 0;
    while (r < s.singularValues().size() && s.singularValues()(r) > tol::rank(p, DG.cols(), gt_scale)) ++r;
    const Matrix V2 = s.matrixV().rightCols(DG.cols() - r);
    const Matrix DFe = Mr.D() * V2.topRows(mf);
    const double t = tol::rank(q, mf, std::max(1.0, Mr.D().norm()));
    int order = -2;  // computed on first need
    InfiniteZeroStructure iz;
    bool exact_rows = false;  // G~ of full row rank p, its finite zeros left of tol::sdeg_continuous
    for (Index i = 0; i < q && DFe.size() > 0; ++i) {
      if (!(DFe.row(i).norm() > t)) continue;
      if (order == -2) {
        iz = infinite_zero_structure(Gt, PencilOptions{opt.tol});
        order = static_cast<int>(iz.max_order);
        res.infinite_zero_order = order;
        if (order >= 2 && iz.normal_rank == p) {
          const CVector z = invariant_zeros(Gt, PencilOptions{opt.tol});
          // Zeros at least as stable as the default stability degree (-0.05): X_i's poles clear of the axis.
          exact_rows = (z.real().array() < tol::sdeg_continuous).all();
        }
      }
      // r = 0 (no infinite zeros: D~ of full row rank, e.g. noise on every output) still leaves
      // the row's target outside range(DG') at infinity: the first-order lag (as before 36c1b9a)
      // gives the row a finite H2 cost and the H-inf error its Parrott bound at infinity.
      int ri = std::max(order, 1);
      // The row's own least order (header, step 4): when F_i = [Mr_i, 0] = X_i G~ for a rational
      // X_i (the normal rank of [G~; F_i] is that of G~, p) and G~ has no zero in the closed right
      // half-plane, X_i is stable with a pole at infinity of order d_i, M_i X_i (order d_i) is a
      // stable proper Q1 row of zero error, and no lower order admits a proper one. d_i is the
      // difference of the sums of the infinite zero orders of G~ and [G~; F_i] (amm_row_order).
      if (exact_rows) {
        const int di = amm_row_order(Gt, iz, Mr, i, opt.tol);
        if (di >= 1 && di <= order) ri = di;
      }
      orders[static_cast<std::size_t>(i)] = ri;
    }
  }
  res.M = reference(orders);
  res.identity_factor = !any_order(orders);
  res.factor_orders = orders;
  bool regularized = !(disc || full_row_rank_d);
  AmmProblem pr = problem(res.M, regularized);
  AmmEstimator est = amm_h2_estimator(pr, disc);
  if (!est.ok && !regularized) {
    regularized = true;
    pr = problem(res.M, true);
    est = amm_h2_estimator(pr, disc);
  }
  if (!est.ok) return stop(Status::failed, "the H2 estimator of the regularized problem failed: " + est.why);
  res.kind = regularized ? "regularized" : "standard";
  res.suboptimal = regularized;

  if (opt.norm == MatchingNorm::h2) {
    // A continuous error with a feedthrough has no finite H2 norm: a row of it that is not zero
    // gets (at least) the first-order factor of step 3 (the book's M0).
    if (!disc) {
      const Matrix Fe = est.D * pr.DG - pr.DF;
      const double t = tol::rank(q, pr.m(), std::max(1.0, pr.DF.norm()));
      if (Fe.norm() > t) {
        for (Index i = 0; i < q; ++i)
          if (Fe.row(i).norm() > t / std::sqrt(static_cast<double>(q)))
            orders[static_cast<std::size_t>(i)] = std::max(orders[static_cast<std::size_t>(i)], 1);
        res.M = reference(orders);
        res.identity_factor = !any_order(orders);
        res.factor_orders = orders;
        pr = problem(res.M, regularized);
        est = amm_h2_estimator(pr, disc);
        if (!est.ok) return stop(Status::failed, "the H2 estimator with the low-pass reference failed: " + est.why);
      }
    }
    const StateSpace E = amm_error_system(pr, est);
    res.gamma_opt = amm_h2(E, std::max(pr.DF.norm(), (est.D * pr.DG).norm()));
  } else {
    // Step 4: bisection between the certified lower bound and the H2 estimator's error.
    double peak = 0.0;
    double hi = amm_certified_error(pr, est, &peak);
    if (!std::isfinite(hi)) return stop(Status::failed, "the H2 estimator's H-inf error could not be certified");
    StateSpace Fsys(pr.AF, pr.BF.leftCols(mf + mw), pr.CF, pr.DF.leftCols(mf + mw), P.ts());
    res.gamma_lower_bound = amm_pointwise_bound(Fsys, Gt, amm_grid(Gt, peak));
    Matrix DFp = pr.DF;  // Parrott at infinity of the problem solved: ||DF (I - DG^+ DG)||
    {
      const Eigen::JacobiSVD<Matrix> s(pr.DG, Eigen::ComputeFullV);
      Index r = 0;
      while (r < s.singularValues().size() && s.singularValues()(r) > tol::rank(p, pr.m(), gt_scale)) ++r;
      const Matrix V2 = s.matrixV().rightCols(pr.m() - r);
      DFp = V2.cols() > 0 ? Matrix(pr.DF * V2) : Matrix::Zero(q, 1);
    }
    double lo = std::max(res.gamma_lower_bound, DFp.size() ? Eigen::JacobiSVD<Matrix>(DFp).singularValues()(0) : 0.0);
    // The certified lower bound above the H2 estimator's certified error can only be rounding of
    // either; the bracket then starts (and ends) at hi, and the result says so.
    std::string clamp_note;
    if (lo > hi) {
      clamp_note = "the certified lower bound " + std::to_string(lo) + " exceeded the H2 estimator's certified error " +
                   std::to_string(hi) + " (rounding of one of them): the bracket starts at the latter";
      lo = hi;
    }
    const double tiny = tol::eps * std::max(1.0, hinf_norm(Fsys).value);
    while (res.iterations < opt.max_iterations && hi - lo > rel_tol * hi && hi > tiny) {
      ++res.iterations;
      const double g = 0.5 * (lo + hi);
      const AmmEstimator e = amm_central_estimator(pr, g, disc);
      const double err = amm_certified_error(pr, e);
      if (err <= g * (1.0 + kAmmLevelSlack)) {
        hi = err;
        est = e;
      } else {
        lo = g;
      }
    }
    res.gamma_opt = hi;
    res.gamma_lower = lo;
    if (hi - lo > rel_tol * hi && hi > tiny) {
      res.status = Status::solved_inaccurate;
      res.inaccurate = true;
      res.message = "the gamma-iteration stopped after " + std::to_string(res.iterations) + " steps at [" + std::to_string(lo) +
                    ", " + std::to_string(hi) + "]";
    } else if (!clamp_note.empty()) {
      res.status = Status::solved_inaccurate;
      res.inaccurate = true;
      res.message = clamp_note;
    }
  }

  // Q = Q1 N on N's state matrix: states [xN; xq].
  {
    const Index nq = est.A.rows();
    Matrix Aq = Matrix::Zero(n + nq, n + nq), Bq(n + nq, nr), Cq(q, n + nq);
    Aq.topLeftCorner(n, n) = A;
    Aq.bottomLeftCorner(nq, n) = est.B * C;
    Aq.bottomRightCorner(nq, nq) = est.A;
    Bq << Bn, est.B * Dn;
    Cq << est.D * C, est.C;
    StaircaseOptions so;
    so.tol = opt.tol;
    StateSpace Q = minimal_realization(StateSpace(Aq, Bq, Cq, est.D * Dn, P.ts()), so).system;
    Q.set_inputs(G1.outputs());
    Q.set_outputs(numbered_signals("r", q, "r"));
    res.generator.Q = Q;
  }

  // The generator and its certificates.
  ResidualGenerator& rg = res.generator;
  const detail::MatchingForms mg = detail::matching_generator(fp, rg, used, G1, Mr, res.M, res.identity_factor, opt.tol);
  res.performance = mg.performance;
  const StateSpace& MMr = mg.MMr;
  const ModelMatchingError e = model_matching_error(res.performance.forms, MMr);
  res.mm_error_f = e.error_f;
  res.mm_error_mr = res.identity_factor ? e.error_f : model_matching_error(res.performance.forms, mg.Mr_sig).error_f;
  if (opt.norm == MatchingNorm::h2) {
    const StateSpace J = amm_cost_system(res.performance.forms, MMr);
    res.mm_error = amm_h2(J, std::max({MMr.D().norm(), res.performance.forms.Rf.D().norm(), res.performance.forms.Rw.D().norm()}));
  } else {
    res.mm_error = e.error;
  }

  if (res.status == Status::not_run) res.status = Status::solved;
  if (!res.performance.stable) {
    res.status = Status::failed;
    if (res.generator.Q.order() > 0 && !is_stable(res.generator.Q)) {
      res.message = "the generator is not stable";
    } else {
      // Q is stable and decouples u and d, but an internal form realized on the plant's states (e.g.
      // Rw when the optimum makes it ~ 0) keeps the plant's unstable or marginal modes: their
      // cancellation is not certified at the staircase tolerance, so the design is not accepted.
      char dec_text[32];
      std::snprintf(dec_text, sizeof dec_text, "%.2g", rg.decoupling_residual);
      const std::string& pm = res.performance.message;
      const std::size_t a = pm.find('('), b = pm.find(')');
      const std::string which = a != std::string::npos && b != std::string::npos && b > a ? pm.substr(a + 1, b - a - 1) : "R";
      res.message = "Q is stable (u and d decoupled to " + std::string(dec_text) + ", relative), but the plant's unstable modes do not "
                    "cancel numerically in its internal form " + which + ", so stability is not certified; another "
                    "stability degree of the nullspace basis (--sdeg, e.g. -3) may avoid this";
    }
  } else if (!std::isfinite(res.mm_error)) {
    res.status = Status::failed;
    res.message = "the matching cost of the design is not finite";
  } else if (!(rg.decoupling_residual <= kAmmDecouplingBound)) {
    res.status = Status::solved_inaccurate;
    res.inaccurate = true;
    res.message = "u and d decoupled only to " + std::to_string(rg.decoupling_residual) + " (relative)";
  } else if (res.suboptimal && res.status == Status::solved) {
    res.status = Status::solved_inaccurate;
    res.message = "non-standard case (G~ = [Gf~ Gw~] loses row rank on the boundary or at infinity): regularized, the "
                  "infimum is approached, not attained";
  }
  return res;
}

}  // namespace fdi

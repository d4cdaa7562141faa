#include "fdi/synthesis/reconstruction_observer.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/tolerance.h"
#include "fdi/solvers/lmi_problem.h"
#include "sdp_status.h"
#include "state_scaling.h"

namespace fdi {
namespace {

using namespace detail::lmi;  // LinearForm, Lmi, LmiProblem, SdpStatus, Strictness, Var

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("reconstruction_observer: " + what); }

double sigma_min(const Matrix& M) {
  if (M.size() == 0) return 0.0;
  return Eigen::JacobiSVD<Matrix>(M).singularValues().minCoeff();
}
double norm2(const Matrix& M) {
  if (M.size() == 0) return 0.0;
  return Eigen::JacobiSVD<Matrix>(M).singularValues()(0);
}

Matrix select_columns(const Matrix& M, const std::vector<Index>& idx) {
  Matrix R(M.rows(), static_cast<Index>(idx.size()));
  for (std::size_t k = 0; k < idx.size(); ++k) R.col(static_cast<Index>(k)) = M.col(idx[k]);
  return R;
}

using detail::to_status;

double eig_min(const Matrix& S) { return Eigen::SelfAdjointEigenSolver<Matrix>(S, Eigen::EigenvaluesOnly).eigenvalues().minCoeff(); }
double eig_max(const Matrix& S) { return Eigen::SelfAdjointEigenSolver<Matrix>(S, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff(); }

// Decay exponent alpha of v against mu over two points (v ~ mu^alpha): log(v0/v1) / log(mu0/mu1).
double exponent(double v0, double v1, double mu0, double mu1) {
  if (!(v0 > 0 && v1 > 0 && mu0 > mu1 && mu1 > 0)) return 0.0;
  return std::log(v0 / v1) / std::log(mu0 / mu1);
}

}  // namespace

Matrix output_transformation(const Matrix& F, OutputRowOrder order) {
  const Index p = F.rows(), q = F.cols();
  if (q == 0) throw std::invalid_argument("output_transformation: F has no columns");
  if (q >= p) throw std::invalid_argument("output_transformation: F is " + std::to_string(p) + " x " + std::to_string(q) +
                                          "; at least one fault-free output is needed (q < p)");
  if (order == OutputRowOrder::custom) throw std::invalid_argument("output_transformation: custom Tr is given, not computed");
  const double tol = tol::rank(p, q, F.size() ? F.cwiseAbs().colwise().sum().maxCoeff() : 0.0);
  if (!(sigma_min(F) > tol))
    throw std::invalid_argument("output_transformation: the fault columns of F are linearly dependent (rank < " +
                                std::to_string(q) + "): the faults cannot be reconstructed separately");
  Eigen::HouseholderQR<Matrix> qr(F);
  const Matrix Qt = Matrix(qr.householderQ()).transpose();  // Qt F = [R1; 0]
  if (order == OutputRowOrder::paper) return Qt.colwise().reverse();  // flipud(Q')
  Matrix Tr(p, p);
  Tr.topRows(p - q) = Qt.bottomRows(p - q);
  Tr.bottomRows(q) = Qt.topRows(q);
  return Tr;
}

ReconstructionResult reconstruction_observer(const StateSpace& plant, const ReconstructionOptions& o) {
  // ---- what the method covers
  if (plant.is_descriptor()) bad("a descriptor plant; standardize() it first");
  if (plant.is_discrete()) bad("a discrete-time plant; the design (Tan & Habib eq. 14) is for continuous time");
  const std::vector<Index> iu = plant.input_indices("u"), id = plant.input_indices("d"), iw = plant.input_indices("w"),
                           iff = plant.input_indices("f");
  if (!id.empty())
    bad("the plant has unknown disturbances d; this observer attenuates the uncertainty inputs w only (move them to w)");
  if (iff.empty()) bad("the plant has no fault input f");
  if (iw.empty()) bad("the plant has no uncertainty input w (Q = Bw): there is nothing to attenuate (gamma = 0)");
  const Index n = plant.order(), p = plant.num_outputs(), q = static_cast<Index>(iff.size()), k = static_cast<Index>(iw.size());
  if (n == 0) bad("the plant has no states");
  const Matrix& A = plant.A();
  const Matrix Bu = select_columns(plant.B(), iu), Q = select_columns(plant.B(), iw), Bf = select_columns(plant.B(), iff);
  const Matrix& C = plant.C();
  const Matrix Du = select_columns(plant.D(), iu), Dw = select_columns(plant.D(), iw), F = select_columns(plant.D(), iff);
  const double scale = std::max(tol::scale_of(A, plant.B(), C, plant.D()), 1e-300);
  for (Index j = 0; j < q; ++j)
    if (Bf.col(j).cwiseAbs().maxCoeff() > 1e-12 * scale)
      bad("fault '" + plant.inputs()[iff[j]].name +
          "' enters the state equation (Bf != 0): only sensor faults (columns of Df, Bf = 0) are reconstructed");
  for (Index j = 0; j < q; ++j)
    if (!(F.col(j).cwiseAbs().maxCoeff() > 0.0))
      bad("fault '" + plant.inputs()[iff[j]].name + "' does not enter any output (its column of Df is zero)");
  if (Dw.size() && Dw.cwiseAbs().maxCoeff() > 1e-12 * scale)
    bad("an uncertainty input reaches the outputs (Dw != 0); the design assumes y = C x + D u + F f");
  if (q >= p) bad("no fault-free output: " + std::to_string(q) + " faults and " + std::to_string(p) + " outputs (q < p needed)");
  const Index p1 = p - q;

  ReconstructionResult r;
  r.p1 = p1;
  // ---- Tr, the partition
  if (o.row_order == OutputRowOrder::custom) {
    if (o.Tr.rows() != p || o.Tr.cols() != p) bad("options.Tr must be " + std::to_string(p) + " x " + std::to_string(p));
    if ((o.Tr * o.Tr.transpose() - Matrix::Identity(p, p)).cwiseAbs().maxCoeff() > 1e-10 * static_cast<double>(p))
      bad("options.Tr is not orthogonal");
    r.Tr = o.Tr;
  } else {
    try {
      r.Tr = output_transformation(F, o.row_order);
    } catch (const std::invalid_argument& e) {
      bad(e.what());
    }
  }
  if (!o.y1_permutation.empty()) {
    std::vector<Index> seen(static_cast<std::size_t>(p1), 0);
    if (static_cast<Index>(o.y1_permutation.size()) != p1) bad("options.y1_permutation must have p - q = " + std::to_string(p1) + " entries");
    for (Index i : o.y1_permutation) {
      if (i < 0 || i >= p1 || seen[static_cast<std::size_t>(i)]++) bad("options.y1_permutation is not a permutation of 0..p-q-1");
    }
    const Matrix top = r.Tr.topRows(p1);
    for (Index i = 0; i < p1; ++i) r.Tr.row(i) = top.row(o.y1_permutation[static_cast<std::size_t>(i)]);
  }
  const Matrix TF = r.Tr * F;
  if (TF.topRows(p1).cwiseAbs().maxCoeff() > 1e-10 * F.cwiseAbs().maxCoeff())
    bad("Tr F is not [0; F2]: the first p - q rows of Tr must be orthogonal to the fault columns");
  r.F2 = TF.bottomRows(q);
  if (!(sigma_min(r.F2) > tol::rank(q, q, r.F2.cwiseAbs().colwise().sum().maxCoeff())))
    bad("F2 is singular: the fault columns of Df are linearly dependent");
  const Matrix TC = r.Tr * C, TD = r.Tr * Du;
  r.C1 = TC.topRows(p1);
  r.C2 = TC.bottomRows(q);
  r.D1 = TD.topRows(p1);
  r.D2 = TD.bottomRows(q);
  // ---- V
  r.V = o.V.size() ? o.V : Matrix::Identity(p1, p1);
  if (r.V.rows() != p1 || r.V.cols() != p1) bad("options.V must be " + std::to_string(p1) + " x " + std::to_string(p1) + " (p - q)");
  if (!r.V.allFinite() || (r.V - r.V.transpose()).cwiseAbs().maxCoeff() > 1e-12 * r.V.cwiseAbs().maxCoeff())
    bad("options.V must be symmetric");
  Eigen::LLT<Matrix> vllt(r.V);
  if (vllt.info() != Eigen::Success || !(eig_min(r.V) > 0)) bad("options.V must be positive definite");
  if (!(o.P_margin >= 0) || !(o.P_trace_bound >= 0)) bad("options.P_margin and P_trace_bound must be >= 0");
  if (o.recentre && !(o.recentre_slack > 0)) bad("options.recentre_slack must be > 0");
  const Matrix Vi = vllt.solve(Matrix::Identity(p1, p1));
  const Matrix F2i = r.F2.inverse();
  r.gamma_scale = norm2(F2i * r.C2) * norm2(Q) / (norm2(A) > 0 ? norm2(A) : 1.0);

  // ---- state scaling x~ = T x (the LMI and the detectability test are invariant under it)
  r.state_scaling = o.balance ? detail::balance_states(A, Q, C) : Vector::Ones(n);
  const Vector& t = r.state_scaling;
  const Matrix At = t.asDiagonal() * A * t.cwiseInverse().asDiagonal();
  const Matrix Qt = t.asDiagonal() * Q;
  const Matrix C1t = r.C1 * t.cwiseInverse().asDiagonal(), C2t = r.C2 * t.cwiseInverse().asDiagonal();

  // ---- (A, C1) detectable: rank [A - lambda I; C1] = n at every eigenvalue with Re >= 0 (PBH), in
  // the balanced coordinates with C1 scaled to the size of A (the rank is invariant under both).
  {
    const double na = norm2(At), nc = norm2(C1t);
    const double a_scale = na > 0 ? na : 1.0;
    const Matrix C1n = nc > 0 ? Matrix(C1t * (a_scale / nc)) : C1t;
    const Poles ev = poles(StateSpace(A, Matrix::Zero(n, 0), Matrix::Zero(0, n), Matrix::Zero(0, 0)));
    for (Index i = 0; i < ev.finite.size(); ++i) {
      const Complex lam = ev.finite(i);
      if (lam.real() < -tol::stability_margin(std::abs(lam))) continue;
      CMatrix M(n + p1, n);
      M.topRows(n) = At.cast<Complex>() - lam * CMatrix::Identity(n, n);
      M.bottomRows(p1) = C1n.cast<Complex>();
      const double smin = Eigen::JacobiSVD<CMatrix>(M).singularValues()(n - 1);
      if (!(smin > 1e-9 * a_scale)) {
        std::ostringstream m;
        m << "(A, C1) is not detectable: the mode " << lam << " is not seen by the fault-free outputs y1 (PBH: sigma_min "
          << smin / a_scale << " relative); no stable observer of this kind exists";
        r.status = Status::no_solution;
        r.message = m.str();
        return r;
      }
    }
  }

  // ---- the LMI, in the scaled state coordinates
  LmiProblem lp;
  const Var P = lp.add_symmetric(n, "P"), W1 = lp.add_matrix(q, p1, "W1"), g = lp.add_scalar("gamma");
  Lmi brl({n, k, q}, "BRL (14)");
  brl.add_term(0, 0, P, At).add_constant(0, 0, Matrix(-2.0 * C1t.transpose() * Vi * C1t));
  brl.add_term(0, 1, P, Qt);
  brl.add_term(2, 0, W1, C1t).add_constant(2, 0, Matrix(F2i * C2t));  // W Tr C = W1 C1 + F2^-1 C2
  brl.add_scalar_term(1, 1, g, -Matrix::Identity(k, k)).add_scalar_term(2, 2, g, -Matrix::Identity(q, q));
  lp.add_lmi(brl, Strictness::strict);
  {
    Lmi pos({n}, o.P_margin > 0 ? "P >= margin I" : "P > 0");
    pos.add_congruence(0, P, -1.0);
    if (o.P_margin > 0) {  // T P~ T >= eps I  <=>  P~ >= eps T^-2
      pos.add_constant(0, 0, Matrix(o.P_margin * t.cwiseInverse().cwiseAbs2().asDiagonal()));
      lp.add_lmi(pos, Strictness::nonstrict);
    } else {
      lp.add_lmi(pos, Strictness::strict);
    }
  }
  if (o.P_trace_bound > 0) lp.add_inequality(LinearForm().add(P, Matrix(t.cwiseAbs2().asDiagonal())), o.P_trace_bound);
  lp.minimize(LinearForm().add(g, 1.0));

  solvers::SdpOptions so = o.sdp;
  so.recentre = o.recentre;
  so.recentre_slack = o.recentre_slack;
  if (!(so.objective_scale > 0)) so.objective_scale = 1e-3 * (r.gamma_scale > 0 ? r.gamma_scale : 1.0);
  r.sdp = solvers::solve_sdp(lp, so);
  r.status = to_status(r.sdp.status);
  std::ostringstream msg;
  if (!usable(r.status)) {
    msg << (r.status == Status::infeasible ? "the design LMI is infeasible" : "the design LMI was not solved");
    if (r.status == Status::infeasible && (o.P_margin > 0 || o.P_trace_bound > 0))
      msg << " with the normalisation P >= " << o.P_margin << " I" << (o.P_trace_bound > 0 ? ", trace P <= " + std::to_string(o.P_trace_bound) : "");
    msg << ": " << r.sdp.message;
    r.message = msg.str();
    return r;
  }
  const Vector& x = r.sdp.x;
  const Matrix Ps = lp.value(P, x);
  r.P = t.asDiagonal() * Ps * t.asDiagonal();
  r.W1 = lp.value(W1, x);
  r.gamma_design = x(g.offset);
  r.gamma = o.recentre ? r.sdp.objective_before_recentre : r.sdp.objective;  // gamma* of the path
  r.W.resize(q, p);
  r.W << r.W1, F2i;
  // L = P^-1 C1' V^-1 = T^-1 P~^-1 C1~' V^-1 (the scaled P~ is the better conditioned one).
  const Matrix Lt = Ps.llt().solve(Matrix(C1t.transpose() * Vi));
  r.L = t.cwiseInverse().asDiagonal() * Lt;
  r.P_min_eig = eig_min(r.P);
  r.P_max_eig = eig_max(r.P);

  // ---- verification, independent of the solver
  const Matrix Acl = A - r.L * r.C1;
  const Matrix WTC = r.W * TC;
  r.error_system = StateSpace(Acl, Q, -WTC, Matrix::Zero(q, k));
  const Poles op = poles(r.error_system);
  r.observer_poles = op.finite;
  r.observer_stable = usable(op.status) && is_stable(op, false);
  if (r.observer_stable) {
    const HinfResult h = hinf_norm(r.error_system);
    r.hinf = h.value;
  } else {
    r.hinf = std::numeric_limits<double>::infinity();
  }
  r.verified = r.observer_stable && r.hinf <= r.gamma_design * (1 + 1e-6);

  // ---- degeneracy, from the last centres of the path
  const auto& px = r.sdp.path_x;
  const auto& pm = r.sdp.path_mu;
  const std::size_t K = px.size();
  if (r.gamma <= 1e-7 * r.gamma_scale) r.gamma_to_zero = true;
  if (K >= 4) {
    auto Pk = [&](std::size_t i) { return Matrix(t.asDiagonal() * lp.value(P, px[i]) * t.asDiagonal()); };
    const Matrix P0 = Pk(K - 4), P1 = Pk(K - 1);
    const double g0 = px[K - 4](g.offset), g1 = px[K - 1](g.offset);
    if (exponent(g0, g1, pm[K - 4], pm[K - 1]) >= 0.5) r.gamma_to_zero = true;
    if (exponent(eig_min(P0), eig_min(P1), pm[K - 4], pm[K - 1]) >= 0.3) r.P_singular = true;
    bool grow = true;
    for (std::size_t i = K - 3; i < K; ++i) grow = grow && Pk(i).norm() > 1.1 * Pk(i - 1).norm();
    r.P_unbounded = grow;
  }
  msg << "gamma* = " << r.gamma << " (design " << r.gamma_design << "), ||xi -> e_f||_inf = " << r.hinf
      << ", observer " << (r.observer_stable ? "stable" : "NOT stable") << "; lambda(P) in [" << r.P_min_eig << ", "
      << r.P_max_eig << "]";
  const bool centred = r.sdp.recentred;
  if (r.gamma_to_zero || r.P_unbounded || (r.P_singular && !centred)) {
    r.status = Status::unbounded;
    msg << "; the optimum is not attained:";
    if (r.gamma_to_zero) msg << " gamma is driven to 0 (the uncertainty can be removed from the reconstruction error);";
    if (r.P_singular) msg << " P becomes singular along the path (the gain L grows without bound);";
    if (r.P_unbounded) msg << " P grows without bound along the path;";
    msg << " the returned point is the last one of the path; make the problem well posed with P_margin > 0 (P >= eps I)"
        << (r.P_unbounded ? " and P_trace_bound" : "");
  } else if (!r.observer_stable) {
    r.status = Status::failed;
    msg << "; A - L C1 is not Hurwitz: the solver's point does not certify the design";
  } else if (!r.verified) {
    r.status = Status::solved_inaccurate;
    msg << "; the H-inf norm exceeds the LMI's gamma by " << r.hinf / r.gamma_design - 1 << " (relative)";
  }
  if (r.P_singular && usable(r.status))
    msg << "; the optimum is not attained (P becomes singular along the path, the gain grows without bound): the design is "
           "the analytic centre of gamma <= (1 + " << o.recentre_slack << ") gamma*; P_margin > 0 makes the problem well posed";
  msg << ". Solver: " << r.sdp.message;
  r.message = msg.str();

  // ---- the observer, inputs [y; u]
  const Index m = static_cast<Index>(iu.size());
  Matrix Bo(n, p + m), Do(q, p + m);
  Bo << r.L * r.Tr.topRows(p1), Bu - r.L * r.D1;
  Do << r.W * r.Tr, -r.W * r.Tr * Du;
  StateSpace obs(Acl, Bo, -WTC, Do);
  Signals xs, in, out;
  for (const auto& s : plant.states()) xs.push_back({"xhat_" + s.name, "xhat", s.unit});
  for (const auto& s : plant.outputs()) in.push_back({s.name, "y", s.unit});
  for (Index i : iu) in.push_back({plant.inputs()[i].name, "u", plant.inputs()[i].unit});
  for (Index i : iff) out.push_back({"fhat_" + plant.inputs()[i].name, "fhat", plant.inputs()[i].unit});
  obs.set_states(xs);
  obs.set_inputs(in);
  obs.set_outputs(out);
  r.observer = obs;
  return r;
}

}  // namespace fdi

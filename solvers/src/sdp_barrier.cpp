#include "fdi/solvers/sdp_barrier.h"

#include <coin/IpDenseVector.hpp>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpTNLP.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lmi_barrier.h"

namespace fdi::solvers {

const char* to_string(SdpStatus s) {
  switch (s) {
    case SdpStatus::solved: return "solved";
    case SdpStatus::solved_inaccurate: return "solved_inaccurate";
    case SdpStatus::infeasible: return "infeasible";
    case SdpStatus::unbounded: return "unbounded";
    case SdpStatus::failed: return "failed";
  }
  return "?";
}

namespace {

using detail::BarrierModel;
using Ipopt::Index;
using Ipopt::Number;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

double max_abs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// One centering problem  min t c'x + phi(x)  s.t.  E x = d, for Ipopt.
class CenteringNlp : public Ipopt::TNLP {
 public:
  CenteringNlp(BarrierModel& model, const Eigen::SparseMatrix<double, Eigen::RowMajor>& E,
               const Eigen::VectorXd& d, double t, const Eigen::VectorXd& x0, const Eigen::VectorXd& scaling,
               double decrease_tol, double unbounded_limit, Eigen::Index stop_index)
      : model_(model), E_(E), d_(d), t_(t), x0_(x0), scaling_(scaling), decrease_tol_(decrease_tol),
        unbounded_limit_(unbounded_limit), stop_index_(stop_index), m_(model.num_unknowns()) {}

  // results
  Eigen::VectorXd x;          // last accepted iterate
  Eigen::MatrixXd H;          // last Hessian (of phi only)
  int iterations = 0;
  bool centred = false, unbounded = false, stopped_positive = false;
  Ipopt::SolverReturn ipopt_status = Ipopt::UNASSIGNED;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(m_);
    m = static_cast<Index>(E_.rows());
    nnz_jac = static_cast<Index>(E_.nonZeros());
    nnz_h = static_cast<Index>(m_ * (m_ + 1) / 2);
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) xl[i] = -2e19, xu[i] = 2e19;
    for (Index i = 0; i < m; ++i) gl[i] = gu[i] = d_(i);
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x0, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) x0[i] = x0_(i);
    return true;
  }
  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index n, Number* x_scaling,
                              bool& use_g_scaling, Index, Number*) override {
    obj_scaling = 1.0;
    use_x_scaling = scaling_.size() == n;
    if (use_x_scaling)
      for (Index i = 0; i < n; ++i) x_scaling[i] = scaling_(i);
    use_g_scaling = false;
    return true;
  }
  bool eval_f(Index n, const Number* xp, bool new_x, Number& f) override {
    if (!update(n, xp, new_x)) return false;
    f = value_;
    return true;
  }
  bool eval_grad_f(Index n, const Number* xp, bool new_x, Number* g) override {
    if (!update(n, xp, new_x)) return false;
    if (!grad_ready_) {
      model_.gradient(grad_);
      grad_ += t_ * model_.c();
      grad_ready_ = true;
    }
    for (Index i = 0; i < n; ++i) g[i] = grad_(i);
    return true;
  }
  bool eval_g(Index n, const Number* xp, bool, Index m, Number* g) override {
    Eigen::Map<const Eigen::VectorXd> X(xp, n);
    Eigen::VectorXd v = E_ * X;
    for (Index i = 0; i < m; ++i) g[i] = v(i);
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* iRow, Index* jCol, Number* values) override {
    Index k = 0;
    for (Eigen::Index r = 0; r < E_.outerSize(); ++r)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(E_, r); it; ++it, ++k) {
        if (values == nullptr) {
          iRow[k] = static_cast<Index>(r);
          jCol[k] = static_cast<Index>(it.col());
        } else {
          values[k] = it.value();
        }
      }
    return true;
  }
  bool eval_h(Index n, const Number* xp, bool new_x, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j, ++k) iRow[k] = i, jCol[k] = j;
      return true;
    }
    if (!update(n, xp, new_x)) return false;
    if (!hess_ready_) {
      model_.hessian(H);
      hess_ready_ = true;
    }
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j, ++k) values[k] = obj_factor * H(i, j);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr, Number,
                             Number, Number, Number, Number, Number alpha_pr, Index, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (mode != Ipopt::RegularMode) return true;
    iterations = static_cast<int>(iter);
    // Current iterate in the user's coordinates (Ipopt works on x~ = D x).
    const auto* dx = dynamic_cast<const Ipopt::DenseVector*>(Ipopt::GetRawPtr(ip_data->curr()->x()));
    if (dx != nullptr) {
      Eigen::VectorXd xc(m_);
      if (dx->IsHomogeneous()) xc.setConstant(dx->Scalar());
      else for (Eigen::Index i = 0; i < m_; ++i) xc(i) = dx->Values()[i];
      if (scaling_.size() == m_) xc = xc.cwiseQuotient(scaling_);
      x = xc;
    }
    const bool feasible_eq = E_.rows() == 0 || inf_pr <= 1e-9 * (1.0 + max_abs(d_));
    if (model_.c().dot(x) < -unbounded_limit_) {
      unbounded = true;
      return false;
    }
    if (stop_index_ >= 0 && x(stop_index_) > 0 && feasible_eq) {
      stopped_positive = true;
      return false;
    }
    if (iter > 0 && alpha_pr >= 1.0 && prev_f_ - obj_value < decrease_tol_ && feasible_eq) {
      centred = true;
      return false;
    }
    prev_f_ = obj_value;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* xp, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    ipopt_status = status;
    Eigen::Map<const Eigen::VectorXd> X(xp, n);
    if (X.allFinite()) x = X;
    if (status == Ipopt::SUCCESS) centred = true;
  }

 private:
  // Ipopt's new_x flag is consumed by whichever callback sees a point first (eval_g with
  // equality constraints), so the cache is keyed on the point itself.
  bool update(Index n, const Number* xp, bool) {
    Eigen::Map<const Eigen::VectorXd> X(xp, n);
    if (tried_ && cached_x_.size() == n && cached_x_ == X) return valid_;
    cached_x_ = X;
    tried_ = true;
    grad_ready_ = hess_ready_ = false;
    valid_ = X.allFinite() && model_.evaluate(X);
    if (valid_) value_ = t_ * model_.c().dot(X) + model_.barrier();
    return valid_;
  }

  BarrierModel& model_;
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& E_;
  const Eigen::VectorXd& d_;
  double t_;
  Eigen::VectorXd x0_, scaling_;
  double decrease_tol_, unbounded_limit_;
  Eigen::Index stop_index_;
  Eigen::Index m_;
  bool valid_ = false, tried_ = false, grad_ready_ = false, hess_ready_ = false;
  double value_ = 0.0, prev_f_ = kInf;
  Eigen::VectorXd grad_, cached_x_;
};

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_ipopt(const SdpOptions& o, bool scaling) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto opt = app->Options();
  opt->SetStringValue("sb", "yes");
  opt->SetIntegerValue("print_level", o.ipopt_print_level);
  opt->SetStringValue("hessian_approximation", "exact");
  opt->SetStringValue("nlp_scaling_method", scaling ? "user-scaling" : "none");
  opt->SetNumericValue("tol", 1e-14);  // never the stopping test: see intermediate_callback
  opt->SetNumericValue("dual_inf_tol", 1e-14);
  opt->SetNumericValue("acceptable_tol", 1e-14);
  opt->SetIntegerValue("acceptable_iter", 1000000);
  opt->SetNumericValue("constr_viol_tol", 1e-10);
  opt->SetIntegerValue("max_iter", o.max_newton_per_centering);
  opt->SetNumericValue("bound_push", 1e-10);
  opt->SetNumericValue("bound_frac", 1e-10);
  opt->SetStringValue("jac_c_constant", "yes");
  opt->SetStringValue("jac_d_constant", "yes");
  opt->SetIntegerValue("watchdog_shortened_iter_trigger", 0);
  opt->SetStringValue("check_derivatives_for_naninf", "no");
  opt->SetNumericValue("nlp_lower_bound_inf", -1e19);
  opt->SetNumericValue("nlp_upper_bound_inf", 1e19);
  opt->SetNumericValue("diverging_iterates_tol", 1e100);
  // The barrier Hessian is positive definite; a wrong inertia from MUMPS is roundoff, so the
  // first regularisation tried is tiny (Ipopt's default 1e-4 stalls the path near the optimum).
  opt->SetNumericValue("first_hessian_perturbation", 1e-12);
  // MUMPS' own scaling of the dense Hessian cost 20% of a solve and bought nothing once the
  // variables are Jacobi-scaled (BRL n = 20: 1.2 s -> 0.45 s, 109 -> 85 Newton steps).
  opt->SetIntegerValue("mumps_scaling", 0);
  for (const auto& [name, value] : o.ipopt_options) {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    const bool numeric = end != value.c_str() && *end == '\0';
    bool ok;
    if (!numeric) ok = opt->SetStringValue(name, value);
    else if (value.find_first_of(".eE") == std::string::npos) ok = opt->SetIntegerValue(name, static_cast<int>(v));
    else ok = opt->SetNumericValue(name, v);
    if (!ok) throw std::invalid_argument("solve_sdp: Ipopt rejected option " + name + " = " + value);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("solve_sdp: Ipopt failed to initialise");
  return app;
}

double data_scale(const LmiProblem& p, int b) {
  double s = p.lmis()[b].F0.norm();
  const Eigen::SparseMatrix<double> G = p.coefficients(b);
  for (Eigen::Index j = 0; j < G.outerSize(); ++j) s = std::max(s, G.col(j).norm());
  return s;
}

bool all_positive(const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!(v(i) > 0 && std::isfinite(v(i)))) return false;
  return true;
}

struct PathState {
  Eigen::VectorXd x;
  double t = 0;  // 1 / mu
  int newton = 0, outer = 0;
  bool unbounded = false, positive = false, converged = false, stalled = false;
  std::vector<Eigen::VectorXd> xs;  // centres
  std::vector<double> ts;
};

// Path following on `model` from a strictly feasible x (in its domain).
// stop_index >= 0: phase I, stop at the first point whose x(stop_index) > 0.
void follow_path(BarrierModel& model, const Eigen::SparseMatrix<double, Eigen::RowMajor>& E, const Eigen::VectorXd& d,
                 const SdpOptions& o, Ipopt::IpoptApplication& app, double gap_tol, double unbounded_limit,
                 Eigen::Index stop_index, PathState& st) {
  const double decrease = o.centering_decrease > 0 ? o.centering_decrease : 0.5;
  double kappa = o.kappa > 0 ? o.kappa : 10.0;
  const double kappa_max = o.kappa_max > 0 ? o.kappa_max : 1000.0;
  const double theta = model.theta();
  Eigen::MatrixXd H;
  if (!model.evaluate(st.x)) throw std::logic_error("follow_path: start outside the domain");
  model.hessian(H);
  Eigen::VectorXd g;
  model.gradient(g);
  // Initial 1/mu: the t minimising the Newton decrement of t c + g (least squares in H^-1).
  if (st.t <= 0) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    const Eigen::VectorXd hc = ldlt.solve(model.c()), hg = ldlt.solve(g);
    double t0 = -model.c().dot(hg) / model.c().dot(hc);
    if (!(std::isfinite(t0) && t0 > 0)) t0 = theta / std::max(1.0, std::abs(model.c().dot(st.x)));
    st.t = t0;
  }
  Eigen::VectorXd scaling = H.diagonal().cwiseMax(0).cwiseSqrt();
  if (!all_positive(scaling) || !o.jacobi_scaling) scaling.resize(0);
  Eigen::VectorXd start = st.x;
  const int max_outer = o.max_outer_iterations;
  for (int k = 0; k < max_outer; ++k) {
    Ipopt::SmartPtr<CenteringNlp> nlp =
        new CenteringNlp(model, E, d, st.t, start, scaling, decrease, unbounded_limit, stop_index);
    app.OptimizeTNLP(Ipopt::GetRawPtr(nlp));
    st.newton += nlp->iterations;
    ++st.outer;
    if (nlp->unbounded) {
      st.x = nlp->x;
      st.unbounded = true;
      return;
    }
    if (nlp->x.size() == model.num_unknowns() && model.evaluate(nlp->x)) st.x = nlp->x;
    if (nlp->stopped_positive) {
      st.positive = true;
      return;
    }
    st.xs.push_back(st.x);
    st.ts.push_back(st.t);
    if (o.verbose)
      std::fprintf(stderr, "sdp: outer %d mu=%.3e c'x=%.12g newton=%d kappa=%.0f ipopt=%d\n", k, 1.0 / st.t,
                   model.c().dot(st.x), nlp->iterations, kappa, static_cast<int>(nlp->ipopt_status));
    const double obj = model.c().dot(st.x);
    if (theta / st.t <= gap_tol * std::max(1.0, std::abs(obj))) {
      st.converged = true;
      return;
    }
    // A centering that ends without reaching a centre (iteration limit, Ipopt error) means the
    // Newton steps no longer make progress (the Hessian is too ill-conditioned near the
    // optimum): stop the path at the last centre.
    if (!nlp->centred) {
      st.stalled = true;
      st.x = st.xs.size() >= 2 ? st.xs[st.xs.size() - 2] : st.x;
      st.t = st.ts.size() >= 2 ? st.ts[st.ts.size() - 2] : st.t;
      return;
    }
    if (stop_index >= 0 && st.x(stop_index) > 0) {
      st.positive = true;
      return;
    }
    // Adapt kappa to the work the last centering needed.
    if (nlp->iterations <= 2) kappa = std::min(kappa * 4, kappa_max);
    else if (nlp->iterations <= 4) kappa = std::min(kappa * 2, kappa_max);
    else if (nlp->iterations >= 8) kappa = std::max(kappa / 2, 3.0);
    const double t_new = st.t * kappa;
    // Predictor: x(mu) ~ x_k + (mu_new - mu_k) dx/dmu, dx/dmu from the last two centres.
    start = st.x;
    if (o.extrapolate && st.xs.size() >= 2) {
      const double mu_k = 1.0 / st.t, mu_p = 1.0 / st.ts[st.ts.size() - 2], mu_n = 1.0 / t_new;
      const Eigen::VectorXd dx = (st.x - st.xs[st.xs.size() - 2]) / (mu_k - mu_p);
      for (double beta = 1.0; beta > 0.1; beta *= 0.5) {
        Eigen::VectorXd trial = st.x + beta * (mu_n - mu_k) * dx;
        if (model.evaluate(trial)) {
          start = trial;
          break;
        }
      }
    }
    st.t = t_new;
    if (nlp->H.rows() == model.num_unknowns() && scaling.size() > 0) {
      Eigen::VectorXd s = nlp->H.diagonal().cwiseMax(0).cwiseSqrt();
      if (all_positive(s)) scaling = s;
    }
  }
}

}  // namespace

BarrierValue evaluate_barrier(const LmiProblem& problem, const Eigen::VectorXd& x) {
  if (x.size() != problem.num_scalars()) throw std::invalid_argument("evaluate_barrier: x has the wrong size");
  BarrierModel model(problem, std::vector<double>(problem.lmis().size(), 0.0), false, 0.0, kInf);
  BarrierValue v;
  v.inside = model.evaluate(x);
  if (!v.inside) return v;
  v.value = model.barrier();
  model.gradient(v.gradient);
  model.hessian(v.hessian);
  return v;
}

SdpResult solve_sdp(const LmiProblem& p, const SdpOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  const Eigen::Index n = p.num_scalars();
  if (n == 0) throw std::invalid_argument("solve_sdp: the problem has no variables");
  if (o.x0.size() != 0 && o.x0.size() != n) throw std::invalid_argument("solve_sdp: options.x0 has the wrong size");
  if (o.max_outer_iterations <= 0 || o.max_newton_per_centering <= 0)
    throw std::invalid_argument("solve_sdp: iteration limits must be positive");
  if (o.recentre && !(o.recentre_slack > 0)) throw std::invalid_argument("solve_sdp: recentre_slack must be > 0");
  const double gap_tol = o.gap_tolerance > 0 ? o.gap_tolerance : 1e-8;

  SdpResult r;
  const auto& lmis = p.lmis();
  r.lmi_margin.resize(lmis.size());
  for (std::size_t b = 0; b < lmis.size(); ++b) {
    double m = lmis[b].margin;
    if (!(m > 0) && lmis[b].strictness == Strictness::strict && o.strict_margin > 0) m = o.strict_margin;
    r.lmi_margin[b] = m > 0 ? m : 0.0;
  }
  // Equalities E x = d.
  Eigen::SparseMatrix<double, Eigen::RowMajor> E(static_cast<Eigen::Index>(p.equalities().size()), n);
  Eigen::SparseMatrix<double, Eigen::RowMajor> E1(E.rows(), n + 1);  // phase I: t does not enter
  Eigen::VectorXd d(E.rows());
  {
    std::vector<Eigen::Triplet<double>> tr;
    for (std::size_t k = 0; k < p.equalities().size(); ++k) {
      for (Eigen::SparseVector<double>::InnerIterator it(p.equalities()[k].a); it; ++it)
        tr.emplace_back(static_cast<Eigen::Index>(k), it.index(), it.value());
      d(static_cast<Eigen::Index>(k)) = p.equalities()[k].b;
    }
    E.setFromTriplets(tr.begin(), tr.end());
    E1.setFromTriplets(tr.begin(), tr.end());
  }

  BarrierModel model(p, r.lmi_margin, false, 0.0, kInf);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = make_ipopt(o, o.jacobi_scaling);
  Eigen::VectorXd x = o.x0.size() == n ? o.x0 : Eigen::VectorXd::Zero(n);
  const bool eq_ok = E.rows() == 0 || (E * x - d).cwiseAbs().maxCoeff() <= 1e-12 * (1 + max_abs(d));
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };

  if (!(eq_ok && model.evaluate(x))) {
    // ---- phase I: max t s.t. F_b(x) + margin_b I + t I <= 0, a'x + t <= b, |x_i| <= R.
    // A small box keeps the phase-I centres (and so the start of phase II) at moderate x; when
    // phase I ends without t > 0 while the box is active, it is enlarged by 1e3 and repeated.
    const double xscale = std::max(1.0, x.cwiseAbs().maxCoeff());
    double R = o.phase1_box > 0 ? o.phase1_box : 100.0 * xscale;
    const double R_max = o.phase1_box > 0 ? o.phase1_box : 1e12 * xscale;
    double worst = 0.0;
    for (std::size_t b = 0; b < lmis.size(); ++b) {
      const Eigen::MatrixXd F = p.evaluate(static_cast<int>(b), x);
      worst = std::max(worst, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(F, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff() +
                                  r.lmi_margin[b]);
    }
    for (const auto& q : p.inequalities()) worst = std::max(worst, q.a.dot(x) - q.b);
    for (Eigen::Index i = 0; i < n; ++i) worst = std::max({worst, p.lower()(i) - x(i), x(i) - p.upper()(i)});
    Eigen::VectorXd c1 = Eigen::VectorXd::Zero(n + 1);
    c1(n) = -1.0;
    double prev_bound = kInf;
    // A phase-I bound certifies infeasibility when below -sqrt(eps) * (data scale): smaller
    // negative values are within the roundoff of the LMI entries (badly scaled data).
    double data = 0.0;
    for (std::size_t b = 0; b < lmis.size(); ++b) data = std::max(data, data_scale(p, static_cast<int>(b)));
    const double certify = std::sqrt(kEps) * std::max(1.0, data);
    for (;;) {
      BarrierModel m1(p, r.lmi_margin, true, R, kInf);
      m1.set_c(c1);
      PathState st;
      st.x.resize(n + 1);
      st.x << x, -(worst + std::max(1.0, std::abs(worst)));
      follow_path(m1, E1, d, o, *app, gap_tol, kInf, n, st);
      r.phase1_iterations += st.newton;
      r.ipopt_iterations += st.newton;
      if (st.positive) {
        x = st.x.head(n);
        break;
      }
      const double tval = st.x(n);
      r.phase1_bound = tval + m1.theta() / st.t;
      const double box_use = st.x.head(n).cwiseAbs().maxCoeff() / R;
      // With the box active the bound holds only within the box; it is accepted once a 1e3
      // larger box gives the same negative bound (it does not depend on the box then).
      const bool bound_settled = st.converged && r.phase1_bound < -certify && prev_bound < -certify &&
                                 std::abs(r.phase1_bound - prev_bound) <= 1e-6 * std::max(1.0, std::abs(r.phase1_bound));
      if (box_use > 0.5 && R < R_max && !bound_settled) {
        prev_bound = st.converged ? r.phase1_bound : kInf;
        R = std::min(R * 1e3, R_max);
        continue;
      }
      r.x = st.x.head(n);
      r.seconds = elapsed();
      std::ostringstream msg;
      if (r.phase1_bound < -certify) {
        r.status = SdpStatus::infeasible;
        msg << "infeasible: phase I max t <= " << r.phase1_bound << " < 0 (t = " << tval
            << "); within the box |x_i| <= " << R << ", max |x_i| / R = " << box_use;
      } else {
        r.status = SdpStatus::failed;
        msg << "phase I found no strictly feasible point and no certificate: t = " << tval
            << ", bound " << r.phase1_bound;
      }
      r.message = msg.str();
      return r;
    }
  }

  // ---- phase II
  double cx0 = p.c().dot(x);
  const double ulimit = o.unbounded_limit > 0 ? o.unbounded_limit : 1e12 * std::max(1.0, std::abs(cx0));
  PathState st;
  st.x = x;
  follow_path(model, E, d, o, *app, gap_tol, ulimit, -1, st);
  r.ipopt_iterations += st.newton;
  r.outer_iterations = st.outer;
  r.mu = 1.0 / st.t;
  r.x = st.x;
  model.evaluate(st.x);
  r.gap_bound = model.theta() / st.t;
  r.dual_objective = r.mu * model.trace_S_F0() + p.c0();
  if (p.maximizing()) r.dual_objective = -r.dual_objective;
  if (st.unbounded) {
    r.status = SdpStatus::unbounded;
    r.message = "unbounded: c'x = " + std::to_string(p.c().dot(st.x)) + " < -" + std::to_string(ulimit);
  } else {
    r.status = st.converged ? SdpStatus::solved : SdpStatus::solved_inaccurate;
  }
  // Attainment evidence from the last centres.
  std::ostringstream ev;
  if (st.xs.size() >= 4) {
    const std::size_t K = st.xs.size();
    bool grow = true;
    for (std::size_t k = K - 3; k < K; ++k) grow = grow && st.xs[k].norm() > 1.1 * st.xs[k - 1].norm();
    if (grow) {
      r.optimum_not_attained = true;
      ev << "||x|| grows along the path: " << st.xs[K - 4].norm() << " -> " << st.xs[K - 1].norm() << "; ";
    }
    for (std::size_t b = 0; b < lmis.size(); ++b) {
      if (lmis[b].strictness != Strictness::strict) continue;
      auto lmin = [&](const Eigen::VectorXd& xx) {
        const Eigen::MatrixXd F = -p.evaluate(static_cast<int>(b), xx);
        return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(F, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() -
               r.lmi_margin[b];
      };
      const double l0 = lmin(st.xs[K - 4]), l1 = lmin(st.xs[K - 1]);
      const double alpha = std::log(l0 / l1) / std::log(st.ts[K - 1] / st.ts[K - 4]);
      if (l0 > 0 && l1 > 0 && alpha >= 0.3) {
        r.optimum_not_attained = true;
        ev << "strict LMI '" << lmis[b].name << "' becomes singular: lambda_min " << l0 << " -> " << l1
           << " ~ mu^" << alpha << "; ";
      }
    }
  }
  r.attainment_evidence = ev.str();
  r.objective_before_recentre = p.objective(r.x);
  if (o.recentre && r.status == SdpStatus::solved) {
    const double opt = p.c().dot(r.x) + p.c0();
    const double cap = opt + o.recentre_slack * std::max(std::abs(opt), 1e-300);
    const double R = 1e3 * std::max(1.0, r.x.cwiseAbs().maxCoeff());
    BarrierModel mc(p, r.lmi_margin, false, R, cap);
    mc.set_c(Eigen::VectorXd::Zero(n));
    if (mc.evaluate(r.x)) {
      SdpOptions oc = o;
      oc.max_outer_iterations = 1;
      oc.max_newton_per_centering = std::max(o.max_newton_per_centering, 100);
      PathState sc;
      sc.x = r.x;
      sc.t = 1.0;  // c = 0: the analytic centre, t irrelevant
      follow_path(mc, E, d, oc, *app, gap_tol, kInf, -1, sc);
      r.ipopt_iterations += sc.newton;
      if (model.evaluate(sc.x)) r.x = sc.x;
    }
  }

  // ---- independent verification of the returned point
  r.objective = p.objective(r.x);
  r.lmi_min_eig.resize(lmis.size());
  bool feasible = true;
  std::ostringstream check, strict_note;
  for (std::size_t b = 0; b < lmis.size(); ++b) {
    const Eigen::MatrixXd F = -p.evaluate(static_cast<int>(b), r.x);
    r.lmi_min_eig[b] = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(F, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
    // Feasible: lambda_min(-F) >= margin up to roundoff (100 eps ||F||). A strict LMI is
    // certified when lambda_min(-F) >= margin + roundoff (detectably inside).
    const double roundoff = 1e2 * kEps * F.norm();
    if (!(r.lmi_min_eig[b] >= r.lmi_margin[b] * (1 - 1e-6) - roundoff)) {
      feasible = false;
      check << " LMI '" << lmis[b].name << "': lambda_min(-F) = " << r.lmi_min_eig[b] << " < " << r.lmi_margin[b] << ";";
    }
    if (lmis[b].strictness == Strictness::strict && !(r.lmi_min_eig[b] >= r.lmi_margin[b] + roundoff)) {
      r.strict_certified = false;
      strict_note << " '" << lmis[b].name << "' (lambda_min(-F) = " << r.lmi_min_eig[b] << ")";
    }
  }
  r.min_inequality_slack = kInf;
  for (const auto& q : p.inequalities()) r.min_inequality_slack = std::min(r.min_inequality_slack, q.b - q.a.dot(r.x));
  for (Eigen::Index i = 0; i < n; ++i)
    r.min_inequality_slack = std::min({r.min_inequality_slack, r.x(i) - p.lower()(i), p.upper()(i) - r.x(i)});
  if (r.min_inequality_slack < 0) feasible = false;
  r.equality_residual = E.rows() ? (E * r.x - d).cwiseAbs().maxCoeff() : 0.0;
  if (r.equality_residual > 1e-8 * (1 + max_abs(d))) feasible = false;
  std::ostringstream msg;
  if (r.status == SdpStatus::unbounded) {
    msg << r.message;
  } else if (!feasible) {
    r.status = SdpStatus::failed;
    msg << "the returned point fails the eigenvalue check:" << check.str();
  } else {
    msg << (r.status == SdpStatus::solved ? "solved" : "gap tolerance not reached") << ": objective " << r.objective
        << ", gap bound " << r.gap_bound << " after " << r.outer_iterations << " centerings, " << r.ipopt_iterations
        << " Newton steps";
    if (r.optimum_not_attained) msg << "; optimum not attained: " << r.attainment_evidence;
    if (!r.strict_certified)
      msg << "; strict LMI met only to roundoff at the optimum:" << strict_note.str()
          << " (the infimum of a strict LMI problem; give a margin or use recentre)";
  }
  r.message = msg.str();
  r.seconds = elapsed();
  return r;
}

}  // namespace fdi::solvers

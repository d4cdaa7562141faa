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
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "fdi/solvers/dense_ma27.h"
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

// Adds the lifetime of the scope to `acc` (SdpProfile).
class ScopedTimer {
 public:
  explicit ScopedTimer(double& acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& acc_;
  std::chrono::steady_clock::time_point t0_;
};

// One centering problem  min t c'x + phi(x)  s.t.  E x = d, for Ipopt, in scaled unknowns y = D x
// (D = diag(scale), Jacobi: D_i = sqrt(H_ii) at the start of the centering). The scaling is ours,
// not Ipopt's (nlp_scaling_method none), so that it can change between centerings while the same
// TNLP object is re-solved with ReOptimizeTNLP (Ipopt keeps its structures and MUMPS' analysis).
// One object serves every path of a solve (phase I, phase II, recentring): bind() points it at
// the path's barrier model. Ipopt sees a fixed number of unknowns, the largest model's (phase I:
// n + 1); a smaller model's are padded with dummies z (objective z^2 / 2, start 0: they stay 0),
// so that only the first centering of a solve pays for Ipopt's OptimizeTNLP (its algorithm
// objects, MUMPS' initialisation and analysis: BRL n = 5, 1.2 ms against 0.8 ms for a re-solve).
class CenteringNlp : public Ipopt::TNLP {
 public:
  CenteringNlp(Eigen::Index size, double decrease_tol, SdpProfile& profile)
      : size_(size), decrease_tol_(decrease_tol), prof_(profile) {}

  // The path's model (at most `size` unknowns), equalities E x = d (E has the model's columns,
  // the same rows and pattern in every path), and its stopping rules.
  void bind(BarrierModel& model, const Eigen::SparseMatrix<double, Eigen::RowMajor>& E, const Eigen::VectorXd& d,
            double unbounded_limit, Eigen::Index stop_index) {
    if (model.num_unknowns() > size_) throw std::logic_error("CenteringNlp: model larger than the TNLP");
    model_ = &model;
    E_ = &E;
    d_ = &d;
    unbounded_limit_ = unbounded_limit;
    stop_index_ = stop_index;
    m_ = model.num_unknowns();
    tried_ = false;
  }

  // Prepares the next solve: the linear term q of the objective q'x + phi(x) (t c, or t c - s r0
  // on the shifted path of follow_path), start x0, scaling D (empty: none).
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& x0, const Eigen::VectorXd& D) {
    q_ = q;
    x0_ = x0;
    D_ = Eigen::VectorXd::Ones(size_);
    if (D.size() == m_) D_.head(m_) = D;
    tried_ = false;
    prev_f_ = kInf;
    iterations = 0;
    centred = unbounded = stopped_positive = false;
    ipopt_status = Ipopt::UNASSIGNED;
    x = x0;
  }
  bool solved_before = false;  // set by follow_path after the first OptimizeTNLP

  // results
  Eigen::VectorXd x;  // last accepted iterate (unscaled, the model's unknowns)
  int iterations = 0;
  bool centred = false, unbounded = false, stopped_positive = false;
  Ipopt::SolverReturn ipopt_status = Ipopt::UNASSIGNED;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(size_);
    m = static_cast<Index>(E_->rows());
    nnz_jac = static_cast<Index>(E_->nonZeros());
    nnz_h = static_cast<Index>(size_ * (size_ + 1) / 2);
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) xl[i] = -2e19, xu[i] = 2e19;
    for (Index i = 0; i < m; ++i) gl[i] = gu[i] = (*d_)(i);
    return true;
  }
  bool get_starting_point(Index n, bool, Number* y0, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) y0[i] = i < m_ ? D_(i) * x0_(i) : 0.0;
    return true;
  }
  bool eval_f(Index n, const Number* y, bool, Number& f) override {
    if (!update(n, y)) return false;
    f = value_;
    return true;
  }
  bool eval_grad_f(Index n, const Number* y, bool, Number* g) override {
    if (!update(n, y)) return false;
    if (!grad_ready_) {
      ScopedTimer tm(prof_.gradient);
      model_->gradient(grad_);
      grad_ += q_;
      grad_ready_ = true;
    }
    for (Index i = 0; i < n; ++i) g[i] = i < m_ ? grad_(i) / D_(i) : y[i];
    return true;
  }
  bool eval_g(Index, const Number* y, bool, Index m, Number* g) override {
    const Eigen::VectorXd X = Eigen::Map<const Eigen::VectorXd>(y, m_).cwiseQuotient(D_.head(m_));
    const Eigen::VectorXd v = *E_ * X;
    for (Index i = 0; i < m; ++i) g[i] = v(i);
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* iRow, Index* jCol, Number* values) override {
    Index k = 0;
    for (Eigen::Index r = 0; r < E_->outerSize(); ++r)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(*E_, r); it; ++it, ++k) {
        if (values == nullptr) {
          iRow[k] = static_cast<Index>(r);
          jCol[k] = static_cast<Index>(it.col());
        } else {
          values[k] = it.value() / D_(it.col());
        }
      }
    return true;
  }
  bool eval_h(Index n, const Number* y, bool, Number obj_factor, Index, const Number*, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    // The lower triangle by columns: H_ (column-major) is read and the dense solver's K
    // (dense_ma27.cpp, column-major) written in memory order; by rows both had a stride of m
    // per entry (BRL n = 40, m = 1141: a cache miss each).
    if (values == nullptr) {
      Index k = 0;
      for (Index j = 0; j < n; ++j)
        for (Index i = j; i < n; ++i, ++k) iRow[k] = i, jCol[k] = j;
      return true;
    }
    if (!update(n, y)) return false;
    ScopedTimer tm(prof_.hessian);
    if (!hess_ready_) {
      model_->hessian(H_);
      hess_ready_ = true;
      ++prof_.hessians;
    }
    // Entry (i, j) is (obj_factor / D_i) H_ij / D_j; a dummy unknown (i >= m_) has a unit diagonal.
    fi_.resize(m_);
    for (Index i = 0; i < m_; ++i) fi_(i) = obj_factor / D_(i);
    Index k = 0;
    for (Index j = 0; j < n; ++j) {
      if (j >= m_) {
        values[k++] = obj_factor;
        for (Index i = j + 1; i < n; ++i) values[k++] = 0.0;
        continue;
      }
      const double* hj = H_.col(j).data();
      const double dj = D_(j);
      for (Index i = j; i < m_; ++i) values[k++] = fi_(i) * hj[i] / dj;
      for (Index i = m_; i < n; ++i) values[k++] = 0.0;
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr, Number,
                             Number, Number, Number, Number, Number alpha_pr, Index, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (mode != Ipopt::RegularMode) return true;
    iterations = static_cast<int>(iter);
    const auto* dy = dynamic_cast<const Ipopt::DenseVector*>(Ipopt::GetRawPtr(ip_data->curr()->x()));
    if (dy != nullptr) {
      Eigen::VectorXd yc(m_);
      if (dy->IsHomogeneous()) yc.setConstant(dy->Scalar());
      else for (Eigen::Index i = 0; i < m_; ++i) yc(i) = dy->Values()[i];
      x = yc.cwiseQuotient(D_.head(m_));
    }
    const bool feasible_eq = E_->rows() == 0 || inf_pr <= 1e-9 * (1.0 + max_abs(*d_));
    if (model_->c().dot(x) < -unbounded_limit_) {
      unbounded = true;
      return false;
    }
    if (stop_index_ >= 0 && x(stop_index_) > 0 && feasible_eq) {
      stopped_positive = true;
      return false;
    }
    // With the dense solver's hint a step cut below 1e-3 (ten halvings) means its shifted
    // directions are of no use here: stop now, follow_path repeats the centering without it.
    if (iter > 0 && alpha_pr < 1e-3 && dense_ma27_psd_block() != 0) return false;
    if (iter > 0 && alpha_pr >= 1.0 && prev_f_ - obj_value < decrease_tol_ && feasible_eq) {
      centred = true;
      return false;
    }
    prev_f_ = obj_value;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* y, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    ipopt_status = status;
    const Eigen::VectorXd X = Eigen::Map<const Eigen::VectorXd>(y, m_).cwiseQuotient(D_.head(m_));
    if (X.allFinite()) x = X;
    if (status == Ipopt::SUCCESS) centred = true;
  }

 private:
  // Ipopt's new_x flag is consumed by whichever callback sees a point first (eval_g with
  // equality constraints), so the cache is keyed on the point itself.
  bool update(Index n, const Number* y) {
    Eigen::Map<const Eigen::VectorXd> Y(y, n);
    if (tried_ && cached_y_.size() == n && cached_y_ == Y) return valid_;
    ScopedTimer tm(prof_.evaluate);
    ++prof_.evaluations;
    cached_y_ = Y;
    tried_ = true;
    grad_ready_ = hess_ready_ = false;
    const Eigen::VectorXd X = Y.head(m_).cwiseQuotient(D_.head(m_));
    valid_ = X.allFinite() && model_->evaluate(X);
    if (valid_) value_ = q_.dot(X) + model_->barrier() + 0.5 * Y.tail(n - m_).squaredNorm();
    return valid_;
  }

  Eigen::Index size_;  // unknowns as Ipopt sees them
  double decrease_tol_;
  SdpProfile& prof_;
  BarrierModel* model_ = nullptr;
  const Eigen::SparseMatrix<double, Eigen::RowMajor>* E_ = nullptr;
  const Eigen::VectorXd* d_ = nullptr;
  double unbounded_limit_ = kInf;
  Eigen::Index stop_index_ = -1;
  Eigen::Index m_ = 0;  // the bound model's unknowns
  Eigen::VectorXd q_, x0_, D_;
  bool valid_ = false, tried_ = false, grad_ready_ = false, hess_ready_ = false;
  double value_ = 0.0, prev_f_ = kInf;
  Eigen::VectorXd grad_, cached_y_, fi_;
  Eigen::MatrixXd H_;
};

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_ipopt(const SdpOptions& o) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto opt = app->Options();
  opt->SetStringValue("sb", "yes");
  opt->SetIntegerValue("print_level", o.ipopt_print_level);
  opt->SetStringValue("hessian_approximation", "exact");
  opt->SetStringValue("nlp_scaling_method", "none");  // the scaling is the TNLP's own (CenteringNlp)
  opt->SetNumericValue("tol", 1e-14);  // never the stopping test: see intermediate_callback
  opt->SetNumericValue("dual_inf_tol", 1e-14);
  opt->SetNumericValue("acceptable_tol", 1e-14);
  opt->SetIntegerValue("acceptable_iter", 1000000);
  opt->SetNumericValue("constr_viol_tol", 1e-10);
  opt->SetIntegerValue("max_iter", o.max_newton_per_centering);
  opt->SetNumericValue("bound_push", 1e-10);
  opt->SetNumericValue("bound_frac", 1e-10);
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
  // MUMPS allocates its workspace at every factorisation; Ipopt's default (1000 % above the
  // estimate) made the allocation (page faults, brk) the largest cost of small problems.
  opt->SetIntegerValue("mumps_mem_percent", 10);
  // Every MUMPS call (analysis, factorisation, solve) carries a fixed cost in MUMPS 5.5 (its
  // DMUMPS_COMPUTE_MEMORY_SAVE scans the whole instance structure by name, ~17% of a BRL n = 5
  // solve in perf); the default minimum of one iterative refinement step doubles the solves per
  // Newton step. Refinement still runs when the residual test asks for it.
  opt->SetIntegerValue("min_refinement_steps", 0);
  if (o.linear_solver == SdpLinearSolver::dense) {
    install_dense_ma27();
    opt->SetStringValue("linear_solver", "ma27");
    // The dense routines ask for exactly the workspace they use (NZ + m^2 doubles): no margin.
    opt->SetNumericValue("ma27_la_init_factor", 1.0);
    opt->SetNumericValue("ma27_liw_init_factor", 1.0);
  } else {
    opt->SetStringValue("linear_solver", "mumps");
  }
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
  double shift_gap = 0.0;  // the shifted path's term of the gap bound at the last centre
  std::vector<Eigen::VectorXd> xs;  // centres
  std::vector<double> ts;
};

// Path following (Nesterov & Nemirovskii 1994; Boyd & Vandenberghe 11.6) on a shifted path that
// starts at the given point: with g0 = grad phi(x0), t0 the weight that makes x0 most central
// (least squares) and r0 = t0 c + g0, the centre of weight t minimises
//     q(t)'x + phi(x),    q(t) = t c - s(t) r0,    s(t) = t0 / t,
// so x0 is the exact centre of t0 (no initial centering, whatever x0 is: the phase-I point is
// usually close to the boundary and its plain central point far away, 20-25 Newton steps), and the
// shift fades like mu: the path joins the central path as mu -> 0. The duality-gap bound at a
// centre is theta / t plus the shift's term (t0 / t^2) |r0'x|, both required below the tolerance.
//
// Predictor at a centre x of t: the path is analytic in mu = 1/t at 0 (non-degenerate problems),
// so it is extrapolated linearly in mu with the exact tangent
//     dx/dmu = H^-1 (t^2 c + t0 r0)     (differentiating t c - s r0 + grad phi(x(t)) = 0),
// after the Newton correction of the remaining centering residual rr = q(t) + g:
//     x(kappa) = x - H^-1 rr - (1 - 1/kappa) (t H^-1 c + (t0/t) H^-1 r0),   t' = kappa t.
// kappa is the largest of a geometric sequence for which x(kappa) is strictly inside and its
// residual for t', in the metric of H at x (a proxy of the Newton decrement at x(kappa)), is at
// most `predictor_decrement`; the corrector (the Ipopt centering) then starts close to its centre.
// One dense Cholesky factorisation of H per centering (m^3/3: detail::dense_cholesky, DPOTRF on an
// optimised BLAS, Eigen's LLT on the reference one), against several MUMPS factorisations of the
// same size that a plain kappa rule spends in the corrector.
struct Predictor {
  bool ok = false;
  Eigen::MatrixXd L;  // lower: the Cholesky factor of D^-1 H D^-1 + shift I
  Eigen::VectorXd llt_solve(const Eigen::VectorXd& v) const {
    const auto T = L.triangularView<Eigen::Lower>();
    return T.transpose().solve(T.solve(v));
  }
  Eigen::VectorXd D;                // sqrt(diag H)
  // The diagonal shift of D^-1 H D^-1 that the last factorisation of this path needed (0: none).
  double shift = 0.0;
  Eigen::VectorXd solve(const Eigen::VectorXd& v) const {
    const Eigen::VectorXd Di = D.cwiseInverse();
    return Di.cwiseProduct(llt_solve(Di.cwiseProduct(v)));
  }
  double norm2(const Eigen::VectorXd& v) const {  // ||v||^2 in H^-1
    const Eigen::VectorXd w = D.cwiseInverse().cwiseProduct(v);
    return w.dot(llt_solve(w));
  }
};

bool prepare_predictor(BarrierModel& model, const Eigen::VectorXd& x, Predictor& pr, Eigen::MatrixXd& H,
                       Eigen::VectorXd& g, SdpProfile& prof) {
  pr.ok = false;
  if (!model.evaluate(x)) return false;
  model.hessian(H);
  model.gradient(g);
  pr.D = H.diagonal().cwiseMax(0).cwiseSqrt();
  if (!all_positive(pr.D)) return false;
  const Eigen::VectorXd Di = pr.D.cwiseInverse();
  // Near the optimum cond(H) reaches 1e16: the factorisation may see roundoff-negative pivots.
  // The predictor is an extrapolation, so a tiny shift (relative to the unit diagonal) is harmless:
  // 0, 1e-14, 1e-12, ... 1e-8 until the Cholesky factorisation succeeds. The path's conditioning
  // only worsens towards the optimum, so the next centre starts at the shift this one needed
  // (BRL family n = 40: 27 / 36 factorisations for 17 / 21 centres when every centre started at 0).
  // The scaled matrix D^-1 H D^-1 (unit diagonal) is formed in pr.L itself, again after a refused
  // factorisation: no second m x m matrix (an allocation and a copy of 10 MB per centre at m = 1141).
  for (double shift = pr.shift; shift <= 1e-8; shift = shift == 0.0 ? 1e-14 : shift * 100) {
    pr.L = Di.asDiagonal() * H * Di.asDiagonal();
    pr.L.diagonal().array() += shift;
    ++prof.predictor_factorizations;
    if (detail::dense_cholesky(pr.L.data(), static_cast<int>(pr.L.rows()), detail::dense_default_kernel()) == 0) {
      pr.ok = true;
      pr.shift = shift;
      return true;
    }
  }
  return false;
}

// The dense solver's PSD hint (dense_ma27.h, thread_local) set for a scope and put back on every
// exit from it, exceptions included (a NumericalError or bad_alloc in a centering must not leave
// the thread's next solve with the hint off, or on).
struct PsdHint {
  int previous = dense_ma27_psd_block();
  PsdHint() = default;  // keeps the current hint, restores it at the end of the scope
  explicit PsdHint(int k) { set_dense_ma27_psd_block(k); }
  ~PsdHint() { set_dense_ma27_psd_block(previous); }
  PsdHint(const PsdHint&) = delete;
  PsdHint& operator=(const PsdHint&) = delete;
};

// Path following on `model` from a strictly feasible x (in its domain).
// stop_index >= 0: phase I, stop at the first point whose x(stop_index) > 0.
void follow_path(BarrierModel& model, const Eigen::SparseMatrix<double, Eigen::RowMajor>& E, const Eigen::VectorXd& d,
                 const SdpOptions& o, Ipopt::IpoptApplication& app, CenteringNlp& nlp, double gap_tol,
                 double unbounded_limit, Eigen::Index stop_index, PathState& st, SdpProfile& prof) {
  const double kappa_max = o.kappa_max > 0 ? o.kappa_max : 1e4;
  const double decrement2 = o.predictor_decrement > 0 ? o.predictor_decrement * o.predictor_decrement : 9.0;
  const double theta = model.theta();
  const double scale = o.objective_scale > 0 ? o.objective_scale : 1.0;
  const Eigen::VectorXd& c = model.c();
  const Eigen::Index m = model.num_unknowns();
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  std::optional<ScopedTimer> tm_start(std::in_place, prof.predictor);
  if (!model.evaluate(st.x)) throw std::logic_error("follow_path: start outside the domain");
  model.hessian(H);
  model.gradient(g);
  // t0: the weight minimising the Newton decrement of t c + g (least squares in H^-1).
  double t0 = st.t;
  Eigen::VectorXd r0 = Eigen::VectorXd::Zero(m);
  bool shifted = false;
  if (st.t <= 0) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    const Eigen::VectorXd hc = ldlt.solve(c), hg = ldlt.solve(g);
    t0 = -c.dot(hg) / c.dot(hc);
    if (!(std::isfinite(t0) && t0 > 0)) t0 = theta / std::max(scale, std::abs(c.dot(st.x)));
    st.t = t0;
    if (o.shifted_start && c.squaredNorm() > 0) {
      r0 = t0 * c + g;
      shifted = true;
    }
  }
  auto q_of = [&](double t) { return Eigen::VectorXd(shifted ? Eigen::VectorXd(t * c - (t0 / t) * r0) : Eigen::VectorXd(t * c)); };
  Eigen::VectorXd scaling = H.diagonal().cwiseMax(0).cwiseSqrt();
  if (!all_positive(scaling) || !o.jacobi_scaling) scaling.resize(0);
  Eigen::VectorXd start = st.x;
  nlp.bind(model, E, d, unbounded_limit, stop_index);
  app.Options()->SetIntegerValue("max_iter", o.max_newton_per_centering);  // the recentring's own
  tm_start.reset();
  bool centred = shifted;  // x0 is the exact centre of t0 on the shifted path
  int newton = 0;
  double kappa = o.kappa > 0 ? o.kappa : 10.0;
  // The predictor's first trial is grow * kappa: 16 at first, then doubled (up to 16) after an
  // accepted first trial and reset to 2 after a rejected one. Each trial costs three points
  // (block Cholesky factors and a gradient each), and the accepted kappa mostly stays within 2x
  // of the last: BRL family n = 5..20, 201..351 -> 111..189 points, the same Newton steps (+-1).
  constexpr double grow_max = 16.0, grow_min = 2.0;
  double grow = grow_max;
  const int max_outer = o.max_outer_iterations;
  Predictor pr;
  for (int k = 0; k < max_outer; ++k) {
    if (!(k == 0 && centred)) {
      newton = 0;
      // The fallback below switches the hint off for this centering only; the guard restores it.
      std::optional<PsdHint> hint_scope(std::in_place);
      bool retried = false;
      for (;;) {
        nlp.reset(q_of(st.t), start, scaling);
        const double ipopt_before = prof.ipopt;
        const bool first = !nlp.solved_before || !o.reuse_ipopt;
        {
          ScopedTimer tm(prof.ipopt);
          ++prof.ipopt_calls;
          // ReOptimizeTNLP needs the same TNLP object; with the same structure Ipopt keeps MUMPS'
          // instance and analysis.
          if (first) {
            app.Options()->SetStringValue("warm_start_same_structure", "no");
            app.OptimizeTNLP(&nlp);
          } else {
            app.Options()->SetStringValue("warm_start_same_structure", "yes");
            app.ReOptimizeTNLP(&nlp);
          }
          nlp.solved_before = true;
        }
        if (o.verbose)
          std::fprintf(stderr, "sdp:   ipopt %s %.3f ms, %d Newton steps\n", first ? "OptimizeTNLP" : "ReOptimizeTNLP",
                       1e3 * (prof.ipopt - ipopt_before), nlp.iterations);
        newton += nlp.iterations;
        // A centering that failed with the dense solver's hint (its shift of the roundoff rest
        // gave steps Ipopt's line search could not use: BoundedReal's discrete case near the
        // optimum, mostly the last centering) is first repeated with the hint from the last centre
        // on half the step in log t (t = sqrt(t_c t)); if that fails too, without the hint, with
        // Ipopt's own perturbations (pivoted LDL', the true inertia). Either fallback is this
        // centering's only: the next one takes the hint again (K is positive semidefinite by
        // construction at every point, so the hint's inertia stays right). Before, the hint stayed
        // off for the rest of the solve, and the hint-less repeat of a last centering at mu ~ 1e-9
        // could take 40 Newton steps with 2 factorisations each (bench/sdp/README.md).
        if (nlp.centred || nlp.unbounded || nlp.stopped_positive || dense_ma27_psd_block() == 0) break;
        if (!retried && !st.xs.empty() && st.ts.back() < st.t) {
          retried = true;
          st.t = std::sqrt(st.ts.back() * st.t);
          start = st.xs.back();
          continue;
        }
        set_dense_ma27_psd_block(0);
        ++prof.kkt_hint_fallbacks;
      }
      hint_scope.reset();
      st.newton += newton;
      ++st.outer;
      if (nlp.unbounded) {
        st.x = nlp.x;
        st.unbounded = true;
        return;
      }
      if (nlp.x.size() == m && model.evaluate(nlp.x)) st.x = nlp.x;
      if (nlp.stopped_positive) {
        st.positive = true;
        return;
      }
      centred = nlp.centred;
      st.xs.push_back(st.x);
      st.ts.push_back(st.t);
    }
    const double obj = c.dot(st.x);
    const double shift_gap = shifted ? t0 / (st.t * st.t) * std::abs(r0.dot(st.x)) : 0.0;
    st.shift_gap = shift_gap;
    if (o.verbose)
      std::fprintf(stderr, "sdp: outer %d mu=%.3e c'x=%.12g newton=%d kappa=%.3g shift=%.2e ipopt=%d\n", k, 1.0 / st.t,
                   obj, newton, kappa, shift_gap, static_cast<int>(nlp.ipopt_status));
    const double tol_abs = gap_tol * std::max(scale, std::abs(obj));
    if (k > 0 && theta / st.t <= tol_abs && shift_gap <= tol_abs) {
      st.converged = true;
      return;
    }
    // A centering that ends without reaching a centre (iteration limit, Ipopt error) means the
    // Newton steps no longer make progress (the Hessian is too ill-conditioned near the
    // optimum): stop the path at the last centre.
    if (!centred) {
      st.stalled = true;
      st.x = st.xs.size() >= 2 ? st.xs[st.xs.size() - 2] : st.x;
      st.t = st.ts.size() >= 2 ? st.ts[st.ts.size() - 2] : st.t;
      return;
    }
    if (stop_index >= 0 && st.x(stop_index) > 0) {
      st.positive = true;
      return;
    }
    // The next t: no further than the gap tolerance needs (a centering beyond it only costs
    // conditioning), by the predictor's longest acceptable step, else by the adaptive factor.
    const double t_goal = std::max(theta / tol_abs, shifted ? std::sqrt(t0 * std::abs(r0.dot(st.x)) / tol_abs) : 0.0) * 1.0001;
    const double k_cap = std::max(t_goal / st.t, 1.5);
    start = st.x;
    double t_new = 0.0;
    pr.ok = false;
    ScopedTimer tm_pred(prof.predictor);
    if (o.extrapolate && prepare_predictor(model, st.x, pr, H, g, prof)) {
      const Eigen::VectorXd rr = q_of(st.t) + g;
      const Eigen::VectorXd corr = pr.solve(rr);
      const Eigen::VectorXd tang = pr.solve(shifted ? Eigen::VectorXd(st.t * c + (t0 / st.t) * r0) : Eigen::VectorXd(st.t * c));
      // Second order: d2x/dmu2 = -H^-1 (2 t^3 c + D3phi[x', x']), x' = t tang.
      Eigen::VectorXd curv = Eigen::VectorXd::Zero(m);
      if (o.second_order) {
        Eigen::VectorXd d3;
        model.third_derivative(tang, d3);
        curv = pr.solve(2.0 * st.t * c + d3);
        if (!curv.allFinite()) curv.setZero();
      }
      double kk = std::min(std::min(kappa * grow, kappa_max), k_cap);
      const double kk_first = kk;
      for (int trial = 0; trial < 12; ++trial) {
        const double tn = kk * st.t;
        const double a = 1.0 - 1.0 / kk, b = 1.0 - 1.0 / std::sqrt(kk);
        // Second-order coefficient: mu-linear path (a^2/2), sqrt(mu)-linear path (2 b^2, the
        // behaviour of degenerate problems near the optimum), or none; the best proxy decrement.
        const double betas[3] = {0.5 * a * a, 2.0 * b * b, 0.0};
        double best = kInf;
        Eigen::VectorXd best_x;
        for (int ib = 0; ib < (o.second_order ? 3 : 1); ++ib) {
          const Eigen::VectorXd xp = st.x - corr - a * tang - betas[ib] * curv;
          ++prof.predictor_points;
          if (!model.evaluate(xp)) continue;
          if (stop_index >= 0 && xp(stop_index) > 0) {  // phase I: the predictor itself is feasible
            st.x = xp;
            st.positive = true;
            return;
          }
          model.gradient(g);
          const double lam2 = pr.norm2(q_of(tn) + g);
          if (o.verbose) std::fprintf(stderr, "sdp:   predictor kappa=%.3g beta=%.3g lambda^2=%.3g\n", kk, betas[ib], lam2);
          if (lam2 < best) best = lam2, best_x = xp;
        }
        if (best <= decrement2) {
          start = best_x;
          t_new = tn;
          kappa = kk;
          grow = kk == kk_first ? std::min(grow * 2.0, grow_max) : grow_min;
          break;
        }
        if (kk <= 1.5) break;
        kk = std::max(kk / 2.0, 1.5);
      }
    }
    if (t_new == 0.0) {
      // Without an acceptable predictor: the adaptive factor, from the work of the last centering.
      if (newton <= 2) kappa = std::min(kappa * 4, kappa_max);
      else if (newton <= 4) kappa = std::min(kappa * 2, kappa_max);
      else if (newton >= 8) kappa = std::max(kappa / 2, 3.0);
      t_new = st.t * std::min(kappa, k_cap);
    }
    st.t = t_new;
    // Jacobi scaling for the next centering: sqrt(diag H) at this centre (the predictor's).
    if (scaling.size() > 0) {
      if (pr.ok) {
        scaling = pr.D;
      } else if (model.evaluate(start)) {
        model.hessian(H);
        Eigen::VectorXd sc = H.diagonal().cwiseMax(0).cwiseSqrt();
        if (all_positive(sc)) scaling = sc;
      }
    }
  }
}

// A certified lower bound on c* = inf { c'y : y in the closure of the barrier's domain, E y = d }
// from a point x of the domain and a barrier weight tau > 0, for the theta-self-concordant barrier
// phi of `model` (Nesterov, Introductory Lectures on Convex Optimization, 2004, Theorem 4.2.7):
// with the Newton decrement lambda = ||tau c + grad phi(x)||*_x (the dual norm in the Hessian's
// metric, restricted to E y = 0),
//     lambda < 1   =>   c'x - c* <= (theta + (lambda + sqrt(theta)) lambda / (1 - lambda)) / tau.
// Unlike theta / tau it needs no converged centering: it holds at any point and weight. When
// lambda > kCertificateDecrement, up to kCertificateNewtonSteps Newton steps of tau c'x + phi(x)
// (damped by 1 / (1 + lambda) while lambda >= 1, so they stay inside) bring the point closer to the
// centre first. The bound is used only when lambda <= kCertificateDecrement (a margin for the
// roundoff of lambda); otherwise, and when the Hessian does not factorise (no shift: this is a
// certificate), `lower` is -infinity.
constexpr double kCertificateDecrement = 0.5;
constexpr int kCertificateNewtonSteps = 3;
struct GapCertificate {
  double lower = -kInf;  // the lower bound on c*
  double cx = kInf;      // c'x at the point it was computed at
  Eigen::VectorXd x;     // that point
  double lambda = kInf;  // the Newton decrement there
};
GapCertificate certified_gap(BarrierModel& model, const Eigen::SparseMatrix<double, Eigen::RowMajor>& E,
                             const Eigen::VectorXd& x0, double tau) {
  GapCertificate cert;
  if (!(tau > 0) || !std::isfinite(tau)) return cert;
  Eigen::VectorXd x = x0;
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  for (int step = 0;; ++step) {
    if (!model.evaluate(x)) return cert;
    model.hessian(H);
    model.gradient(g);
    const Eigen::VectorXd D = H.diagonal().cwiseMax(0).cwiseSqrt();
    if (!all_positive(D)) return cert;
    const Eigen::VectorXd Di = D.cwiseInverse();
    const Eigen::LLT<Eigen::MatrixXd> llt(Eigen::MatrixXd(Di.asDiagonal() * H * Di.asDiagonal()));
    if (llt.info() != Eigen::Success) return cert;
    const Eigen::VectorXd rs = Di.cwiseProduct(tau * model.c() + g);
    Eigen::VectorXd dy = llt.solve(rs);  // the scaled Newton step (negated), on E y = 0 below
    if (E.rows() > 0) {
      const Eigen::MatrixXd Es = Eigen::MatrixXd(E) * Di.asDiagonal();
      const Eigen::MatrixXd W = llt.solve(Eigen::MatrixXd(Es.transpose()));
      dy -= W * Eigen::MatrixXd(Es * W).completeOrthogonalDecomposition().solve(Eigen::VectorXd(Es * dy));
    }
    const double lam2 = rs.dot(dy);
    if (!std::isfinite(lam2)) return cert;
    cert.lambda = std::sqrt(std::max(lam2, 0.0));
    if (cert.lambda <= kCertificateDecrement) {
      const double theta = model.theta();
      cert.x = x;
      cert.cx = model.c().dot(x);
      cert.lower = cert.cx - (theta + (cert.lambda + std::sqrt(theta)) * cert.lambda / (1.0 - cert.lambda)) / tau;
      return cert;
    }
    if (step == kCertificateNewtonSteps) return cert;
    x -= (cert.lambda < 1.0 ? 1.0 : 1.0 / (1.0 + cert.lambda)) * Di.cwiseProduct(dy);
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
  const DenseMa27Counters kkt0 = dense_ma27_counters();
  auto count_kkt = [&] {  // this solve's share of the thread's counters
    const DenseMa27Counters k = dense_ma27_counters();
    r.profile.kkt_factorizations = static_cast<int>(k.factorizations - kkt0.factorizations);
    r.profile.kkt_factor = k.factor_seconds - kkt0.factor_seconds;
    r.profile.kkt_solve = k.solve_seconds - kkt0.solve_seconds;
    r.profile.kkt_shifted = static_cast<int>(k.shifted - kkt0.shifted);
    r.profile.kkt_floored_pivots = static_cast<int>(k.floored_pivots - kkt0.floored_pivots);
    r.profile.kkt_flops = k.flops - kkt0.flops;
  };
  std::optional<ScopedTimer> tm_setup(std::in_place, r.profile.setup);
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
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = make_ipopt(o);
  Eigen::VectorXd x = o.x0.size() == n ? o.x0 : Eigen::VectorXd::Zero(n);
  const bool eq_ok = E.rows() == 0 || (E * x - d).cwiseAbs().maxCoeff() <= 1e-12 * (1 + max_abs(d));
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };
  const bool phase1 = !(eq_ok && model.evaluate(x));
  // One TNLP for all paths of this solve, sized for the largest (phase I has the extra t).
  Ipopt::SmartPtr<CenteringNlp> nlp =
      new CenteringNlp(phase1 ? n + 1 : n, o.centering_decrease > 0 ? o.centering_decrease : 0.5, r.profile);
  // Without equality rows Ipopt's KKT matrix of every centering is W + delta_x I, W our barrier
  // Hessian (a Gram matrix: positive semidefinite by construction): the dense solver factorises it
  // by the pivoted Cholesky that reads roundoff pivots as such (dense_ma27.h's hint).
  const bool hint = o.linear_solver == SdpLinearSolver::dense && o.kkt_cholesky;
  PsdHint psd_hint(hint && E.rows() == 0 ? static_cast<int>(phase1 ? n + 1 : n) : 0);
  tm_setup.reset();
  if (phase1) {
    ScopedTimer tm_phase1(r.profile.phase1);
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
    Eigen::VectorXd x1(n + 1);
    x1 << x, -(worst + std::max(1.0, std::abs(worst)));
    for (;;) {
      Eigen::VectorXd xt;
      double tval = 0, bound = kInf, lambda = kInf;
      bool positive = false;
      {
        BarrierModel m1(p, r.lmi_margin, true, R, kInf);
        m1.set_c(c1);
        PathState st;
        st.x = x1;
        follow_path(m1, E1, d, o, *app, *nlp, gap_tol, kInf, n, st, r.profile);
        r.phase1_iterations += st.newton;
        r.ipopt_iterations += st.newton;
        xt = st.x;
        positive = st.positive;
        tval = st.x(n);
        // max t <= t(x) + gap, by the certificate of certified_gap at the returned point and at
        // every centre of the path (the returned point need not be a centre: an iteration limit,
        // a stalled centering; t + theta / tau is proved only at an exact centre): the smallest of
        // these bounds, infinite when none holds. The last centres of a stalled path may have a
        // Hessian that no longer factorises (the pendulum of Tan & Habib with P >= 1e-4 I: gamma
        // grows with the box, cond > 1e16 at mu ~ 1e-13), earlier ones certify. One Hessian and
        // one Cholesky factorisation per centre: at most what the path spent on them.
        if (!positive) {
          std::vector<std::pair<Eigen::VectorXd, double>> at{{st.x, st.t}};
          for (std::size_t k = 0; k < st.xs.size(); ++k) at.emplace_back(st.xs[k], st.ts[k]);
          for (const auto& [xc, tau] : at) {
            const GapCertificate c = certified_gap(m1, E1, xc, tau);
            lambda = std::min(lambda, c.lambda);
            if (-c.lower < bound) bound = -c.lower, tval = c.x(n);  // c = -e_t: max t <= -(lower bound on min -t)
          }
        }
      }
      if (positive) {
        x = xt.head(n);
        break;
      }
      r.phase1_bound = bound;
      const double box_use = xt.head(n).cwiseAbs().maxCoeff() / R;
      // With the box active the bound holds only within the box; it is accepted once a 1e3
      // larger box gives the same negative bound (it does not depend on the box then).
      const bool bound_settled = r.phase1_bound < -certify && prev_bound < -certify &&
                                 std::abs(r.phase1_bound - prev_bound) <= 1e-6 * std::max(1.0, std::abs(r.phase1_bound));
      if (box_use > 0.5 && R < R_max && !bound_settled) {
        prev_bound = r.phase1_bound;
        R = std::min(R * 1e3, R_max);
        continue;
      }
      r.x = xt.head(n);
      r.seconds = elapsed();
      std::ostringstream msg;
      if (r.phase1_bound < -certify) {
        r.status = SdpStatus::infeasible;
        msg << "infeasible: phase I max t <= " << r.phase1_bound << " < 0 (t = " << tval
            << "); within the box |x_i| <= " << R << ", max |x_i| / R = " << box_use;
      } else {
        r.status = SdpStatus::failed;
        msg << "phase I found no strictly feasible point and no certificate: t = " << tval;
        if (std::isfinite(r.phase1_bound)) msg << ", bound " << r.phase1_bound;
        else msg << ", no certified bound (Newton decrement " << lambda << " > " << kCertificateDecrement << ")";
      }
      r.message = msg.str();
      count_kkt();
      return r;
    }
  }

  // ---- phase II
  double cx0 = p.c().dot(x);
  const double ulimit = o.unbounded_limit > 0 ? o.unbounded_limit : 1e12 * std::max(1.0, std::abs(cx0));
  std::vector<Eigen::VectorXd> hist_x;  // the last iterates / centres
  std::vector<double> hist_mu;
  bool unbounded = false, converged = false;
  {
    PathState st;
    st.x = x;
    follow_path(model, E, d, o, *app, *nlp, gap_tol, ulimit, -1, st, r.profile);
    r.ipopt_iterations += st.newton;
    r.outer_iterations = st.outer;
    hist_x = st.xs;
    for (double t : st.ts) hist_mu.push_back(1.0 / t);
    r.mu = 1.0 / st.t;
    r.x = st.x;
    unbounded = st.unbounded;
    converged = st.converged;
    model.evaluate(st.x);
    r.gap_bound = model.theta() / st.t + st.shift_gap;
    r.dual_objective = r.mu * model.trace_S_F0() + p.c0();
  }
  if (hist_x.size() > 5) {
    hist_x.erase(hist_x.begin(), hist_x.end() - 5);
    hist_mu.erase(hist_mu.begin(), hist_mu.end() - 5);
  }
  r.path_x = hist_x;
  r.path_mu = hist_mu;
  if (p.maximizing()) r.dual_objective = -r.dual_objective;
  if (unbounded) {
    r.status = SdpStatus::unbounded;
    r.message = "unbounded: c'x = " + std::to_string(p.c().dot(r.x)) + " < -" + std::to_string(ulimit);
  } else {
    r.status = converged ? SdpStatus::solved : SdpStatus::solved_inaccurate;
  }
  // Attainment evidence from the last centres.
  std::optional<ScopedTimer> tm_verify(std::in_place, r.profile.verify);
  std::ostringstream ev;
  if (hist_x.size() >= 4) {
    const std::size_t K = hist_x.size();
    bool grow = true;
    for (std::size_t k = K - 3; k < K; ++k) grow = grow && hist_x[k].norm() > 1.1 * hist_x[k - 1].norm();
    if (grow) {
      r.optimum_not_attained = true;
      ev << "||x|| grows along the path: " << hist_x[K - 4].norm() << " -> " << hist_x[K - 1].norm() << "; ";
    }
    for (std::size_t b = 0; b < lmis.size(); ++b) {
      if (lmis[b].strictness != Strictness::strict) continue;
      auto lmin = [&](const Eigen::VectorXd& xx) {
        const Eigen::MatrixXd F = -p.evaluate(static_cast<int>(b), xx);
        return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(F, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() -
               r.lmi_margin[b];
      };
      const double l0 = lmin(hist_x[K - 4]), l1 = lmin(hist_x[K - 1]);
      const double alpha = std::log(l0 / l1) / std::log(hist_mu[K - 4] / hist_mu[K - 1]);
      if (l0 > 0 && l1 > 0 && alpha >= 0.3) {
        r.optimum_not_attained = true;
        ev << "strict LMI '" << lmis[b].name << "' becomes singular: lambda_min " << l0 << " -> " << l1
           << " ~ mu^" << alpha << "; ";
      }
    }
  }
  r.attainment_evidence = ev.str();
  r.objective_before_recentre = p.objective(r.x);
  tm_verify.reset();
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
      follow_path(mc, E, d, oc, *app, *nlp, gap_tol, kInf, -1, sc, r.profile);
      r.ipopt_iterations += sc.newton;
      if (model.evaluate(sc.x)) {
        r.x = sc.x;
        r.recentred = true;
      }
    }
  }

  // ---- independent verification of the returned point
  tm_verify.emplace(r.profile.verify);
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
  tm_verify.reset();
  r.seconds = elapsed();
  count_kkt();
  return r;
}

}  // namespace fdi::solvers

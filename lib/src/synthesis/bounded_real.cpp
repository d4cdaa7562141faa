#include "fdi/synthesis/bounded_real.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/poles.h"
#include "sdp_status.h"
#include "state_scaling.h"

namespace fdi {
namespace {

using namespace detail::lmi;  // LinearForm, Lmi, LmiProblem, SdpStatus, Strictness, Var

constexpr double kInf = std::numeric_limits<double>::infinity();

using detail::to_status;

BoundedRealLmi build(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, bool discrete) {
  const Index n = A.rows(), m = B.cols(), p = C.rows();
  BoundedRealLmi h;
  h.P = h.problem.add_symmetric(n, "P");
  h.gamma = h.problem.add_scalar("gamma");
  Lmi brl({n, m, p}, "BRL");
  if (discrete) {
    brl.add_congruence(0, h.P, A.transpose()).add_congruence(0, h.P, -1.0);
    brl.add_term(0, 1, A.transpose(), h.P, B).add_congruence(1, h.P, B.transpose());
  } else {
    brl.add_term(0, 0, h.P, A).add_term(0, 1, h.P, B);
  }
  brl.add_constant(2, 0, C).add_constant(2, 1, D);
  brl.add_scalar_term(1, 1, h.gamma, -Matrix::Identity(m, m));
  brl.add_scalar_term(2, 2, h.gamma, -Matrix::Identity(p, p));
  h.problem.add_lmi(brl, Strictness::strict);
  h.problem.add_lmi(Lmi({n}, "P>0").add_congruence(0, h.P, -1.0), Strictness::strict);
  h.problem.minimize(LinearForm().add(h.gamma, 1.0));
  return h;
}

void check(const StateSpace& sys, const char* who) {
  if (sys.is_descriptor())
    throw std::invalid_argument(std::string(who) + ": a descriptor system; standardize() it first");
  if (sys.num_inputs() == 0 || sys.num_outputs() == 0)
    throw std::invalid_argument(std::string(who) + ": the system has no inputs or no outputs");
}

// max sigma_max(G) over 0 (or z = 1), infinity (z = -1) and the pole frequencies: a lower bound
// of ||G||_inf (the starting value of the level-set method).
double lower_bound(const StateSpace& sys, const CVector& pol) {
  const FrequencyResponse G(sys);
  double lb = sys.D().size() ? sigma_max(CMatrix(sys.D().cast<Complex>())) : 0.0;
  auto at = [&](double w) {
    const double s = G.sigma_max(w);
    if (std::isfinite(s)) lb = std::max(lb, s);
  };
  at(0.0);
  if (sys.is_discrete()) at(3.14159265358979323846 / sys.ts());
  for (Index i = 0; i < pol.size(); ++i) {
    const Complex z = pol(i);
    at(sys.is_discrete() ? std::abs(std::arg(z)) / sys.ts() : std::abs(z));
  }
  return lb;
}

}  // namespace

BoundedRealLmi bounded_real_lmi(const StateSpace& sys) {
  check(sys, "bounded_real_lmi");
  if (sys.order() == 0) throw std::invalid_argument("bounded_real_lmi: the system has no states");
  return build(sys.A(), sys.B(), sys.C(), sys.D(), sys.is_discrete());
}

BoundedRealResult bounded_real_norm(const StateSpace& sys, const BoundedRealOptions& options) {
  check(sys, "bounded_real_norm");
  BoundedRealResult r;
  const Index n = sys.order();
  if (n == 0) {
    r.gamma = r.lower_bound = sys.D().size() ? sigma_max(CMatrix(sys.D().cast<Complex>())) : 0.0;
    r.status = Status::solved;
    r.message = "no states: ||G||_inf = sigma_max(D)";
    return r;
  }
  const Poles pol = poles(sys);
  if (!usable(pol.status)) {
    r.status = Status::failed;
    r.message = "the eigenvalues of A did not converge";
    return r;
  }
  if (!is_stable(pol, sys.is_discrete())) {
    r.gamma = kInf;
    r.status = Status::infeasible;
    r.message = "the system is not stable: ||G||_inf is infinite and the BRL LMI has no solution";
    return r;
  }
  r.lower_bound = lower_bound(sys, pol.finite);
  if (!(r.lower_bound > 0.0)) {
    // G vanishes at every sampled point: G = 0 (a non-zero rational G is non-zero almost
    // everywhere). The LMI infimum gamma = 0 is not attained; nothing to solve.
    r.gamma = 0.0;
    r.P = Matrix::Zero(n, n);
    r.status = Status::solved;
    r.message = "G is zero at all sampled frequencies: ||G||_inf = 0";
    return r;
  }
  const double s = options.normalise ? r.lower_bound : 1.0;
  r.state_scaling = options.balance ? detail::balance_states(sys.A(), sys.B(), sys.C()) : Vector::Ones(n);
  const Vector& t = r.state_scaling;
  const Matrix A = t.asDiagonal() * sys.A() * t.cwiseInverse().asDiagonal();
  const Matrix B = t.asDiagonal() * sys.B();
  const Matrix C = sys.C() * t.cwiseInverse().asDiagonal() / s;
  const Matrix D = sys.D() / s;
  const BoundedRealLmi h = build(A, B, C, D, sys.is_discrete());
  solvers::SdpOptions so = options.sdp;
  if (!(so.gap_tolerance > 0)) so.gap_tolerance = 1e-9;
  r.sdp = solvers::solve_sdp(h.problem, so);
  r.status = to_status(r.sdp.status);
  std::ostringstream msg;
  if (r.sdp.x.size() == h.problem.num_scalars() && usable(r.status)) {
    r.gamma = s * r.sdp.objective;
    const Matrix Pt = h.problem.value(h.P, r.sdp.x);
    r.P = s * t.asDiagonal() * Pt * t.asDiagonal();
    msg << "||G||_inf = " << r.gamma << " by the BRL LMI (normalised by " << s << "); solver: " << r.sdp.message;
  } else {
    r.gamma = r.status == Status::infeasible ? kInf : std::numeric_limits<double>::quiet_NaN();
    msg << "the BRL LMI was not solved: " << r.sdp.message;
  }
  r.message = msg.str();
  return r;
}

}  // namespace fdi

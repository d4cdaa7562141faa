// SDP / LMI solver: a log-det barrier path-following method whose centering problems are solved
// by Ipopt (TNLP with exact first and second derivatives).
//
// Computes  min c'x  s.t.  F_b(x) + delta_b I <= 0 (LMIs of an LmiProblem), a'x <= b, lo <= x <= hi,
// E x = d, where delta_b is the margin of a strict LMI. For a decreasing sequence mu_k it minimises
//     phi_mu(x) = c'x / mu - sum_b log det(-F_b(x) - delta_b I) - sum_k log(b_k - a_k'x)
// subject to E x = d (unconstrained NLPs but for the equalities), each warm-started from the
// previous centre; on the central path the duality gap is exactly mu * theta, theta = sum of the
// block sizes + number of scalar inequalities (Nesterov & Nemirovskii 1994; Boyd & Vandenberghe,
// Convex Optimization, 11.6). Same problem class as CSDP, SDPA, DSDP (primal-dual methods).
//
// Method and why (measured on the BRL observer family of ../shared/reference/brl and seed 004;
// the figures are in bench/sdp/README.md):
//  - Formulation: the log-det barrier centering problems, Ipopt as the damped-Newton engine. Ipopt
//    is only given unconstrained problems (plus linear equalities), its own barrier is unused, so
//    the inner Newton steps are exactly the barrier Newton steps. A Cholesky-factor formulation
//    (F = -L L' as equalities, Ipopt's barrier on diag L) is non-convex (SDP_NOTES.md); not used.
//  - Inner stopping: Ipopt's absolute `tol` does not fit (the gradient scales like 1/mu). An
//    inner solve stops in intermediate_callback after a full Newton step (alpha = 1) whose
//    decrease of phi_mu was below `centering_decrease` (~ lambda^2 / 2, lambda the Newton
//    decrement: an affine-invariant test), i.e. at an approximate centre.
//  - mu update: mu <- mu / kappa with kappa adapted to the number of Newton steps the last
//    centering took, and a predictor: the new start is extrapolated along the path (linear in mu)
//    when that point is strictly inside.
//  - eval_f returns false outside the domain (a Cholesky of -F_b fails): Ipopt backtracks.
//  - Scaling: Ipopt's user-scaling with x_scaling = sqrt(diag H) (Jacobi) at each centering
//    start; Ipopt's gradient-based NLP scaling is off. The barrier and the Newton steps are
//    invariant under a change of coordinates and congruences of the blocks, so scaling only
//    matters for the conditioning of Ipopt's linear algebra and its regularisation.
//  - Hessian H_ij = tr(S F_i S F_j), S = (-F)^-1, assembled from the term structure of the
//    LmiProblem (U'XV + V'X'U per term): O(N^2 (k + l)) products per pair of terms and O(1) per
//    entry, i.e. O(n^4) for P A + A'P instead of O(n^6); scalar terms by S M S. The dense
//    m x m Hessian is factorised by Ipopt (MUMPS), m^3/3 flops per Newton step, which dominates
//    for large problems exactly as the Schur complement does in CSDP.
//  - Phase I (no strictly feasible start given): max t s.t. F_b(x) + t I <= 0 with |x_i| <= R
//    (the box as barrier terms: without it the phase-I problem can be unbounded), by the same
//    path following, stopped at the first centre with t > 0. If the phase-I optimum is < 0,
//    certified by its dual bound t + mu theta < 0, the problem is reported infeasible with the
//    certificate value (within the box, whose multipliers are reported in the message).
//  - Unbounded: c'x below -unbounded_limit along the path.
//  - Optimum not attained (P -> singular, x -> infinity): the path is followed with the margins
//    and, on request, a second stage recentres at c'x <= (1 + recentre_slack) opt: the analytic
//    centre of the near-optimal slice, which keeps the blocks as far from singular as the slack
//    allows. Evidence: the growth of ||x|| along the last outer iterations and the decay of the
//    smallest eigenvalue of each strict block; see SdpResult::optimum_not_attained.
// Cost: per Newton step, the block Cholesky factors and inverses (sum N_b^3), the Hessian
// (O(m^2) + products) and one dense factorisation of order m (Ipopt/MUMPS). Expect about 1e-8
// relative accuracy in the objective: the barrier Hessian reaches cond 1e16.. near the optimum.
// Every returned point is re-checked by a symmetric eigenvalue solver (Eigen's
// SelfAdjointEigenSolver on F_b(x) assembled from LmiProblem::evaluate), independent of the
// Cholesky-based barrier.
#pragma once

#include <Eigen/Dense>

#include <string>
#include <utility>
#include <vector>

#include "fdi/solvers/lmi_problem.h"

namespace fdi::solvers {

enum class SdpStatus {
  solved,             // strictly feasible point, duality-gap bound below the tolerance
  solved_inaccurate,  // strictly feasible point, but the gap tolerance was not reached
  infeasible,         // phase I certified max t < 0 (see SdpResult::phase1_bound)
  unbounded,          // the objective went below -unbounded_limit along the path
  failed              // no feasible point and no certificate (numerical failure)
};
const char* to_string(SdpStatus s);

struct SdpOptions {
  // Stop when mu * theta <= gap_tolerance * max(1, |c'x|) (a bound on the relative duality gap).
  // <= 0: 1e-8.
  double gap_tolerance = 0.0;
  // Margin delta of a strict LMI given without one (F < 0 is imposed as F <= -delta I).
  // <= 0: none. The barrier's iterates are interior, so a strict LMI is met by the returned point
  // itself; it is certified by lambda_min(-F_b(x)) >= 100 eps ||F_b(x)|| (detectably negative).
  // A default margin proportional to the data (tried: 1e4 eps max ||F_i||) moved the optimum of
  // the badly scaled BRL test (entries 1e-6..1e6) from 12.8 to 49.5: margins are in the units of
  // the LMI and are for the user to choose (e.g. P >= eps I via LmiProblem::add_lmi's margin).
  double strict_margin = 0.0;
  // Inner stop: decrease of phi_mu over a full Newton step (~ lambda^2/2). <= 0: 0.5 (BRL family:
  // 0.05 / 0.2 / 0.5 took 99 / 104 / 58 Newton steps at n = 10, 106 / 118 / 103 at n = 20).
  double centering_decrease = 0.0;
  // Initial factor mu_{k+1} = mu_k / kappa; adapted between kappa_min = 3 and kappa_max.
  // <= 0: 10 and 1000.
  double kappa = 0.0;
  double kappa_max = 0.0;
  int max_outer_iterations = 80;
  int max_newton_per_centering = 40;  // Ipopt max_iter of one centering
  // Phase-I box |x_i| <= R. <= 0: 100 * max(1, ||x0||_inf), enlarged by 1e3 (up to 1e12 times)
  // while phase I ends with the box active (a large box put the phase-II start of seed 004 at
  // gamma ~ 1e6, where the path stalled; the small box starts it at gamma ~ 3).
  double phase1_box = 0.0;
  // Unbounded when c'x < -unbounded_limit. <= 0: 1e12 * max(1, |c'x_start|).
  double unbounded_limit = 0.0;
  // Second stage: analytic centre of {feasible, c'x <= opt + recentre_slack * max(|opt|, 1e-300)}.
  bool recentre = false;
  double recentre_slack = 1e-6;
  // A strictly feasible start (size num_scalars()); empty: phase I from 0 (or from x0 if given).
  Eigen::VectorXd x0;
  bool extrapolate = true;      // predictor along the path
  bool jacobi_scaling = true;   // Ipopt user-scaling by sqrt(diag H)
  int ipopt_print_level = 0;    // Ipopt's print_level (0: silent)
  // Extra Ipopt options (name, value), applied last; a value that parses as a number is set as
  // a numeric (or integer) option, otherwise as a string. For experiments; not needed normally.
  std::vector<std::pair<std::string, std::string>> ipopt_options;
  bool verbose = false;         // one line per outer iteration on stderr
};

struct SdpResult {
  SdpStatus status = SdpStatus::failed;
  std::string message;
  Eigen::VectorXd x;         // the returned point (empty if none)
  double objective = 0.0;    // objective at x in the user's sense (minimised or maximised)
  // Smallest eigenvalue of -F_b(x) for each LMI (> 0: strictly feasible), recomputed by an
  // eigenvalue solver from LmiProblem::evaluate; lmi_margin[b] is the margin that was imposed.
  std::vector<double> lmi_min_eig;
  std::vector<double> lmi_margin;
  // Every strict LMI has lambda_min(-F_b(x)) >= margin + 100 eps ||F_b(x)|| (detectably strict).
  // False is common at the optimum of a strict problem (an infimum): the message says which LMI.
  bool strict_certified = true;
  double min_inequality_slack = 0.0;  // min over a'x <= b and the bounds of b - a'x (inf if none)
  double equality_residual = 0.0;     // ||E x - d||_inf
  double gap_bound = 0.0;       // mu * theta at the last centre (duality-gap estimate)
  // Dual value tr(Z F_0) of Z_b = mu S_b: a lower bound (objective - mu theta) on the exact central
  // path only; at the approximate centre returned it is off by x'r, r = c + mu grad phi (the
  // centering residual), which can be large when ||x|| is (gains -> infinity). Diagnostic only.
  double dual_objective = 0.0;
  double mu = 0.0;
  int outer_iterations = 0;     // centerings of phase II
  int ipopt_iterations = 0;     // Newton steps, all phases
  int phase1_iterations = 0;    // Newton steps of phase I
  double phase1_bound = 0.0;    // phase I: upper bound on max t (certificate when < 0)
  double seconds = 0.0;
  // Evidence that the optimum is approached only as x -> infinity or as a strict block becomes
  // singular: set when ||x|| grew by more than 10% on each of the last 3 outer iterations or the
  // smallest eigenvalue (above its margin) of a strict block decayed like mu^alpha, alpha >= 0.3,
  // over them. LIMITATION: every strict block that is active at the optimum is listed, including
  // the one that carries the objective (the BRL block of min gamma), for which this only says
  // that the strict infimum is not attained; a P > 0 block listed here is the warning that
  // matters (P -> singular, gains -> infinity): read attainment_evidence, and use a margin or
  // `recentre` (BRL family n = 5: lambda_min(P) 5.8e-9 at the path's end, 9.2e-7 recentred at
  // slack 1e-6).
  bool optimum_not_attained = false;
  std::string attainment_evidence;
  double objective_before_recentre = 0.0;  // the path's optimum when recentre is on
};

SdpResult solve_sdp(const LmiProblem& problem, const SdpOptions& options = {});

// The barrier phi(x) = -sum log det(-F_b(x)) - sum log(b - a'x) of the problem (no margins, no
// objective term) with its gradient and Hessian as the solver forms them (for derivative checks).
struct BarrierValue {
  bool inside = false;
  double value = 0.0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
};
BarrierValue evaluate_barrier(const LmiProblem& problem, const Eigen::VectorXd& x);

}  // namespace fdi::solvers

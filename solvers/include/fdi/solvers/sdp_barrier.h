// SDP / LMI solver: a log-det barrier path-following method whose centering problems are solved
// by Ipopt (TNLP with exact first and second derivatives).
//
// Computes  min c'x  s.t.  F_b(x) + delta_b I <= 0 (LMIs of an LmiProblem), a'x <= b, lo <= x <= hi,
// E x = d, where delta_b is the margin of a strict LMI. For a decreasing sequence mu_k it minimises
//     phi_mu(x) = c'x / mu - sum_b log det(-F_b(x) - delta_b I) - sum_k log(b_k - a_k'x)
// subject to E x = d (unconstrained NLPs but for the equalities), each warm-started from a
// predicted point of the path; on the central path the duality gap is exactly mu * theta,
// theta = sum of the block sizes + number of scalar inequalities (Nesterov & Nemirovskii 1994;
// Boyd & Vandenberghe, Convex Optimization, 11.6). Same problem class as CSDP, SDPA, DSDP
// (primal-dual methods).
//
// Method and why (measured on the BRL observer family of bench/sdp/brl_family.py and the pendulum of Tan & Habib;
// the figures are in bench/sdp/README.md):
//  - Formulation: the log-det barrier centering problems, Ipopt as the damped-Newton engine. Ipopt
//    is only given unconstrained problems (plus linear equalities), its own barrier is unused, so
//    the inner Newton steps are exactly the barrier Newton steps. Tried and dropped (measured):
//    one Ipopt solve of a conic NLP whose positivity Ipopt's own barrier handles, with the LMI as
//    det(-F)^(1/N) >= 0 (concave: one scalar per block) or as its LDL' pivots d_k >= 0 (each
//    concave, Benson & Vanderbei 2003): both jammed at the cone boundary (Ipopt's fraction-to-
//    the-boundary rule sees the slacks, not the cone, so its steps leave the cone and are halved)
//    and took 80..200 iterations at n = 5..10, against 20..40 for the path below. A Cholesky-factor
//    formulation (F = -L L' as equalities) is non-convex.
//  - Path: a shifted central path that starts at the given point (phase-I output or x0): with
//    g0 = grad phi(x0) and t0 the least-squares weight, the centre of weight t minimises
//    (t c - (t0/t) r0)'x + phi(x), r0 = t0 c + g0; x0 is its exact centre at t0 and the shift fades
//    like mu. This removed the first centering, 20..25 Newton steps from a phase-I point near the
//    boundary whose plain central point lies far away.
//  - Predictor: at each centre the path is extrapolated to t' = kappa t with its exact tangent and
//    curvature (dx/dmu = H^-1 (t^2 c + t0 r0); d2x/dmu2 from the third derivative of the barrier,
//    2 A*(S A(v) S A(v) S), O(N^3) per block), with the curvature coefficient of a mu-linear or a
//    sqrt(mu)-linear path (degenerate problems behave like sqrt(mu) near the optimum), and kappa
//    is the largest acceptable step: strictly inside, and its residual for t' in the metric of the
//    Hessian at the centre (one dense Cholesky factorisation per centering, ours) at most
//    `predictor_decrement`. Ipopt then corrects in 1..3 Newton steps (BRL family: 20..35 Newton
//    steps in all against 50..106 with the plain kappa rule and linear extrapolation).
//  - Inner stopping: Ipopt's absolute `tol` does not fit (the gradient scales like 1/mu). An
//    inner solve stops in intermediate_callback after a full Newton step (alpha = 1) whose
//    decrease of phi_mu was below `centering_decrease` (~ lambda^2 / 2, lambda the Newton
//    decrement: an affine-invariant test), i.e. at an approximate centre.
//  - One IpoptApplication and one TNLP per solve, re-solved with ReOptimizeTNLP and
//    warm_start_same_structure (Ipopt keeps its structures, MUMPS its instance and analysis;
//    n = 20: 7.2 ms -> 1.8 ms per call). Phase I has one unknown more (t): the TNLP is sized for
//    it and pads the other paths with a dummy unknown, so only the first centering of a solve is
//    an OptimizeTNLP (n = 5: 1.2 ms against 0.8 ms). The unknowns are scaled inside the TNLP
//    (y = D x, D = sqrt(diag H) at the start of each centering; Ipopt's scaling off), so that the
//    scaling can follow the path while the TNLP stays the same. MUMPS' workspace margin is 10 %
//    (Ipopt's 1000 % made the allocation the largest cost of small problems).
//  - eval_f returns false outside the domain (a Cholesky of -F_b fails): Ipopt backtracks.
//  - Hessian H_ij = tr(S F_i S F_j), S = (-F)^-1, assembled from the term structure of the
//    LmiProblem (U'XV + V'X'U per term): O(N^2 (k + l)) products per pair of terms and O(1) per
//    entry, i.e. O(n^4) for P A + A'P instead of O(n^6); scalar terms by S M S. The dense
//    m x m Hessian is factorised inside Ipopt, by default by the project's dense LDL' behind
//    Ipopt's MA27 interface (dense_ma27.h; SdpOptions::linear_solver: MUMPS on request),
//    m^3/3 flops per Newton step, which dominates
//    for large problems exactly as the Schur complement does in CSDP.
//  - Phase I (no strictly feasible start given): max t s.t. F_b(x) + t I <= 0 with |x_i| <= R
//    (the box as barrier terms: without it the phase-I problem can be unbounded), by the same
//    path following, stopped at the first point (centre or predicted point) with t > 0. Otherwise
//    the problem is reported infeasible only with a certified bound max t <= t(x) + (theta +
//    (lambda + sqrt theta) lambda / (1 - lambda)) mu < 0 (Nesterov 2004, Theorem 4.2.7; lambda
//    the Newton decrement of the unshifted path at x, <= 1/2), the smallest over the returned point
//    and every centre of the path (t + mu theta is proved only at an exact centre). The bound holds
//    within the box: while the box is active (max |x_i| > R / 2) R grows by 1e3 until two boxes
//    give the same negative bound or R reaches SdpOptions::phase1_box (R and max |x_i| / R are in
//    the message). Without a certified negative bound the status is failed ("no certified bound").
//  - Unbounded: c'x below -unbounded_limit along the path.
//  - Optimum not attained (P -> singular, x -> infinity): the path is followed with the margins
//    and, on request, a second stage recentres at c'x <= (1 + recentre_slack) opt: the analytic
//    centre of the near-optimal slice, which keeps the blocks as far from singular as the slack
//    allows. Evidence: the growth of ||x|| along the last outer iterations and the decay of the
//    smallest eigenvalue of each strict block; see SdpResult::optimum_not_attained.
// Cost: per Newton step, the block Cholesky factors and inverses (sum N_b^3), the Hessian
// (O(m^2) + products) and one dense factorisation of order m (inside Ipopt); per centering one more
// dense Cholesky factorisation (Eigen) for the predictor. For small problems Ipopt's fixed costs
// dominate (SdpProfile; BRL n = 5, m = 26: ~0.4 ms per call and ~0.4 ms per Newton step, of which
// MUMPS 5.5's per-call bookkeeping, its analysis/factorisation/solve drivers and Ipopt's option
// reading and getrusage timing are most; our callbacks are ~5%).
// Expect about 1e-8 relative accuracy in the objective: the barrier Hessian reaches cond 1e16..
// near the optimum. Every returned point is re-checked by a symmetric eigenvalue solver (Eigen's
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

// The factorisation of Ipopt's KKT matrix (the dense barrier Hessian, plus equality rows).
enum class SdpLinearSolver {
  dense,  // a dense LDL' (Eigen, diagonal pivoting, inertia from D) behind Ipopt's MA27
          // interface (fdi/solvers/dense_ma27.h); Ipopt's linear_solver ma27
  mumps   // Ipopt's MUMPS 5.5 (its symbolic analysis at every Ipopt call)
};

struct SdpOptions {
  // Stop at a centre with mu * theta <= gap_tolerance * max(objective_scale, |c'x|) (a bound on
  // the relative duality gap; on the shifted path also the shift's term, see Method). <= 0: 1e-8.
  double gap_tolerance = 0.0;
  // The scale below which the objective counts as small in the gap test. <= 0: 1 (the usual
  // absolute floor of CSDP/SDPA). A problem whose optimum is known to be much smaller than 1
  // (e.g. a gain of 1e-2) passes a smaller scale to get a relative test.
  double objective_scale = 0.0;
  // Margin delta of a strict LMI given without one (F < 0 is imposed as F <= -delta I).
  // <= 0: none. The barrier's iterates are interior, so a strict LMI is met by the returned point
  // itself; it is certified by lambda_min(-F_b(x)) >= 100 eps ||F_b(x)|| (detectably negative).
  // A default margin proportional to the data (tried: 1e4 eps max ||F_i||) moved the optimum of
  // the badly scaled BRL test (entries 1e-6..1e6) from 12.8 to 49.5: margins are in the units of
  // the LMI and are for the user to choose (e.g. P >= eps I via LmiProblem::add_lmi's margin).
  double strict_margin = 0.0;
  // Inner stop: decrease of phi_mu over a full Newton step (~ lambda^2/2). <= 0: 0.5.
  double centering_decrease = 0.0;
  // mu_{k+1} = mu_k / kappa: from the predictor (the largest acceptable step, at most 16 times
  // the last and at most kappa_max), or, when no predicted point is acceptable, adapted between 3
  // and kappa_max from the Newton steps of the last centering, starting at kappa.
  // <= 0: 10 and 1e4.
  double kappa = 0.0;
  double kappa_max = 0.0;
  int max_outer_iterations = 80;
  int max_newton_per_centering = 40;  // Ipopt max_iter of one centering
  // Phase-I box |x_i| <= R. <= 0: 100 * max(1, ||x0||_inf), enlarged by 1e3 (up to 1e12 times)
  // while phase I ends with the box active (a large box put the phase-II start of the pendulum at
  // gamma ~ 1e6, where the path stalled; the small box starts it at gamma ~ 3).
  double phase1_box = 0.0;
  // Unbounded when c'x < -unbounded_limit. <= 0: 1e12 * max(1, |c'x_start|).
  double unbounded_limit = 0.0;
  // Second stage: analytic centre of {feasible, c'x <= opt + recentre_slack * max(|opt|, 1e-300)}.
  bool recentre = false;
  double recentre_slack = 1e-6;
  // A strictly feasible start (size num_scalars()); empty: phase I from 0 (or from x0 if given).
  Eigen::VectorXd x0;
  // The path-following rules (Method); each can be switched off to measure what it buys.
  bool extrapolate = true;      // predictor (tangent and curvature of the path)
  bool second_order = true;     // the curvature term of the predictor
  bool shifted_start = true;    // the path starts at the given point (no initial centering)
  // Predictor acceptance: the residual of the predicted point for the new t, in the metric of the
  // Hessian at the last centre (a proxy of the Newton decrement there), at most this. <= 0: 3.
  double predictor_decrement = 0.0;
  bool reuse_ipopt = true;      // the same TNLP re-solved with ReOptimizeTNLP between centerings
  bool jacobi_scaling = true;   // unknowns scaled by sqrt(diag H) at the start of each centering
  // Default dense: BRL family n = 40, ratio to CSDP 0.71-0.81 with MUMPS, 0.39-0.41 dense
  // (bench/sdp/README.md).
  SdpLinearSolver linear_solver = SdpLinearSolver::dense;
  // linear_solver dense, no equality rows: Ipopt's KKT matrix (the barrier Hessian) by the
  // blocked pivoted Cholesky of dense_ma27.h's structure hint (roundoff pivots are not read as a
  // wrong inertia: one factorisation per Newton step); false: by the pivoted LDL' (Ipopt then
  // refactorises with a perturbation, 1.5-1.7 per step near the optimum). A centering that fails
  // with the hint is repeated with it from the last centre on half the step in log t, then without
  // it; the next centering takes the hint again.
  bool kkt_cholesky = true;
  int ipopt_print_level = 0;    // Ipopt's print_level (0: silent)
  // Extra Ipopt options (name, value), applied last; a value that parses as a number is set as
  // a numeric (or integer) option, otherwise as a string. For experiments; not needed normally.
  std::vector<std::pair<std::string, std::string>> ipopt_options;
  bool verbose = false;         // one line per outer iteration on stderr
};

// Where the time of a solve went (steady_clock, seconds) and how often the expensive parts ran:
// for the benchmark (bench/sdp) and for tuning. ipopt includes the callbacks (evaluate, gradient,
// hessian); ipopt - evaluate - gradient - hessian is Ipopt's own cost (its linear algebra, MUMPS).
struct SdpProfile {
  double setup = 0.0;      // barrier models, equality rows, the Ipopt application
  double ipopt = 0.0;      // inside OptimizeTNLP / ReOptimizeTNLP
  double evaluate = 0.0;   // F_b(x), block Cholesky factors, phi (in the callbacks)
  double gradient = 0.0;   // S_b = (-F_b)^-1 and grad phi (in the callbacks)
  double hessian = 0.0;    // Hessian assembly and its copy into Ipopt's triplets (callbacks)
  double predictor = 0.0;  // Hessian, dense Cholesky, tangent, curvature, trial points
  double phase1 = 0.0;     // all of phase I (included in the figures above)
  double verify = 0.0;     // the independent eigenvalue check and the attainment evidence
  int ipopt_calls = 0;     // centerings handed to Ipopt
  int evaluations = 0;     // points evaluated in the callbacks (Newton steps + backtracking)
  int hessians = 0;        // Hessians assembled in the callbacks
  int predictor_points = 0;  // trial points of the predictor (each: block Cholesky and gradient)
  int predictor_factorizations = 0;  // dense Cholesky factorisations of the predictor (Eigen)
  // The KKT factorisations inside Ipopt and their time, and the time of the solves with them
  // (all included in `ipopt`; linear_solver dense only: 0 with MUMPS).
  int kkt_factorizations = 0;
  double kkt_factor = 0.0;
  double kkt_solve = 0.0;
  // SdpOptions::kkt_cholesky: factorisations whose roundoff rest was shifted, pivots floored
  // after that (dense_ma27.h's hint).
  int kkt_shifted = 0;
  int kkt_floored_pivots = 0;
  int kkt_hint_fallbacks = 0;  // centerings repeated without the hint (that centering only)
  double kkt_flops = 0.0;      // of the KKT factorisations (kkt_flops / kkt_factor: the rate)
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
  double gap_bound = 0.0;       // mu * theta (+ the shift term) at the last centre (duality-gap estimate)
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
  SdpProfile profile;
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
  bool recentred = false;                   // x is the second stage's analytic centre
  // The last centres of phase II (up to 5, oldest first) and their barrier parameters mu: for
  // callers that judge attainment per variable (e.g. lambda_min of a matrix variable against mu).
  std::vector<Eigen::VectorXd> path_x;
  std::vector<double> path_mu;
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

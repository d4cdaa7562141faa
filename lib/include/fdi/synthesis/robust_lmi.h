// Robust observer-based fault detection filter over the parameter box by LMIs: the reference-model
// H-infinity design of Zhong, Ding, Lam & Wang, "An LMI approach to design robust fault detection
// filter for uncertain LTI systems", Automatica 39 (2003), with the uncertainty as the vertices of
// the model's parameter box (polytopic, common Lyapunov matrix).
//
// Plant at a point p of the box (a standard state-space model file, v = [u; d; w; f]):
//     x' = A(p) x + B(p) v,   y = C(p) x + D(p) v            (x[k+1] in discrete time)
// Filter on the nominal matrices A0, B0 = [Bu0 ...], C0, D0 = [Du0 ...], gains L (n x ny), V (q x ny):
//     xh' = A0 xh + Bu0 u + L (y - C0 xh - Du0 u),   r = V (y - C0 xh - Du0 u).
// With e = x - xh, dA = A(p) - A0, dC = C(p) - C0, Bt = B(p) - [Bu0 0 0 0], Dt = D(p) - [Du0 0 0 0]
// and the static reference r_ref = Mr f (q x nf):
//     x' = A x + B v,   e' = (dA - L dC) x + (A0 - L C0) e + (Bt - L Dt) v,
//     r - Mr f = V dC x + V C0 e + (V Dt - [0 0 0 Mr]) v.
// The design minimises gamma subject to the Bounded Real Lemma LMI of this system at every vertex
// of the box with one block-diagonal Lyapunov matrix P = diag(P1, P2) > 0 and the change of
// variables Y = P2 L (Boyd, El Ghaoui, Feron & Balakrishnan, "Linear Matrix Inequalities in System
// and Control Theory", SIAM 1994, sec. 2.7.3 and 5.2):
//   continuous  [ He(P Acl)  P Bcl  Ccl' ; *  -gamma I  Dcl' ; *  *  -gamma I ] < 0,
//   discrete    [ -P  P Acl  P Bcl  0 ; *  -P  0  Ccl' ; *  *  -gamma I  Dcl' ; *  *  *  -gamma I ] < 0,
// with P Acl = [P1 A, 0; P2 dA - Y dC, P2 A0 - Y C0], P Bcl = [P1 B; P2 Bt - Y Dt], Ccl = [V dC, V C0]:
// linear in (P1, P2, Y, V, gamma). When no vertex changes A or C (dA = dC = 0) the plant state
// reaches neither e nor r and is left out (exact; the plant may then be unstable). Otherwise the
// plant must be stable at every point of the box with one Lyapunov matrix for all vertices
// (P1 A + A' P1 < 0 at the vertices; plant_common_lyapunov checks it first and, when it certifies
// that none exists, the design is infeasible at every gamma without solving the filter's SDP).
//
// Why the vertices suffice: at fixed decision variables the LMI is an affine function of
// (A, B, C, D), whose entries are multi-affine in the box coordinates (below), so it is
// multi-affine there too; a multi-affine function on a box is the convex combination of its
// values at the 2^k corners with the multilinear interpolation weights (>= 0, summing to 1), so
// F < 0 at the corners gives F < 0 everywhere, and ||(u, d, w, f) -> r - Mr f||_inf < gamma for
// every p in the box (a fortiori ||(u, d, w) -> r||_inf < gamma). gamma_guaranteed is the
// objective at the returned point, checked strictly feasible: a bound whatever the solver's accuracy.
//
// The box coordinates (parameter_polytope): every entry of A, B, C, D is classified
//  - constant: no uncertain parameter reaches it (through derived parameters too);
//  - multi-affine in the uncertain parameters it depends on (s <= 12 of them): it equals the
//    multilinear interpolation of its values at the 2^s corners of their box at
//    PolytopeOptions::interior_points seeded random interior points, to 1e3 eps times the largest
//    of those values (a test at random points, not a proof: a rational non-multi-affine entry
//    differs from its interpolation almost everywhere, so it is detected with probability 1);
//  - otherwise (e.g. cF/m): the entry becomes a box coordinate theta_e of its own with the
//    bounds [lo, hi] of the interval evaluation of its expression over the box (known parameters
//    as points, uncertain ones as [min, max], derived ones by interval evaluation in their
//    order: Expression::evaluate_interval, outward-rounded, so the enclosure is sound). The
//    matrices are then affine in each theta_e and multi-affine in the other coordinates, and
//    (p, theta(p)) lies in the extended box for every p: sound, conservative by the dependence
//    the theta_e lose. Such entries are first reduced to a basis: one that is an affine
//    combination of 1 and the basis entries before it (least squares at 2T + 8 seeded points of
//    the box, relative residual <= 1e-9; like the multi-affinity test a test at random points) is
//    kept as that combination (the vehicle's cF/(m v), (cF + cR)/m, ... span cF/m, cR/m and 1/m:
//    17 entries, 3 coordinates), so the matrices stay affine in the basis coordinates.
// The vertices are the corners of the extended box: the uncertain parameters that some
// multi-affine entry uses (others at their nominal values) and the theta_e. Their number 2^k is
// capped by PolytopeOptions::max_vertices (InputError naming the model file and the counts).
//
// Reference: Mr given, or (default) the DC gain of the nominal plant's fault map y <- f (the
// fault map at DC of the nominal filter L = 0, V = I), rows = outputs. A static Mr cannot be
// followed at high frequency where the filter's fault response tends to V Df: for faults with
// Df = 0 (actuators) gamma >= ||Mr||_2 then, and gamma states the worst of the fault mismatch and
// the uncertainty leak.
//
// Dynamic reference (RobustLmiOptions::reference): Mr(s) = (Ar, Br, Cr, Dr), stable, f -> q
// residuals, e.g. the nominal exact generator's fault map Rf normalised to ||Rf||_inf = 1
// (exact_reference). Its state xr joins the error system, with P = diag(P1, P2, P3), and the two
// channels are bounded separately at every vertex by one BRL each (the common P1, P2 and Y = P2 L
// that the one gain L needs; P3 in the fault channel alone):
//   gamma_ud:  (u, d, w) -> r         on (x, e),      the columns of u, d, w, no reference;
//   gamma_f :  f -> r - Mr f          on (x, e, xr),  P3 Ar, P3 Br, Ccl = [V dC, V C0, -Cr],
//                                                     Dcl = V Dt_f - Dr;
// minimising gamma_ud + gamma_f. The guarantee of the full map is gamma_guaranteed =
// sqrt(gamma_ud^2 + gamma_f^2) >= ||(u, d, w, f) -> r - Mr f||_inf (sigma_max([G1 G2])^2 <=
// ||G1||^2 + ||G2||^2 at each frequency), and gamma_f < ||Mr||_inf is what r = 0 cannot reach.
// The block-diagonal P is a restriction: with the filter-error states e and the reference states
// xr uncoupled the LMI's optimum can be far above the best filter's ||f -> r - Mr f||_inf (the
// small plant of tests/cli/robust_lmi.cmake with Mr = (f1 - f2)/(s + 2): gamma_f = 0.3536, attained
// by a static filter, while an observer reaches 0.0071), so gamma_f is a guaranteed upper bound,
// likely conservative: the coupled stage below removes that restriction.
//
// Coupled second stage (RobustLmiOptions::coupled, the default with a dynamic reference): a
// full-order filter on the measurement m of the plant augmented by the reference,
//   xi' = Ag xi + Bg v,  m = Cm xi + Dm v,  Mr f = Cz xi + Dz v,     xf' = Af xf + Bf m,  r = Cf xf + Df m,
// with ONE full Lyapunov matrix P = [X U; U' Xh] over (xi, xf), common to the vertices and to both
// channels, made linear by the change of variables of the full-order filter (Scherer, Gahinet &
// Chilali, "Multiobjective output-feedback control via LMI optimization", IEEE TAC 42, 1997):
// Z = U Xh^-1 U', Ah = U Af Xh^-1 U', Bh = U Bf, Ch = Cf Xh^-1 U', Dh = Df and the congruence by
// diag(I, Xh^-1 U') turn P > 0 into [X Z; Z Z] > 0 and the BRL of every vertex and channel into
//   [ He(X Ag + Bh Cm)  Ah + (Z Ag + Bh Cm)'  X Bg + Bh Dm  (Dh Cm - Cz)' ;
//     *                 He(Ah)               Z Bg + Bh Dm  Ch'          ;
//     *                 *                    -gamma I      (Dh Dm - Dz)' ;  *  *  *  -gamma I ] < 0
// (discrete: the same congruence of the discrete BRL), linear in (X, Z, Ah, Bh, Ch, Dh, gamma_ud,
// gamma_f). The filter written takes U = Xh = Z: Af = Z^-1 Ah, Bf = Z^-1 Bh, Cf = Ch, Df = Dh, and
// is re-certified as written (robust_lmi_coupled_certifies: the BRL of its closed loop with
// P = [X Z; Z Z] at every vertex, Cholesky with margin). The plant: with uncertainty in A or C,
// m = [y; u], xi = (x, xr) (the plant must be stable over the box, as above); without, a
// pre-observer with the first stage's gain L0 cancels the plant state exactly,
// xh' = A0 xh + Bu0 u + L0 (y - C0 xh - Du0 u), m = y - C0 xh - Du0 u, xi = (e, xr). The first
// stage's observer is in the closure of this set (an order-n filter padded with unobservable
// states, P its diag(P1, P2, P3) in these coordinates), so the coupled optimum is never above it;
// the design returns the stage of the smaller gamma_guaranteed. Generator order: n + nr (with
// uncertainty in A or C), else 2 n + nr. On tests/cli/robust_lmi.cmake's small plant with
// Mr = (f1 - f2)/(s + 2) the coupled stage drops gamma_f from 0.3536 (block-diagonal) to 3.1e-6
// (infimum 0: the gains grow as gamma_f -> 0); on designs/vehicle (--reference exact) gamma_guaranteed
// from 0.162 to 0.141.
//
// Numerical aspects: one SDP (solvers/sdp_barrier.h) with n1(n1+1)/2 + n(n+1)/2 + n ny + q ny + 1
// unknowns (n1 = n or 0) and one LMI of order 2(n1 + n) + nv + q (discrete) or n1 + n + nv + q
// per vertex; the cost grows linearly in the vertices and like the cube of the unknowns. No
// solution (status infeasible, phase-I certificate): no filter is returned.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/core/status.h"
#include "fdi/core/types.h"
#include "fdi/model/model_file.h"
#include "fdi/solvers/lmi_problem.h"
#include "fdi/solvers/sdp_barrier.h"
#include "fdi/synthesis/residual_generator.h"

namespace fdi {

struct PolytopeOptions {
  int interior_points = 16;   // random interior points of the multi-affinity test (>= 1)
  std::uint64_t seed = 1;     // their generator's seed (mt19937_64)
  double affine_tol = 0.0;    // relative tolerance of that test; <= 0: 1e3 eps
  // Relative residual below which a non-multi-affine entry counts as an affine combination of the
  // earlier basis entries (least squares at 2T + 8 seeded box points, T candidates); <= 0: 1e-9.
  double dependence_tol = 0.0;
  long max_vertices = 4096;   // 2^12
};

// The plant over the box as the vertex matrices of an over-bounding polytope (see above).
struct ParameterPolytope {
  // A box coordinate that replaces a non-multi-affine entry: its key as in the model file
  // ("matrices.A[1][2]", 1-based), its place in the stacked matrices and its bounds.
  struct Theta {
    std::string key;
    int matrix = 0;  // 0: A, 1: B = [Bu Bd Bw Bf], 2: C, 3: D = [Du Dd Dw Df]
    Index row = 0, col = 0;
    double lower = 0.0, upper = 0.0;
  };
  std::vector<std::string> parameters;  // the uncertain parameters that are vertex coordinates
  std::vector<Theta> theta;  // the basis entries (one coordinate each)
  // A non-multi-affine entry that is an affine combination of the basis entries:
  // entry = constant + sum_j coefficients[j] theta_j (coefficients over `theta`, in order).
  struct Combination {
    std::string key;
    int matrix = 0;
    Index row = 0, col = 0;
    double constant = 0.0;
    std::vector<double> coefficients;
  };
  std::vector<Combination> dependent;
  Index multi_affine_entries = 0;       // entries that depend on the box and passed the test
  std::vector<Matrix> A, B, C, D;       // per vertex (corner order: coordinate k is bit k)
  StateSpace nominal;                   // the plant at the nominal point (signals of the model)
  bool dynamic_uncertainty = false;     // some vertex has A != A0 or C != C0
  std::string source;                   // the model file (for InputError)
  Index vertices() const { return static_cast<Index>(A.size()); }
};

// Throws InputError(model file, key, problem) for a transfer-function or descriptor model, an
// entry not enclosed by interval evaluation over the box, or more than max_vertices vertices;
// std::invalid_argument for options out of range.
ParameterPolytope parameter_polytope(const Model& model, const PolytopeOptions& options = {});

struct RobustLmiOptions {
  // Solver options; gap_tolerance <= 0 here means 1e-8, objective_scale <= 0 means ||Mr||_2
  // (or 1 when Mr = 0), so that the gap test is relative to the size of gamma.
  solvers::SdpOptions sdp;
  Matrix Mr;  // q x nf static reference; empty: the nominal DC gain of y <- f (see above)
  // > 0: gamma <= gamma_max is a constraint (a filter of at most that bound, or none: a phase-I
  // certificate when no filter achieves it, e.g. gamma_max < ||Mr|| for faults with Df = 0).
  // <= 0: no bound.
  double gamma_max = 0.0;
  // The dynamic reference Mr(s): inputs the plant's faults (in its order), q >= 1 outputs, stable,
  // standard (E = I), the plant's domain and sample time. Set: Mr is not used; the channels are
  // bounded separately (see above) and gamma_max bounds gamma_ud + gamma_f (>= gamma_guaranteed).
  std::optional<StateSpace> reference;
  // The cap on the SDP's work (robust_lmi_work): above it robust_lmi_filter throws
  // InputError(model file, "parameters", ...) naming the box coordinates, before any solve.
  // <= 0: kMaxRobustLmiWork.
  double max_work = 0.0;
  // Dynamic reference only: also solve the coupled problem (full Lyapunov matrix over the plant,
  // reference and filter states; see above) and return it when its gamma_guaranteed is smaller.
  // Its work (the same cost model) above the cap skips it (noted in the message).
  bool coupled = true;
};

// The cost model of the robust LMI solve: vertices x m^2 x sum_b N_b^2 over the LMIs b of one
// vertex (order N_b; two with a dynamic reference), m unknowns: the flops of forming the Schur
// complement of one Newton step (m^2 inner products of N_b x N_b blocks per LMI), which dominate
// for these sizes. kMaxRobustLmiWork = 1e9 is about a minute of the barrier solver on the
// reference machine (designs/wheel_drive: 256 vertices, work 1.8e8, 11 s); 2^12 vertices of a
// 6-state plant are 7e9. q: residuals, nr: reference order (0 for a static Mr).
constexpr double kMaxRobustLmiWork = 1e9;
double robust_lmi_work(const ParameterPolytope& poly, Index q, Index nr, bool dynamic_reference);
// Throws InputError(poly.source, "parameters", ...) naming the box coordinates when work > cap
// (cap <= 0: kMaxRobustLmiWork); `what` starts the message ("robust-lmi", "robust-lmi --band").
void check_robust_lmi_work(const ParameterPolytope& poly, double work, double cap, const std::string& what);

// The LMI problem of a polytope (for export to SDPA and for inspection): unknowns P1 (when the
// plant state is in the LMI), P2, Y, V, gamma; one strict LMI per vertex (indices
// vertex_lmis), then P1 > 0 and P2 > 0; minimise gamma.
// With a dynamic reference also P3 (reference states) and gamma_f; gamma is then gamma_ud, the
// vertex LMIs are those of the (u, d, w) channel and fault_lmis those of the fault channel, and
// the objective is gamma + gamma_f.
struct RobustLmiProblem {
  solvers::LmiProblem problem;
  solvers::Var P1, P2, Y, V, gamma;
  std::vector<int> vertex_lmis;
  bool state_in_lmi = false;
  solvers::Var P3, gamma_f;     // dynamic reference only
  std::vector<int> fault_lmis;  // dynamic reference only
  bool dynamic_reference = false;
};
// Throws std::invalid_argument when Mr is not q x nf for the polytope's faults.
RobustLmiProblem robust_lmi_problem(const ParameterPolytope& poly, const Matrix& Mr);
// The two-channel problem of a dynamic reference (see above). std::invalid_argument when the
// reference's inputs are not the polytope's faults, it has no outputs, is a descriptor system, is
// not stable or not in the plant's domain and sample time.
RobustLmiProblem robust_lmi_problem(const ParameterPolytope& poly, const StateSpace& reference);
// The coupled problem of a dynamic reference (see above): unknowns X, Z (N x N, N = order of xi),
// Ah, Bh, Ch, Dh, gamma (gamma_ud), gamma_f; per vertex the (u, d, w) LMI (vertex_lmis; none without
// such inputs) and the fault LMI (fault_lmis), then [X Z; Z Z] > 0; minimise gamma + gamma_f.
// L0: the pre-observer's gain (n x ny), used only when no vertex changes A or C.
struct RobustLmiCoupledProblem {
  solvers::LmiProblem problem;
  solvers::Var X, Z, Ah, Bh, Ch, Dh, gamma, gamma_f;
  std::vector<int> vertex_lmis, fault_lmis;
  bool pre_observer = false;           // m = y - C0 xh - Du0 u (no uncertainty in A or C)
  Matrix L0;                           // its gain
  std::vector<Matrix> Ag, Bg, Cm, Dm;  // the augmented plant per vertex (inputs v = [u d w f])
  Matrix Cz, Dz;                       // Mr f = Cz xi + Dz v
  bool discrete = false;
  std::vector<Index> udw, faults;      // the input columns of the two channels
};
// std::invalid_argument as robust_lmi_problem(poly, reference), or an L0 of the wrong size.
RobustLmiCoupledProblem robust_lmi_coupled_problem(const ParameterPolytope& poly, const StateSpace& reference,
                                                   const Matrix& L0);
// The full-order filter of the point x (U = Xh = Z): false when Z is not positive definite.
struct CoupledFilter {
  Matrix Af, Bf, Cf, Df;
};
bool robust_lmi_coupled_filter(const RobustLmiCoupledProblem& h, const Vector& x, CoupledFilter& out);
// The certificate of the filter as written: at every vertex and channel the BRL of the closed loop
// (xi, xf) built from (Af, Bf, Cf, Df) with P = [X Z; Z Z] (X, Z of x) and the levels gamma_ud,
// gamma_f is strictly negative (Cholesky of -F - tau I, tau = 100 eps max entry of the sum of the
// absolute values of its terms), and P > 0 likewise.
bool robust_lmi_coupled_certifies(const RobustLmiCoupledProblem& h, const Vector& x, const CoupledFilter& f,
                                  double gamma_ud, double gamma_f);

// A necessary condition of both stages when the plant state is in the LMI (some vertex changes A
// or C): ONE Lyapunov matrix of the plant for all vertices, P > 0 with He(P A_k) < 0 (discrete:
// A_k' P A_k - P < 0) at every vertex k. The closed loop of plant and filter is block-triangular
// (the filter does not act on the plant), so the Lyapunov part of each BRL, written for
// Q = P_cl^-1, has the leading block A_k Q11 + Q11 A_k' < 0 (discrete A_k Q11 A_k' - Q11 < 0), and
// Q11^-1 is such a matrix. Without one no filter of either stage has a guarantee at any gamma, not
// even r = 0 (designs/wheel_drive: its lightly damped mode at 63.8 rad/s, damping ratio 0.009, moves
// with K/Jm over the box; cf. Shorten & Narendra 2002 for the second-order criterion). Solved with
// trace P = 1 (a compact set, so phase I's max t < 0 is a certificate) after a diagonal similarity
// of powers of 2 (Osborne's balancing of the nominal A, cf. DGEBAL without permutations), which
// leaves the question unchanged. status: solved (P, in the model's coordinates, certified by
// Cholesky with margin at every vertex), infeasible (certified: none exists), failed (undecided),
// not_run (no vertex changes A or C). Cost: one SDP of n(n+1)/2 unknowns and one n x n (discrete
// 2n x 2n) LMI per vertex.
struct PlantLyapunov {
  Status status = Status::not_run;
  std::string message;
  Matrix P;
  solvers::SdpResult sdp;
};
PlantLyapunov plant_common_lyapunov(const ParameterPolytope& poly, const solvers::SdpOptions& options = {});

// The certificate of the gain as written: every LMI of h strictly negative (Cholesky of -F - tau I,
// tau = 100 eps max(|F0| + sum_i |x_i| |F_i|)) at x with Y replaced by P2(x) L. False for a
// non-finite L or wrong sizes.
bool robust_lmi_certifies(const RobustLmiProblem& h, const Vector& x, const Matrix& L);

struct RobustLmiResult {
  Status status = Status::not_run;
  std::string message;
  ResidualGenerator generator;  // Q: [y; u] -> r, internal form and signature at the nominal point
  Matrix L, V, Mr;
  double reference_norm = 0.0;    // ||Mr||_2: the gamma of the trivial filter r = 0
  double gamma_guaranteed = 0.0;  // +inf unless usable(status)
  // The channel bounds: ||(u, d, w) -> r||_inf < gamma_ud and ||f -> r - Mr f||_inf < gamma_f at
  // every point of the box (static reference: both gamma_guaranteed, the one LMI bounds both).
  double gamma_ud = 0.0, gamma_f = 0.0;
  bool dynamic_reference = false;
  StateSpace reference;  // the dynamic reference used (order 0 and no inputs for a static Mr)
  Index vertices = 0;
  bool state_in_lmi = false;
  // The point of the LMI problem (robust_lmi_problem's unknowns) the filter is taken from: the
  // solver's, or, when that meets the strict LMIs only to roundoff (Cholesky of -F - tau I,
  // tau = 100 eps max(|F0| + sum_i |x_i| |F_i|)), the last centre of its path that meets them
  // (status solved_inaccurate); in either case also with Y = P2 L for the L written
  // (robust_lmi_certifies).
  Vector x;
  // 0, or the box |x_i| <= R on the matrix unknowns P1, P2, Y, V (never gamma) the problem was solved in again (1e6, 1e4, 1e2 in turn) when the
  // unbounded problem's infimum is approached only as the gains grow without bound and no point
  // of its path met the LMIs strictly: bounded gains at a slightly larger gamma.
  double unknowns_box = 0.0;
  solvers::SdpResult sdp;  // status, lambda_min of -F per LMI, iterations, time (of the stage returned)
  // Dynamic reference with options.coupled: whether the coupled filter is the one returned (then x
  // is a point of robust_lmi_coupled_problem(poly, reference, L0) and L, V are the first stage's),
  // the first stage's (block-diagonal) channel bounds (+inf when it has none) and the outcome of
  // the coupled stage.
  bool coupled = false;
  double gamma_ud_block = 0.0, gamma_f_block = 0.0;
  Matrix L0;  // the pre-observer gain of the coupled problem (empty with uncertainty in A or C)
  std::string coupled_message;
  // With the plant state in the LMI: plant_common_lyapunov's status, checked before any stage
  // (infeasible: status infeasible, its certificate in message and sdp, neither stage solved).
  Status plant_lyapunov = Status::not_run;
};

// The robust filter over the polytope. An infeasible or failed SDP leaves generator empty.
// std::invalid_argument for a wrong Mr.
RobustLmiResult robust_lmi_filter(const ParameterPolytope& poly, const RobustLmiOptions& options = {});

// The default reference: the DC gain of the nominal y <- f (empty when A0 (or A0 - I) is singular).
Matrix default_reference(const ParameterPolytope& poly);

// The dynamic reference of the nominal exact generator: exact_fault_detection on the nominal plant
// (default options: every fault detected, u and d decoupled, one residual), its fault map Rf
// divided by ||Rf||_inf (scale). Status of the synthesis (no_solution: no exact generator).
struct ExactReference {
  Status status = Status::not_run;
  std::string message;
  StateSpace system;   // faults (plant order) -> residual, ||.||_inf = 1
  double scale = 0.0;  // ||Rf||_inf of the exact generator before the normalisation
};
ExactReference exact_reference(const ParameterPolytope& poly);

// The maps the filter guarantees, sampled over the model's box (the a-posteriori check of the
// guarantee, on the SAME maps): at the nominal point, at the corners of the uncertain parameters
// (at most max_corners of them: none when there are more) and at `points` seeded uniform random
// points, the certified H-inf norms (hinf_norm) of the error system
//   E(p) = Q [G(p); I 0] - [0 Mr]:  (u, d, w, f) -> r - Mr f   (full), its (u, d, w) columns
//   (r alone) and its f columns; Mr static or dynamic as in the result.
// Cost: (1 + corners + points) x 3 H-inf norms of order n + order(Q) + order(Mr).
struct RobustLmiSampleOptions {
  int points = 200;
  std::uint64_t seed = 20031;
  long max_corners = 64;
};
struct RobustLmiSample {
  Status status = Status::not_run;
  std::string message;
  double full = 0.0, ud = 0.0, f = 0.0;  // maxima over the points
  double nominal = 0.0;                  // the full map at the nominal point
  Vector worst;                          // the uncertain parameters where `full` is attained
  long evaluated = 0;
};
// The error system of the filter at the uncertain parameter values delta (uncertain_names()
// order); inputs [u d w | f] (the plant's u, d, w columns, then its f columns). A coupled filter
// after a pre-observer: the series plant -> Q from Q's own matrices, the plant state dropped after
// checking it is decoupled in (x, x - xh, xf) (NumericalError otherwise: Q is not that filter).
StateSpace robust_lmi_error_system(const Model& model, const RobustLmiResult& r, const Vector& delta);
RobustLmiSample robust_lmi_sample(const Model& model, const RobustLmiResult& r, const RobustLmiSampleOptions& o = {});

}  // namespace fdi

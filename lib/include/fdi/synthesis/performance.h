// Performance measures of a residual generator r = Q [y; u] against a plant (any generator: exact or
// approximate, designed here or by hand), after Varga, "Solving Fault Diagnosis Problems" (Springer
// 2017), the performance measures of its chapter 3 (fdhinfminus, fdif2ngap, fdscond of FaultDetectionTools.jl).
//
// The internal form is the generator seen from the plant's inputs,
//     R = Q [Gu Gd Gw Gf; I 0 0 0] = [Ru Rd Rw Rf],
// each block by a series connection of the plant (outputs [y; u]) with Q and a minimal realization
// by the orthogonal staircase (minimal_realization.h), so it is the map a user sees whatever
// realization Q has. When that block keeps an unstable mode while Q is stable (an unstable or
// marginal plant mode that Q cancels, e.g. Rw ~ 0 of a matching design whose noise enters as the
// controls do, or a strongly non-normal plant of order 100: the staircase cannot decide the
// cancellation at its rank tolerance), the block is taken without the plant's unstable modes instead
// when the per-mode cancellation certificate (cancellation_certificate below) holds and that form
// is stable. Otherwise the unstable form stays (stable = false). Then, with the faults F of the
// generator's signature (H-inf norms by hinf_norm.h, the level-set method with its certificate,
// relative error below 2e-12):
//     beta     = min_{j in F} ||Rf_j||_inf   (H-inf-minus index, column-wise as afdsyn);
//                with frequencies Omega: min_{j in F} max_{w in Omega} ||Rf_j(jw)||
//     gamma_w  = ||Rw||_inf (always the H-inf norm, also with Omega, as fdif2ngap; 0 without w)
//     gap      = beta / gamma_w              (+inf when Rw = 0)
//     hinf_max = max_{j in F} ||Rf_j||_inf (over Omega when given), fscond = hinf_max / beta
//                (>= 1; Varga's fdscond is the reciprocal beta / hinf_max)
//     hinf_max_off = max_{j not in F} ||Rf_j||_inf (what an isolation generator should not see)
//     exact_u  = ||Ru||_inf, exact_d = ||Rd||_inf (0 in exact arithmetic for an exact generator)
// A generator reads a subset of the plant's outputs and controls, by name (generator_on_reads).
// An unstable generator or internal form has infinite H-inf norms: the result then says
// stable = false and reports the L-inf norms (the supremum of the frequency response), status
// solved_inaccurate.
//
// Domains: generator and plant must be in one domain. A discrete generator of a continuous plant
// is measured against the plant discretized at the generator's sample time by fdi::c2d with the
// method the design file records (plant_in_domain_of; as the export discretizes a continuous
// design). With Tustin, c2d is a change of variable of the transfer functions, so an exact
// continuous design stays exact (Ru, Rd at the rounding level); with ZOH, c2d(Q) c2d([Gu; I]) is
// not c2d(Q [Gu; I]) and exact_u, exact_d of a ZOH-discretized exact design are O(ts) (the
// residual then reacts to the inter-sample behaviour of the plant).
// Cost: one minimal realization and one H-inf norm per block and column, O((n + nq)^3) each.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "fdi/analysis/discretize.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/core/status.h"
#include "fdi/synthesis/residual_generator.h"

namespace fdi {

// The four blocks of the internal form, each minimal; a block of an empty group has no inputs.
struct InternalForms {
  StateSpace Ru, Rd, Rw, Rf;
};

// Q (inputs: names among fp.reads, in any order, a subset) as a generator of all fp.reads in order
// (zero columns for the signals it does not read). std::invalid_argument naming an input that is
// not an output or control of the plant.
StateSpace generator_on_reads(const FaultPlant& fp, const StateSpace& Q);

// The internal form of Q (inputs exactly fp.reads, generator_on_reads), blocks by series
// connection and minimal realization with rank tolerance `tol` (<= 0: tol::rank). Each minimal
// realization is certified: at four points off the stability boundary (those of
// decoupling_residual), ||R(l) - Q(l) G(l)||_F <= kInternalFormCheck ||Q(l)||_F ||G(l)||_F with Q(l)
// and G(l) evaluated apart; where it fails, the block keeps the unreduced realization of the series
// connection (the same map, of order n + nq). The staircase's tolerance is relative to the norm of
// the whole system matrix, so for a stiff Q (a robust LMI filter with a pole at -1e11) it can cut a
// mode that carries a block of size 1e-2 and report ||Ru|| ~ 1e-10.
inline constexpr double kInternalFormCheck = 1.4901161193847656e-08;  // sqrt(eps): evaluation rounding of stiff Q
InternalForms internal_forms(const FaultPlant& fp, const StateSpace& Q, double tol = 0.0);

// The cancellation certificate: a stable Q (any realization) cancels the unstable modes of the
// plant block G it is connected to (R = Q G, G = plant_to_reads). Method: the ordered real Schur
// form A = [U1 U2] [T11 T12; 0 T22] [U1 U2]' (unstable modes first, k of them, by the stability
// rule of poles.h), X1 solving A_Q X1 - X1 T11 + B_Q C U1 = 0 (Bartels-Stewart; A_Q stable and T11
// unstable have disjoint spectra). The unstable modes are unobservable in Q G exactly when
// H1 = C_Q X1 + D_Q C U1 = 0; the test, for each unstable Schur direction u_i (column i of U1),
//     ||H1 e_i|| <= c (n + nq) eps (||C_Q|| ||X1 e_i|| + ||D_Q C u_i||),
//     ||A_Q X1 - X1 T11 + B_Q C U1|| <= c (n + nq) eps (||A_Q|| ||X1|| + ||X1|| ||T11|| + ||B_Q C U1||)
// (Frobenius norms, c = tol::cancellation, level = c (n + nq) eps). What it proves, as computed:
//  - X1 solves A_Q X1 - X1 T11 + (B_Q C U1 + Delta) = 0 exactly, Delta = minus the residual: a
//    perturbation of the right-hand side alone, bounded normwise over the whole equation by level
//    times the sum of the terms' norms (not term by term, not per column);
//  - per unstable direction i, separately: with x_i = X1 e_i and c_i = C u_i, the perturbation
//    (C_Q, D_Q) -> (C_Q - t h_i x_i' / ||x_i||^2, D_Q - (1 - t) h_i c_i' / ||c_i||^2),
//    t = ||C_Q|| ||x_i|| / (||C_Q|| ||x_i|| + ||D_Q c_i||), makes H1 e_i = 0 and changes C_Q and D_Q
//    by at most level relative to their norms (||D_Q c_i|| <= ||D_Q|| ||c_i||). That perturbation
//    depends on i: the one perturbation of [C_Q D_Q] that removes all k directions at once is
//    -H1 Z^+, Z = [X1; C U1], of relative size `joint` below, which the test does not bound (it is
//    larger than the worst column when the columns of Z are nearly dependent);
// so each unstable mode, one at a time, is cancelled exactly for data indistinguishable from the
// given one at the rounding level. It does not prove a forward statement about the given numbers
// (no floating-point test can), and it is only as good as X1: when sep(A_Q, T11) is small, X1's
// forward error, eps ||X1|| / sep, enters H1 and a true cancellation is refused (it fails safe). A
// cancellation that is only small (H1 at 1e-7 relative) is a pole of R with a small residue, and is
// refused; the level grows with n + nq (and the bound with ||C_Q||_F), so at n = nq = 100 with
// C_Q = -I a residue of 1e-7 is 205 times the bound, 1e-9 about 2 (performance_test.cpp).
// The form then kept, in the states (U2' x, xQ - X1 U1' x):
//     R = ([T22 0; B_Q C U2 - X1 T12, A_Q], [U2' B; B_Q D - X1 U1' B], [D_Q C U2, C_Q], D_Q D)
// (order n - k + nq; the plant's stable modes stay, for the minimal realization to judge). Cost:
// two Schur forms and one Sylvester equation, O((n + nq)^3).
struct CancellationCertificate {
  bool accepted = false;      // both tests hold (`form` is then set)
  std::string why;            // why not, otherwise
  Index unstable_modes = 0;   // k
  double worst_mode = std::numeric_limits<double>::quiet_NaN();  // max_i ||H1 e_i|| / its bound (<= 1 accepted; NaN: not reached)
  double sylvester = std::numeric_limits<double>::quiet_NaN();   // the Sylvester residual / its bound
  // ||H1 Z^+||_F / (level ||[C_Q D_Q]||_F), Z = [X1; C U1]: the joint perturbation above relative to its
  // rounding level (a diagnostic, not part of the verdict; +inf when Z has not full column rank, always so when
  // k > nq + rows(C); NaN: not reached)
  double joint = std::numeric_limits<double>::quiet_NaN();
  StateSpace form;            // R without the unstable modes (inputs G's, outputs Q's)
};
CancellationCertificate cancellation_certificate(const StateSpace& G, const StateSpace& Q);

// The plant in the generator's domain: itself when both are continuous or both discrete at the same
// sample time (tol::same_sample_time); c2d(plant, Q.ts(), d) for a discrete Q of a continuous plant.
// std::invalid_argument for a continuous Q of a discrete plant or two different sample times.
StateSpace plant_in_domain_of(const StateSpace& plant, const StateSpace& Q, const DiscretizeOptions& d = {});

struct PerformanceOptions {
  std::vector<double> freqs;  // Omega [rad/s] for beta and hinf_max; empty: H-inf norms
  double tol = 0.0;           // rank tolerance of the minimal realizations; <= 0: tol::rank
  HinfOptions hinf;           // of every norm (allow_unstable is set where needed)
};

struct PerformanceResult {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Status status = Status::not_run;
  std::string message;
  double beta = nan;          // NaN when the signature has no fault
  double gamma_w = 0.0;
  double gap = nan;
  double fscond = nan;
  double hinf_max = nan;
  double hinf_max_off = 0.0;
  double exact_u = 0.0, exact_d = 0.0;
  double q_norm = 0.0;                  // ||Q||_inf (the scale of exact_u, exact_d)
  std::vector<double> fault_gain;       // ||Rf_j||_inf for every plant fault, in plant order
  std::vector<double> fault_gain_freq;  // max over Omega of ||Rf_j(jw)|| (empty without Omega)
  bool stable = false;                  // Q and every block of the internal form stable
  InternalForms forms;
};

// The measures of Q (inputs: a subset of fp.reads by name) for the faults with signature[j] = 1
// (one entry per fp.faults). std::invalid_argument on a signature of the wrong length, an unknown
// input of Q, a plant and Q in different domains, or a non-finite or negative frequency.
PerformanceResult generator_performance(const FaultPlant& fp, const StateSpace& Q, const std::vector<int>& signature,
                                        const PerformanceOptions& opt = {});

// Model-matching performance (fdimmperf of FaultDetectionTools.jl, Varga 2017 sec. 3.5): for a
// reference Mr from the plant's faults to r (inputs in plant fault order, as Rf; faults the
// reference leaves out are zero columns), error = ||[Rf - Mr, Rw]||_inf (the noise against a zero
// reference) and error_f = ||Rf - Mr||_inf, by the certified H-inf norm on the parallel connection
// (L-inf norms when a realization is unstable: stable = false). std::invalid_argument when Mr's
// size or domain does not match the forms.
struct ModelMatchingError {
  double error = PerformanceResult::nan, error_f = PerformanceResult::nan;
  bool stable = false;
  Status status = Status::not_run;
};
ModelMatchingError model_matching_error(const InternalForms& forms, const StateSpace& Mr, const HinfOptions& opt = {});

}  // namespace fdi

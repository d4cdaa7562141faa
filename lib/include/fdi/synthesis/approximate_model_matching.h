// Approximate model matching (AMMP; Varga, "Solving Fault Diagnosis Problems", Springer 2017,
// sec. 5.7, Procedure AMMS; ammsyn of FaultDetectionTools.jl): for a plant y = Gu u + Gd d + Gw w
// + Gf f and a stable proper reference Mr (faults -> residuals, q x mf), a stable proper residual
// generator r = Q [y; u] with Q [Gu Gd; I 0] = 0 (u, d decoupled exactly) that minimizes
//     J(Q) = || [Q [Gf; 0] - M Mr,  Q [Gw; 0]] ||     (H-inf or H2 norm)
// over all stable proper Q, with M = I or the diagonal updating factor of steps 3 and 4.
//
// Method (orthogonal pencil reductions and Riccati equations by ordered Schur/QZ; no transfer-function
// arithmetic):
//  1. N, a minimal proper left nullspace basis of [Gu Gd; I 0], with G~ = [Gf~ Gw~] = N [Gf Gw; 0 0] on
//     N's state matrix (nullspace_products.h), stabilized by output injection as the other designs
//     (Q = Q1 N; the optimum does not depend on the injection); F = [M Mr, 0] (q x (mf + mw)); the
//     problem left is min over stable proper Q1 of ||Q1 G~ - F||, an output-estimation problem
//     (estimate z = F v from y = G~ v, v = [f; w]) on the stacked realization Phi = [F; G~] of order
//     nF + n~ (states [xF; xG]).
//  2. standard case: G~ has full row rank on the extended imaginary axis (D~ full row rank, no zero
//     on the axis; discrete: on the unit circle). Otherwise (the non-standard case: the book's
//     Examples 5.14 to 5.17 all are, G~ strictly proper) G~ is regularized to [G~, eps I]
//     (eps = regularization * ||G~||_inf, default 1e-4) and F to [F, 0]: every Q has a regularized
//     cost >= its true cost and the regularized optimum tends to the true infimum as eps -> 0; the
//     result is `suboptimal` (the optimum is approached, not attained: it needs an improper Q).
//  3. H2: the optimal causal estimator (Kalman filter of the stacked system, the filter Riccati
//     equation A Y + Y A' + B B' - (Y Cy' + B Dy') Ry^-1 (Cy Y + Dy B') = 0, Ry = Dy Dy',
//     discrete: the filter DARE): Q1 = (A - L Cy, L, Cz - De Cy, De), L = (Y Cy' + B Dy') Ry^-1,
//     De = Dz Dy' Ry^-1 (discrete: L = (A Y Cy' + B Dy') R0^-1, De = (Cz Y Cy' + Dz Dy') R0^-1,
//     R0 = Ry + Cy Y Cy'). It is the H2 optimum over stable proper Q1 (the estimation error is
//     orthogonal to every causal function of y). In continuous time the error has the feedthrough
//     Dz (I - Dy^+ Dy); a row of it that is not zero has no finite H2 cost and, as ammsyn does (its
//     M0), that row of the reference is updated by (at least) the first-order low-pass a/(s + a)
//     (a = -sdeg, default 1).
//  4. H-inf: gamma-iteration. For a level g the J-spectral factorization
//         Phi Phi~ - diag(g^2 I, 0) = W J W~,  J = diag(-I_q, I_p)
//     from the indefinite filter Riccati equation (R = D D' - diag(g^2 I, 0) in place of Ry; the
//     even/symplectic pencil of riccati.h, which forms no R^-1), W^-1 = (A - H C, H, -K C, K),
//     K = D_W^-1, R (+ C Y C' discrete) = D_W J D_W'; the central estimator is
//     Q1 = -V11^-1 V12 with [V11 V12] the first q rows of W^-1. A level counts as reached only when
//     that Q1 is stable and its error ||Q1 G~ - F||_inf, by the certified H-inf norm (hinf_norm.h),
//     is <= g; bisection between the certified lower bound below and the error of the H2 estimator
//     until (hi - lo) <= rel_tol * hi (default 1e-4, ammsyn's reltol). The design is the last
//     certified Q1; gamma_opt = its error.
//     The updating factor (continuous time, both norms; before steps 3 and 4): a proper Q1 matches F
//     at infinity only within the row space of D~. A row i of Mr whose feedthrough leaves it (Mr = I
//     with a strictly proper G~, the book's Example 5.16) has, for every proper Q, an H-inf error
//     >= ||Mr_i(inf) (I - D~^+ D~)|| (Q = 0 does as well) and no finite H2 cost; the book's optimal
//     row Q0_i = Y_i Go^-1 (Go the quasi-co-outer factor of G~, whose inverse has a pole at infinity
//     of the largest order r of G~'s infinite zeros) is improper, and its second updating factor
//     M1 makes it proper. Here M = diag(M_i), M_i = (a / (s + a))^(r_i) with r_i = r for those rows
//     and 0 for the others (least order for a generic Y): stable, invertible, M_i(0) = 1 =
//     ||M_i||_inf, poles at a = -sdeg (default 1). A row that needs less gets its own order r_i = d_i
//     (1 <= d_i <= r) where it is decided exactly: G~ of full row rank p, its finite zeros left of
//     tol::sdeg_continuous, and F_i = [Mr_i, 0] in G~'s rational row space; then X_i G~ = F_i has a
//     stable solution with a pole at infinity of order d_i = sum of the infinite zero orders of G~
//     minus that of [G~; F_i] (their p x p minors differ by the entries of X_i), M_i X_i is a proper
//     stable row of zero error, and no lower order admits one. d_i is read from the reductions of
//     both the pencil and its transpose, used only when the two agree and every rank decision is
//     clear by 1e3 (InfiniteZeroStructure::margin; three reductions per row). Otherwise
//     (noise in the row, a zero to the right: the optimum is not M X) r_i = r. r is read from the rank profile
//     of the orthogonal reduction of G~'s system pencil (infinite_zeros.h; Emami-Naeini & Van Dooren
//     1982): the same count as Silverman's Markov-parameter Toeplitz ranks, without powers of A. With
//     r = 1 (the book's examples) M is the first-order low-pass; r >= 2 needs it: with the
//     first-order factor the target of relative degree one cannot be met by Q1 G~ of relative degree
//     r, the regularized optimum only approaches it and ||Q|| grows without bound as eps -> 0.
//     Zeros of G~ on the imaginary axis are not put into M (left out).
//  5. the lower bound (H-inf, a certificate that no Q does better): at every sampled w,
//         min over complex X of ||X G~(jw) - F(jw)||_2 = ||F(jw) (I - G~(jw)^+ G~(jw))||_2
//     (Parrott's pointwise bound, G~ unregularized), so gamma_lower_bound = the maximum over the
//     sampled frequencies is <= the infimum of J over all stable proper Q.
// Certificates in the result: the internal form by series connection with the plant
// (performance.h); Ru, Rd relative to ||Q||; stability; mm_error = J(Q) recomputed from the
// internal form by the certified H-inf norm (H2: h2_norm.h), mm_error_f = ||Rf - M Mr||_inf.
// Cost: one nullspace; H2: one Riccati equation of order nF + n~; H-inf: one Riccati equation and one
// H-inf norm of order 2 (nF + n~) per bisection step (about log2(1/rel_tol) steps).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "fdi/core/status.h"
#include "fdi/nullspace/simple_basis.h"
#include "fdi/synthesis/performance.h"
#include "fdi/synthesis/residual_generator.h"

namespace fdi {

enum class MatchingNorm { hinf, h2 };

struct ApproximateModelMatchingOptions {
  MatchingNorm norm = MatchingNorm::hinf;
  PoleSpec poles;               // the output injection of step 1; sdeg also sets a of the H2 low-pass M
  double rel_tol = 0.0;         // gamma-iteration accuracy (step 4); <= 0: 1e-4
  double regularization = 0.0;  // eps of step 2 relative to ||G~||_inf; <= 0: 1e-4
  int max_iterations = 60;      // bisection steps of step 4
  double tol = 0.0;             // rank tolerance; <= 0: the rules of left_nullspace.h
};

struct ApproximateModelMatchingResult {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Status status = Status::not_run;
  std::string message;
  std::string kind;              // "standard" or "regularized" (step 2)
  bool suboptimal = false;       // regularized: the infimum is approached, not attained
  bool inaccurate = false;       // a certificate marginal (decoupling), the gamma-iteration stopped, or its
                                 // lower bound above the H2 error (clamped): status solved_inaccurate, whatever the kind
  ResidualGenerator generator;   // Q, Rf, Rw, signature = Mr's nonzero columns
  StateSpace M;                  // q x q diagonal updating factor (steps 3 and 4): the identity, or
                                 // M_i = (a / (s + a))^(r_i), r_i = factor_orders[i]
  bool identity_factor = true;
  std::vector<int> factor_orders;  // r_i per residual row (sum = M's McMillan degree)
  int infinite_zero_order = -1;    // r of step 4 (the largest order of G~'s infinite zeros); -1: not needed
  PerformanceResult performance; // of generator.Q against the plant
  double mm_error = nan;         // J(Q) = ||[Rf - M Mr, Rw]|| in the chosen norm (certified)
  double mm_error_f = nan;       // ||Rf - M Mr||_inf
  double mm_error_mr = nan;      // ||Rf - Mr||_inf (fdi performance --reference's mm_error_f)
  double gamma_opt = nan;        // H-inf: the certified level of the design (its regularized error); H2: the optimum solved
  double gamma_lower = nan;      // H-inf: the highest level the iteration did not reach (0 when none)
  double gamma_lower_bound = nan;  // H-inf: step 5's certified lower bound of the infimum
  int iterations = 0;            // bisection steps
  Index basis_rows = 0;          // rows of N
};

// Mr: inputs the plant's faults in plant order (a fault it does not use is a zero column: it is
// matched to zero, i.e. attenuated), outputs the residuals, in the plant's domain and sample time.
// std::invalid_argument on a size or domain mismatch, an unstable or improper Mr, or a zero Mr.
ApproximateModelMatchingResult approximate_model_matching(const FaultPlant& fp, const StateSpace& Mr,
                                                          const ApproximateModelMatchingOptions& opt = {});

}  // namespace fdi

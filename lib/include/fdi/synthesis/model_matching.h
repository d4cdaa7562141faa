// Exact model matching (EMMP; Varga, "Solving Fault Diagnosis Problems", Springer 2017, sec. 5.6,
// Procedure EMM; emmsyn of FaultDetectionTools.jl): for a plant y = Gu u + Gd d + Gw w + Gf f and
// a stable proper reference Mr (faults -> residuals, q x mf; Mr = I gives a fault estimation
// filter), a stable proper residual generator r = Q [y; u] and a stable proper invertible
// updating factor M (q x q) with
//     Q [Gu Gd Gf; I 0 0] = [0 0 M Mr]
// (Ru = 0, Rd = 0, Rf = M Mr), M = I when the exact solution Q is itself stable and proper.
//
// Method (nullspace first, then the rational equation on one pencil reduction each):
//  1. N, a minimal proper left nullspace basis of [Gu Gd; I 0], with Gf~ = N [Gf; 0] and
//     Gw~ = N [Gw; 0] on N's state matrix (left_nullspace_products, nullspace_products.h);
//     Q = Q1 N and the equation left is Q1 Gf~ = M Mr;
//  2. that equation is [Q1, -M] [Gf~; Mr] = 0: the rows [X1, X2] of a minimal proper left
//     nullspace basis of [Gf~; Mr] (stacked realization of Gf~ and Mr, the pencil reduction of
//     system_pencil.h again) carry every solution, and the same reduction gives the products
//     X1 [N, Gw~] on its state matrix, so Q1 N is never formed by a series connection. A solution
//     with M invertible exists iff X2 has full column normal rank q, i.e. iff
//     rank [Gf~; Mr] = rank Gf~ (the solvability condition of the EMMP); otherwise no_solution,
//     naming the faults whose reference the nullspace cannot reproduce;
//  3. stabilization of that basis by output injection (a left coprime factor, pole_assignment.h)
//     with `poles` (default: the modes right of tol::sdeg_* moved to -1, or 0.5 discrete; with
//     an sdeg the modes right of it moved to it): Q and M stable and proper;
//  4. Q = Y X1 [N], M = -Y X2 with the constant Y = -X2(l0)^+ (pseudo-inverse by an SVD at a real
//     point l0 of the stability boundary's closure, DC first), so M(l0) = I;
//  5. M = I when possible: if M is biproper (D_M well conditioned, tol::rank rule) and its zeros
//     (eigenvalues of A - B_M D_M^-1 C) are stable with the margin of step 3, then
//     Q <- M^-1 Q on the shared state matrix, (A - B_M D_M^-1 C, B_Q - B_M D_M^-1 D_Q, D_M^-1 C,
//     D_M^-1 D_Q): the exact solution Q1 N itself, stable and proper, and Rf = Mr.
// Certificates in the result (performance.h): the internal form by series connection with the
// plant; Ru, Rd relative to ||Q||; stability; mm_error = ||Rf - M Mr||_inf by the certified
// H-inf norm (0 up to rounding for an exact solution) and mm_error_mr = ||Rf - Mr||_inf (what
// `fdi performance --reference` reports as mm_error_f). Cost: two pencil reductions (orders n~
// and n~ + order(Mr)), one pole assignment, the performance measures.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "fdi/core/status.h"
#include "fdi/nullspace/simple_basis.h"
#include "fdi/synthesis/performance.h"
#include "fdi/synthesis/residual_generator.h"

namespace fdi {

struct ModelMatchingOptions {
  PoleSpec poles;          // poles of the stabilized basis (step 3); sdeg: the stability degree
  bool normalize = true;   // step 5 (M = I when the exact solution is stable and proper)
  double tol = 0.0;        // rank tolerance; <= 0: the rules of left_nullspace.h
};

struct ModelMatchingResult {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Status status = Status::not_run;
  std::string message;
  ResidualGenerator generator;   // Q (inputs: the plant's reads), Rf, Rw, signature = Mr's columns
  StateSpace M;                  // updating factor (q x q; the static identity when identity_factor)
  bool identity_factor = false;  // M = I: Rf = Mr
  PerformanceResult performance; // of generator.Q against the plant
  double mm_error = nan;         // ||Rf - M Mr||_inf (certified; rounding level when exact)
  double mm_error_mr = nan;      // ||Rf - Mr||_inf
  Index basis_rows = 0;          // rows of N
  Index solution_rows = 0;       // rows of the nullspace of [Gf~; Mr]
  std::vector<std::string> unmatched;  // no_solution: the faults whose reference cannot be met
};

// Mr: inputs the plant's faults in plant order (a fault it does not use is a zero column, so it is
// decoupled), outputs the residuals, in the plant's domain and sample time. std::invalid_argument
// on a size or domain mismatch or an unstable or improper Mr.
ModelMatchingResult exact_model_matching(const FaultPlant& fp, const StateSpace& Mr, const ModelMatchingOptions& opt = {});

}  // namespace fdi

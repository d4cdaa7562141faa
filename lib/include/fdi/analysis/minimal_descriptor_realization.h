// Minimal realization of a (possibly improper) descriptor system E x' = A x + B u, y = C x + D u
// with E singular: the same transfer matrix with the least order.
//
// Method (Varga, "Computation of irreducible generalized state-space realizations", Kybernetika
// 1990; cf. SLICOT TG01JD, DescriptorSystems.jl gminreal), four orthogonal staircase reductions
// with observability_staircase_inplace (staircase.h), each dropping the leading block, which
// the outputs (inputs) do not see:
//   1. finite controllability: the staircase of the dual (A', E', B') (the controllable part
//      has rank [A - lambda E, B] = n for every finite lambda);
//   2. infinite controllability: the same on (E', A', B') (rank [E, B] = n);
//   3. finite observability on (A, E, C); 4. infinite observability on (E, A, C);
// then 5. the non-dynamic modes (simple infinite eigenvalues) are eliminated: with orthogonal
// U, V from an SVD, U' E V = diag(S, 0) and the A22 block diag(S2, 0) by a second SVD; the
// states of S2 are eliminated by residualization (A11 - A12 S2^-1 A21, B1 - A12 S2^-1 B2,
// C1 - C2 S2^-1 A21, D - C2 S2^-1 B2), the one non-orthogonal step, a division by singular
// values above the tolerance. The result is irreducible without non-dynamic modes: minimal
// (Varga 1990). Its E is singular exactly when the transfer matrix is improper (a polynomial
// part: every remaining infinite eigenvalue is a pole at infinity).
//
// A standard system (E = I) goes to minimal_realization (E stays I). Rank decisions: singular
// values <= tol are zero; tol <= 0: tol::rank(n + max(m, p), n, scale), scale = max 1-norm of
// A, E, B, C. Cost: O(n^3) per staircase step for a general E (staircase.h), O(n^3) the SVDs.
// Signals of inputs and outputs kept; states renamed z1.. (group "x").
#pragma once

#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/staircase.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct MinimalDescriptorRealization {
  StateSpace system;
  Index uncontrollable_finite = 0, uncontrollable_infinite = 0;  // states removed by 1., 2.
  Index unobservable_finite = 0, unobservable_infinite = 0;      // by 3., 4.
  Index nondynamic = 0;                                          // by 5.
  Index rank_e = 0;     // rank of the result's E (= its order iff the system is proper)
  bool proper = true;   // no pole at infinity
  double tol = 0.0;     // rank tolerance used
};

MinimalDescriptorRealization minimal_descriptor_realization(const StateSpace& sys,
                                                            const StaircaseOptions& opt = {});

// The part of a descriptor system that its inputs reach, finite and infinite: steps 1 and 2
// above alone (the left nullspace of nullspace/left_nullspace.h needs it: a part the inputs do
// not reach would add to the left structure of the system pencil). The transfer matrix is
// unchanged; the result satisfies rank [A - lambda E, B] = n for every finite lambda and
// rank [E, B] = n. A standard system (E = I) goes to controllability_staircase. Same tolerance
// rule as minimal_descriptor_realization. Signals kept; states renamed z1.. (group "x").
struct ControllablePart {
  StateSpace system;
  Index uncontrollable_finite = 0, uncontrollable_infinite = 0;  // states removed
  double tol = 0.0;                                              // rank tolerance used
};

ControllablePart controllable_part(const StateSpace& sys, const StaircaseOptions& opt = {});

// True if the transfer matrix of `sys` is proper (no pole at infinity): E invertible, or
// minimal_descriptor_realization leaves E invertible.
bool is_proper(const StateSpace& sys, const StaircaseOptions& opt = {});

}  // namespace fdi

// Minimal proper rational left nullspace basis of a transfer matrix G(lambda) given by a
// (descriptor) realization, Nl(lambda) G(lambda) = 0, computed from the system pencil.
//
// Method (Varga, "Solving Fault Diagnosis Problems", 2017, sec. 10.3.2; Beelen & Van Dooren
// 1988): the part of the realization that the inputs cannot reach is removed first
// (controllability staircase, so the basis is minimal; for a singular E, an improper or
// higher-index G, the finite and the infinite uncontrollable parts by the descriptor staircases
// of fdi/analysis/minimal_descriptor_realization.h, Varga's glnull on a controllable
// realization); then the left reduction of the system pencil (fdi/analysis/system_pencil.h,
// which splits a singular E first) gives [Al - lambda El; Cl], observable with El invertible,
// and the rows Ql, Qc of the orthogonal row transformation. Then
//
//     Nl(lambda) = Cl (lambda El - Al)^-1 Bl + Dl,   Bl = Ql(:, out), Dl = Qc(:, out)
//
// with `out` the output rows of the pencil: a proper basis whose feedthrough Dl has full row
// rank and whose McMillan degree is the sum of the left minimal indices, proper also when G is
// not (the polynomial part of G enters the left indices only). The basis is unique
// only up to a left multiplication by an invertible rational matrix; tests compare subspaces.
// Cost: that of the two reductions, O(n^3) for standard systems.
#pragma once

#include <vector>

#include "fdi/core/status.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct NullspaceOptions {
  double tol = 0.0;  // rank tolerance of the reductions; <= 0: tol::rank rule (tolerance.h)
};

struct LeftNullspace {
  // The basis: outputs are the nullspace rows ("n1", "n2", ... group "r"), inputs are the outputs
  // of G (same signals). El may be a general invertible matrix: a descriptor realization.
  StateSpace basis;
  std::vector<Index> degrees;  // left minimal indices, ascending (their sum = basis order)
  Index normal_rank = 0;       // of G
  Index removed_uncontrollable = 0;           // states removed before the pencil reduction
  Index removed_uncontrollable_infinite = 0;  // of which infinite (a singular E only)
  double tol = 0.0;
  double margin = 0.0;  // worst rank-decision gap (kept / discarded singular value)
};

// Left nullspace of the transfer matrix of g (all its inputs). Throws std::invalid_argument on
// inconsistent data.
LeftNullspace left_nullspace(const StateSpace& g, const NullspaceOptions& opt = {});

}  // namespace fdi

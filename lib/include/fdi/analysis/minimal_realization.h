// Minimal realization: removal of the uncontrollable and unobservable parts by orthogonal
// staircase reductions (controllability staircase, then observability staircase of the
// controllable part; cf. SLICOT TB01PD for standard and TG01JD for descriptor systems).
// The transfer matrix is unchanged; the order drops to the McMillan degree when E = I or E is
// invertible. Signal names of inputs and outputs are kept; states become combinations and are
// renamed z1.. (group "x").
//
// Descriptor systems: with E invertible the finite uncontrollable/unobservable eigenvalues are
// removed (E stays a general invertible matrix); a singular E (rank decided as the staircases'
// check, staircase.h) goes to minimal_descriptor_realization (finite and infinite parts and the
// non-dynamic modes, minimal_descriptor_realization.h), and a proper result is then returned
// with E = I (its E is the diagonal of singular values above the tolerance: standardize()
// divides by them); an improper one keeps its singular E. `margin` is 0 on that path.
#pragma once

#include "fdi/analysis/staircase.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct MinimalRealization {
  StateSpace system;
  Index uncontrollable = 0;  // states removed by the controllability staircase
  Index unobservable = 0;    // states removed by the observability staircase
  double tol = 0.0;          // rank tolerance used
  double margin = 0.0;       // worst decision gap (smallest kept / largest discarded sigma)
};

MinimalRealization minimal_realization(const StateSpace& sys, const StaircaseOptions& opt = {});

// The trailing block of a staircase result as a system (the controllable / observable part).
StateSpace trailing_part(const StateSpace& sys, Index order);

}  // namespace fdi

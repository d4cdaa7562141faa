// Structural observability: which unknowns the equations determine.
//
// structural_observability(): for any structural model, from the Dulmage-Mendelsohn
// decomposition with differential constraints x' = d/dt x as equations (mixed causality, the
// Linkoping toolbox's view; Frisk, Krysander, Jung, IFAC 2017). An unknown is not determined
// when it is in the under-determined part X-, or when its Hall component needs integration:
// it contains a differential constraint that is either inside an algebraic loop (a
// differential equation) or the only equation of its component with the integral variable as
// its unknown (x = integral of x'); both fix the unknown only up to an initial value. The model
// is structurally observable when every unknown is determined. Limitation: integration hidden
// in the over-determined part is not seen. For y = x1 + x2, x1' = u, x2' = u the whole model is
// over-determined (redundancy 1: y' = 2u) although x1 and x2 are not observable; use
// lin_observability() for state-space models.
//
// lin_observability(): for a linear state-space pattern (A, C), structural observability in
// the generic sense (observable for almost all values of the nonzero entries): every state is
// output-connected (a path x_j -> ... -> x_k in the graph of A with C(:,k) != 0) and
// term-rank [A; C] = n (no dilation). C.-T. Lin, "Structural controllability", IEEE TAC 19(3),
// 1974, by duality; R. W. Shields, J. B. Pearson, IEEE TAC 21(2), 1976. Cost: O(n + nnz) plus a
// maximum matching.
#pragma once

#include <vector>

#include "fdi/model/state_space.h"
#include "fdi/structure/structural_model.h"

namespace fdi {

struct StructuralObservability {
  bool observable = false;
  std::vector<Index> undetermined;  // unknowns of X-
  std::vector<Index> integration;   // unknowns of Hall components that need integration
};
StructuralObservability structural_observability(const StructuralModel& model);

struct LinObservability {
  bool observable = false;
  std::vector<Index> not_output_connected;  // state indices
  Index term_rank = 0;                      // of [A; C]
};
// Pattern entries |a| > zero_tolerance * max|[A; C]| (<= 0: structural_zero_tolerance()).
// Throws std::invalid_argument for a descriptor system.
LinObservability lin_observability(const StateSpace& sys, double zero_tolerance = 0.0);

}  // namespace fdi

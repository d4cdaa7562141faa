// The plant of a model at its nominal point for the design commands (design, select, signatures,
// simulate): a transfer-function model's exact realization (one block per entry, common factors
// kept, transfer_function.h) reduced to its minimal realization (minimal_realization.h: the finite
// and infinite uncontrollable and unobservable parts and the non-dynamic modes removed; E = I when
// the matrix is proper, a singular E only for a pole at infinity), so that every generator is
// designed on the McMillan degree and not on the sum of the entries' degrees. A model written
// with [matrices] is returned as evaluate() gives it: its states are the user's (names, initial
// conditions, the meaning of an observer's estimate). Signal names of inputs and outputs kept;
// the states of a reduced transfer model are named z1.. (group "x").
//
// Cost: one minimal realization of the exact one, O(n^3) per staircase step (n its order, at most
// TransferLimits::max_realization_order).
#pragma once

#include "fdi/analysis/staircase.h"
#include "fdi/model/model_file.h"
#include "fdi/model/state_space.h"

namespace fdi {

StateSpace minimal_plant(const Model& model, const StaircaseOptions& opt = {});

}  // namespace fdi

// Steady-state (DC) gain G(0) (continuous) or G(1) (discrete), when no pole lies there.
//
// Solved from the system pencil [A - lambda0 E, B; C, D] with lambda0 = 0 or 1 by a
// column-pivoted QR of (lambda0 E - A); empty when that matrix is numerically singular
// (rank tolerance tol::rank(n, n, scale)): the gain is then infinite or undefined.
#pragma once

#include <optional>

#include "fdi/model/state_space.h"

namespace fdi {

std::optional<Matrix> dc_gain(const StateSpace& sys);

}  // namespace fdi

// H2 norm of a stable system.
//
//   continuous: ||G||_2^2 = trace(C P C'),            A P + P A' + B B' = 0   (D must be 0)
//   discrete:   ||G||_2^2 = trace(C P C' + D D'),     A P A' - P + B B' = 0
// P from lyapunov.h (Bartels-Stewart). Descriptor systems are standardized first (proper
// systems only). Unstable systems, or a continuous system with D != 0, have an infinite norm:
// value = +inf with status solved (the norm exists and is infinite); so do improper descriptor
// systems (a pole at infinity, minimal_descriptor_realization.h), message "improper: a pole at
// infinity".
#pragma once

#include "fdi/core/status.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct H2Result {
  double value = 0.0;
  Status status = Status::not_run;
  std::string message;
};

H2Result h2_norm(const StateSpace& sys);

}  // namespace fdi

// Internal to the LMI syntheses (bounded_real.cpp, reconstruction_observer.cpp): the solver's
// names they build problems with, and its status as a synthesis Status (the solvers/ leaf knows no
// synthesis types).
#pragma once

#include "fdi/core/status.h"
#include "fdi/solvers/lmi_problem.h"
#include "fdi/solvers/sdp_barrier.h"

namespace fdi::detail {

namespace lmi {
using solvers::LinearForm;
using solvers::Lmi;
using solvers::LmiProblem;
using solvers::SdpStatus;
using solvers::Strictness;
using solvers::Var;
}  // namespace lmi

inline Status to_status(solvers::SdpStatus s) {
  switch (s) {
    case solvers::SdpStatus::solved: return Status::solved;
    case solvers::SdpStatus::solved_inaccurate: return Status::solved_inaccurate;
    case solvers::SdpStatus::infeasible: return Status::infeasible;
    case solvers::SdpStatus::unbounded: return Status::unbounded;
    case solvers::SdpStatus::failed: return Status::failed;
  }
  return Status::failed;
}

}  // namespace fdi::detail

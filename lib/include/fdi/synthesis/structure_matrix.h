// Weak and strong structure of a fault-to-residual map R (residuals x faults): which faults a
// residual reacts to.
//
//   weak:   column j is nonzero:  ||R_j||_inf > fd_tol * scale_j
//   strong: additionally |R_j(lambda_k)| >= fd_gain_tol * ||R_j||_inf at every frequency w_k of
//           `freqs` (lambda = j w or e^{j w ts}; default the DC gain, w = 0): the fault shows
//           there with at least that fraction of its own peak gain
// scale_j is the size R_j would have without cancellation, e.g. ||Q||_inf ||G_fj||_inf for
// R = Q Gf, so the weak test is invariant under scaling of the faults, of the residual and of
// the model, and the strong test also under scaling of the outputs (FDtol and FDGainTol of
// Varga's FDITools, applied relatively). The strong test was relative to scale_j first; with
// outputs of very different units (the BLDC motor's rad against V and A, literature_test.cpp)
// ||Q|| is set by a channel that R_j does not use, which made it unit-dependent. A column that is zero in
// exact arithmetic comes out at rounding level (about 1e-12 relative), far below fd_tol.
// H-infinity norms by fdi::hinf_norm (the L-infinity norm for an unstable R).
#pragma once

#include <vector>

#include "fdi/model/state_space.h"

namespace fdi {

struct StructureOptions {
  double fd_tol = 0.0;        // <= 0: tol::fd_weak (1e-4)
  double fd_gain_tol = 0.0;   // <= 0: tol::fd_gain (1e-2)
  std::vector<double> freqs;  // strong-structure frequencies [rad/s]; empty: {0} (DC)
};

struct FaultStructure {
  std::vector<int> weak, strong;
  std::vector<double> gain;         // ||R_j||_inf / scale_j
  std::vector<double> strong_gain;  // min over freqs of |R_j(lambda_k)| / ||R_j||_inf
};

// scale: one entry per column of R (<= 0 entries: 1).
FaultStructure fault_structure(const StateSpace& R, const std::vector<double>& scale,
                               const StructureOptions& opt = {});

// H-infinity (L-infinity if unstable) norm of each input column of a system.
std::vector<double> column_norms(const StateSpace& G);

}  // namespace fdi

// Weak and strong structure of a fault-to-residual map R (residuals x faults): which faults a
// residual reacts to.
//
//   weak:   column j is nonzero:  rel_j > fd_tol, with the pointwise relative size
//               rel_j = max_w ||R_j(jw)|| / (sigma_max(Q(jw)) ||G_fj(jw)||)     (R = Q Gf)
//           (pointwise_fault_gains below; the form used by every synthesis and by the
//           signature search), or, with a given scale, ||R_j||_inf / scale_j
//   strong: additionally |R_j(lambda_k)| >= fd_gain_tol * ||R_j||_inf at every frequency w_k of
//           `freqs` (lambda = j w or e^{j w ts}; default the DC gain, w = 0): the fault shows
//           there with at least that fraction of its own peak gain
// Both tests are invariant under scaling of the faults, of the residual and of the model, and the
// strong test also under scaling of the outputs (FDtol and FDGainTol of Varga's FDITools, applied
// relatively). The weak test was ||R_j|| / (||Q|| ||G_fj||) (H-inf norms) first: that ratio
// changes when Q is multiplied by a scalar dynamic factor, so the signature search (whose node
// bases are products of stage bases) and a direct design of the same row judged a fault seen
// only through weak couplings differently (the winding: 18 signatures listed, 3 of them refused
// by fdi design). The pointwise ratio does not depend on such a factor. The strong test was
// relative to the scale first; with outputs of very different units (the BLDC motor's rad
// against V and A, literature_test.cpp) ||Q|| is set by a channel that R_j does not use, which
// made it unit-dependent. A column that is zero in exact arithmetic comes out at rounding level
// (about 1e-12 relative), far below fd_tol.
// H-infinity norms by fdi::hinf_norm (the L-infinity norm for an unstable R).
#pragma once

#include <vector>

#include "fdi/model/state_space.h"

namespace fdi {

class FrequencyResponse;  // fdi/analysis/frequency_response.h

struct StructureOptions {
  double fd_tol = 0.0;        // <= 0: tol::fd_weak (1e-4)
  double fd_gain_tol = 0.0;   // <= 0: tol::fd_gain (1e-2)
  std::vector<double> freqs;  // strong-structure frequencies [rad/s]; empty: {0} (DC)
};

struct FaultStructure {
  std::vector<int> weak, strong;
  std::vector<double> gain;         // ||R_j||_inf / scale_j
  std::vector<double> strong_gain;  // min over freqs of |R_j(lambda_k)| / ||R_j||_inf
  std::vector<double> peak;         // ||R_j||_inf (column_norms(R)), for a caller that needs it too
};

// scale: one entry per column of R (<= 0 entries: 1).
FaultStructure fault_structure(const StateSpace& R, const std::vector<double>& scale,
                               const StructureOptions& opt = {});

// The pointwise relative size of each fault column of R = Q Gf (Gf: the fault columns at the
// generator's inputs [y; u]):
//     rel_j = max over a frequency grid of ||R_j(jw)|| / (sigma_max(Q(jw)) ||Gf_j(jw)||)
// (161 points over eight decades around the systems' scale, and DC; discrete: [0, pi/ts]).
// Unlike ||R_j|| / (||Q|| ||Gf_j||) it does not change when Q is multiplied by a scalar dynamic
// factor, so two generators of the same row space (a design and the node of the signature
// search that lists it) get the same weak structure for the same FDtol.
std::vector<double> pointwise_fault_gains(const StateSpace& R, const StateSpace& Q, const StateSpace& Gf);
// The same with the frequency response of Gf given: its Hessenberg reduction, O(n^3) for a plant
// of order n, done once by a caller that tests many R of one plant (the same numbers).
std::vector<double> pointwise_fault_gains(const StateSpace& R, const StateSpace& Q, const FrequencyResponse& Gf);

// fault_structure with the weak test on pointwise_fault_gains (gain = rel_j).
FaultStructure fault_structure(const StateSpace& R, const StateSpace& Q, const StateSpace& Gf,
                               const StructureOptions& opt = {});
FaultStructure fault_structure(const StateSpace& R, const StateSpace& Q, const FrequencyResponse& Gf,
                               const StructureOptions& opt = {});

// H-infinity (L-infinity if unstable) norm of each input column of a system.
std::vector<double> column_norms(const StateSpace& G);

}  // namespace fdi

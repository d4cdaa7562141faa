// Blindness at DC of a structured residual: a fault j of the generator's signature whose
// steady-state response is negligible against the column's own peak,
//
//     |R_fj(0)| <= tol * ||R_fj||_inf        (R_fj(1) for a discrete generator),
//
// tol = tol::dc_blind (1e-4) by default. Such a residual fires for fault j only in transients: a
// step or an offset of that fault (the faults the DC margins of detection_margin.h are meant
// for, Ho & Ossmann 2014 V.C) leaves it at zero once it has settled, so no threshold set above
// the fault-free response can use it, and a selection that keeps it for fault j claims an
// isolation that a step fault does not show. The test is relative (the same column's H-inf gain),
// so it does not depend on the fault's units, on the output normalisation or on the scaling of
// Q. A column whose DC gain does not exist (NaN: a pole at s = 0 or z = 1, e.g. a fault through
// an integrator) or whose H-inf gain is not finite (an unstable generator) is not judged blind.
// `fdi select` drops such candidates before the ranking unless --keep-dc-blind
// (select_study.h, SelectOptions::keep_dc_blind). Cost: O(nf).
#pragma once

#include <vector>

#include "fdi/core/types.h"

namespace fdi {

// The faults j (indices into the signature) with signature[j] != 0 that are blind at DC.
// fault_dc_gain[j] = |R_fj(0)|, fault_hinf_gain[j] = ||R_fj||_inf (ResidualGenerator's
// fault_dc_gain and fault_gain); tol <= 0: tol::dc_blind. std::invalid_argument on a size mismatch.
std::vector<Index> dc_blind_faults(const std::vector<int>& signature, const std::vector<double>& fault_dc_gain,
                                   const std::vector<double>& fault_hinf_gain, double tol = 0.0);

}  // namespace fdi

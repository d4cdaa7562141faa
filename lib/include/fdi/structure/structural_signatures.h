// The fault signatures that structure says are achievable: for each set D of faults to
// decouple, a residual of the equations without eq(D) is sensitive to the faults whose
// equation is in (M \ eq(D))+. Collected over all D, without duplicates and without the empty
// signature, this is the structural counterpart of `fdi signatures` (every signature
// achievable by exact decoupling, CONTRACTS.md section 2).
//
// Method: the over-determined part of M \ eq(D) is the union of the MSO sets that avoid eq(D),
// so its signature is the union of the signatures of those MSO sets. A signature S is
// achievable iff S is the union of all MSO signatures contained in S (take D = the
// complement of S). Enumerated over the 2^|F| sets D with bit masks; |F| <= 24.
//
// Numerical signatures may differ both ways: exact numerical relations (parallel or dependent
// fault columns) remove signatures that structure allows, and relations that cancel a fault
// exactly (a kinematic identity) give signatures that generic structure does not have.
#pragma once

#include <cstdint>
#include <vector>

#include "fdi/structure/structural_model.h"

namespace fdi {

// Rows of 0/1 over model.faults(), sorted in decreasing binary order (the first fault is the
// most significant bit). `mso_sets` must be all MSO sets of the model (find_mso()).
// Throws std::invalid_argument for more than 24 faults.
std::vector<std::vector<std::uint8_t>> structural_signatures(const StructuralModel& model,
                                                             const std::vector<std::vector<Index>>& mso_sets);

}  // namespace fdi

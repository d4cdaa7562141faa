// Internal: the stabilization by output injection of the approximate designs of this layer
// (approximate_detection.cpp step 2, model_matching.cpp step 3): a left coprime factor of a
// realization (A, [B_1 .. B_k], C, [D_1 .. D_k]) of a basis, by A - K C, B_i - K D_i.
#pragma once

#include <initializer_list>
#include <utility>

#include "fdi/analysis/pole_assignment.h"
#include "fdi/core/types.h"
#include "fdi/nullspace/simple_basis.h"

namespace fdi::detail {

// K by assign_poles_by_injection when `poles` lists at least order-many poles (chained,
// chain_poles), else by stabilize_by_injection(keep_below, target); stable modes the outputs hardly
// see are kept, unstable ones they do not see are cut (they sit at the trailing positions of
// Z' (A - K C) Z, drive no other state and are not seen: pole_assignment.h, so the leading part
// realizes the same maps). On a usable status A, C and every B_i are replaced; otherwise nothing
// is changed and the caller reports the assignment's message.
inline PoleAssignment stabilize_realization(Matrix& A, Matrix& C, std::initializer_list<std::pair<Matrix*, const Matrix*>> BD,
                                            const PoleSpec& poles, bool discrete, double keep_below, double target) {
  PoleAssignmentOptions pa;
  pa.discrete = discrete;
  pa.keep_hidden_stable = true;   // a stable mode the outputs hardly see needs no moving
  pa.cut_hidden_unstable = true;  // an unstable one they do not see is left out (no effect on the maps)
  PoleAssignment k;
  if (static_cast<Index>(poles.poles.size()) >= A.rows())
    k = assign_poles_by_injection(A, C, chain_poles(poles, A.rows(), discrete), pa);
  else
    k = stabilize_by_injection(A, C, keep_below, target, pa);
  if (!usable(k.status)) return k;
  A -= k.K * C;
  for (const auto& bd : BD) *bd.first -= k.K * *bd.second;
  if (k.cut > 0) {
    const Matrix Zl = k.Z.leftCols(A.rows() - k.cut);
    A = Zl.transpose() * A * Zl;
    for (const auto& bd : BD) *bd.first = Zl.transpose() * *bd.first;
    C = C * Zl;
  }
  return k;
}

}  // namespace fdi::detail

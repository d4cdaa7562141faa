// Internal: diagonal state scaling of the LMI designs of this layer (bounded_real.cpp,
// reconstruction_observer.cpp).
//
// Osborne / Parlett-Reinsch balancing restricted to the state coordinates of [A B; C 0]
// (cf. LAPACK DGEBAL, SLICOT TB01ID): x~ = T x with T = diag(t), t_i powers of 2 (exact in
// floating point), chosen so that the off-diagonal 1-norms of row i of [A B] and of column i of
// [A; C] agree within a factor of 2 (A~ = T A T^-1, B~ = T B, C~ = C T^-1). The LMIs of this layer
// are invariant under x~ = T x (P~ = T^-T P T^-1); the barrier Newton systems are not, which is why
// a spread of 1e6 in the state units matters to the solver and not to the answer.
// Cost: O(sweeps * n (n + m + p)), a few sweeps.
#pragma once

#include <cmath>

#include "fdi/core/types.h"

namespace fdi::detail {

inline Vector balance_states(const Matrix& A, const Matrix& B, const Matrix& C, int max_sweeps = 50) {
  const Index n = A.rows();
  Vector t = Vector::Ones(n);
  Matrix As = A, Bs = B, Cs = C;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    bool changed = false;
    for (Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Index j = 0; j < n; ++j)
        if (j != i) c += std::abs(As(j, i)), r += std::abs(As(i, j));
      c += Cs.col(i).cwiseAbs().sum();
      r += Bs.row(i).cwiseAbs().sum();
      if (!(c > 0.0) || !(r > 0.0) || !std::isfinite(c) || !std::isfinite(r)) continue;
      // f = 2^k closest to sqrt(c / r): row i times f, column i divided by f.
      const int k = static_cast<int>(std::lround(0.5 * std::log2(c / r)));
      if (k == 0) continue;
      const double f = std::ldexp(1.0, k);
      if (!(c / f + r * f < 0.95 * (c + r))) continue;
      As.row(i) *= f;
      As.col(i) /= f;
      Bs.row(i) *= f;
      Cs.col(i) /= f;
      t(i) *= f;
      changed = true;
    }
    if (!changed) break;
  }
  return t;
}

}  // namespace fdi::detail

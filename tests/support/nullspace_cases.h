// Systems with prescribed left Kronecker (minimal) indices and the annihilation certificate of
// a left nullspace basis, shared by the nullspace and synthesis tests.
#pragma once

#include <algorithm>
#include <numeric>
#include <vector>

#include "fdi/analysis/frequency_response.h"
#include "random_systems.h"

namespace fdi::test {

// G = U [I_m; H] V with the rows h_i of H minimal of order eta_i (their own chain states): the
// left nullspace is spanned by [-H, I] U', whose minimal indices are exactly eta_i.
inline StateSpace with_left_indices(Rng& rng, const std::vector<Index>& eta, Index m) {
  const Index q = static_cast<Index>(eta.size());
  const Index n = std::accumulate(eta.begin(), eta.end(), Index{0});
  const Index p = m + q;
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, m), C = Matrix::Zero(p, n), D = Matrix::Zero(p, m);
  D.topRows(m).setIdentity();
  Index off = 0;
  for (Index i = 0; i < q; ++i) {
    const Index e = eta[static_cast<std::size_t>(i)];
    D.row(m + i) = rng.normal(1, m);
    if (e == 0) continue;
    A.block(off, off, e, e) = chain_block(rng, e, -0.9, -0.2);
    B.row(off) = rng.normal(1, m);            // drive the head of the chain
    C(m + i, off + e - 1) = 1.0 + rng.uniform(0, 1);  // observe its tail
    off += e;
  }
  const Matrix T = rng.orthogonal(n), U = rng.orthogonal(p), V = rng.orthogonal(m);
  return StateSpace(T * A * T.transpose(), T * B * V, U * C * T.transpose(), U * D * V);
}

// max over random points s of ||N(s) G(s)|| / (||N(s)|| ||G(s)||).
inline double annihilation(const StateSpace& nl, const StateSpace& g, Rng& rng, int points = 6) {
  const FrequencyResponse fn(nl), fg(g);
  double worst = 0;
  for (int i = 0; i < points; ++i) {
    const Complex s(rng.uniform(-2, 2), rng.uniform(1.5, 4));
    const CMatrix N = fn.at(s), G = fg.at(s);
    worst = std::max(worst, (N * G).norm() / (N.norm() * G.norm()));
  }
  return worst;
}

}  // namespace fdi::test

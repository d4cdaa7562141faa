// Seeded high-order fault plants whose left minimal indices are known by construction (used by
// tests/unit/synthesis/known_indices_test.cpp and bench/nullspace).
//
// A block-diagonal plant of k blocks; block i has n_i states (a spread chain, chain_block of
// random_systems.h), its own disturbance d_i entering the top of the chain (so (A_i, b_i) is
// controllable) and its own two outputs (dense random C_i, so observable). Its Gd_i = v_i / pi_i
// is a 2 x 1 column whose numerators have degree n_i - 1 and are coprime (generically), so its
// left nullspace is spanned by the one polynomial row [v_i2, -v_i1] of degree n_i - 1: the left
// minimal index of block i is n_i - 1. Gd = blockdiag(Gd_i) has the indices {n_i - 1}. The
// two controls enter every state (random Bu, Du): in the pencil of [Gu Gd; I 0] the identity
// rows of u clear the u columns, so G1 has the same indices, and the least order of a scalar
// exact residual generator is min_i n_i - 1 (the faults, random dense Bf, are seen by every
// row). The structure is hidden by a random orthogonal state transformation and a random
// orthogonal output mixing.
#pragma once

#include <string>
#include <vector>

#include "fdi/model/state_space.h"
#include "random_systems.h"

namespace fdi::test {

struct KnownIndicesPlant {
  StateSpace plant;             // inputs u1, u2, d1..dk, f1, f2; outputs y1..y(2k)
  std::vector<Index> indices;   // the left minimal indices of [Gu Gd; I 0], ascending
};

// blocks: the orders n_i >= 2 of the blocks.
inline KnownIndicesPlant known_indices_plant(std::uint64_t seed, const std::vector<Index>& blocks) {
  Rng rng(seed);
  KnownIndicesPlant k;
  const Index nb = static_cast<Index>(blocks.size()), p = 2 * nb;
  Index n = 0;
  for (Index ni : blocks) n += ni;
  const Index m = 2 + nb + 2;  // u (2), d (nb), f (2)
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, m), C = Matrix::Zero(p, n);
  Index off = 0;
  for (Index i = 0; i < nb; ++i) {
    const Index ni = blocks[static_cast<std::size_t>(i)];
    A.block(off, off, ni, ni) = chain_block(rng, ni, -2.0, -0.1, 1);
    B(off, 2 + i) = 1.0;
    C.block(2 * i, off, 2, ni) = rng.normal(2, ni);
    k.indices.push_back(ni - 1);
    off += ni;
  }
  B.leftCols(2) = rng.normal(n, 2);
  B.rightCols(2) = rng.normal(n, 2);
  Matrix D = Matrix::Zero(p, m);
  D.leftCols(2) = rng.normal(p, 2);
  const Matrix U = rng.orthogonal(n), M = rng.orthogonal(p);
  StateSpace g(U * A * U.transpose(), U * B, M * C * U.transpose(), M * D);
  Signals in{{"u1", "u", ""}, {"u2", "u", ""}};
  for (Index i = 0; i < nb; ++i) in.push_back({"d" + std::to_string(i + 1), "d", ""});
  in.push_back({"f1", "f", ""});
  in.push_back({"f2", "f", ""});
  g.set_inputs(in);
  g.set_outputs(numbered_signals("y", p, "y"));
  std::sort(k.indices.begin(), k.indices.end());
  k.plant = std::move(g);
  return k;
}

}  // namespace fdi::test

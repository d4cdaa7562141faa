// The infinite zero structure of a standard system G(s) = C (sI - A)^-1 B + D (E = I): how many
// zeros G has at infinity of each order, read from the rank profile of the orthogonal reduction of
// its system pencil S(s) = [A - sI, B; C, D] (the reduction of system_pencil.h's left_structure;
// Emami-Naeini & Van Dooren 1982, Van Dooren 1981; cf. SLICOT AB08ND's INFZ).
//
// Pass j of the reduction compresses a feedthrough block of rank sigma_j and removes it with its
// rows and columns (an invertible constant block of the pencil), then turns the states that lose
// s into the inputs of the next pass. sigma_0 = rank D; for k >= 1, sigma_k is the number of
// infinite zeros of order k (a zero of order k at infinity, as 1 / s^k has); their sum is the
// normal rank of G. In terms of the Markov parameters G_0 = D, G_j = C A^(j-1) B and their block
// lower triangular Toeplitz matrices T_k (Silverman's structure algorithm):
//     rank T_k - rank T_(k-1) = sigma_0 + .. + sigma_k,
// so the largest order is the first k at which that increment reaches the normal rank. The
// Toeplitz test forms A^k (its entries grow or shrink as ||A||^k, and a rank there is decided
// against the largest block); the reduction decides every rank on a block of orthogonally
// transformed pencil entries, so a plant with fast modes beside a slow high-relative-degree
// channel keeps its structure (tests/unit/analysis/infinite_zeros_test.cpp).
//
// Cost: that of left_structure, O(n^3) per pass, at most n + 1 passes. Rank tolerance: as
// left_structure (PencilOptions; default tol::rank(n + p, n + m, scale), scale = max 1-norm of
// A, B, C, D). std::invalid_argument for a descriptor system (its algebraic part would be counted
// as feedthrough).
#pragma once

#include <vector>

#include "fdi/analysis/system_pencil.h"
#include "fdi/core/types.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct InfiniteZeroStructure {
  std::vector<Index> ranks;   // sigma_0, sigma_1, .., sigma_r (trailing zero ranks dropped)
  std::vector<Index> orders;  // the orders of the infinite zeros, ascending (k repeated sigma_k times)
  Index max_order = 0;        // r, the largest order (0: no infinite zero)
  Index normal_rank = 0;      // of G (= the sum of ranks)
  double tol = 0.0;           // rank tolerance used
  // Worst decision gap of the reduction: min over its rank decisions (the feedthrough and input
  // compressions of each pass, the final observability staircase) that kept some singular values
  // and discarded nonzero ones, of smallest kept / largest discarded. +inf when no such decision
  // was made; a value near 1 means a rank was decided close to the tolerance.
  double margin = 0.0;
};

// Defined in system_pencil.cpp, beside the reduction it reads.
InfiniteZeroStructure infinite_zero_structure(const StateSpace& sys, const PencilOptions& opt = {});

}  // namespace fdi

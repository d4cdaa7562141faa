// Parity space of a discrete-time system (Chow & Willsky 1984; seed 002 section 2.4, the
// state-space parity relations W (Y_s - T_u U_s) with W [O_s T_d] = 0).
//
// Stacking s+1 samples, Y_s[k] = [y[k]; ...; y[k+s]] = O_s x[k] + T_u U_s + T_d D_s + T_f F_s with
//     O_s = [C; C A; ...; C A^s],   T_(.) block lower-triangular Toeplitz, blocks
//     D_(.) on the diagonal and C A^(i-j-1) B_(.) below it (i > j).
// A parity relation of order s is a row w with w [O_s T_d] = 0; the residual
// r[k] = w (Y_s[k] - T_u U_s[k]) = w T_f F_s[k] needs no state and is blind to d.
// W is an orthonormal basis of the left nullspace (SVD, rank tolerance tol::rank unless given).
//
// Signatures: decoupling a set S of faults as well (w [O_s T_d T_fS] = 0) leaves the generic
// residual of that space with the signature "faults j with w T_fj != 0 for some w" (relative test
// ||W T_fj|| > tolerance ||T_f||, W orthonormal). Over all 2^nf sets S this is the set of
// achievable (weak) signatures of exact decoupling with relations of order <= s, the parity
// counterpart of achievable_signatures() (synthesis layer, from minimal rational nullspace bases);
// the two agree once s reaches the largest degree of a minimal polynomial basis (<= n).
// least_order gives, per signature, the smallest s at which it is achievable.
// Cost: 2^nf SVDs of (s+1) ny x (n + (s+1)(nd + |S|)) matrices per order.
#pragma once

#include <string>
#include <vector>

#include "fdi/model/state_space.h"

namespace fdi::arr {

struct ParityOptions {
  double rank_tolerance = 0;  // <= 0: tol::rank(rows, cols, sigma_max)
  double zero_tolerance = 1e-8;  // relative, of the signature test
};

struct ParitySpace {
  Index order = 0;                   // s
  Matrix O, Tu, Td, Tf;              // stacked observability and Toeplitz matrices
  Matrix W;                          // rows: orthonormal basis of the left nullspace of [O Td]
  std::vector<std::string> faults;   // f inputs, in plant order
  std::vector<int> signature;        // of the generic relation
};

// Inputs by group: u known, d decoupled, w ignored, f faults (sys.input_indices). `decouple`: fault
// names decoupled as well. Throws std::invalid_argument for a continuous system, s < 0, an
// unknown fault name.
ParitySpace parity_space(const StateSpace& sys, Index s, const std::vector<std::string>& decouple = {},
                         const ParityOptions& options = {});

struct ParitySignatures {
  std::vector<std::string> faults;
  std::vector<std::vector<int>> signatures;  // unique, nonzero, sorted descending
  std::vector<Index> least_order;            // per signature
};

ParitySignatures parity_signatures(const StateSpace& sys, Index max_order, const ParityOptions& options = {});

}  // namespace fdi::arr

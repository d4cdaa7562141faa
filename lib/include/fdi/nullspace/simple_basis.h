// A simple proper left nullspace basis with prescribed poles: every row of the basis has the
// least possible McMillan degree (its left minimal index eta_i), and the poles are nested:
// row i has the first eta_i poles of one common list p_1, p_2, ... . Then any linear
// combination of rows with eta_i <= nu has McMillan degree <= nu, which is how a least-order
// scalar residual generator is formed (exact_detection.h).
//
// Method: from the observable realization (A, B, C, D) of a minimal basis (E standardized), the
// observability rows c_i A^k are selected level by level with pivoting (the "crate" selection;
// per level exactly as many rows as the staircase rank increment); with the nice selection,
// T = [q_i, A q_i, ..., A^(eta_i-1) q_i]_i, q_i the column of O_sel^-1 belonging to the last
// selected row of output i, puts (A, C) in the dual Luenberger (observer) form: shift chains with
// free last columns, C nonzero only in the chains' last columns with an invertible block Gamma.
// An output transformation Gamma^-1 and an output injection K (the basis becomes
// M(lambda) Nl(lambda) with M = I + C (lambda I - A - K C)^-1 K, still a basis) decouple the
// chains and give chain i the characteristic polynomial prod_{k <= eta_i} (lambda - p_k)
// (observer companion form; each chain is then taken to its real Schur form by an orthogonal
// similarity). This step is not orthogonal: the condition number of T is returned; chains are
// short in diagnosis problems (eta_i <= plant order). Cf. Varga 2017, sec. 7.9 (simple bases),
// Luenberger 1967 (canonical forms).
#pragma once

#include <vector>

#include "fdi/core/status.h"
#include "fdi/model/state_space.h"

namespace fdi {

// Residual poles: an explicit list (complex poles in conjugate pairs, written once or twice;
// discrete systems: in the z-plane), or, for the slots the list does not cover, a stability
// degree (continuous: a real pole at sdeg < 0; discrete: at 0 <= sdeg < 1). Chains take slots in
// order; a complex pair that would be split at the end of a chain is replaced there by two
// real poles at its real part.
struct PoleSpec {
  std::vector<Complex> poles;
  double sdeg = 0.0;  // 0: -1 (continuous) or 0.5 (discrete)
};

// The poles a chain of length eta receives (expanded, conjugates included).
std::vector<Complex> chain_poles(const PoleSpec& spec, Index eta, bool discrete);

struct SimpleBasis {
  StateSpace basis;             // block-diagonal chains; row i depends on chain i only
  std::vector<Index> degrees;   // eta_i per row (same row order as basis outputs)
  std::vector<Index> offsets;   // first state of chain i
  Status status = Status::solved;
  std::string message;
  double condition = 1.0;       // of the transformation T
};

// `basis`: a minimal proper left nullspace basis (left_nullspace()); `tol`: rank tolerance
// (<= 0: the tol::rank rule).
SimpleBasis simple_basis(const StateSpace& basis, const PoleSpec& poles, double tol = 0.0);

}  // namespace fdi

// A simple proper left nullspace basis with prescribed poles: every row of the basis has the
// least possible McMillan degree (its left minimal index eta_i), and the poles are nested:
// row i has the first eta_i poles of one common list p_1, p_2, ... . Then any linear
// combination of rows with eta_i <= nu has McMillan degree <= nu, which is how a least-order
// scalar residual generator is formed (exact_detection.h).
//
// Two methods, both starting from the observable realization (A, B, C, D) of a minimal basis
// (E standardized):
//
// chains (Luenberger): the observability rows c_i A^k are selected level by level with pivoting
// (the "crate" selection); T = [q_i, A q_i, ..., A^(eta_i-1) q_i]_i, q_i the column of O_sel^-1
// belonging to the last selected row of output i, puts (A, C) in the dual Luenberger (observer)
// form; an output transformation and an output injection K (the basis becomes M(lambda) Nl(lambda)
// with M = I + C (lambda I - A - K C)^-1 K, still a basis) decouple the chains and give chain i
// the characteristic polynomial prod_{k <= eta_i} (lambda - p_k). Every row is minimal and the
// nesting is exact, but T is a Krylov matrix: its condition (returned) grows exponentially with
// the chain length, and beyond degrees of about 12 the chains lose their structure.
// Cf. Varga 2017, sec. 7.9 (simple bases), Luenberger 1967 (canonical forms).
//
// deflation: orthogonal throughout except small least-squares solves. In the observability
// staircase of (A, C) the longest chains start at the deepest block: the Krylov subspace of A
// from each deepest coordinate vector (Arnoldi, reorthogonalized) is the subspace of one
// longest chain, invariant under some A - K C (K from a consistent least-squares problem, its
// residual is the accuracy of the step). A row that does not see a set W of chains is the
// quotient realization on the orthogonal complement of W, of order n - dim W. The level of the
// longest chains is split off this way and the method recurses on the quotient (the shorter
// chains), down to the level of the least degree, where all chains have the same length and
// every row - and every combination of rows (least_degree_combination) - is realized with
// exactly that degree. Poles are then assigned per row by output injection with the Schur
// method (pole_assignment.h); where that would cut unstable modes of a row of exactly its degree
// or need an injection above 1e4 times ||A|| (the modes of a single-output chain of length ~100
// that its output sees below sqrt(eps) through their eigenvectors, though the chain's Hessenberg
// couplings are of order one), the row, and the initial stabilization of the whole basis, take
// the minimum-energy stabilizing injection of the filter Riccati equation with Q = 0 instead
// (riccati.h: stable modes stay, the others are mirrored; poles not assigned, solved_inaccurate
// with the count). A row above the least level is realized without the shorter
// chains' lift (not implemented), so its order is its degree plus the order of the levels below
// (`orders`); the result is then solved_inaccurate, with the reason.
//
// automatic (default): chains when that is solved (well conditioned), else deflation when it
// gives a usable result, else whatever is usable.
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

enum class SimpleBasisMethod { automatic, chains, deflation };

// The rows of the least degree of a deflation basis: the level's system in observability
// staircase form (all its chains have length `degree`), from which any combination of these
// rows is realized with exactly that degree.
struct LeastDegreeLevel {
  Matrix A, B, C, D;
  std::vector<Index> blocks;    // staircase block sizes (all equal)
  Index degree = 0;
  std::vector<Index> rows;      // the basis rows of this level, in the order of the rows of C
};

struct SimpleBasis {
  StateSpace basis;             // block-diagonal chains; row i depends on chain i only
  std::vector<Index> degrees;   // eta_i per row (same row order as basis outputs)
  std::vector<Index> offsets;   // first state of chain i
  std::vector<Index> orders;    // states of chain i: degrees[i] when row i is minimal
  Status status = Status::not_run;
  std::string message;
  double condition = 1.0;       // chains: of the transformation T; deflation: 1
  double residual = 0.0;        // deflation: largest invariance / decoupling residual, relative
  SimpleBasisMethod method = SimpleBasisMethod::chains;
  LeastDegreeLevel least;       // deflation only (degree 0: none)
  // States of the standard realization removed before either method as unobservable at the rank
  // tolerance (an ill-conditioned E of the descriptor basis: E^-1 puts modes whose weight in the
  // basis is below the tolerance next to large entries). Their sum with sum(orders) is the order.
  Index removed_unobservable = 0;
  // With removed_unobservable > 0: max over fixed complex points lambda of the distance of the
  // result's rows from the row space of the given basis, ||N(lambda) (I - P0(lambda))|| / ||N(lambda)||
  // (P0 the orthogonal projector onto the given basis's row space; the given basis annihilates G,
  // so this is the result's annihilation of G). Above tol::simple_basis_reduction the reduction
  // was an approximation: status solved_inaccurate, the message says so. 0 when nothing was removed.
  double reduction_residual = 0.0;
  // Deflation: rows stabilized by the minimum-energy injection instead of the Schur method, whose
  // poles are therefore not the requested ones (status solved_inaccurate, the message says so).
  Index injected_rows = 0;
};

// `basis`: a minimal proper left nullspace basis (left_nullspace()); `tol`: rank tolerance
// (<= 0: the tol::rank rule).
SimpleBasis simple_basis(const StateSpace& basis, const PoleSpec& poles, double tol = 0.0,
                         SimpleBasisMethod method = SimpleBasisMethod::automatic);

// A row of McMillan degree sb.least.degree that combines the least-degree rows with weights h
// (over sb.least.rows): realized on the quotient by the chains it does not see, poles as
// chain_poles(poles, degree). Its constant part is h' (rows' feedthrough directions); it is a
// nullspace row like h' [those rows] but with its own injection (not the same transfer
// function). Requires sb.method == deflation and sb.least.degree > 0 (std::invalid_argument
// otherwise); a numerical breakdown (a chain shorter than its length, a pole assignment that
// fails) is reported in the status.
struct LeastCombination {
  StateSpace row;
  Status status = Status::not_run;
  std::string message;
  Index injected_rows = 0;  // 1 when the row took the minimum-energy injection (as SimpleBasis)
};
LeastCombination least_degree_combination(const SimpleBasis& sb, const Vector& h, const PoleSpec& poles,
                                          double tol = 0.0);

}  // namespace fdi

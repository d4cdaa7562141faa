// The system pencil S(lambda) = [A - lambda E, B; C, D] of a (descriptor) system: invariant
// zeros, normal rank, and the left Kronecker structure, by orthogonal reductions.
//
// Left reduction (a Kronecker-like form, cf. Beelen & Van Dooren 1988; Varga, "Solving Fault
// Diagnosis Problems", 2017, sec. 10.3; SLICOT AB08ND/AG08BD): orthogonal Q, Z with
//
//     Q S(lambda) Z = [ X(lambda)        *               ]
//                     [    0       Af - lambda Ef        ]      Ef invertible
//                     [    0            Cf               ]
//
// where X(lambda) collects invertible constant blocks, the right Kronecker structure and the
// infinite zeros, and [Af - lambda Ef; Cf] carries exactly the finite zeros and the left
// Kronecker structure of S. A final observability staircase splits it into
//
//     [ Ano - lambda Eno      *      ]
//     [       0          Al - lambda El ]      (Al, El, Cl) observable, El invertible
//     [       0               Cl     ]
//
// The finite zeros are the eigenvalues of (Ano, Eno); the left Kronecker (minimal) indices are
// the observability indices of (Al, El, Cl), their sum is dim(Al); the rows of Q belonging to
// [Al; Cl] give a left nullspace basis of S (used by fdi/nullspace). Normal rank of the
// transfer matrix G = C (lambda E - A)^-1 B + D: p - rows(Cl).
//
// Method: repeatedly (1) column-compress D, (2) eliminate the rows and columns of its full-rank
// part with an orthogonal row transformation mixing state and output rows, (3) compress the
// remaining input matrix B (D = 0 now) over the state rows and turn the state columns that
// lose their lambda into inputs; until no inputs remain. Each pass removes at least one input,
// output or state; every rank decision is an SVD of a thin block. A singular E is first split
// by an SVD of E into an invertible part and algebraic rows/columns, which join the outputs
// and inputs. Cost: O(n^3) per pass plus the staircase (O(n^3) for E = I, O(n^4/p) worst case
// otherwise). Rank tolerance: singular values <= tol are zero; default
// tol::rank(n + p, n + m, scale), scale = max 1-norm of A, E, B, C, D.
#pragma once

#include <vector>

#include "fdi/core/types.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct PencilOptions {
  double tol = 0.0;  // absolute rank tolerance; <= 0: default rule above
};

struct LeftStructure {
  // Left-singular part: [Al - lambda El; Cl], (Al, El, Cl) observable, El invertible.
  Matrix Al, El, Cl;
  // Rows of the orthogonal Q (in the row order of S: n state rows, then p output rows) that map
  // S onto the Al rows (Ql, nl x (n+p)) and onto the Cl rows (Qc, pl x (n+p)).
  Matrix Ql, Qc;
  std::vector<Index> left_indices;  // left Kronecker indices, ascending; size = rows(Cl)
  Matrix Af, Ef;                    // finite part: its eigenvalues are the finite zeros
  Index normal_rank = 0;            // of the transfer matrix G
  double tol = 0.0;                 // rank tolerance used
  double margin = 0.0;              // worst decision gap (kept / discarded singular value)
};

LeftStructure left_structure(const StateSpace& sys, const PencilOptions& opt = {});

// Invariant (transmission and decoupling) zeros of the system: the finite values where S loses
// rank below its normal rank. Returned sorted by real part, then imaginary part.
CVector invariant_zeros(const StateSpace& sys, const PencilOptions& opt = {});

// Normal rank of the transfer matrix of the system.
Index normal_rank(const StateSpace& sys, const PencilOptions& opt = {});

}  // namespace fdi

// Algebraic Riccati equations by the ordered generalized Schur form of the extended pencil.
//
//   discrete (DARE):   A'XA - E'XE - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q = 0,
//                      K = (R + B'XB)^-1 (B'XA + S'),  closed loop  A - BK - lambda E
//   continuous (CARE): A'XE + E'XA - (E'XB + S) R^-1 (B'XE + S') + Q = 0,
//                      K = R^-1 (B'XE + S'),           closed loop  A - BK - lambda E
//
// X is the stabilizing solution (every closed-loop eigenvalue inside the unit circle, resp. in
// the open left half plane); E = I when absent, else E must be invertible (a descriptor plant
// with E nonsingular). The filter (Kalman) equation is the dual: A -> A', B -> C', S the
// process/measurement cross covariance.
//
// Method (Van Dooren, "A generalized eigenvalue approach for solving Riccati equations", SIAM
// J. Sci. Stat. Comput. 2(2), 1981; Arnold & Laub, "Generalized eigenproblem algorithms and
// software for algebraic Riccati equations", Proc. IEEE 72(12), 1984; cf. SLICOT SG02AD): the
// (2n + m) extended symplectic (DARE) or Hamiltonian (CARE) pencil
//     DARE: [A 0 B; -Q E' -S; S' 0 R] - lambda [E 0 0; 0 A' 0; 0 -B' 0]
//     CARE: [A 0 B; -Q -A' -S; S' B' R] - lambda [E 0 0; 0 E' 0; 0 0 0]
// is compressed to 2n x 2n by an orthogonal QR of its last m columns (no R^-1 is formed),
// reduced by QZ (DGGES) and reordered (DTGSEN) so the n stable eigenvalues lead; the leading n
// columns [U1; U2] of Z span the stable deflating subspace and X = U2 (E U1)^-1, symmetrised.
// Everything is orthogonal up to that one n x n solve (LU with partial pivoting), O((2n+m)^3).
// When the residual exceeds the accepted one (an ill-conditioned subspace: ||X|| large), up to
// three Newton steps refine X (Kleinman, "On an iterative technique for Riccati equation
// computations", IEEE TAC 13(1), 1968; Hewer, "An iterative technique for the computation of the
// steady state gains for the discrete optimal regulator", IEEE TAC 16(4), 1971): each solves the
// closed loop's Lyapunov (Stein) equation for the correction, O(n^3).
//
// Numerical aspects: no stabilizing solution exists when the pencil has eigenvalues on the unit
// circle (imaginary axis), i.e. (A, B) is not stabilizable or (A, Q) has an unobservable mode
// there; the count of stable eigenvalues is then not n and the status is no_solution. The
// certificate is the equation's residual relative to the size of its terms (`residual`) and the
// closed-loop spectrum; both are checked against tol::riccati_residual and tol::stability_margin.
#pragma once

#include <string>

#include "fdi/core/status.h"
#include "fdi/core/types.h"

namespace fdi {

struct RiccatiOptions {
  // Accepted relative residual (see RiccatiResult::residual); <= 0: tol::riccati_residual(n).
  // Above it the result is returned as solved_inaccurate.
  double residual_tol = 0.0;
};

struct RiccatiResult {
  Matrix X;                        // n x n symmetric stabilizing solution
  Matrix K;                        // m x n gain (see the formulas above)
  CVector closed_loop;             // the n eigenvalues of A - BK - lambda E
  double residual = 0.0;           // ||equation||_F / (sum of the Frobenius norms of its terms)
  double symmetry = 0.0;           // ||X - X'||_F / ||X||_F before symmetrisation
  int refinement_steps = 0;        // Newton steps taken on an ill-conditioned solution (see below)
  Status status = Status::not_run;
  std::string message;             // why, when not solved
};

// Q n x n symmetric, R m x m symmetric nonsingular (DARE: R + B'XB), S n x m (empty: 0),
// E n x n (empty: identity). Wrong sizes throw std::invalid_argument naming the argument.
RiccatiResult solve_dare(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                         const Matrix& S = Matrix(), const Matrix& E = Matrix(),
                         const RiccatiOptions& options = {});
RiccatiResult solve_care(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                         const Matrix& S = Matrix(), const Matrix& E = Matrix(),
                         const RiccatiOptions& options = {});

}  // namespace fdi

// Thin wrappers of the LAPACK routines Eigen does not provide: QZ with reordering, the real
// Schur form with reordering, eigenvalues with balancing, and the quasi-triangular Sylvester
// equation. Matrices are Eigen column-major, as LAPACK expects. Each wrapper throws
// std::runtime_error only on an illegal argument (a bug); convergence failures are returned.
#pragma once

#include <vector>

#include "fdi/core/types.h"

namespace fdi::lapack {

// Eigenvalues of a general real matrix with balancing (DGEEV, JOBVL = JOBVR = 'N').
// Returns false if the QR algorithm failed to converge.
bool eigenvalues(const Matrix& A, CVector& lambda);

// Generalized eigenvalues of the pencil A - lambda E as pairs (alpha_i, beta_i),
// lambda_i = alpha_i / beta_i; beta_i = 0 marks an infinite eigenvalue (DGGEV).
bool generalized_eigenvalues(const Matrix& A, const Matrix& E, CVector& alpha, Vector& beta);

// Real Schur form A = U T U' (DGEES without sorting). T quasi-upper-triangular.
bool real_schur(const Matrix& A, Matrix& T, Matrix& U);

// Reorders a real Schur form (T, U) so that the eigenvalues with select[i] = true lead
// (DTRSEN). `select` is indexed by the diagonal position; for a 2x2 block both entries must
// agree. Returns false if the reordering failed (eigenvalues too close to swap).
bool reorder_schur(Matrix& T, Matrix& U, const std::vector<int>& select);

// Generalized real Schur form (QZ): Q' A Z = S, Q' E Z = T (DGGES without sorting).
bool qz(const Matrix& A, const Matrix& E, Matrix& S, Matrix& T, Matrix& Q, Matrix& Z);

// Reorders a generalized Schur form so the selected eigenvalues lead (DTGSEN, ijob = 0).
bool reorder_qz(Matrix& S, Matrix& T, Matrix& Q, Matrix& Z, const std::vector<int>& select);

// Eigenvalues (alpha, beta) of a generalized Schur pair (S quasi-triangular, T triangular).
void qz_eigenvalues(const Matrix& S, const Matrix& T, CVector& alpha, Vector& beta);

// Solves op(A) X + sign X op(B) = scale C for quasi-triangular A, B (DTRSYL); X overwrites C.
// transa/transb: 'N' or 'T'. Returns false if A and -sign B have (nearly) common eigenvalues
// (the solution was perturbed); `scale` <= 1 is the scaling applied to avoid overflow.
bool sylvester_quasi_triangular(char transa, char transb, int sign, const Matrix& A,
                                const Matrix& B, Matrix& C, double& scale);

}  // namespace fdi::lapack

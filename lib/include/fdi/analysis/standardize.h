// Conversion of a descriptor system to a standard one, E = I, when it is proper.
//
// E invertible: A_s = E^-1 A, B_s = E^-1 B by a column-pivoted QR solve (cond(E) reported).
// E singular: an SVD U' E V = diag(S, 0) separates the dynamic and algebraic parts; if A22 is
// invertible (index at most one, no impulsive modes) the algebraic states are eliminated:
//   A_s = S^-1 (A11 - A12 A22^-1 A21), B_s = S^-1 (B1 - A12 A22^-1 B2),
//   C_s = C1 - C2 A22^-1 A21,         D_s = D - C2 A22^-1 B2.
// Otherwise the system has a polynomial part (not proper) or a higher index; status failed.
// Rank decisions are absolute: singular values of E <= tol (default tol::rank(n, n, scale of E)),
// of A22 <= tol (default tol::rank(n, n, scale of A and E): an A22 of rounding noise is zero).
// Non-orthogonal by necessity (the result is a different realization); the conditioning of the
// solves is returned so callers can judge. Standard systems are returned unchanged.
#pragma once

#include "fdi/core/status.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct Standardized {
  StateSpace system;
  Status status = Status::not_run;
  std::string message;
  double condition = 1.0;  // estimated condition number of the matrix solved with
};

Standardized standardize(const StateSpace& sys, double tol = 0.0);

}  // namespace fdi

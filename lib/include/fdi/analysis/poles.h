// Poles (finite generalized eigenvalues of A - lambda E) and stability.
//
// Standard systems: eigenvalues of A by the QR algorithm with balancing (LAPACK DGEEV).
// Descriptor systems: the infinite eigenvalues of a singular E are first split off by orthogonal
// deflation (SVD of E, column compression of the constant rows; rank tolerance tol::rank(n, n,
// max 1-norm of A, E)), which also catches those of high-index nilpotent blocks; then QZ (DGGEV)
// on the rest, where eigenvalues with |beta| <= tol::infinite_eigenvalue(n) |alpha| are infinite
// too. Infinite eigenvalues (non-dynamic or impulsive modes) are counted, not returned.
// Stability: every finite pole has Re < -margin (continuous) or |z| < 1 - margin (discrete),
// margin = tol::stability_margin(|pole|) unless given. Infinite poles do not affect stability
// here (an impulsive descriptor system is flagged by `infinite` > 0 for the caller to judge).
#pragma once

#include "fdi/core/status.h"
#include "fdi/core/types.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct Poles {
  CVector finite;       // sorted by decreasing real part (continuous) or modulus (discrete)
  Index infinite = 0;   // number of infinite eigenvalues of the pencil
  Status status = Status::not_run;
};

Poles poles(const StateSpace& sys);

// True if every finite pole is strictly inside the stability region (margin <= 0: default).
bool is_stable(const StateSpace& sys, double margin = 0.0);
bool is_stable(const Poles& p, bool discrete, double margin = 0.0);

}  // namespace fdi

// Frequency response G(lambda) = C (lambda E - A)^-1 B + D at complex points.
//
// Method: one orthogonal reduction up front (Hessenberg form of A for a standard system,
// generalized Schur form of (A, E) by QZ for a descriptor system), then each evaluation solves
// an upper Hessenberg system (lambda T - H) X = B~ in O(n^2 m) by Gaussian elimination with
// partial pivoting along the subdiagonal (cf. Laub 1981, SLICOT TB05AD). Evaluating at a pole
// returns non-finite entries.
#pragma once

#include <vector>

#include "fdi/core/types.h"
#include "fdi/model/state_space.h"

namespace fdi {

class FrequencyResponse {
 public:
  explicit FrequencyResponse(const StateSpace& sys);
  // G(lambda) at a complex point of the s-plane (continuous) or z-plane (discrete).
  CMatrix at(Complex lambda) const;
  // G on the stability boundary at frequency w [rad/s]: s = j w, or z = exp(j w ts).
  CMatrix at_frequency(double w) const;
  // Largest singular value of G at frequency w.
  double sigma_max(double w) const;
  const StateSpace& system() const { return sys_; }

 private:
  StateSpace sys_;
  Matrix H_, T_;   // Hessenberg H (and triangular T; identity for standard systems)
  Matrix Bt_, Ct_; // transformed B and C
  bool descriptor_ = false;
};

// Convenience: G(lambda) without keeping the reduction.
CMatrix frequency_response(const StateSpace& sys, Complex lambda);

// Largest singular value of a complex matrix (0 for an empty one).
double sigma_max(const CMatrix& G);

}  // namespace fdi

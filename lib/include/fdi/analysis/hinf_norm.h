// H-infinity norm ||G||_inf = sup_w sigma_max(G(jw)) (or G(e^{jw ts})) with the peak frequency.
//
// Method: the level-set (bisection-free) iteration of Boyd, Balakrishnan, Bruinsma and
// Steinbuch (1989/1990), cf. SLICOT AB13DD. For a level gamma, the frequencies where some
// singular value of G equals gamma are the imaginary-axis (unit-circle) eigenvalues of
//   continuous: the Hamiltonian matrix H(gamma) (2n; standard systems with gamma well above
//               sigma_max(D)), otherwise the even pencil of size 2n + m + p,
//                 [0 A B 0; A' 0 0 C'; B' 0 -gI D'; 0 C D -gI] - s [0 E 0 0; -E' 0 0 0; 0; 0],
//               which needs no inverse of (g^2 I - D'D) and handles descriptor systems;
//   discrete:   the symplectic pencil [A 0 B 0; 0 E' 0 0; 0 B' -gI D'; C 0 D -gI]
//                 - z [E 0 0 0; 0 A' 0 C'; 0; 0].
// Starting from the lower bound gamma_lb = max sigma_max over {0, infinity (Nyquist), |poles|},
// each step tests gamma = (1 + 2 rel_tol) gamma_lb; if there are crossings, sigma_max at the
// midpoints of consecutive crossing frequencies raises gamma_lb (quadratic convergence). The
// returned value is always attained (sigma_max at `peak_frequency` equals it) and, on
// status solved, no crossing exists at (1 + 2 rel_tol) value, i.e. the relative error is
// below 2 rel_tol (default 1e-12). Eigenvalues count as crossings when their distance to
// the boundary is below imag_tol relative to their size (default 1e-6; false positives only
// cost an evaluation). Cost: O(n^3) per iteration (QR/QZ), typically 3..8 iterations.
//
// Improper descriptor systems (a pole at infinity that minimal_descriptor_realization keeps:
// G has a polynomial part, e.g. y = s u): value = peak_frequency = +inf, stable = false, message
// "improper: a pole at infinity" (a level-set iteration would return a large finite number, the
// gain at the highest frequency it samples). Non-dynamic and uncontrollable or unobservable
// infinite eigenvalues do not make a system improper.
// Unstable systems: the H-infinity norm is infinite (value = +inf, stable = false); with
// allow_unstable the L-infinity norm (the same supremum) is computed when no pole lies on the
// boundary.
#pragma once

#include <limits>

#include "fdi/core/status.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct HinfOptions {
  double rel_tol = 0.0;        // <= 0: tol::hinf_relative (1e-12)
  double imag_tol = 0.0;       // <= 0: 1e-6
  int max_iterations = 60;
  bool allow_unstable = false; // compute the L-infinity norm of an unstable system
};

struct HinfResult {
  double value = 0.0;
  double peak_frequency = 0.0;  // rad/s; +inf when the peak is at infinite frequency
  double upper_bound = 0.0;     // certified: no crossing at this level
  bool stable = true;
  int iterations = 0;
  Status status = Status::not_run;
  std::string message;
};

HinfResult hinf_norm(const StateSpace& sys, const HinfOptions& opt = {});

}  // namespace fdi

// Whitening of a residual generator's output under a plant's noise (issue 19, item 1b): the
// generator r = Q [y; u] (exact, approximate, robust, any discrete generator) becomes
// e_w = W^-1 r = (W^-1 Q) [y; u], with e_w white and of identity covariance without faults, so the
// statistical tests of the runtime (chi2, cusum, glr) and their thresholds from theory apply.
//
// The noise (the scenario's, as the simulator applies it): the discrete plant (a continuous one
// by ZOH at ts, w held over each sample)
//     x[k+1] = A x[k] + Bw w[k] + ...,   y[k] = C x[k] + Dw w[k] + v[k] + ...,
// w ~ N(0, Qw), v ~ N(0, Rv) white and independent. With n = [w; v] = N^1/2 xi (xi ~ N(0, I)),
// N = diag(Qw, Rv), the noise part of r is the output of the cascade plant -> Q_y:
//     z = [x; xq],  z+ = [A 0; Bqy C Aq] z + [Bw 0; Bqy Dw Bqy] n,   r = [Dqy C  Cq] z + [Dqy Dw  Dqy] n,
// reduced to its minimal part G = (Ag, Bg, Cg, Dg) (minimal_realization.h: orthogonal
// staircases; plant modes the residual does not see leave here, e.g. the integrators an exact
// generator decouples). Ag must be stable (else r is not stationary: status no_solution).
//   - The stationary covariance of r: Sigma_r = Cg Pg Cg' + Dg Dg', Ag Pg Ag' - Pg + Bg Bg' = 0
//     (lyapunov.h, Bartels-Stewart on the real Schur form).
//   - The spectral factor of r's spectrum by its innovation model (Anderson & Moore, "Optimal
//     Filtering", 1979, ch. 4 and 9): the filter DARE of (Ag, Cg) with Q = Bg Bg', R = Dg Dg',
//     S = Bg Dg' (riccati.h, ordered QZ of the extended pencil) gives X, the innovation covariance
//     Sigma = Cg X Cg' + R and the gain L = (Ag X Cg' + S) Sigma^-1, so that r = W e with
//     W(z) = (I + Cg (zI - Ag)^-1 L) Sigma^1/2 and e white of identity covariance. Its inverse,
//         zh+ = (Ag - L Cg) zh + L r,   e_w = Sigma^-1/2 (r - Cg zh)
//     (stable: the closed loop of the stabilizing solution), cascaded after Q, is the whitened
//     generator (then reduced by minimal_realization: the filter's states that copy Q's leave).
//   - When G has no dynamics (order 0) r is white already and the whitening is the static
//     Sigma_r^-1/2 (symmetric, by the eigendecomposition) on Q's output.
// The certificate: the covariance of e_w and its autocovariances at lags 1 .. kWhitenessLags
// from the closed form of the noise -> e_w cascade (Lambda_0 = C P C' + D D', Lambda_l =
// C A^(l-1) (A P C' + B D')), whose deviations from I and 0 are returned.
//
// Numerical aspects: one Lyapunov equation and one DARE of the minimal noise order m (O(m^3)),
// two minimal realizations. Sigma_r singular (residual entries that are combinations of each
// other under the noise, or a residual the noise does not reach) cannot be whitened: status
// failed with the reason. The faults' and inputs' paths are multiplied by W^-1 (invertible and
// stable): decoupling and the generator's signature (as a whole) are unchanged.
#pragma once

#include <string>

#include "fdi/analysis/lyapunov.h"
#include "fdi/analysis/riccati.h"
#include "fdi/analysis/staircase.h"
#include "fdi/core/status.h"
#include "fdi/model/state_space.h"
#include "fdi/synthesis/kalman_innovation.h"

namespace fdi {

inline constexpr int kWhitenessLags = 10;  // lags of the certificate's autocovariances

struct WhiteningOptions {
  RiccatiOptions riccati;
  StaircaseOptions staircase;  // the rank decisions of the minimal realizations
};

struct Whitening {
  StateSpace generator;           // [Q's inputs] -> e_w, discrete at Q's ts, Q's input/output names
  Matrix covariance;              // p x p stationary covariance Sigma_r of r (before whitening)
  Matrix innovation_covariance;   // p x p Sigma of r's innovation (= covariance when static)
  Matrix gain;                    // m x p L of the innovation model (empty when static)
  Index noise_order = 0;          // m: the order of the minimal noise -> r realization
  bool static_whitening = false;  // r white already: e_w = Sigma_r^-1/2 r
  double lyapunov_residual = 0.0;
  double riccati_residual = 0.0;  // 0 when static
  double identity_error = 0.0;    // max |Cov(e_w) - I| (entries), from the closed form
  double lag_error = 0.0;         // max |Cov(e_w[k + l], e_w[k])| over l = 1 .. kWhitenessLags
  Status status = Status::not_run;
  std::string message;
};

// Q: discrete generator (inputs named after `plant`'s outputs and other signals; an input with a
// plant output's name reads that output, the others, e.g. controls, carry no noise). plant:
// discrete at Q's ts, its w inputs (group "w") and outputs carrying Qw (nw x nw) and Rv (ny x ny),
// symmetric >= 0. A descriptor Q or plant is standardized first. std::invalid_argument naming the
// argument for a continuous Q or plant, another ts, wrong covariance sizes or a covariance that is
// not symmetric positive semidefinite ("Qw", "Rv").
Whitening whiten_generator(const StateSpace& Q, const StateSpace& plant, const KalmanNoise& noise,
                           const WhiteningOptions& options = {});

}  // namespace fdi

// The steady-state Kalman innovation generator: a whitened residual for a plant with noise.
//
// The plant (continuous plants discretized by ZOH at ts: w held over each sample, as the
// scenarios drive it; discrete plants at their own ts)
//     E x[k+1] = A x[k] + Bu u[k] + Bw w[k] + Bf f[k] (+ Bd d[k]),   w ~ N(0, Qw) white
//         y[k] = C x[k] + Du u[k] + Dw w[k] + Df f[k] + v[k],       v ~ N(0, Rv) white
// has the one-step predictor
//     E xh[k+1] = A xh[k] + Bu u[k] + L e[k],   e[k] = y[k] - C xh[k] - Du u[k]
// with P the stabilizing solution of the filter DARE (the dual of riccati.h's equation:
// A -> A', B -> C', E -> E', Q = Bw Qw Bw', R = Rv + Dw Qw Dw', S = Bw Qw Dw'), the innovation
// covariance Sigma = C P C' + R and the gain L = (A P C' + S) Sigma^-1. Without faults e is white
// with covariance Sigma (Anderson & Moore, "Optimal Filtering", 1979, ch. 4 and 5); the generator
// outputs the whitened innovation e_w = W e, W = Sigma^-1/2 (symmetric inverse square root by the
// eigendecomposition), so e_w ~ N(0, I) and |e_w|^2 ~ chi2(ny) at each sample: the residual the
// statistical tests of the runtime (chi2, cusum) assume.
//
// As a residual generator r = Q(z) [y; u]:
//     E xh+ = (A - L C) xh + [L, Bu - L Du] [y; u],   e_w = -W C xh + W [I, -Du] [y; u].
// The disturbances d are not decoupled (they act like faults); the signature is the weak
// structure of the internal form Rf = Q [Gf; 0] (structure_matrix.h).
//
// Numerical aspects: the DARE by the ordered QZ of the extended symplectic pencil (riccati.h),
// O((2n + ny)^3); no stabilizing solution (status no_solution) when (C, A) has an undetectable
// mode on the unit circle that the noise does not excite (e.g. an integrator that no w drives
// and no output sees).
#pragma once

#include <string>

#include "fdi/analysis/riccati.h"
#include "fdi/core/status.h"
#include "fdi/synthesis/residual_generator.h"

namespace fdi {

struct KalmanNoise {
  Matrix Qw;  // nw x nw covariance of the w inputs (per sample), symmetric >= 0
  Matrix Rv;  // ny x ny covariance of the measurement noise, symmetric >= 0
};

struct KalmanInnovationOptions {
  // Sample time [s] for a continuous plant (ZOH); a discrete plant keeps its own and ts must be
  // 0 or equal to it.
  double ts = 0.0;
  RiccatiOptions riccati;
};

struct KalmanInnovation {
  ResidualGenerator generator;  // Q: [y; u] -> e_w (discrete at ts), internal form and signature
  StateSpace plant;             // the discrete plant the filter is designed on
  Matrix P;                     // n x n prediction error covariance (the DARE solution)
  Matrix L;                     // n x ny predictor gain
  Matrix Sigma;                 // ny x ny innovation covariance
  Matrix W;                     // ny x ny whitening Sigma^-1/2
  RiccatiResult riccati;        // the certificate (residual, closed loop A - L C)
  Status status = Status::not_run;
  std::string message;
};

// `fp.plant` continuous (with options.ts > 0) or discrete. std::invalid_argument when a
// covariance has the wrong size, is not symmetric positive semidefinite, or R = Rv + Dw Qw Dw' is
// not positive definite (message names "Qw" or "Rv").
KalmanInnovation kalman_innovation(const FaultPlant& fp, const KalmanNoise& noise,
                                   const KalmanInnovationOptions& options = {});

// M is size x size, finite, symmetric and positive semidefinite (definite when `definite`) to
// the rank tolerance of its scale; else std::invalid_argument "<what> must be ..." / "<what> is
// not symmetric" / "... positive (semi)definite".
void check_noise_covariance(const Matrix& M, Index size, const std::string& what, bool definite);

}  // namespace fdi

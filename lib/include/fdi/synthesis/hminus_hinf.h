// Mixed H-/H-infinity fault detection observer over the parameter box: the design of Wang, Yang &
// Liu, "An LMI approach to H- index and mixed H-/H-inf fault detection observer design",
// Automatica 43 (2007), with the finite-frequency H- condition of the generalized KYP lemma
// (Iwasaki & Hara, "Generalized KYP lemma: unified frequency domain inequalities with design
// applications", IEEE TAC 50, 2005) and the H-infinity condition at every vertex of the
// polytope of robust_lmi.h (parameter_polytope).
//
// Residual generator (observer form, nominal matrices, as robust_lmi_filter):
//     xh' = A0 xh + Bu0 u + L (y - C0 xh - Du0 u),   r = V (y - C0 xh - Du0 u)   (q = ny residuals).
// Design: maximise beta subject to
//   (H-)   sigma_min(Grf(jw)) > beta for every w in the band [w1, w2], Grf = the nominal f -> r:
//          (Ae, Bfe, Ce, Dfe) = (A0 - L C0, Bf - L Df, V C0, V Df);
//   (Hinf) ||(u, d, w) -> r||_inf < gamma at every point of the box: the Bounded Real Lemma of the
//          (x, e) error system of robust_lmi.h (f left out, no reference) at every vertex with one
//          common Lyapunov matrix diag(P1, P2) (P1 and x only when A or C is uncertain).
// H- by the GKYP lemma (continuous time, middle-frequency range, wc = (w1 + w2)/2): with
// N = [Ae Bfe], E = [I 0], K = [Ce Dfe], Hermitian P and Q >= 0,
//     N*PE + E*PN - N*QN + j wc (N*QE - E*QN) - w1 w2 E*QE - K*K + diag(0, beta^2 I) < 0
// implies Grf(jw)* Grf(jw) > beta^2 I on the band. It is concave in (L, V) through -N*QN and -K*K;
// both are replaced by their linearisation at the current gains (Nk, Kk):
//     -X*QX <= -(Nk*QX + X*QNk - Nk*QNk)    (from (X - Nk)*Q(X - Nk) >= 0),
// a convex restriction that is exact at the current gains (the paper's iterative LMI scheme).
// Each iteration is two SDPs (solve_sdp), each of which keeps the current point feasible, so the
// LMI's beta never decreases:
//   step A: L fixed; unknowns P1, P2, P, Q, V, beta^2 (every term linear);
//   step B: P1, P2, P, Q fixed; unknowns L, V, beta^2 (the P2 L and Q N products are then linear).
// Complex Hermitian LMIs enter the real solver by the embedding [Re -Im; Im Re] (the same
// definiteness). The coefficient matrices are taken from the affine maps by evaluation at the
// unit vectors (exact for an affine map, up to rounding of the order eps |F|).
// Stop: when beta grows by less than stall_tolerance (relative, default 1e-3) over an iteration,
// or after max_iterations. Scaling: r -> c r scales beta and gamma alike, so only beta/gamma
// matters; gamma <= 0 means gamma = 1 (beta is then the ratio).
//
// Certificates of the gains as written (not of the solver's claim):
//  - gamma_guaranteed = gamma when every vertex BRL is strictly negative at the final (P1, P2, L,
//    V) (Cholesky of -F - tau I, tau = 100 eps max|F| N) and P1, P2 > 0 likewise: then the bound
//    holds at EVERY parameter point (multi-affinity, robust_lmi.h). Also the H-inf norm
//    (hinf_norm, Hamiltonian level sets) at every vertex, gamma_vertex_max <= gamma.
//  - beta: sigma_min of Grf on a uniform grid of grid_points frequencies in [w1, w2] (ends
//    included) gives beta_grid (an upper estimate of the band's H- index); the certified `beta`
//    is the level l = beta_grid (1 - 1e-6), else the LMI's beta, for which (i) sigma_min(Grf) > l
//    at the band's ends (singular values) and (ii) the Hamiltonian matrix of Grf~ Grf - l^2 I has
//    no eigenvalue j w with w in [w1, w2] (no singular value crosses l inside the band; imaginary
//    test 1e-6 relative, as hinf_norm): then sigma_min > l on the whole band. Neither passes:
//    beta = 0 with status solved_inaccurate and the message says so.
// Needs nf <= ny (the H- index of a wide map is 0) and a continuous-time plant.
// Cost: per SDP m unknowns (step A: about 2 n^2 + n(n+1) + ny^2 + 1) and LMIs of order
// n1 + n + nv + q per vertex plus 2(n + nf) and 2n: the cube of m per Newton step.
#pragma once

#include <string>
#include <vector>

#include "fdi/core/status.h"
#include "fdi/core/types.h"
#include "fdi/solvers/lmi_problem.h"
#include "fdi/solvers/sdp_barrier.h"
#include "fdi/synthesis/residual_generator.h"
#include "fdi/synthesis/robust_lmi.h"

namespace fdi {

struct HminusHinfOptions {
  double w1 = 0.0, w2 = 0.0;  // the band [rad/s]: 0 <= w1 < w2 < inf (std::invalid_argument else)
  double gamma = 0.0;         // the H-inf bound; <= 0: 1 (beta is then beta/gamma)
  int max_iterations = 30;    // iterations (A + B steps), >= 1
  double stall_tolerance = 0.0;  // stop when beta_k - beta_{k-1} <= this * beta_{k-1}; <= 0: 1e-3
  int grid_points = 0;        // frequencies of the certificate's grid; <= 0: 2000
  double unknowns_box = 0.0;  // |x_i| <= this on the matrix unknowns of every SDP; <= 0: 1e6
  solvers::SdpOptions sdp;    // gap_tolerance <= 0 here: 1e-7; objective_scale <= 0: gamma^2
  Matrix L0;                  // initial gain (n x ny); empty: stabilize_by_injection(A0, C0) (0 if A0 is stable)
  // The cap on one SDP's work, unknowns^2 x sum of the squared LMI orders of the scheme's first SDP
  // (robust_lmi.h's cost model; every later SDP is about as large): above it hminus_hinf_observer
  // throws InputError(model file, "parameters", ...) before any solve. <= 0: kMaxRobustLmiWork.
  double max_work = 0.0;
};

struct HminusHinfStep {
  char step = 'A';               // 'A' (L fixed) or 'B' (Lyapunov matrices fixed)
  solvers::SdpStatus status = solvers::SdpStatus::failed;
  double beta = 0.0;             // the LMI's beta after the step (the kept point)
  int newton = 0;                // Newton steps of the SDP
  bool accepted = false;         // strictly feasible and not below the previous beta
};

struct HminusHinfResult {
  Status status = Status::not_run;
  std::string message;
  ResidualGenerator generator;   // Q: [y; u] -> r, "hminus_hinf"
  Matrix L, V;
  Matrix P1, P2;                 // the common Lyapunov matrix diag(P1, P2) of the vertex BRLs (P1 empty without x)
  double gamma = 0.0;            // the bound imposed
  double gamma_guaranteed = 0.0; // gamma when the final vertex LMIs certify it, else +inf
  double gamma_vertex_max = 0.0; // max over the vertices of ||(u, d, w) -> r||_inf (hinf_norm)
  double beta_lmi = 0.0;         // sqrt of the LMI's beta^2 at the final point (0 if negative)
  double beta_initial = 0.0;     // the LMI's beta after the first step
  double beta = 0.0;             // certified lower bound of sigma_min(Grf) on the band (see above)
  double beta_grid = 0.0;        // min over the grid of sigma_min(Grf(jw))
  double beta_frequency = 0.0;   // where the grid minimum is
  double sigma_w1 = 0.0, sigma_w2 = 0.0;  // sigma_min(Grf) at the band's ends
  bool hamiltonian_certified = false;     // the level `beta` passed the Hamiltonian test
  int iterations = 0;            // completed iterations (A + B)
  Index vertices = 0;
  bool state_in_lmi = false;
  std::vector<HminusHinfStep> steps;
  solvers::SdpStatus sdp_status = solvers::SdpStatus::failed;  // of the last accepted step
  double w1 = 0.0, w2 = 0.0;
};

// The design. Throws std::invalid_argument for a bad band or options, a discrete plant, nf > ny,
// or no u/d/w channel reaching r at any vertex (the H-inf bound would not bound V).
HminusHinfResult hminus_hinf_observer(const ParameterPolytope& poly, const HminusHinfOptions& options = {});

// The first SDP of the design (step A at the initial gains, linearised at V0), for export to
// SDPA and an independent re-solution (the objective maximises beta^2, the last unknown).
solvers::LmiProblem hminus_hinf_first_problem(const ParameterPolytope& poly, const HminusHinfOptions& options = {});

// H- index of a stable or unstable G over [w1, w2] on a grid: min over grid_points uniform
// frequencies (ends included) of sigma_min(G(jw)); `at` receives the argmin.
double hminus_index_grid(const StateSpace& G, double w1, double w2, int grid_points, double* at = nullptr);
// True when sigma_min(G(jw)) > level on all of [w1, w2]: above at the ends and no eigenvalue j w,
// w in [w1, w2], of the Hamiltonian of G~ G - level^2 I (level > 0, continuous G with D'D - level^2 I invertible).
bool hminus_band_certified(const StateSpace& G, double w1, double w2, double level);

}  // namespace fdi

#include "fdi/synthesis/whitening.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/analysis/standardize.h"
#include "fdi/core/tolerance.h"

namespace fdi {
namespace {

// A standard (E = I) copy of a discrete system; std::invalid_argument naming `what` otherwise.
StateSpace whiten_standard(const StateSpace& sys, const char* what) {
  if (!sys.is_discrete()) throw std::invalid_argument(std::string("whiten_generator: ") + what + " must be discrete");
  if (!sys.is_descriptor()) return sys;
  Standardized s = standardize(sys);
  if (!usable(s.status))
    throw std::invalid_argument(std::string("whiten_generator: ") + what + " is not proper: " + s.message);
  return s.system;
}

// M^1/2 and M^-1/2 of a symmetric M by its eigendecomposition (eigenvalues clamped at 0 for the
// square root; the inverse only for M positive definite, checked by the caller).
Matrix whiten_sqrt_psd(const Matrix& M) {
  const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (M + M.transpose()));
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
}

// Sigma^-1/2 when Sigma is positive definite beyond the rank tolerance of its scale; false else.
bool whiten_inverse_sqrt(const Matrix& Sigma, Matrix& out) {
  const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (Sigma + Sigma.transpose()));
  const double tol = tol::rank(Sigma.rows(), Sigma.cols(), tol::scale_of(Sigma));
  if (!(es.eigenvalues().minCoeff() > tol)) return false;
  out = es.eigenvectors() * es.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  return true;
}

// The covariance and the largest autocovariance entry at lags 1 .. kWhitenessLags of the output
// of (A, B, C, D) driven by white noise of identity covariance (A stable).
void whiten_autocovariance(const StateSpace& s, Matrix& lag0, double& lag_max) {
  const Matrix BB = s.B() * s.B().transpose();
  const Matrix P = s.order() > 0 ? lyapunov_discrete(s.A(), BB).X : Matrix(0, 0);
  lag0 = s.C() * P * s.C().transpose() + s.D() * s.D().transpose();
  lag_max = 0.0;
  if (s.order() == 0) return;
  Matrix G = s.A() * P * s.C().transpose() + s.B() * s.D().transpose();  // Lambda_l = C A^(l-1) G
  for (int l = 1; l <= kWhitenessLags; ++l) {
    lag_max = std::max(lag_max, (s.C() * G).cwiseAbs().maxCoeff());
    G = s.A() * G;
  }
}

}  // namespace

Whitening whiten_generator(const StateSpace& Q_in, const StateSpace& plant_in, const KalmanNoise& noise,
                           const WhiteningOptions& options) {
  Whitening out;
  const StateSpace Q = whiten_standard(Q_in, "Q");
  const StateSpace plant = whiten_standard(plant_in, "plant");
  if (!tol::same_sample_time(Q.ts(), plant.ts()))
    throw std::invalid_argument("whiten_generator: the plant's sample time differs from Q's");
  const std::vector<Index> iw = plant.input_indices("w");
  const Index n = plant.order(), ny = plant.num_outputs(), nw = static_cast<Index>(iw.size());
  const Index nq = Q.order(), p = Q.num_outputs();
  check_noise_covariance(noise.Qw, nw, "whiten_generator: Qw", false);
  check_noise_covariance(noise.Rv, ny, "whiten_generator: Rv", false);
  if (p < 1) throw std::invalid_argument("whiten_generator: Q has no outputs");

  // Q's columns reading plant outputs, placed at those outputs.
  Matrix Bqy = Matrix::Zero(nq, ny), Dqy = Matrix::Zero(p, ny);
  for (Index j = 0; j < Q.num_inputs(); ++j)
    for (Index i = 0; i < ny; ++i)
      if (Q.inputs()[static_cast<std::size_t>(j)].name == plant.outputs()[static_cast<std::size_t>(i)].name) {
        Bqy.col(i) += Q.B().col(j);
        Dqy.col(i) += Q.D().col(j);
      }
  Matrix Bw(n, nw), Dw(ny, nw);
  for (Index k = 0; k < nw; ++k) {
    Bw.col(k) = plant.B().col(iw[static_cast<std::size_t>(k)]);
    Dw.col(k) = plant.D().col(iw[static_cast<std::size_t>(k)]);
  }
  // n = [w; v] = Nh xi.
  Matrix N = Matrix::Zero(nw + ny, nw + ny);
  N.topLeftCorner(nw, nw) = noise.Qw;
  N.bottomRightCorner(ny, ny) = noise.Rv;
  const Matrix Nh = whiten_sqrt_psd(N);

  // The noise -> r cascade and its minimal part.
  Matrix Az = Matrix::Zero(n + nq, n + nq), Bn(n + nq, nw + ny), Cz(p, n + nq), Dn(p, nw + ny);
  Az.topLeftCorner(n, n) = plant.A();
  Az.bottomLeftCorner(nq, n) = Bqy * plant.C();
  Az.bottomRightCorner(nq, nq) = Q.A();
  Bn.topLeftCorner(n, nw) = Bw;
  Bn.topRightCorner(n, ny).setZero();
  Bn.bottomLeftCorner(nq, nw) = Bqy * Dw;
  Bn.bottomRightCorner(nq, ny) = Bqy;
  Cz.leftCols(n) = Dqy * plant.C();
  Cz.rightCols(nq) = Q.C();
  Dn.leftCols(nw) = Dqy * Dw;
  Dn.rightCols(ny) = Dqy;
  const StateSpace G = minimal_realization(StateSpace(Az, Bn * Nh, Cz, Dn * Nh, Q.ts()), options.staircase).system;
  const Index m = G.order();
  out.noise_order = m;
  if (m > 0 && !is_stable(G, tol::stability_margin(static_cast<double>(m)))) {
    out.status = Status::no_solution;
    out.message = "the residual is not stationary under this noise (its noise response has a pole on or outside "
                  "the unit circle)";
    return out;
  }

  // Stationary covariance.
  const Matrix BB = G.B() * G.B().transpose(), DD = G.D() * G.D().transpose();
  Matrix Pg(0, 0);
  if (m > 0) {
    const LyapunovResult ly = lyapunov_discrete(G.A(), BB);
    if (!usable(ly.status)) {
      out.status = Status::failed;
      out.message = "the Stein equation of the residual's covariance failed";
      return out;
    }
    Pg = ly.X;
    out.lyapunov_residual = ly.residual;
  }
  out.covariance = G.C() * Pg * G.C().transpose() + DD;
  out.covariance = (0.5 * (out.covariance + out.covariance.transpose())).eval();
  Matrix Wh;
  if (!whiten_inverse_sqrt(out.covariance, Wh)) {
    out.status = Status::failed;
    out.message = "the residual's stationary covariance is singular (the noise does not reach every residual "
                  "direction, or residual entries are combinations of each other): it cannot be whitened";
    return out;
  }

  StateSpace whitened;
  if (m == 0) {  // r = Dg xi: white already
    out.static_whitening = true;
    out.innovation_covariance = out.covariance;
    whitened = StateSpace(Q.A(), Q.B(), Wh * Q.C(), Wh * Q.D(), Q.ts());
  } else {
    const RiccatiResult ric = solve_dare(G.A().transpose(), G.C().transpose(), BB, DD,
                                         G.B() * G.D().transpose(), Matrix(), options.riccati);
    out.riccati_residual = ric.residual;
    if (!usable(ric.status)) {
      out.status = ric.status == Status::no_solution ? Status::no_solution : Status::failed;
      out.message = "no innovation model of the residual (filter Riccati equation): " + ric.message;
      return out;
    }
    const Matrix L = ric.K.transpose();
    out.gain = L;
    out.innovation_covariance = G.C() * ric.X * G.C().transpose() + DD;
    out.innovation_covariance = (0.5 * (out.innovation_covariance + out.innovation_covariance.transpose())).eval();
    if (!whiten_inverse_sqrt(out.innovation_covariance, Wh)) {
      out.status = Status::failed;
      out.message = "the residual's innovation covariance is singular: some residual direction is predictable "
                    "from its past and cannot be whitened";
      return out;
    }
    // [xq; zh]: xq+ = Aq xq + Bq s, zh+ = L Cq xq + (Ag - L Cg) zh + L Dq s, e_w = Wh (Cq xq - Cg zh + Dq s).
    Matrix Ac = Matrix::Zero(nq + m, nq + m), Bc(nq + m, Q.num_inputs()), Cc(p, nq + m);
    Ac.topLeftCorner(nq, nq) = Q.A();
    Ac.bottomLeftCorner(m, nq) = L * Q.C();
    Ac.bottomRightCorner(m, m) = G.A() - L * G.C();
    Bc.topRows(nq) = Q.B();
    Bc.bottomRows(m) = L * Q.D();
    Cc.leftCols(nq) = Wh * Q.C();
    Cc.rightCols(m) = -Wh * G.C();
    whitened = StateSpace(Ac, Bc, Cc, Wh * Q.D(), Q.ts());
  }
  whitened.set_inputs(Q.inputs());
  whitened.set_outputs(Q.outputs());
  out.generator = minimal_realization(whitened, options.staircase).system;
  out.generator.set_inputs(Q.inputs());
  out.generator.set_outputs(Q.outputs());

  // The certificate: the noise -> e_w map of the whitened generator, from the same plant.
  {
    const StateSpace& W = out.generator;
    Matrix Bwy = Matrix::Zero(W.order(), ny), Dwy = Matrix::Zero(p, ny);
    for (Index j = 0; j < W.num_inputs(); ++j)
      for (Index i = 0; i < ny; ++i)
        if (W.inputs()[static_cast<std::size_t>(j)].name == plant.outputs()[static_cast<std::size_t>(i)].name) {
          Bwy.col(i) += W.B().col(j);
          Dwy.col(i) += W.D().col(j);
        }
    const Index nwo = W.order();
    Matrix Ae = Matrix::Zero(n + nwo, n + nwo), Be(n + nwo, nw + ny), Ce(p, n + nwo), De(p, nw + ny);
    Ae.topLeftCorner(n, n) = plant.A();
    Ae.bottomLeftCorner(nwo, n) = Bwy * plant.C();
    Ae.bottomRightCorner(nwo, nwo) = W.A();
    Be.topLeftCorner(n, nw) = Bw;
    Be.topRightCorner(n, ny).setZero();
    Be.bottomLeftCorner(nwo, nw) = Bwy * Dw;
    Be.bottomRightCorner(nwo, ny) = Bwy;
    Ce.leftCols(n) = Dwy * plant.C();
    Ce.rightCols(nwo) = W.C();
    De.leftCols(nw) = Dwy * Dw;
    De.rightCols(ny) = Dwy;
    const StateSpace E = minimal_realization(StateSpace(Ae, Be * Nh, Ce, De * Nh, Q.ts()), options.staircase).system;
    Matrix lag0;
    whiten_autocovariance(E, lag0, out.lag_error);
    out.identity_error = (lag0 - Matrix::Identity(p, p)).cwiseAbs().maxCoeff();
  }
  out.status = Status::solved;
  return out;
}

}  // namespace fdi

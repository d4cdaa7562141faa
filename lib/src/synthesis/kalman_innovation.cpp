#include "fdi/synthesis/kalman_innovation.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fdi/analysis/discretize.h"
#include "fdi/core/tolerance.h"

namespace fdi {

void check_noise_covariance(const Matrix& M, Index size, const std::string& w, bool definite) {
  if (M.rows() != size || M.cols() != size)
    throw std::invalid_argument(w + " must be " + std::to_string(size) + " x " + std::to_string(size));
  if (!M.allFinite()) throw std::invalid_argument(w + " must be finite");
  if (size == 0) return;
  const double scale = tol::scale_of(M);
  const double tol = tol::rank(size, size, scale);
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > tol) throw std::invalid_argument(w + " is not symmetric");
  const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (M + M.transpose()));
  const double lmin = es.eigenvalues().minCoeff();
  if (definite ? !(lmin > tol) : lmin < -tol)
    throw std::invalid_argument(w + (definite ? " is not positive definite" : " is not positive semidefinite"));
}

namespace {

void check_covariance(const Matrix& M, Index size, const char* name, bool definite) {
  check_noise_covariance(M, size, std::string("kalman_innovation: ") + name, definite);
}

Matrix columns(const Matrix& M, const std::vector<Index>& idx) {
  Matrix out(M.rows(), static_cast<Index>(idx.size()));
  for (std::size_t k = 0; k < idx.size(); ++k) out.col(static_cast<Index>(k)) = M.col(idx[k]);
  return out;
}

}  // namespace

KalmanInnovation kalman_innovation(const FaultPlant& fp_in, const KalmanNoise& noise,
                                   const KalmanInnovationOptions& options) {
  KalmanInnovation out;
  const StateSpace& given = fp_in.plant;
  if (given.is_discrete()) {
    if (options.ts > 0 && !tol::same_sample_time(options.ts, given.ts()))
      throw std::invalid_argument("kalman_innovation: ts differs from the discrete plant's sample time");
    out.plant = given;
  } else {
    if (!(options.ts > 0)) throw std::invalid_argument("kalman_innovation: ts must be > 0 for a continuous plant");
    out.plant = c2d(given, options.ts);
  }
  const FaultPlant fp = fault_plant(out.plant);
  const StateSpace& P = fp.plant;
  const Index n = P.order(), ny = fp.ny, nu = fp.nu, nw = fp.nw;
  check_covariance(noise.Qw, nw, "Qw", false);
  check_covariance(noise.Rv, ny, "Rv", false);

  const std::vector<Index> iu = P.input_indices("u"), iw = P.input_indices("w");
  const Matrix Bu = columns(P.B(), iu), Du = columns(P.D(), iu);
  const Matrix Bw = columns(P.B(), iw), Dw = columns(P.D(), iw);
  const Matrix Qn = Bw * noise.Qw * Bw.transpose();
  const Matrix Rn = noise.Rv + Dw * noise.Qw * Dw.transpose();
  const Matrix Sn = Bw * noise.Qw * Dw.transpose();
  check_covariance(Rn, ny, "Rv + Dw Qw Dw' (the measurement noise seen at the outputs)", true);

  const Matrix& A = P.A();
  const Matrix& C = P.C();
  const Matrix Et = P.is_descriptor() ? Matrix(P.E().transpose()) : Matrix();
  out.riccati = solve_dare(A.transpose(), C.transpose(), Qn, Rn, Sn, Et, options.riccati);
  if (!usable(out.riccati.status)) {
    out.status = out.riccati.status == Status::no_solution ? Status::no_solution : Status::failed;
    out.message = "no steady-state Kalman filter (the pair (C, A) is not detectable, or a mode on the unit circle "
                  "is not excited by the noise): " + out.riccati.message;
    return out;
  }
  out.P = out.riccati.X;
  out.L = out.riccati.K.transpose();
  out.Sigma = C * out.P * C.transpose() + Rn;
  out.Sigma = (0.5 * (out.Sigma + out.Sigma.transpose())).eval();
  const Eigen::SelfAdjointEigenSolver<Matrix> es(out.Sigma);
  if (!(es.eigenvalues().minCoeff() > 0)) {
    out.status = Status::failed;
    out.message = "the innovation covariance is not positive definite";
    return out;
  }
  out.W = es.eigenvectors() * es.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
          es.eigenvectors().transpose();

  // The generator [y; u] -> e_w.
  Matrix Br(n, ny + nu), Dr(ny, ny + nu);
  Br.leftCols(ny) = out.L;
  Br.rightCols(nu) = Bu - out.L * Du;
  Dr.leftCols(ny) = out.W;
  Dr.rightCols(nu) = -out.W * Du;
  const Matrix Ar = A - out.L * C, Cr = -out.W * C;
  StateSpace Q = P.is_descriptor() ? StateSpace(Ar, P.E(), Br, Cr, Dr, P.ts()) : StateSpace(Ar, Br, Cr, Dr, P.ts());
  Signals in = P.outputs();
  for (Index j : iu) in.push_back(P.inputs()[static_cast<std::size_t>(j)]);
  Q.set_inputs(std::move(in));
  Q.set_outputs(numbered_signals("e", ny, "r"));
  ResidualGenerator& rg = out.generator;
  rg.Q = std::move(Q);
  certify_generator(fp, rg, iu);
  out.status = out.riccati.status;
  out.message = out.riccati.message;
  return out;
}

}  // namespace fdi

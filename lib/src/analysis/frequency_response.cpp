#include "fdi/analysis/frequency_response.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "fdi/core/lapack.h"

namespace fdi {

FrequencyResponse::FrequencyResponse(const StateSpace& sys) : sys_(sys) {
  const Index n = sys.order();
  descriptor_ = sys.is_descriptor();
  if (n == 0) return;
  if (!descriptor_) {
    Eigen::HessenbergDecomposition<Matrix> hd(sys.A());
    const Matrix U = hd.matrixQ();
    H_ = hd.matrixH();
    T_ = Matrix::Identity(n, n);
    Bt_ = U.transpose() * sys.B();
    Ct_ = sys.C() * U;
  } else {
    Matrix Q, Z;
    lapack::qz(sys.A(), sys.E(), H_, T_, Q, Z);  // Q' A Z = H (quasi-triangular), Q' E Z = T
    Bt_ = Q.transpose() * sys.B();
    Ct_ = sys.C() * Z;
  }
}

CMatrix FrequencyResponse::at(Complex lambda) const {
  const Index n = sys_.order(), m = sys_.num_inputs(), p = sys_.num_outputs();
  CMatrix G = sys_.D().cast<Complex>();
  if (n == 0 || m == 0 || p == 0) return G;
  // Solve (lambda T - H) X = Bt, with (lambda T - H) upper Hessenberg: eliminate the
  // subdiagonal by row interchanges and Gaussian elimination (partial pivoting).
  CMatrix M = lambda * T_.cast<Complex>() - H_.cast<Complex>();
  CMatrix X = Bt_.cast<Complex>();
  for (Index k = 0; k + 1 < n; ++k) {
    if (std::abs(M(k + 1, k)) > std::abs(M(k, k))) {
      M.row(k).tail(n - k).swap(M.row(k + 1).tail(n - k));
      X.row(k).swap(X.row(k + 1));
    }
    if (M(k + 1, k) != Complex(0.0)) {
      const Complex l = M(k + 1, k) / M(k, k);
      M.row(k + 1).tail(n - k - 1) -= l * M.row(k).tail(n - k - 1);
      M(k + 1, k) = 0.0;
      X.row(k + 1) -= l * X.row(k);
    }
  }
  X = M.triangularView<Eigen::Upper>().solve(X);
  G += Ct_.cast<Complex>() * X;
  return G;
}

CMatrix FrequencyResponse::at_frequency(double w) const {
  if (sys_.is_discrete()) return at(std::polar(1.0, w * sys_.ts()));
  return at(Complex(0.0, w));
}

double FrequencyResponse::sigma_max(double w) const { return fdi::sigma_max(at_frequency(w)); }

CMatrix frequency_response(const StateSpace& sys, Complex lambda) {
  return FrequencyResponse(sys).at(lambda);
}

double sigma_max(const CMatrix& G) {
  if (G.size() == 0) return 0.0;
  if (!G.allFinite()) return std::numeric_limits<double>::infinity();
  if (G.rows() == 1 || G.cols() == 1) return G.norm();
  Eigen::JacobiSVD<CMatrix> svd(G);
  return svd.singularValues()(0);
}

}  // namespace fdi

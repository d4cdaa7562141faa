#include "fdi/analysis/dc_gain.h"

#include <Eigen/QR>

#include "fdi/core/tolerance.h"

namespace fdi {

std::optional<Matrix> dc_gain(const StateSpace& sys) {
  const Index n = sys.order();
  if (n == 0) return sys.D();
  const Matrix M = (sys.is_discrete() ? sys.E() : Matrix::Zero(n, n)) - sys.A();
  Eigen::ColPivHouseholderQR<Matrix> qr(M);
  qr.setThreshold(tol::rank(n, n, 1.0));
  if (qr.rank() < n) return std::nullopt;
  return Matrix(sys.C() * qr.solve(sys.B()) + sys.D());
}

}  // namespace fdi

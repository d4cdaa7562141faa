#include "fdi/estimation/state_variable_filter.h"

#include <cmath>
#include <stdexcept>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <unsupported/Eigen/MatrixFunctions>
#pragma GCC diagnostic pop

namespace fdi::estimation {

StateVariableFilter::StateVariableFilter(int order, double bandwidth, double ts)
    : n_(order), w_(bandwidth), ts_(ts) {
  if (order < 1) throw std::invalid_argument("StateVariableFilter: the order must be >= 1");
  if (!(bandwidth > 0) || !std::isfinite(bandwidth))
    throw std::invalid_argument("StateVariableFilter: the bandwidth must be > 0");
  if (!(ts > 0) || !std::isfinite(ts)) throw std::invalid_argument("StateVariableFilter: ts must be > 0");
  const Index n = order;
  // Companion form of (s + w)^n y = w^n u in the states y, y', ..., y^(n-1).
  Matrix A = Matrix::Zero(n, n);
  for (Index i = 0; i + 1 < n; ++i) A(i, i + 1) = 1.0;
  top_ = Vector::Zero(n);
  double binom = 1.0;  // binom(n, k)
  for (Index k = 0; k < n; ++k) {
    if (k > 0) binom = binom * static_cast<double>(n - k + 1) / static_cast<double>(k);
    top_(k) = -binom * std::pow(w_, static_cast<double>(n - k));
  }
  A.row(n - 1) = top_.transpose();
  wn_ = std::pow(w_, static_cast<double>(n));
  Vector b = Vector::Zero(n);
  b(n - 1) = wn_;
  Matrix M = Matrix::Zero(n + 2, n + 2);
  M.topLeftCorner(n, n) = A * ts;
  M.block(0, n, n, 1) = b * ts;
  M(n, n + 1) = 1.0;
  const Matrix X = M.exp();
  Phi_ = X.topLeftCorner(n, n);
  G1_ = X.block(0, n, n, 1);
  G2_ = X.block(0, n + 1, n, 1);
  x_ = Vector::Zero(n);
  tmp_ = Vector::Zero(n);
}

long StateVariableFilter::settle_samples() const {
  return static_cast<long>(std::ceil(5.0 * n_ / (w_ * ts_)));
}

void StateVariableFilter::reset(double u0) {
  x_.setZero();
  x_(0) = u0;
  u_prev_ = u0;
  started_ = true;
}

void StateVariableFilter::step(double u, double* out) {
  if (!started_) reset(u);
  else {
    tmp_.noalias() = Phi_ * x_;
    x_ = tmp_ + G1_ * u_prev_ + G2_ * (u - u_prev_);
  }
  u_prev_ = u;
  for (int k = 0; k < n_; ++k) out[k] = x_(k);
  out[n_] = top_.dot(x_) + wn_ * u;
}

}  // namespace fdi::estimation

// The one comparison helper of the test suite: absolute/relative, NaN-aware, equal up to a
// scale, same subspace. Each returns a testing::AssertionResult that says what differed.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

#include "fdi/core/eigen_instances.h"  // tests that include no engine header (solvers/)

namespace fdi::test {

// ||a - b||_F <= atol + rtol * max(||a||_F, ||b||_F); NaN in the same positions compare equal.
template <typename DA, typename DB>
testing::AssertionResult near(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b,
                              double rtol, double atol = 0.0) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return testing::AssertionFailure() << "sizes differ: " << a.rows() << "x" << a.cols()
                                       << " vs " << b.rows() << "x" << b.cols();
  using std::isnan;
  double diff2 = 0, na2 = 0, nb2 = 0;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const auto x = a(i, j);
      const auto y = b(i, j);
      const bool xn = std::isnan(std::abs(x)), yn = std::isnan(std::abs(y));
      if (xn || yn) {
        if (xn != yn) return testing::AssertionFailure() << "NaN mismatch at (" << i << "," << j << ")";
        continue;
      }
      diff2 += std::norm(x - y);
      na2 += std::norm(x);
      nb2 += std::norm(y);
    }
  const double diff = std::sqrt(diff2), scale = std::max(std::sqrt(na2), std::sqrt(nb2));
  if (diff <= atol + rtol * scale) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "||a-b|| = " << diff << " > " << atol << " + " << rtol
                                     << " * " << scale << " (relative " << diff / scale << ")";
}

inline testing::AssertionResult near(double a, double b, double rtol, double atol = 0.0) {
  if (std::isnan(a) && std::isnan(b)) return testing::AssertionSuccess();
  const double d = std::abs(a - b);
  if (d <= atol + rtol * std::max(std::abs(a), std::abs(b))) return testing::AssertionSuccess();
  return testing::AssertionFailure() << a << " vs " << b << ": |diff| = " << d << " (relative "
                                     << d / std::max(std::abs(a), std::abs(b)) << ")";
}

// a = c b for some scalar c != 0 (e.g. a residual generator is unique up to scaling).
template <typename DA, typename DB>
testing::AssertionResult equal_up_to_scale(const Eigen::MatrixBase<DA>& a,
                                           const Eigen::MatrixBase<DB>& b, double rtol) {
  using Scalar = typename DA::Scalar;
  const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> va =
      Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(a.derived().eval().data(), a.size());
  const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> vb =
      Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(b.derived().eval().data(), b.size());
  if (va.size() != vb.size()) return testing::AssertionFailure() << "sizes differ";
  const Scalar c = vb.dot(va) / vb.squaredNorm();
  const double r = (va - c * vb).norm();
  if (r <= rtol * va.norm()) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "not parallel: residual " << r / va.norm();
}

// The column spaces of a and b (full column rank) coincide: the largest principal angle is
// below `tol` (sin of the angle, from the orthogonal projector).
template <typename DA, typename DB>
testing::AssertionResult same_subspace(const Eigen::MatrixBase<DA>& a,
                                       const Eigen::MatrixBase<DB>& b, double tol) {
  using M = Eigen::Matrix<typename DA::Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return testing::AssertionFailure() << "sizes differ";
  Eigen::HouseholderQR<M> qa(a.derived().eval()), qb(b.derived().eval());
  const M Qa = qa.householderQ() * M::Identity(a.rows(), a.cols());
  const M Qb = qb.householderQ() * M::Identity(b.rows(), b.cols());
  const double s = (Qb - Qa * (Qa.adjoint() * Qb)).norm();
  if (s <= tol) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "subspaces differ: ||(I - Pa) Qb|| = " << s;
}

}  // namespace fdi::test

// Batch least squares: exact recovery, the covariance from the triangular factor against the
// normal equations (a well-conditioned case, where they are accurate), the variance against a
// Monte Carlo spread, rank deficiency named.
#include "fdi/estimation/least_squares.h"

#include <gtest/gtest.h>

#include <random>

#include "matrix_compare.h"

namespace fdi::estimation {
namespace {

using test::near;

TEST(LeastSquares, NoiseFreeDataGiveTheParametersExactly) {
  std::mt19937 g(1);
  std::normal_distribution<double> n01;
  Matrix X(200, 5);
  for (Index i = 0; i < X.rows(); ++i)
    for (Index j = 0; j < X.cols(); ++j) X(i, j) = n01(g);
  Vector th(5);
  th << 1.5, -2, 0.25, 3, -0.125;
  const auto r = least_squares(X, X * th);
  EXPECT_EQ(r.status, Status::solved) << r.message;
  EXPECT_TRUE(near(r.theta, th, 1e-13));
  EXPECT_LT(r.rss, 1e-24);
  EXPECT_EQ(r.rank, 5);
}

TEST(LeastSquares, CovarianceFromTheFactorEqualsTheNormalEquations) {
  std::mt19937 g(2);
  std::normal_distribution<double> n01;
  Matrix X(80, 4);
  for (Index i = 0; i < X.rows(); ++i)
    for (Index j = 0; j < X.cols(); ++j) X(i, j) = n01(g) * (1 + j);
  Vector y(80);
  for (Index i = 0; i < 80; ++i) y(i) = n01(g);
  const auto r = least_squares(X, y);
  const Matrix G = (X.transpose() * X).inverse();
  EXPECT_TRUE(near(r.variance, r.sigma2 * G.diagonal(), 1e-12));
  EXPECT_NEAR(r.sigma2, (y - X * r.theta).squaredNorm() / 76.0, 1e-14);
  // inverse_gram_diagonal on its own.
  Eigen::HouseholderQR<Matrix> qr(X);
  const Matrix R = qr.matrixQR().topRows(4).triangularView<Eigen::Upper>();
  EXPECT_TRUE(near(inverse_gram_diagonal(R), G.diagonal(), 1e-12));
}

TEST(LeastSquares, VarianceMatchesTheSpreadOverNoiseRealisations) {
  std::mt19937 g(3);
  std::normal_distribution<double> n01;
  Matrix X(60, 3);
  for (Index i = 0; i < X.rows(); ++i)
    for (Index j = 0; j < X.cols(); ++j) X(i, j) = n01(g);
  const Vector th = Vector::Ones(3);
  const double sigma = 0.1;
  const int runs = 4000;
  Vector mean = Vector::Zero(3), sq = Vector::Zero(3), predicted = Vector::Zero(3);
  for (int k = 0; k < runs; ++k) {
    Vector y = X * th;
    for (Index i = 0; i < y.size(); ++i) y(i) += sigma * n01(g);
    const auto r = least_squares(X, y);
    mean += r.theta;
    sq += r.theta.cwiseProduct(r.theta);
    predicted += r.variance;
  }
  mean /= runs;
  const Vector spread = sq / runs - mean.cwiseProduct(mean);
  predicted /= runs;
  for (Index j = 0; j < 3; ++j) EXPECT_NEAR(spread(j) / predicted(j), 1.0, 0.08) << j;
}

TEST(LeastSquares, RankDeficiencyNamesTheParameter) {
  Matrix X(10, 3);
  for (Index i = 0; i < 10; ++i) {
    X(i, 0) = i;
    X(i, 1) = 1;
    X(i, 2) = 2.0 * i;  // = 2 * column 0
  }
  const auto r = least_squares(X, X.col(0), {0.0, {"a", "b", "c"}});
  EXPECT_EQ(r.status, Status::no_solution);
  EXPECT_EQ(r.rank, 2);
  EXPECT_NE(r.message.find("not identifiable"), std::string::npos) << r.message;
  EXPECT_TRUE(r.message.find(" a") != std::string::npos || r.message.find(" c") != std::string::npos) << r.message;
  EXPECT_TRUE(near(X * r.theta, X.col(0), 1e-12));  // still a least-squares solution
}

TEST(LeastSquares, MisuseThrows) {
  EXPECT_THROW(least_squares(Matrix::Zero(3, 2), Vector::Zero(4)), std::invalid_argument);
  Matrix X = Matrix::Ones(3, 2);
  X(1, 1) = std::nan("");
  EXPECT_THROW(least_squares(X, Vector::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace fdi::estimation

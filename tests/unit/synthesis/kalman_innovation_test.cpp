// The Kalman innovation generator certified by what the innovation must be: the whitened
// innovation of a simulated noisy plant (1e5 seeded samples, Gaussian process noise with a
// feedthrough, i.e. cross-correlated with the measurement noise) has identity covariance and no
// autocorrelation within the 99 % bounds of the sample statistics (family-wise over all the
// statistics checked, Bonferroni); it does not react to the controls; it sees the faults.
#include "fdi/synthesis/kalman_innovation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "fdi/core/tolerance.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

// The standard normal quantile at 1 - q (q small), by bisection on erfc.
double normal_upper_quantile(double q) {
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Signals named(const char* prefix, Index n, const char* group) { return numbered_signals(prefix, n, group); }

// A discrete plant with u, w, f inputs (groups) and a w feedthrough.
StateSpace noisy_plant(test::Rng& rng, Index n, Index ny, Index nu, Index nw) {
  const Matrix A = test::matrix_with_eigenvalues(rng, {Complex(0.9, 0.3), Complex(-0.5, 0), Complex(0.97, 0)});
  const Index nn = A.rows();
  EXPECT_EQ(nn, n);
  const Index nf = 1;
  Matrix B(n, nu + nw + nf), D = Matrix::Zero(ny, nu + nw + nf);
  B << rng.normal(n, nu), rng.normal(n, nw), rng.normal(n, nf);
  D.block(0, nu, ny, nw) = 0.5 * rng.normal(ny, nw);
  D.block(0, 0, ny, nu) = rng.normal(ny, nu);
  StateSpace P(A, B, rng.normal(ny, n), D, 0.1);
  Signals in = named("u", nu, "u");
  for (const auto& s : named("w", nw, "w")) in.push_back(s);
  for (const auto& s : named("f", nf, "f")) in.push_back(s);
  P.set_inputs(in);
  P.set_outputs(named("y", ny, "y"));
  return P;
}

TEST(KalmanInnovation, WhitenedInnovationIsWhiteWithUnitCovariance) {
  test::Rng rng(1919);
  const Index n = 4, ny = 2, nu = 1, nw = 2;
  const StateSpace plant = noisy_plant(rng, n, ny, nu, nw);
  KalmanNoise noise;
  noise.Qw = Eigen::Vector2d(0.3, 1.2).asDiagonal();
  noise.Rv = Eigen::Vector2d(0.02, 0.05).asDiagonal();
  const KalmanInnovation k = kalman_innovation(fault_plant(plant), noise);
  ASSERT_EQ(k.status, Status::solved) << k.message;
  EXPECT_LE(k.riccati.residual, tol::riccati_residual(n, ny));
  EXPECT_EQ(k.generator.signature, std::vector<int>{1});
  EXPECT_LE(k.generator.decoupling_residual, 1e-12);  // e does not react to u
  EXPECT_TRUE(test::near(k.W * k.Sigma * k.W.transpose(), Matrix::Identity(ny, ny), 1e-13));

  // Simulate 1e5 samples of plant and generator with seeded Gaussian noise; the largest sample
  // statistic (covariance - I, cross-correlations at lags 1..5) in units of its standard deviation.
  const std::size_t N = 100000;
  const Index lags = 5;
  const int stats = static_cast<int>(ny * (ny + 1) / 2 + lags * ny * ny);
  const double z99 = normal_upper_quantile(0.01 / (2.0 * stats));  // family-wise 99 %
  const auto worst_statistic = [&](const StateSpace& Q, Matrix& cov) {
    std::mt19937_64 g(20261224);
    std::normal_distribution<double> nd(0.0, 1.0);
    const Matrix Lq = Eigen::LLT<Matrix>(noise.Qw).matrixL(), Lr = Eigen::LLT<Matrix>(noise.Rv).matrixL();
    const Matrix& A = plant.A();
    const Matrix Bu = plant.B().leftCols(nu), Bw = plant.B().middleCols(nu, nw);
    const Matrix Du = plant.D().leftCols(nu), Dw = plant.D().middleCols(nu, nw);
    Vector x = Vector::Zero(n), xh = Vector::Zero(Q.order()), z(ny + nu);
    Matrix E(ny, static_cast<Index>(N));
    const std::size_t burn = 2000;
    for (std::size_t t = 0; t < N + burn; ++t) {
      Vector w(nw), v(ny), u(nu);
      for (Index i = 0; i < nw; ++i) w(i) = nd(g);
      for (Index i = 0; i < ny; ++i) v(i) = nd(g);
      u(0) = std::sin(0.01 * static_cast<double>(t));  // a known control the innovation ignores
      w = Lq * w;
      v = Lr * v;
      const Vector y = plant.C() * x + Du * u + Dw * w + v;
      z << y, u;
      const Vector e = Q.C() * xh + Q.D() * z;
      xh = Q.A() * xh + Q.B() * z;
      x = A * x + Bu * u + Bw * w;
      if (t >= burn) E.col(static_cast<Index>(t - burn)) = e;
    }
    const double Nd = static_cast<double>(N);
    cov = E * E.transpose() / Nd;
    double worst = 0;
    for (Index i = 0; i < ny; ++i)
      for (Index j = 0; j <= i; ++j) {
        const double sd = i == j ? std::sqrt(2.0 / Nd) : std::sqrt(1.0 / Nd);
        worst = std::max(worst, std::abs(cov(i, j) - (i == j ? 1.0 : 0.0)) / sd);
      }
    for (Index l = 1; l <= lags; ++l) {
      const Matrix R = E.rightCols(static_cast<Index>(N) - l) * E.leftCols(static_cast<Index>(N) - l).transpose() / Nd;
      worst = std::max(worst, R.cwiseAbs().maxCoeff() * std::sqrt(Nd));
    }
    return worst;
  };
  Matrix cov;
  const double worst = worst_statistic(k.generator.Q, cov);
  std::printf("kalman innovation: covariance [%.4f %.4f; %.4f %.4f], worst |statistic| %.2f sd (bound %.2f)\n",
              cov(0, 0), cov(0, 1), cov(1, 0), cov(1, 1), worst, z99);
  EXPECT_LE(worst, z99);
  // The test has power: the same whitening with half the Kalman gain (a suboptimal predictor)
  // leaves a correlated innovation far outside the bounds.
  const StateSpace& Q = k.generator.Q;
  Matrix Bh = Q.B();
  Bh.leftCols(ny) *= 0.5;
  Bh.rightCols(nu) = plant.B().leftCols(nu) - 0.5 * k.L * plant.D().leftCols(nu);
  const StateSpace half(plant.A() - 0.5 * k.L * plant.C(), Bh, Q.C(), Q.D(), Q.ts());
  Matrix cov_half;
  const double worst_half = worst_statistic(half, cov_half);
  std::printf("kalman innovation with half the gain: worst |statistic| %.1f sd\n", worst_half);
  EXPECT_GT(worst_half, 3 * z99);
}

TEST(KalmanInnovation, ContinuousPlantIsDiscretizedAtTs) {
  test::Rng rng(7);
  StateSpace d = noisy_plant(rng, 4, 2, 1, 2);
  // A continuous plant with the same structure: its ZOH model at ts is what the filter uses.
  StateSpace c(Matrix(-Matrix::Identity(4, 4) + 0.3 * rng.normal(4, 4)), d.B(), d.C(), d.D());
  c.set_inputs(d.inputs());
  c.set_outputs(d.outputs());
  KalmanNoise noise{Matrix::Identity(2, 2), 0.01 * Matrix::Identity(2, 2)};
  KalmanInnovationOptions o;
  o.ts = 0.05;
  const KalmanInnovation k = kalman_innovation(fault_plant(c), noise, o);
  ASSERT_EQ(k.status, Status::solved) << k.message;
  EXPECT_DOUBLE_EQ(k.generator.Q.ts(), 0.05);
  EXPECT_DOUBLE_EQ(k.plant.ts(), 0.05);
  for (const Complex& l : k.riccati.closed_loop) EXPECT_LT(std::abs(l), 1.0);
  EXPECT_THROW(kalman_innovation(fault_plant(c), noise), std::invalid_argument);  // no ts
}

TEST(KalmanInnovation, BadCovariancesAndUndetectablePairs) {
  test::Rng rng(3);
  const StateSpace plant = noisy_plant(rng, 4, 2, 1, 2);
  const FaultPlant fp = fault_plant(plant);
  EXPECT_THROW(kalman_innovation(fp, {Matrix::Identity(3, 3), Matrix::Identity(2, 2)}), std::invalid_argument);
  EXPECT_THROW(kalman_innovation(fp, {-Matrix::Identity(2, 2), Matrix::Identity(2, 2)}), std::invalid_argument);
  // No measurement noise and no w feedthrough on the outputs: R singular.
  StateSpace nofeed = plant.with_matrices(plant.A(), plant.E(), plant.B(), plant.C(), Matrix::Zero(2, 4));
  EXPECT_THROW(kalman_innovation(fault_plant(nofeed), {Matrix::Identity(2, 2), Matrix::Zero(2, 2)}),
               std::invalid_argument);
  // A mode at z = 1 that no output sees and no noise drives: no stationary filter.
  Matrix A(2, 2), B(2, 2), C(1, 2), D = Matrix::Zero(1, 2);
  A << 1.0, 0.0, 0.0, 0.5;
  B << 0.0, 0.0, 1.0, 1.0;
  C << 0.0, 1.0;
  StateSpace u(A, B, C, D, 0.1);
  u.set_inputs({{"w1", "w", ""}, {"f1", "f", ""}});
  u.set_outputs(named("y", 1, "y"));
  const KalmanInnovation k = kalman_innovation(fault_plant(u), {Matrix::Identity(1, 1), Matrix::Identity(1, 1)});
  EXPECT_EQ(k.status, Status::no_solution);
  EXPECT_FALSE(k.message.empty());
}

}  // namespace
}  // namespace fdi

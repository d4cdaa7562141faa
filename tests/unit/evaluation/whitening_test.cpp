// Whitening of an exact residual generator (fdi/synthesis/whitening.h) certified by what its output
// must be: on a seeded noisy plant (process noise w with a feedthrough, measurement noise v), 1e5
// simulated samples of the whitened residual have identity covariance and no autocorrelation at lags
// 1..5 within the 99 % bounds of the sample statistics (family-wise over all the statistics,
// Bonferroni); the chi-square test at P = 1e-3 per sample, of one sample (|e_w|^2 against the
// chi2(p) quantile) and of a window of 10 (against chi2(10 p)), alarms at a rate inside its 99 %
// binomial interval. The same checks reject the generator before whitening and one scaled by
// Sigma_r^-1/2 alone (static whitening of a coloured residual: its one-sample chi2 rate is right,
// its autocorrelation and its window-10 rate are not), so they can fail. The whitened generator still decouples the control and still sees the fault.
#include "fdi/synthesis/whitening.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "fdi/core/tolerance.h"
#include "fdi/evaluation/chi_square.h"
#include "fdi/synthesis/exact_detection.h"
#include "random_systems.h"

namespace fdi {
namespace {

double whiten_test_upper_quantile(double q) {  // standard normal, by bisection on erfc
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// A discrete plant (ts 0.1) with 3 outputs, a control, a noise input with feedthrough and a fault.
StateSpace whiten_test_plant() {
  test::Rng rng(1919);
  const Matrix A = test::matrix_with_eigenvalues(rng, {Complex(0.9, 0.3), Complex(-0.5, 0), Complex(0.8, 0)});
  const Index n = A.rows(), ny = 3;
  Matrix B(n, 3), D = Matrix::Zero(ny, 3);
  B << rng.normal(n, 1), rng.normal(n, 1), rng.normal(n, 1);
  D.col(1) = 0.5 * rng.normal(ny, 1);
  StateSpace P(A, B, rng.normal(ny, n), D, 0.1);
  P.set_inputs({{"u1", "u", ""}, {"w1", "w", ""}, {"f1", "f", ""}});
  P.set_outputs(numbered_signals("y", ny, "y"));
  return P;
}

struct WhitenRun {
  Matrix E;          // p x N residual samples
  double worst = 0;  // the largest |statistic| in standard deviations
  long alarms = 0;   // samples with |r|^2 above the chi2(p) quantile of P
  long alarms10 = 0; // samples with the sum of the last 10 |r|^2 above the chi2(10 p) quantile of P
  double lo10 = 0, hi10 = 0;  // their rate's 99 % batch-means interval (100 batches: alarms cluster)
};

// N samples of plant + generator Q (inputs [y; u]) under the noise, after a burn-in; the sample
// covariance against I and the cross-correlations at lags 1..lags against 0, in units of their
// standard deviations; the chi-square exceedances at P.
WhitenRun whiten_test_run(const StateSpace& plant, const StateSpace& Q, const KalmanNoise& noise, std::size_t N,
                          Index lags, double P, double fault = 0.0) {
  std::mt19937_64 g(20261224);
  std::normal_distribution<double> nd(0.0, 1.0);
  const Index n = plant.order(), ny = plant.num_outputs(), p = Q.num_outputs();
  const double sw = std::sqrt(noise.Qw(0, 0));
  const Vector sv = noise.Rv.diagonal().cwiseSqrt();
  Vector x = Vector::Zero(n), xq = Vector::Zero(Q.order()), z(ny + 1), in(3);
  WhitenRun out;
  out.E.resize(p, static_cast<Index>(N));
  const double th = chi2_quantile_sf(P, static_cast<double>(p));
  const double th10 = chi2_quantile_sf(P, 10.0 * static_cast<double>(p));
  double ring[10] = {0};
  std::vector<double> batch(100, 0.0);
  double sum10 = 0;
  const std::size_t burn = 2000;
  for (std::size_t t = 0; t < N + burn; ++t) {
    in << std::sin(0.01 * static_cast<double>(t)), sw * nd(g), fault;
    Vector v(ny);
    for (Index i = 0; i < ny; ++i) v(i) = sv(i) * nd(g);
    const Vector y = plant.C() * x + plant.D() * in + v;
    z << y, in(0);
    const Vector r = Q.C() * xq + Q.D() * z;
    xq = Q.A() * xq + Q.B() * z;
    x = plant.A() * x + plant.B() * in;
    if (t < burn) continue;
    out.E.col(static_cast<Index>(t - burn)) = r;
    if (r.squaredNorm() > th) ++out.alarms;
    const std::size_t k = t - burn;
    sum10 += r.squaredNorm() - ring[k % 10];
    ring[k % 10] = r.squaredNorm();
    if (k >= 9 && sum10 > th10) {
      ++out.alarms10;
      batch[k * 100 / N] += 1;
    }
  }
  const double Nd = static_cast<double>(N);
  double bm = 0, bs = 0;
  for (double& b : batch) b /= Nd / 100, bm += b / 100;
  for (double b : batch) bs += (b - bm) * (b - bm);
  const double bh = 2.576 * std::sqrt(bs / 99 / 100);
  out.lo10 = bm - bh;
  out.hi10 = bm + bh;
  const Matrix cov = out.E * out.E.transpose() / Nd;
  for (Index i = 0; i < p; ++i)
    for (Index j = 0; j <= i; ++j) {
      const double sd = i == j ? std::sqrt(2.0 / Nd) : std::sqrt(1.0 / Nd);
      out.worst = std::max(out.worst, std::abs(cov(i, j) - (i == j ? 1.0 : 0.0)) / sd);
    }
  for (Index l = 1; l <= lags; ++l) {
    const Matrix R = out.E.rightCols(static_cast<Index>(N) - l) * out.E.leftCols(static_cast<Index>(N) - l).transpose() / Nd;
    out.worst = std::max(out.worst, R.cwiseAbs().maxCoeff() * std::sqrt(Nd));
  }
  return out;
}

TEST(Whitening, WhitenedExactGeneratorIsWhiteWithUnitCovariance) {
  const StateSpace plant = whiten_test_plant();
  DetectionOptions o;
  o.rdim = 2;
  const DetectionResult d = exact_fault_detection(fault_plant(plant), o);
  ASSERT_TRUE(usable(d.status)) << d.message;
  const StateSpace& Q = d.generator.Q;
  ASSERT_EQ(Q.num_outputs(), 2);
  KalmanNoise noise{Matrix::Constant(1, 1, 0.8), Eigen::Vector3d(0.02, 0.05, 0.03).asDiagonal()};
  const Whitening w = whiten_generator(Q, plant, noise);
  ASSERT_EQ(w.status, Status::solved) << w.message;
  EXPECT_FALSE(w.static_whitening);  // an exact generator with dynamics colours the noise
  // The closed-form certificate: Cov(e_w) = I and no autocovariance at lags 1..10.
  EXPECT_LT(w.identity_error, 1e-9);
  EXPECT_LT(w.lag_error, 1e-9);
  EXPECT_LE(w.riccati_residual, tol::riccati_residual(w.noise_order, 2));

  const std::size_t N = 100000;
  const Index lags = 5, p = 2;
  const int stats = static_cast<int>(p * (p + 1) / 2 + lags * p * p);
  const double z99 = whiten_test_upper_quantile(0.01 / (2.0 * stats));  // family-wise 99 %
  const double P = 1e-3, Nd = static_cast<double>(N);
  const double half = 2.576 * std::sqrt(P * (1 - P) / Nd);  // 99 % binomial interval (normal approximation)
  const WhitenRun white = whiten_test_run(plant, w.generator, noise, N, lags, P);
  const double rate = static_cast<double>(white.alarms) / Nd, rate10 = static_cast<double>(white.alarms10) / (Nd - 9);
  std::printf("whitened exact generator (order %ld -> %ld): worst |statistic| %.2f sd (bound %.2f); chi2 P 1e-3: "
              "rate %.3g (99 %% [%.3g, %.3g]), window 10: %.3g (99 %% batch means [%.3g, %.3g])\n",
              static_cast<long>(Q.order()), static_cast<long>(w.generator.order()), white.worst, z99, rate, P - half,
              P + half, rate10, white.lo10, white.hi10);
  EXPECT_LE(white.worst, z99);
  EXPECT_GE(rate, P - half);
  EXPECT_LE(rate, P + half);
  EXPECT_LE(white.lo10, P);  // window-10 alarms cluster: the interval from batch means
  EXPECT_GE(white.hi10, P);

  // Power: the raw residual, and the raw residual scaled by Sigma_r^-1/2 (right covariance, still
  // coloured), fail the same checks.
  const WhitenRun raw = whiten_test_run(plant, Q, noise, N, lags, P);
  const Eigen::SelfAdjointEigenSolver<Matrix> es(w.covariance);
  const Matrix S = es.eigenvectors() * es.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  const StateSpace scaled(Q.A(), Q.B(), S * Q.C(), S * Q.D(), Q.ts());
  const WhitenRun stat = whiten_test_run(plant, scaled, noise, N, lags, P);
  const double stat10 = static_cast<double>(stat.alarms10) / (Nd - 9);
  std::printf("  before whitening: worst %.1f sd; Sigma_r^-1/2 alone: worst %.1f sd, chi2 rate %.3g, window 10: %.3g\n",
              raw.worst, stat.worst, static_cast<double>(stat.alarms) / Nd, stat10);
  EXPECT_GT(raw.worst, 3 * z99);
  EXPECT_GT(stat.worst, 3 * z99);
  EXPECT_GT(stat.lo10, P);

  // Decoupling kept: without noise, the control leaves e_w at rounding level; a fault shows.
  KalmanNoise none{Matrix::Zero(1, 1), Matrix::Zero(3, 3)};
  const WhitenRun quiet = whiten_test_run(plant, w.generator, none, 2000, 1, P);
  EXPECT_LT(quiet.E.cwiseAbs().maxCoeff(), 1e-9);
  const WhitenRun faulty = whiten_test_run(plant, w.generator, none, 2000, 1, P, 1.0);
  EXPECT_GT(faulty.E.cwiseAbs().maxCoeff(), 0.1);
}

TEST(Whitening, StaticGeneratorOfWhiteNoiseIsScaledOnly) {
  // r = y - C x with x known is not available; an order-0 generator reading two outputs of a plant
  // without dynamics sees white noise: the whitening is the static Sigma_r^-1/2.
  StateSpace plant(Matrix(0, 0), Matrix(0, 1), Matrix(2, 0), Matrix::Constant(2, 1, 1.0), 0.1);
  plant.set_inputs({{"w1", "w", ""}});
  plant.set_outputs(numbered_signals("y", 2, "y"));
  Matrix D(1, 2);
  D << 1.0, -2.0;
  StateSpace Q(Matrix(0, 0), Matrix(0, 2), Matrix(1, 0), D, 0.1);
  Q.set_inputs(plant.outputs());
  Q.set_outputs(numbered_signals("r", 1, "r"));
  KalmanNoise noise{Matrix::Constant(1, 1, 4.0), Eigen::Vector2d(0.5, 0.25).asDiagonal()};
  const Whitening w = whiten_generator(Q, plant, noise);
  ASSERT_EQ(w.status, Status::solved) << w.message;
  EXPECT_TRUE(w.static_whitening);
  // Sigma_r = D (1 1)' 4 (1 1) D' + D Rv D' = 4 (1 - 2)^2 + 0.5 + 4 x 0.25 = 5.5.
  EXPECT_NEAR(w.covariance(0, 0), 5.5, 1e-13);
  EXPECT_NEAR(w.generator.D()(0, 0), 1.0 / std::sqrt(5.5), 1e-14);
  EXPECT_NEAR(w.generator.D()(0, 1), -2.0 / std::sqrt(5.5), 1e-14);
}

TEST(Whitening, RefusesWhatCannotBeWhitened) {
  const StateSpace plant = whiten_test_plant();
  DetectionOptions o;
  o.rdim = 2;
  const DetectionResult d = exact_fault_detection(fault_plant(plant), o);
  ASSERT_TRUE(usable(d.status)) << d.message;
  // No noise at all: the covariance is 0.
  const Whitening zero = whiten_generator(d.generator.Q, plant, KalmanNoise{Matrix::Zero(1, 1), Matrix::Zero(3, 3)});
  EXPECT_EQ(zero.status, Status::failed);
  EXPECT_NE(zero.message.find("singular"), std::string::npos);
  // Not positive semidefinite, wrong size.
  EXPECT_THROW(whiten_generator(d.generator.Q, plant, KalmanNoise{Matrix::Constant(1, 1, -1.0), Matrix::Identity(3, 3)}),
               std::invalid_argument);
  EXPECT_THROW(whiten_generator(d.generator.Q, plant, KalmanNoise{Matrix::Identity(1, 1), Matrix::Identity(2, 2)}),
               std::invalid_argument);
}

}  // namespace
}  // namespace fdi

// Riccati solvers: certified by the equation's residual, the symmetry and definiteness of X and
// the closed-loop spectrum; closed forms for the scalar equations; no stabilizing solution when
// a mode on the stability boundary is unobservable. The comparison with SciPy is in
// tests/reference/riccati_reference_test.cpp.
#include "fdi/analysis/riccati.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fdi/core/tolerance.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

TEST(Riccati, ScalarClosedForms) {
  // Continuous: 2 a x - b^2 x^2 / r + q = 0, x = r (a + sqrt(a^2 + b^2 q / r)) / b^2.
  const double a = 0.7, b = 1.3, q = 2.0, r = 0.5;
  const RiccatiResult c = solve_care(Matrix::Constant(1, 1, a), Matrix::Constant(1, 1, b), Matrix::Constant(1, 1, q),
                                     Matrix::Constant(1, 1, r));
  ASSERT_EQ(c.status, Status::solved) << c.message;
  const double xc = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
  EXPECT_NEAR(c.X(0, 0), xc, 1e-14 * xc);
  EXPECT_NEAR(c.closed_loop(0).real(), -std::sqrt(a * a + b * b * q / r), 1e-13);
  // Discrete: x = a^2 x - a^2 b^2 x^2 / (r + b^2 x) + q, i.e. b^2 x^2 + (r (1 - a^2) - q b^2) x - q r = 0.
  const double ad = 1.4;
  const RiccatiResult d = solve_dare(Matrix::Constant(1, 1, ad), Matrix::Constant(1, 1, b), Matrix::Constant(1, 1, q),
                                     Matrix::Constant(1, 1, r));
  ASSERT_EQ(d.status, Status::solved) << d.message;
  const double p = r * (1 - ad * ad) - q * b * b;
  const double xd = (-p + std::sqrt(p * p + 4 * b * b * q * r)) / (2 * b * b);
  EXPECT_NEAR(d.X(0, 0), xd, 1e-14 * xd);
  EXPECT_LT(std::abs(d.closed_loop(0)), 1.0);
}

// Random stabilizable/detectable problems: residual at the rounding level, X symmetric positive
// semidefinite (Q >= 0, S = 0), closed loop stable, and the gain the equation's own formula.
TEST(Riccati, CertifiedOnSeededRandomProblems) {
  test::Rng rng(4242);
  double worst = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Index n = 1 + trial % 9, m = 1 + trial % 3;
    const bool discrete = trial % 2 == 0, descriptor = trial % 4 >= 2;
    Matrix A = rng.normal(n, n) / std::sqrt(static_cast<double>(n));
    if (!discrete) A += 0.5 * Matrix::Identity(n, n);  // unstable modes to move
    else A *= 1.4;
    const Matrix B = rng.normal(n, m);
    const Matrix Cq = rng.normal(n, n);
    const Matrix Q = Cq.transpose() * Cq / static_cast<double>(n);
    const Matrix Lr = rng.normal(m, m);
    const Matrix R = Lr * Lr.transpose() + 0.2 * Matrix::Identity(m, m);
    const Matrix E = descriptor ? Matrix(Matrix::Identity(n, n) + 0.2 * rng.normal(n, n) / std::sqrt(double(n)))
                                : Matrix();
    const RiccatiResult r = discrete ? solve_dare(A, B, Q, R, Matrix(), E) : solve_care(A, B, Q, R, Matrix(), E);
    ASSERT_EQ(r.status, Status::solved) << "trial " << trial << ": " << r.message << " ||X|| " << r.X.norm();
    EXPECT_LE(r.residual, tol::riccati_residual(n, m)) << "trial " << trial << " ||X|| " << r.X.norm();
    EXPECT_LE(r.symmetry, 1e-10) << "trial " << trial;
    const Eigen::SelfAdjointEigenSolver<Matrix> es(r.X);
    EXPECT_GE(es.eigenvalues().minCoeff(), -1e-12 * std::max(1.0, r.X.norm())) << "trial " << trial;
    for (const Complex& l : r.closed_loop) {
      if (discrete) EXPECT_LT(std::abs(l), 1.0) << "trial " << trial;
      else EXPECT_LT(l.real(), 0.0) << "trial " << trial;
    }
    const Matrix En = descriptor ? E : Matrix(Matrix::Identity(n, n));
    const Matrix K = discrete ? Matrix((R + B.transpose() * r.X * B).lu().solve(B.transpose() * r.X * A))
                              : Matrix(R.lu().solve(B.transpose() * r.X * En));
    EXPECT_TRUE(test::near(r.K, K, 1e-10)) << "trial " << trial;
    worst = std::max(worst, r.residual);
  }
  std::printf("riccati: worst relative residual %.3g over 40 problems\n", worst);
}

// The filter equation (the dual) with a cross covariance S: the residual certifies it too.
TEST(Riccati, CrossTermDual) {
  test::Rng rng(77);
  const Index n = 5, p = 2, q = 3;
  const Matrix A = 1.2 * rng.normal(n, n) / std::sqrt(double(n));
  const Matrix C = rng.normal(p, n), G = rng.normal(n, q), H = rng.normal(p, q);
  const Matrix V = 0.3 * Matrix::Identity(p, p);
  // Noise w on the state (G) and the output (H) and v on the output: covariances G G', H H' + V, G H'.
  const RiccatiResult r = solve_dare(A.transpose(), C.transpose(), G * G.transpose(), H * H.transpose() + V,
                                     G * H.transpose());
  ASSERT_EQ(r.status, Status::solved) << r.message;
  EXPECT_LE(r.residual, tol::riccati_residual(n, p));
  // The one-step predictor's error covariance is a fixed point of the Riccati recursion.
  const Matrix P = r.X;
  const Matrix Sig = C * P * C.transpose() + H * H.transpose() + V;
  const Matrix L = (A * P * C.transpose() + G * H.transpose()) * Sig.inverse();
  const Matrix Pn = A * P * A.transpose() + G * G.transpose() - L * Sig * L.transpose();
  EXPECT_TRUE(test::near(Pn, P, 1e-12));
}

TEST(Riccati, NoStabilizingSolutionWhenABoundaryModeIsHidden) {
  // The mode at z = 1 (s = 0) is neither controllable nor observable in the weight.
  Matrix A(2, 2);
  A << 1.0, 0.0, 0.0, 0.5;
  Matrix B(2, 1);
  B << 0.0, 1.0;
  const Matrix Q = Eigen::Vector2d(0.0, 1.0).asDiagonal();
  const Matrix R = Matrix::Identity(1, 1);
  EXPECT_EQ(solve_dare(A, B, Q, R).status, Status::no_solution);
  Matrix Ac(2, 2);
  Ac << 0.0, 0.0, 0.0, -1.0;
  EXPECT_EQ(solve_care(Ac, B, Q, R).status, Status::no_solution);
}

TEST(Riccati, ArgumentsAreChecked) {
  const Matrix A = Matrix::Identity(2, 2), B = Matrix::Ones(2, 1), Q = Matrix::Identity(2, 2);
  EXPECT_THROW(solve_dare(A, B, Q, Matrix::Identity(2, 2)), std::invalid_argument);
  EXPECT_THROW(solve_care(A, B, Matrix::Identity(3, 3), Matrix::Identity(1, 1)), std::invalid_argument);
  EXPECT_THROW(solve_care(A, B, Q, Matrix::Identity(1, 1), Matrix::Ones(1, 1)), std::invalid_argument);
  const RiccatiResult empty = solve_dare(Matrix(0, 0), Matrix(0, 1), Matrix(0, 0), Matrix::Identity(1, 1));
  EXPECT_EQ(empty.status, Status::solved);
  RiccatiResult fresh;
  EXPECT_EQ(fresh.status, Status::not_run);
}

}  // namespace
}  // namespace fdi

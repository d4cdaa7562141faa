// bounded_real_norm: the BRL LMI optimum is ||G||_inf. References: fdi::hinf_norm (Hamiltonian /
// symplectic level sets, an independent method) and closed forms; every returned P is checked
// against the BRL inequality here, with matrices formed in the test.
#include "fdi/synthesis/bounded_real.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "fdi/analysis/hinf_norm.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

double lambda_max(const Matrix& M) {
  return Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

// The BRL matrix of (sys, P, g), assembled here (continuous or discrete).
Matrix brl_matrix(const StateSpace& s, const Matrix& P, double g) {
  const Index n = s.order(), m = s.num_inputs(), p = s.num_outputs();
  const Matrix &A = s.A(), &B = s.B(), &C = s.C(), &D = s.D();
  Matrix M = Matrix::Zero(n + m + p, n + m + p);
  if (s.is_discrete()) {
    M.topLeftCorner(n, n) = A.transpose() * P * A - P;
    M.block(0, n, n, m) = A.transpose() * P * B;
    M.block(n, n, m, m) = B.transpose() * P * B - g * Matrix::Identity(m, m);
  } else {
    M.topLeftCorner(n, n) = A.transpose() * P + P * A;
    M.block(0, n, n, m) = P * B;
    M.block(n, n, m, m) = -g * Matrix::Identity(m, m);
  }
  M.block(n, 0, m, n) = M.block(0, n, n, m).transpose();
  M.block(n + m, 0, p, n) = C;
  M.block(0, n + m, n, p) = C.transpose();
  M.block(n + m, n, p, m) = D;
  M.block(n, n + m, m, p) = D.transpose();
  M.block(n + m, n + m, p, p) = -g * Matrix::Identity(p, p);
  return M;
}

// The returned P certifies gamma (1 + 1e-6): P > 0 and the BRL matrix negative definite.
void expect_certificate(const StateSpace& s, const BoundedRealResult& r) {
  ASSERT_EQ(r.P.rows(), s.order());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix>(r.P).eigenvalues().minCoeff(), 0.0);
  const Matrix M = brl_matrix(s, r.P, r.gamma * (1 + 1e-6));
  EXPECT_LT(lambda_max(M), 0.0) << "BRL at 1.000001 gamma";
}

TEST(BoundedReal, RandomContinuousMatchesHamiltonian) {
  test::Rng rng(4101);
  for (int k = 0; k < 6; ++k) {
    const Index n = 2 + k, m = 1 + k % 3, p = 1 + (k + 1) % 3;
    const StateSpace s = test::random_stable(rng, n, m, p, k % 2 == 1);
    const HinfResult ref = hinf_norm(s);
    ASSERT_EQ(ref.status, Status::solved);
    const BoundedRealResult r = bounded_real_norm(s);
    ASSERT_EQ(r.status, Status::solved) << r.message;
    EXPECT_TRUE(test::near(r.gamma, ref.value, 1e-6)) << "case " << k << ": " << r.message;
    EXPECT_GE(r.gamma, r.lower_bound * (1 - 1e-12));
    expect_certificate(s, r);
  }
}

TEST(BoundedReal, RandomDiscreteMatchesSymplectic) {
  test::Rng rng(4102);
  for (int k = 0; k < 4; ++k) {
    const StateSpace s = test::random_stable(rng, 3 + k, 2, 2, k % 2 == 0, 0.1);
    const HinfResult ref = hinf_norm(s);
    ASSERT_EQ(ref.status, Status::solved);
    const BoundedRealResult r = bounded_real_norm(s);
    ASSERT_EQ(r.status, Status::solved) << r.message;
    EXPECT_TRUE(test::near(r.gamma, ref.value, 1e-6)) << "case " << k << ": " << r.message;
    expect_certificate(s, r);
  }
}

TEST(BoundedReal, KnownOptima) {
  // Second order w^2 / (s^2 + 2 z w s + w^2): peak 1 / (2 z sqrt(1 - z^2)) for z < 1/sqrt(2).
  const double w = 3.0, z = 0.1;
  Matrix A(2, 2);
  A << 0, 1, -w * w, -2 * z * w;
  const StateSpace s2(A, (Matrix(2, 1) << 0, w * w).finished(), (Matrix(1, 2) << 1, 0).finished(), Matrix::Zero(1, 1));
  const BoundedRealResult r2 = bounded_real_norm(s2);
  ASSERT_EQ(r2.status, Status::solved) << r2.message;
  EXPECT_TRUE(test::near(r2.gamma, 1.0 / (2 * z * std::sqrt(1 - z * z)), 1e-7));
  expect_certificate(s2, r2);
  // First order b c / (s + a) plus feedthrough d > 0: peak at w = 0, |b c / a + d|.
  const StateSpace s1((Matrix(1, 1) << -0.5).finished(), (Matrix(1, 1) << 2).finished(),
                      (Matrix(1, 1) << 3).finished(), (Matrix(1, 1) << 1).finished());
  const BoundedRealResult r1 = bounded_real_norm(s1);
  ASSERT_EQ(r1.status, Status::solved) << r1.message;
  EXPECT_TRUE(test::near(r1.gamma, 13.0, 1e-7));
  // Diagonal MIMO: the largest channel, diag(1/(s+1), 5/(s+10)) -> max(1, 0.5) = 1.
  const StateSpace sd(Matrix((Vector(2) << -1, -10).finished().asDiagonal()), Matrix::Identity(2, 2),
                      Matrix((Vector(2) << 1, 5).finished().asDiagonal()), Matrix::Zero(2, 2));
  const BoundedRealResult rd = bounded_real_norm(sd);
  ASSERT_EQ(rd.status, Status::solved) << rd.message;
  EXPECT_TRUE(test::near(rd.gamma, 1.0, 1e-7));
}

TEST(BoundedReal, BadlyScaledStates) {
  // A state similarity with entries 1e-3 .. 1e3 spreads the data over 1e-6 .. 1e6 and leaves the
  // norm unchanged; also without the solver-side balancing (balance = false).
  test::Rng rng(4103);
  const StateSpace s = test::random_stable(rng, 4, 2, 2, true);
  const Vector t = (Vector(4) << 1e-3, 1e-1, 1e1, 1e3).finished();
  const StateSpace sc(t.asDiagonal() * s.A() * t.cwiseInverse().asDiagonal(), t.asDiagonal() * s.B(),
                      s.C() * t.cwiseInverse().asDiagonal(), s.D());
  const double ref = hinf_norm(s).value;
  for (bool balance : {true, false}) {
    BoundedRealOptions o;
    o.balance = balance;
    const BoundedRealResult r = bounded_real_norm(sc, o);
    ASSERT_EQ(r.status, Status::solved) << r.message;
    EXPECT_TRUE(test::near(r.gamma, ref, 1e-6)) << "balance " << balance;
    expect_certificate(sc, r);
  }
}

TEST(BoundedReal, UnstableZeroAndMisuse) {
  const StateSpace u((Matrix(1, 1) << 0.1).finished(), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1));
  const BoundedRealResult r = bounded_real_norm(u);
  EXPECT_EQ(r.status, Status::infeasible);
  EXPECT_TRUE(std::isinf(r.gamma));
  const StateSpace zero((Matrix(1, 1) << -1).finished(), Matrix::Zero(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1));
  EXPECT_EQ(bounded_real_norm(zero).gamma, 0.0);
  const StateSpace gain = StateSpace::gain((Matrix(1, 2) << 3, 4).finished());
  EXPECT_TRUE(test::near(bounded_real_norm(gain).gamma, 5.0, 1e-14));
  const StateSpace desc((Matrix(1, 1) << -1).finished(), (Matrix(1, 1) << 2).finished(), Matrix::Ones(1, 1),
                        Matrix::Ones(1, 1), Matrix::Zero(1, 1));
  EXPECT_THROW(bounded_real_norm(desc), std::invalid_argument);
}

TEST(BoundedReal, LmiForExport) {
  test::Rng rng(4104);
  const StateSpace s = test::random_stable(rng, 3, 1, 2, false);
  const BoundedRealLmi h = bounded_real_lmi(s);
  EXPECT_EQ(h.problem.num_scalars(), 3 * 4 / 2 + 1);
  ASSERT_EQ(h.problem.lmis().size(), 2u);
  EXPECT_EQ(h.problem.lmis()[0].size, 3 + 1 + 2);
}

}  // namespace
}  // namespace fdi

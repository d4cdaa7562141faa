// Pole assignment by output injection (Schur method): the eigenvalues of A - K C, computed
// independently (Eigen's EigenSolver), are the assigned ones; the returned Schur coordinates
// reproduce A - K C; unobservable modes are refused, kept or cut as asked; stabilization keeps
// the stable eigenvalues and moves the others.
#include "fdi/analysis/pole_assignment.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "random_systems.h"

namespace fdi {
namespace {

// max over the wanted poles of the distance to the nearest (unused) eigenvalue of M.
double eig_error(const Matrix& M, std::vector<Complex> want) {
  Eigen::EigenSolver<Matrix> es(M);
  std::vector<Complex> got(es.eigenvalues().data(), es.eigenvalues().data() + es.eigenvalues().size());
  double worst = 0;
  for (const Complex& w : want) {
    auto it = std::min_element(got.begin(), got.end(), [&](const Complex& a, const Complex& b) {
      return std::abs(a - w) < std::abs(b - w);
    });
    worst = std::max(worst, std::abs(*it - w) / std::max(1.0, std::abs(w)));
    got.erase(it);
  }
  return worst;
}

struct PoleCase {
  Index n, p;
  bool complex_poles;
};

class PoleAssignmentCase : public ::testing::TestWithParam<PoleCase> {};

TEST_P(PoleAssignmentCase, AssignedPolesAreTheEigenvalues) {
  const PoleCase c = GetParam();
  test::Rng rng(300 + static_cast<std::uint64_t>(c.n * 10 + c.p));
  const Matrix A = rng.normal(c.n, c.n), C = rng.normal(c.p, c.n);
  std::vector<Complex> want;
  for (Index k = 0; static_cast<Index>(want.size()) < c.n; ++k) {
    const double re = -1.0 - 0.15 * static_cast<double>(k);
    if (c.complex_poles && static_cast<Index>(want.size()) + 2 <= c.n && k % 2 == 0) {
      want.push_back(Complex(re, 0.5 + 0.1 * static_cast<double>(k)));
      want.push_back(std::conj(want.back()));
    } else {
      want.push_back(Complex(re, 0));
    }
  }
  const PoleAssignment pa = assign_poles_by_injection(A, C, want);
  ASSERT_EQ(pa.status, Status::solved) << pa.message;
  const Matrix Acl = A - pa.K * C;
  EXPECT_LT(eig_error(Acl, want), 1e-6);
  EXPECT_LT(pa.max_error, 1e-6);
  EXPECT_LT((pa.Z.transpose() * Acl * pa.Z - pa.T.transpose()).norm() / std::max(1.0, Acl.norm()), 1e-12);
  EXPECT_LT((pa.Z.transpose() * pa.Z - Matrix::Identity(c.n, c.n)).norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Sizes, PoleAssignmentCase,
                         ::testing::Values(PoleCase{1, 1, false}, PoleCase{2, 1, true}, PoleCase{5, 1, false},
                                           PoleCase{6, 1, true}, PoleCase{8, 2, true}, PoleCase{12, 3, false},
                                           PoleCase{12, 2, true}, PoleCase{20, 4, true}));

TEST(PoleAssignment, UnobservableModeIsRefusedKeptOrCut) {
  // A = diag(-2, 3, -1) with the middle mode unseen, then hidden by an orthogonal similarity.
  test::Rng rng(7);
  const Matrix Q = rng.orthogonal(3);
  Matrix A0 = Matrix::Zero(3, 3);
  A0.diagonal() << -2, 3, -1;
  Matrix C0(1, 3);
  C0 << 1, 0, 1;
  const Matrix A = Q * A0 * Q.transpose(), C = C0 * Q.transpose();
  const std::vector<Complex> want{-1.0, -2.0, -3.0};
  EXPECT_EQ(assign_poles_by_injection(A, C, want).status, Status::failed);
  PoleAssignmentOptions keep;
  keep.keep_hidden_stable = true;
  EXPECT_EQ(assign_poles_by_injection(A, C, want, keep).status, Status::failed) << "the hidden mode is unstable";
  PoleAssignmentOptions cut = keep;
  cut.cut_hidden_unstable = true;
  const PoleAssignment pa = assign_poles_by_injection(A, C, want, cut);
  ASSERT_EQ(pa.status, Status::solved_inaccurate);
  EXPECT_EQ(pa.cut, 1);
  // The leading 2 Schur coordinates carry two of the wanted poles; the cut one is the +3 mode.
  const Matrix T = pa.T.transpose();
  EXPECT_NEAR(T(2, 2), 3.0, 1e-10);
  EXPECT_LT((C * pa.Z).col(2).norm(), 1e-12);
  EXPECT_LT(pa.max_error, 1e-10);
  // A stable hidden mode is kept where it is.
  A0(1, 1) = -4;
  const PoleAssignment pk = assign_poles_by_injection(Q * A0 * Q.transpose(), C, want, keep);
  ASSERT_EQ(pk.status, Status::solved_inaccurate);
  EXPECT_EQ(pk.kept, 1);
  EXPECT_LT(eig_error(Q * A0 * Q.transpose() - pk.K * C, {-4.0}), 1e-10);
}

TEST(PoleAssignment, StabilizationKeepsTheStableEigenvalues) {
  test::Rng rng(8);
  const std::vector<Complex> eig{Complex(-1, 0), Complex(-0.5, 2), Complex(0.7, 0), Complex(0.2, 1), Complex(-3, 0)};
  const Matrix A = test::matrix_with_eigenvalues(rng, eig);
  const Matrix C = rng.normal(2, A.rows());
  const PoleAssignment pa = stabilize_by_injection(A, C, -0.1, -2.0);
  ASSERT_EQ(pa.status, Status::solved) << pa.message;
  const Matrix Acl = A - pa.K * C;
  EXPECT_LT(eig_error(Acl, {Complex(-1, 0), Complex(-0.5, 2), Complex(-0.5, -2), Complex(-3, 0), -2.0, -2.0, -2.0}), 1e-6);
}

TEST(PoleAssignment, MisuseThrows) {
  const Matrix A = Matrix::Identity(2, 2), C = Matrix::Ones(1, 2);
  EXPECT_THROW(assign_poles_by_injection(A, C, {-1.0}), std::invalid_argument);
  EXPECT_THROW(assign_poles_by_injection(A, C, {Complex(-1, 1), Complex(-2, 1)}), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

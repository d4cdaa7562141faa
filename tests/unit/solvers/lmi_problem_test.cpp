// LmiProblem / Lmi builder: layout of x, symmetric completion, rejection of non-symmetric terms,
// and the sparse coefficients against the expression evaluated directly.
#include "fdi/solvers/lmi_problem.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "matrix_compare.h"

namespace fdi::solvers {
namespace {

using Eigen::MatrixXd;

TEST(LmiProblem, LayoutUpperTriangleColumnMajor) {
  LmiProblem p;
  const Var P = p.add_symmetric(3, "P");
  const Var Y = p.add_matrix(3, 2, "Y");
  const Var g = p.add_scalar("gamma");
  EXPECT_EQ(p.num_scalars(), 6 + 6 + 1);
  EXPECT_EQ(p.index(P, 0, 0), 0);
  EXPECT_EQ(p.index(P, 0, 1), 1);
  EXPECT_EQ(p.index(P, 1, 1), 2);
  EXPECT_EQ(p.index(P, 2, 0), 3);  // (0, 2)
  EXPECT_EQ(p.index(Y, 1, 0), 7);
  EXPECT_EQ(p.index(Y, 0, 1), 9);
  EXPECT_EQ(p.index(g, 0, 0), 12);
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(13, 1, 13);
  const MatrixXd Pv = p.value(P, x);
  EXPECT_EQ(Pv(1, 2), x(4));
  EXPECT_EQ(Pv(2, 1), x(4));
}

TEST(LmiProblem, TermsMatchDirectEvaluation) {
  // F = [P A + A'P - Y C - C'Y' + I, P B - Y D; *, -g I]: evaluate() at random x equals the
  // expression formed from the matrices.
  const int n = 4, p_ = 2, m = 3;
  std::srand(7);
  const MatrixXd A = MatrixXd::Random(n, n), B = MatrixXd::Random(n, m), C = MatrixXd::Random(p_, n),
                 D = MatrixXd::Random(p_, m);
  LmiProblem prob;
  const Var P = prob.add_symmetric(n), Y = prob.add_matrix(n, p_), g = prob.add_scalar();
  Lmi lmi({n, m});
  lmi.add_term(0, 0, P, A).add_term(0, 0, Y, -C).add_constant(0, 0, MatrixXd::Identity(n, n));
  lmi.add_term(0, 1, P, B).add_term(0, 1, Y, -D).add_scalar_term(1, 1, g, -MatrixXd::Identity(m, m));
  prob.add_lmi(lmi);
  EXPECT_EQ(lmi.terms().size(), 2u);  // P A and P B merged, Y C and Y D merged
  const Eigen::VectorXd x = Eigen::VectorXd::Random(prob.num_scalars());
  const MatrixXd Pv = prob.value(P, x), Yv = prob.value(Y, x);
  const double gv = x(prob.index(g, 0, 0));
  MatrixXd F(n + m, n + m);
  F.topLeftCorner(n, n) = Pv * A + A.transpose() * Pv - Yv * C - C.transpose() * Yv.transpose() + MatrixXd::Identity(n, n);
  F.topRightCorner(n, m) = Pv * B - Yv * D;
  F.bottomLeftCorner(m, n) = F.topRightCorner(n, m).transpose();
  F.bottomRightCorner(m, m) = -gv * MatrixXd::Identity(m, m);
  EXPECT_TRUE(test::near(prob.evaluate(0, x), F, 1e-14));
}

TEST(LmiProblem, CongruenceAndLeftFactor) {
  LmiProblem prob;
  const Var P = prob.add_symmetric(2), W = prob.add_matrix(1, 2);
  const MatrixXd L = (MatrixXd(3, 2) << 1, 2, 3, 4, 5, 6).finished(), C = (MatrixXd(2, 2) << 1, -1, 0, 2).finished();
  Lmi lmi({3, 1});
  lmi.add_congruence(0, P, L, -2.0).add_term(1, 0, W, (MatrixXd(2, 3) << 1, 0, 1, 0, 1, 1).finished());
  lmi.add_term(1, 1, MatrixXd::Ones(1, 1), W, C.col(0));
  prob.add_lmi(lmi);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(prob.num_scalars());
  const MatrixXd Pv = prob.value(P, x), Wv = prob.value(W, x);
  MatrixXd F = MatrixXd::Zero(4, 4);
  F.topLeftCorner(3, 3) = -2.0 * L * Pv * L.transpose();
  const MatrixXd off = Wv * (MatrixXd(2, 3) << 1, 0, 1, 0, 1, 1).finished();
  F.bottomLeftCorner(1, 3) = off;
  F.topRightCorner(3, 1) = off.transpose();
  F(3, 3) = 2.0 * (Wv * C.col(0))(0, 0);  // W c + (W c)'
  EXPECT_TRUE(test::near(prob.evaluate(0, x), F, 1e-14));
}

TEST(LmiProblem, RejectsNonSymmetricAndMisuse) {
  LmiProblem prob;
  const Var P = prob.add_symmetric(2), W = prob.add_matrix(2, 2), g = prob.add_scalar();
  Lmi lmi({2, 1});
  EXPECT_THROW(lmi.add_constant(0, 0, (MatrixXd(2, 2) << 1, 2, 3, 4).finished()), std::invalid_argument);
  EXPECT_THROW(lmi.add_scalar_term(0, 0, g, (MatrixXd(2, 2) << 0, 1, 0, 0).finished()), std::invalid_argument);
  EXPECT_THROW(lmi.add_congruence(0, W), std::invalid_argument);           // L W L' not symmetric
  EXPECT_THROW(lmi.add_term(0, 1, P, MatrixXd::Ones(2, 2)), std::invalid_argument);  // block (0,1) is 2x1
  EXPECT_THROW(lmi.add_term(2, 0, P), std::invalid_argument);              // no block row 2
  EXPECT_THROW(lmi.add_scalar_term(0, 0, P, MatrixXd::Identity(2, 2)), std::invalid_argument);
  EXPECT_THROW(Lmi({}), std::invalid_argument);
  LmiProblem other;
  const Var Q = other.add_symmetric(3);
  Lmi foreign({3});
  foreign.add_congruence(0, Q);
  LmiProblem small;
  small.add_scalar();
  EXPECT_THROW(small.add_lmi(foreign), std::invalid_argument);  // variable of another problem
  EXPECT_THROW(prob.set_bounds(P, 1.0, 0.0), std::invalid_argument);
}

TEST(LmiProblem, LinearFormsAndObjective) {
  LmiProblem prob;
  const Var P = prob.add_symmetric(2), g = prob.add_scalar();
  prob.maximize(LinearForm().add(P, 1.0).add(g, -2.0).add_constant(3.0));  // tr P - 2 g + 3
  Eigen::VectorXd x(4);
  x << 1, 5, 2, 0.5;  // P = [1 5; 5 2], g = 0.5
  EXPECT_DOUBLE_EQ(prob.objective(x), 1 + 2 - 1 + 3);
  LinearForm f;
  f.add(P, (MatrixXd(2, 2) << 0, 1, 1, 0).finished());  // 2 P01
  prob.add_equality(f, 4.0);
  ASSERT_EQ(prob.equalities().size(), 1u);
  EXPECT_DOUBLE_EQ(prob.equalities()[0].a.dot(x), 10.0);
}

}  // namespace
}  // namespace fdi::solvers

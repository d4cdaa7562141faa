// [N, N G2] on one state matrix (nullspace_products.h), certified on frequency samples with plain
// Eigen (dense complex solves of the realizations): N G1 = 0 relative to ||N|| ||G1||, the second
// block equals N(lambda) G2(lambda), N has full row rank p - rank G1 and the order is the basis
// order (+ the uncontrolled states that reach the products). Plants: standard, with states G1's
// inputs do not reach (some driven by G2's inputs), and a descriptor with a general invertible E.
#include "fdi/synthesis/nullspace_products.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "random_systems.h"

namespace fdi {
namespace {

CMatrix descriptor_response(const StateSpace& s, Complex lambda) {
  const Index n = s.order();
  CMatrix G = s.D().cast<Complex>();
  if (n == 0) return G;
  const CMatrix M = lambda * s.E().cast<Complex>() - s.A().cast<Complex>();
  return G + s.C().cast<Complex>() * M.partialPivLu().solve(s.B().cast<Complex>());
}

struct Check {
  double annihilation = 0, product = 0;
  Index rank = -1;  // the smallest numerical rank of N(s) over the test points (a minimal basis: full row rank at each)
};

Check check(const StateSpace& g, Index m1, const NullspaceProducts& np) {
  Check c;
  const Index p = g.num_outputs(), m2 = g.num_inputs() - m1;
  for (const Complex s : {Complex(0.0, 0.0), Complex(0.2, 1.3), Complex(-0.4, 3.1), Complex(0.0, 0.7), Complex(2.0, -9.0)}) {
    const CMatrix G = descriptor_response(g, s), R = descriptor_response(np.stacked, s);
    const CMatrix N = R.leftCols(p), NG2 = R.rightCols(m2);
    const double scale = std::max(1e-300, N.norm() * std::max(1.0, G.norm()));
    c.annihilation = std::max(c.annihilation, (N * G.leftCols(m1)).norm() / scale);
    c.product = std::max(c.product, (NG2 - N * G.rightCols(m2)).norm() / scale);
    Eigen::JacobiSVD<CMatrix> svd(N);
    Index r = 0;
    for (Index k = 0; k < svd.singularValues().size(); ++k)
      if (svd.singularValues()(k) > 1e-8 * svd.singularValues()(0)) ++r;
    c.rank = c.rank < 0 ? r : std::min(c.rank, r);
  }
  return c;
}

TEST(NullspaceProducts, AStandardPlant) {
  test::Rng rng(71);
  const Index n = 6, p = 4, m1 = 2, m2 = 3;
  const StateSpace g(test::matrix_with_eigenvalues(rng, test::stable_eigenvalues(rng, n, false)), rng.normal(n, m1 + m2),
                     rng.normal(p, n), rng.normal(p, m1 + m2));
  const NullspaceProducts np = left_nullspace_products(g, m1);
  EXPECT_EQ(np.rows, p - m1);
  EXPECT_EQ(np.uncontrolled, 0);
  EXPECT_EQ(np.stacked.order(), np.basis_order);
  EXPECT_EQ(np.stacked.num_inputs(), p + m2);
  const Check c = check(g, m1, np);
  EXPECT_LT(c.annihilation, 1e-12);
  EXPECT_LT(c.product, 1e-12);
  EXPECT_EQ(c.rank, p - m1);
}

// States that G1's inputs do not reach: three of them driven by G2's inputs (they are modes of
// N G2), two by nothing (removed by the minimal realization).
TEST(NullspaceProducts, StatesG1DoesNotReach) {
  test::Rng rng(72);
  const Index nc = 4, nw = 3, nz = 2, n = nc + nw + nz, p = 4, m1 = 2, m2 = 2;
  Matrix A0 = Matrix::Zero(n, n);
  A0.topLeftCorner(nc, nc) = test::matrix_with_eigenvalues(rng, test::stable_eigenvalues(rng, nc, false));
  A0.block(nc, nc, nw, nw) = test::matrix_with_eigenvalues(rng, test::stable_eigenvalues(rng, nw, false));
  A0.bottomRightCorner(nz, nz) = test::matrix_with_eigenvalues(rng, test::stable_eigenvalues(rng, nz, false));
  A0.block(0, nc, nc, nw + nz) = 0.5 * rng.normal(nc, nw + nz);  // the unreached states drive the reached ones
  Matrix B0 = Matrix::Zero(n, m1 + m2);
  B0.topLeftCorner(nc, m1) = rng.normal(nc, m1);
  B0.topRightCorner(nc + nw, m2) = rng.normal(nc + nw, m2);
  const Matrix U = rng.orthogonal(n);
  const StateSpace g(U * A0 * U.transpose(), U * B0, rng.normal(p, n) * U.transpose(), rng.normal(p, m1 + m2));
  const NullspaceProducts np = left_nullspace_products(g, m1);
  EXPECT_EQ(np.rows, p - m1);
  EXPECT_EQ(np.uncontrolled, nw + nz);
  EXPECT_EQ(np.stacked.order(), np.basis_order + nw);
  const Check c = check(g, m1, np);
  EXPECT_LT(c.annihilation, 1e-11);
  EXPECT_LT(c.product, 1e-11);
  EXPECT_EQ(c.rank, p - m1);
  // Without the final reduction the realization is nl + nu and still exact.
  NullspaceProductsOptions o;
  o.minimal_if_uncontrolled = false;
  const NullspaceProducts raw = left_nullspace_products(g, m1, o);
  EXPECT_EQ(raw.stacked.order(), raw.basis_order + nw + nz);
  const Check c2 = check(g, m1, raw);
  EXPECT_LT(c2.product, 1e-11);
}

// A descriptor plant (E invertible, not the identity) with unreached states: the Ecu Euu^-1 term.
TEST(NullspaceProducts, ADescriptorPlant) {
  test::Rng rng(73);
  const Index nc = 3, nw = 2, n = nc + nw, p = 3, m1 = 1, m2 = 2;
  Matrix A0 = Matrix::Zero(n, n);
  A0.topLeftCorner(nc, nc) = test::matrix_with_eigenvalues(rng, test::stable_eigenvalues(rng, nc, false));
  A0.bottomRightCorner(nw, nw) = test::matrix_with_eigenvalues(rng, test::stable_eigenvalues(rng, nw, false));
  A0.topRightCorner(nc, nw) = rng.normal(nc, nw);
  Matrix B0 = Matrix::Zero(n, m1 + m2);
  B0.topLeftCorner(nc, m1) = rng.normal(nc, m1);
  B0.rightCols(m2) = rng.normal(n, m2);
  const Matrix T = Matrix::Identity(n, n) + 0.3 * rng.normal(n, n);  // E = T, A = T A0: same transfer
  const Matrix U = rng.orthogonal(n);
  const StateSpace g(U * T * A0 * U.transpose(), U * T * U.transpose(), U * T * B0, rng.normal(p, n) * U.transpose(),
                     rng.normal(p, m1 + m2));
  ASSERT_TRUE(g.is_descriptor());
  const NullspaceProducts np = left_nullspace_products(g, m1);
  EXPECT_EQ(np.rows, p - m1);
  EXPECT_EQ(np.uncontrolled, nw);
  const Check c = check(g, m1, np);
  EXPECT_LT(c.annihilation, 1e-11);
  EXPECT_LT(c.product, 1e-11);
  EXPECT_EQ(c.rank, p - m1);
}

TEST(NullspaceProducts, Misuse) {
  const StateSpace g = StateSpace::gain(Matrix::Identity(2, 2));
  EXPECT_THROW(left_nullspace_products(g, 3), std::invalid_argument);
  EXPECT_THROW(left_nullspace_products(g, -1), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

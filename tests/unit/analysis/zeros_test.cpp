// Invariant zeros, normal rank and left Kronecker indices of system pencils.
#include "fdi/analysis/system_pencil.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "fdi/analysis/frequency_response.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

// Matches two sets of complex numbers: every z in a has a partner in b within tol * (1 + |z|).
bool same_set(const CVector& a, std::vector<Complex> b, double tol) {
  if (a.size() != static_cast<Index>(b.size())) return false;
  for (Index i = 0; i < a.size(); ++i) {
    auto it = std::min_element(b.begin(), b.end(), [&](const Complex& x, const Complex& y) {
      return std::abs(x - a(i)) < std::abs(y - a(i));
    });
    if (std::abs(*it - a(i)) > tol * (1 + std::abs(a(i)))) return false;
    b.erase(it);
  }
  return true;
}

std::vector<Complex> with_conjugates(const std::vector<Complex>& z) {
  std::vector<Complex> out;
  for (const auto& x : z) {
    out.push_back(x);
    if (x.imag() != 0) out.push_back(std::conj(x));
  }
  return out;
}

TEST(InvariantZeros, SquareSystemsWithKnownZeros) {
  for (int seed = 1; seed <= 20; ++seed) {
    test::Rng rng(seed);
    const Index m = 1 + seed % 3;
    std::vector<Complex> z = test::stable_eigenvalues(rng, 3 + seed % 9, false);
    z.push_back(Complex(0.7, 0.0));  // a right-half-plane zero too
    const StateSpace s = test::system_with_zeros(rng, z, m);
    const CVector computed = invariant_zeros(s);
    EXPECT_TRUE(same_set(computed, with_conjugates(z), 1e-8)) << "seed " << seed << ": " << computed.transpose();
    // Certificate: S(z) loses rank at every computed zero.
    for (Index i = 0; i < computed.size(); ++i) {
      const Index n = s.order();
      CMatrix S(n + m, n + m);
      S << s.A().cast<Complex>() - computed(i) * CMatrix::Identity(n, n), s.B().cast<Complex>(),
          s.C().cast<Complex>(), s.D().cast<Complex>();
      Eigen::JacobiSVD<CMatrix> svd(S);
      EXPECT_LT(svd.singularValues()(n + m - 1), 1e-8 * svd.singularValues()(0));
    }
    EXPECT_EQ(normal_rank(s), m);
  }
}

TEST(InvariantZeros, StrictlyProperSisoZerosAreNumeratorRoots) {
  // G = (s + 1)(s - 2) / ((s + 3)(s + 4)(s + 5)) in controllable canonical form.
  // num = s^2 - s - 2, den = s^3 + 12 s^2 + 47 s + 60.
  Matrix A(3, 3);
  A << 0, 1, 0, 0, 0, 1, -60, -47, -12;
  Matrix B(3, 1);
  B << 0, 0, 1;
  Matrix C(1, 3);
  C << -2, -1, 1;
  const StateSpace s(A, B, C, Matrix::Zero(1, 1));
  const CVector z = invariant_zeros(s);
  EXPECT_TRUE(same_set(z, {Complex(-1, 0), Complex(2, 0)}, 1e-10)) << z.transpose();
}

TEST(InvariantZeros, UncontrollableModeIsADecouplingZero) {
  // x2 is not reached by u: its eigenvalue -3 is an input-decoupling zero of a square system.
  Matrix A(2, 2);
  A << -1, 0, 0, -3;
  Matrix B(2, 1);
  B << 1, 0;
  Matrix C(1, 2);
  C << 1, 1;
  const StateSpace s(A, B, C, Matrix::Zero(1, 1));
  EXPECT_TRUE(same_set(invariant_zeros(s), {Complex(-3, 0)}, 1e-12));
}

TEST(InvariantZeros, DescriptorWithSingularE) {
  // E x' = A x + B u with an algebraic state: x2 = -u, y = x1 + x2, x1' = -x1 + u.
  // G(s) = 1/(s+1) - 1 = -s/(s+1): one zero at 0.
  Matrix A(2, 2), E(2, 2), B(2, 1), C(1, 2);
  A << -1, 0, 0, 1;
  E << 1, 0, 0, 0;
  B << 1, 1;
  C << 1, 1;
  const StateSpace s(A, E, B, C, Matrix::Zero(1, 1));
  const CVector z = invariant_zeros(s);
  EXPECT_TRUE(same_set(z, {Complex(0, 0)}, 1e-12)) << z.transpose();
  EXPECT_EQ(normal_rank(s), 1);
}

TEST(LeftStructure, NormalRankAndIndicesOfATallSystem) {
  // [G; I] for a 2-output 1-input G of order 3: normal rank 1, left nullspace of dimension 2,
  // indices summing to the order (controllable, observable, generic).
  test::Rng rng(5);
  const StateSpace g = test::random_stable(rng, 3, 1, 2, false);
  Matrix C(3, 3), D(3, 1);
  C << g.C(), Matrix::Zero(1, 3);
  D << g.D(), Matrix::Ones(1, 1);
  const StateSpace gi(g.A(), g.B(), C, D);
  const LeftStructure ls = left_structure(gi);
  EXPECT_EQ(ls.normal_rank, 1);
  ASSERT_EQ(ls.left_indices.size(), 2u);
  EXPECT_EQ(ls.left_indices[0] + ls.left_indices[1], 3);
  EXPECT_EQ(ls.Af.rows(), 0);
  // Certificate: the basis [Cl (lambda El - Al)^-1, I] Q annihilates S at random points.
  const Index n = 3, p = 3, m = 1;
  for (const Complex& s : test::test_points(rng, 5)) {
    CMatrix S(n + p, n + m);
    S << gi.A().cast<Complex>() - s * CMatrix::Identity(n, n), gi.B().cast<Complex>(),
        gi.C().cast<Complex>(), gi.D().cast<Complex>();
    const CMatrix Y1 = ls.Cl.cast<Complex>() *
                       (s * ls.El.cast<Complex>() - ls.Al.cast<Complex>()).inverse();
    const CMatrix Y = Y1 * ls.Ql.cast<Complex>() + ls.Qc.cast<Complex>();
    EXPECT_LT((Y * S).norm(), 1e-12 * Y.norm() * S.norm());
  }
}

}  // namespace
}  // namespace fdi

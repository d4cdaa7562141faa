// Left nullspace bases: prescribed left Kronecker indices recovered (systems built from a known
// canonical structure and hidden by random orthogonal transformations), the defining equation
// Nl G = 0 at random points, full row rank feedthrough, minimal degree; simple bases with
// nested prescribed poles.
#include "fdi/nullspace/left_nullspace.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <numeric>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/minimal_descriptor_realization.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/nullspace/simple_basis.h"
#include "improper_cases.h"
#include "matrix_compare.h"
#include "nullspace_cases.h"
#include "random_systems.h"

namespace fdi {
namespace {

using test::annihilation;
using test::with_left_indices;

struct IndexCase {
  std::vector<Index> eta;
  Index m;
};

class PrescribedIndices : public ::testing::TestWithParam<IndexCase> {};

TEST_P(PrescribedIndices, RecoveredWithMinimalDegree) {
  const IndexCase c = GetParam();
  test::Rng rng(17 + std::accumulate(c.eta.begin(), c.eta.end(), Index{0}));
  const StateSpace g = with_left_indices(rng, c.eta, c.m);
  const LeftNullspace ln = left_nullspace(g);
  std::vector<Index> want = c.eta;
  std::sort(want.begin(), want.end());
  EXPECT_EQ(ln.degrees, want);
  EXPECT_EQ(ln.basis.order(), std::accumulate(want.begin(), want.end(), Index{0}));
  EXPECT_EQ(ln.normal_rank, c.m);
  EXPECT_EQ(ln.basis.num_outputs(), static_cast<Index>(c.eta.size()));
  EXPECT_LT(annihilation(ln.basis, g, rng), 1e-10);
  // Proper with a full-row-rank feedthrough.
  Eigen::JacobiSVD<Matrix> svd(ln.basis.D());
  EXPECT_GT(svd.singularValues().minCoeff(), 1e-8);
}

INSTANTIATE_TEST_SUITE_P(
    Kronecker, PrescribedIndices,
    ::testing::Values(IndexCase{{0}, 1}, IndexCase{{1}, 1}, IndexCase{{2, 0}, 2},
                      IndexCase{{1, 1, 1}, 2}, IndexCase{{3, 1}, 1}, IndexCase{{4, 2, 0, 1}, 3},
                      IndexCase{{6, 6, 3}, 2}, IndexCase{{10, 5, 5, 2, 0}, 3},
                      IndexCase{{20, 15, 10, 5}, 2},
                      IndexCase{{25, 20, 15, 15, 10, 10, 5}, 3}));

TEST(LeftNullspace, UncontrollableModesDoNotInflateTheBasis) {
  // [G; I] with an extra state that no input reaches: the basis stays of degree deg(G).
  test::Rng rng(4);
  const StateSpace g0 = with_left_indices(rng, {2, 1}, 2);
  const Index n = g0.order();
  Matrix A = Matrix::Zero(n + 1, n + 1);
  A.topLeftCorner(n, n) = g0.A();
  A(n, n) = -0.7;
  A.topRightCorner(n, 1) = rng.normal(n, 1);
  Matrix B = Matrix::Zero(n + 1, g0.num_inputs());
  B.topRows(n) = g0.B();
  Matrix C(g0.num_outputs(), n + 1);
  C << g0.C(), rng.normal(g0.num_outputs(), 1);
  const StateSpace g(A, B, C, g0.D());
  const LeftNullspace ln = left_nullspace(g);
  EXPECT_EQ(ln.basis.order(), 3);
  EXPECT_EQ(ln.removed_uncontrollable, 1);
  EXPECT_LT(annihilation(ln.basis, g, rng), 1e-10);
}

// An uncontrolled nilpotent chain (E = N, A = I: two infinite eigenvalues of index 2 that no
// input drives) observed by the outputs, hidden by random orthogonal Q, Z: the descriptor
// reduction removes it and the basis keeps the known indices and order (without it the left
// structure of the system pencil is {2, 2}, order 4, measured).
TEST(LeftNullspace, UncontrollableInfiniteModesDoNotInflateTheBasis) {
  test::Rng rng(8);
  const StateSpace g0 = with_left_indices(rng, {2, 1}, 2);
  const Index n0 = g0.order(), n = n0 + 2;
  Matrix A = Matrix::Zero(n, n), E = Matrix::Zero(n, n);
  A.topLeftCorner(n0, n0) = g0.A();
  E.topLeftCorner(n0, n0).setIdentity();
  A.bottomRightCorner(2, 2).setIdentity();
  E(n0, n0 + 1) = 1.0;
  Matrix B = Matrix::Zero(n, g0.num_inputs());
  B.topRows(n0) = g0.B();
  Matrix C(g0.num_outputs(), n);
  C << g0.C(), rng.normal(g0.num_outputs(), 2);
  const Matrix Q = rng.orthogonal(n), Z = rng.orthogonal(n);
  const StateSpace g(Q * A * Z, Q * E * Z, Q * B, C * Z, g0.D());
  const LeftNullspace ln = left_nullspace(g);
  EXPECT_EQ(ln.degrees, (std::vector<Index>{1, 2}));
  EXPECT_EQ(ln.basis.order(), 3);
  EXPECT_EQ(ln.removed_uncontrollable, 2);
  EXPECT_EQ(ln.removed_uncontrollable_infinite, 2);
  EXPECT_LT(annihilation(ln.basis, g, rng), 1e-10);
}

// Zuniga Anaya & Henrion, "An improved Toeplitz algorithm for polynomial matrix null-space
// computation" (2009), Example 3, the glnull case of DescriptorSystems.jl (test/test_nullrange.jl: nrank 2, degs [1, 2, 3]):
// G = [1 2; -2 s; 2 2s; -2s^2 s^3; -2+s^3 s+s^3], improper (E singular, no finite pole), in its
// exact realization (19 states) and its minimal one (8). Certificates, independent of the
// reductions: N(s) G(s) = 0 at sampled points with G from its coefficients; the indices by the
// rank test of the block Toeplitz matrices (the polynomial left null vectors of degree <= k
// span p (k + 1) - rank T_k = sum_j max(0, k - eta_j + 1)); the basis proper (El invertible),
// of McMillan degree 6 (controllable and observable), and of full row rank 3.
TEST(LeftNullspace, ImproperPolynomialMatrixOfZunigaHenrion) {
  std::vector<Matrix> Gk(4, Matrix::Zero(5, 2));  // G(s) = sum_k Gk[k] s^k
  Gk[0] << 1, 2, -2, 0, 2, 0, 0, 0, -2, 0;
  Gk[1](1, 1) = 1;
  Gk[1](2, 1) = 2;
  Gk[1](4, 1) = 1;
  Gk[2](3, 0) = -2;
  Gk[3](3, 1) = 1;
  Gk[3](4, 0) = 1;
  Gk[3](4, 1) = 1;
  auto G_at = [&](Complex s) {
    CMatrix g = CMatrix::Zero(5, 2);
    Complex sk(1.0, 0.0);
    for (const Matrix& c : Gk) {
      g += sk * c.cast<Complex>();
      sk *= s;
    }
    return g;
  };
  // Left null vectors of degree <= k: the left null space of T_k (block (i, i + j) = Gk[j]).
  auto null_count = [&](Index k) {
    Matrix T = Matrix::Zero(5 * (k + 1), 2 * (k + 4));
    for (Index i = 0; i <= k; ++i)
      for (Index j = 0; j < 4; ++j) T.block(5 * i, 2 * (i + j), 5, 2) = Gk[static_cast<std::size_t>(j)];
    const Vector sv = Eigen::JacobiSVD<Matrix>(T).singularValues();
    Index rank = 0;
    while (rank < sv.size() && sv(rank) > 1e-10 * sv(0)) ++rank;
    return T.rows() - rank;
  };
  std::vector<StateSpace> forms{test::zuniga_henrion()};
  forms.push_back(minimal_descriptor_realization(forms[0]).system);
  ASSERT_TRUE(forms[0].is_descriptor());
  EXPECT_EQ(forms[0].order(), 19);
  EXPECT_EQ(forms[1].order(), 8);
  test::Rng rng(5);
  for (const StateSpace& g : forms) {
    const LeftNullspace ln = left_nullspace(g);
    EXPECT_EQ(ln.normal_rank, 2);
    ASSERT_EQ(ln.degrees, (std::vector<Index>{1, 2, 3})) << "order " << g.order();
    for (Index k = 0; k <= 4; ++k) {
      Index want = 0;
      for (Index eta : ln.degrees) want += std::max<Index>(0, k - eta + 1);
      EXPECT_EQ(null_count(k), want) << "degree " << k;
    }
    const StateSpace& b = ln.basis;
    ASSERT_EQ(b.order(), 6);
    ASSERT_EQ(b.num_outputs(), 3);
    const Vector se = Eigen::JacobiSVD<Matrix>(b.E()).singularValues();
    EXPECT_GT(se.minCoeff(), 1e-8 * se.maxCoeff());
    const Matrix As = b.E().fullPivLu().solve(b.A()), Bs = b.E().fullPivLu().solve(b.B());
    Matrix ctrb(6, 6 * b.num_inputs()), obsv(6 * 3, 6);
    Matrix Ak = Matrix::Identity(6, 6);
    for (Index k = 0; k < 6; ++k) {
      ctrb.middleCols(k * b.num_inputs(), b.num_inputs()) = Ak * Bs;
      obsv.middleRows(k * 3, 3) = b.C() * Ak;
      Ak = (Ak * As).eval();
    }
    EXPECT_EQ(Eigen::JacobiSVD<Matrix>(ctrb).rank(), 6);
    EXPECT_EQ(Eigen::JacobiSVD<Matrix>(obsv).rank(), 6);
    for (int i = 0; i < 8; ++i) {
      const Complex s(rng.uniform(-3, 3), rng.uniform(0.5, 4));
      const CMatrix P = s * b.E().cast<Complex>() - b.A().cast<Complex>();
      const CMatrix N = b.C().cast<Complex>() * P.fullPivLu().solve(b.B().cast<Complex>()) + b.D().cast<Complex>();
      const CMatrix G = G_at(s);
      EXPECT_LT((N * G).norm(), 1e-10 * N.norm() * G.norm()) << "at " << s;
      EXPECT_EQ(Eigen::JacobiSVD<CMatrix>(N).rank(), 3);
    }
  }
}

TEST(SimpleBasis, RowsHaveTheirOwnDegreesAndNestedPoles) {
  test::Rng rng(21);
  const std::vector<Index> eta{3, 1, 2, 0};
  const StateSpace g = with_left_indices(rng, eta, 2);
  const LeftNullspace ln = left_nullspace(g);
  PoleSpec ps;
  ps.poles = {Complex(-1, 0), Complex(-2, 1), Complex(-3, 0)};  // slots: -1, -2+j, -2-j, -3
  const SimpleBasis sb = simple_basis(ln.basis, ps);
  ASSERT_EQ(sb.status, Status::solved) << sb.message;
  EXPECT_LT(annihilation(sb.basis, g, rng), 1e-10);
  for (Index i = 0; i < sb.basis.num_outputs(); ++i) {
    const StateSpace row = sb.basis.subsystem({i}, [&] {
      std::vector<Index> all;
      for (Index j = 0; j < sb.basis.num_inputs(); ++j) all.push_back(j);
      return all;
    }());
    const MinimalRealization mr = minimal_realization(row);
    EXPECT_EQ(mr.system.order(), sb.degrees[static_cast<std::size_t>(i)]) << "row " << i;
    // Poles: the first eta_i slots (a pair cut at the end becomes two reals at its real part).
    const std::vector<Complex> want = chain_poles(ps, sb.degrees[static_cast<std::size_t>(i)], false);
    const CVector got = poles(mr.system).finite;
    ASSERT_EQ(got.size(), static_cast<Index>(want.size()));
    for (const Complex& w : want) {
      double d = 1e9;
      for (Index k = 0; k < got.size(); ++k) d = std::min(d, std::abs(got(k) - w));
      EXPECT_LT(d, 1e-7) << "pole " << w << " of row " << i;
    }
  }
  std::vector<Index> sorted = sb.degrees;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<Index>{0, 1, 2, 3}));
}

}  // namespace
}  // namespace fdi

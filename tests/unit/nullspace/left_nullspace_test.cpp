// Left nullspace bases: prescribed left Kronecker indices recovered (systems built from a known
// canonical structure and hidden by random orthogonal transformations), the defining equation
// Nl G = 0 at random points, full row rank feedthrough, minimal degree; simple bases with
// nested prescribed poles.
#include "fdi/nullspace/left_nullspace.h"

#include <gtest/gtest.h>

#include <numeric>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/nullspace/simple_basis.h"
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

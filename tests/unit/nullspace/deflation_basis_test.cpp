// The deflation method of simple_basis.h: prescribed left indices up to 60 (where the chains
// method breaks down), every row decouples (annihilation at random points), the rows of the
// least degree are realized with exactly that degree and their poles, any combination of them
// too (least_degree_combination), the rows form a basis (full row rank at a random point), and
// the multiset of degrees is the prescribed one. Beyond degree 30 a single-output chain has
// modes its output sees below sqrt(eps): those that are unstable are cut and the others keep
// their place (simple_basis.h), so there the rows may be shorter than their degree (said in the
// status) and the certificate is at the sqrt(eps) level.
#include <gtest/gtest.h>

#include <numeric>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/nullspace/left_nullspace.h"
#include "fdi/nullspace/simple_basis.h"
#include "nullspace_cases.h"
#include "random_fault_plant.h"

namespace fdi {
namespace {

// Row i on its own chain states (the basis is block diagonal by rows).
StateSpace own_chain(const SimpleBasis& sb, Index i) {
  const Index off = sb.offsets[static_cast<std::size_t>(i)], o = sb.orders[static_cast<std::size_t>(i)];
  const StateSpace& b = sb.basis;
  return StateSpace(b.A().block(off, off, o, o), b.B().middleRows(off, o), b.C().block(i, off, 1, o),
                    b.D().row(i), b.ts());
}

// Distance from each wanted pole to the nearest pole of s, relative to max(1, |pole|).
double pole_error(const StateSpace& s, const std::vector<Complex>& want) {
  const CVector got = poles(s).finite;
  double worst = 0;
  for (const Complex& w : want) {
    double d = 1e300;
    for (Index k = 0; k < got.size(); ++k) d = std::min(d, std::abs(got(k) - w) / std::max(1.0, std::abs(w)));
    worst = std::max(worst, d);
  }
  return worst;
}

struct Case {
  std::vector<Index> eta;
  Index m;
};

class Deflation : public ::testing::TestWithParam<Case> {};

TEST_P(Deflation, RowsDecoupleAndTheLeastLevelIsExact) {
  const Case c = GetParam();
  test::Rng rng(101 + std::accumulate(c.eta.begin(), c.eta.end(), Index{0}));
  const StateSpace g = test::with_left_indices(rng, c.eta, c.m);
  const LeftNullspace ln = left_nullspace(g);
  PoleSpec ps;
  ps.poles = {Complex(-1, 0), Complex(-2, 0.5), Complex(-1.5, 0), Complex(-3, 0)};
  const SimpleBasis sb = simple_basis(ln.basis, ps, 0.0, SimpleBasisMethod::deflation);
  ASSERT_TRUE(usable(sb.status)) << sb.message;
  EXPECT_EQ(sb.method, SimpleBasisMethod::deflation);
  std::vector<Index> degrees = sb.degrees, want = c.eta;
  std::sort(degrees.begin(), degrees.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(degrees, want);
  const bool long_chains = want.back() > 30;
  const double bound = want.back() > 45 ? 1e-5 : (long_chains ? 1e-7 : 1e-10);
  EXPECT_LT(test::annihilation(sb.basis, g, rng), bound);
  // A basis: full row rank at a random point.
  const CMatrix N0 = FrequencyResponse(sb.basis).at(Complex(0.3, 1.7));
  Eigen::JacobiSVD<CMatrix> svd(N0);
  EXPECT_GT(svd.singularValues().minCoeff() / svd.singularValues().maxCoeff(), 1e-8);
  // The least level: each row minimal of its degree, with the first `degree` pole slots.
  Index least = 0;
  for (Index e : want)
    if (e > 0 && (least == 0 || e < least)) least = e;
  ASSERT_EQ(sb.least.degree, least);
  ASSERT_EQ(static_cast<Index>(sb.least.rows.size()), std::count(want.begin(), want.end(), least));
  bool shorter = false;
  for (Index i : sb.least.rows) {
    const StateSpace row = own_chain(sb, i);
    // The rest of the basis does not enter row i (block diagonal, C zero elsewhere).
    Matrix Crest = sb.basis.C().row(i);
    Crest.middleCols(sb.offsets[static_cast<std::size_t>(i)], sb.orders[static_cast<std::size_t>(i)]).setZero();
    EXPECT_EQ(Crest.norm(), 0.0);
    const Index o = sb.orders[static_cast<std::size_t>(i)];
    EXPECT_EQ(minimal_realization(row).system.order(), o) << "row " << i;
    if (long_chains) {
      EXPECT_LE(o, least);
      shorter = shorter || o < least;
    } else {
      EXPECT_EQ(o, least) << "row " << i;
      EXPECT_LT(pole_error(row, chain_poles(ps, least, false)), 1e-6) << "row " << i;
    }
    EXPECT_LT(test::annihilation(row, g, rng), bound);
  }
  if (shorter) {
    EXPECT_EQ(sb.status, Status::solved_inaccurate);
    EXPECT_NE(sb.message.find("cut"), std::string::npos) << sb.message;
  }
  if (want.back() > 45) {
    EXPECT_EQ(sb.status, Status::solved_inaccurate);
  }
  // A combination of the least rows: again of the least degree, and decoupling.
  const Vector h = Vector::LinSpaced(static_cast<Index>(sb.least.rows.size()), 1.0, 2.0);
  const LeastCombination lc = least_degree_combination(sb, h, ps);
  if (want.back() > 45 && !usable(lc.status)) return;  // a breakdown is reported, not thrown
  ASSERT_TRUE(usable(lc.status)) << lc.message;
  const StateSpace& q = lc.row;
  if (!long_chains) {
    EXPECT_EQ(q.order(), least);
  }
  EXPECT_LE(q.order(), least);
  EXPECT_EQ(minimal_realization(q).system.order(), q.order());
  EXPECT_LT(test::annihilation(q, g, rng), bound);
  // Rows above the least level keep the shorter chains: said in the status.
  const bool multi = std::count(want.begin(), want.end(), least) + std::count(want.begin(), want.end(), Index{0}) <
                     static_cast<Index>(want.size());
  if (multi) {
    EXPECT_EQ(sb.status, Status::solved_inaccurate);
  }
  EXPECT_TRUE(poles(sb.basis).finite.real().maxCoeff() < 0) << "the basis must be stable";
}

INSTANTIATE_TEST_SUITE_P(Indices, Deflation,
                         ::testing::Values(Case{{3, 3}, 1}, Case{{4, 2, 0, 1}, 3}, Case{{6, 6, 3}, 2},
                                           Case{{12, 12}, 2}, Case{{10, 5, 5, 2, 0}, 3},
                                           Case{{25, 25, 25}, 1}, Case{{40, 41}, 2}, Case{{60, 60}, 2}));

TEST(Deflation, AutomaticKeepsTheChainsMethodWhenWellConditioned) {
  test::Rng rng(5);
  const StateSpace g = test::with_left_indices(rng, {2, 1}, 2);
  const SimpleBasis sb = simple_basis(left_nullspace(g).basis, PoleSpec{});
  EXPECT_EQ(sb.status, Status::solved);
  EXPECT_EQ(sb.method, SimpleBasisMethod::chains);
}

// [Gu Gd; I 0] of the bench's random plant (random_fault_plant.h, seed 2): n states, 2 u, 1 d, 3 y.
StateSpace random_plant_reads(Index n) {
  test::Rng rng(2);
  const StateSpace g = test::random_fault_plant(rng, n, 2, 1, 2, 3);
  const Index p = g.num_outputs();
  Matrix C = Matrix::Zero(p + 2, n), D = Matrix::Zero(p + 2, 3);
  C.topRows(p) = g.C();
  D.topRows(p) = g.D().leftCols(3);
  D.block(p, 0, 2, 2) = Matrix::Identity(2, 2);
  return StateSpace(g.A(), g.B().leftCols(3), C, D);
}

// Whether the poles of s are the requested `want` (each of them): by their mean, trace(A) / n,
// which rounding moves by O(eps ||A||) where the computed eigenvalues of a pole of multiplicity n
// spread by O(eps^(1/n)).
bool poles_assigned(const StateSpace& s, double want) {
  const Index n = s.order();
  return n == 0 || std::abs(s.A().trace() / static_cast<double>(n) - want) <= 1e-8 * std::max(1.0, s.A().norm());
}

// injected_rows counts exactly the rows whose poles the minimum-energy injection left unassigned
// (simple_basis.h; it applies to rows realized with exactly their degree, the others keep their
// unseen stable modes): at 60 states (indices {29, 30}) the least-degree chain takes it, so its
// poles are not the requested -3, while a row placed by the Schur method has all its poles
// there; at 10 states (indices {4, 5}) no row takes it. The same for least_degree_combination's
// one row.
TEST(Deflation, InjectedRowsAreTheRowsWhosePolesAreNotAssigned) {
  PoleSpec spec;
  spec.sdeg = -3.0;
  for (const Index n : {Index{10}, Index{60}}) {
    SCOPED_TRACE(n);
    const SimpleBasis sb = simple_basis(left_nullspace(random_plant_reads(n)).basis, spec, 0.0, SimpleBasisMethod::deflation);
    ASSERT_TRUE(usable(sb.status)) << sb.message;
    Index unassigned = 0;
    for (Index i = 0; i < sb.basis.num_outputs(); ++i)
      if (sb.orders[static_cast<std::size_t>(i)] > 0 && sb.orders[static_cast<std::size_t>(i)] == sb.degrees[static_cast<std::size_t>(i)] &&
          !poles_assigned(own_chain(sb, i), -3.0))
        ++unassigned;
    EXPECT_EQ(sb.injected_rows, unassigned) << sb.message;
    if (n == 10) {
      EXPECT_EQ(sb.injected_rows, 0) << sb.message;
    } else {
      EXPECT_GT(sb.injected_rows, 0) << sb.message;
    }
    EXPECT_EQ(sb.injected_rows > 0, sb.message.find("minimum-energy injection") != std::string::npos) << sb.message;
    ASSERT_GT(sb.least.degree, 0);
    const LeastCombination lc =
        least_degree_combination(sb, Vector::Ones(static_cast<Index>(sb.least.rows.size())), spec);
    ASSERT_TRUE(usable(lc.status)) << lc.message;
    EXPECT_EQ(lc.injected_rows, poles_assigned(lc.row, -3.0) ? 0 : 1) << lc.message;
  }
}

TEST(Deflation, MisuseThrows) {
  test::Rng rng(6);
  const StateSpace g = test::with_left_indices(rng, {2, 1}, 2);
  const SimpleBasis chains = simple_basis(left_nullspace(g).basis, PoleSpec{}, 0.0, SimpleBasisMethod::chains);
  EXPECT_THROW(least_degree_combination(chains, Vector::Ones(1), PoleSpec{}), std::invalid_argument);
  const SimpleBasis defl = simple_basis(left_nullspace(g).basis, PoleSpec{}, 0.0, SimpleBasisMethod::deflation);
  EXPECT_THROW(least_degree_combination(defl, Vector::Ones(5), PoleSpec{}), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

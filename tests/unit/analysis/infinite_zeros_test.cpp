// The infinite zero structure (infinite_zeros.h) of systems whose structure is known by
// construction: channels 1 / (s + a)^r_i (an order r_i zero at infinity each; r_i = 0 a
// feedthrough), mixed by random orthogonal input, output and state transformations, with hidden
// (uncontrollable or unobservable) modes, extra dependent outputs (left structure) and inputs
// (right structure), none of which change the orders.
#include "fdi/analysis/infinite_zeros.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "random_systems.h"

namespace fdi {
namespace {

// diag(1 / (s + a_i)^r_i) hidden: states of chain i x_1' = -a x_1 + c x_2, .., x_r' = -a x_r + u_i,
// y_i = x_1 (couplings c_k in [0.5, 2]); `hidden` extra stable modes (rates in [0.5, 5]) driven by u
// but not seen by y; `fast` modes z' = -a z + b u_0 (rates in [1e3, 1e4]) seen by y_0 (y_0 += c z:
// a relative-degree-one path, so orders[0] must be 1); then y -> Uo [y; K y] (extra_outputs rows
// K y), u -> [u, L u] (extra_inputs columns), x -> V x, all with random orthogonal Uo, Ui, V.
StateSpace iz_known_plant(test::Rng& rng, const std::vector<Index>& orders, Index hidden, Index fast,
                          Index extra_outputs, Index extra_inputs) {
  const Index q = static_cast<Index>(orders.size());
  Index nc = 0;
  for (Index r : orders) nc += r;
  const Index n = nc + hidden + fast;
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, q), C = Matrix::Zero(q, n), D = Matrix::Zero(q, q);
  Index at = 0;
  for (Index i = 0; i < q; ++i) {
    const Index r = orders[static_cast<std::size_t>(i)];
    if (r == 0) {
      D(i, i) = rng.uniform(0.5, 2.0);
      continue;
    }
    const double a = rng.uniform(0.5, 2.0);
    for (Index k = 0; k < r; ++k) {
      A(at + k, at + k) = -a;
      if (k + 1 < r) A(at + k, at + k + 1) = rng.uniform(0.5, 2.0);
    }
    B(at + r - 1, i) = rng.uniform(0.5, 2.0);
    C(i, at) = 1.0;
    at += r;
  }
  for (Index k = 0; k < hidden; ++k) A(nc + k, nc + k) = -rng.uniform(0.5, 5.0);
  if (hidden > 0) {
    A.block(nc, nc, hidden, hidden) += 0.3 * Matrix(rng.normal(hidden, hidden).triangularView<Eigen::StrictlyUpper>());
    B.middleRows(nc, hidden) = rng.normal(hidden, q);
  }
  for (Index k = 0; k < fast; ++k) {
    const Index z = nc + hidden + k;
    A(z, z) = -std::exp(rng.uniform(std::log(1e3), std::log(1e4)));
    B(z, 0) = rng.uniform(0.5, 2.0);
    C(0, z) = rng.uniform(0.5, 2.0);
  }
  Matrix Cx(q + extra_outputs, n), Dx(q + extra_outputs, q);
  const Matrix K = rng.normal(extra_outputs, q);
  Cx << C, K * C;
  Dx << D, K * D;
  const Matrix L = rng.normal(q, extra_inputs);
  Matrix Bx(n, q + extra_inputs), Dy(q + extra_outputs, q + extra_inputs);
  Bx << B, B * L;
  Dy << Dx, Dx * L;
  const Matrix V = rng.orthogonal(n), Uo = rng.orthogonal(q + extra_outputs), Ui = rng.orthogonal(q + extra_inputs);
  return StateSpace(V.transpose() * A * V, V.transpose() * Bx * Ui, Uo * Cx * V, Uo * Dy * Ui);
}

// Silverman's count by the block Toeplitz matrices of the Markov parameters (a second, independent
// reading for well-conditioned systems): the first k with rank T_k - rank T_(k-1) = normal rank,
// with the increments; SVD ranks relative to the largest block at 1e-9.
std::vector<Index> iz_toeplitz_increments(const StateSpace& s, Index kmax) {
  const Index p = s.num_outputs(), m = s.num_inputs();
  std::vector<Matrix> G{s.D()};
  Matrix K = s.B();
  for (Index j = 1; j <= kmax; ++j) {
    G.push_back(s.C() * K);
    K = s.A() * K;
  }
  double scale = 0.0;
  for (const Matrix& g : G) scale = std::max(scale, g.norm());
  std::vector<Index> inc;
  Index previous = 0;
  for (Index k = 0; k <= kmax; ++k) {
    Matrix T = Matrix::Zero((k + 1) * p, (k + 1) * m);
    for (Index i = 0; i <= k; ++i)
      for (Index j = 0; j <= i; ++j) T.block(i * p, j * m, p, m) = G[static_cast<std::size_t>(i - j)];
    const Eigen::JacobiSVD<Matrix> svd(T);
    Index rank = 0;
    while (rank < svd.singularValues().size() && svd.singularValues()(rank) > 1e-9 * scale) ++rank;
    inc.push_back(rank - previous);
    previous = rank;
  }
  return inc;
}

TEST(InfiniteZeros, KnownOrdersSurviveOrthogonalMixingAndKroneckerStructure) {
  const std::vector<std::vector<Index>> cases{{0}, {1}, {3}, {0, 2}, {1, 1}, {1, 4}, {0, 1, 3}, {2, 2, 5}, {0, 0, 1, 2}};
  int seed = 0;
  for (const auto& orders : cases)
    for (Index extra_out : {0, 1})
      for (Index extra_in : {0, 2}) {
        test::Rng rng(static_cast<std::uint64_t>(100 + ++seed));
        const StateSpace s = iz_known_plant(rng, orders, 3, 0, extra_out, extra_in);
        const InfiniteZeroStructure iz = infinite_zero_structure(s);
        std::vector<Index> expect;
        Index rmax = 0;
        for (Index r : orders)
          if (r > 0) expect.push_back(r);
        std::sort(expect.begin(), expect.end());
        for (Index r : orders) rmax = std::max(rmax, r);
        const Index q = static_cast<Index>(orders.size());
        EXPECT_EQ(iz.orders, expect) << "seed " << seed;
        EXPECT_EQ(iz.max_order, rmax) << "seed " << seed;
        EXPECT_EQ(iz.normal_rank, q) << "seed " << seed;
        Index sum = 0;
        for (Index r : iz.ranks) sum += r;
        EXPECT_EQ(sum, q) << "seed " << seed;
        EXPECT_EQ(iz.ranks.empty() ? Index{0} : iz.ranks[0], static_cast<Index>(std::count(orders.begin(), orders.end(), 0)));
        // Silverman: rank T_k - rank T_(k-1) = sigma_0 + .. + sigma_k.
        const std::vector<Index> inc = iz_toeplitz_increments(s, rmax + 2);
        Index cum = 0;
        for (std::size_t k = 0; k < inc.size(); ++k) {
          cum += k < iz.ranks.size() ? iz.ranks[k] : 0;
          EXPECT_EQ(inc[k], cum) << "seed " << seed << " k " << k;
        }
      }
}

TEST(InfiniteZeros, GenericRandomSystemsAgreeWithTheToeplitzCount) {
  // Random (A, B, C) with D of rank d and C B of chosen rank: no structure planted beyond that,
  // so the Toeplitz increments of the well-conditioned data are the reference.
  for (int seed = 1; seed <= 30; ++seed) {
    test::Rng rng(static_cast<std::uint64_t>(seed));
    const Index n = 2 + seed % 6, m = 1 + seed % 3, p = 1 + (seed / 3) % 3;
    const Index d = std::min<Index>(seed % 2, std::min(m, p));
    const Matrix A = rng.normal(n, n) / std::sqrt(static_cast<double>(n));
    Matrix B = rng.normal(n, m), C = rng.normal(p, n);
    if (seed % 4 == 0) B.col(0) = Vector::Zero(n);  // a zero input: right index 0
    const Matrix D = rng.normal(p, d) * rng.normal(d, m);
    const StateSpace s(A, B, C, D);
    const InfiniteZeroStructure iz = infinite_zero_structure(s);
    const std::vector<Index> inc = iz_toeplitz_increments(s, n + 1);
    Index cum = 0;
    for (std::size_t k = 0; k < inc.size(); ++k) {
      cum += k < iz.ranks.size() ? iz.ranks[k] : 0;
      EXPECT_EQ(inc[k], cum) << "seed " << seed << " k " << k;
    }
    EXPECT_EQ(iz.normal_rank, normal_rank(s)) << seed;
  }
}

TEST(InfiniteZeros, FastModesBesideASlowHighRelativeDegreeChannel) {
  // Order 60: channels of relative degree 1 and 6 (couplings ~1, poles ~-1), the first with 53
  // parallel modes at -1e3 .. -1e4, under a random orthogonal similarity. The Markov parameter
  // that carries the order-6 zero is C A^5 B ~ 1 beside the first channel's C A^j B ~ 1e4^j: in the
  // Toeplitz test (parameters of G(alpha s), alpha = ||A||_1, so that they stay of one size) it is
  // 1e-20 of the largest block, below any rank tolerance in double precision.
  for (int seed = 1; seed <= 3; ++seed) {
    test::Rng rng(static_cast<std::uint64_t>(600 + seed));
    const StateSpace s = iz_known_plant(rng, {1, 6}, 0, 53, 0, 0);
    ASSERT_EQ(s.order(), 60);
    const double alpha = s.A().cwiseAbs().colwise().sum().maxCoeff();
    double largest = 0.0, sixth = 0.0;
    Matrix K = s.B() / alpha;
    for (Index j = 1; j <= 60; ++j) {
      const double g = (s.C() * K).norm();
      largest = std::max(largest, g);
      if (j == 6) sixth = Eigen::JacobiSVD<Matrix>(s.C() * K).singularValues()(1);
      K = (s.A() / alpha) * K;
    }
    EXPECT_LT(sixth, 1e-16 * largest) << seed;  // what the Toeplitz count would have to see
    const InfiniteZeroStructure iz = infinite_zero_structure(s);
    EXPECT_EQ(iz.orders, (std::vector<Index>{1, 6})) << seed;
    EXPECT_EQ(iz.max_order, 6) << seed;
    EXPECT_EQ(iz.normal_rank, 2) << seed;
    EXPECT_GT(iz.margin, 1e3) << seed;  // every rank decision clear by three orders of magnitude
  }
}

TEST(InfiniteZeros, DescriptorIsRefused) {
  StateSpace s(Matrix::Identity(2, 2), Matrix::Ones(2, 1), Matrix::Ones(1, 2), Matrix::Zero(1, 1));
  s = StateSpace(s.A(), Matrix::Identity(2, 2) * 2.0, s.B(), s.C(), s.D());
  EXPECT_THROW(infinite_zero_structure(s), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

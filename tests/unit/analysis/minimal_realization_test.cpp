// Staircase forms and minimal realization: known minimal orders, transfer function preserved.
#include "fdi/analysis/minimal_realization.h"

#include <gtest/gtest.h>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/staircase.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

using test::near;

double max_rel_response_error(const StateSpace& a, const StateSpace& b, test::Rng& rng) {
  const FrequencyResponse fa(a), fb(b);
  double worst = 0;
  // Points at distance >= 1 from the spectrum (|eig| <= 0.6 + couplings): the evaluation itself
  // is then well conditioned, and the comparison measures the realizations.
  for (int i = 0; i < 12; ++i) {
    const Complex s(rng.uniform(-3, 3), rng.uniform(1.5, 5));
    const CMatrix ga = fa.at(s), gb = fb.at(s);
    worst = std::max(worst, (ga - gb).norm() / std::max(ga.norm(), 1e-300));
  }
  return worst;
}

struct KalmanCase {
  Index nco, ncno, nnco, nncno, m, p;
  double ts;
};

class MinimalRealizationTest : public ::testing::TestWithParam<KalmanCase> {};

TEST_P(MinimalRealizationTest, RemovesExactlyTheKnownParts) {
  const KalmanCase c = GetParam();
  test::Rng rng(1000 + c.nco * 7 + c.ncno * 13 + c.nnco * 17 + c.nncno);
  const test::KalmanSystem k = test::kalman_system(rng, c.nco, c.ncno, c.nnco, c.nncno, c.m, c.p, c.ts);
  const MinimalRealization mr = minimal_realization(k.system);
  EXPECT_EQ(mr.system.order(), c.nco);
  EXPECT_EQ(mr.uncontrollable, c.nnco + c.nncno);
  EXPECT_EQ(mr.unobservable, c.ncno);
  EXPECT_LT(max_rel_response_error(mr.system, k.minimal, rng), 1e-10);
  EXPECT_LT(max_rel_response_error(mr.system, k.system, rng), 1e-10);
  EXPECT_EQ(mr.system.input_names(), k.system.input_names());
  EXPECT_EQ(mr.system.output_names(), k.system.output_names());
  EXPECT_FALSE(mr.system.is_descriptor());
}

INSTANTIATE_TEST_SUITE_P(Kalman, MinimalRealizationTest,
                         ::testing::Values(KalmanCase{3, 2, 2, 1, 2, 2, 0.0},
                                           KalmanCase{5, 0, 0, 0, 1, 1, 0.0},
                                           KalmanCase{4, 3, 0, 0, 2, 3, 0.0},
                                           KalmanCase{4, 0, 3, 0, 3, 1, 0.0},
                                           KalmanCase{10, 5, 5, 5, 2, 2, 0.0},
                                           KalmanCase{20, 8, 6, 4, 3, 2, 0.0},
                                           KalmanCase{40, 10, 10, 10, 2, 3, 0.0},
                                           KalmanCase{60, 15, 15, 10, 3, 3, 0.0},
                                           KalmanCase{6, 2, 2, 2, 2, 2, 0.1},
                                           KalmanCase{30, 5, 5, 5, 1, 2, 0.05},
                                           KalmanCase{0, 2, 2, 2, 2, 2, 0.0}));

TEST(Staircase, ControllabilityFormHasZeroBlocks) {
  test::Rng rng(7);
  const test::KalmanSystem k = test::kalman_system(rng, 6, 2, 3, 1, 2, 2);
  const Staircase s = controllability_staircase(k.system);
  ASSERT_EQ(s.reduced_order, 8);
  const Index nuc = 4;
  const StateSpace& t = s.system;
  // Uncontrollable part leads: B and the lower-left coupling vanish.
  EXPECT_LT(t.B().topRows(nuc).norm(), 1e-12 * k.system.B().norm());
  EXPECT_LT(t.A().block(0, nuc, nuc, 8).norm(), 1e-12 * k.system.A().norm());
  // Q, Z orthogonal; the transformation reproduces the form.
  EXPECT_TRUE(near(s.Q * s.Q.transpose(), Matrix::Identity(12, 12), 1e-13, 1e-13));
  EXPECT_TRUE(near(s.Q * k.system.A() * s.Z, t.A(), 1e-12));
  EXPECT_TRUE(near(s.Q * k.system.B(), t.B(), 1e-12));
  EXPECT_TRUE(near(k.system.C() * s.Z, t.C(), 1e-12));
  // 8 controllable states reached two at a time: controllability indices 4 and 4.
  EXPECT_EQ(staircase_indices(s.blocks), (std::vector<Index>{4, 4}));
}

TEST(Staircase, ObservabilityIndicesOfAChainAreKnown) {
  // A chain of integrators observed at its end: a single observability index n.
  const Index n = 6;
  Matrix A = Matrix::Zero(n, n);
  for (Index i = 0; i + 1 < n; ++i) A(i + 1, i) = 1.0;
  Matrix C = Matrix::Zero(1, n);
  C(0, n - 1) = 1.0;
  const StateSpace s(A, Matrix::Zero(n, 1), C, Matrix::Zero(1, 1));
  const Staircase o = observability_staircase(s);
  EXPECT_EQ(o.reduced_order, n);
  EXPECT_EQ(staircase_indices(o.blocks), (std::vector<Index>{n}));
}

TEST(MinimalRealization, DescriptorWithInvertibleE) {
  test::Rng rng(11);
  const test::KalmanSystem k = test::kalman_system(rng, 5, 2, 2, 0, 2, 2);
  const Index n = k.system.order();
  const Matrix Q = rng.orthogonal(n), Z = rng.orthogonal(n);
  const Matrix E0 = Matrix::Identity(n, n) + 0.3 * rng.normal(n, n);
  // (Q E0, Q E0 A) realizes the same transfer function as (I, A): E0^-1 cancels.
  const StateSpace d(Q * E0 * k.system.A() * Z, Q * E0 * Z, Q * E0 * k.system.B(),
                     k.system.C() * Z, k.system.D());
  ASSERT_TRUE(d.is_descriptor());
  const MinimalRealization mr = minimal_realization(d);
  EXPECT_EQ(mr.system.order(), 5);
  EXPECT_LT(max_rel_response_error(mr.system, k.minimal, rng), 1e-10);
}

TEST(MinimalRealization, StaticGainAndEmpty) {
  const StateSpace g = StateSpace::gain(Matrix::Ones(2, 3));
  EXPECT_EQ(minimal_realization(g).system.order(), 0);
  const Matrix A = Matrix::Identity(3, 3) * -1.0;
  const StateSpace z(A, Matrix::Zero(3, 1), Matrix::Ones(1, 3), Matrix::Zero(1, 1));
  EXPECT_EQ(minimal_realization(z).system.order(), 0);
}

}  // namespace
}  // namespace fdi

// Exact synthesis with long nullspace chains: a plant of order 60 with 3 outputs and 3 inputs
// to decouple has a left nullspace of two rows of degrees ~30, where the chains (Luenberger)
// simple basis breaks down (simple_basis.h); the deflation basis must give a generator of the
// least order, stable, with the decoupling certificate at the rounding level, that detects both
// faults. The certificate is recomputed here at random points, independently of the synthesis.
#include <gtest/gtest.h>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/poles.h"
#include "fdi/synthesis/residual_generator.h"
#include "fdi/synthesis/exact_detection.h"
#include "random_systems.h"

namespace fdi {
namespace {

// n states, u (2), d (1), f (2), 3 outputs; A a hidden chain of width 3 (as bench/nullspace).
FaultPlant long_chain_plant(Index n) {
  test::Rng rng(4000 + static_cast<std::uint64_t>(n));
  const Matrix U = rng.orthogonal(n);
  const Matrix A = U * test::chain_block(rng, n, -2.0, -0.1, 3) * U.transpose();
  Matrix B = Matrix::Zero(n, 5);
  B.topLeftCorner(3, 3) = rng.normal(3, 3);
  B = U * B;
  B.rightCols(2) = rng.normal(n, 2);
  Matrix D = Matrix::Zero(3, 5);
  D.leftCols(2) = rng.normal(3, 2);
  StateSpace g(A, B, rng.normal(3, n), D);
  g.set_inputs({{"u1", "u", ""}, {"u2", "u", ""}, {"d1", "d", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  g.set_outputs(numbered_signals("y", 3, "y"));
  return fault_plant(g);
}

TEST(ExactDetection, LongChainsGiveTheLeastOrderByDeflation) {
  const FaultPlant fp = long_chain_plant(60);
  DetectionOptions opt;
  opt.strong = false;
  const DetectionResult r = exact_fault_detection(fp, opt);
  ASSERT_TRUE(usable(r.status)) << r.message;
  ASSERT_EQ(r.basis_degrees.size(), 2u);
  EXPECT_EQ(r.least_order, std::min(r.basis_degrees[0], r.basis_degrees[1]));
  EXPECT_EQ(r.generator.Q.order(), r.least_order);
  EXPECT_LT(r.generator.decoupling_residual, 1e-10);
  EXPECT_TRUE(is_stable(r.generator.Q));
  EXPECT_EQ(r.generator.signature, (std::vector<int>{1, 1}));
  // Independent certificate: Q [Gu Gd; I 0] at random points, relative.
  const StateSpace G1 = plant_to_reads(fp, {0, 1, 2});
  const FrequencyResponse fq(r.generator.Q), fg(G1);
  test::Rng rng(9);
  for (int k = 0; k < 8; ++k) {
    const Complex s(rng.uniform(-1, 1), rng.uniform(0.2, 5));
    const CMatrix Q = fq.at(s), G = fg.at(s);
    EXPECT_LT((Q * G).norm() / (Q.norm() * G.norm()), 1e-10) << "at " << s;
  }
}

}  // namespace
}  // namespace fdi

// Exact least-order synthesis on high-order plants whose left minimal indices are known by
// construction (known_indices_plant.h: a block-diagonal plant whose block i of n_i states has
// the index n_i - 1, hidden by orthogonal state and output transformations): the nullspace must
// find the indices, the generator must have the least order min n_i - 1, be stable, detect both faults, and decouple u and d to the rounding
// level. The certificate is recomputed here at random points, independently of the synthesis.
#include <gtest/gtest.h>

#include <algorithm>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/poles.h"
#include "fdi/synthesis/exact_detection.h"
#include "fdi/synthesis/residual_generator.h"
#include "known_indices_plant.h"

namespace fdi {
namespace {

void expect_least_order(std::uint64_t seed, const std::vector<Index>& blocks) {
  const test::KnownIndicesPlant k = test::known_indices_plant(seed, blocks);
  const Index nb = static_cast<Index>(blocks.size());
  const FaultPlant fp = fault_plant(k.plant);
  DetectionOptions opt;
  opt.strong = false;
  const DetectionResult r = exact_fault_detection(fp, opt);
  ASSERT_TRUE(usable(r.status)) << r.message;
  const std::vector<Index>& want = k.indices;
  EXPECT_EQ(r.basis_degrees, want);
  EXPECT_EQ(r.least_order, want[0]);
  EXPECT_EQ(r.generator.Q.order(), want[0]);
  EXPECT_EQ(r.status, Status::solved) << r.message;
  EXPECT_TRUE(is_stable(r.generator.Q));
  EXPECT_EQ(r.generator.signature, (std::vector<int>{1, 1}));
  std::vector<Index> ud, f;
  for (Index j = 0; j < 2 + nb; ++j) ud.push_back(j);
  f = {2 + nb, 3 + nb};
  EXPECT_LT(r.generator.decoupling_residual, 1e-10);
  // Independent certificate: Q [Gu Gd; I 0] at random points, relative to ||Q|| ||G1||.
  const StateSpace G1 = plant_to_reads(fp, ud);
  const FrequencyResponse fq(r.generator.Q), fg(G1);
  test::Rng rng(11);
  for (int j = 0; j < 8; ++j) {
    const Complex s(rng.uniform(-0.05, 1), rng.uniform(0.2, 5));
    const CMatrix Q = fq.at(s), G = fg.at(s);
    EXPECT_LT((Q * G).norm() / (Q.norm() * G.norm()), 1e-10) << "at " << s;
  }
  // The internal form is Q [Gf; 0]: compared pointwise with the series of Q and the plant.
  const StateSpace Gf = plant_to_reads(fp, f);
  const FrequencyResponse fr(r.generator.Rf), ff(Gf);
  for (int j = 0; j < 4; ++j) {
    const Complex s(rng.uniform(-0.05, 1), rng.uniform(0.2, 5));
    const CMatrix R = fr.at(s), QG = fq.at(s) * ff.at(s);
    EXPECT_LT((R - QG).norm(), 1e-8 * fq.at(s).norm() * ff.at(s).norm()) << "at " << s;
  }
}

// Indices {19, 29, 49}: least order 19.
TEST(KnownIndices, LeastOrderAt100States) { expect_least_order(5100, {30, 20, 50}); }

// Indices {39, 59, 99}: least order 39 (about 3 s on a loaded machine under nice 19).
TEST(KnownIndices, LeastOrderAt200States) { expect_least_order(5200, {60, 40, 100}); }

}  // namespace
}  // namespace fdi

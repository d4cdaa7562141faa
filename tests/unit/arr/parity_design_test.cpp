// The least-order parity relation as a residual generator (fdi design --method parity), checked
// against the nullspace method on the discrete winding model (IAR winding-process paper): for every achievable
// signature the parity design has the signature and the order of the nullspace design for the
// same request, its decoupling certificate ||Q [Gu Gd Gf,S; I 0 0]|| / (||Q|| ||G1||) at random
// points of the plane is at the rounding level, and its realization (transposed direct form) is
// the FIR w (Y_s - T_u U_s) sample by sample.
#include "fdi/arr/parity_space.h"

#include <gtest/gtest.h>

#include <random>

#include "arr_sets.h"
#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/simulate.h"
#include "fdi/core/tolerance.h"
#include "fdi/synthesis/achievable_signatures.h"
#include "fdi/synthesis/isolation_bank.h"

namespace fdi::arr {
namespace {

StateSpace winding() { return Model::load(test::kDesigns + "/winding/model.toml").evaluate(); }

struct ParityRequest {
  std::vector<std::string> detect, decouple;
};
ParityRequest request_of(const std::vector<int>& row, const std::vector<std::string>& faults) {
  ParityRequest r;
  for (std::size_t j = 0; j < faults.size(); ++j) (row[j] ? r.detect : r.decouple).push_back(faults[j]);
  return r;
}

// max over seeded random points z (0.3 < |z| < 3, off the unit circle and the poles at 0) of
// ||Q(z) G1(z)||_2 / (||Q(z)||_2 ||G1(z)||_2).
double decoupling_certificate(const StateSpace& Q, const StateSpace& G1) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> radius(std::log(0.3), std::log(3.0)), angle(-3.14159, 3.14159);
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    const Complex z = std::polar(std::exp(radius(rng)), angle(rng));
    const CMatrix q = frequency_response(Q, z), g = frequency_response(G1, z);
    worst = std::max(worst, sigma_max(q * g) / (sigma_max(q) * sigma_max(g)));
  }
  return worst;
}

TEST(ParityDesign, WindingSignaturesAndOrdersEqualTheNullspaceDesigns) {
  const StateSpace sys = winding();
  const FaultPlant fp = fault_plant(sys);
  const std::vector<std::vector<int>> rows = achievable_signatures(fp).signatures;
  ASSERT_GT(rows.size(), 10u);
  DetectionOptions weak;
  weak.strong = false;
  const IsolationBank bank = isolation_bank(fp, rows, weak);
  ASSERT_EQ(bank.generators.size(), rows.size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ParityRequest rq = request_of(rows[i], fp.faults);
    const ParityRelation rel = least_order_parity_relation(sys, rq.detect, rq.decouple);
    ASSERT_TRUE(usable(rel.status)) << "row " << i << ": " << rel.message;
    EXPECT_EQ(rel.signature, rows[i]) << "row " << i;
    EXPECT_EQ(rel.generator.order(), rel.order);
    // Certificate, scaled: the parity generator annihilates [Gu Gd Gf,S; I 0 0].
    std::vector<Index> cols = sys.input_indices("u");
    for (Index j : fault_columns(fp, rq.decouple)) cols.push_back(j);
    EXPECT_LT(decoupling_certificate(rel.generator, plant_to_reads(fp, cols)), 1e3 * tol::eps) << "row " << i;
    const DetectionResult& ns = bank.generators[i];
    if (!usable(ns.status)) continue;  // the nullspace bank misses a few rows (see the report below)
    ++compared;
    EXPECT_EQ(ns.generator.signature, rel.signature) << "row " << i;
    EXPECT_EQ(ns.generator.Q.order(), rel.order) << "row " << i;
  }
  EXPECT_GE(compared, 15u);
}

TEST(ParityDesign, DefaultRequestHasTheLeastOrderOfExactDetection) {
  const StateSpace sys = winding();
  const ParityRelation rel = least_order_parity_relation(sys, {}, {});
  ASSERT_TRUE(usable(rel.status)) << rel.message;
  DetectionOptions o;
  o.strong = false;
  const DetectionResult ns = exact_fault_detection(fault_plant(sys), o);
  ASSERT_TRUE(usable(ns.status)) << ns.message;
  EXPECT_EQ(rel.order, ns.least_order);
  EXPECT_EQ(rel.signature, ns.generator.signature);
  EXPECT_NEAR(rel.w.norm(), 1.0, 1e-12);
  EXPECT_GT(rel.space_dimension, 0);
}

// The realization is the FIR r[k] = w (Y_s[k-s] - T_u U_s[k-s]) from sample s on, and a
// fault-free run gives r = 0 to rounding while a decoupled fault leaves it at 0 too.
TEST(ParityDesign, GeneratorIsTheParityRelationSampleBySample) {
  const StateSpace sys = winding();
  const ParityRelation rel = least_order_parity_relation(sys, {"f_u1", "f_T1"}, {"f_Omega2"});
  ASSERT_TRUE(usable(rel.status)) << rel.message;
  const Index s = rel.order, N = 120, p = sys.num_outputs();
  const auto iu = sys.input_indices("u");
  const Index m = static_cast<Index>(iu.size());
  Matrix u = Matrix::Zero(N, sys.num_inputs());
  for (Index k = 0; k < N; ++k)
    for (Index c : iu) u(k, c) = std::sin(0.07 * static_cast<double>((c + 2) * k)) + 0.2 * std::cos(0.31 * static_cast<double>(k));
  const Index jO2 = sys.input_index("f_Omega2"), jT1 = sys.input_index("f_T1");
  for (Index k = 30; k < N; ++k) u(k, jO2) = 0.7;  // decoupled
  const SimulationResult y = simulate(sys, u);
  Matrix z(N, p + m);
  z << y.y, u(Eigen::all, iu);
  const SimulationResult r = simulate(rel.generator, z);
  double zmax = z.cwiseAbs().maxCoeff();
  for (Index k = s; k < N; ++k) {
    double fir = 0;
    for (Index t = 0; t <= s; ++t)
      fir += rel.w.segment(t * p, p).dot(y.y.row(k - s + t)) - rel.v.segment(t * m, m).dot(u(k - s + t, iu));
    EXPECT_NEAR(r.y(k, 0), fir, 1e-12 * zmax) << "k " << k;
    EXPECT_NEAR(r.y(k, 0), 0.0, 1e-12 * zmax) << "k " << k;
  }
  // A detected fault makes it nonzero.
  Matrix uf = u;
  for (Index k = 60; k < N; ++k) uf(k, jT1) = 0.5;
  const SimulationResult yf = simulate(sys, uf);
  Matrix zf(N, p + m);
  zf << yf.y, u(Eigen::all, iu);
  EXPECT_GT(simulate(rel.generator, zf).y.col(0).tail(N - 60).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(ParityDesign, RejectsMisuseAndReportsNoSolution) {
  const StateSpace sys = winding();
  EXPECT_THROW(least_order_parity_relation(sys, {"nope"}, {}), std::invalid_argument);
  EXPECT_THROW(least_order_parity_relation(sys, {"f_T1"}, {"f_T1"}), std::invalid_argument);
  const StateSpace cont = Model::load(test::kDesigns + "/wheel_drive/model.toml").evaluate();
  EXPECT_THROW(least_order_parity_relation(cont, {}, {}), std::invalid_argument);
  // Decoupling every sensor fault but one leaves too little redundancy at order 0.
  ParityRelationOptions o;
  o.max_order = 0;
  const ParityRelation none = least_order_parity_relation(sys, {"f_u1"}, {"f_T1", "f_Omega2", "f_T3"}, o);
  EXPECT_EQ(none.status, Status::no_solution);
  EXPECT_NE(none.message.find("order <= 0"), std::string::npos) << none.message;
}

}  // namespace
}  // namespace fdi::arr

// The structure of linear state-space models, checked against the numbers.
//   - Structure of a model file: the vehicle's pattern (a parameter expression that cancels
//     exactly, bT/rw - bT/rw, is structurally zero).
//   - Design per MSO on seeded random sparse systems with random values: every MSO set's
//     sub-model (equation_submodel) has exactly one residual numerically, and the residual's
//     numerical fault signature (generic rank of the transfer matrices) is the structural one;
//     the achievable signatures are the same both ways. This is the certificate that the
//     structure of A, B, C, D with derivative constraints is the generic structure.
//   - Lin's structural observability against the PBH rank test of the random numerical
//     system; the DM (mixed causality) observability is implied by it, and the documented
//     counterexample y = x1 + x2 is where it is weaker.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <set>

#include "fdi/structure/diagnosability.h"
#include "fdi/structure/mso.h"
#include "fdi/structure/mso_submodel.h"
#include "fdi/structure/observability.h"
#include "fdi/structure/structural_signatures.h"
#include "fdi/structure/structure_file.h"

namespace fdi {
namespace {

// A random sparse system: n states, p outputs, m controls, q faults (half of them sensor
// faults, the others random sparse columns), each entry nonzero with probability `density`
// and then uniform in +-[0.5, 2].
StateSpace random_sparse(std::mt19937_64& g, Index n, Index p, Index m, Index q, double density) {
  std::uniform_real_distribution<double> mag(0.5, 2.0), coin(0.0, 1.0);
  auto entry = [&](double d) { return coin(g) < d ? (coin(g) < 0.5 ? -1.0 : 1.0) * mag(g) : 0.0; };
  Matrix A(n, n), B(n, m + q), C(p, n), D = Matrix::Zero(p, m + q);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) A(i, j) = entry(density);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m + q; ++j) B(i, j) = entry(density);
  for (Index i = 0; i < p; ++i)
    for (Index j = 0; j < n; ++j) C(i, j) = entry(density);
  for (Index k = 0; k < q / 2; ++k) {  // sensor faults
    B.col(m + k).setZero();
    D(static_cast<Index>(g() % static_cast<std::uint64_t>(p)), m + k) = 1.0;
  }
  StateSpace s(A, B, C, D);
  Signals in = numbered_signals("u", m, "u");
  for (const auto& f : numbered_signals("f", q, "f")) in.push_back(f);
  s.set_inputs(in);
  s.set_states(numbered_signals("x", n, "x"));
  s.set_outputs(numbered_signals("y", p, "y"));
  return s;
}

TEST(LinearStructure, VehiclePattern) {
  const Model model = Model::load(FDI_SOURCE_DIR "/designs/vehicle/model.toml");
  const ModelStructure ms = model_structure(model);
  const StructuralModel& m = ms.model;
  // f_DB: its Bf entry "-Mz_w + Mz_w" is zero for every parameter value, so it is only in the
  // axbar output equation and needs no split.
  const auto fdb = *m.find_variable("f_DB");
  EXPECT_EQ(m.fault_equations()[static_cast<std::size_t>(m.rank(fdb))],
            std::vector<Index>{*m.find_equation("out(axbar_m)")});
  // Actuator faults enter several equations: split.
  EXPECT_TRUE(m.find_equation("fault(f_deltaF)").has_value());
  EXPECT_EQ(ms.fault_signal.size(), 9u);
  EXPECT_GE(ms.fault_signal[0], 0);
  EXPECT_EQ(ms.fault_signal[4], -1);
  // 2 dyn + 4 out + 2 der + 4 fault equations.
  EXPECT_EQ(m.num_equations(), 12);
  // The whole equation set gives back the plant (faults stay faults).
  std::vector<Index> all;
  for (Index e = 0; e < m.num_equations(); ++e) all.push_back(e);
  const StateSpace sys = model.evaluate();
  const StateSpace sub = equation_submodel(sys, ms, all);
  EXPECT_EQ(sub.order(), 2);
  EXPECT_EQ(sub.num_outputs(), 4);
  EXPECT_EQ(sub.input_indices("f").size(), 9u);
  EXPECT_EQ(sub.input_indices("d").size(), 0u);
  EXPECT_TRUE((sub.A() - sys.A()).norm() == 0);
  // A dyn(.) without its der(.) is not a sub-model.
  EXPECT_THROW(equation_submodel(sys, ms, std::vector<Index>{*m.find_equation("dyn(beta)")}), std::invalid_argument);
}

TEST(LinearStructure, DesignPerMsoIsGenericOnRandomSystems) {
  std::mt19937_64 g(2718);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::uniform_int_distribution<int> n(1, 4), p(2, 4), q(2, 5);
    const StateSpace sys = random_sparse(g, n(g), p(g), 1, q(g), 0.45);
    const ModelStructure ms = model_structure(sys);
    const StructuralModel& m = ms.model;
    const MsoResult mso = find_mso(m);
    ASSERT_EQ(mso.status, Status::solved);
    const auto fsm = fault_signature_matrix(m, mso.sets);
    for (std::size_t t = 0; t < mso.sets.size(); ++t) {
      const StateSpace sub = equation_submodel(sys, ms, mso.sets[t]);
      const GenericSignature gs = generic_signature(sub);
      ASSERT_EQ(gs.status, Status::solved);
      EXPECT_EQ(gs.redundancy, 1) << "trial " << trial << " MSO " << t;
      std::set<std::string> structural, numerical;
      for (std::size_t k = 0; k < m.faults().size(); ++k)
        if (fsm[t][k]) structural.insert(m.variable_name(m.faults()[k]));
      const auto fi = sub.input_indices("f");
      for (std::size_t k = 0; k < fi.size(); ++k)
        if (gs.detectable[k]) numerical.insert(sub.inputs()[static_cast<std::size_t>(fi[k])].name);
      EXPECT_EQ(numerical, structural) << "trial " << trial << " MSO " << t;
      ++checked;
    }
    // All achievable signatures, both ways.
    const auto s = structural_signatures(m, mso.sets);
    const auto num = generic_signatures(sys);
    EXPECT_EQ(s, num) << "trial " << trial;
  }
  EXPECT_GT(checked, 100);
}

// PBH: (A, C) observable iff rank [lambda I - A; C] = n at every eigenvalue of A.
bool pbh_observable(const Matrix& A, const Matrix& C) {
  const Index n = A.rows();
  if (n == 0) return true;
  const Eigen::EigenSolver<Matrix> es(A);
  for (Index k = 0; k < n; ++k) {
    CMatrix M(n + C.rows(), n);
    M.topRows(n) = es.eigenvalues()(k) * CMatrix::Identity(n, n) - A.cast<Complex>();
    M.bottomRows(C.rows()) = C.cast<Complex>();
    const Eigen::JacobiSVD<CMatrix> svd(M);
    const auto& sv = svd.singularValues();
    if (sv(n - 1) <= 1e-8 * std::max(1.0, sv(0))) return false;
  }
  return true;
}

TEST(LinearStructure, ObservabilityAgainstPbh) {
  std::mt19937_64 g(161);
  int observable = 0, not_observable = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::uniform_int_distribution<int> n(1, 6), p(1, 2);
    std::uniform_real_distribution<double> dens(0.15, 0.5);
    const StateSpace sys = random_sparse(g, n(g), p(g), 1, 0, dens(g));
    const LinObservability lin = lin_observability(sys);
    EXPECT_EQ(lin.observable, pbh_observable(sys.A(), sys.C())) << "trial " << trial;
    (lin.observable ? observable : not_observable)++;
    // Lin-observable implies observable by DM (mixed causality).
    const StructuralObservability dm = structural_observability(model_structure(sys).model);
    if (lin.observable) {
      EXPECT_TRUE(dm.observable) << "trial " << trial;
    }
  }
  EXPECT_GT(observable, 50);
  EXPECT_GT(not_observable, 50);
}

TEST(LinearStructure, ObservabilityCounterexampleOfTheDmView) {
  // y = x1 + x2, x1' = u, x2' = u: over-determined as a whole (y' = 2u), so the DM view calls
  // it observable; Lin's test (A = 0: a dilation) and the numbers say it is not.
  Matrix A = Matrix::Zero(2, 2), B(2, 1), C(1, 2), D = Matrix::Zero(1, 1);
  B << 1, 1;
  C << 1, 1;
  StateSpace sys(A, B, C, D);
  sys.set_input_group("u");
  EXPECT_FALSE(lin_observability(sys).observable);
  EXPECT_EQ(lin_observability(sys).term_rank, 1);
  EXPECT_TRUE(structural_observability(model_structure(sys).model).observable);
  // Without any output the DM view sees the integration: x1' = u and x2' = u are determined,
  // x1 and x2 only up to their initial values.
  StateSpace none(A, B, Matrix::Zero(0, 2), Matrix::Zero(0, 1));
  const StructuralObservability o = structural_observability(model_structure(none).model);
  EXPECT_FALSE(o.observable);
  const auto& mn = model_structure(none).model;
  ASSERT_EQ(o.integration.size(), 2u);
  EXPECT_EQ(mn.variable_name(o.integration[0]), "x1");
  EXPECT_EQ(mn.variable_name(o.integration[1]), "x2");
}

}  // namespace
}  // namespace fdi

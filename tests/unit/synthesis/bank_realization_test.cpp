// The global minimal realization of a bank (fdi/synthesis/bank_realization.h), certified by its
// defining properties: each generator's transfer matrix is its rows of the minimal system at
// points off the axis (independently of the certificate's own points), the order is the one the
// structure forces (banks built with known shared modes), and the result passes the rank tests.
// The literature case: Yuan et al. (Int. J. Control, 1997), 18 weak specifications with every
// pole at -5; Varga's FaultDetectionTools.jl (test/test_efdisyn.jl) publishes generator orders
// summing to 32 and a global minimal order of 6 (tests/cli/data/yuan/reference.json).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "../../support/matrix_compare.h"
#include "fdi/analysis/frequency_response.h"
#include "fdi/model/model_file.h"
#include "fdi/synthesis/achievable_signatures.h"
#include "fdi/synthesis/bank_realization.h"
#include "fdi/synthesis/isolation_bank.h"

namespace fdi {
namespace {

// Every generator's response equals its rows of the minimal system at points the certificate
// does not use.
void expect_rows_match(const std::vector<StateSpace>& gens, const BankRealization& b) {
  const FrequencyResponse R(b.system);
  for (const Complex l : {Complex(0.3, 1.7), Complex(1.0, -0.4), Complex(2.5, 6.0)}) {
    const CMatrix H = R.at(l);
    for (std::size_t i = 0; i < gens.size(); ++i) {
      CMatrix G = CMatrix::Zero(gens[i].num_outputs(), b.system.num_inputs());
      const CMatrix Gi = frequency_response(gens[i], l);
      for (Index j = 0; j < gens[i].num_inputs(); ++j)
        G.col(b.system.input_index(gens[i].inputs()[static_cast<std::size_t>(j)].name)) = Gi.col(j);
      EXPECT_TRUE(test::near(H.middleRows(b.row_first[i], b.row_count[i]), G, 1e-10)) << "generator " << i;
    }
  }
}

StateSpace named(StateSpace s, const std::vector<std::string>& inputs, const std::string& out) {
  Signals in;
  for (const auto& n : inputs) in.push_back({n, n[0] == 'u' ? "u" : "y", ""});
  s.set_inputs(in);
  s.set_outputs({{out, "r", ""}});
  return s;
}

TEST(BankRealization, YuanEighteenGeneratorsHaveGlobalOrderSix) {
  const FaultPlant fp = fault_plant(
      Model::load(FDI_SYNTHESIS_TEST_DATA "/../../../cli/data/yuan/model.toml").evaluate());
  SignatureOptions so;
  const AchievableSignatures sig = achievable_signatures(fp, so);
  ASSERT_EQ(sig.signatures.size(), 18u);  // FaultDetectionTools.jl: nb = 18
  DetectionOptions o;
  o.strong = false;
  o.poles.sdeg = -5;
  const IsolationBank bank = isolation_bank(fp, sig.signatures, o);
  std::vector<StateSpace> gens;
  std::vector<Index> orders;
  for (const auto& g : bank.generators) {
    ASSERT_TRUE(usable(g.status)) << g.message;
    gens.push_back(g.generator.Q);
    orders.push_back(g.generator.order());
  }
  // The published orders as a multiset (their rows come in fdigenspec's order, not printed).
  std::vector<Index> published = {2, 2, 1, 2, 2, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2};
  std::sort(published.begin(), published.end());
  std::sort(orders.begin(), orders.end());
  EXPECT_EQ(orders, published);

  const BankRealization b = bank_realization(gens);
  ASSERT_EQ(b.status, Status::solved) << b.message;
  EXPECT_EQ(b.stacked_order, 32);
  EXPECT_EQ(b.order(), 6);
  EXPECT_EQ(b.controllable_order, 6);
  EXPECT_EQ(b.observable_order, 6);
  EXPECT_LE(b.mismatch, 1e-10);
  EXPECT_EQ(b.system.num_outputs(), 18);
  expect_rows_match(gens, b);
}

// N generators C_i (sI - A)^-1 B + D_i on one controllable A of order 3 (stacked C observable):
// global order 3 out of 3 N; with distinct poles per generator nothing is shared.
TEST(BankRealization, KnownSharedModes) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Matrix A(3, 3);
  A << -1, 1, 0, 0, -2, 1, 0, 0, -3;
  Matrix B(3, 2);
  B << 0, 1, 0, 0, 1, 0.5;
  std::vector<StateSpace> shared, distinct;
  for (int i = 0; i < 4; ++i) {
    Matrix C(1, 3), D(1, 2);
    for (Index j = 0; j < 3; ++j) C(0, j) = g(rng);
    for (Index j = 0; j < 2; ++j) D(0, j) = g(rng);
    shared.push_back(named(StateSpace(A, B, C, D), {"y1", "u1"}, "r" + std::to_string(i)));
    const Matrix Ai = A - (i + 1.0) * Matrix::Identity(3, 3);  // poles -2-i .. -4-i: all distinct
    distinct.push_back(named(StateSpace(Ai + Matrix::Identity(3, 3) * (0.37 * i), B, C, D), {"y1", "u1"},
                             "r" + std::to_string(i)));
  }
  const BankRealization s = bank_realization(shared);
  ASSERT_EQ(s.status, Status::solved) << s.message;
  EXPECT_EQ(s.stacked_order, 12);
  EXPECT_EQ(s.order(), 3);
  expect_rows_match(shared, s);
  const BankRealization d = bank_realization(distinct);
  ASSERT_EQ(d.status, Status::solved) << d.message;
  EXPECT_EQ(d.order(), 12);
  expect_rows_match(distinct, d);
}

// Inputs are matched by name: a generator reading only some signals gets zero columns for the
// others, and the order of first appearance is kept.
TEST(BankRealization, InputsByName) {
  Matrix A(1, 1), B(1, 1), C(1, 1), D(1, 1);
  A << -5;
  B << 1;
  C << 2;
  D << 0.5;
  const StateSpace q1 = named(StateSpace(A, B, C, D), {"y2"}, "r1");
  Matrix B2(1, 2), D2(1, 2);
  B2 << 0, 1;  // the pole seen through y2 alone, as in q1; y1 only through D
  D2 << 1, 0;
  const StateSpace q2 = named(StateSpace(A, B2, C, D2), {"y1", "y2"}, "r2");
  const StateSpace st = stack_generators({q1, q2});
  ASSERT_EQ(st.input_names(), (std::vector<std::string>{"y2", "y1"}));
  EXPECT_EQ(st.B()(0, 1), 0.0);  // q1 does not read y1
  EXPECT_EQ(st.D()(0, 1), 0.0);
  EXPECT_EQ(st.D()(1, 1), 1.0);
  const BankRealization b = bank_realization({q1, q2});
  ASSERT_EQ(b.status, Status::solved) << b.message;
  EXPECT_EQ(b.order(), 1);  // residue [2; 2] x [1 0] of the pole -5: rank 1
  expect_rows_match({q1, q2}, b);
}

TEST(BankRealization, Misuse) {
  EXPECT_THROW(stack_generators({}), std::invalid_argument);
  Matrix A(1, 1), B(1, 1), C(1, 1), D(1, 1);
  A << 0.5;
  B << 1;
  C << 1;
  D << 0;
  const StateSpace c = named(StateSpace(-A, B, C, D), {"y1"}, "r1");
  const StateSpace d = named(StateSpace(A, B, C, D, 0.1), {"y1"}, "r2");
  EXPECT_THROW(bank_realization({c, d}), std::invalid_argument);
  StateSpace other = c;
  other.set_inputs({{"y1", "u", ""}});
  EXPECT_THROW(stack_generators({c, other}), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

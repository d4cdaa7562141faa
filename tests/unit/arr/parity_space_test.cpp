#include "fdi/arr/parity_space.h"
#include "fdi/arr/signature_matrix.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "arr_sets.h"
#include "fdi/analysis/simulate.h"
#include "fdi/synthesis/achievable_signatures.h"

namespace fdi::arr {
namespace {

StateSpace winding_plant() { return Model::load(test::kDesigns + "/winding/model.toml").evaluate(); }

// Certificate: W O_s = 0, W orthonormal, and the residual W (Y_s - T_u U_s) of a simulated
// fault-free run is zero while a fault in the generic signature makes it nonzero.
TEST(ParitySpace, RelationsAnnihilateTheStateAndRespondToFaults) {
  const StateSpace sys = winding_plant();
  const Index n = sys.order(), s = n;
  const ParitySpace ps = parity_space(sys, s);
  ASSERT_GT(ps.W.rows(), 0);
  EXPECT_LT((ps.W * ps.O).norm(), 1e-12 * ps.O.norm());
  EXPECT_LT((ps.W * ps.W.transpose() - Matrix::Identity(ps.W.rows(), ps.W.rows())).norm(), 1e-12);
  EXPECT_EQ(ps.signature, std::vector<int>(ps.faults.size(), 1));
  // Simulate: random inputs, a sensor fault on T1_m from sample 40.
  const Index N = 80, p = sys.num_outputs();
  const auto iu = sys.input_indices("u");
  Matrix u = Matrix::Zero(N, sys.num_inputs());
  for (Index k = 0; k < N; ++k)
    for (Index c : iu) u(k, c) = std::sin(0.1 * static_cast<double>(k * (c + 1))) + 0.3 * std::cos(0.37 * static_cast<double>(k));
  auto residual = [&](const ParitySpace& space, const Matrix& uu, Index k) {
    const SimulationResult r = simulate(sys, uu);
    Vector Y((s + 1) * p), U((s + 1) * static_cast<Index>(iu.size()));
    for (Index t = 0; t <= s; ++t) {
      Y.segment(t * p, p) = r.y.row(k + t).transpose();
      for (std::size_t c = 0; c < iu.size(); ++c) U(t * static_cast<Index>(iu.size()) + static_cast<Index>(c)) = uu(k + t, iu[c]);
    }
    return Vector(space.W * (Y - space.Tu * U));
  };
  EXPECT_LT(residual(ps, u, 50).norm(), 1e-10 * (1 + u.norm()));
  Matrix uf = u;
  const Index jT1 = sys.input_index("f_T1");
  for (Index k = 40; k < N; ++k) uf(k, jT1) = 0.5;
  EXPECT_GT(residual(ps, uf, 38).norm(), 1e-3);
  // Decoupling f_T1 removes it from the signature.
  const ParitySpace d = parity_space(sys, s, {"f_T1"});
  EXPECT_EQ(d.signature[static_cast<std::size_t>(std::find(d.faults.begin(), d.faults.end(), "f_T1") - d.faults.begin())], 0);
  EXPECT_LT(residual(d, uf, 38).norm(), 1e-10 * (1 + uf.norm()));
}

// The parity signatures of the winding process (order up to n) are the achievable signatures of
// the nullspace method on the same model.
TEST(ParitySpace, WindingSignaturesEqualTheNullspaceMethod) {
  const StateSpace sys = winding_plant();
  const ParitySignatures par = parity_signatures(sys, sys.order());
  const AchievableSignatures ach = achievable_signatures(fault_plant(sys));
  ASSERT_EQ(par.faults, ach.faults);
  const std::set<std::vector<int>> a(ach.signatures.begin(), ach.signatures.end());
  const std::set<std::vector<int>> b(par.signatures.begin(), par.signatures.end());
  EXPECT_EQ(a, b);
  EXPECT_GT(a.size(), 3u);
  // Least orders: every order is <= n, and the all-fault signature needs the least order of all.
  for (Index o : par.least_order) EXPECT_LE(o, sys.order());
  // Too short a window misses signatures (the test can tell the orders apart).
  EXPECT_LT(parity_signatures(sys, 0).signatures.size(), a.size());
  for (std::size_t k = 0; k < par.signatures.size(); ++k) {
    std::string sig;
    for (int v : par.signatures[k]) sig += v ? '1' : '0';
    std::printf("  parity signature %s least order %ld\n", sig.c_str(), static_cast<long>(par.least_order[k]));
  }
}

}  // namespace
}  // namespace fdi::arr

namespace fdi::arr {
namespace {

// The ARRs of the discrete winding model (shifts instead of derivatives): every relation
// signature is an achievable one, and a fault-free run anywhere in the box gives no alarm.
TEST(ParitySpace, WindingArrsAreSoundParityRelations) {
  const Model model = Model::load(test::kDesigns + "/winding/model.toml");
  RelationOptions o;
  o.max_order = 2;
  const RelationSet set(model, o);
  ASSERT_FALSE(set.relations().empty());
  for (const auto& r : set.relations()) EXPECT_TRUE(r.certified) << r.name << ": " << r.text;
  const AchievableSignatures ach = achievable_signatures(fault_plant(model.evaluate()));
  const std::set<std::vector<int>> achievable(ach.signatures.begin(), ach.signatures.end());
  const SignatureMatrix m = robust_fault_signature_matrix(set);
  for (std::size_t j = 0; j < set.relations().size(); ++j) {
    std::vector<int> sig;
    for (std::size_t f = 0; f < set.faults().size(); ++f) sig.push_back(m.rows[f].signature[j] ? 1 : 0);
    EXPECT_TRUE(achievable.count(sig)) << set.relations()[j].name;
  }
  // Fault-free runs at box vertices: no alarm (exact outputs, no measurement bounds).
  const auto& ps = model.parameters();
  for (int v = 0; v < 8; ++v) {
    Vector p(ps.num_uncertain());
    for (Index k = 0; k < p.size(); ++k) p(k) = (v >> k) & 1 ? ps.upper()(k) : ps.lower()(k);
    const StateSpace sys = model.evaluate(p);
    const Index N = 300;
    Matrix u = Matrix::Zero(N, sys.num_inputs());
    for (Index k = 0; k < N; ++k)
      for (Index c : sys.input_indices("u")) u(k, c) = std::sin(0.05 * static_cast<double>((c + 1) * k)) + 1.0;
    const SimulationResult res = simulate(sys, u);
    Matrix z(N, static_cast<Index>(set.known().size()));
    for (std::size_t s = 0; s < set.known().size(); ++s) {
      const Index yo = sys.output_index(set.known()[s]);
      z.col(static_cast<Index>(s)) = yo >= 0 ? Vector(res.y.col(yo)) : Vector(u.col(sys.input_index(set.known()[s])));
    }
    ArrEvaluator ev(set, model.ts());
    const ArrTrace tr = ev.evaluate(z);
    EXPECT_EQ(tr.alarm.count(), 0) << "vertex " << v;
    // every fault of 3x its minimum detectable size (this log) is seen at every sample once the
    // window holds only faulty samples
    if (v == 0) {
      const Vector mdf = tr.max_min_detectable();
      for (std::size_t f = 0; f < set.faults().size(); ++f) {
        ASSERT_TRUE(std::isfinite(mdf(static_cast<Index>(f)))) << set.faults()[f];
        Matrix uf = u;
        uf.col(sys.input_index(set.faults()[f])).tail(100).setConstant(3 * mdf(static_cast<Index>(f)));
        const SimulationResult rf = simulate(sys, uf);
        Matrix zf = z;
        for (std::size_t s = 0; s < set.known().size(); ++s) {
          const Index yo = sys.output_index(set.known()[s]);
          if (yo >= 0) zf.col(static_cast<Index>(s)) = rf.y.col(yo);
        }
        const ArrTrace tf = ev.evaluate(zf);
        Index missed = 0;
        for (Index k = N - 100 + o.max_order + 1; k < N; ++k) missed += !tf.alarm.row(k).any();
        EXPECT_EQ(missed, 0) << set.faults()[f] << " size " << 3 * mdf(static_cast<Index>(f));
      }
    }
  }
}

}  // namespace
}  // namespace fdi::arr

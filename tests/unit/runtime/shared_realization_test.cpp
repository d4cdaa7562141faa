// Shared realizations (design.h SharedRealization, the file's "shared_realizations"): generators
// that are rows of one system are evaluated by stepping that system once. The same bank with each
// generator given its own copy of the system (its rows of C and D) computes the same residuals
// bit for bit (every kernel sums a row in the same order), missing samples included; the document
// reads back as written (to_json, parse_design, the C description); the format's checks name the
// key of every inconsistency.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fdi/runtime/c_source.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/load_design.h"
#include "fdi/runtime/write_design.h"
#include "fdi_runtime.h"
#include "runtime_test_util.h"

namespace fdi::runtime {
namespace {

using test::mat;

constexpr double kBankTs = 0.05;

// A discrete system of order 3 reading y1, y2, u with 4 outputs, its generators r1 (row 0),
// r2 (rows 1-2, a vector residual), r3 (row 3), after an own generator r0, and an observer-free
// decision with thresholds.
SharedRealization bank_system() {
  SharedRealization s;
  s.name = "bank";
  s.order = 3;
  s.inputs = {"y1", "y2", "u"};
  s.ts = kBankTs;
  s.A = mat(3, 3, {0.5, 0.1, 0.0, -0.2, 0.6, 0.05, 0.0, 0.3, 0.7});
  s.B = mat(3, 3, {1.0, -1.0, 0.2, 0.0, 0.5, -0.5, 0.3, 0.0, 1.0});
  s.C = mat(4, 3, {1.0, 0.0, 0.5, 0.0, 1.0, -1.0, 0.2, 0.2, 0.2, -0.4, 0.0, 1.0});
  s.D = mat(4, 3, {0.1, 0.0, 0.0, 0.0, 0.2, -0.1, 0.0, 0.0, 0.3, 0.5, -0.5, 0.0});
  return s;
}

Design base() {
  Design d = test::empty_design({"y1", "y2"}, {"f1", "f2"}, kBankTs);
  d.controls.push_back({"u", ""});
  ResidualGenerator own = test::static_generator("r0", {"y1", "y2"}, {1.0, -1.0}, {1, 1}, kBankTs);
  own.threshold = 0.8;
  d.generators.push_back(own);
  return d;
}

// The generators as rows of the shared system.
Design shared_design() {
  Design d = base();
  d.shared_realizations.push_back(bank_system());
  const std::vector<std::pair<std::size_t, std::size_t>> rows = {{0, 1}, {1, 2}, {3, 1}};
  const std::vector<std::vector<std::uint8_t>> sig = {{1, 0}, {0, 1}, {1, 1}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ResidualGenerator g;
    g.name = "r" + std::to_string(i + 1);
    g.signature = sig[i];
    g.realization = 0;
    g.row_first = rows[i].first;
    g.row_count = rows[i].second;
    g.ts = kBankTs;
    g.threshold = 0.3 + 0.1 * static_cast<double>(i);
    d.generators.push_back(g);
  }
  return d;
}

// The same bank, each generator with its own copy of the system (its rows of C and D).
Design expanded_design() {
  const Design s = shared_design();
  Design d = base();
  const SharedRealization& r = s.shared_realizations[0];
  for (std::size_t i = 1; i < s.generators.size(); ++i) {
    ResidualGenerator g = s.generators[i];
    g.realization.reset();
    g.order = r.order;
    g.inputs = r.inputs;
    g.A = r.A;
    g.B = r.B;
    g.C = Matrix(g.row_count, r.order);
    g.D = Matrix(g.row_count, r.inputs.size());
    for (std::size_t k = 0; k < g.row_count; ++k) {
      for (std::size_t j = 0; j < r.order; ++j) g.C(k, j) = r.C(g.row_first + k, j);
      for (std::size_t j = 0; j < r.inputs.size(); ++j) g.D(k, j) = r.D(g.row_first + k, j);
    }
    g.row_first = g.row_count = 0;
    d.generators.push_back(g);
  }
  return d;
}

std::vector<double> sample(int k) {
  const double t = kBankTs * k, u = std::sin(t);
  std::vector<double> s = {0.4 * u + (k > 200 && k < 300 ? 1.0 : 0.0), u * u, u};
  if (k % 97 == 0) s[1] = std::numeric_limits<double>::quiet_NaN();
  return s;
}

TEST(SharedRealization, StepsLikeTheExpandedBankBitForBit) {
  const CompiledDesign a(shared_design()), b(expanded_design());
  HostedEvaluator ea(a.desc()), eb(b.desc());
  int events = 0;
  for (int k = 0; k < 600; ++k) {
    const std::vector<double> s = sample(k);
    const fdi_step_output& oa = ea->step(kBankTs * k, s.data());
    const fdi_step_output& ob = eb->step(kBankTs * k, s.data());
    ASSERT_EQ(oa.n_residual_values, 5u);
    ASSERT_EQ(ob.n_residual_values, 5u);
    for (std::size_t i = 0; i < oa.n_residual_values; ++i) ASSERT_EQ(oa.residual[i], ob.residual[i]) << k << " " << i;
    for (std::size_t h = 0; h < oa.n_rows; ++h) {
      ASSERT_EQ(oa.value[h], ob.value[h]) << k;
      ASSERT_EQ(oa.valid[h], ob.valid[h]) << k;
      ASSERT_EQ(oa.bit[h], ob.bit[h]) << k;
    }
    ASSERT_EQ(oa.events, ob.events) << k;
    ASSERT_EQ(oa.flags, ob.flags) << k;
    events += oa.events != 0;
    // A generator's residual is its rows.
    ASSERT_EQ(ea->residual(2).size(), 2u);
    ASSERT_EQ(ea->residual(2)[1], oa.residual[3]);
  }
  EXPECT_GT(events, 1);
}

TEST(SharedRealization, DocumentReadsBackAsWritten) {
  const Design d = shared_design();
  const std::string text = to_json(d);
  EXPECT_NE(text.find("\"shared_realizations\""), std::string::npos);
  EXPECT_NE(text.find("\"realization\": 0"), std::string::npos);
  const Design back = parse_design(text, "shared.json");
  EXPECT_EQ(to_json(back), text);
  EXPECT_EQ(back.shared_realizations, d.shared_realizations);
  ASSERT_EQ(back.generators.size(), 4u);
  EXPECT_EQ(back.generators[2].realization, std::optional<std::size_t>(0));
  EXPECT_EQ(back.generators[2].row_first, 1u);
  EXPECT_EQ(back.generators[2].outputs(), 2u);
  // The C description (what a generated source holds) stands for the same design.
  const CompiledDesign cd(back);
  EXPECT_EQ(cd.desc().n_shared, 1u);
  EXPECT_EQ(cd.desc().generators[2].realization, 1u);
  const Design again = from_desc(cd.desc());
  EXPECT_EQ(again.shared_realizations[0].A, d.shared_realizations[0].A);
  EXPECT_EQ(again.generators[3].row_first, 3u);
  const std::string c = generate_c_source(back, "bank_design");
  EXPECT_NE(c.find("static const fdi_shared_desc bank_design_shared[]"), std::string::npos);
  EXPECT_NE(c.find("\n  1, bank_design_shared\n};"), std::string::npos);
}

TEST(SharedRealization, TheCAbiStepsTheSameResiduals) {
  const std::string text = to_json(shared_design());
  char err[256];
  fdi_design* fd = fdi_design_parse(text.data(), text.size(), err, sizeof err);
  ASSERT_NE(fd, nullptr) << err;
  const fdi_design_desc* desc = fdi_design_get_desc(fd);
  std::vector<unsigned char> mem(fdi_workspace_size(desc));
  fdi_evaluator* ev = nullptr;
  ASSERT_EQ(fdi_init(&ev, desc, mem.data(), mem.size()), FDI_OK);
  const CompiledDesign b(expanded_design());
  HostedEvaluator eb(b.desc());
  for (int k = 0; k < 300; ++k) {
    const std::vector<double> s = sample(k);
    fdi_step_output oa;
    ASSERT_EQ(fdi_step(ev, kBankTs * k, s.data(), &oa), FDI_OK);
    const fdi_step_output& ob = eb->step(kBankTs * k, s.data());
    for (std::size_t i = 0; i < 5; ++i) ASSERT_EQ(oa.residual[i], ob.residual[i]) << k;
  }
  fdi_design_free(fd);
}

void expect_rejected(const Design& d, const std::string& key, const std::string& problem) {
  try {
    validate(d, "bank.json");
    ADD_FAILURE() << "accepted; expected " << key;
  } catch (const DesignError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
  }
}

TEST(SharedRealization, InconsistenciesNameTheKey) {
  Design d = shared_design();
  d.generators[2].row_first = 2;
  expect_rejected(d, "residual_generators[2].rows", "expected 1");
  d = shared_design();
  d.generators[3].row_count = 2;
  expect_rejected(d, "residual_generators[3].rows", "beyond the 4");
  d = shared_design();
  d.generators.pop_back();
  expect_rejected(d, "shared_realizations[0]", "3 of them used");
  d = shared_design();
  std::swap(d.generators[0], d.generators[3]);  // r3 first, then r1 r2, then the own r0
  d.generators[0].row_first = 0;
  expect_rejected(d, "residual_generators[1].rows", "expected 1");
  d = shared_design();
  d.generators[1].realization = 1;
  expect_rejected(d, "residual_generators[1].realization", "no shared_realizations[1]");
  d = shared_design();
  d.generators[2].C = Matrix(2, 3);
  expect_rejected(d, "residual_generators[2].realization", "no order, inputs, A, B, C, D of its own");
  d = shared_design();
  d.shared_realizations[0].inputs[1] = "y3";
  expect_rejected(d, "shared_realizations[0].inputs[1]", "unknown signal");
  // The reader refuses own matrices on a generator of a shared realization.
  std::string text = to_json(shared_design());
  const std::string ref = "\"realization\": 0,";
  text.replace(text.find(ref), ref.size(), ref + " \"order\": 3,");
  try {
    parse_design(text, "bank.json");
    ADD_FAILURE() << "accepted an order of its own";
  } catch (const DesignError& e) {
    EXPECT_EQ(e.key(), "residual_generators[1].order") << e.what();
  }
  // The flat description's check, as a target would run it.
  const CompiledDesign cd(shared_design());
  fdi_design_desc desc = cd.desc();
  std::vector<fdi_generator_desc> gens(desc.generators, desc.generators + desc.n_generators);
  gens[3].row_first = 2;
  desc.generators = gens.data();
  char err[256];
  EXPECT_NE(fdi_desc_check(&desc, err, sizeof err), 0);
  EXPECT_NE(std::string(err).find("residual_generators[3].rows: starts at row 2, expected 3"), std::string::npos) << err;
}

}  // namespace
}  // namespace fdi::runtime

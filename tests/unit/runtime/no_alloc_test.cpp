// step() allocates nothing: the global allocation functions of this test binary count, and the
// count must stay 0 over many steps, with missing samples, events, resets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "alloc_counter.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/load_design.h"

namespace fdi::runtime {
namespace {

TEST(NoAllocation, CountersWork) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(10);
  delete v;
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 2);  // operator new and delete
#ifdef FDI_COUNTS_MALLOC
  g_allocations = 0;
  g_counting = true;
  void* volatile p = std::malloc(8);
  std::free(p);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 2);  // malloc and free
#endif
}

TEST(NoAllocation, StepAllocatesNothing) {
  CompiledDesign cd(load_design(FDI_SOURCE_DIR "/tests/unit/runtime/data/three_sensors.json"));
  std::vector<unsigned char> mem(Evaluator::workspace_size(cd.desc()));
  // create() and reset() work on the caller's memory too: counted with the steps.
  g_allocations = 0;
  g_counting = true;
  Evaluator* ev = Evaluator::create(cd.desc(), mem.data(), mem.size());
  long steps = 0, events = 0;
  for (int pass = 0; pass < 3 && ev; ++pass) {
    for (int k = 0; k < 100000; ++k) {
      const double t = 0.01 * k, u = std::sin(t);
      const double f1 = (k % 5000) > 4000 ? 0.5 : 0.0;
      double s[3] = {u + f1, 2 * u, u};
      if (k % 333 == 0) s[1] = std::numeric_limits<double>::quiet_NaN();
      if (k % 1001 == 0) s[0] = std::numeric_limits<double>::infinity();
      const auto& out = (k % 10007 == 0) ? ev->step(t, nullptr) : ev->step(t, s);
      events += out.events != 0;
      ++steps;
    }
    ev->reset();
  }
  g_counting = false;
  ASSERT_NE(ev, nullptr);
  EXPECT_EQ(g_allocations.load(), 0) << "allocations during " << steps << " steps";
  EXPECT_GT(events, 100);  // the run did detect, isolate and clear
}

// create, two passes of 50000 steps of the three-sensor signals (a fault, missing samples) and
// resets, counting allocations; the largest value and the raw bits seen.
struct CountedRun {
  bool created = false;
  long allocations = 0, raw = 0;
  double largest = 0;
};
CountedRun counted_run(const CompiledDesign& cd) {
  std::vector<unsigned char> mem(Evaluator::workspace_size(cd.desc()));
  CountedRun r;
  g_allocations = 0;
  g_counting = true;
  Evaluator* ev = Evaluator::create(cd.desc(), mem.data(), mem.size());
  for (int pass = 0; pass < 2 && ev; ++pass) {
    for (int k = 0; k < 50000; ++k) {
      const double t = 0.01 * k, u = std::sin(t);
      const double f1 = (k % 5000) > 4000 ? 0.5 : 0.0;
      double s[3] = {u + f1, 2 * u, u};
      if (k % 333 == 0) s[1] = std::numeric_limits<double>::quiet_NaN();
      const auto& out = ev->step(t, s);
      for (std::size_t h = 0; h < out.n_rows; ++h) r.largest = std::max(r.largest, out.value[h]), r.raw += out.raw_bit[h];
    }
    ev->reset();
  }
  g_counting = false;
  r.allocations = g_allocations.load();
  r.created = ev != nullptr;
  return r;
}

// Shared realizations (the file's "shared_realizations"): the generators of three_sensors.json
// stacked block-diagonally into one realization, each generator its rows; stepping it allocates
// nothing either, and it computes what the separate generators compute.
TEST(NoAllocation, SharedRealizationStepAllocatesNothing) {
  const Design sep = load_design(FDI_SOURCE_DIR "/tests/unit/runtime/data/three_sensors.json");
  Design d = sep;
  SharedRealization r;
  r.name = "stacked";
  r.inputs = d.signal_names();
  r.ts = d.sample_time;
  std::size_t n = 0, p = 0;
  for (const auto& g : d.generators) n += g.order, p += g.outputs();
  r.order = n;
  r.A = Matrix(n, n);
  r.B = Matrix(n, r.inputs.size());
  r.C = Matrix(p, n);
  r.D = Matrix(p, r.inputs.size());
  std::size_t x0 = 0, r0 = 0;
  for (auto& g : d.generators) {
    for (std::size_t i = 0; i < g.order; ++i)
      for (std::size_t j = 0; j < g.order; ++j) r.A(x0 + i, x0 + j) = g.A(i, j);
    for (std::size_t k = 0; k < g.outputs(); ++k)
      for (std::size_t j = 0; j < g.order; ++j) r.C(r0 + k, x0 + j) = g.C(k, j);
    for (std::size_t c = 0; c < g.inputs.size(); ++c) {
      const std::size_t col = static_cast<std::size_t>(
          std::find(r.inputs.begin(), r.inputs.end(), g.inputs[c]) - r.inputs.begin());
      for (std::size_t i = 0; i < g.order; ++i) r.B(x0 + i, col) = g.B(i, c);
      for (std::size_t k = 0; k < g.outputs(); ++k) r.D(r0 + k, col) = g.D(k, c);
    }
    ResidualGenerator ref;
    ref.name = g.name;
    ref.signature = g.signature;
    ref.realization = 0;
    ref.row_first = r0;
    ref.row_count = g.outputs();
    ref.ts = g.ts;
    ref.evaluation = g.evaluation;
    ref.threshold = g.threshold;
    x0 += g.order;
    r0 += g.outputs();
    g = ref;
  }
  d.shared_realizations.push_back(r);
  const CountedRun a = counted_run(CompiledDesign(d));
  ASSERT_TRUE(a.created);
  EXPECT_EQ(a.allocations, 0);
  const CountedRun b = counted_run(CompiledDesign(sep));
  EXPECT_GT(a.raw, 0);  // the fault fires
  EXPECT_EQ(a.raw, b.raw);
  EXPECT_NEAR(a.largest, b.largest, 1e-12 * b.largest);
}

// The chi-square evaluation (issue 19): its window ring lives in the workspace as the RMS one.
TEST(NoAllocation, ChiSquareStepAllocatesNothing) {
  Design d = load_design(FDI_SOURCE_DIR "/tests/unit/runtime/data/three_sensors.json");
  for (auto& g : d.generators) {
    g.evaluation.kind = EvaluationKind::chi2;
    g.evaluation.window = 25;
  }
  const CountedRun r = counted_run(CompiledDesign(d));
  ASSERT_TRUE(r.created);
  EXPECT_EQ(r.allocations, 0);
  EXPECT_GT(r.largest, 0.0);  // the window sums saw the fault
}

// CUSUM and GLR (issue 19): their sums and windows of residual vectors live in the workspace; the
// observer's rows too. Half the generators CUSUM, half GLR; alarms (CUSUM restarts) happen.
TEST(NoAllocation, CusumAndGlrStepsAllocateNothing) {
  Design d = load_design(FDI_SOURCE_DIR "/tests/unit/runtime/data/three_sensors.json");
  for (std::size_t i = 0; i < d.generators.size(); ++i) {
    Evaluation& e = d.generators[i].evaluation;
    e.kind = i % 2 ? EvaluationKind::glr : EvaluationKind::cusum;
    e.nu = 0.4;
    e.window = 30;
  }
  for (std::size_t i = 0; i < d.observers.size(); ++i) {
    d.observers[i].evaluation.kind = EvaluationKind::cusum;
    d.observers[i].evaluation.nu = 0.4;
  }
  const CountedRun r = counted_run(CompiledDesign(d));
  ASSERT_TRUE(r.created);
  EXPECT_EQ(r.allocations, 0);
  EXPECT_GT(r.raw, 10);  // the tests fired
}

// The GLR of a fault signature (issue 19): its per-onset sums, times and energies live in the
// workspace, the profile in the description; every generator's row, alarms (size latched) happen.
TEST(NoAllocation, GlrProfileStepAllocatesNothing) {
  Design d = load_design(FDI_SOURCE_DIR "/tests/unit/runtime/data/three_sensors.json");
  for (auto& g : d.generators) {
    Evaluation& e = g.evaluation;
    const std::size_t p = g.realization ? g.row_count : g.C.rows;
    e.kind = EvaluationKind::glr;
    e.window = 40;
    e.fault = d.faults.front();
    e.shape = "step";
    e.profile = Matrix(e.window, p);
    for (std::size_t k = 0; k < e.window; ++k)
      for (std::size_t i = 0; i < p; ++i) e.profile(k, i) = 1.0 / static_cast<double>(1 + i + k % 3);
  }
  const CountedRun r = counted_run(CompiledDesign(d));
  ASSERT_TRUE(r.created);
  EXPECT_EQ(r.allocations, 0);
  EXPECT_GT(r.raw, 10);
}

}  // namespace
}  // namespace fdi::runtime

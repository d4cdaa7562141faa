// HostedRunner::step/reset (runner.h) allocate nothing, for the document's layout and for a
// gathered one; nor does an ARR unit built from a flat description (fdi_arr_from_desc, the path of
// a generated C source), in fdi_arr_workspace_size, fdi_arr_init and the steps. The global
// allocation functions of this test binary count (alloc_counter.h).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/load_design.h"
#include "fdi/runtime/runner.h"
#include "fdi_runtime.h"
#include "runner_test_designs.h"

#include "alloc_counter.h"

namespace fdi::runtime {
namespace {

using test::fill;

TEST(RunnerNoAllocation, StepAndResetAllocateNothing) {
  DocumentParts gathered;
  gathered.units = std::make_shared<const CompiledDesign>(load_design(test::kDesign));
  gathered.arr = std::make_shared<const ArrDesign>(test::three_sensor_relations({"u", "y2", "y1"}));
  for (DocumentParts parts : {parse_document(test::combined_document()), gathered}) {
    HostedRunner run(parts);
    std::vector<double> s(run.layout().size());
    long events = 0;
    g_allocations = 0;
    g_counting = true;
    for (int pass = 0; pass < 2; ++pass) {
      for (int k = 0; k < 1200; ++k) {
        double v[3];
        fill(v, k);
        for (std::size_t i = 0; i < s.size(); ++i) s[i] = v[run.layout()[i] == "y1" ? 0 : run.layout()[i] == "y2" ? 1 : 2];
        const RunnerOutput o = run.step(0.01 * k, k == 600 ? nullptr : s.data());
        events += (o.units->events != 0) + (o.arr->events != 0);
      }
      run.reset();
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0);
    EXPECT_GE(events, 8);
  }
}

TEST(RunnerNoAllocation, ArrUnitFromADescriptionStepsWithoutAllocation) {
  const CompiledArr compiled(load_arr(FDI_SOURCE_DIR "/tests/unit/runtime/data/wheel_drive_arr.json"));
  char err[256];
  fdi_arr_design* d = fdi_arr_from_desc(&compiled.desc(), err, sizeof err);  // allocates: start-up
  ASSERT_NE(d, nullptr) << err;
  std::vector<double> s(fdi_arr_signal_count(d));
  std::vector<unsigned char> mem;
  mem.reserve(1 << 20);
  fdi_arr_output o{};
  long alarms = 0;
  g_allocations = 0;
  g_counting = true;
  const std::size_t size = fdi_arr_workspace_size(d);
  ASSERT_LE(size, mem.capacity());
  mem.resize(size);  // within the capacity reserved: no allocation
  fdi_arr_unit* u = nullptr;
  ASSERT_EQ(fdi_arr_init(&u, d, mem.data(), mem.size()), FDI_OK);
  for (int k = 0; k < 10000; ++k) {
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::sin(0.003 * k * (1.0 + static_cast<double>(i))) + (k > 6000 ? 5.0 : 0.0);
    fdi_arr_step(u, 1e-3 * k, s.data(), &o);
    for (std::size_t j = 0; j < o.n_relations; ++j) alarms += o.alarm[j];
  }
  fdi_arr_reset(u);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(alarms, 0);
  fdi_arr_free(d);
}

}  // namespace
}  // namespace fdi::runtime

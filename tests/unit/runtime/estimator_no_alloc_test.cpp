// The runtime estimator's step() and reset() allocate nothing: the global allocation functions of
// this test binary count, and the count must stay 0 over many steps with missing samples, events and
// resets. (create() validates the design with std::string/std::vector work and may allocate; it
// runs before counting starts.)
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <vector>

#include "fdi/runtime/estimator.h"

#include "alloc_counter.h"

namespace fdi::runtime {
namespace {

void run_without_allocation(const char* file) {
  const EstimationDesign d = load_estimation(file);
  std::vector<unsigned char> mem(Estimator::workspace_size(d));
  ASSERT_GT(mem.size(), 0u);
  Estimator* ev = Estimator::create(d, mem.data(), mem.size());
  ASSERT_NE(ev, nullptr);
  std::mt19937 g(1);
  std::normal_distribution<double> n01;
  std::vector<double> s(d.signals.size());
  long events = 0;
  g_allocations = 0;
  g_counting = true;
  for (int pass = 0; pass < 3; ++pass) {
    for (int k = 0; k < 20000; ++k) {
      for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::sin(0.01 * k * (1.0 + static_cast<double>(i))) + 0.01 * n01(g);
      if (k > 10000) s[0] += 0.5;  // a change: symptoms and events
      if (k % 333 == 0) s[1] = std::numeric_limits<double>::quiet_NaN();
      const auto& out = (k % 5003 == 0) ? ev->step(0.01 * k, nullptr) : ev->step(0.01 * k, s.data());
      events += out.events != 0;
    }
    ev->reset();
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << file;
  EXPECT_GT(events, 0) << file;
}

// estimation_small.json is hand-written (floor anti-windup, an ARX and a filtered regression set);
// winding_estimation.json (five ARMAX sets, ELS, directional forgetting) and dc_motor_estimation.json
// (regression sets with a third-order filter, frozen long horizon) were exported by
//     fdi estimate designs/winding/estimation.toml --export tests/unit/runtime/data/winding_estimation.json
//     fdi estimate designs/dc_motor/estimation.toml --export tests/unit/runtime/data/dc_motor_estimation.json
TEST(EstimatorNoAllocation, StepAndResetAllocateNothing) {
  run_without_allocation(FDI_SOURCE_DIR "/tests/unit/runtime/data/estimation_small.json");
  run_without_allocation(FDI_SOURCE_DIR "/tests/unit/runtime/data/winding_estimation.json");
  run_without_allocation(FDI_SOURCE_DIR "/tests/unit/runtime/data/dc_motor_estimation.json");
}

}  // namespace
}  // namespace fdi::runtime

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

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

void* operator new(std::size_t n) {
  count();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  count();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return operator new(n, std::nothrow); }
void* operator new(std::size_t n, std::align_val_t a) {
  count();
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { count(); std::free(p); }
void operator delete[](void* p) noexcept { count(); std::free(p); }
void operator delete(void* p, std::size_t) noexcept { count(); std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { count(); std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { count(); std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { count(); std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { count(); std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { count(); std::free(p); }

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__has_feature)
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);
extern "C" void* malloc(std::size_t n) { count(); return __libc_malloc(n); }
extern "C" void* calloc(std::size_t n, std::size_t m) { count(); return __libc_calloc(n, m); }
extern "C" void* realloc(void* p, std::size_t n) { count(); return __libc_realloc(p, n); }
extern "C" void free(void* p) { if (p) count(); __libc_free(p); }
#endif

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

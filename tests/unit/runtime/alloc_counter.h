// Counting replacements of the global allocation functions (and, with glibc, malloc and friends)
// for the runtime's no-allocation tests: include in exactly one source file of a test executable;
// allocations are counted in g_allocations while g_counting is true. FDI_COUNTS_MALLOC is defined
// when malloc and friends are counted too (glibc, no sanitizer).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// GCC 12 with the sanitizer flags inlines these into the test bodies and then sees a pointer from
// operator new released by std::free (-Wmismatched-new-delete); the pairing is right here, since
// every operator new above is std::malloc or std::aligned_alloc.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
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
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__has_feature)
// C allocations too (glibc lets a program interpose malloc and friends).
#define FDI_COUNTS_MALLOC 1
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);
extern "C" void* malloc(std::size_t n) { count(); return __libc_malloc(n); }
extern "C" void* calloc(std::size_t n, std::size_t m) { count(); return __libc_calloc(n, m); }
extern "C" void* realloc(void* p, std::size_t n) { count(); return __libc_realloc(p, n); }
extern "C" void free(void* p) { if (p) count(); __libc_free(p); }
#endif

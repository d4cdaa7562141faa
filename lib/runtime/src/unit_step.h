// The product of one residual generator / observer per sample, [x_next; r] = [A B; C D] [x; v],
// then x <- x_next, as kernels on caller memory (internal to evaluator.cpp).
//
// The common small sizes (n < 5, m <= 12, p <= 2) are template parameters, so the compiler
// unrolls everything; other sizes take the generic kernel. Two units of the same shape that read
// the same signals run as a pair: two lanes of one 16-byte vector, their matrices interleaved
// entry by entry, so each multiply-add and each broadcast input serves both. Every kernel sums
// row i in the order x_0..x_{n-1}, v_0..v_{m-1} (the stacked matrix is column-major), so single,
// paired and generic kernels give bit for bit the same result. A kernel returns whether its
// product is finite (the sum of its n + p results: not finite iff one of them is not, or the sum
// overflows), which lets the evaluator skip its validity pass on the usual sample.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

namespace fdi::runtime::detail {

// What a kernel reads and writes of one unit.
struct UnitCore {
  const double* M = nullptr;  // (n+p) x (n+m), column-major: [A B; C D]
  double* z = nullptr;        // [x; v]: the state, then the gathered inputs (generic kernel)
  double* r = nullptr;        // p outputs (in residual_ or fhat_)
  double check = 0;           // sum of the last product: not finite when the unit diverged
  std::size_t n = 0, m = 0, p = 0;
};

// Two doubles at any 8-aligned address; a comparison of two gives a Mask2 (lanes 0 or -1).
// Double arrays are read and written through Lane2* (here and in evaluator.cpp). That relies on
// the GNU vector extension's aliasing rule, which ISO C++ does not give: GCC puts a vector type in
// the alias set of its element type (a Lane2 access may alias a double), and Clang's TBAA gives
// vector types the char type info (they may alias anything). Hence the runtime's C++ part needs
// GCC or Clang (lib/runtime/README.md). No may_alias attribute: it is implied by both rules, and
// the step's code is sensitive to its generated form (bench/runtime, ratio_to_floor).
typedef double Lane2 __attribute__((vector_size(16), aligned(8)));
using Mask2 = decltype(Lane2{} < Lane2{});

// |x| of both lanes: the sign bits cleared (as std::fabs, also for -0 and NaN).
inline Lane2 abs2(Lane2 x) noexcept {
  constexpr Mask2 magnitude = {std::numeric_limits<long long>::max(), std::numeric_limits<long long>::max()};
  return std::bit_cast<Lane2>(std::bit_cast<Mask2>(x) & magnitude);
}

// One unit (b == nullptr) or pair (M: the interleaved matrices) of a sample.
struct UnitTask;
using GroupFn = bool (*)(const UnitTask* t, std::size_t count, const double* src) noexcept;
struct UnitTask {
  GroupFn kernel = nullptr;  // the group kernel of its shape
  UnitCore* a = nullptr;
  UnitCore* b = nullptr;
  const double* M = nullptr;
  const std::size_t* idx = nullptr;  // the m signals read
  double* gather = nullptr;          // where they are gathered when not contiguous
  std::size_t first = 0, m = 0;
  bool contiguous = false;           // reads signals first .. first + m - 1: read in place
};

// The inputs of a task in src (the sample or the held values).
[[gnu::always_inline]] inline const double* task_inputs(const UnitTask& t, const double* src) noexcept {
  if (t.contiguous) return src + t.first;
  for (std::size_t j = 0; j < t.m; ++j) t.gather[j] = src[t.idx[j]];
  return t.gather;
}

// A group kernel runs count consecutive tasks of its shape; true when every product is finite.
// One call per group: the kernel body is inlined in the loop (and the fewer calls and distinct
// code regions per sample, the less the speed depends on where the linker put each kernel).
struct UnitGroup {
  GroupFn fn = nullptr;
  const UnitTask* tasks = nullptr;
  std::size_t count = 0;
};

template <std::size_t N, std::size_t M, std::size_t P>
[[gnu::always_inline]] inline bool unit_fixed(UnitCore& u, const double* v) noexcept {
  constexpr std::size_t R = N + P;
  const double* const Mt = u.M;
  double* const z = u.z;
  double y[R] = {};
  // Column by column (Mt is column-major): the R rows accumulate side by side.
#pragma GCC unroll 8
  for (std::size_t j = 0; j < N; ++j) {
    const double zj = z[j];
#pragma GCC unroll 8
    for (std::size_t i = 0; i < R; ++i) y[i] += Mt[j * R + i] * zj;
  }
#pragma GCC unroll 16
  for (std::size_t j = 0; j < M; ++j) {
    const double vj = v[j];
#pragma GCC unroll 8
    for (std::size_t i = 0; i < R; ++i) y[i] += Mt[(N + j) * R + i] * vj;
  }
  double sum = 0;
#pragma GCC unroll 8
  for (std::size_t i = 0; i < R; ++i) sum += y[i];
  u.check = sum;
#pragma GCC unroll 8
  for (std::size_t i = 0; i < N; ++i) z[i] = y[i];
#pragma GCC unroll 8
  for (std::size_t i = 0; i < P; ++i) u.r[i] = y[N + i];
  return std::isfinite(sum);
}

// Any size; its scratch y follows z = [x; v] in the workspace.
inline bool unit_any(UnitCore& u, const double* v) noexcept {
  const std::size_t n = u.n, m = u.m, p = u.p, rows = n + p;
  const double* const Mt = u.M;
  double* const z = u.z;
  double* const y = z + n + m;
  for (std::size_t i = 0; i < rows; ++i) y[i] = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const double zj = z[j];
    for (std::size_t i = 0; i < rows; ++i) y[i] += Mt[j * rows + i] * zj;
  }
  for (std::size_t j = 0; j < m; ++j) {
    const double vj = v[j];
    for (std::size_t i = 0; i < rows; ++i) y[i] += Mt[(n + j) * rows + i] * vj;
  }
  double sum = 0;
  for (std::size_t i = 0; i < rows; ++i) sum += y[i];
  u.check = sum;
  for (std::size_t i = 0; i < n; ++i) z[i] = y[i];
  for (std::size_t i = 0; i < p; ++i) u.r[i] = y[n + i];
  return std::isfinite(sum);
}

// Lane 0 is unit a, lane 1 unit b: each lane does exactly unit_fixed's operations in its order.
template <std::size_t N, std::size_t M, std::size_t P>
[[gnu::always_inline]] inline bool pair_fixed(UnitCore& a, UnitCore& b, const double* Mp,
                                              const double* v) noexcept {
  constexpr std::size_t R = N + P;
  const Lane2* const Mt = reinterpret_cast<const Lane2*>(Mp);
  double* const za = a.z;
  double* const zb = b.z;
  Lane2 y[R] = {};
#pragma GCC unroll 8
  for (std::size_t j = 0; j < N; ++j) {
    const Lane2 zj = {za[j], zb[j]};
#pragma GCC unroll 8
    for (std::size_t i = 0; i < R; ++i) y[i] += Mt[j * R + i] * zj;
  }
#pragma GCC unroll 16
  for (std::size_t j = 0; j < M; ++j) {
    const Lane2 vj = {v[j], v[j]};
#pragma GCC unroll 8
    for (std::size_t i = 0; i < R; ++i) y[i] += Mt[(N + j) * R + i] * vj;
  }
  Lane2 sum = {};
#pragma GCC unroll 8
  for (std::size_t i = 0; i < R; ++i) sum += y[i];
  a.check = sum[0];
  b.check = sum[1];
#pragma GCC unroll 8
  for (std::size_t i = 0; i < N; ++i) {
    za[i] = y[i][0];
    zb[i] = y[i][1];
  }
#pragma GCC unroll 8
  for (std::size_t i = 0; i < P; ++i) {
    a.r[i] = y[N + i][0];
    b.r[i] = y[N + i][1];
  }
  return std::isfinite(sum[0]) && std::isfinite(sum[1]);
}

template <std::size_t N, std::size_t M, std::size_t P>
bool group_single(const UnitTask* t, std::size_t count, const double* src) noexcept {
  bool ok = true;
  for (std::size_t i = 0; i < count; ++i) ok &= unit_fixed<N, M, P>(*t[i].a, task_inputs(t[i], src));
  return ok;
}
template <std::size_t N, std::size_t M, std::size_t P>
bool group_pair(const UnitTask* t, std::size_t count, const double* src) noexcept {
  bool ok = true;
  for (std::size_t i = 0; i < count; ++i) ok &= pair_fixed<N, M, P>(*t[i].a, *t[i].b, t[i].M, task_inputs(t[i], src));
  return ok;
}
inline bool group_any(const UnitTask* t, std::size_t count, const double* src) noexcept {
  bool ok = true;
  for (std::size_t i = 0; i < count; ++i) ok &= unit_any(*t[i].a, task_inputs(t[i], src));
  return ok;
}

constexpr std::size_t kFixN = 5, kFixM = 12, kFixP = 2;  // n in 0..4, m in 1..12, p in 1..2

inline bool fixed_size(std::size_t n, std::size_t m, std::size_t p) {
  return n < kFixN && m >= 1 && m <= kFixM && p >= 1 && p <= kFixP;
}

// kGroups[paired][n][p - 1][m - 1].
template <bool Paired, std::size_t N, std::size_t P, std::size_t... M>
constexpr std::array<GroupFn, sizeof...(M)> groups_m(std::index_sequence<M...>) {
  if constexpr (Paired) return {&group_pair<N, M + 1, P>...};
  else return {&group_single<N, M + 1, P>...};
}
template <bool Paired, std::size_t N, std::size_t... P>
constexpr std::array<std::array<GroupFn, kFixM>, sizeof...(P)> groups_p(std::index_sequence<P...>) {
  return {groups_m<Paired, N, P + 1>(std::make_index_sequence<kFixM>{})...};
}
template <bool Paired, std::size_t... N>
constexpr std::array<std::array<std::array<GroupFn, kFixM>, kFixP>, sizeof...(N)> groups_n(
    std::index_sequence<N...>) {
  return {groups_p<Paired, N>(std::make_index_sequence<kFixP>{})...};
}
inline constexpr std::array<std::array<std::array<std::array<GroupFn, kFixM>, kFixP>, kFixN>, 2> kGroups = {
    groups_n<false>(std::make_index_sequence<kFixN>{}), groups_n<true>(std::make_index_sequence<kFixN>{})};

// The kernel of units of this shape, or of pairs of them (paired requires fixed_size).
inline GroupFn group_for(std::size_t n, std::size_t m, std::size_t p, bool paired) {
  if (fixed_size(n, m, p)) return kGroups[paired ? 1 : 0][n][p - 1][m - 1];
  return &group_any;
}

}  // namespace fdi::runtime::detail

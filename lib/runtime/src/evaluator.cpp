#include "fdi/runtime/evaluator.h"

#include <array>
#include <bit>
#include <utility>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

#include "fdi/runtime/compiled_design.h"

namespace fdi::runtime {

namespace detail {
// What a kernel reads and writes.
struct UnitCore {
  const double* M = nullptr;  // (n+p) x (n+m), column-major: [A B; C D]
  double* z = nullptr;        // [x; v]: the state, then the gathered inputs (generic kernel)
  double* r = nullptr;        // p outputs (in residual_ or fhat_)
  double check = 0;           // sum of the last product: not finite when the unit diverged
  std::size_t n = 0, m = 0, p = 0;
};
}  // namespace detail

namespace {

// One unit's product [x_next; r] = [A B; C D] [x; v] with v the unit's inputs, then x <- x_next
// (the finiteness check comes later, when the result is needed). The common small sizes are
// template parameters so that the compiler unrolls everything; each row is summed in the order
// x_0..x_{n-1}, v_0..v_{m-1} in every kernel, so all give bit-for-bit the same result.
using detail::UnitCore;
using Kernel = bool (*)(UnitCore& u, const double* v) noexcept;  // true: the product is finite

template <std::size_t N, std::size_t M, std::size_t P>
bool unit_fixed(UnitCore& u, const double* v) noexcept {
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
bool unit_any(UnitCore& u, const double* v) noexcept {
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

constexpr std::size_t kFixN = 5, kFixM = 12, kFixP = 2;  // n in 0..4, m in 1..12, p in 1..2

template <std::size_t N, std::size_t P, std::size_t... M>
constexpr std::array<Kernel, sizeof...(M)> kernels_m(std::index_sequence<M...>) {
  return {&unit_fixed<N, M + 1, P>...};
}
template <std::size_t N, std::size_t... P>
constexpr std::array<std::array<Kernel, kFixM>, sizeof...(P)> kernels_p(std::index_sequence<P...>) {
  return {kernels_m<N, P + 1>(std::make_index_sequence<kFixM>{})...};
}
template <std::size_t... N>
constexpr std::array<std::array<std::array<Kernel, kFixM>, kFixP>, sizeof...(N)> kernels_n(std::index_sequence<N...>) {
  return {kernels_p<N>(std::make_index_sequence<kFixP>{})...};
}
constexpr auto kKernels = kernels_n(std::make_index_sequence<kFixN>{});

Kernel kernel_for(std::size_t n, std::size_t m, std::size_t p) {
  if (n < kFixN && m >= 1 && m <= kFixM && p >= 1 && p <= kFixP) return kKernels[n][p - 1][m - 1];
  return &unit_any;
}

// Two units of the same shape that read the same signals, side by side: lane 0 is unit a, lane 1
// unit b, and Mp holds their two matrices interleaved entry by entry. Every lane does exactly
// unit_fixed's operations in unit_fixed's order (so the results are bit for bit the same), but
// each multiply-add and each broadcast input serves both units: about half the instructions.
using PairKernel = bool (*)(UnitCore& a, UnitCore& b, const double* Mp, const double* v) noexcept;
typedef double Lane2 __attribute__((vector_size(16), aligned(8)));  // two doubles, any 8-aligned address

template <std::size_t N, std::size_t M, std::size_t P>
bool pair_fixed(UnitCore& a, UnitCore& b, const double* Mp, const double* v) noexcept {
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

template <std::size_t N, std::size_t P, std::size_t... M>
constexpr std::array<PairKernel, sizeof...(M)> pair_kernels_m(std::index_sequence<M...>) {
  return {&pair_fixed<N, M + 1, P>...};
}
template <std::size_t N, std::size_t... P>
constexpr std::array<std::array<PairKernel, kFixM>, sizeof...(P)> pair_kernels_p(std::index_sequence<P...>) {
  return {pair_kernels_m<N, P + 1>(std::make_index_sequence<kFixM>{})...};
}
template <std::size_t... N>
constexpr std::array<std::array<std::array<PairKernel, kFixM>, kFixP>, sizeof...(N)> pair_kernels_n(
    std::index_sequence<N...>) {
  return {pair_kernels_p<N>(std::make_index_sequence<kFixP>{})...};
}
constexpr auto kPairKernels = pair_kernels_n(std::make_index_sequence<kFixN>{});

bool fixed_size(std::size_t n, std::size_t m, std::size_t p) {
  return n < kFixN && m >= 1 && m <= kFixM && p >= 1 && p <= kFixP;
}

// The shape (order, inputs, outputs) and the input indices of unit u of a description.
struct Shape {
  std::size_t n, m, p;
  const std::size_t* idx;
};
Shape shape_of(const fdi_design_desc& d, std::size_t u) {
  if (u < d.n_generators) {
    const fdi_generator_desc& g = d.generators[u];
    return {g.order, g.n_inputs, g.n_outputs, g.input_index};
  }
  const fdi_observer_desc& o = d.observers[u - d.n_generators];
  return {o.order, o.n_inputs, o.n_outputs, o.input_index};
}
bool pairable(const Shape& a, const Shape& b) {
  if (a.n != b.n || a.m != b.m || a.p != b.p || !fixed_size(a.n, a.m, a.p)) return false;
  for (std::size_t j = 0; j < a.m; ++j)
    if (a.idx[j] != b.idx[j]) return false;
  return true;
}

}  // namespace

struct Evaluator::Unit : detail::UnitCore {
  Kernel kernel = nullptr;
  PairKernel pair = nullptr;  // set on the first unit of a pair: it computes both
  const double* Mp = nullptr; // the pair's interleaved matrices
  std::uint32_t partner = 0;  // the second unit of the pair
  bool second = false;        // computed by its partner's pair kernel
  const std::size_t* idx = nullptr;
  double* y = nullptr;  // scratch of the generic kernel
  std::size_t row0 = 0;
  bool observer = false;
  bool contiguous = false;  // reads signals first .. first + m - 1 in order: no gather
  bool valid = true;        // this sample: finite product, no missing input
  std::size_t first = 0;
};

struct Evaluator::Row {
  // Hot: what every sample reads, in one cache line.
  const double* r = nullptr;  // the residual entry (or vector) this row evaluates
  std::uint32_t p_norm = 1;   // 1: |*r|; more: the Euclidean norm of r[0 .. p_norm)
  std::uint32_t unit = 0;
  std::uint8_t kind = FDI_EVAL_ABS;
  bool has_th = false;
  std::int32_t hold = 0;      // samples the bit stays held
  double th = 0, alpha = 0, phi = 1, psi = 0;  // th = +inf without a threshold
  double xi = 0;
  // RMS only.
  double* ring = nullptr;
  std::size_t window = 0, pos = 0, count = 0;
  double sum = 0;
};

// Places the evaluator's arrays in the workspace; with base == nullptr it only measures.
struct Layout {
  using Unit = Evaluator::Unit;
  using Row = Evaluator::Row;
  char* base;
  std::size_t off = 0;
  template <typename T>
  T* take(std::size_t n) {
    off = (off + alignof(T) - 1) / alignof(T) * alignof(T);
    T* p = base ? reinterpret_cast<T*>(base + off) : nullptr;
    off += n * sizeof(T);
    return p;
  }

  // Lays everything out; fills ev when given.
  static std::size_t run(const fdi_design_desc& d, char* base, Evaluator* ev) {
    Layout L{base};
    L.take<Evaluator>(1);
    const std::size_t U = d.n_generators + d.n_observers;
    std::size_t R = d.n_generators, n_fhat = 0, n_res = 0;
    for (std::size_t i = 0; i < d.n_generators; ++i) n_res += d.generators[i].n_outputs;
    for (std::size_t i = 0; i < d.n_observers; ++i) n_fhat += d.observers[i].n_outputs;
    R += n_fhat;
    const std::size_t W = (R + 63) / 64, F = d.n_faults, S = d.n_signals;
    Unit* units = L.take<Unit>(U);
    // Pairs: each unit with the next free one of its shape that reads the same signals.
    constexpr std::size_t kNone = ~std::size_t{0};
    std::size_t partner_of[64];  // pairing looks this far; a larger bank pairs its first 64 units
    const std::size_t UP = U < 64 ? U : 64;
    for (std::size_t u = 0; u < UP; ++u) partner_of[u] = kNone;
    for (std::size_t u = 0; u < UP; ++u) {
      if (partner_of[u] != kNone) continue;
      const Shape a = shape_of(d, u);
      for (std::size_t v = u + 1; v < UP; ++v)
        if (partner_of[v] == kNone && pairable(a, shape_of(d, v))) {
          partner_of[u] = v;
          partner_of[v] = u;
          break;
        }
    }
    Row* rows = L.take<Row>(R);
    double* held = L.take<double>(S);
    double* residual = L.take<double>(n_res);
    double* fhat = L.take<double>(n_fhat);
    double* norm = L.take<double>(R);
    double* value = L.take<double>(R);
    double* indicator = L.take<double>(F);
    double* multi = L.take<double>(F);
    std::uint64_t* active = L.take<std::uint64_t>(W);
    std::uint64_t* columns = L.take<std::uint64_t>(F * W);
    std::uint64_t* observed = L.take<std::uint64_t>(W);
    std::uint64_t* last_observed = L.take<std::uint64_t>(W);
    unsigned* weight = L.take<unsigned>(F);
    unsigned* dist = L.take<unsigned>(F);
    unsigned char* missing = L.take<unsigned char>(S);
    unsigned char* valid = L.take<unsigned char>(R);
    unsigned char* raw = L.take<unsigned char>(R);
    unsigned char* bit = L.take<unsigned char>(R);
    unsigned char* cand = L.take<unsigned char>(F);
    unsigned char* iso = L.take<unsigned char>(F);

    std::size_t row = 0, res_off = 0, fhat_off = 0;
    for (std::size_t u = 0; u < U; ++u) {
      const bool obs = u >= d.n_generators;
      const fdi_generator_desc* g = obs ? nullptr : &d.generators[u];
      const fdi_observer_desc* o = obs ? &d.observers[u - d.n_generators] : nullptr;
      const std::size_t n = obs ? o->order : g->order, m = obs ? o->n_inputs : g->n_inputs,
                        p = obs ? o->n_outputs : g->n_outputs;
      double* M = L.take<double>((n + p) * (n + m));
      double* z = L.take<double>(n + m + n + p);  // [x; v], then unit_any's scratch
      double* y = z + n + m;
      const fdi_evaluation_desc& e = obs ? o->evaluation : g->evaluation;
      const std::size_t nrows = obs ? p : 1;
      for (std::size_t k = 0; k < nrows; ++k) {
        double* ring = e.kind == FDI_EVAL_RMS ? L.take<double>(e.window) : nullptr;
        if (!ev) continue;
        const double ts = d.sample_time;
        Row& w = *new (&rows[row + k]) Row{};
        w.kind = static_cast<std::uint8_t>(e.kind);
        w.alpha = e.alpha;
        w.phi = std::exp(-e.gamma * ts);
        // (1 - e^{-g ts}) / g * beta, and its limit ts * beta at g = 0.
        w.psi = e.gamma > 0 ? -std::expm1(-e.gamma * ts) / e.gamma * e.beta : ts * e.beta;
        w.ring = ring;
        w.window = e.kind == FDI_EVAL_RMS ? e.window : 0;
        w.has_th = obs ? o->has_threshold != 0 : g->has_threshold != 0;
        w.th = w.has_th ? (obs ? o->thresholds[k] : g->threshold) : std::numeric_limits<double>::infinity();
        w.unit = static_cast<std::uint32_t>(u);
        w.p_norm = static_cast<std::uint32_t>(obs ? 1 : p);
        w.r = (obs ? fhat + fhat_off : residual + res_off) + k;
      }
      if (ev) {
        Unit& un = *new (&units[u]) Unit{};
        un.kernel = kernel_for(n, m, p);
        un.n = n;
        un.m = m;
        un.p = p;
        un.idx = obs ? o->input_index : g->input_index;
        un.contiguous = m > 0;
        for (std::size_t j = 1; j < m; ++j) un.contiguous = un.contiguous && un.idx[j] == un.idx[0] + j;
        un.first = un.contiguous ? un.idx[0] : 0;
        un.M = M;
        un.z = z;
        un.y = y;
        un.r = obs ? fhat + fhat_off : residual + res_off;
        un.row0 = row;
        un.observer = obs;
        const double *A = obs ? o->A : g->A, *B = obs ? o->B : g->B, *C = obs ? o->C : g->C,
                     *D = obs ? o->D : g->D;
        // [A B; C D] stored column-major: column j holds the n + p row entries side by side.
        const std::size_t rr = n + p;
        for (std::size_t i = 0; i < n; ++i) {
          for (std::size_t j = 0; j < n; ++j) M[j * rr + i] = A[i * n + j];
          for (std::size_t j = 0; j < m; ++j) M[(n + j) * rr + i] = B[i * m + j];
        }
        for (std::size_t i = 0; i < p; ++i) {
          for (std::size_t j = 0; j < n; ++j) M[j * rr + n + i] = C[i * n + j];
          for (std::size_t j = 0; j < m; ++j) M[(n + j) * rr + n + i] = D[i * m + j];
        }
      }
      row += nrows;
      if (obs) fhat_off += p; else res_off += p;
    }
    for (std::size_t u = 0; u < UP; ++u) {
      const std::size_t v = partner_of[u];
      if (v == kNone || v < u) continue;
      const Shape a = shape_of(d, u);
      const std::size_t len = (a.n + a.p) * (a.n + a.m);
      double* Mp = L.take<double>(2 * len);
      if (!ev) continue;
      Unit& ua = units[u];
      Unit& ub = units[v];
      for (std::size_t k = 0; k < len; ++k) {
        Mp[2 * k] = ua.M[k];
        Mp[2 * k + 1] = ub.M[k];
      }
      ua.pair = kPairKernels[a.n][a.p - 1][a.m - 1];
      ua.Mp = Mp;
      ua.partner = static_cast<std::uint32_t>(v);
      ub.second = true;
    }

    if (ev) {
      ev->desc_ = &d;
      ev->n_signals_ = S;
      ev->n_units_ = U;
      ev->n_rows_ = R;
      ev->n_faults_ = F;
      ev->n_words_ = W;
      ev->units_ = units;
      ev->rows_ = rows;
      ev->held_ = held;
      ev->missing_ = missing;
      ev->residual_ = residual;
      ev->fhat_ = fhat;
      ev->norm_ = norm;
      ev->value_ = value;
      ev->valid_ = valid;
      ev->raw_bit_ = raw;
      ev->bit_ = bit;
      ev->indicator_ = indicator;
      ev->multi_indicator_ = multi;
      ev->candidate_ = cand;
      ev->isolated_set_ = iso;
      ev->active_ = active;
      ev->columns_ = columns;
      ev->observed_ = observed;
      ev->last_observed_ = last_observed;
      ev->weight_ = weight;
      ev->dist_ = dist;
      // The structure: row h of a generator is its signature; an observer output row has a 1
      // for the fault it reconstructs. Only rows with a threshold take part.
      for (std::size_t w = 0; w < W; ++w) active[w] = 0;
      for (std::size_t i = 0; i < F * W; ++i) columns[i] = 0;
      for (std::size_t h = 0; h < R; ++h)
        if (rows[h].has_th) active[h / 64] |= std::uint64_t{1} << (h % 64);
      for (std::size_t i = 0; i < d.n_generators; ++i)
        for (std::size_t f = 0; f < F; ++f)
          if (d.generators[i].signature[f] && rows[i].has_th) columns[f * W + i / 64] |= std::uint64_t{1} << (i % 64);
      std::size_t h = d.n_generators;
      for (std::size_t i = 0; i < d.n_observers; ++i)
        for (std::size_t k = 0; k < d.observers[i].n_outputs; ++k, ++h)
          if (rows[h].has_th) {
            const std::size_t f = d.observers[i].output_fault[k];
            columns[f * W + h / 64] |= std::uint64_t{1} << (h % 64);
          }
      ev->n_active_ = 0;
      for (std::size_t w = 0; w < W; ++w) ev->n_active_ += static_cast<unsigned>(std::popcount(active[w]));
      for (std::size_t f = 0; f < F; ++f) {
        unsigned c = 0;
        for (std::size_t w = 0; w < W; ++w) c += static_cast<unsigned>(std::popcount(columns[f * W + w]));
        weight[f] = c;
      }
      ev->ts_ = d.sample_time;
      ev->hold_samples_ = std::lround(d.hold_time / d.sample_time);
      ev->confirm_samples_ = std::lround(d.isolation_delay / d.sample_time);
      ev->latch_ = d.latch != 0;
      ev->hamming_ = d.decision_method == FDI_DECISION_HAMMING;

      fdi_step_output& out = ev->out_;
      out = fdi_step_output{};
      out.n_signals = S;
      out.missing = missing;
      out.n_residual_values = n_res;
      out.residual = residual;
      out.n_fhat = n_fhat;
      out.fhat = fhat;
      out.n_rows = R;
      out.norm = norm;
      out.value = value;
      out.valid = valid;
      out.raw_bit = raw;
      out.bit = bit;
      out.n_faults = F;
      out.indicator = indicator;
      out.multi_indicator = multi;
      out.candidate = cand;
      out.isolated_set = iso;
    }
    return L.off;
  }
};

std::size_t Evaluator::workspace_size(const fdi_design_desc& d) noexcept {
  if (fdi_desc_check(&d, nullptr, 0) != 0) return 0;
  return Layout::run(d, nullptr, nullptr) + alignof(std::max_align_t);
}

Evaluator* Evaluator::create(const fdi_design_desc& d, void* mem, std::size_t size, int* status,
                             char* err, std::size_t errlen) noexcept {
  auto set = [&](int s) { if (status) *status = s; };
  if (fdi_desc_check(&d, err, errlen) != 0) {
    set(FDI_ERR_INVALID_DESIGN);
    return nullptr;
  }
  const std::size_t need = workspace_size(d);
  if (!mem || size < need) {
    if (err && errlen) std::snprintf(err, errlen, "workspace: %zu bytes given, %zu needed", mem ? size : 0, need);
    set(FDI_ERR_MEMORY);
    return nullptr;
  }
  const auto addr = reinterpret_cast<std::uintptr_t>(mem);
  const std::uintptr_t a = alignof(std::max_align_t);
  char* base = reinterpret_cast<char*>((addr + a - 1) / a * a);
  Evaluator* ev = new (base) Evaluator();
  Layout::run(d, base, ev);
  ev->reset();
  set(FDI_OK);
  return ev;
}

void Evaluator::reset() noexcept {
  for (std::size_t u = 0; u < n_units_; ++u) {
    Unit& un = units_[u];
    for (std::size_t i = 0; i < un.n + un.m; ++i) un.z[i] = 0;
    for (std::size_t i = 0; i < un.n + un.p; ++i) un.y[i] = 0;
    for (std::size_t i = 0; i < un.p; ++i) un.r[i] = 0;
  }
  for (std::size_t h = 0; h < n_rows_; ++h) {
    Row& w = rows_[h];
    w.xi = 0;
    w.pos = w.count = 0;
    w.sum = 0;
    w.hold = 0;
    for (std::size_t i = 0; i < w.window; ++i) w.ring[i] = 0;
    norm_[h] = value_[h] = 0;
    valid_[h] = 1;
    raw_bit_[h] = bit_[h] = 0;
  }
  for (std::size_t s = 0; s < n_signals_; ++s) {
    held_[s] = 0;
    missing_[s] = 0;
  }
  for (std::size_t f = 0; f < n_faults_; ++f) {
    indicator_[f] = multi_indicator_[f] = 0;
    candidate_[f] = isolated_set_[f] = 0;
  }
  for (std::size_t w = 0; w < n_words_; ++w) observed_[w] = last_observed_[w] = 0;
  decided_ = false;
  detected_ = false;
  isolated_current_ = false;
  stable_count_ = 0;
  prev_detected_ = false;
  have_t_ = false;
  t_prev_ = 0;
  out_.t = 0;
  out_.flags = out_.events = 0;
  out_.detected = out_.isolated = 0;
  out_.n_candidates = 0;
}

namespace {

// J of one row from this sample's norm; an invalid row keeps its value, memory and raw bit.
template <typename RowT>
inline double evaluate(RowT& w, double nrm) noexcept {
  if (w.kind == FDI_EVAL_ABS) return nrm;
  if (w.kind == FDI_EVAL_FILTER) {
    const double J = w.xi + w.alpha * nrm;
    w.xi = w.phi * w.xi + w.psi * nrm;
    return J;
  }
  const double q = nrm * nrm;
  w.sum += q - w.ring[w.pos];
  w.ring[w.pos] = q;
  if (++w.pos == w.window) {
    // Re-add the window exactly once per turn, so rounding cannot accumulate.
    w.pos = 0;
    double s = 0;
    for (std::size_t i = 0; i < w.window; ++i) s += w.ring[i];
    w.sum = s;
  }
  if (w.count < w.window) ++w.count;
  return std::sqrt((w.sum > 0 ? w.sum : 0.0) / static_cast<double>(w.count));
}

// 4. each row: norm, value, raw bit, held bit (the outputs in out), the full words of held bits
// into observed; returns the last, partial word. An invalid row keeps its value, its filter / RMS
// memory and its raw bit. AllValid (the usual case) drops every validity load and branch.
struct RowOutputs {
  double *norm, *value;
  unsigned char *valid, *raw_bit, *bit;
};
template <bool AllValid, typename RowT, typename UnitT>
[[gnu::always_inline]] inline std::uint64_t row_pass(RowT* rows, const UnitT* units, std::size_t R,
                                                     RowOutputs out, bool latch,
                                                     std::int32_t hold_samples,
                                                     std::uint64_t* observed) noexcept {
  double* const norm = out.norm;
  double* const value = out.value;
  unsigned char* const valid_out = out.valid;
  unsigned char* const raw_bit = out.raw_bit;
  unsigned char* const bit = out.bit;
  std::uint64_t word = 0;
  for (std::size_t h = 0; h < R; ++h) {
    RowT& w = rows[h];
    double nrm;
    if (w.p_norm == 1) {
      nrm = std::fabs(*w.r);
    } else {
      double s2 = 0;
      for (std::size_t i = 0; i < w.p_norm; ++i) s2 += w.r[i] * w.r[i];
      nrm = std::sqrt(s2);
    }
    norm[h] = nrm;
    double J;
    bool raw;
    if (AllValid || units[w.unit].valid) {
      valid_out[h] = 1;
      J = evaluate(w, nrm);
      raw = J > w.th;
    } else {
      valid_out[h] = 0;
      J = value[h];
      raw = raw_bit[h] != 0;
    }
    value[h] = J;
    raw_bit[h] = raw;
    const std::int32_t hold = w.hold;
    const bool b = raw || (latch && bit[h]) || hold > 0;
    w.hold = raw ? hold_samples : (hold > 0 ? hold - 1 : 0);
    bit[h] = b;
    word |= std::uint64_t{b} << (h % 64);
    if (h % 64 == 63) {
      observed[h / 64] = word;
      word = 0;
    }
  }
  return word;
}

}  // namespace

const fdi_step_output& Evaluator::step(double t, const double* sample) noexcept {
  // Members in locals: the byte arrays written below may alias anything, and the compiler would
  // otherwise reload every member after each store.
  const std::size_t S = n_signals_, U = n_units_, W = n_words_;
  Unit* const units = units_;
  Row* const rows = rows_;
  double* const held = held_;
  unsigned char* const missing = missing_;
  std::uint64_t* const observed = observed_;
  const std::int32_t hold_samples = static_cast<std::int32_t>(hold_samples_);
  const bool latch = latch_;

  unsigned flags = 0;
  if (std::isfinite(t)) {
    if (have_t_ && std::fabs((t - t_prev_) - ts_) > 0.01 * ts_) flags |= FDI_FLAG_TIME_IRREGULAR;
    t_prev_ = t;
    have_t_ = true;
  } else {
    flags |= FDI_FLAG_TIME_IRREGULAR;
  }

  // 1. signals: keep the last valid value of each.
  bool any_missing = false;
  if (sample) {
    for (std::size_t s = 0; s < S; ++s) {
      const double v = sample[s];
      const bool miss = !std::isfinite(v);
      missing[s] = miss;
      held[s] = miss ? held[s] : v;
      any_missing |= miss;
    }
  } else {
    for (std::size_t s = 0; s < S; ++s) missing[s] = 1;
    any_missing = S > 0;
  }
  if (any_missing) flags |= FDI_FLAG_MISSING;

  // 2. every unit's product first: they are independent, and nothing waits on a result before
  // all are issued. With nothing missing the units read the sample in place (it equals the held
  // values then, and the kernels' vector loads need not wait for the stores just made to held).
  const double* const src = any_missing ? held : sample;
  bool all_finite = true;
  for (std::size_t u = 0; u < U; ++u) {
    Unit& un = units[u];
    if (un.second) continue;
    const double* v = src + un.first;
    if (!un.contiguous) {
      double* const g = un.z + un.n;
      for (std::size_t j = 0; j < un.m; ++j) g[j] = src[un.idx[j]];
      v = g;
    }
    all_finite &= un.pair ? un.pair(un, units[un.partner], un.Mp, v) : un.kernel(un, v);
  }

  const std::size_t R = n_rows_;
  const RowOutputs outs{norm_, value_, valid_, raw_bit_, bit_};
  std::uint64_t word;  // bits of the last rows (64 w .. R - 1), for observed[W - 1]
  if (all_finite && !any_missing) [[likely]] {
    word = row_pass<true>(rows, units, R, outs, latch, hold_samples, observed);
  } else {
    // 3. validity of each unit.
    for (std::size_t u = 0; u < U; ++u) {
      Unit& un = units[u];
      bool valid = true;
      if (!std::isfinite(un.check)) {
        // A diverged unit (e.g. an unstable generator) restarts from zero instead of spreading NaN.
        for (std::size_t i = 0; i < un.n; ++i) un.z[i] = 0;
        for (std::size_t i = 0; i < un.p; ++i) un.r[i] = 0;
        valid = false;
      }
      if (any_missing)
        for (std::size_t j = 0; j < un.m; ++j) valid &= !missing[un.idx[j]];
      un.valid = valid;
      if (!valid) flags |= FDI_FLAG_INVALID;
    }
    word = row_pass<false>(rows, units, R, outs, latch, hold_samples, observed);
  }
  if (R % 64 != 0) observed[W - 1] = word;

  out_.t = t;
  out_.flags = flags;
  decide();
  return out_;
}

void Evaluator::decide() noexcept {
  const std::size_t W = n_words_, F = n_faults_;
  bool changed = !decided_;
  for (std::size_t w = 0; w < W; ++w) changed |= observed_[w] != last_observed_[w];
  decided_ = true;

  if (changed) {
    // 5. indicators (seed 003 eq. 28-31, u_h the held bits and D(n, h) the structure), then the
    // candidates. Only when the observed signature changed: they are functions of it.
    bool detected = false;
    for (std::size_t w = 0; w < W; ++w) {
      detected |= observed_[w] != 0;
      last_observed_[w] = observed_[w];
    }
    unsigned min_dist = n_active_ + 1;
    const double inv_h = n_active_ ? 1.0 / n_active_ : 0.0;
    for (std::size_t f = 0; f < F; ++f) {
      const std::uint64_t* col = columns_ + f * W;
      unsigned dist = 0, miss = 0;
      for (std::size_t w = 0; w < W; ++w) {
        const std::uint64_t x = observed_[w] ^ col[w];
        dist += static_cast<unsigned>(std::popcount(x));
        miss += static_cast<unsigned>(std::popcount(x & col[w]));
      }
      indicator_[f] = n_active_ ? 1.0 - dist * inv_h : 0.0;
      multi_indicator_[f] = weight_[f] ? 1.0 - static_cast<double>(miss) / weight_[f] : 0.0;
      dist_[f] = dist;
      if (dist < min_dist) min_dist = dist;
    }
    std::size_t n_cand = 0;
    bool same = true, same_as_isolated = true;
    for (std::size_t f = 0; f < F; ++f) {
      unsigned char c = 0;
      if (detected && n_active_) c = hamming_ ? (dist_[f] == min_dist && min_dist < n_active_) : (dist_[f] == 0);
      same &= c == candidate_[f];
      same_as_isolated &= c == isolated_set_[f];
      candidate_[f] = c;
      n_cand += c;
    }
    if (!same) stable_count_ = 0;
    isolated_current_ = out_.isolated && same_as_isolated;
    detected_ = detected;
    out_.n_candidates = n_cand;
  }
  const bool detected = detected_;
  const std::size_t n_cand = out_.n_candidates;
  stable_count_ = n_cand ? stable_count_ + 1 : 0;

  unsigned events = 0;
  if (detected && !prev_detected_) events |= FDI_EVENT_DETECTED;
  if (detected && n_cand && stable_count_ > confirm_samples_ && !isolated_current_) {
    for (std::size_t f = 0; f < F; ++f) isolated_set_[f] = candidate_[f];
    out_.isolated = 1;
    isolated_current_ = true;
    events |= FDI_EVENT_ISOLATED;
  }
  if (!detected && prev_detected_) {
    events |= FDI_EVENT_CLEARED;
    out_.isolated = 0;
    isolated_current_ = false;
    for (std::size_t f = 0; f < F; ++f) isolated_set_[f] = 0;
  }
  prev_detected_ = detected;
  out_.events = events;
  out_.detected = detected;
}

std::span<const double> Evaluator::residual(std::size_t g) const noexcept {
  if (g >= desc_->n_generators) return {};
  return {units_[g].r, units_[g].p};
}

std::span<const double> Evaluator::fhat(std::size_t o) const noexcept {
  if (o >= desc_->n_observers) return {};
  const Unit& u = units_[desc_->n_generators + o];
  return {u.r, u.p};
}

HostedEvaluator::HostedEvaluator(const fdi_design_desc& d) {
  char err[512] = {};
  const std::size_t size = Evaluator::workspace_size(d);
  if (size == 0) {
    fdi_desc_check(&d, err, sizeof err);
    throw std::invalid_argument(std::string("design: ") + err);
  }
  mem_.resize(size / sizeof(std::max_align_t) + 1);
  int st = 0;
  ev_ = Evaluator::create(d, mem_.data(), mem_.size() * sizeof(std::max_align_t), &st, err, sizeof err);
  if (!ev_) throw std::invalid_argument(std::string("design: ") + err);
}

HostedEvaluator::HostedEvaluator(std::shared_ptr<const CompiledDesign> d)
    : HostedEvaluator(d->desc()) {
  design_ = std::move(d);
}

}  // namespace fdi::runtime

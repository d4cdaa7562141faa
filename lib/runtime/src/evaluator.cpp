#include "fdi/runtime/evaluator.h"

#include <algorithm>
#include <array>
#include <bit>
#include <utility>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "evaluator_state.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluation_filter.h"
#include "unit_step.h"

namespace fdi::runtime {

namespace {

using detail::EvaluatorState;
using detail::Lane2;
using detail::Mask2;
using detail::UnitCore;
using detail::UnitGroup;
using detail::UnitTask;

// The shape (order, inputs, outputs) and the input indices of unit u of a description.
struct Shape {
  std::size_t n, m, p;
  const std::size_t* idx;
};
// Units: the generators, the observers, then the shared realizations. A generator of a shared
// realization is a unit of order 0 that reads nothing and is never stepped (its rows are written
// by the realization's unit, whose validity they take).
Shape shape_of(const fdi_design_desc& d, std::size_t u) {
  if (u < d.n_generators) {
    const fdi_generator_desc& g = d.generators[u];
    return {g.order, g.n_inputs, g.n_outputs, g.input_index};
  }
  if (u < d.n_generators + d.n_observers) {
    const fdi_observer_desc& o = d.observers[u - d.n_generators];
    return {o.order, o.n_inputs, o.n_outputs, o.input_index};
  }
  const fdi_shared_desc& r = d.shared[u - d.n_generators - d.n_observers];
  return {r.order, r.n_inputs, r.n_outputs, r.input_index};
}
bool stepped(const fdi_design_desc& d, std::size_t u) { return u >= d.n_generators || !d.generators[u].realization; }
bool pairable(const Shape& a, const Shape& b) {
  if (a.n != b.n || a.m != b.m || a.p != b.p || !detail::fixed_size(a.n, a.m, a.p)) return false;
  for (std::size_t j = 0; j < a.m; ++j)
    if (a.idx[j] != b.idx[j]) return false;
  return true;
}

// Places the Evaluator, its state and the state's arrays in the workspace; with base == nullptr
// it only measures.
struct Layout {
  using Unit = EvaluatorState::Unit;
  using Row = EvaluatorState::Row;
  char* base;
  std::size_t off = 0;
  template <typename T>
  T* take(std::size_t n) {
    off = (off + alignof(T) - 1) / alignof(T) * alignof(T);
    T* p = base ? reinterpret_cast<T*>(base + off) : nullptr;
    off += n * sizeof(T);
    return p;
  }

  // Lays everything out after the Evaluator; fills ev (the state, at its place) when given.
  static std::size_t run(const fdi_design_desc& d, char* base, EvaluatorState* ev) {
    Layout L{base};
    L.take<Evaluator>(1);
    L.take<EvaluatorState>(1);
    const std::size_t UG = d.n_generators + d.n_observers, U = UG + d.n_shared;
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
    std::size_t n_pairs = 0;
    for (std::size_t u = 0; u < UP; ++u) partner_of[u] = kNone;
    for (std::size_t u = 0; u < UP; ++u) {
      if (partner_of[u] != kNone || !stepped(d, u)) continue;
      const Shape a = shape_of(d, u);
      for (std::size_t v = u + 1; v < UP; ++v)
        if (partner_of[v] == kNone && stepped(d, v) && pairable(a, shape_of(d, v))) {
          partner_of[u] = v;
          partner_of[v] = u;
          ++n_pairs;
          break;
        }
    }
    std::size_t n_phantom = 0;
    for (std::size_t u = 0; u < d.n_generators; ++u) n_phantom += stepped(d, u) ? 0 : 1;
    const std::size_t T = U - n_pairs - n_phantom;
    UnitTask* tasks = L.take<UnitTask>(T);
    Row* rows = L.take<Row>(R);
    double* held = L.take<double>(S);
    double* residual = L.take<double>(n_res + n_fhat);  // the observers' fhat right after
    double* fhat = residual ? residual + n_res : nullptr;
    double* norm = L.take<double>(R);
    double* value = L.take<double>(R);
    double* xi = L.take<double>(R);
    double* alpha = L.take<double>(R);
    double* phi = L.take<double>(R);
    double* psi = L.take<double>(R);
    double* th = L.take<double>(R);
    double* change = L.take<double>(R);
    double* size = L.take<double>(R);
    std::int32_t* hold = L.take<std::int32_t>(R);
    double* indicator = L.take<double>(F);
    double* multi = L.take<double>(F);
    std::uint64_t* active = L.take<std::uint64_t>(W);
    std::uint64_t* columns = L.take<std::uint64_t>(F * W);
    std::uint64_t* observed = L.take<std::uint64_t>(W);
    std::uint64_t* last_observed = L.take<std::uint64_t>(W);
    std::uint64_t* raw_word = L.take<std::uint64_t>(W);
    std::uint64_t* raw_new = L.take<std::uint64_t>(W);
    std::uint64_t* hold_mask = L.take<std::uint64_t>(W);
    unsigned* weight = L.take<unsigned>(F);
    unsigned* dist = L.take<unsigned>(F);
    unsigned char* missing = L.take<unsigned char>(S);
    unsigned char* valid = L.take<unsigned char>(R);
    unsigned char* raw = L.take<unsigned char>(R);
    unsigned char* bit = L.take<unsigned char>(R);
    unsigned char* cand = L.take<unsigned char>(F);
    unsigned char* iso = L.take<unsigned char>(F);

    std::size_t row = 0, res_off = 0, fhat_off = 0;
    bool fast_rows = true;
    for (std::size_t u = 0; u < UG; ++u) {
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
        const bool windowed = e.kind == FDI_EVAL_RMS || e.kind == FDI_EVAL_CHI2;
        const std::size_t pn = obs ? 1 : p;
        const bool profiled = e.kind == FDI_EVAL_GLR && e.profile;
        const std::size_t ring_len = windowed                  ? e.window
                                     : e.kind == FDI_EVAL_CUSUM ? 4 * pn
                                     : profiled                 ? 2 * e.window
                                     : e.kind == FDI_EVAL_GLR   ? (e.window + 1) * pn
                                                                : 0;
        double* ring = ring_len ? L.take<double>(ring_len + (profiled ? e.window : 0)) : nullptr;
        if (!ev) continue;
        const double ts = d.sample_time;
        const std::size_t h = row + k;
        Row& w = *new (&rows[h]) Row{};
        w.kind = static_cast<std::uint8_t>(e.kind);
        const bool filter = e.kind == FDI_EVAL_FILTER;
        const EvaluationFilterStep fs =
            filter ? evaluation_filter_step(e.alpha, e.beta, e.gamma, ts) : EvaluationFilterStep{};
        alpha[h] = fs.alpha;
        phi[h] = fs.phi;
        psi[h] = fs.psi;
        w.ring = ring;
        w.ring_len = ring_len;
        if (profiled) {
          // The energies D_m = sum_{j <= m} |g_j|^2 of the onsets m samples back (glr_profile).
          w.profile = e.profile;
          double D = 0;
          for (std::size_t j = 0; j < e.window; ++j) {
            for (std::size_t i = 0; i < pn; ++i) D += e.profile[j * pn + i] * e.profile[j * pn + i];
            ring[ring_len + j] = D;
          }
        }
        w.window = windowed || e.kind == FDI_EVAL_GLR ? e.window : 0;
        w.drift = e.kind == FDI_EVAL_CUSUM ? 0.5 * e.alpha : 0.0;
        w.has_th = obs ? o->has_threshold != 0 : g->has_threshold != 0;
        th[h] = w.has_th ? (obs ? o->thresholds[k] : g->threshold) : std::numeric_limits<double>::infinity();
        w.unit = static_cast<std::uint32_t>(obs || !g->realization ? u : UG + g->realization - 1);
        w.p_norm = static_cast<std::uint32_t>(obs ? 1 : p);
        w.r = (obs ? fhat + fhat_off : residual + res_off) + k;
        fast_rows = fast_rows && ring_len == 0 && w.p_norm == 1 && w.r == residual + h;
      }
      if (ev) {
        Unit& un = *new (&units[u]) Unit{};
        un.n = n;
        un.m = m;
        un.p = p;
        un.idx = obs ? o->input_index : g->input_index;
        un.M = M;
        un.z = z;
        un.y = y;
        un.r = obs ? fhat + fhat_off : residual + res_off;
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
    // The shared realizations: each writes the rows of its generators (they follow one another
    // from row 0: fdi_desc_check), from the first generator's place in residual on.
    for (std::size_t k = 0; k < d.n_shared; ++k) {
      const fdi_shared_desc& sr = d.shared[k];
      const std::size_t n = sr.order, m = sr.n_inputs, p = sr.n_outputs;
      double* M = L.take<double>((n + p) * (n + m));
      double* z = L.take<double>(n + m + n + p);
      if (!ev) continue;
      std::size_t off = 0, first = 0;
      while (d.generators[first].realization != k + 1) off += d.generators[first++].n_outputs;
      Unit& un = *new (&units[UG + k]) Unit{};
      un.n = n;
      un.m = m;
      un.p = p;
      un.idx = sr.input_index;
      un.M = M;
      un.z = z;
      un.y = z + n + m;
      un.r = residual + off;
      const std::size_t rr = n + p;
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) M[j * rr + i] = sr.A[i * n + j];
        for (std::size_t j = 0; j < m; ++j) M[(n + j) * rr + i] = sr.B[i * m + j];
      }
      for (std::size_t i = 0; i < p; ++i) {
        for (std::size_t j = 0; j < n; ++j) M[j * rr + n + i] = sr.C[i * n + j];
        for (std::size_t j = 0; j < m; ++j) M[(n + j) * rr + n + i] = sr.D[i * m + j];
      }
    }
    // The tasks: a unit alone, or the first of a pair with its partner; then (stably) the tasks
    // of each kernel together, one group per kernel.
    std::size_t t = 0;
    for (std::size_t u = 0; u < U; ++u) {
      const std::size_t v = u < UP ? partner_of[u] : kNone;
      if ((v != kNone && v < u) || !stepped(d, u)) continue;
      const Shape a = shape_of(d, u);
      const std::size_t len = (a.n + a.p) * (a.n + a.m);
      double* Mp = v != kNone ? L.take<double>(2 * len) : nullptr;
      if (ev) {
        Unit& ua = units[u];
        UnitTask& k = *new (&tasks[t]) UnitTask{};
        k.kernel = detail::group_for(a.n, a.m, a.p, v != kNone);
        k.a = &ua;
        k.M = ua.M;
        if (v != kNone) {
          for (std::size_t i = 0; i < len; ++i) {
            Mp[2 * i] = ua.M[i];
            Mp[2 * i + 1] = units[v].M[i];
          }
          k.b = &units[v];
          k.M = Mp;
        }
        k.idx = a.idx;
        k.m = a.m;
        k.gather = ua.z + a.n;
        k.contiguous = a.m > 0;
        for (std::size_t j = 1; j < a.m; ++j) k.contiguous = k.contiguous && a.idx[j] == a.idx[0] + j;
        k.first = k.contiguous ? a.idx[0] : 0;
      }
      ++t;
    }
    UnitGroup* groups = L.take<UnitGroup>(T);
    std::size_t n_groups = 0;
    if (ev) {
      for (std::size_t done = 0; done < T;) {
        const detail::GroupFn f = tasks[done].kernel;
        std::size_t end = done + 1;
        for (std::size_t j = end; j < T; ++j)
          if (tasks[j].kernel == f) std::rotate(tasks + end++, tasks + j, tasks + j + 1);
        groups[n_groups++] = UnitGroup{f, tasks + done, end - done};
        done = end;
      }
    }

    if (ev) {
      ev->desc_ = &d;
      ev->n_signals_ = S;
      ev->n_units_ = U;
      ev->n_rows_ = R;
      ev->n_faults_ = F;
      ev->n_words_ = W;
      ev->n_groups_ = n_groups;
      ev->units_ = units;
      ev->groups_ = groups;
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
      ev->xi_ = xi;
      ev->alpha_ = alpha;
      ev->phi_ = phi;
      ev->psi_ = psi;
      ev->th_ = th;
      ev->change_ = change;
      ev->size_ = size;
      ev->hold_ = hold;
      ev->indicator_ = indicator;
      ev->multi_indicator_ = multi;
      ev->candidate_ = cand;
      ev->isolated_set_ = iso;
      ev->active_ = active;
      ev->columns_ = columns;
      ev->observed_ = observed;
      ev->last_observed_ = last_observed;
      ev->raw_word_ = raw_word;
      ev->raw_new_ = raw_new;
      ev->hold_mask_ = hold_mask;
      ev->weight_ = weight;
      ev->dist_ = dist;
      ev->fast_rows_ = fast_rows;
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

  // Where the state goes: right after the Evaluator at the (aligned) start of the workspace.
  static EvaluatorState* state_at(char* base) {
    Layout L{base};
    L.take<Evaluator>(1);
    return L.take<EvaluatorState>(1);
  }
};

}  // namespace

// create() placement-news the Evaluator and its EvaluatorState into the caller's memory and
// nothing ever destroys them (the host frees the memory): they must own nothing. (Evaluator's
// destructor is private, so std::is_trivially_destructible is false for it; it is defaulted and
// its one member is the pointer to this state.)
static_assert(std::is_trivially_destructible_v<EvaluatorState>, "EvaluatorState lives in caller memory, never destroyed");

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
  EvaluatorState* state = new (Layout::state_at(base)) EvaluatorState();
  Layout::run(d, base, state);
  state->reset();
  set(FDI_OK);
  return new (base) Evaluator(state);
}

void EvaluatorState::reset() noexcept {
  for (std::size_t u = 0; u < n_units_; ++u) {
    Unit& un = units_[u];
    for (std::size_t i = 0; i < un.n + un.m; ++i) un.z[i] = 0;
    for (std::size_t i = 0; i < un.n + un.p; ++i) un.y[i] = 0;
    for (std::size_t i = 0; i < un.p; ++i) un.r[i] = 0;
  }
  for (std::size_t h = 0; h < n_rows_; ++h) {
    Row& w = rows_[h];
    xi_[h] = 0;
    hold_[h] = 0;
    w.pos = w.count = 0;
    w.sum = 0;
    for (std::size_t i = 0; i < w.ring_len; ++i) w.ring[i] = 0;
    norm_[h] = value_[h] = 0;
    change_[h] = size_[h] = std::numeric_limits<double>::quiet_NaN();
    valid_[h] = 1;
    raw_bit_[h] = bit_[h] = 0;
  }
  valid_all_ = true;
  for (std::size_t s = 0; s < n_signals_; ++s) {
    held_[s] = 0;
    missing_[s] = 0;
  }
  missing_none_ = true;
  for (std::size_t f = 0; f < n_faults_; ++f) {
    indicator_[f] = multi_indicator_[f] = 0;
    candidate_[f] = isolated_set_[f] = 0;
  }
  for (std::size_t w = 0; w < n_words_; ++w)
    observed_[w] = last_observed_[w] = raw_word_[w] = raw_new_[w] = hold_mask_[w] = 0;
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

// p[0], p[1] as two 8-byte loads. For data just stored one double at a time (the kernels'
// residuals, a sample the caller has just filled): a 16-byte load of two 8-byte stores is not
// forwarded from the store queue and waits for both to retire. (volatile: the compiler would
// otherwise merge the two loads into one.)
inline Lane2 load_split(const double* p) noexcept {
  const volatile double* const q = p;
  return Lane2{q[0], q[1]};
}

// True when every x[0 .. n) is finite (|x| <= max is false for an infinity and for NaN).
inline bool finite_all(const double* x, std::size_t n) noexcept {
  constexpr double big = std::numeric_limits<double>::max();
  const Lane2 max2 = {big, big};
  Mask2 ok = max2 == max2;
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) ok &= detail::abs2(load_split(x + i)) <= max2;
  return (ok[0] & ok[1]) != 0 && (i == n || std::fabs(x[i]) <= big);
}

// Two-sided CUSUM of each entry of r (design.h): g+ = max(0, g+ + r_i - nu/2), g- = max(0, g- - r_i
// - nu/2), J = the largest; all restart at 0 after an alarm (J > th), so that alarms are renewals
// and the mean time between them is the average run length. Beside each sum, the time t of the
// sample at which it last left 0 (the first sample of its current positive run): at an alarm, that
// of the sum attaining J is the change-time estimate (Basseville & Nikiforov 1993, sec. 2.2: the
// onset is the sample after the last zero of the sum), written to *change; it stays until the
// row's next alarm.
template <typename RowT>
inline double cusum(RowT& w, double th, double t, double* change) noexcept {
  double J = 0, start = 0;
  double* g = w.ring;
  double* t0 = w.ring + 2 * w.p_norm;
  for (std::size_t i = 0; i < w.p_norm; ++i) {
    const double z = w.r[i];
    const double up = std::max(0.0, g[2 * i] + z - w.drift), down = std::max(0.0, g[2 * i + 1] - z - w.drift);
    if (up > 0 && !(g[2 * i] > 0)) t0[2 * i] = t;
    if (down > 0 && !(g[2 * i + 1] > 0)) t0[2 * i + 1] = t;
    g[2 * i] = up;
    g[2 * i + 1] = down;
    if (up > J) {
      J = up;
      start = t0[2 * i];
    }
    if (down > J) {
      J = down;
      start = t0[2 * i + 1];
    }
  }
  if (J > th) {
    *change = start;
    for (std::size_t i = 0; i < 2 * w.p_norm; ++i) g[i] = 0;
  }
  return J;
}

// Window-limited GLR of a mean change (design.h): the last `window` residual vectors in a ring;
// S_L = the sum of the last L of them, J = max over L of |S_L|^2 / L (L up to the samples seen).
// O(window p) per sample; the sums are formed anew each sample, so no rounding accumulates.
template <typename RowT>
inline double glr(RowT& w) noexcept {
  const std::size_t p = w.p_norm, N = w.window;
  double* const ring = w.ring;
  double* const S = ring + N * p;
  for (std::size_t i = 0; i < p; ++i) {
    ring[w.pos * p + i] = w.r[i];
    S[i] = 0;
  }
  if (w.count < N) ++w.count;
  double J = 0;
  std::size_t at = w.pos;
  for (std::size_t L = 1; L <= w.count; ++L) {
    double s2 = 0;
    for (std::size_t i = 0; i < p; ++i) {
      S[i] += ring[at * p + i];
      s2 += S[i] * S[i];
    }
    J = std::max(J, s2 / static_cast<double>(L));
    at = at == 0 ? N - 1 : at - 1;
  }
  if (++w.pos == N) w.pos = 0;
  return J;
}

// Window-limited GLR of a fault signature g_0 .. g_{W-1} of unknown size (design.h; Willsky & Jones
// 1976, Basseville & Nikiforov 1993 sec. 7.2): for the onset m samples back, c_m = sum_{j<=m} g_j'
// r_{k-m+j} and J = max over m of c_m^2 / D_m, D_m = sum_{j<=m} |g_j|^2 (the least-squares fit of
// nu g to the residuals since the onset; an onset whose D_m is 0 is skipped). c_m(k) = c_{m-1}(k-1)
// + g_m' r_k, so each onset's sum grows by one term a sample: O(window p) per sample, and a sum
// starts at 0 with its onset and ends W samples later, so no rounding accumulates beyond W terms.
// At J > th the maximizing onset's time and size c_m / D_m go to *change and *size.
template <typename RowT>
inline double glr_profile(RowT& w, double th, double t, double* change, double* size) noexcept {
  const std::size_t p = w.p_norm, N = w.window;
  double* const c = w.ring;
  double* const t0 = w.ring + N;
  const double* const D = w.ring + 2 * N;
  const double* const g = w.profile;
  c[w.pos] = 0;  // the onset at this sample; its slot held the onset W samples back
  t0[w.pos] = t;
  if (w.count < N) ++w.count;
  double J = 0;
  std::size_t at = w.pos, best = N;
  for (std::size_t m = 0; m < w.count; ++m) {
    double dot = 0;
    for (std::size_t i = 0; i < p; ++i) dot += g[m * p + i] * w.r[i];
    c[at] += dot;
    if (D[m] > 0) {
      const double s = c[at] * c[at] / D[m];
      if (s > J) {
        J = s;
        best = m;
      }
    }
    at = at == 0 ? N - 1 : at - 1;
  }
  if (J > th && best < N) {
    const std::size_t slot = (w.pos + N - best) % N;
    *change = t0[slot];
    *size = c[slot] / D[best];
  }
  if (++w.pos == N) w.pos = 0;
  return J;
}

// J of one row from this sample's norm (rows_checked): the filter, |r|, the moving RMS, the
// chi-square window sum of |r|^2 (the same ring of squares as the RMS), CUSUM or GLR.
struct FilterArrays {
  double* xi;
  const double *alpha, *phi, *psi;
  double* change;  // CUSUM change-time estimates, GLR onset estimates
  double* size;    // GLR size estimates
  double t;        // this sample's time
};
template <typename RowT>
inline double evaluate(RowT& w, std::size_t h, FilterArrays f, double nrm, double th) noexcept {
  if (w.kind == FDI_EVAL_ABS) return nrm;
  if (w.kind == FDI_EVAL_CUSUM) return cusum(w, th, f.t, f.change + h);
  if (w.kind == FDI_EVAL_GLR) return w.profile ? glr_profile(w, th, f.t, f.change + h, f.size + h) : glr(w);
  if (w.kind == FDI_EVAL_FILTER) return evaluation_filter_update({f.alpha[h], f.phi[h], f.psi[h]}, f.xi[h], nrm);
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
  if (w.kind == FDI_EVAL_CHI2) return w.sum > 0 ? w.sum : 0.0;
  return std::sqrt((w.sum > 0 ? w.sum : 0.0) / static_cast<double>(w.count));
}

// Calls f(i) for every set bit i of x, lowest first.
template <typename Fn>
inline void for_each_bit(std::uint64_t x, Fn&& f) {
  while (x) {
    f(static_cast<unsigned>(std::countr_zero(x)));
    x &= x - 1;
  }
}

}  // namespace

// Two rows per vector: |r|, J = xi + alpha |r|, xi <- phi xi + psi |r| (evaluation_filter_update
// of fdi/runtime/evaluation_filter.h on two lanes, in its operation order), raw bit J > th.
// Members are read into locals once: nothing here stores bytes.
[[gnu::always_inline]] inline void EvaluatorState::rows_fast() noexcept {
  const std::size_t R = n_rows_, W = n_words_;
  const double* const res = residual_;
  double* const norm = norm_;
  double* const value = value_;
  double* const xi = xi_;
  const double *const alpha = alpha_, *const phi = phi_, *const psi = psi_, *const th = th_;
  std::uint64_t* const raw_new = raw_new_;
  if (!valid_all_) {
    for (std::size_t h = 0; h < R; ++h) valid_[h] = 1;
    valid_all_ = true;
  }
  const auto at = [](const double* p) { return *reinterpret_cast<const Lane2*>(p); };
  std::size_t h = 0;
  for (std::size_t w = 0; w < W; ++w) {
    const std::size_t end = R < 64 * w + 64 ? R : 64 * w + 64;
    std::uint64_t bits = 0;
    for (; h + 2 <= end; h += 2) {
      const Lane2 nrm = detail::abs2(load_split(res + h)), x = at(xi + h);
      const Lane2 J = x + at(alpha + h) * nrm;
      *reinterpret_cast<Lane2*>(xi + h) = at(phi + h) * x + at(psi + h) * nrm;
      *reinterpret_cast<Lane2*>(norm + h) = nrm;
      *reinterpret_cast<Lane2*>(value + h) = J;
      const Mask2 fire = J > at(th + h);
      bits |= static_cast<std::uint64_t>((fire[0] & 1) | (fire[1] & 2)) << (h % 64);
    }
    if (h < end) {  // an odd last row
      const double nrm = std::fabs(res[h]);
      const double J = evaluation_filter_update({alpha[h], phi[h], psi[h]}, xi[h], nrm);
      norm[h] = nrm;
      value[h] = J;
      bits |= static_cast<std::uint64_t>(J > th[h]) << (h % 64);
      ++h;
    }
    raw_new[w] = bits;
  }
}

// Any row. An invalid row keeps its value, its filter / RMS memory and its raw bit (it is not
// fed a residual computed from held inputs). AllValid drops every validity load and branch.
template <bool AllValid>
void EvaluatorState::rows_checked() noexcept {
  const std::size_t R = n_rows_, W = n_words_;
  Row* const rows = rows_;
  const Unit* const units = units_;
  double* const norm = norm_;
  double* const value = value_;
  const double* const th = th_;
  unsigned char* const valid = valid_;
  const std::uint64_t* const raw_old = raw_word_;
  std::uint64_t* const raw_new = raw_new_;
  const FilterArrays f{xi_, alpha_, phi_, psi_, change_, size_, t_now_};
  for (std::size_t w = 0; w < W; ++w) raw_new[w] = 0;
  bool all_valid = true;
  for (std::size_t h = 0; h < R; ++h) {
    Row& w = rows[h];
    double nrm;
    if (w.p_norm == 1) {
      nrm = std::fabs(*w.r);
    } else {
      double s2 = 0;
      for (std::size_t i = 0; i < w.p_norm; ++i) s2 += w.r[i] * w.r[i];
      nrm = std::sqrt(s2);
    }
    norm[h] = nrm;
    const std::uint64_t one = std::uint64_t{1} << (h % 64);
    bool raw;
    if (AllValid || units[w.unit].valid) {
      valid[h] = 1;
      const double J = evaluate(w, h, f, nrm, th[h]);
      value[h] = J;
      raw = J > th[h];
    } else {
      valid[h] = 0;
      all_valid = false;
      raw = (raw_old[h / 64] & one) != 0;
    }
    raw_new[h / 64] |= raw ? one : 0;
  }
  valid_all_ = all_valid;
}

// Held bit = raw bit, or hold > 0 (set to hold_samples by a raw bit, counting down), or (latch)
// the held bit before. Only the rows with a raw bit or a running hold touch their counter, and
// only the bits that changed are written to the byte outputs: a quiet sample writes nothing.
[[gnu::always_inline]] inline bool EvaluatorState::hold_and_latch() noexcept {
  const std::size_t W = n_words_;
  const std::int32_t hold_samples = static_cast<std::int32_t>(hold_samples_);
  const std::uint64_t latch = latch_ ? ~std::uint64_t{0} : 0;
  std::int32_t* const hold = hold_;
  unsigned char* const raw_bit = raw_bit_;
  unsigned char* const bit = bit_;
  bool changed = false;
  for (std::size_t w = 0; w < W; ++w) {
    const std::uint64_t raw = raw_new_[w], before = observed_[w], holding = hold_mask_[w];
    const std::uint64_t held = raw | holding | (before & latch);
    if (raw | holding) {
      std::uint64_t next = 0;
      for_each_bit(raw | holding, [&](unsigned i) {
        std::int32_t& c = hold[64 * w + i];
        c = (raw >> i & 1) ? hold_samples : c - 1;  // a holding row has c > 0
        next |= std::uint64_t{c > 0} << i;
      });
      hold_mask_[w] = next;
    }
    if (raw != raw_word_[w]) {
      for_each_bit(raw ^ raw_word_[w], [&](unsigned i) { raw_bit[64 * w + i] = raw >> i & 1; });
      raw_word_[w] = raw;
    }
    if (held != before) {
      for_each_bit(held ^ before, [&](unsigned i) { bit[64 * w + i] = held >> i & 1; });
      observed_[w] = held;
    }
    changed |= held != last_observed_[w];
  }
  return changed;
}

// 5. indicators (winding paper eq. 28-31, u_h the held bits and D(n, h) the structure), then the
// candidates. Only when the observed signature changed: they are functions of it.
void EvaluatorState::redecide() noexcept {
  const std::size_t W = n_words_, F = n_faults_;
  decided_ = true;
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

// Events: detected / isolated (a candidate set stable for isolation_delay) / cleared.
[[gnu::always_inline]] inline void EvaluatorState::decide(bool changed) noexcept {
  if (changed || !decided_) redecide();
  const bool detected = detected_;
  const std::size_t n_cand = out_.n_candidates;
  const std::size_t F = n_faults_;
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

[[gnu::always_inline]] inline const fdi_step_output& EvaluatorState::step(double t,
                                                                          const double* sample) noexcept {
  // Members in locals: the byte arrays written below may alias anything, and the compiler would
  // otherwise reload every member after each store.
  t_now_ = t;
  const std::size_t S = n_signals_;
  double* const held = held_;
  unsigned char* const missing = missing_;

  unsigned flags = 0;
  if (std::isfinite(t)) {
    if (have_t_ && std::fabs((t - t_prev_) - ts_) > 0.01 * ts_) flags |= FDI_FLAG_TIME_IRREGULAR;
    t_prev_ = t;
    have_t_ = true;
  } else {
    flags |= FDI_FLAG_TIME_IRREGULAR;
  }

  // 1. signals: keep the last valid value of each.
  bool any_missing;
  if (sample && finite_all(sample, S)) [[likely]] {
    any_missing = false;
    std::size_t s = 0;
    for (; s + 2 <= S; s += 2) *reinterpret_cast<Lane2*>(held + s) = load_split(sample + s);
    if (s < S) held[s] = sample[s];
    if (!missing_none_) {
      for (s = 0; s < S; ++s) missing[s] = 0;
      missing_none_ = true;
    }
  } else {
    any_missing = S > 0;
    for (std::size_t s = 0; s < S; ++s) {
      const double v = sample ? sample[s] : 0.0;
      const bool miss = !sample || !std::isfinite(v);
      missing[s] = miss;
      held[s] = miss ? held[s] : v;
    }
    missing_none_ = !any_missing;
    if (any_missing) flags |= FDI_FLAG_MISSING;
  }

  // 2. every unit's product first: they are independent, and nothing waits on a result before
  // all are issued. With nothing missing the units read the sample in place (it equals the held
  // values then, and the kernels' vector loads need not wait for the stores just made to held).
  const double* const src = any_missing ? held : sample;
  const UnitGroup* const groups = groups_;
  const std::size_t G = n_groups_;
  bool all_finite = true;
  for (std::size_t g = 0; g < G; ++g) all_finite &= groups[g].fn(groups[g].tasks, groups[g].count, src);

  if (all_finite && !any_missing) [[likely]] {
    if (fast_rows_) rows_fast(); else rows_checked<true>();
  } else {
    // Validity of each unit.
    const std::size_t U = n_units_;
    Unit* const units = units_;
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
    rows_checked<false>();
  }

  out_.t = t;
  out_.flags = flags;
  decide(hold_and_latch());
  return out_;
}

// The state pointer is loaded once per call; everything after runs on the state.
const fdi_step_output& Evaluator::step(double t, const double* sample) noexcept { return state_->step(t, sample); }

void Evaluator::reset() noexcept { state_->reset(); }

const fdi_step_output& Evaluator::output() const noexcept { return state_->out_; }

const fdi_design_desc& Evaluator::desc() const noexcept { return *state_->desc_; }

std::size_t Evaluator::rows() const noexcept { return state_->n_rows_; }

std::span<const double> Evaluator::residual(std::size_t g) const noexcept {
  const EvaluatorState& s = *state_;
  if (g >= s.desc_->n_generators) return {};
  return {s.units_[g].r, s.units_[g].p};
}

std::span<const double> Evaluator::change_time() const noexcept { return {state_->change_, state_->n_rows_}; }
std::span<const double> Evaluator::fault_size() const noexcept { return {state_->size_, state_->n_rows_}; }

std::span<const double> Evaluator::fhat(std::size_t o) const noexcept {
  const EvaluatorState& s = *state_;
  if (o >= s.desc_->n_observers) return {};
  const EvaluatorState::Unit& u = s.units_[s.desc_->n_generators + o];
  return {u.r, u.p};
}

struct HostedEvaluator::Storage {
  std::shared_ptr<const CompiledDesign> design;
  std::vector<std::max_align_t> mem;
};

HostedEvaluator::HostedEvaluator(const fdi_design_desc& d) : storage_(std::make_unique<Storage>()) {
  char err[512] = {};
  const std::size_t size = Evaluator::workspace_size(d);
  if (size == 0) {
    fdi_desc_check(&d, err, sizeof err);
    throw std::invalid_argument(std::string("design: ") + err);
  }
  std::vector<std::max_align_t>& mem = storage_->mem;
  mem.resize(size / sizeof(std::max_align_t) + 1);
  int st = 0;
  ev_ = Evaluator::create(d, mem.data(), mem.size() * sizeof(std::max_align_t), &st, err, sizeof err);
  if (!ev_) throw std::invalid_argument(std::string("design: ") + err);
}

namespace {
const fdi_design_desc& desc_of(const std::shared_ptr<const CompiledDesign>& d) {
  if (!d) throw std::invalid_argument("HostedEvaluator: null design");
  return d->desc();
}
}  // namespace

HostedEvaluator::HostedEvaluator(std::shared_ptr<const CompiledDesign> d)
    : HostedEvaluator(desc_of(d)) {
  storage_->design = std::move(d);
}

HostedEvaluator::HostedEvaluator(HostedEvaluator&& o) noexcept
    : storage_(std::move(o.storage_)), ev_(std::exchange(o.ev_, nullptr)) {}

HostedEvaluator& HostedEvaluator::operator=(HostedEvaluator&& o) noexcept {
  storage_ = std::move(o.storage_);
  ev_ = std::exchange(o.ev_, nullptr);
  return *this;
}
HostedEvaluator::~HostedEvaluator() = default;

}  // namespace fdi::runtime

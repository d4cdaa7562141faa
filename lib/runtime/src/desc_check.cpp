// fdi_desc_check: the checks of a flat description, without allocating (a target may run it).
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "fdi_runtime.h"

namespace {

struct Err {
  char* buf;
  std::size_t len;
  int fail(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
};

int Err::fail(const char* fmt, ...) {
  if (buf && len) {
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, len, fmt, ap);
    va_end(ap);
  }
  return FDI_ERR_INVALID_DESIGN;
}

int check_matrix(Err& e, const char* unit, std::size_t u, const char* name, const double* m,
                 std::size_t r, std::size_t c) {
  if (r * c == 0) return 0;
  if (!m) return e.fail("%s[%zu].%s: NULL for a %zu x %zu matrix", unit, u, name, r, c);
  for (std::size_t i = 0; i < r; ++i)
    for (std::size_t j = 0; j < c; ++j)
      if (!std::isfinite(m[i * c + j])) return e.fail("%s[%zu].%s[%zu][%zu]: not a finite number", unit, u, name, i, j);
  return 0;
}

// outputs: the unit's residual entries, 0 for an observer (no fault-signature profile).
int check_eval(Err& e, const char* unit, std::size_t u, const fdi_evaluation_desc& ev, std::size_t outputs,
               std::size_t n_faults) {
  if (ev.profile) {
    if (ev.kind != FDI_EVAL_GLR) return e.fail("%s[%zu].evaluation.profile: only with FDI_EVAL_GLR", unit, u);
    if (!outputs) return e.fail("%s[%zu].evaluation.profile: only a residual generator's GLR has one", unit, u);
    if (ev.profile_fault >= n_faults)
      return e.fail("%s[%zu].evaluation.fault: fault index %zu out of range", unit, u, ev.profile_fault);
    if (ev.profile_shape != FDI_PROFILE_STEP && ev.profile_shape != FDI_PROFILE_RAMP)
      return e.fail("%s[%zu].evaluation.shape: unknown shape %d", unit, u, ev.profile_shape);
    if (ev.window >= 1 && ev.window <= FDI_MAX_EVALUATION_WINDOW) {
      double sum = 0;
      for (std::size_t i = 0; i < ev.window * outputs; ++i) {
        if (!std::isfinite(ev.profile[i]))
          return e.fail("%s[%zu].evaluation.profile[%zu][%zu]: not a finite number", unit, u, i / outputs, i % outputs);
        sum += ev.profile[i] * ev.profile[i];
      }
      if (!(sum > 0)) return e.fail("%s[%zu].evaluation.profile: all zero", unit, u);
    }
  }
  switch (ev.kind) {
    case FDI_EVAL_ABS: return 0;
    case FDI_EVAL_FILTER:
      if (!(std::isfinite(ev.alpha) && ev.alpha >= 0)) return e.fail("%s[%zu].evaluation.alpha: must be finite and >= 0", unit, u);
      if (!(std::isfinite(ev.beta) && ev.beta >= 0)) return e.fail("%s[%zu].evaluation.beta: must be finite and >= 0", unit, u);
      if (!(std::isfinite(ev.gamma) && ev.gamma >= 0)) return e.fail("%s[%zu].evaluation.gamma: must be finite and >= 0", unit, u);
      return 0;
    case FDI_EVAL_CUSUM:
      if (!(std::isfinite(ev.alpha) && ev.alpha > 0)) return e.fail("%s[%zu].evaluation.nu: must be finite and > 0", unit, u);
      return 0;
    case FDI_EVAL_RMS:
    case FDI_EVAL_CHI2:
    case FDI_EVAL_GLR:
      if (ev.window < 1) return e.fail("%s[%zu].evaluation.window: must be >= 1 sample", unit, u);
      if (ev.window > FDI_MAX_EVALUATION_WINDOW)
        return e.fail("%s[%zu].evaluation.window: is %zu samples, more than the limit of %zu", unit, u, ev.window,
                      static_cast<std::size_t>(FDI_MAX_EVALUATION_WINDOW));
      return 0;
    default: return e.fail("%s[%zu].evaluation.kind: unknown kind %d", unit, u, ev.kind);
  }
}

int check_inputs(Err& e, const char* unit, std::size_t u, const std::size_t* idx, std::size_t m,
                 std::size_t n_signals) {
  if (m && !idx) return e.fail("%s[%zu].inputs: NULL index list", unit, u);
  for (std::size_t j = 0; j < m; ++j)
    if (idx[j] >= n_signals) return e.fail("%s[%zu].inputs[%zu]: signal index %zu out of range (%zu signals)", unit, u, j, idx[j], n_signals);
  return 0;
}

// The state-space part a generator and an observer share: inputs, then A, B, C, D.
template <class Unit>
int check_unit(Err& e, const char* unit, std::size_t u, const Unit& x, std::size_t n_signals) {
  if (int rc = check_inputs(e, unit, u, x.input_index, x.n_inputs, n_signals)) return rc;
  if (int rc = check_matrix(e, unit, u, "A", x.A, x.order, x.order)) return rc;
  if (int rc = check_matrix(e, unit, u, "B", x.B, x.order, x.n_inputs)) return rc;
  if (int rc = check_matrix(e, unit, u, "C", x.C, x.n_outputs, x.order)) return rc;
  return check_matrix(e, unit, u, "D", x.D, x.n_outputs, x.n_inputs);
}

}  // namespace

extern "C" int fdi_desc_check(const fdi_design_desc* d, char* err, size_t errlen) {
  Err e{err, errlen};
  if (err && errlen) err[0] = '\0';
  if (!d) return e.fail("(design): NULL description");
  if (!d->format || std::strcmp(d->format, FDI_RUNTIME_FORMAT) != 0)
    return e.fail("format: unsupported format \"%s\" (this runtime reads \"" FDI_RUNTIME_FORMAT "\")", d->format ? d->format : "(null)");
  if (!(std::isfinite(d->sample_time) && d->sample_time > 0)) return e.fail("sample_time: must be finite and > 0 seconds");
  if (d->n_signals && !d->signal_names) return e.fail("signals: NULL name list");
  for (std::size_t i = 0; i < d->n_signals; ++i)
    if (!d->signal_names[i]) return e.fail("signals[%zu]: NULL name", i);
  if (d->n_faults && !d->fault_names) return e.fail("faults: NULL name list");
  for (std::size_t i = 0; i < d->n_faults; ++i)
    if (!d->fault_names[i]) return e.fail("faults[%zu]: NULL name", i);
  if (d->n_generators && !d->generators) return e.fail("residual_generators: NULL list");
  if (d->n_observers && !d->observers) return e.fail("observers: NULL list");
  if (d->n_generators + d->n_observers == 0) return e.fail("residual_generators: no residual generator and no observer");
  static const char* S = "shared_realizations";
  if (d->n_shared && !d->shared) return e.fail("%s: NULL list", S);
  for (std::size_t k = 0; k < d->n_shared; ++k) {
    const fdi_shared_desc& r = d->shared[k];
    if (!r.name) return e.fail("%s[%zu].name: NULL", S, k);
    if (r.n_outputs < 1) return e.fail("%s[%zu].C: no rows", S, k);
    if (int rc = check_unit(e, S, k, r, d->n_signals)) return rc;
  }
  // The generators of shared realization k follow one another, their rows one after another
  // from 0 to the realization's last (the evaluator steps the realization once for all of them).
  std::size_t open = 0, next = 0;  // open: 1 + the realization of the previous generator (0: own)
  static const char* G = "residual_generators";
  for (std::size_t i = 0; i <= d->n_generators; ++i) {
    const std::size_t k = i < d->n_generators ? d->generators[i].realization : 0;
    if (open && k != open) {
      if (next != d->shared[open - 1].n_outputs)
        return e.fail("%s[%zu]: %zu rows, %zu of them used by the generators that refer to it", S, open - 1,
                      d->shared[open - 1].n_outputs, next);
      for (std::size_t j = i; j < d->n_generators; ++j)
        if (d->generators[j].realization == open)
          return e.fail("%s[%zu].realization: the generators of %s[%zu] must follow one another", G, j, S, open - 1);
      open = 0;
    }
    if (i == d->n_generators) break;
    const fdi_generator_desc& g = d->generators[i];
    if (!g.name) return e.fail("%s[%zu].name: NULL", G, i);
    if (g.n_outputs < 1) return e.fail("%s[%zu].C: no rows: a residual generator has at least one output", G, i);
    if (k) {
      if (k > d->n_shared) return e.fail("%s[%zu].realization: no %s[%zu]", G, i, S, k - 1);
      if (k != open) open = k, next = 0;
      if (g.row_first != next) return e.fail("%s[%zu].rows: starts at row %zu, expected %zu", G, i, g.row_first, next);
      if (g.n_outputs > d->shared[k - 1].n_outputs - next)
        return e.fail("%s[%zu].rows: beyond the %zu rows of %s[%zu]", G, i, d->shared[k - 1].n_outputs, S, k - 1);
      if (g.order || g.n_inputs || g.input_index || g.A || g.B || g.C || g.D)
        return e.fail("%s[%zu].realization: a generator of a shared realization has no order, inputs, A, B, C, D", G, i);
      next += g.n_outputs;
    } else if (int rc = check_unit(e, G, i, g, d->n_signals)) {
      return rc;
    }
    if (d->n_faults && !g.signature) return e.fail("%s[%zu].signature: NULL", G, i);
    for (std::size_t j = 0; j < d->n_faults; ++j)
      if (g.signature[j] > 1) return e.fail("%s[%zu].signature[%zu]: a signature bit must be 0 or 1", G, i, j);
    if (int rc = check_eval(e, G, i, g.evaluation, g.n_outputs, d->n_faults)) return rc;
    if (g.has_threshold && !(std::isfinite(g.threshold) && g.threshold >= 0))
      return e.fail("%s[%zu].threshold: must be finite and >= 0", G, i);
  }
  for (std::size_t k = 0; k < d->n_shared; ++k) {
    bool used = false;
    for (std::size_t i = 0; i < d->n_generators && !used; ++i) used = d->generators[i].realization == k + 1;
    if (!used) return e.fail("%s[%zu]: no residual generator refers to it", S, k);
  }
  static const char* O = "observers";
  for (std::size_t i = 0; i < d->n_observers; ++i) {
    const fdi_observer_desc& o = d->observers[i];
    if (!o.name) return e.fail("%s[%zu].name: NULL", O, i);
    if (o.n_outputs < 1) return e.fail("%s[%zu].outputs: no output", O, i);
    if (int rc = check_unit(e, O, i, o, d->n_signals)) return rc;
    if (!o.output_fault) return e.fail("%s[%zu].outputs: NULL fault index list", O, i);
    for (std::size_t j = 0; j < o.n_outputs; ++j)
      if (o.output_fault[j] >= d->n_faults) return e.fail("%s[%zu].outputs[%zu]: fault index %zu out of range", O, i, j, o.output_fault[j]);
    if (int rc = check_eval(e, O, i, o.evaluation, 0, d->n_faults)) return rc;
    if (o.has_threshold) {
      if (!o.thresholds) return e.fail("%s[%zu].threshold: NULL", O, i);
      for (std::size_t j = 0; j < o.n_outputs; ++j)
        if (!(std::isfinite(o.thresholds[j]) && o.thresholds[j] >= 0))
          return e.fail("%s[%zu].threshold[%zu]: must be finite and >= 0", O, i, j);
    }
  }
  if (d->decision_method != FDI_DECISION_EXACT && d->decision_method != FDI_DECISION_HAMMING)
    return e.fail("decision.method: unknown method %d", d->decision_method);
  if (!(std::isfinite(d->hold_time) && d->hold_time >= 0)) return e.fail("decision.hold_time: must be finite and >= 0");
  if (!(std::isfinite(d->isolation_delay) && d->isolation_delay >= 0)) return e.fail("decision.isolation_delay: must be finite and >= 0");
  if (d->hold_time / d->sample_time > 1e9) return e.fail("decision.hold_time: more than 1e9 samples");
  if (d->isolation_delay / d->sample_time > 1e9) return e.fail("decision.isolation_delay: more than 1e9 samples");
  if (d->n_generators + d->n_observers + d->n_shared > 0xffffffffu) return e.fail("residual_generators: too many units");
  return 0;
}

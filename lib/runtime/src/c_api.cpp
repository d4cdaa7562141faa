// The C ABI of fdi_runtime.h over the C++ classes (Evaluator; ArrUnit for fdi_arr_*).
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>

#include "fdi/runtime/arr_unit.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/load_design.h"
#include "fdi_runtime.h"

static_assert(fdi::runtime::kMaxEvaluationWindow == FDI_MAX_EVALUATION_WINDOW, "one window limit for the document and the C ABI");

using fdi::runtime::CompiledDesign;
using fdi::runtime::Evaluator;

struct fdi_design {
  std::unique_ptr<CompiledDesign> compiled;
};

struct fdi_arr_design {
  std::unique_ptr<fdi::runtime::CompiledArr> compiled;
};

namespace {

void put(char* err, size_t len, const char* msg) {
  if (err && len) std::snprintf(err, len, "%s", msg);
}

// A loaded handle (fdi_design, fdi_arr_design) from what f() returns, or nullptr with the message
// in err; `arg` NULL is the error "<what>: NULL".
template <typename Handle, typename F>
Handle* guarded(const void* arg, const char* what, F&& f, char* err, size_t errlen) {
  if (!arg) {
    if (err && errlen) std::snprintf(err, errlen, "%s: NULL", what);  // nothing that throws
    return nullptr;
  }
  try {
    auto* d = new Handle{f()};
    put(err, errlen, "");
    return d;
  } catch (const std::exception& e) {
    put(err, errlen, e.what());
  } catch (...) {
    put(err, errlen, "unknown error");
  }
  return nullptr;
}

template <typename F>
fdi_design* load_units(const void* arg, const char* what, F&& read, char* err, size_t errlen) {
  return guarded<fdi_design>(arg, what, [&] { return fdi::runtime::compile(read()); }, err, errlen);
}

template <typename F>
fdi_arr_design* load_arr_section(const void* arg, const char* what, F&& read, char* err, size_t errlen) {
  return guarded<fdi_arr_design>(arg, what, [&] { return std::make_unique<fdi::runtime::CompiledArr>(read()); }, err, errlen);
}

Evaluator* impl(fdi_evaluator* ev) { return reinterpret_cast<Evaluator*>(ev); }
const Evaluator* impl(const fdi_evaluator* ev) { return reinterpret_cast<const Evaluator*>(ev); }
fdi::runtime::ArrUnit* arr_impl(fdi_arr_unit* u) { return reinterpret_cast<fdi::runtime::ArrUnit*>(u); }

}  // namespace

extern "C" {

fdi_design* fdi_design_load(const char* path, char* err, size_t errlen) {
  return load_units(path, "path", [&] { return fdi::runtime::load_design(path); }, err, errlen);
}

fdi_design* fdi_design_parse(const char* text, size_t length, char* err, size_t errlen) {
  return load_units(text, "json_text", [&] { return fdi::runtime::parse_design(std::string_view(text, length)); }, err, errlen);
}

void fdi_design_free(fdi_design* design) { delete design; }

const fdi_design_desc* fdi_design_get_desc(const fdi_design* design) {
  return design ? &design->compiled->desc() : nullptr;
}

size_t fdi_workspace_size(const fdi_design_desc* desc) {
  return desc ? Evaluator::workspace_size(*desc) : 0;
}

int fdi_init(fdi_evaluator** ev, const fdi_design_desc* desc, void* mem, size_t size) {
  if (!ev || !desc) return FDI_ERR_ARGUMENT;
  int st = FDI_OK;
  Evaluator* e = Evaluator::create(*desc, mem, size, &st);
  *ev = reinterpret_cast<fdi_evaluator*>(e);
  return st;
}

int fdi_step(fdi_evaluator* ev, double t, const double* sample, fdi_step_output* out) {
  if (!ev) return FDI_ERR_ARGUMENT;
  const fdi_step_output& o = impl(ev)->step(t, sample);
  if (out) *out = o;
  return FDI_OK;
}

void fdi_reset(fdi_evaluator* ev) {
  if (ev) impl(ev)->reset();
}

const fdi_step_output* fdi_last_output(const fdi_evaluator* ev) { return ev ? &impl(ev)->output() : nullptr; }

const double* fdi_change_time(const fdi_evaluator* ev) { return ev ? impl(ev)->change_time().data() : nullptr; }
const double* fdi_fault_size(const fdi_evaluator* ev) { return ev ? impl(ev)->fault_size().data() : nullptr; }

size_t fdi_signal_count(const fdi_design_desc* d) { return d ? d->n_signals : 0; }

const char* fdi_signal_name(const fdi_design_desc* d, size_t i) {
  return (d && i < d->n_signals) ? d->signal_names[i] : nullptr;
}

size_t fdi_signal_index(const fdi_design_desc* d, const char* name) {
  if (d && name)
    for (size_t i = 0; i < d->n_signals; ++i)
      if (std::strcmp(d->signal_names[i], name) == 0) return i;
  return static_cast<size_t>(-1);
}

size_t fdi_fault_count(const fdi_design_desc* d) { return d ? d->n_faults : 0; }

const char* fdi_fault_name(const fdi_design_desc* d, size_t i) {
  return (d && i < d->n_faults) ? d->fault_names[i] : nullptr;
}

size_t fdi_row_count(const fdi_design_desc* d) {
  if (!d) return 0;
  size_t n = d->n_generators;
  for (size_t i = 0; i < d->n_observers; ++i) n += d->observers[i].n_outputs;
  return n;
}

const char* fdi_row_name(const fdi_design_desc* d, size_t h, char* buf, size_t buflen) {
  if (!d || !buf || !buflen) return nullptr;
  buf[0] = '\0';
  if (h < d->n_generators) {
    std::snprintf(buf, buflen, "%s", d->generators[h].name);
    return buf;
  }
  h -= d->n_generators;
  for (size_t i = 0; i < d->n_observers; ++i) {
    const fdi_observer_desc& o = d->observers[i];
    if (h < o.n_outputs) {
      std::snprintf(buf, buflen, "%s.%s", o.name, d->fault_names[o.output_fault[h]]);
      return buf;
    }
    h -= o.n_outputs;
  }
  return nullptr;
}

// ---- analytical redundancy relations (the "arr" section) ----

fdi_arr_design* fdi_arr_load(const char* path, char* err, size_t errlen) {
  return load_arr_section(path, "path", [&] { return fdi::runtime::load_arr(path); }, err, errlen);
}

fdi_arr_design* fdi_arr_parse(const char* text, size_t length, char* err, size_t errlen) {
  return load_arr_section(text, "json_text", [&] { return fdi::runtime::parse_arr(std::string_view(text, length)); }, err, errlen);
}

fdi_arr_design* fdi_arr_from_desc(const fdi_arr_desc* desc, char* err, size_t errlen) {
  return load_arr_section(desc, "desc", [&] { return fdi::runtime::arr_from_desc(*desc); }, err, errlen);
}

const fdi_arr_desc* fdi_arr_get_desc(const fdi_arr_design* d) { return d ? &d->compiled->desc() : nullptr; }

void fdi_arr_free(fdi_arr_design* design) { delete design; }

size_t fdi_arr_workspace_size(const fdi_arr_design* d) {
  return d ? fdi::runtime::ArrUnit::workspace_size(d->compiled->design()) : 0;
}

int fdi_arr_init(fdi_arr_unit** unit, const fdi_arr_design* d, void* mem, size_t size) {
  if (!unit || !d) return FDI_ERR_ARGUMENT;
  fdi::runtime::ArrUnit* u = fdi::runtime::ArrUnit::create(d->compiled->design(), mem, size);
  *unit = reinterpret_cast<fdi_arr_unit*>(u);
  return u ? FDI_OK : FDI_ERR_MEMORY;  // the design validated when it was loaded
}

int fdi_arr_step(fdi_arr_unit* unit, double t, const double* sample, fdi_arr_output* out) {
  if (!unit) return FDI_ERR_ARGUMENT;
  const fdi::runtime::ArrOutput& o = arr_impl(unit)->step(t, sample);
  if (out)
    *out = fdi_arr_output{.t = o.t, .n_relations = o.relations, .r = o.r, .a = o.a, .alarm = o.alarm, .n_rows = o.rows,
                          .min_detectable = o.min_detectable, .candidate = o.candidate, .valid = o.valid,
                          .missing = o.missing, .detected = o.detected, .isolated = o.isolated, .events = o.events};
  return FDI_OK;
}

void fdi_arr_reset(fdi_arr_unit* unit) {
  if (unit) arr_impl(unit)->reset();
}

size_t fdi_arr_signal_count(const fdi_arr_design* d) { return d ? d->compiled->design().layout.size() : 0; }
const char* fdi_arr_signal_name(const fdi_arr_design* d, size_t i) {
  return (d && i < d->compiled->design().layout.size()) ? d->compiled->design().layout[i].c_str() : nullptr;
}
size_t fdi_arr_relation_count(const fdi_arr_design* d) { return d ? d->compiled->design().relations.size() : 0; }
const char* fdi_arr_relation_name(const fdi_arr_design* d, size_t j) {
  return (d && j < d->compiled->design().relations.size()) ? d->compiled->design().relations[j].name.c_str() : nullptr;
}
size_t fdi_arr_row_count(const fdi_arr_design* d) { return d ? d->compiled->design().faults.size() : 0; }
const char* fdi_arr_row_name(const fdi_arr_design* d, size_t i) {
  return (d && i < d->compiled->design().faults.size()) ? d->compiled->design().faults[i].c_str() : nullptr;
}

}  // extern "C"

#include "fdi/export/design_file.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <set>
#include <stdexcept>

#include "fdi/analysis/poles.h"
#include "fdi/analysis/standardize.h"
#include "fdi/core/atomic_file.h"
#include "fdi/core/input_error.h"
#include "fdi/core/status.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/model_file.h"
#include "fdi/runtime/load_design.h"
#include "fdi/runtime/write_design.h"
#include "fdi/version.h"

namespace fdi {
namespace {

// ---- the engine's spec as the runtime's document ---------------------------------------------

runtime::Matrix to_rows(const Matrix& m) {
  runtime::Matrix r(static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols()));
  for (Index i = 0; i < m.rows(); ++i)
    for (Index j = 0; j < m.cols(); ++j) r(static_cast<std::size_t>(i), static_cast<std::size_t>(j)) = m(i, j);
  return r;
}

Matrix from_rows(const runtime::Matrix& r) {
  Matrix m(static_cast<Index>(r.rows), static_cast<Index>(r.cols));
  for (std::size_t i = 0; i < r.rows; ++i)
    for (std::size_t j = 0; j < r.cols; ++j) m(static_cast<Index>(i), static_cast<Index>(j)) = r(i, j);
  return m;
}

runtime::Norms converted(const std::map<std::string, double>& n) { return runtime::Norms(n.begin(), n.end()); }
std::map<std::string, double> converted(const runtime::Norms& n) { return std::map<std::string, double>(n.begin(), n.end()); }

template <typename T>
std::vector<std::uint8_t> to_bits(const std::vector<T>& v) { return std::vector<std::uint8_t>(v.begin(), v.end()); }
std::vector<int> from_bits(const std::vector<std::uint8_t>& v) { return std::vector<int>(v.begin(), v.end()); }

// The decision from one side's type to the other's (they differ in the method's enum and the
// isolation matrix's element type).
template <class To, class From>
To converted_decision(const From& dec) {
  using ToMethod = decltype(To::method);
  To t;
  t.method = dec.method == decltype(dec.method)::exact ? ToMethod::exact : ToMethod::hamming;
  t.hold_time = dec.hold_time;
  t.latch = dec.latch;
  t.isolation_delay = dec.isolation_delay;
  for (const auto& r : dec.isolation_matrix) t.isolation_matrix.emplace_back(r.begin(), r.end());
  t.isolability_classes = dec.isolability_classes;
  return t;
}

runtime::Evaluation converted(const ResidualEvaluation& e) {
  runtime::Evaluation r{e.kind, e.alpha, e.beta, e.gamma, e.window, e.nu};
  if (e.profile.size()) r.profile = to_rows(e.profile), r.fault = e.fault, r.shape = e.shape;
  return r;
}
ResidualEvaluation converted(const runtime::Evaluation& e) {
  ResidualEvaluation r{e.kind, e.alpha, e.beta, e.gamma, e.window, e.nu};
  if (e.profile.rows) r.profile = from_rows(e.profile), r.fault = e.fault, r.shape = e.shape;
  return r;
}

// The fields a residual generator has on both sides, from one side's type to the other's.
template <class To, class From>
void copy_generator_fields(To& t, const From& f) {
  t.evaluation = converted(f.evaluation);
  t.threshold = f.threshold;
  t.gamma_robustness = f.gamma_robustness;
  t.norms = converted(f.norms);
  t.extra_json = f.extra_json;
}

std::string now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

// A unit's domain and sample time as written: "discrete" at its ts, or "continuous" with ts null.
template <typename Unit>
void set_unit(Unit& u, const StateSpace& s) {
  u.domain = s.is_discrete() ? "discrete" : "continuous";
  if (s.is_discrete()) u.ts = s.ts();
  u.inputs = s.input_names();
  u.A = to_rows(s.A());
  u.B = to_rows(s.B());
  u.C = to_rows(s.C());
  u.D = to_rows(s.D());
}

runtime::Design to_document(const DesignSpec& d) {
  runtime::Design doc;
  const Provenance& p = d.provenance;
  runtime::Provenance pv;
  pv.tool = p.tool.empty() ? std::string("fdi") : p.tool;
  pv.version = p.version.empty() ? std::string(FDI_VERSION) : p.version;
  pv.created = p.created.empty() ? now_iso8601() : p.created;
  pv.model_file = d.model.file;
  pv.model_sha256 = d.model.sha256;
  pv.command = p.command;
  if (p.solver) {
    const SolverInfo& s = *p.solver;
    pv.solver = runtime::SolverRecord{s.name, s.status, s.message, s.gamma, s.iterations, {}};
  }
  pv.norms = converted(p.norms);
  pv.notes = p.notes;
  pv.extra_json = p.extra_json;
  doc.provenance = std::move(pv);

  doc.model_name = d.model.name;
  doc.model_domain = d.model.domain == Domain::discrete ? "discrete" : "continuous";
  if (d.model.domain == Domain::discrete) doc.model_ts = d.model.ts;
  doc.model_file = d.model.file;
  doc.model_sha256 = d.model.sha256;
  for (const auto& s : d.outputs) doc.outputs.push_back({s.name, s.unit});
  for (const auto& s : d.controls) doc.controls.push_back({s.name, s.unit});
  doc.faults = d.faults;
  if (d.sample_time > 0) doc.sample_time = d.sample_time;
  doc.discretization = {d.discretization.method, d.discretization.prewarp, d.discretization.from_ts};

  for (const auto& sh : d.shared_realizations) {
    runtime::SharedRealization r;
    r.name = sh.name;
    r.order = static_cast<std::size_t>(sh.system.order());
    set_unit(r, sh.system);
    doc.shared_realizations.push_back(std::move(r));
  }
  for (const auto& g : d.generators) {
    runtime::ResidualGenerator r;
    r.name = g.name;
    r.signature = to_bits(g.signature);
    if (g.realization) {  // rows of a shared realization: no matrices of its own
      r.realization = *g.realization;
      r.row_first = g.row_first;
      r.row_count = static_cast<std::size_t>(g.system.num_outputs());
      r.domain = g.system.is_discrete() ? "discrete" : "continuous";
      if (g.system.is_discrete()) r.ts = g.system.ts();
    } else {
      r.order = static_cast<std::size_t>(g.system.order());
      set_unit(r, g.system);
    }
    copy_generator_fields(r, g);
    doc.generators.push_back(std::move(r));
  }
  for (const auto& ob : d.observers) {
    runtime::Observer o;
    o.name = ob.name;
    set_unit(o, ob.system);
    o.outputs = ob.faults.empty() ? ob.system.output_names() : ob.faults;
    o.evaluation = converted(ob.evaluation);
    o.thresholds = ob.thresholds;
    if (ob.thresholds.size() == 1) {  // one value for every output
      o.thresholds.assign(o.outputs.size(), ob.thresholds[0]);
      o.one_threshold = true;
    }
    o.gamma = ob.gamma;
    o.norms = converted(ob.norms);
    o.extra_json = ob.extra_json;
    doc.observers.push_back(std::move(o));
  }
  doc.decision = converted_decision<runtime::Decision>(d.decision);
  doc.estimation = d.estimation;
  doc.arr = d.arr;
  doc.extra_json = d.extra_json;
  return doc;
}

// ---- validation of a spec (API misuse) -------------------------------------------------------

[[noreturn]] void misuse(const std::string& key, const std::string& problem) {
  throw std::invalid_argument("design: " + key + ": " + problem);
}

bool all_finite(const Matrix& m) { return m.size() == 0 || m.allFinite(); }

void check_unit(const StateSpace& s, const std::string& key) {
  for (const char* n : {"A", "E", "B", "C", "D"}) {
    const Matrix& m = n[0] == 'A' ? s.A() : n[0] == 'E' ? s.E() : n[0] == 'B' ? s.B() : n[0] == 'C' ? s.C() : s.D();
    if (!all_finite(m)) misuse(key + "." + n, "has a non-finite entry");
  }
  if (s.num_outputs() < 1) misuse(key, "has no output");
  std::set<std::string> seen;
  for (const auto& in : s.inputs()) {
    if (in.name.empty()) misuse(key + ".inputs", "an input has no name");
    if (!seen.insert(in.name).second) misuse(key + ".inputs", "\"" + in.name + "\" appears twice");
  }
}

void check_evaluation(const ResidualEvaluation& e, const std::string& key) {
  if ((e.kind == EvaluationKind::rms || e.kind == EvaluationKind::chi2 || e.kind == EvaluationKind::glr) && e.window < 1)
    misuse(key + ".window", "must be >= 1");
  if (e.kind == EvaluationKind::cusum && !(e.nu > 0 && std::isfinite(e.nu))) misuse(key + ".nu", "must be finite and > 0");
  if (e.profile.size() && (e.kind != EvaluationKind::glr || static_cast<std::size_t>(e.profile.rows()) != e.window))
    misuse(key + ".profile", "a fault-signature profile is window x outputs, of a glr evaluation");
  if (e.kind == EvaluationKind::filter)
    for (double v : {e.alpha, e.beta, e.gamma})
      if (!(v >= 0) || !std::isfinite(v)) misuse(key, "alpha, beta and gamma must be finite and >= 0");
}

}  // namespace

DesignModelInfo model_info(const Model& model) {
  DesignModelInfo m;
  m.name = model.name();
  m.domain = model.domain();
  m.ts = model.ts();
  m.file = model.source();
  m.sha256 = model.sha256();
  return m;
}

std::vector<std::string> decision_row_names(const DesignSpec& spec) {
  std::vector<std::string> rows;
  for (const auto& g : spec.generators) rows.push_back(g.name);
  for (const auto& o : spec.observers) {
    const auto f = o.faults.empty() ? o.system.output_names() : o.faults;
    for (const auto& n : f) rows.push_back(o.name + "." + n);
  }
  return rows;
}

void validate_design(const DesignSpec& d) {
  std::set<std::string> faults;
  for (std::size_t i = 0; i < d.faults.size(); ++i) {
    if (d.faults[i].empty()) misuse("faults[" + std::to_string(i) + "]", "empty name");
    if (!faults.insert(d.faults[i]).second) misuse("faults", "\"" + d.faults[i] + "\" appears twice");
  }
  std::set<std::string> signals;
  for (const Signals* s : {&d.outputs, &d.controls})
    for (const auto& x : *s) {
      if (x.name.empty()) misuse("signals", "a signal has no name");
      if (!signals.insert(x.name).second) misuse("signals", "\"" + x.name + "\" appears twice");
    }
  const bool free_signals = d.outputs.empty() && d.controls.empty();
  std::set<std::string> units;
  auto check_inputs = [&](const StateSpace& s, const std::string& key) {
    if (free_signals) return;
    for (const auto& in : s.inputs())
      if (!signals.count(in.name))
        misuse(key + ".inputs", "\"" + in.name + "\" is not among the design's outputs or controls");
  };
  for (std::size_t i = 0; i < d.generators.size(); ++i) {
    const auto& g = d.generators[i];
    const std::string key = "generators[" + std::to_string(i) + "]";
    if (g.name.empty()) misuse(key + ".name", "empty");
    if (!units.insert(g.name).second) misuse(key + ".name", "\"" + g.name + "\" is used twice");
    if (g.signature.size() != d.faults.size())
      misuse(key + ".signature", std::to_string(g.signature.size()) + " bits for " +
                                     std::to_string(d.faults.size()) + " faults");
    for (int b : g.signature)
      if (b != 0 && b != 1) misuse(key + ".signature", "bits must be 0 or 1");
    check_unit(g.system, key + ".system");
    check_inputs(g.system, key + ".system");
    if (g.realization) {
      if (*g.realization >= d.shared_realizations.size())
        misuse(key + ".realization", "no shared_realizations[" + std::to_string(*g.realization) + "]");
      const StateSpace& sh = d.shared_realizations[*g.realization].system;
      if (g.row_first + static_cast<std::size_t>(g.system.num_outputs()) > static_cast<std::size_t>(sh.num_outputs()))
        misuse(key + ".row_first", "its rows go beyond the shared realization's " + std::to_string(sh.num_outputs()));
      if (!same_domain(g.system, sh)) misuse(key + ".realization", "not in the domain of its shared realization");
    }
    check_evaluation(g.evaluation, key + ".evaluation");
    if (g.threshold && (!(*g.threshold >= 0) || !std::isfinite(*g.threshold)))
      misuse(key + ".threshold", "must be finite and >= 0");
  }
  for (std::size_t i = 0; i < d.shared_realizations.size(); ++i) {
    const std::string key = "shared_realizations[" + std::to_string(i) + "]";
    if (d.shared_realizations[i].name.empty()) misuse(key + ".name", "empty");
    check_unit(d.shared_realizations[i].system, key + ".system");
    check_inputs(d.shared_realizations[i].system, key + ".system");
  }
  for (std::size_t i = 0; i < d.observers.size(); ++i) {
    const auto& o = d.observers[i];
    const std::string key = "observers[" + std::to_string(i) + "]";
    if (o.name.empty()) misuse(key + ".name", "empty");
    if (!units.insert(o.name).second) misuse(key + ".name", "\"" + o.name + "\" is used twice");
    check_unit(o.system, key + ".system");
    check_inputs(o.system, key + ".system");
    const auto f = o.faults.empty() ? o.system.output_names() : o.faults;
    if (static_cast<Index>(f.size()) != o.system.num_outputs())
      misuse(key + ".faults", std::to_string(f.size()) + " names for " +
                                  std::to_string(o.system.num_outputs()) + " outputs");
    for (const auto& n : f)
      if (!faults.count(n)) misuse(key + ".faults", "\"" + n + "\" is not among the faults");
    check_evaluation(o.evaluation, key + ".evaluation");
    if (o.thresholds.size() > 1 && static_cast<Index>(o.thresholds.size()) != o.system.num_outputs())
      misuse(key + ".thresholds", "give none, one, or one per output");
    for (double t : o.thresholds)
      if (!(t >= 0) || !std::isfinite(t)) misuse(key + ".thresholds", "must be finite and >= 0");
  }
  const auto& dec = d.decision;
  if (!(dec.hold_time >= 0) || !std::isfinite(dec.hold_time)) misuse("decision.hold_time", "must be >= 0");
  if (!(dec.isolation_delay >= 0) || !std::isfinite(dec.isolation_delay))
    misuse("decision.isolation_delay", "must be >= 0");
  if (!dec.isolation_matrix.empty()) {
    if (dec.isolation_matrix.size() != d.faults.size())
      misuse("decision.isolation_matrix", "must be faults x faults");
    for (const auto& r : dec.isolation_matrix) {
      if (r.size() != d.faults.size()) misuse("decision.isolation_matrix", "must be faults x faults");
      for (int b : r)
        if (b != 0 && b != 1) misuse("decision.isolation_matrix", "entries must be 0 or 1");
    }
  }
  for (const auto& c : dec.isolability_classes)
    for (const auto& n : c)
      if (!faults.count(n)) misuse("decision.isolability_classes", "\"" + n + "\" is not among the faults");
  if (d.sample_time < 0 || !std::isfinite(d.sample_time)) misuse("sample_time", "must be >= 0");
}

// ---- discretization ----------------------------------------------------------------------------

namespace {

// Drops the inputs whose columns of B and D are exactly zero.
StateSpace drop_unused(const StateSpace& s) {
  std::vector<Index> keep;
  for (Index j = 0; j < s.num_inputs(); ++j) {
    const bool zero = (s.order() == 0 || s.B().col(j).isZero(0.0)) &&
                      (s.num_outputs() == 0 || s.D().col(j).isZero(0.0));
    if (!zero) keep.push_back(j);
  }
  if (static_cast<Index>(keep.size()) == s.num_inputs()) return s;
  std::vector<Index> outs(static_cast<std::size_t>(s.num_outputs()));
  for (Index i = 0; i < s.num_outputs(); ++i) outs[static_cast<std::size_t>(i)] = i;
  return s.subsystem(outs, keep);
}

StateSpace standard(const StateSpace& s, const std::string& key) {
  if (!s.is_descriptor()) return s;
  const Standardized st = standardize(s);
  if (!usable(st.status)) throw NumericalError("design: " + key + ": " + st.message);
  return st.system;
}

// A stable continuous unit whose discretization is not (a pole at |z| >= 1): the sample time is
// below the resolution of its poles, exp(lambda ts) or (1 + lambda ts / 2) / (1 - lambda ts / 2)
// rounds to the unit circle when |lambda| ts < eps (e.g. --ts 1e-300). Refused rather than written
// as a marginally stable generator that the runtime would run without decay.
void refuse_lost_stability(const StateSpace& continuous, const StateSpace& discrete, const std::string& key) {
  if (continuous.order() == 0 || !is_stable(continuous)) return;
  const Poles p = poles(discrete);
  double radius = 0.0;
  for (Index i = 0; i < p.finite.size(); ++i) radius = std::max(radius, std::abs(p.finite(i)));
  if (!usable(p.status) || radius < 1.0) return;  // a failed eigenvalue solve decides nothing here
  char b[160];
  std::snprintf(b, sizeof b, "sample time %.17g s: the stable unit discretizes to a pole at |z| = %.17g", discrete.ts(), radius);
  throw std::invalid_argument("design: " + key + ": " + b +
                              " (|lambda| ts below the rounding level of 1: give a larger sample time)");
}

}  // namespace

DesignSpec discretize_design(const DesignSpec& spec, const ExportOptions& opt) {
  validate_design(spec);
  if (opt.ts < 0 || !std::isfinite(opt.ts)) throw std::invalid_argument("ExportOptions::ts: must be >= 0");
  DesignSpec d = spec;
  // The units, with their keys for messages.
  std::vector<std::pair<StateSpace*, std::string>> units;
  for (std::size_t i = 0; i < d.generators.size(); ++i)
    units.emplace_back(&d.generators[i].system, "generators[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < d.shared_realizations.size(); ++i)
    units.emplace_back(&d.shared_realizations[i].system, "shared_realizations[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < d.observers.size(); ++i) {
    auto& o = d.observers[i];
    if (o.faults.empty()) o.faults = o.system.output_names();
    units.emplace_back(&o.system, "observers[" + std::to_string(i) + "]");
  }

  double ts = opt.ts > 0 ? opt.ts : spec.sample_time;
  bool any_continuous = false;
  for (auto& [s, key] : units) {
    if (!s->is_discrete()) any_continuous = true;
    else if (!(ts > 0)) ts = s->ts();
  }
  const auto same_ts = [](double a, double b) { return tol::same_sample_time(a, b); };

  bool any_converted = false, any_discrete_kept = false;
  std::optional<double> from_ts;
  for (auto& [s, key] : units) {
    StateSpace u = opt.drop_unused_inputs ? drop_unused(standard(*s, key)) : standard(*s, key);
    if (!u.is_discrete()) {
      if (ts > 0) {
        const StateSpace continuous = u;
        u = c2d(u, ts, opt.discretization);
        refuse_lost_stability(continuous, u, key);
        any_converted = true;
      }
    } else if (!same_ts(u.ts(), ts)) {
      if (!opt.resample)
        throw std::invalid_argument("design: " + key + ": discrete at ts = " + std::to_string(u.ts()) +
                                    ", the design's sample time is " + std::to_string(ts) +
                                    " (ExportOptions::resample converts it)");
      from_ts = u.ts();
      u = c2d(d2c(u, opt.discretization), ts, opt.discretization);
      any_converted = true;
    } else {
      any_discrete_kept = true;
    }
    *s = std::move(u);
  }
  if (any_continuous && !(ts > 0) && any_discrete_kept)
    throw std::invalid_argument("design: continuous and discrete units need a sample time (ExportOptions::ts)");

  d.sample_time = ts > 0 ? ts : 0.0;
  if (any_converted) {
    d.discretization.method = std::string(to_string(opt.discretization.method));
    d.discretization.prewarp.reset();
    if (opt.discretization.method == Discretization::tustin && opt.discretization.prewarp > 0)
      d.discretization.prewarp = opt.discretization.prewarp;
    d.discretization.from_ts = from_ts;
  } else if (!(ts > 0)) {
    d.discretization = DiscretizationRecord{};  // a continuous design, not discretized
  }  // else: every unit was discrete already; keep the record of how (a design read back)

  // The signals: those given (in their order), restricted to what the units read; or all the
  // units' inputs in order of first appearance.
  std::vector<std::string> read;
  std::map<std::string, Signal> first;
  for (auto& [s, key] : units)
    for (const auto& in : s->inputs())
      if (!first.count(in.name)) {
        first[in.name] = in;
        read.push_back(in.name);
      }
  const auto is_read = [&](const Signal& x) { return first.count(x.name) > 0; };
  if (spec.outputs.empty() && spec.controls.empty()) {
    d.outputs.clear();
    d.controls.clear();
    for (const auto& n : read) {
      Signal s = first[n];
      (s.group == "u" ? d.controls : d.outputs).push_back(Signal{s.name, s.group == "u" ? "u" : "y", s.unit});
    }
  } else if (opt.drop_unused_inputs) {
    d.outputs.erase(std::remove_if(d.outputs.begin(), d.outputs.end(), [&](const Signal& x) { return !is_read(x); }),
                    d.outputs.end());
    d.controls.erase(std::remove_if(d.controls.begin(), d.controls.end(), [&](const Signal& x) { return !is_read(x); }),
                     d.controls.end());
  }
  return d;
}

runtime::Design design_document(const DesignSpec& spec, const ExportOptions& options) {
  return to_document(discretize_design(spec, options));
}

std::string design_json(const DesignSpec& spec, const ExportOptions& options) {
  return runtime::to_json(design_document(spec, options));
}

void write_design(const DesignSpec& spec, const std::string& path, const ExportOptions& options) {
  write_text_atomic(path, design_json(spec, options));
}

// ---- reading: the runtime's parser, then the document as a spec ------------------------------

namespace {

// A unit's matrices and sample time as a StateSpace with the named inputs (their group and unit
// from the document's signals).
template <typename Unit>
StateSpace unit_system(const Unit& u, const DesignSpec& d) {
  const double t = u.domain == "discrete" ? (u.ts ? *u.ts : d.sample_time) : 0.0;
  StateSpace s(from_rows(u.A), from_rows(u.B), from_rows(u.C), from_rows(u.D), t);
  Signals in;
  for (const auto& nm : u.inputs) {
    auto find = [&](const Signals& sig) -> const Signal* {
      for (const auto& x : sig)
        if (x.name == nm) return &x;
      return nullptr;
    };
    const Signal* y = find(d.outputs);
    const Signal* c = y ? nullptr : find(d.controls);
    in.push_back(y ? *y : c ? *c : Signal{nm, "y", ""});
  }
  s.set_inputs(std::move(in));
  return s;
}

}  // namespace

DesignSpec design_spec(const runtime::Design& doc) {
  DesignSpec d;
  d.model.name = doc.model_name;
  d.model.domain = doc.model_domain == "discrete" ? Domain::discrete : Domain::continuous;
  if (doc.model_ts) d.model.ts = *doc.model_ts;
  if (doc.provenance) {
    const runtime::Provenance& p = *doc.provenance;
    Provenance& pv = d.provenance;
    if (!p.tool.empty()) pv.tool = p.tool;
    pv.version = p.version;
    pv.created = p.created;
    pv.command = p.command;
    d.model.file = p.model_file;
    d.model.sha256 = p.model_sha256;
    if (p.solver) pv.solver = SolverInfo{p.solver->name, p.solver->status, p.solver->message, p.solver->gamma, p.solver->iterations};
    pv.norms = converted(p.norms);
    pv.notes = p.notes;
    pv.extra_json = p.extra_json;
  }
  if (!doc.model_file.empty()) d.model.file = doc.model_file;
  if (!doc.model_sha256.empty()) d.model.sha256 = doc.model_sha256;
  for (const auto& s : doc.outputs) d.outputs.push_back({s.name, "y", s.unit});
  for (const auto& s : doc.controls) d.controls.push_back({s.name, "u", s.unit});
  d.faults = doc.faults;
  d.sample_time = doc.sample_time ? *doc.sample_time : 0.0;
  d.discretization = {doc.discretization.method, doc.discretization.prewarp, doc.discretization.from_ts};

  for (const auto& r : doc.shared_realizations) d.shared_realizations.push_back({r.name, unit_system(r, d)});
  for (const auto& r : doc.generators) {
    ResidualGeneratorSpec g;
    g.name = r.name;
    g.signature = from_bits(r.signature);
    if (r.realization) {  // its rows of the shared realization, as a system of its own
      const StateSpace& s = d.shared_realizations.at(*r.realization).system;
      std::vector<Index> rows, cols;
      for (std::size_t k = 0; k < r.row_count; ++k) rows.push_back(static_cast<Index>(r.row_first + k));
      for (Index j = 0; j < s.num_inputs(); ++j) cols.push_back(j);
      g.system = s.subsystem(rows, cols);
      g.realization = r.realization;
      g.row_first = r.row_first;
    } else {
      g.system = unit_system(r, d);
    }
    const std::size_t p = r.outputs();
    Signals outs;
    for (std::size_t k = 0; k < p; ++k) outs.push_back({p == 1 ? g.name : g.name + "[" + std::to_string(k) + "]", "r", ""});
    g.system.set_outputs(outs);
    copy_generator_fields(g, r);
    d.generators.push_back(std::move(g));
  }
  for (const auto& o : doc.observers) {
    ObserverSpec ob;
    ob.name = o.name;
    ob.faults = o.outputs;
    ob.system = unit_system(o, d);
    Signals outs;
    for (const auto& f : ob.faults) outs.push_back({f, "f", ""});
    ob.system.set_outputs(outs);
    ob.evaluation = converted(o.evaluation);
    if (o.one_threshold && !o.thresholds.empty()) ob.thresholds = {o.thresholds[0]};
    else ob.thresholds = o.thresholds;
    ob.gamma = o.gamma;
    ob.norms = converted(o.norms);
    ob.extra_json = o.extra_json;
    d.observers.push_back(std::move(ob));
  }
  d.decision = converted_decision<DecisionSpec>(doc.decision);
  d.estimation = doc.estimation;
  d.arr = doc.arr;
  d.extra_json = doc.extra_json;
  return d;
}

DesignSpec parse_design_json(std::string_view text, const std::string& file_label) {
  try {
    return design_spec(runtime::parse_design_document(text, file_label));
  } catch (const runtime::DesignError& e) {
    throw InputError(e.file().empty() ? file_label : e.file(), e.key(), e.problem());
  }
}

DesignSpec read_design(const std::string& path) {
  try {
    return design_spec(runtime::load_design_document(path));
  } catch (const runtime::DesignError& e) {
    throw InputError(e.file().empty() ? path : e.file(), e.key(), e.problem());
  }
}

}  // namespace fdi

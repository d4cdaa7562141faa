#include "fdi/runtime/compiled_design.h"

#include <algorithm>
#include <cstring>

namespace fdi::runtime {
namespace {

std::size_t index_of(const std::vector<std::string>& names, const std::string& n) {
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
}

const double* ptr(const Matrix& m) { return m.data.empty() ? nullptr : m.data.data(); }

// faults: the design's (the index of a fault-signature GLR's fault).
fdi_evaluation_desc eval_desc(const Evaluation& e, const std::vector<std::string>& faults) {
  fdi_evaluation_desc d{};
  d.kind = e.kind == EvaluationKind::abs      ? FDI_EVAL_ABS
           : e.kind == EvaluationKind::filter ? FDI_EVAL_FILTER
           : e.kind == EvaluationKind::chi2   ? FDI_EVAL_CHI2
           : e.kind == EvaluationKind::cusum  ? FDI_EVAL_CUSUM
           : e.kind == EvaluationKind::glr    ? FDI_EVAL_GLR
                                              : FDI_EVAL_RMS;
  d.alpha = e.kind == EvaluationKind::cusum ? e.nu : e.alpha;  // the C description's slot for nu
  d.beta = e.beta;
  d.gamma = e.gamma;
  d.window = e.window;
  if (e.kind == EvaluationKind::glr && e.profile.rows) {
    d.profile = ptr(e.profile);
    d.profile_fault = index_of(faults, e.fault);
    d.profile_shape = e.shape == "ramp" ? FDI_PROFILE_RAMP : FDI_PROFILE_STEP;
  }
  return d;
}

Matrix mat(const double* p, std::size_t r, std::size_t c) {
  Matrix m(r, c);
  if (r * c != 0) std::memcpy(m.data.data(), p, r * c * sizeof(double));
  return m;
}

// outputs: the unit's residual entries (the columns of a profile); faults: the design's names.
Evaluation eval_of(const fdi_evaluation_desc& d, std::size_t outputs, const std::vector<std::string>& faults) {
  Evaluation e;
  e.kind = d.kind == FDI_EVAL_FILTER ? EvaluationKind::filter
           : d.kind == FDI_EVAL_RMS  ? EvaluationKind::rms
           : d.kind == FDI_EVAL_CHI2 ? EvaluationKind::chi2
           : d.kind == FDI_EVAL_CUSUM ? EvaluationKind::cusum
           : d.kind == FDI_EVAL_GLR  ? EvaluationKind::glr
                                     : EvaluationKind::abs;
  e.alpha = d.alpha;
  e.beta = d.beta;
  e.gamma = d.gamma;
  e.window = d.window;
  if (e.kind == EvaluationKind::cusum) e.nu = d.alpha;
  if (e.kind != EvaluationKind::filter) e.alpha = 1.0, e.beta = 0.0, e.gamma = 0.0;
  if (e.kind != EvaluationKind::rms && e.kind != EvaluationKind::chi2 && e.kind != EvaluationKind::glr) e.window = 1;
  if (e.kind == EvaluationKind::glr && d.profile) {
    e.profile = mat(d.profile, d.window, outputs);
    e.fault = faults[d.profile_fault];
    e.shape = d.profile_shape == FDI_PROFILE_RAMP ? "ramp" : "step";
  }
  return e;
}

}  // namespace

CompiledDesign::CompiledDesign(Design d) : design_(std::move(d)) {
  validate(design_);
  const Design& g = design_;
  signal_names_ = g.signal_names();
  for (const auto& s : signal_names_) signal_ptrs_.push_back(s.c_str());
  for (const auto& f : g.faults) fault_ptrs_.push_back(f.c_str());

  shared_idx_.resize(g.shared_realizations.size());
  for (std::size_t i = 0; i < g.shared_realizations.size(); ++i) {
    const auto& r = g.shared_realizations[i];
    for (const auto& in : r.inputs) shared_idx_[i].push_back(index_of(signal_names_, in));
    fdi_shared_desc sd{};
    sd.name = r.name.c_str();
    sd.order = r.order;
    sd.n_inputs = r.inputs.size();
    sd.n_outputs = r.C.rows;
    sd.input_index = shared_idx_[i].empty() ? nullptr : shared_idx_[i].data();
    sd.A = ptr(r.A);
    sd.B = ptr(r.B);
    sd.C = ptr(r.C);
    sd.D = ptr(r.D);
    shared_.push_back(sd);
  }
  gen_idx_.resize(g.generators.size());
  sig_.resize(g.generators.size());
  for (std::size_t i = 0; i < g.generators.size(); ++i) {
    const auto& r = g.generators[i];
    for (const auto& in : r.inputs) gen_idx_[i].push_back(index_of(signal_names_, in));
    sig_[i].assign(r.signature.begin(), r.signature.end());
    fdi_generator_desc gd{};
    gd.name = r.name.c_str();
    gd.order = r.order;
    gd.n_inputs = r.inputs.size();
    gd.n_outputs = r.outputs();
    gd.realization = r.realization ? *r.realization + 1 : 0;
    gd.row_first = r.row_first;
    gd.input_index = gen_idx_[i].empty() ? nullptr : gen_idx_[i].data();
    gd.A = ptr(r.A);
    gd.B = ptr(r.B);
    gd.C = ptr(r.C);
    gd.D = ptr(r.D);
    gd.signature = sig_[i].empty() ? nullptr : sig_[i].data();
    gd.evaluation = eval_desc(r.evaluation, g.faults);
    gd.has_threshold = r.threshold.has_value();
    gd.threshold = r.threshold.value_or(0.0);
    gens_.push_back(gd);
  }
  obs_idx_.resize(g.observers.size());
  obs_fault_.resize(g.observers.size());
  for (std::size_t i = 0; i < g.observers.size(); ++i) {
    const auto& o = g.observers[i];
    for (const auto& in : o.inputs) obs_idx_[i].push_back(index_of(signal_names_, in));
    for (const auto& f : o.outputs) obs_fault_[i].push_back(index_of(g.faults, f));
    fdi_observer_desc od{};
    od.name = o.name.c_str();
    od.order = o.A.rows;
    od.n_inputs = o.inputs.size();
    od.n_outputs = o.outputs.size();
    od.input_index = obs_idx_[i].empty() ? nullptr : obs_idx_[i].data();
    od.A = ptr(o.A);
    od.B = ptr(o.B);
    od.C = ptr(o.C);
    od.D = ptr(o.D);
    od.output_fault = obs_fault_[i].data();
    od.evaluation = eval_desc(o.evaluation, g.faults);
    od.has_threshold = !o.thresholds.empty();
    od.thresholds = o.thresholds.empty() ? nullptr : o.thresholds.data();
    obs_.push_back(od);
  }
  double ts = 0;
  if (g.sample_time) {
    ts = *g.sample_time;
  } else {
    for (const auto& r : g.generators) if (r.ts) { ts = *r.ts; break; }
    if (ts == 0) for (const auto& o : g.observers) if (o.ts) { ts = *o.ts; break; }
  }
  desc_.format = g.format.c_str();
  desc_.model_name = g.model_name.c_str();
  desc_.sample_time = ts;
  desc_.n_signals = signal_ptrs_.size();
  desc_.signal_names = signal_ptrs_.empty() ? nullptr : signal_ptrs_.data();
  desc_.n_faults = fault_ptrs_.size();
  desc_.fault_names = fault_ptrs_.empty() ? nullptr : fault_ptrs_.data();
  desc_.n_generators = gens_.size();
  desc_.generators = gens_.empty() ? nullptr : gens_.data();
  desc_.n_observers = obs_.size();
  desc_.observers = obs_.empty() ? nullptr : obs_.data();
  desc_.decision_method = g.decision.method == DecisionMethod::exact ? FDI_DECISION_EXACT : FDI_DECISION_HAMMING;
  desc_.hold_time = g.decision.hold_time;
  desc_.latch = g.decision.latch ? 1 : 0;
  desc_.isolation_delay = g.decision.isolation_delay;
  desc_.n_shared = shared_.size();
  desc_.shared = shared_.empty() ? nullptr : shared_.data();

  char err[512];
  if (fdi_desc_check(&desc_, err, sizeof err) != 0) throw DesignError("", "", err);
}

std::unique_ptr<CompiledDesign> compile(Design d) { return std::make_unique<CompiledDesign>(std::move(d)); }

Design from_desc(const fdi_design_desc& dd) {
  char err[512];
  if (fdi_desc_check(&dd, err, sizeof err) != 0) throw DesignError("", "", err);
  Design d;
  d.model_name = dd.model_name ? dd.model_name : "";
  d.model_domain = "discrete";
  d.model_ts = dd.sample_time;
  d.sample_time = dd.sample_time;
  std::vector<std::string> signals;
  for (std::size_t i = 0; i < dd.n_signals; ++i) {
    d.outputs.push_back({dd.signal_names[i], ""});
    signals.push_back(dd.signal_names[i]);
  }
  for (std::size_t i = 0; i < dd.n_faults; ++i) d.faults.push_back(dd.fault_names[i]);
  for (std::size_t i = 0; i < dd.n_shared; ++i) {
    const auto& sd = dd.shared[i];
    SharedRealization r;
    r.name = sd.name;
    r.order = sd.order;
    for (std::size_t j = 0; j < sd.n_inputs; ++j) r.inputs.push_back(signals[sd.input_index[j]]);
    r.ts = dd.sample_time;
    r.A = mat(sd.A, sd.order, sd.order);
    r.B = mat(sd.B, sd.order, sd.n_inputs);
    r.C = mat(sd.C, sd.n_outputs, sd.order);
    r.D = mat(sd.D, sd.n_outputs, sd.n_inputs);
    d.shared_realizations.push_back(std::move(r));
  }
  for (std::size_t i = 0; i < dd.n_generators; ++i) {
    const auto& gd = dd.generators[i];
    ResidualGenerator g;
    g.name = gd.name;
    if (gd.realization) {
      g.realization = gd.realization - 1;
      g.row_first = gd.row_first;
      g.row_count = gd.n_outputs;
      g.ts = dd.sample_time;
      for (std::size_t j = 0; j < dd.n_faults; ++j) g.signature.push_back(gd.signature[j]);
      g.evaluation = eval_of(gd.evaluation, gd.n_outputs, d.faults);
      if (gd.has_threshold) g.threshold = gd.threshold;
      d.generators.push_back(std::move(g));
      continue;
    }
    g.order = gd.order;
    for (std::size_t j = 0; j < gd.n_inputs; ++j) g.inputs.push_back(signals[gd.input_index[j]]);
    g.ts = dd.sample_time;
    g.A = mat(gd.A, gd.order, gd.order);
    g.B = mat(gd.B, gd.order, gd.n_inputs);
    g.C = mat(gd.C, gd.n_outputs, gd.order);
    g.D = mat(gd.D, gd.n_outputs, gd.n_inputs);
    for (std::size_t j = 0; j < dd.n_faults; ++j) g.signature.push_back(gd.signature[j]);
    g.evaluation = eval_of(gd.evaluation, gd.n_outputs, d.faults);
    if (gd.has_threshold) g.threshold = gd.threshold;
    d.generators.push_back(std::move(g));
  }
  for (std::size_t i = 0; i < dd.n_observers; ++i) {
    const auto& od = dd.observers[i];
    Observer o;
    o.name = od.name;
    for (std::size_t j = 0; j < od.n_inputs; ++j) o.inputs.push_back(signals[od.input_index[j]]);
    for (std::size_t j = 0; j < od.n_outputs; ++j) o.outputs.push_back(d.faults[od.output_fault[j]]);
    o.ts = dd.sample_time;
    o.A = mat(od.A, od.order, od.order);
    o.B = mat(od.B, od.order, od.n_inputs);
    o.C = mat(od.C, od.n_outputs, od.order);
    o.D = mat(od.D, od.n_outputs, od.n_inputs);
    o.evaluation = eval_of(od.evaluation, 0, d.faults);
    if (od.has_threshold) o.thresholds.assign(od.thresholds, od.thresholds + od.n_outputs);
    d.observers.push_back(std::move(o));
  }
  d.decision.method = dd.decision_method == FDI_DECISION_HAMMING ? DecisionMethod::hamming : DecisionMethod::exact;
  d.decision.hold_time = dd.hold_time;
  d.decision.latch = dd.latch != 0;
  d.decision.isolation_delay = dd.isolation_delay;
  return d;
}

}  // namespace fdi::runtime

// ---- the "arr" section ----

namespace fdi::runtime {
namespace {

template <typename T>
const T* data_or_null(const std::vector<T>& v) { return v.empty() ? nullptr : v.data(); }

void pointers(const std::vector<std::string>& names, std::vector<const char*>& out) {
  for (const auto& n : names) out.push_back(n.c_str());
}

// Reads n values at p into a vector; a NULL p with n > 0 is an error naming key.
template <typename T>
std::vector<T> copy_of(const T* p, std::size_t n, const std::string& key) {
  if (n == 0) return {};
  if (!p) throw DesignError("", key, "NULL, expected " + std::to_string(n) + " entries");
  return std::vector<T>(p, p + n);
}

std::vector<std::string> names_of(const char* const* p, std::size_t n, const std::string& key) {
  std::vector<std::string> out;
  for (const char* s : copy_of(p, n, key)) {
    if (!s) throw DesignError("", key + "[" + std::to_string(out.size()) + "]", "NULL name");
    out.emplace_back(s);
  }
  return out;
}

}  // namespace

CompiledArr::CompiledArr(ArrDesign d) : design_(std::move(d)) {
  validate(design_);
  const ArrDesign& a = design_;
  pointers(a.signals, signal_ptrs_);
  pointers(a.layout, layout_ptrs_);
  pointers(a.faults, row_ptrs_);
  for (const ArrRelationDesc& r : a.relations) {
    fdi_arr_relation_desc rd{};
    rd.name = r.name.c_str();
    rd.text = r.text.c_str();
    rd.certified = r.certified ? 1 : 0;
    rd.nominal = data_or_null(r.nominal);
    rd.bound = r.bound == kArrBoundInterval ? FDI_ARR_BOUND_INTERVAL
               : r.bound == kArrBoundVertex ? FDI_ARR_BOUND_VERTEX
                                            : FDI_ARR_BOUND_UNAVAILABLE;
    rd.delta = data_or_null(r.delta);
    rd.n_boxes = r.boxes;
    rd.delta_lower = data_or_null(r.delta_lower);
    rd.delta_upper = data_or_null(r.delta_upper);
    rd.measurement_bound = r.measurement_bound;
    rd.signature = data_or_null(r.signature);
    rd.fault_gain = data_or_null(r.fault_gain);
    rels_.push_back(rd);
  }
  desc_.format = "fdi-design/1";
  desc_.name = a.name.c_str();
  desc_.discrete = a.domain == "discrete" ? 1 : 0;
  desc_.sample_time = a.sample_time;
  desc_.order = a.order;
  desc_.n_signals = signal_ptrs_.size();
  desc_.signal_names = data_or_null(signal_ptrs_);
  desc_.n_layout = layout_ptrs_.size();
  desc_.layout_names = data_or_null(layout_ptrs_);
  desc_.n_rows = row_ptrs_.size();
  desc_.row_names = data_or_null(row_ptrs_);
  desc_.parametric = data_or_null(a.parametric);
  desc_.n_vertices = a.vertices;
  desc_.skip_samples = a.skip_samples;
  desc_.rounding = a.rounding;
  desc_.svf.order = a.svf.order;
  desc_.svf.bandwidth = a.svf.bandwidth;
  desc_.svf.settle_samples = a.svf.settle_samples;
  desc_.svf.Phi = data_or_null(a.svf.Phi);
  desc_.svf.G1 = data_or_null(a.svf.G1);
  desc_.svf.G2 = data_or_null(a.svf.G2);
  desc_.svf.top = data_or_null(a.svf.top);
  desc_.svf.gain = a.svf.gain;
  desc_.n_relations = rels_.size();
  desc_.relations = data_or_null(rels_);
}

ArrDesign arr_from_desc(const fdi_arr_desc& dd) {
  const std::string k = "arr";
  if (!dd.format || std::strcmp(dd.format, "fdi-design/1") != 0) throw DesignError("", "format", "expected \"fdi-design/1\"");
  if (dd.order < 1 || dd.order > 10) throw DesignError("", k + ".order", "must be in 1 .. 10");
  if (dd.n_vertices < 1 || dd.n_vertices > (std::size_t{1} << 20)) throw DesignError("", k + ".vertices", "must be in 1 .. 2^20");
  if (dd.svf.order < 0 || dd.svf.order > 10) throw DesignError("", k + ".svf.order", "must be in 0 .. 10");
  ArrDesign d;
  d.name = dd.name ? dd.name : "";
  d.domain = dd.discrete ? "discrete" : "continuous";
  d.sample_time = dd.sample_time;
  d.order = dd.order;
  d.signals = names_of(dd.signal_names, dd.n_signals, k + ".signals");
  d.layout = names_of(dd.layout_names, dd.n_layout, "signals");
  d.faults = names_of(dd.row_names, dd.n_rows, k + ".faults");
  d.parametric = copy_of(dd.parametric, dd.n_rows, k + ".parametric");
  d.vertices = dd.n_vertices;
  d.skip_samples = dd.skip_samples;
  d.rounding = dd.rounding;
  const auto n = static_cast<std::size_t>(dd.svf.order);
  d.svf.order = dd.svf.order;
  d.svf.bandwidth = dd.svf.bandwidth;
  d.svf.settle_samples = dd.svf.settle_samples;
  d.svf.Phi = copy_of(dd.svf.Phi, n * n, k + ".svf.Phi");
  d.svf.G1 = copy_of(dd.svf.G1, n, k + ".svf.G1");
  d.svf.G2 = copy_of(dd.svf.G2, n, k + ".svf.G2");
  d.svf.top = copy_of(dd.svf.top, n, k + ".svf.top");
  d.svf.gain = dd.svf.gain;
  const std::size_t T = d.terms();
  const auto rels = copy_of(dd.relations, dd.n_relations, k + ".relations");
  for (std::size_t j = 0; j < rels.size(); ++j) {
    const fdi_arr_relation_desc& rd = rels[j];
    const std::string rk = k + ".relations[" + std::to_string(j) + "]";
    ArrRelationDesc r;
    if (!rd.name) throw DesignError("", rk + ".name", "NULL");
    r.name = rd.name;
    r.text = rd.text ? rd.text : "";
    r.certified = rd.certified != 0;
    r.nominal = copy_of(rd.nominal, T, rk + ".nominal");
    if (rd.bound == FDI_ARR_BOUND_VERTEX) r.bound = kArrBoundVertex;
    else if (rd.bound == FDI_ARR_BOUND_INTERVAL) r.bound = kArrBoundInterval;
    else if (rd.bound == FDI_ARR_BOUND_UNAVAILABLE) r.bound = kArrBoundUnavailable;
    else throw DesignError("", rk + ".bound", "expected FDI_ARR_BOUND_VERTEX, _INTERVAL or _UNAVAILABLE, found " + std::to_string(rd.bound));
    r.delta = copy_of(rd.delta, rd.bound == FDI_ARR_BOUND_VERTEX ? d.vertices * T : 0, rk + ".delta");
    // the sub-box rows are read for an interval bound only (the same rules as validate())
    if (rd.bound == FDI_ARR_BOUND_INTERVAL) {
      if (rd.n_boxes < 1 || rd.n_boxes > (std::size_t{1} << 20))
        throw DesignError("", rk + ".delta_lower", "an \"interval\" bound needs 1 .. 2^20 rows (sub-boxes)");
      r.boxes = rd.n_boxes;
      r.delta_lower = copy_of(rd.delta_lower, rd.n_boxes * T, rk + ".delta_lower");
      r.delta_upper = copy_of(rd.delta_upper, rd.n_boxes * T, rk + ".delta_upper");
    } else if (rd.n_boxes != 0) {
      throw DesignError("", rk + ".delta_lower", "only an \"interval\" bound has sub-box rows");
    }
    r.measurement_bound = rd.measurement_bound;
    r.signature = copy_of(rd.signature, dd.n_rows, rk + ".signature");
    r.fault_gain = copy_of(rd.fault_gain, dd.n_rows, rk + ".fault_gain");
    d.relations.push_back(std::move(r));
  }
  validate(d);
  return d;
}

}  // namespace fdi::runtime

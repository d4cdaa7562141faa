#include "fdi/estimation/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fdi/core/input_error.h"
#include "fdi/core/text_format.h"
#include "fdi/core/tolerance.h"
#include "fdi/estimation/defaults.h"
#include "fdi/estimation/export_estimation.h"
#include "fdi/runtime/design.h"
#include "fdi/runtime/estimator.h"

namespace fdi::estimation {

std::string_view to_string(DiagnosisEvent::Kind k) {
  switch (k) {
    case DiagnosisEvent::Kind::detected: return "detected";
    case DiagnosisEvent::Kind::isolated: return "isolated";
    case DiagnosisEvent::Kind::cleared: return "cleared";
  }
  return "unknown";
}

std::string_view signed_symptom_text(int s) {
  switch (s) {
    case 2: return "++";
    case 1: return "+";
    case -1: return "-";
    case -2: return "--";
    default: return "0";
  }
}

namespace {

// Where an expression slot of a parity residual takes its value from.
struct SlotSource {
  enum class Kind { channel, constant, extra } kind = Kind::constant;
  std::size_t filter = 0;  // channel: the signal's filter
  int derivative = 0;
  double value = 0;        // constant
  std::size_t extra = 0;   // extra: index into the residuals' parameter list
};

struct ResidualRun {
  Expression expr;
  std::vector<SlotSource> slots;
  std::vector<std::size_t> signal_cols;
  std::vector<double> values;
  long calib_n = 0;
  double calib_mean = 0, calib_m2 = 0;
  bool has_filtered = false;
};

// The spec as the runtime's "estimation" section over the log's columns: the export's converter
// (export_estimation.h; its text reads back to this value exactly, test ExportRoundTrip), checked.
runtime::EstimationDesign runtime_section(const EstimationSpec& spec, const std::vector<std::string>& columns,
                                          const std::string& label) {
  try {
    runtime::EstimationDesign d = runtime_estimation_design(spec, columns);
    runtime::validate(d, label);
    return d;
  } catch (const runtime::DesignError& e) {
    throw std::invalid_argument(std::string("Diagnosis: the spec has no runtime section: ") + e.what());
  }
}

}  // namespace

// The sets, their symptoms and the decision are the runtime's Estimator (fdi/runtime/estimator.h)
// stepping the spec's exported section; the parity residuals (engine only) run here on filters of
// their own.
struct Diagnosis::Impl {
  EstimationSpec spec;
  SignatureTable table;
  DiagnosisOptions opt;
  double kappa = 0, large = 0;
  std::shared_ptr<const runtime::EstimationDesign> design;
  std::unique_ptr<runtime::HostedEstimator> unit;
  std::vector<SetState> state;
  std::vector<ResidualState> rstate;
  std::vector<ResidualRun> rrun;
  std::vector<std::pair<std::size_t, std::size_t>> extras;  // residual parameters: (set, parameter)
  // the residuals' signals and filters
  std::size_t ncols = 0;
  std::vector<double> held;
  std::vector<char> missing;
  std::vector<std::size_t> filter_col;   // per filter: the column it filters
  std::vector<StateVariableFilter> filters;
  std::vector<std::vector<double>> fout;  // per filter: order + 1 values
  long settle = 0;
  // decision
  FaultIndicators ind;
  std::vector<std::size_t> cand, iso;
  bool detected = false, active = false;
  std::vector<DiagnosisEvent> events;
  long k = 0;
  double t = 0;

  std::size_t column(const std::vector<std::string>& columns, const std::string& sig, const std::string& who,
                     const std::string& label) const {
    const auto it = std::find(columns.begin(), columns.end(), sig);
    if (it == columns.end())
      throw InputError(label, "line 1", "missing column \"" + sig + "\" that " + who + " reads");
    return static_cast<std::size_t>(it - columns.begin());
  }

  std::size_t filter_of(std::size_t col) {
    for (std::size_t f = 0; f < filter_col.size(); ++f)
      if (filter_col[f] == col) return f;
    filter_col.push_back(col);
    return filter_col.size() - 1;
  }

  std::vector<SlotSource> map_slots(const SignalExpressions& ex, const std::vector<std::string>& columns,
                                    const std::string& who, const std::string& label, std::vector<std::size_t>& cols) {
    std::vector<SlotSource> out;
    for (const auto& sl : ex.slots()) {
      SlotSource s;
      if (sl.kind == SignalExpressions::Slot::Kind::constant) {
        s.kind = SlotSource::Kind::constant;
        s.value = sl.value;
      } else if (sl.kind == SignalExpressions::Slot::Kind::extra) {
        s.kind = SlotSource::Kind::extra;
        s.extra = sl.extra;
      } else {
        s.kind = SlotSource::Kind::channel;
        const std::size_t c = column(columns, sl.channel.signal, who, label);
        s.filter = filter_of(c);
        s.derivative = sl.channel.derivative;
        if (std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
      }
      out.push_back(s);
    }
    return out;
  }

  void fill(const std::vector<SlotSource>& src, std::vector<double>& v) const {
    for (std::size_t i = 0; i < src.size(); ++i) {
      const SlotSource& s = src[i];
      if (s.kind == SlotSource::Kind::channel) v[i] = fout[s.filter][static_cast<std::size_t>(s.derivative)];
      else if (s.kind == SlotSource::Kind::constant) v[i] = s.value;
      else {
        const auto [h, p] = extras[s.extra];
        v[i] = state[h].theta_long(static_cast<Index>(p));
      }
    }
  }

  // The sets' state from the estimator's output of this sample.
  void read_sets(const runtime::EstimatorOutput& o) {
    std::size_t off = 0;
    for (std::size_t h = 0; h < state.size(); ++h) {
      SetState& st = state[h];
      const Index p = st.theta_long.size();
      for (Index i = 0; i < p; ++i) {
        const std::size_t q = off + static_cast<std::size_t>(i);
        st.theta_long(i) = o.theta_long[q];
        st.theta_short(i) = o.theta_short[q];
        st.var_long(i) = o.var_long[q];
        st.var_short(i) = o.var_short[q];
        st.residual(i) = o.residual[q];
        st.threshold(i) = o.threshold[q];
        st.signed_symptom[static_cast<std::size_t>(i)] = o.symptom[q];
        st.symptom[static_cast<std::size_t>(i)] = 0;
      }
      for (std::size_t i : st.symptom_index) st.symptom[i] = st.signed_symptom[i] != 0;
      st.degree = o.degree[h];
      st.updated = o.updated[h] != 0;
      off += static_cast<std::size_t>(p);
    }
    for (Index f = 0; f < ind.F.size(); ++f) {
      ind.F(f) = o.F[f];
      ind.Fm(f) = o.Fm[f];
    }
    ind.detected = detected = o.detected != 0;
    cand.clear();
    iso.clear();
    for (std::size_t f = 0; f < o.faults; ++f) {
      if (o.candidate[f]) cand.push_back(f);
      if (o.isolated[f]) iso.push_back(f);
    }
  }

  void step_residual(std::size_t i, bool settled, bool long_on) {
    ResidualRun& rr = rrun[i];
    ResidualState& rs = rstate[i];
    bool ok = settled;
    for (std::size_t c : rr.signal_cols) ok = ok && !missing[c];
    if (!ok) return;
    fill(rr.slots, rr.values);
    rs.value = rr.expr.evaluate(rr.values);
    if (!std::isfinite(rs.value)) return;
    const double lam = opt.short_forgetting;
    rs.filtered = rr.has_filtered ? lam * rs.filtered + (1 - lam) * rs.value : rs.value;
    rr.has_filtered = true;
    if (active && opt.long_until && long_on) {
      ++rr.calib_n;
      const double delta = rs.filtered - rr.calib_mean;
      rr.calib_mean += delta / static_cast<double>(rr.calib_n);
      rr.calib_m2 += delta * (rs.filtered - rr.calib_mean);
    }
    rs.symptom = 0;
    if (opt.long_until && !long_on && rr.calib_n > 1) {
      rs.mean = rr.calib_mean;
      rs.std = std::sqrt(rr.calib_m2 / static_cast<double>(rr.calib_n - 1));
      rs.threshold = kappa * rs.std;
      const double dv = rs.filtered - rs.mean;
      if (std::abs(dv) > rs.threshold) rs.symptom = (std::abs(dv) > large * rs.threshold ? 2 : 1) * (dv > 0 ? 1 : -1);
    }
  }
};

Diagnosis::Diagnosis(const EstimationSpec& spec, const std::vector<std::string>& columns, const std::string& label)
    : d_(std::make_unique<Impl>()) {
  Impl& d = *d_;
  d.spec = spec;
  d.table = spec.signature_table();
  d.opt = spec.options();
  d.kappa = d.opt.threshold_factor > 0 ? d.opt.threshold_factor : defaults::threshold_factor;
  d.large = d.opt.large_factor > 0 ? d.opt.large_factor : defaults::large_factor;
  d.ncols = columns.size();
  d.held.assign(d.ncols, 0.0);
  d.missing.assign(d.ncols, 0);
  const auto& sets = spec.sets();
  int need = 0;
  for (const SetSpec& s : sets) {
    SetState st;
    st.name = s.name;
    st.kind = s.kind;
    st.parameters = s.parameter_names(d.opt.method);
    for (const auto& sp : s.symptom_parameters) {
      const auto it = std::find(st.parameters.begin(), st.parameters.end(), sp);
      if (it != st.parameters.end()) st.symptom_index.push_back(static_cast<std::size_t>(it - st.parameters.begin()));
    }
    const Index p = static_cast<Index>(st.parameters.size());
    st.theta_long = st.theta_short = st.residual = Vector::Zero(p);
    st.var_long = st.var_short = st.threshold = Vector::Constant(p, std::numeric_limits<double>::infinity());
    st.symptom.assign(static_cast<std::size_t>(p), 0);
    st.signed_symptom.assign(static_cast<std::size_t>(p), 0);
    const std::string who = "set " + s.name;
    if (s.kind == SetKind::armax) {
      for (const auto& sig : s.armax.signals()) d.column(columns, sig, who, label);
    } else {
      const RegressionModel model(s.regression, spec.constants());
      for (const auto& sl : model.expressions().slots())
        if (sl.kind == SignalExpressions::Slot::Kind::channel) d.column(columns, sl.channel.signal, who, label);
      need = std::max(need, model.max_derivative());
    }
    d.state.push_back(std::move(st));
  }
  // Residuals: the long-horizon parameters of regression sets are their variables.
  std::vector<std::string> extra_names;
  for (std::size_t h = 0; h < sets.size(); ++h)
    if (sets[h].kind == SetKind::regression)
      for (std::size_t i = 0; i < sets[h].regression.parameters.size(); ++i)
        if (std::find(extra_names.begin(), extra_names.end(), sets[h].regression.parameters[i]) == extra_names.end()) {
          extra_names.push_back(sets[h].regression.parameters[i]);
          d.extras.emplace_back(h, i);
        }
  for (const auto& rs : spec.residuals()) {
    ResidualRun rr;
    SignalExpressions ex(spec.constants(), extra_names);
    rr.expr = ex.compile(rs.expression);
    rr.slots = d.map_slots(ex, columns, "residual " + rs.name, label, rr.signal_cols);
    rr.values.assign(rr.slots.size(), 0.0);
    for (const auto& sl : ex.slots())
      if (sl.kind == SignalExpressions::Slot::Kind::channel) need = std::max(need, sl.channel.derivative);
    d.rrun.push_back(std::move(rr));
    ResidualState st;
    st.name = rs.name;
    d.rstate.push_back(st);
  }
  if (!d.filter_col.empty()) {
    const int order = spec.svf().order > 0 ? spec.svf().order : need + 1;
    const double bw = spec.svf().bandwidth > 0 ? spec.svf().bandwidth : defaults::svf_bandwidth(spec.ts());
    for (std::size_t f = 0; f < d.filter_col.size(); ++f) {
      d.filters.emplace_back(order, bw, spec.ts());
      d.fout.emplace_back(static_cast<std::size_t>(order) + 1, 0.0);
    }
    d.settle = d.filters.front().settle_samples();
  }
  d.design = std::make_shared<const runtime::EstimationDesign>(runtime_section(spec, columns, label));
  d.unit = std::make_unique<runtime::HostedEstimator>(d.design);
  d.ind.F = d.ind.Fm = Vector::Zero(static_cast<Index>(spec.faults().size()));
}

Diagnosis::~Diagnosis() = default;
Diagnosis::Diagnosis(Diagnosis&&) noexcept = default;
Diagnosis& Diagnosis::operator=(Diagnosis&&) noexcept = default;

void Diagnosis::step(double t, std::span<const double> row) {
  Impl& d = *d_;
  if (row.size() != d.ncols) throw std::invalid_argument("Diagnosis::step: one value per log column");
  d.t = t;
  const runtime::EstimationDesign& e = *d.design;
  // The sample counts of the runtime (warmup, long_until: export_estimation.h).
  d.active = d.k >= e.warmup_samples;
  const bool long_on = e.long_until_samples < 0 || d.k <= e.long_until_samples;
  const runtime::EstimatorOutput& o = (*d.unit)->step(t, row.data());
  d.read_sets(o);
  if (!d.rrun.empty()) {
    for (std::size_t c = 0; c < d.ncols; ++c) {
      d.missing[c] = !std::isfinite(row[c]);
      if (!d.missing[c]) d.held[c] = row[c];
    }
    for (std::size_t f = 0; f < d.filters.size(); ++f) d.filters[f].step(d.held[d.filter_col[f]], d.fout[f].data());
    const bool settled = d.k >= d.settle;
    for (std::size_t i = 0; i < d.rrun.size(); ++i) d.step_residual(i, settled, long_on);
  }
  auto names = [&](const std::vector<std::size_t>& v) {
    std::vector<std::string> n;
    for (std::size_t i : v) n.push_back(d.spec.faults()[i].name);
    return n;
  };
  if (o.events & runtime::kEstimatorDetected) d.events.push_back({t, DiagnosisEvent::Kind::detected, {}});
  if (o.events & runtime::kEstimatorIsolated) d.events.push_back({t, DiagnosisEvent::Kind::isolated, names(d.iso)});
  if (o.events & runtime::kEstimatorCleared) d.events.push_back({t, DiagnosisEvent::Kind::cleared, {}});
  ++d.k;
}

const EstimationSpec& Diagnosis::spec() const { return d_->spec; }
const SignatureTable& Diagnosis::table() const { return d_->table; }
const std::vector<SetState>& Diagnosis::sets() const { return d_->state; }
const std::vector<ResidualState>& Diagnosis::residuals() const { return d_->rstate; }
const FaultIndicators& Diagnosis::indicators() const { return d_->ind; }
bool Diagnosis::detected() const { return d_->detected; }
bool Diagnosis::symptoms_active() const { return d_->active; }
const std::vector<std::size_t>& Diagnosis::candidates() const { return d_->cand; }
const std::vector<std::size_t>& Diagnosis::isolated() const { return d_->iso; }
const std::vector<DiagnosisEvent>& Diagnosis::events() const { return d_->events; }
long Diagnosis::samples() const { return d_->k; }
double Diagnosis::time() const { return d_->t; }

Diagnosis run_diagnosis(const EstimationSpec& spec, const SignalLog& log, const std::string& label,
                        const std::function<void(const Diagnosis&)>& each) {
  Diagnosis d(spec, log.names, label);  // first the columns the sets read
  // The spec's ts is the sample time of its filters and discrete sets: a log at another rate would
  // be diagnosed silently wrong (it was never compared).
  const Index n = log.time.size();
  if (n > 1) {
    const double step = (log.time(n - 1) - log.time(0)) / static_cast<double>(n - 1);
    if (!(std::abs(step - spec.ts()) <= tol::log_sample_time_relative * spec.ts()))
      throw InputError(label, "time",
                       "sample time " + format_double("%.15g", step) + " s (the mean step of the log) differs from " +
                           spec.source() + "'s ts = " + format_double("%.15g", spec.ts()) + " s (relative tolerance " +
                           format_double("%g", tol::log_sample_time_relative) + ")");
  }
  std::vector<double> row(log.names.size());
  for (Index k = 0; k < log.time.size(); ++k) {
    for (std::size_t j = 0; j < row.size(); ++j) row[j] = log.values(k, static_cast<Index>(j));
    d.step(log.time(k), row);
    if (each) each(d);
  }
  return d;
}

}  // namespace fdi::estimation

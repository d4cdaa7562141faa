#include "fdi/estimation/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "fdi/core/input_error.h"
#include "fdi/estimation/defaults.h"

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

// Where an expression slot takes its value from.
struct SlotSource {
  enum class Kind { channel, constant, extra } kind = Kind::constant;
  std::size_t filter = 0;  // channel: the signal's filter
  int derivative = 0;
  double value = 0;        // constant
  std::size_t extra = 0;   // extra: index into the residuals' parameter list
};

struct ArmaxRun {
  ArmaxRegressor reg;
  std::vector<std::size_t> cols;  // output, inputs
  ExtendedLeastSquares lng, shrt;
  std::vector<double> phi, u;
};

struct RegressionRun {
  RegressionModel model;
  std::vector<SlotSource> slots;
  std::vector<std::size_t> signal_cols;  // for the missing check
  SquareRootRls lng, shrt;
  std::vector<double> values, phi;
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

}  // namespace

struct Diagnosis::Impl {
  EstimationSpec spec;
  SignatureTable table;
  DiagnosisOptions opt;
  double kappa = 0, large = 0;
  std::vector<SetState> state;
  std::vector<ArmaxRun> armax;           // per set (empty for regression sets)
  std::vector<RegressionRun> regression; // per set (empty model for ARMAX sets)
  std::vector<ResidualState> rstate;
  std::vector<double> sigma2_floor;  // per set: the smallest noise variance believed (defaults.h)
  std::vector<double> y2;            // per set: mean square of the target so far
  std::vector<long> ny;

  void track_target(std::size_t h, double y) {
    ++ny[h];
    y2[h] += (y * y - y2[h]) / static_cast<double>(ny[h]);
    sigma2_floor[h] = defaults::sigma_floor_ratio * defaults::sigma_floor_ratio * y2[h];
  }
  std::vector<ResidualRun> rrun;
  std::vector<std::pair<std::size_t, std::size_t>> extras;  // residual parameters: (set, parameter)
  // signals and filters
  std::size_t ncols = 0;
  std::vector<double> held;
  std::vector<char> missing;
  std::vector<std::size_t> filter_col;   // per filter: the column it filters
  std::vector<StateVariableFilter> filters;
  std::vector<std::vector<double>> fout;  // per filter: order + 1 values
  long settle = 0;
  // decision
  FaultIndicators ind;
  std::vector<double> u;
  std::vector<std::size_t> cand, last_cand, iso;
  long stable = 0, confirm = 0;
  bool detected = false, active = false;
  std::vector<DiagnosisEvent> events;
  long k = 0;
  double t0 = 0, t = 0;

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

  // Variance of an estimator's parameters with the reference noise level sigma2 (of the long
  // horizon: the short horizon's own residuals contain the fault it is to reveal).
  static Vector variance_with(const SquareRootRls& r, double sigma2) {
    const double ratio = r.n1() > 0 ? r.n2() / r.n1() : 1.0;
    return r.covariance_diagonal() * (sigma2 * ratio);
  }

  void evaluate_set(std::size_t h) {
    SetState& st = state[h];
    const SquareRootRls* L = nullptr;
    const SquareRootRls* S = nullptr;
    if (st.kind == SetKind::armax) {
      L = &armax[h].lng.rls();
      S = &armax[h].shrt.rls();
    } else {
      L = &regression[h].lng;
      S = &regression[h].shrt;
    }
    st.theta_long = L->theta();
    st.theta_short = S->theta();
    const double s2 = std::max(L->sigma2(), sigma2_floor[h]);
    st.var_long = variance_with(*L, s2);
    st.var_short = variance_with(*S, s2);
    st.residual = st.theta_long - st.theta_short;
    const Index p = st.residual.size();
    st.threshold.resize(p);
    int count = 0;
    for (Index i = 0; i < p; ++i) {
      const double v = st.var_long(i) + st.var_short(i);
      st.threshold(i) = std::max(kappa * std::sqrt(v), opt.relative_threshold * std::abs(st.theta_long(i)));
      const double d = -st.residual(i);
      int sgn = 0;
      if (active && std::isfinite(st.threshold(i)) && std::abs(d) > st.threshold(i))
        sgn = (std::abs(d) > large * st.threshold(i) ? 2 : 1) * (d > 0 ? 1 : -1);
      st.signed_symptom[static_cast<std::size_t>(i)] = sgn;
      st.symptom[static_cast<std::size_t>(i)] = 0;
    }
    for (std::size_t i : st.symptom_index)
      if (st.signed_symptom[i] != 0) {
        st.symptom[i] = 1;
        ++count;
      }
    st.degree = st.symptom_index.empty() ? 0.0 : static_cast<double>(count) / static_cast<double>(st.symptom_index.size());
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
  RlsOptions lo = d.opt.rls, so = d.opt.rls;
  lo.forgetting = d.opt.long_forgetting;
  so.forgetting = d.opt.short_forgetting;
  const auto& sets = spec.sets();
  d.armax.resize(sets.size());
  d.regression.resize(sets.size());
  int need = 0;
  for (std::size_t h = 0; h < sets.size(); ++h) {
    const SetSpec& s = sets[h];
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
      ArmaxRun& a = d.armax[h];
      a.reg = ArmaxRegressor(s.armax);
      for (const auto& sig : s.armax.signals()) a.cols.push_back(d.column(columns, sig, who, label));
      const int ncu = d.opt.method == Method::els ? s.armax.nc : 0;
      a.lng = ExtendedLeastSquares(s.armax, ncu, lo);
      a.shrt = ExtendedLeastSquares(s.armax, ncu, so);
      a.phi.assign(static_cast<std::size_t>(s.armax.size_ab()), 0.0);
      a.u.assign(s.armax.inputs.size(), 0.0);
    } else {
      RegressionRun& r = d.regression[h];
      r.model = RegressionModel(s.regression, spec.constants());
      r.slots = d.map_slots(r.model.expressions(), columns, who, label, r.signal_cols);
      r.lng = SquareRootRls(p, lo);
      r.shrt = SquareRootRls(p, so);
      r.values.assign(r.slots.size(), 0.0);
      r.phi.assign(static_cast<std::size_t>(p), 0.0);
      need = std::max(need, r.model.max_derivative());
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
  d.u.assign(sets.size(), 0.0);
  d.sigma2_floor.assign(sets.size(), 0.0);
  d.y2.assign(sets.size(), 0.0);
  d.ny.assign(sets.size(), 0);
  d.ind.F = d.ind.Fm = Vector::Zero(static_cast<Index>(spec.faults().size()));
  d.confirm = static_cast<long>(std::llround(d.opt.isolation_delay / spec.ts()));
}

Diagnosis::~Diagnosis() = default;
Diagnosis::Diagnosis(Diagnosis&&) noexcept = default;
Diagnosis& Diagnosis::operator=(Diagnosis&&) noexcept = default;

void Diagnosis::step(double t, std::span<const double> row) {
  Impl& d = *d_;
  if (row.size() != d.ncols) throw std::invalid_argument("Diagnosis::step: one value per log column");
  if (d.k == 0) d.t0 = t;
  d.t = t;
  for (std::size_t c = 0; c < d.ncols; ++c) {
    d.missing[c] = !std::isfinite(row[c]);
    if (!d.missing[c]) d.held[c] = row[c];
  }
  for (std::size_t f = 0; f < d.filters.size(); ++f) d.filters[f].step(d.held[d.filter_col[f]], d.fout[f].data());
  const double since = t - d.t0;
  d.active = since >= d.opt.warmup - 1e-9 * d.spec.ts();
  const bool long_on = !(d.opt.long_until && since > *d.opt.long_until + 1e-9 * d.spec.ts());
  const bool settled = d.k >= d.settle;
  const auto& sets = d.spec.sets();
  for (std::size_t h = 0; h < sets.size(); ++h) {
    SetState& st = d.state[h];
    st.updated = false;
    if (sets[h].kind == SetKind::armax) {
      ArmaxRun& a = d.armax[h];
      const double y = row[a.cols[0]];
      for (std::size_t l = 0; l < a.u.size(); ++l) a.u[l] = row[a.cols[l + 1]];
      a.reg.push(std::isfinite(y) ? y : std::nan(""), a.u);
      double yy = 0;
      if (a.reg.build(a.phi.data(), yy)) {
        if (long_on) a.lng.update(a.phi.data(), yy);
        a.shrt.update(a.phi.data(), yy);
        d.track_target(h, yy);
        st.updated = true;
      } else {
        if (long_on) a.lng.skip();
        a.shrt.skip();
      }
    } else {
      RegressionRun& r = d.regression[h];
      bool ok = settled;
      for (std::size_t c : r.signal_cols) ok = ok && !d.missing[c];
      if (ok) {
        d.fill(r.slots, r.values);
        double y = 0;
        r.model.evaluate(r.values, y, r.phi.data());
        bool finite = std::isfinite(y);
        for (double v : r.phi) finite = finite && std::isfinite(v);
        if (finite) {
          const Eigen::Map<const Vector> phi(r.phi.data(), static_cast<Index>(r.phi.size()));
          if (long_on) r.lng.update(phi, y);
          r.shrt.update(phi, y);
          d.track_target(h, y);
          st.updated = true;
        }
      }
    }
    d.evaluate_set(h);
    d.u[h] = d.state[h].degree;
  }
  // Parity residuals.
  for (std::size_t i = 0; i < d.rrun.size(); ++i) {
    ResidualRun& rr = d.rrun[i];
    ResidualState& rs = d.rstate[i];
    bool ok = settled;
    for (std::size_t c : rr.signal_cols) ok = ok && !d.missing[c];
    if (!ok) continue;
    d.fill(rr.slots, rr.values);
    rs.value = rr.expr.evaluate(rr.values);
    if (!std::isfinite(rs.value)) continue;
    const double lam = d.opt.short_forgetting;
    rs.filtered = rr.has_filtered ? lam * rs.filtered + (1 - lam) * rs.value : rs.value;
    rr.has_filtered = true;
    if (d.active && d.opt.long_until && long_on) {
      ++rr.calib_n;
      const double delta = rs.filtered - rr.calib_mean;
      rr.calib_mean += delta / static_cast<double>(rr.calib_n);
      rr.calib_m2 += delta * (rs.filtered - rr.calib_mean);
    }
    rs.symptom = 0;
    if (d.opt.long_until && !long_on && rr.calib_n > 1) {
      rs.mean = rr.calib_mean;
      rs.std = std::sqrt(rr.calib_m2 / static_cast<double>(rr.calib_n - 1));
      rs.threshold = d.kappa * rs.std;
      const double dv = rs.filtered - rs.mean;
      if (std::abs(dv) > rs.threshold) rs.symptom = (std::abs(dv) > d.large * rs.threshold ? 2 : 1) * (dv > 0 ? 1 : -1);
    }
  }
  // Decision.
  d.ind = fault_indicators(d.table, d.u);
  const bool was = d.detected;
  d.detected = d.ind.detected;
  d.cand = estimation::candidates(d.ind, d.opt.decide_by_multiple ? IndicatorKind::multiple : IndicatorKind::single);
  auto names = [&](const std::vector<std::size_t>& v) {
    std::vector<std::string> n;
    for (std::size_t i : v) n.push_back(d.spec.faults()[i].name);
    return n;
  };
  if (d.detected && !was) d.events.push_back({t, DiagnosisEvent::Kind::detected, {}});
  if (d.cand == d.last_cand) ++d.stable;
  else d.stable = 1;
  d.last_cand = d.cand;
  if (d.detected && !d.cand.empty() && d.stable >= d.confirm + 1 && d.cand != d.iso) {
    d.iso = d.cand;
    d.events.push_back({t, DiagnosisEvent::Kind::isolated, names(d.iso)});
  }
  if (!d.detected && was) {
    d.events.push_back({t, DiagnosisEvent::Kind::cleared, {}});
    d.iso.clear();
  }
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
  Diagnosis d(spec, log.names, label);
  std::vector<double> row(log.names.size());
  for (Index k = 0; k < log.time.size(); ++k) {
    for (std::size_t j = 0; j < row.size(); ++j) row[j] = log.values(k, static_cast<Index>(j));
    d.step(log.time(k), row);
    if (each) each(d);
  }
  return d;
}

}  // namespace fdi::estimation

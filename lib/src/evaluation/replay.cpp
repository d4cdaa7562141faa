#include "fdi/evaluation/replay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "fdi/core/input_error.h"
#include "fdi/core/text_format.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/load_design.h"

namespace fdi {

std::shared_ptr<const runtime::CompiledDesign> compile_design(const DesignSpec& spec, const std::string& label) {
  try {
    return std::make_shared<const runtime::CompiledDesign>(runtime::parse_design(design_json(spec), label));
  } catch (const runtime::DesignError& e) {
    throw InputError(label, e.key(), e.problem());
  }
}

Matrix design_samples(const runtime::CompiledDesign& design, const Log& log) {
  const fdi_design_desc& d = design.desc();
  Matrix s(log.samples(), static_cast<Index>(d.n_signals));
  for (std::size_t i = 0; i < d.n_signals; ++i) {
    const Index c = log.column(d.signal_names[i]);
    if (c < 0)
      throw InputError(log.file, "line 1",
                       std::string("missing column \"") + d.signal_names[i] + "\" that the design reads");
    s.col(static_cast<Index>(i)) = log.values.col(c);
  }
  return s;
}

ReplayResult replay_samples(const runtime::CompiledDesign& design, const Vector& time, const Matrix& samples,
                            bool trace, ReplayScratch& scratch) {
  const fdi_design_desc& d = design.desc();
  if (samples.cols() != static_cast<Index>(d.n_signals) || samples.rows() != time.size())
    throw std::invalid_argument("replay_samples: samples must be time.size() x the design's signals");
  const std::size_t size = runtime::Evaluator::workspace_size(d);
  if (scratch.memory.size() * sizeof(std::max_align_t) < size)
    scratch.memory.resize(size / sizeof(std::max_align_t) + 1);
  char err[256] = {};
  runtime::Evaluator* ev = runtime::Evaluator::create(d, scratch.memory.data(),
                                                      scratch.memory.size() * sizeof(std::max_align_t), nullptr, err,
                                                      sizeof err);
  if (!ev) throw std::invalid_argument(std::string("replay: design: ") + err);

  ReplayResult r;
  r.ts = d.sample_time;
  const std::size_t rows = ev->rows();
  for (std::size_t f = 0; f < d.n_faults; ++f) r.faults.emplace_back(d.fault_names[f]);
  char buf[256];
  for (std::size_t h = 0; h < rows; ++h) r.rows.emplace_back(fdi_row_name(&d, h, buf, sizeof buf));
  for (std::size_t g = 0; g < d.n_generators; ++g) {
    const auto& gen = d.generators[g];
    for (std::size_t i = 0; i < gen.n_outputs; ++i)
      r.residual_names.push_back(gen.n_outputs == 1 ? std::string(gen.name)
                                                    : std::string(gen.name) + "[" + std::to_string(i) + "]");
    r.thresholds.push_back(gen.has_threshold ? gen.threshold : std::numeric_limits<double>::quiet_NaN());
    const bool signature = gen.evaluation.kind == FDI_EVAL_GLR && gen.evaluation.profile;
    r.cusum_rows.push_back(gen.evaluation.kind == FDI_EVAL_CUSUM || signature);
    r.signature_rows.push_back(signature);
  }
  for (std::size_t o = 0; o < d.n_observers; ++o) {
    const auto& ob = d.observers[o];
    for (std::size_t i = 0; i < ob.n_outputs; ++i) {
      r.fhat_names.push_back(std::string(ob.name) + "." + d.fault_names[ob.output_fault[i]]);
      r.thresholds.push_back(ob.has_threshold ? ob.thresholds[i] : std::numeric_limits<double>::quiet_NaN());
      r.cusum_rows.push_back(ob.evaluation.kind == FDI_EVAL_CUSUM);
      r.signature_rows.push_back(0);
    }
  }

  const Index N = time.size();
  r.samples = N;
  if (trace) {
    ReplayTrace& tr = r.trace;
    tr.time = time;
    tr.residual.resize(N, static_cast<Index>(r.residual_names.size()));
    tr.fhat.resize(N, static_cast<Index>(r.fhat_names.size()));
    tr.value.resize(N, static_cast<Index>(rows));
    tr.bit.resize(N, static_cast<Index>(rows));
    tr.detected.resize(static_cast<std::size_t>(N));
    tr.isolated.resize(static_cast<std::size_t>(N));
    tr.isolated_set.resize(N, static_cast<Index>(d.n_faults));
    tr.indicator.resize(N, static_cast<Index>(d.n_faults));
    tr.change_time.resize(N, static_cast<Index>(rows));
    tr.fault_size.resize(N, static_cast<Index>(rows));
    tr.flags.resize(static_cast<std::size_t>(N));
  }
  runtime::EventLog events(d);
  // Row-major copy of one sample at a time (samples is column-major).
  std::vector<double> v(d.n_signals);
  for (Index k = 0; k < N; ++k) {
    for (std::size_t i = 0; i < d.n_signals; ++i) v[i] = samples(k, static_cast<Index>(i));
    const fdi_step_output& out = ev->step(time(k), v.data());
    events.add(out);
    if (out.flags & FDI_FLAG_MISSING) ++r.missing_samples;
    if (out.flags & FDI_FLAG_INVALID) ++r.invalid_samples;
    if (!trace) continue;
    ReplayTrace& tr = r.trace;
    for (std::size_t i = 0; i < out.n_residual_values; ++i) tr.residual(k, static_cast<Index>(i)) = out.residual[i];
    for (std::size_t i = 0; i < out.n_fhat; ++i) tr.fhat(k, static_cast<Index>(i)) = out.fhat[i];
    const std::span<const double> change = ev->change_time(), fault_size = ev->fault_size();
    for (std::size_t h = 0; h < out.n_rows; ++h) {
      tr.value(k, static_cast<Index>(h)) = out.value[h];
      tr.bit(k, static_cast<Index>(h)) = out.bit[h];
      tr.change_time(k, static_cast<Index>(h)) = change[h];
      tr.fault_size(k, static_cast<Index>(h)) = fault_size[h];
    }
    for (std::size_t f = 0; f < out.n_faults; ++f) {
      tr.isolated_set(k, static_cast<Index>(f)) = out.isolated ? out.isolated_set[f] : 0;
      tr.indicator(k, static_cast<Index>(f)) = out.indicator[f];
    }
    tr.detected[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(out.detected);
    tr.isolated[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(out.isolated);
    tr.flags[static_cast<std::size_t>(k)] = out.flags;
  }
  r.events = events.events();
  return r;
}

namespace {

double median_step(const Vector& t) {
  std::vector<double> dt;
  dt.reserve(static_cast<std::size_t>(std::max<Index>(t.size() - 1, 0)));
  for (Index k = 1; k < t.size(); ++k) dt.push_back(t(k) - t(k - 1));
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

std::string num(double x) { return format_double("%.6g", x); }
std::string pct(double x) { return format_double("%.3g %%", 100 * x); }

// Linear interpolation of the samples onto t0 + k ts; a point in a gap wider than two log steps,
// or next to a missing value, is missing.
void resample(const Vector& t, const Matrix& s, double ts, double log_ts, Vector& tr, Matrix& sr) {
  const double t0 = t(0), t1 = t(t.size() - 1);
  const Index N = static_cast<Index>(std::floor((t1 - t0) / ts + 1e-9)) + 1;
  tr.resize(N);
  sr.resize(N, s.cols());
  Index j = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Index k = 0; k < N; ++k) {
    const double tk = t0 + static_cast<double>(k) * ts;
    tr(k) = tk;
    while (j + 1 < t.size() - 1 && t(j + 1) <= tk) ++j;
    const Index j1 = std::min<Index>(j + 1, t.size() - 1);
    const double h = t(j1) - t(j);
    const double w = h > 0 ? std::clamp((tk - t(j)) / h, 0.0, 1.0) : 0.0;
    const bool gap = h > 2.0 * log_ts * (1 + kIrregularStep);
    for (Index c = 0; c < s.cols(); ++c) {
      const double a = s(j, c), b = s(j1, c);
      if (w == 0.0) sr(k, c) = a;
      else if (w == 1.0) sr(k, c) = b;
      else sr(k, c) = gap || std::isnan(a) || std::isnan(b) ? nan : a + w * (b - a);
    }
  }
}

}  // namespace

ReplayResult replay(const runtime::CompiledDesign& design, const Log& log, const ReplayOptions& opt) {
  const double ts = design.desc().sample_time;
  const Matrix s = design_samples(design, log);
  if (log.samples() == 0) throw InputError(log.file, "line 2", "the log has no samples");
  const double tol = opt.ts_tolerance > 0 ? opt.ts_tolerance : kLogSampleTimeTolerance;
  const double log_ts = log.samples() > 1 ? median_step(log.time) : ts;
  bool regular = std::abs(log_ts - ts) <= tol * ts;
  Index bad_step = -1;
  if (regular)
    for (Index k = 1; k < log.samples(); ++k)
      if (std::abs(log.time(k) - log.time(k - 1) - ts) > kIrregularStep * ts) {
        bad_step = k;
        regular = false;
        break;
      }
  ReplayScratch scratch;
  if (regular) {
    ReplayResult r = replay_samples(design, log.time, s, opt.trace, scratch);
    r.log_ts = log_ts;
    return r;
  }
  if (!opt.resample) {
    if (bad_step < 0)
      throw InputError(log.file, "time",
                       "the log's sample time " + num(log_ts) + " s differs from the design's " +
                           num(ts) + " s (tolerance " + pct(tol) +
                           "); replay with --resample to interpolate the log onto the design's grid");
    throw InputError(log.file, "time, row " + std::to_string(bad_step + 1),
                     "time step " + num(log.time(bad_step) - log.time(bad_step - 1)) +
                         " s, the design's sample time is " + num(ts) +
                         " s (a gap or jitter beyond " + pct(kIrregularStep) +
                         "); replay with --resample to interpolate the log onto the design's grid");
  }
  Vector tr;
  Matrix sr;
  resample(log.time, s, ts, log_ts, tr, sr);
  ReplayResult r = replay_samples(design, tr, sr, opt.trace, scratch);
  r.log_ts = log_ts;
  r.resampled = true;
  return r;
}

Log ReplayResult::trace_log() const {
  if (trace.time.size() != samples) throw std::logic_error("ReplayResult::trace_log: replay without trace");
  Log log;
  log.names = residual_names;
  log.names.insert(log.names.end(), fhat_names.begin(), fhat_names.end());
  for (const auto& r : rows) {
    log.names.push_back("J_" + r);
    log.names.push_back("threshold_" + r);
    log.names.push_back("bit_" + r);
  }
  log.names.push_back("detected");
  log.names.push_back("isolated");
  for (const auto& f : faults) log.names.push_back("iso_" + f);
  log.names.push_back("flags");
  for (std::size_t h = 0; h < rows.size(); ++h)
    if (h < cusum_rows.size() && cusum_rows[h]) log.names.push_back("change_" + rows[h]);
  const Index N = samples;
  log.time = trace.time;
  log.values.resize(N, static_cast<Index>(log.names.size()));
  for (Index k = 0; k < N; ++k) {
    Index c = 0;
    for (Index i = 0; i < trace.residual.cols(); ++i) log.values(k, c++) = trace.residual(k, i);
    for (Index i = 0; i < trace.fhat.cols(); ++i) log.values(k, c++) = trace.fhat(k, i);
    for (Index h = 0; h < static_cast<Index>(rows.size()); ++h) {
      log.values(k, c++) = trace.value(k, h);
      log.values(k, c++) = thresholds[static_cast<std::size_t>(h)];
      log.values(k, c++) = trace.bit(k, h);
    }
    log.values(k, c++) = trace.detected[static_cast<std::size_t>(k)];
    log.values(k, c++) = trace.isolated[static_cast<std::size_t>(k)];
    for (Index f = 0; f < static_cast<Index>(faults.size()); ++f) log.values(k, c++) = trace.isolated_set(k, f);
    log.values(k, c++) = trace.flags[static_cast<std::size_t>(k)];
    for (std::size_t h = 0; h < rows.size(); ++h)
      if (h < cusum_rows.size() && cusum_rows[h]) log.values(k, c++) = trace.change_time(k, static_cast<Index>(h));
  }
  return log;
}

}  // namespace fdi

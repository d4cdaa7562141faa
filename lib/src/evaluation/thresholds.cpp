#include "fdi/evaluation/thresholds.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "fdi/model/log_file.h"
#include "fdi/core/input_error.h"
#include "fdi/core/tolerance.h"
#include "fdi/evaluation/replay.h"
#include "fdi/evaluation/simulation.h"
#include "fdi/model/model_file.h"
#include "random.h"

namespace fdi {
namespace {

RunPeaks peaks(const ReplayResult& r, double skip) {
  const Index rows = r.trace.value.cols();
  RunPeaks p{std::vector<double>(static_cast<std::size_t>(rows), 0.0),
            std::vector<double>(static_cast<std::size_t>(rows), 0.0)};
  const double t0 = r.trace.time.size() ? r.trace.time(0) : 0.0;
  for (Index k = 0; k < r.trace.time.size(); ++k) {
    if (r.trace.time(k) < t0 + skip - time_tolerance(t0 + skip)) continue;
    for (Index h = 0; h < rows; ++h) {
      const double v = r.trace.value(k, h);
      if (std::isinf(v) && p.overflow_row < 0) {
        p.overflow_row = h;
        p.overflow_time = r.trace.time(k);
      }
      if (v > p.peak[static_cast<std::size_t>(h)]) {
        p.peak[static_cast<std::size_t>(h)] = v;
        p.time[static_cast<std::size_t>(h)] = r.trace.time(k);
      }
    }
  }
  return p;
}

void check_options(const ThresholdOptions& o) {
  if (o.runs < 1) throw std::invalid_argument("ThresholdOptions::runs: must be >= 1");
  if (o.runs > kMaxMonteCarloRuns)
    throw std::invalid_argument("ThresholdOptions::runs: at most " + std::to_string(kMaxMonteCarloRuns) + " (kMaxMonteCarloRuns)");
  if (!(o.margin >= 1) || !std::isfinite(o.margin)) throw std::invalid_argument("ThresholdOptions::margin: must be >= 1");
  if (!(o.skip >= 0) || !std::isfinite(o.skip)) throw std::invalid_argument("ThresholdOptions::skip: must be >= 0");
  if (!(o.false_alarm >= 0 && o.false_alarm < 1)) throw std::invalid_argument("ThresholdOptions::false_alarm: must be in [0, 1)");
  if (o.false_alarm > 0 && o.runs < 20)
    throw std::invalid_argument("ThresholdOptions::false_alarm: the extreme-value fit needs runs >= 20");
}

// `run_name(k)` names run k in messages (the scenario and seed, or the log file).
ThresholdResult reduce(const DesignSpec& design, const std::vector<RunPeaks>& runs, const ThresholdOptions& o,
                       const std::function<std::string(std::size_t)>& run_name) {
  ThresholdResult r;
  r.rows = decision_row_names(design);
  const std::size_t rows = r.rows.size();
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (runs[k].overflow_row >= 0)
      throw NumericalError(run_name(k) + ": decision row " + r.rows[static_cast<std::size_t>(runs[k].overflow_row)] +
                           ": the evaluated residual overflowed (inf) at t = " + format_double(runs[k].overflow_time) +
                           " s: an unstable residual generator or plant, or signals too large for double precision; no threshold set");
  r.peak.assign(rows, 0.0);
  r.peak_run.assign(rows, 0);
  r.peak_time.assign(rows, 0.0);
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (std::size_t h = 0; h < rows; ++h)
      if (runs[k].peak[h] > r.peak[h]) {
        r.peak[h] = runs[k].peak[h];
        r.peak_run[h] = k;
        r.peak_time[h] = runs[k].time[h];
      }
  r.runs = runs.size();
  r.margin = o.margin;
  for (std::size_t h = 0; h < rows; ++h) r.thresholds.push_back(o.margin * r.peak[h]);
  r.false_alarm = o.false_alarm;
  if (o.false_alarm > 0 && !runs.empty()) {
    // Gumbel by the method of moments; the quantile at 1 - p/rows (Bonferroni).
    constexpr double euler_gamma = 0.57721566490153286, pi = 3.14159265358979324;
    const double n = static_cast<double>(runs.size());
    const double level = -std::log(-std::log1p(-o.false_alarm / static_cast<double>(rows)));
    for (std::size_t h = 0; h < rows; ++h) {
      double mean = 0.0, var = 0.0;
      for (const auto& k : runs) mean += k.peak[h] / n;
      for (const auto& k : runs) var += (k.peak[h] - mean) * (k.peak[h] - mean) / (n > 1 ? n - 1 : 1);
      const double b = std::sqrt(var) * std::sqrt(6.0) / pi, a = mean - euler_gamma * b;
      r.gumbel_location.push_back(a);
      r.gumbel_scale.push_back(b);
      r.quantile.push_back(a + b * level);
      r.thresholds[h] = std::max(r.thresholds[h], r.quantile.back());
    }
  }
  for (std::size_t h = 0; h < rows; ++h)
    if (!std::isfinite(r.thresholds[h]))
      throw NumericalError(run_name(r.peak_run[h]) + ": decision row " + r.rows[h] + ": the largest fault-free value, " +
                           format_double(r.peak[h]) + " at t = " + format_double(r.peak_time[h]) +
                           " s, times the margin " + format_double(o.margin) +
                           " overflows double precision: signals too large or an unstable residual; no threshold set");
  std::string zero;
  for (std::size_t h = 0; h < rows; ++h)
    if (!(r.peak[h] > 0)) zero += (zero.empty() ? "" : ", ") + r.rows[h];
  r.status = Status::solved;
  if (!zero.empty()) {
    r.status = Status::solved_inaccurate;
    r.message = "rows never left 0 in the fault-free runs (their threshold is 0): " + zero;
  }
  return r;
}

}  // namespace

FaultFreeRuns::FaultFreeRuns(const DesignSpec& design, const Model& model, const Scenario& scenario,
                             const ThresholdOptions& o)
    : design_(design), model_(model), scenario_(scenario), options_(o) {
  check_options(o);
  check_scenario(scenario, model);
  compiled_ = compile_design(design);
  const double ts = compiled_->desc().sample_time;
  if (!tol::same_sample_time(scenario.ts, ts))
    throw InputError(scenario.file, "ts",
                     "the scenario's sample time " + format_double(scenario.ts) + " s differs from the design's " +
                         format_double(ts) + " s");
  // The log columns the design reads must be among the model's outputs and u inputs.
  std::vector<std::string> cols = model.outputs();
  for (const auto& u : model.inputs("u")) cols.push_back(u);
  for (std::size_t i = 0; i < compiled_->desc().n_signals; ++i) {
    const std::string n = compiled_->desc().signal_names[i];
    if (std::find(cols.begin(), cols.end(), n) == cols.end())
      throw InputError(model.source(), "", "the design reads \"" + n + "\", which is not an output or u input of the model");
  }
  seed_ = o.seed.value_or(scenario.seed);
}

RunPeaks FaultFreeRuns::run(std::size_t r, ReplayScratch& scratch) const {
  ScenarioRunOptions ro;
  ro.faults = false;
  ro.parameters = ParameterChoice::random;
  ro.seed = detail::run_seed(seed_, r);
  const ScenarioRun run = simulate_scenario(model_, scenario_, ro);
  const Matrix s = design_samples(*compiled_, run.log);
  return peaks(replay_samples(*compiled_, run.log.time, s, true, scratch), options_.skip);
}

ThresholdResult FaultFreeRuns::reduce(const std::vector<RunPeaks>& runs) const {
  if (runs.size() != options_.runs) throw std::invalid_argument("FaultFreeRuns::reduce: expected the peaks of every run");
  ThresholdResult res = fdi::reduce(design_, runs, options_, [&](std::size_t k) {
    return scenario_.file + ": fault-free run " + std::to_string(k + 1) + " (seed " + std::to_string(detail::run_seed(seed_, k)) + ")";
  });
  res.seed = seed_;
  return res;
}

ThresholdResult monte_carlo_thresholds(const DesignSpec& design, const Model& model, const Scenario& scenario,
                                       const ThresholdOptions& o) {
  const FaultFreeRuns study(design, model, scenario, o);
  std::vector<RunPeaks> runs(o.runs);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mutex;
  std::exception_ptr error;
  std::atomic<bool> stop{false};

  auto worker = [&] {
    ReplayScratch scratch;
    for (;;) {
      const std::size_t r = next.fetch_add(1);
      if (r >= o.runs || stop.load()) return;
      try {
        runs[r] = study.run(r, scratch);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
      const std::size_t d = done.fetch_add(1) + 1;
      if (o.progress) {
        std::lock_guard<std::mutex> lock(mutex);
        o.progress(d, o.runs);
      }
    }
  };
  unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, o.runs));
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (unsigned i = 0; i < threads; ++i) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
  return study.reduce(runs);
}

ThresholdResult log_thresholds(const DesignSpec& design, const std::vector<Log>& logs, const ThresholdOptions& o) {
  ThresholdOptions opt = o;
  opt.runs = std::max<std::size_t>(1, logs.size());
  check_options(opt);
  if (logs.empty()) throw std::invalid_argument("log_thresholds: no logs");
  const auto compiled = compile_design(design);
  std::vector<RunPeaks> runs;
  ReplayOptions ro;
  ro.trace = true;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    runs.push_back(peaks(replay(*compiled, logs[i], ro), o.skip));
    if (o.progress) o.progress(i + 1, logs.size());
  }
  return reduce(design, runs, opt, [&](std::size_t k) { return logs[k].file; });
}

DesignSpec apply_thresholds(const DesignSpec& design, const ThresholdResult& r) {
  DesignSpec d = design;
  const auto rows = decision_row_names(d);
  if (rows != r.rows) throw std::invalid_argument("apply_thresholds: the result is for another design");
  std::size_t h = 0;
  for (auto& g : d.generators) g.threshold = r.thresholds[h++];
  for (auto& o : d.observers) {
    o.thresholds.clear();
    for (Index j = 0; j < o.system.num_outputs(); ++j) o.thresholds.push_back(r.thresholds[h++]);
  }
  return d;
}

}  // namespace fdi

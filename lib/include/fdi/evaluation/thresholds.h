// Thresholds from fault-free runs (Ho & Ossmann, vehicle dynamics FDI, 2014, section V.B, `fdi thresholds`):
//
//     J_th,h = margin * max over runs r and samples k of J_h(r, k)
//
// for every decision row h (each residual generator, each observer output), with J the row's
// evaluated value as the runtime computes it. Runs are either Monte Carlo simulations of a
// scenario with its faults ignored, the uncertain parameters drawn uniformly from the model's
// box and the scenario's measurement noise (a different seed per run), or recorded fault-free
// logs. The first `skip` seconds of every run can be left out (initial transients of a plant
// that does not start at rest).
//
// Against unseen runs (false_alarm = p > 0): the largest of N exchangeable run maxima is
// exceeded by a new run with probability 1/(N + 1) per row, whatever the margin does, so a
// margin alone says nothing about runs the thresholds were not set from. With p > 0 the per-run
// peaks M_1..M_N of each row are fitted by a Gumbel law (the extreme-value law of the maximum
// of many weakly dependent samples; method of moments: scale b = s sqrt(6)/pi, location
// a = mean - 0.5772 b) and the threshold is its quantile at 1 - p/rows (Bonferroni over the
// rows, so that a new run raises an alarm with probability <= p when the fit holds):
//
//     J_th,h = max(margin * max_r M_r,  a_h - b_h ln(-ln(1 - p/rows)))
//
// The fit needs N >= 20 runs (std::invalid_argument otherwise); the result carries a, b and
// the quantile per row.
//
// Monte Carlo runs are spread over std::thread workers; run r always uses the seed
// run_seed(seed, r) and the maxima are reduced in run order, so the result is the same for any
// number of threads. Cost: runs x (one simulation + one replay), O(runs x samples x step).
//
// Status: solved; solved_inaccurate when some row never left 0 (its threshold is 0, so any
// noise fires it: the message names the rows); InputError for a scenario or log that does not
// fit the design or model.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fdi/core/status.h"
#include "fdi/evaluation/log_file.h"
#include "fdi/evaluation/replay.h"
#include "fdi/evaluation/scenario.h"
#include "fdi/export/design_file.h"

namespace fdi {

class Model;

// The most Monte Carlo runs one command may ask for (fdi thresholds, fdi evaluate --runs): a run
// costs one simulation and one replay, so 10^6 runs of a 10 s scenario at 1 kHz are already about
// 10^10 steps; beyond, the request is refused as bad input (std::invalid_argument, exit 2) instead
// of running out of memory or time.
inline constexpr std::size_t kMaxMonteCarloRuns = 1'000'000;

struct ThresholdOptions {
  std::size_t runs = 100;                // Monte Carlo runs (1 .. kMaxMonteCarloRuns)
  double margin = 1.2;                   // threshold = margin * largest fault-free value (>= 1)
  unsigned threads = 0;                  // 0: std::thread::hardware_concurrency()
  std::optional<std::uint64_t> seed;     // default: the scenario's seed
  double skip = 0.0;                     // seconds at the start of each run not counted
  // Per-run false-alarm probability aimed at for unseen runs (0: none, the max x margin rule
  // only); in (0, 1), needs runs >= 20.
  double false_alarm = 0.0;
  // Called after each finished run with (done, total), from the worker threads one at a time.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct ThresholdResult {
  std::vector<std::string> rows;         // decision rows (decision_row_names)
  std::vector<double> peak;              // largest J per row over all runs
  std::vector<std::size_t> peak_run;     // the run where it was attained
  std::vector<double> peak_time;         // and the time
  std::vector<double> thresholds;        // margin * peak, or the Gumbel quantile if larger
  // With false_alarm > 0: the Gumbel fit of the per-run peaks per row and its quantile.
  std::vector<double> gumbel_location, gumbel_scale, quantile;
  double false_alarm = 0.0;
  std::size_t runs = 0;
  std::uint64_t seed = 0;
  double margin = 1.0;
  Status status = Status::not_run;
  std::string message;
};

ThresholdResult monte_carlo_thresholds(const DesignSpec& design, const Model& model, const Scenario& scenario,
                                       const ThresholdOptions& options = {});

// The largest evaluated value of each decision row in one fault-free run, and where it was.
struct RunPeaks {
  std::vector<double> peak, time;
  // The first evaluated value that overflowed to inf (row, time): no threshold can come of it.
  Index overflow_row = -1;
  double overflow_time = 0.0;
};

// monte_carlo_thresholds in its parts, for callers that spread the runs over processes
// (`fdi thresholds --shard`, MPI): the constructor makes the checks (InputError, and
// std::invalid_argument for bad options), run(r) is fault-free run r alone (seed
// run_seed(seed, r); safe to call from several threads with one scratch each), and reduce() the
// result of runs 0..count-1 from their peaks in run order: the same bits as
// monte_carlo_thresholds. It keeps references to its arguments: they must outlive it.
class FaultFreeRuns {
 public:
  FaultFreeRuns(const DesignSpec& design, const Model& model, const Scenario& scenario, const ThresholdOptions& options);
  std::size_t count() const { return options_.runs; }
  std::uint64_t seed() const { return seed_; }
  RunPeaks run(std::size_t r, ReplayScratch& scratch) const;
  ThresholdResult reduce(const std::vector<RunPeaks>& runs) const;

 private:
  const DesignSpec& design_;
  const Model& model_;
  const Scenario& scenario_;
  ThresholdOptions options_;
  std::uint64_t seed_ = 0;
  std::shared_ptr<const runtime::CompiledDesign> compiled_;
};
ThresholdResult log_thresholds(const DesignSpec& design, const std::vector<Log>& logs,
                               const ThresholdOptions& options = {});

// The design with the thresholds set (generators, then each observer output).
DesignSpec apply_thresholds(const DesignSpec& design, const ThresholdResult& result);

}  // namespace fdi

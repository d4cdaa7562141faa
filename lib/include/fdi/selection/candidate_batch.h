// The batch behind residual selection: for every candidate signature (achievable_signatures.h),
// design the least-order exact generator at the nominal point (exact_detection.h: detect the
// faults of the signature, decouple the others) and compute its robustness gamma
// (robustness.h) over the model's parameter box.
//
// Jobs are independent: candidate k is designed with seed `seed + k` and its gamma search is
// deterministic, so a candidate's result does not depend on the thread that computes it, on the
// number of threads, or on the other candidates. A pool of `threads` std::threads takes the
// candidates in index order from an atomic counter; each writes only its own slot. Sharding
// (shard k of N, 1-based) computes only the candidates with index % N == k - 1, so N runs on
// different machines together compute each candidate exactly once, with the same results as one
// run (merge them by index).
// Approximate candidates (`approximate`, `fdi select --method approximate`): candidate k is instead
// the approximate fault detection filter of its signature (approximate_detection.h, Procedure AFD
// of Varga 2017: the faults outside the signature and u, d decoupled exactly, w attenuated with
// the best fault-to-noise gap), with its beta, gamma_w, gap, gap_bound in `figures`; gamma is then
// the robustness of that filter over the box as for an exact one (it still decouples u, d at the
// nominal point). The plant must have w inputs (std::invalid_argument from the design otherwise).
// Cancellation: `cancel` is polled between and inside jobs; the result then has cancelled = true
// and some candidates not computed. Progress: `progress(done, total)` is called (serialised by a
// mutex, from the worker threads) after each job.
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fdi/selection/robustness.h"
#include "fdi/synthesis/approximate_detection.h"
#include "fdi/synthesis/exact_detection.h"

namespace fdi {

struct BatchOptions {
  int threads = 1;                   // >= 1
  int shard = 1, shards = 1;         // compute candidates with index % shards == shard - 1
  unsigned seed = 1;                 // candidate k is designed with seed + k
  // Base design options (detect/decouple/seed are set per candidate). Default: weak detection,
  // as the weak achievable signatures (strong = true would reject some of them).
  DetectionOptions detection = [] {
    DetectionOptions d;
    d.strong = false;
    return d;
  }();
  RobustnessOptions robustness;      // its `cancel` is replaced by BatchOptions::cancel
  // Approximate candidates (AFD filters) instead of exact ones; `approximate_options` gives freqs,
  // regularization, tol (detect/decouple/poles/seed are set per candidate: the poles
  // are detection.poles).
  bool approximate = false;
  ApproximateOptions approximate_options;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// The AFD measures of an approximate candidate (performance.h, approximate_detection.h).
struct ApproximateFigures {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double beta = nan, gamma_w = nan, gap = nan, gap_bound = nan;  // gap_bound NaN: not computable
  bool suboptimal = false;           // regularized (non-standard) design: status solved_suboptimal
  std::string kind;                  // "noise_free" | "standard" | "regularized"
  Index rdim = 0, basis_rows = 0;
  bool operator==(const ApproximateFigures&) const = default;
};

// The LMI figures of a robust candidate (robust_candidates.h: fdi select --include robust-lmi), of
// the filter as scaled for the selection (its smallest fault gain over the signature 1).
struct RobustLmiFigures {
  double gamma_guaranteed = 0.0;  // bounds ||(u, d, w) -> r||_inf (and r - scale Mr f) at every point of the box
  double scale = 1.0;             // the factor applied to the LMI's filter
  std::vector<int> detected;      // the fault subset it was designed for (0/1 over the faults)
  Index vertices = 0;
  std::string sdp_status;
  bool operator==(const RobustLmiFigures&) const = default;
};

struct CandidateResult {
  Index index = -1;
  bool computed = false;             // false: another shard's, or cancelled before it ran
  std::vector<int> signature;        // the requested signature
  Status status = Status::not_run;    // of the design (then of gamma)
  std::string message;
  ResidualGenerator generator;       // the nominal design (name "c<index+1>")
  Index order = -1;                  // its order (-1: not designed)
  RobustnessResult robustness;
  std::optional<ApproximateFigures> figures;  // approximate candidates only
  std::optional<RobustLmiFigures> robust_lmi;  // robust LMI candidates only (their generator is kept)
};

struct BatchResult {
  std::vector<std::string> faults;
  std::vector<CandidateResult> candidates;  // one per signature, by index
  bool cancelled = false;
};

// The detection options of candidate `index` (signature -> detect/decouple, seed + index).
DetectionOptions candidate_options(const FaultPlant& fp, const std::vector<int>& signature, Index index,
                                   const DetectionOptions& base, unsigned seed);
// The approximate options of candidate `index` (signature -> detect/decouple, poles, seed + index).
ApproximateOptions candidate_approximate_options(const FaultPlant& fp, const std::vector<int>& signature, Index index,
                                                 const BatchOptions& opt);
// The figures of an approximate design (its performance measures and kind).
ApproximateFigures approximate_figures(const ApproximateResult& r);
// One candidate (design + gamma), as a batch job computes it.
CandidateResult compute_candidate(const Model& model, const FaultPlant& fp, const std::vector<int>& signature,
                                  Index index, const BatchOptions& opt);
// std::invalid_argument for threads < 1, a bad shard, or signatures of the wrong size.
BatchResult run_batch(const Model& model, const FaultPlant& fp, const std::vector<std::vector<int>>& signatures,
                      const BatchOptions& opt = {});

}  // namespace fdi

// The residual selection study, after the candidate batch (candidate_batch.h) has designed every
// candidate and computed its robustness gamma over the parameter box (robustness.h):
//  0. unless keep_dc_blind, a candidate blind at DC to a fault of its signature (dc_blindness.h:
//     |R_fj(0)| <= tol::dc_blind ||R_fj||_inf) is not ranked: a step fault would not show the
//     isolation it claims;
//  1. the ranking: by ascending gamma (rank gamma), or by descending detection margin
//     mu = min_j |R_fj(0)| / gamma (rank margin, detection_margin.h), or by descending noise-aware
//     margin nu = min_j |R_fj(0)| s_j / (b + kappa sigma_r) for a scenario (rank noise_margin,
//     noise_margin.h), or, for approximate candidates, by descending gap = beta / gamma_w with
//     gamma the second key (rank gap); candidates not designed are not ranked, an infinite gamma
//     ranks last;
//  2. the selection by that ranking and the greedy minimum-count baseline (residual_selection.h),
//     the isolation matrix and isolability classes of the selected set (isolation_matrix.h);
//  3. every selected candidate designed again (deterministic: the batch's Q), tuned over its
//     basis combination (generator_tuning.h, BOBYQA, tune_budget evaluations) and its gamma
//     computed again; ranked by a margin, a tuning that lowers the margin (or leaves it unknown)
//     is undone, since the tuning evens the H-inf gains, not the margin. Approximate candidates
//     are designed again (the batch's Q) and not tuned: their combination of the nullspace is the
//     one that reaches the gap (another would lower it); their gamma is the batch's. Robust LMI
//     candidates (robust_candidates.h, appended to the batch) keep the batch's generator untuned:
//     their gains are the LMI's, which gamma_guaranteed certifies; their gamma is the batch's.
// The generators come out named r1, r2, ... in selection order. The result depends only on the
// batch and the options (not on threads or sharding: a merged batch gives the same study).
// Numerical outcomes come back as the status: failed when no candidate can be ranked, when rank
// noise_margin finds no candidate with a computable noise margin (noise_margin_unavailable), or
// when a selected candidate cannot be designed again. Cost: the batch's, plus per selected
// candidate one design, tune_budget generator evaluations and one gamma search.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fdi/selection/candidate_batch.h"
#include "fdi/selection/detection_margin.h"
#include "fdi/selection/isolation_matrix.h"
#include "fdi/selection/noise_margin.h"

namespace fdi {

// gap: approximate candidates (BatchOptions::approximate) by descending fault-to-noise gap
// (approximate_detection.h), ties (e.g. two noise-free candidates, gap +inf) by ascending gamma.
enum class SelectRank { gamma, margin, noise_margin, gap };
constexpr std::string_view to_string(SelectRank r) {
  return r == SelectRank::gamma ? "gamma" : r == SelectRank::margin ? "margin" : r == SelectRank::noise_margin ? "noise-margin" : "gap";
}
// "gamma", "margin", "noise-margin" or "gap"; nullopt otherwise.
std::optional<SelectRank> select_rank_from_string(std::string_view s);

// The scenario data of rank noise_margin (noise_margin.h).
struct NoiseSettings {
  std::string scenario;              // the scenario file (informative)
  double ts = 0.0;                   // the noise's sample time (the scenario's)
  std::vector<double> noise_std;     // per measured output, in output order (0: noise-free)
  std::map<std::string, double> input_peak;  // peak |u_i(t)| of the scenario's u/d inputs
  std::vector<double> fault_size;    // per fault, physical units
  std::vector<double> fault_unit;    // per fault, the physical size of one unit of the design (f_min or 1)
  double kappa = 3.0;                // peak factor of the residual noise std
  bool operator==(const NoiseSettings&) const = default;
};

struct SelectOptions {
  BatchOptions batch;                // the candidate batch's options
  int tune_budget = 200;             // BOBYQA evaluations per selected generator (0: no tuning)
  std::vector<double> output_scale;  // fault normalisation (fault_normalisation.h); empty: raw fault units
  SelectRank rank = SelectRank::gamma;
  NoiseSettings noise;               // with rank noise_margin only
  bool keep_dc_blind = false;        // rank candidates blind at DC to a fault of their signature (dc_blindness.h)
};

// The plant the candidates are designed on: the faults normalised to their minimum detectable
// size (fault_normalisation.h, element-wise reading) when output scales are given. Only the
// fault columns change, so the decoupling and gamma (u, d columns) do not; the scaling of each
// generator (smallest fault gain 1), hence the ranking, does. std::invalid_argument when
// output_scale does not have one positive finite value per output.
FaultPlant selection_plant(const Model& model, const std::vector<double>& output_scale);

// The plant of `model` at its nominal point for `fdi design` and `fdi select` (selection_plant
// starts from it): minimal_plant (fdi/analysis/minimal_plant.h), the minimal realization of a
// transfer-function model, a matrix model as written. Improper and higher-index descriptor plants
// (a singular E) are designed on their pencils: the nullspace basis, hence every generator, is
// proper (nullspace/left_nullspace.h); fault_plant standardizes only a proper descriptor plant.
StateSpace design_plant(const Model& model);

// A candidate the study ranks: designed, and gamma usable or unbounded.
bool ranked_candidate(const CandidateResult& c);
// The candidate's weakest-fault detection margin (detection_margin.h); NaN when not designed.
double candidate_margin(const CandidateResult& c);
// The noise-aware margin of generator g (signature, robustness r) for the scenario data n, the
// sizes converted to the design's fault units. A numerical outcome (an unstable generator:
// infinite noise variance) is the status and message of the result (weakest NaN);
// std::invalid_argument from noise_margin.h on misuse (e.g. ts <= 0).
NoiseMargin generator_noise_margin(const ResidualGenerator& g, const std::vector<int>& signature,
                                   const RobustnessResult& r, const NoiseSettings& n);

// What step 3 did to one selected candidate.
struct SelectTuning {
  Index candidate = -1;
  double gamma_before = 0.0, ratio_before = 0.0;   // the candidate's gamma and max/min gain ratio
  bool tuned = false;                              // the tuning ran (tune_budget > 0)
  Index free_parameters = 0;                       // of the tuning, when tuned
  long evaluations = 0;
  bool improved = false;                           // the tuned generator was kept
  std::string message;
  double ratio_after = 0.0, gamma_after = 0.0;
  double margin_before = 0.0, margin_after = 0.0;  // the ranking's margin (NaN: none)
  Index weakest_fault = -1;                        // of margin_after (-1: none)
};

struct SelectStudy {
  Status status = Status::failed;
  std::string message = "not computed";
  bool noise_margin_unavailable = false;  // failed because no candidate has a noise margin
  // Per candidate of the batch (by index).
  std::vector<double> margin;            // the ranking's margin (mu or nu; NaN: none)
  std::vector<std::optional<NoiseMargin>> noise;  // rank noise_margin: nu, b, sigma_r
  std::vector<std::string> noise_error;  // why a ranked candidate has no noise margin
  std::vector<Index> rank_of;            // position in the ranking (-1: not ranked)
  std::vector<std::vector<Index>> dc_blind;  // faults of the signature blind at DC (dc_blindness.h);
                                             // not ranked unless keep_dc_blind
  // Candidate indices.
  std::vector<Index> ranking, selected, removed, greedy_selected;
  BoolMatrix isolation, greedy_isolation;           // of the selected / greedy set
  std::vector<std::vector<Index>> classes;           // isolability classes (fault indices)
  std::vector<ResidualGenerator> generators;         // the selected (tuned) ones, r1, r2, ...
  std::vector<SelectTuning> tuning;                  // one per selected candidate
  std::vector<ApproximateFigures> figures;           // rank gap: one per selected candidate
};

// Steps 1-3 for the complete batch (one run, or the merged shards) computed on `fp`
// (selection_plant()) of `model` with options.batch.
SelectStudy select_study(const Model& model, const FaultPlant& fp, const BatchResult& batch, const SelectOptions& options);

// ", poles -5,-6+1j" / ", sdeg -5" (the residual poles asked for, for reports); empty for the
// synthesis default.
std::string pole_note(const PoleSpec& poles);

}  // namespace fdi

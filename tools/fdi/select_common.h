// Shared by `fdi select` (select.cpp, where they are defined) and `fdi merge` (merge.cpp): the
// selection's options as recorded in the design and in the partial files of --shard, the
// candidate table, and the printing of the study after the batch (fdi/selection/select_study.h).
#pragma once

#include <string>
#include <vector>

#include "cli.h"
#include "fdi/selection/candidate_batch.h"
#include "fdi/selection/robust_candidates.h"
#include "fdi/selection/select_study.h"

namespace fdi::cli {

// The selection's options as recorded in selection.options and in the partial files.
json batch_options_json(const SelectOptions& o);
// The inverse of batch_options_json (InputError naming `path` and the key on a bad entry).
void batch_options_from_json(const json& j, const std::string& path, SelectOptions& o);
json candidate_json(const CandidateResult& c, const ParameterSet& ps);
// The inverse of candidate_json (InputError naming `path` and `key` on a bad entry): what a part
// file or an MPI rank hands over; the generator is not carried (the study designs it again).
CandidateResult candidate_from_json(const json& c, const std::string& path, const std::string& key, const ParameterSet& ps);
// fdi::selection_plant() with its std::invalid_argument as a UsageError naming `what`.
FaultPlant checked_selection_plant(const Model& model, const std::vector<double>& output_scale, const std::string& what);
// The study (select_study.h) on the complete batch, its design file (from_selection.h, with the
// study's table under "selection") and the report on stdout.
// --include robust-lmi (robust_candidates.h): the plan, every filter attempted and the time of the
// filters; the batch then holds the robust candidates after the nullspace ones.
struct RobustIncluded {
  const RobustCandidatePlan* plan = nullptr;
  std::vector<RobustCandidateAttempt> attempts;
  double seconds = 0.0;
};
void finish_selection(const Model& model, const FaultPlant& fp, const BatchResult& batch, const SelectOptions& opt,
                      const std::string& out, bool as_json, double seconds, const RobustIncluded* robust = nullptr);
void check_output_path(const std::string& out);

}  // namespace fdi::cli

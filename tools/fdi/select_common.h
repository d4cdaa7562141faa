// Shared by `fdi select` (select.cpp, where they are defined) and `fdi merge` (merge.cpp): the
// selection's options as recorded in the design and in the partial files of --shard, the
// candidate table, and the steps after the batch (selection, isolation matrix, tuning, file).
#pragma once

#include <string>
#include <vector>

#include "cli.h"
#include "fdi/selection/candidate_batch.h"

namespace fdi::cli {

// What `fdi select` decides after the batch, besides the batch's own options.
struct SelectionSettings {
  int tune_budget = 200;            // BOBYQA evaluations per selected generator (0: no tuning)
  std::vector<double> output_scale; // fault normalisation (seed 001 IV.C); empty: raw fault units
  std::string rank = "gamma";       // "gamma" (seed 001) or "margin" (detection_margin.h)
};

json batch_options_json(const BatchOptions& o, const SelectionSettings& s);
// The inverse of batch_options_json (InputError naming `path` and the key on a bad entry).
void batch_options_from_json(const json& j, const std::string& path, BatchOptions& o, SelectionSettings& s);
json candidate_json(const CandidateResult& c, const ParameterSet& ps);
FaultPlant selection_plant(const Model& model, const std::vector<double>& output_scale, const std::string& what);
void finish_selection(const Model& model, const FaultPlant& fp, const BatchResult& batch, const BatchOptions& opt,
                      const SelectionSettings& settings, const std::string& out, bool as_json, double seconds);
void check_output_path(const std::string& out);

}  // namespace fdi::cli

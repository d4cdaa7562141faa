// fdi merge PART1.json PART2.json ... -o DESIGN.json [--model MODEL.toml] [--json]
//
// Joins the partial files of `fdi select --shard k/N` (format fdi-select-part/1) and finishes
// the selection exactly as an unsharded `fdi select` would (select.cpp: selection, isolation
// matrix, tuning, design file). This file reads the JSON; the join and its checks are
// fdi/selection/select_parts.h. Checks, each a bad-input error (exit 2) naming the file and key:
// the same format, model checksum, options, faults, candidate signatures and N in every part;
// the shards 1..N each given once; every candidate computed by exactly one part. The model is
// read again (from --model, or the path recorded in the parts) and must have the recorded
// SHA-256.
// The parts of `fdi thresholds --shard` and `fdi evaluate --shard` (fdi-thresholds-part/1,
// fdi-evaluate-part/1) are joined by batch_parts.h and finished by their command: the design
// with thresholds, or the report of evaluate (into -o), as one run writes it.
#include <fstream>
#include <iostream>
#include <memory>

#include "batch_parts.h"
#include "cli.h"
#include "fdi/core/input_error.h"
#include "fdi/selection/candidate_batch.h"
#include "fdi/selection/select_parts.h"
#include "select_common.h"

namespace fdi::cli {

namespace {

struct Args {
  std::vector<std::string> parts;
  std::string out, model;
  bool as_json = false;
};

json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path, "", "cannot read the file");
  try {
    return json::parse(f);
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

const json& need(const json& j, const std::string& path, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw InputError(path, key, "missing");
  return j.at(key);
}

void run(const Args& a) {
  if (a.parts.empty()) throw UsageError("merge: give the partial files of fdi select|thresholds|evaluate --shard");
  check_output_path(a.out);
  std::vector<json> files;
  for (const auto& p : a.parts) files.push_back(read_json(p));
  const std::string format = files.front().is_object() ? files.front().value("format", "") : "";
  if (format == "fdi-thresholds-part/1" || format == "fdi-evaluate-part/1") {
    if (!a.model.empty()) throw UsageError("merge: --model only for the parts of fdi select");
    const JoinedParts joined = join_parts(a.parts, files, format);
    if (format == "fdi-thresholds-part/1") merge_thresholds(joined, a.out, a.as_json);
    else merge_evaluate(joined, a.out, a.as_json);
    return;
  }
  for (std::size_t p = 0; p < files.size(); ++p) {
    const json& j = files[p];
    const std::string& path = a.parts[p];
    if (!j.is_object() || j.value("format", "") != "fdi-select-part/1")
      throw InputError(path, "format",
                       "not a partial file of fdi select, thresholds or evaluate --shard (fdi-select-part/1 as " +
                           a.parts[0] + ")");
    for (const char* k : {"model", "options", "shard", "faults", "signatures", "candidates"}) (void)need(j, path, k);
  }
  // The headers, typed (fdi/selection/select_parts.h checks them against each other).
  std::vector<SelectPart> parts(files.size());
  for (std::size_t p = 0; p < files.size(); ++p) {
    const json& j = files[p];
    SelectPart& part = parts[p];
    part.label = a.parts[p];
    part.model_sha256 = p == 0 ? need(j["model"], part.label, "sha256").get<std::string>() : j["model"].value("sha256", "");
    part.options = j["options"].dump();
    const json& sh = j["shard"];
    if (!sh.is_array() || sh.size() != 2) {
      if (p == 0) throw InputError(part.label, "shard", "must be [k, N]");
      throw InputError(part.label, "shard", "not a shard of " + std::to_string(parts[0].shards));
    }
    try {
      part.shard = sh[0].get<int>();
      part.shards = sh[1].get<int>();
      part.faults = j["faults"].get<std::vector<std::string>>();
      part.signatures = j["signatures"].get<std::vector<std::vector<int>>>();
    } catch (const json::exception& e) {
      throw InputError(part.label, "", std::string("malformed part: ") + e.what());
    }
  }
  try {
    check_select_parts(parts);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("merge: ") + e.what());
  }

  const json& first = files.front();
  const std::string model_path = a.model.empty() ? need(first["model"], a.parts[0], "file").get<std::string>() : a.model;
  const Model model = Model::load(model_path);
  if (model.sha256() != parts[0].model_sha256) throw InputError(model_path, "", "SHA-256 differs from the one the parts were computed for");
  SelectOptions so;
  batch_options_from_json(first["options"], a.parts[0], so);
  const FaultPlant fp = checked_selection_plant(model, so.output_scale, a.parts[0] + ": options.output_scale");
  if (parts[0].faults != fp.faults) throw InputError(a.parts[0], "faults", "not the model's faults");

  for (std::size_t p = 0; p < files.size(); ++p) {
    const json& list = files[p]["candidates"];
    for (std::size_t i = 0; i < list.size(); ++i)
      parts[p].candidates.push_back(
          candidate_from_json(list[i], a.parts[p], "candidates[" + std::to_string(i) + "]", model.parameters()));
  }
  BatchResult batch;
  try {
    batch = merge_select_parts(parts);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("merge: ") + e.what());
  }
  finish_selection(model, fp, batch, so, a.out, a.as_json, 0.0);
}

void add(CLI::App& app) {
  auto* cmd = app.add_subcommand("merge", "Merge the partial files of fdi select|thresholds|evaluate --shard and finish the command");
  auto a = std::make_shared<Args>();
  cmd->add_option("PARTS", a->parts, "partial files (fdi-select-part/1, fdi-thresholds-part/1, fdi-evaluate-part/1), one per shard")->required();
  cmd->add_option("-o,--output", a->out, "file to write: the design (select, thresholds), the report (evaluate)")->required();
  cmd->add_option("--model", a->model, "model file (default: the path recorded in the parts)");
  cmd->add_flag("--json", a->as_json, "print the result as JSON (as fdi select --json)");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(36, add);

}  // namespace
}  // namespace fdi::cli

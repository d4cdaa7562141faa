// fdi merge PART1.json PART2.json ... -o DESIGN.json [--model MODEL.toml] [--json]
//
// Joins the partial files of `fdi select --shard k/N` (format fdi-select-part/1) and finishes
// the selection exactly as an unsharded `fdi select` would (select.cpp: selection, isolation
// matrix, tuning, design file). Checks, each a bad-input error (exit 2) naming the file and key:
// the same format, model checksum, options, faults, candidate signatures and N in every part;
// the shards 1..N each given once; every candidate computed by exactly one part. The model is
// read again (from --model, or the path recorded in the parts) and must have the recorded
// SHA-256.
#include <fstream>
#include <iostream>
#include <memory>

#include "cli.h"
#include "fdi/core/input_error.h"
#include "fdi/selection/candidate_batch.h"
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

double number_of(const json& j, const std::string& path, const std::string& key) {
  if (j.is_null()) return std::numeric_limits<double>::infinity();  // written for a non-finite value
  if (!j.is_number()) throw InputError(path, key, "must be a number");
  return j.get<double>();
}

CandidateResult candidate_from_json(const json& c, const std::string& path, const std::string& key,
                                    const ParameterSet& ps) {
  CandidateResult r;
  try {
    r.index = c.at("index").get<Index>();
    r.signature = c.at("signature").get<std::vector<int>>();
    r.message = c.at("message").get<std::string>();
    r.order = c.at("order").is_null() ? -1 : c.at("order").get<Index>();
    const std::string st = c.at("status").get<std::string>();
    bool known = false;
    for (Status s : {Status::solved, Status::solved_inaccurate, Status::no_solution, Status::infeasible,
                     Status::unbounded, Status::failed})
      if (to_string(s) == st) {
        r.status = s;
        known = true;
      }
    if (!known) throw InputError(path, key + ".status", "unknown status '" + st + "'");
    RobustnessResult& g = r.robustness;
    g.gamma = number_of(c.at("gamma"), path, key + ".gamma");
    g.lower_bound = number_of(c.at("gamma_lower_bound"), path, key + ".gamma_lower_bound");
    g.exact = c.at("gamma_exact_zero").get<bool>();
    g.scale = number_of(c.at("scale"), path, key + ".scale");
    g.evaluations = c.at("evaluations").get<long>();
    g.peak_frequency = number_of(c.at("peak_frequency"), path, key + ".peak_frequency");
    for (const auto& v : c.at("fault_gain_dc")) r.generator.fault_dc_gain.push_back(number_of(v, path, key + ".fault_gain_dc"));
    const json& m = c.at("maximiser");
    if (!m.empty()) {
      g.maximiser.resize(static_cast<Index>(ps.num_uncertain()));
      for (std::size_t i = 0; i < ps.num_uncertain(); ++i)
        g.maximiser(static_cast<Index>(i)) = m.at(ps.uncertain_names()[i]).get<double>();
    }
    for (const auto& [name, v] : c.at("input_gain").items()) {
      g.inputs.push_back(name);
      g.input_gain.push_back(number_of(v, path, key + ".input_gain." + name));
    }
    if (c.contains("dominant_input")) {
      const std::string d = c.at("dominant_input").get<std::string>();
      for (std::size_t i = 0; i < g.inputs.size(); ++i)
        if (g.inputs[i] == d) g.dominant_input = static_cast<Index>(i);
      g.input_groups.assign(g.inputs.size(), "");
      if (g.dominant_input >= 0) g.input_groups[static_cast<std::size_t>(g.dominant_input)] = c.at("dominant_group").get<std::string>();
    }
  } catch (const json::exception& e) {
    throw InputError(path, key, std::string("malformed candidate: ") + e.what());
  }
  r.computed = true;
  return r;
}

void run(const Args& a) {
  if (a.parts.empty()) throw UsageError("merge: give the partial files of fdi select --shard");
  check_output_path(a.out);
  std::vector<json> parts;
  for (const auto& p : a.parts) {
    json j = read_json(p);
    if (!j.is_object() || j.value("format", "") != "fdi-select-part/1")
      throw InputError(p, "format", "not a partial file of fdi select --shard (fdi-select-part/1)");
    for (const char* k : {"model", "options", "shard", "faults", "signatures", "candidates"}) (void)need(j, p, k);
    parts.push_back(std::move(j));
  }
  const json& first = parts.front();
  const std::string sha = need(first["model"], a.parts[0], "sha256").get<std::string>();
  const json& shard0 = first["shard"];
  if (!shard0.is_array() || shard0.size() != 2) throw InputError(a.parts[0], "shard", "must be [k, N]");
  const int n = shard0[1].get<int>();
  std::vector<int> seen_shard(static_cast<std::size_t>(n) + 1, 0);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const json& j = parts[p];
    const std::string& path = a.parts[p];
    if (j["model"].value("sha256", "") != sha) throw InputError(path, "model.sha256", "differs from " + a.parts[0] + " (another model)");
    if (j["options"] != first["options"]) throw InputError(path, "options", "differ from " + a.parts[0] + " (" + first["options"].dump() + ")");
    if (j["faults"] != first["faults"]) throw InputError(path, "faults", "differ from " + a.parts[0]);
    if (j["signatures"] != first["signatures"]) throw InputError(path, "signatures", "differ from " + a.parts[0]);
    const json& sh = j["shard"];
    if (!sh.is_array() || sh.size() != 2 || sh[1].get<int>() != n) throw InputError(path, "shard", "not a shard of " + std::to_string(n));
    const int k = sh[0].get<int>();
    if (k < 1 || k > n) throw InputError(path, "shard", "k out of range");
    if (seen_shard[static_cast<std::size_t>(k)]++) throw InputError(path, "shard", "shard " + std::to_string(k) + "/" + std::to_string(n) + " given twice");
  }
  for (int k = 1; k <= n; ++k)
    if (!seen_shard[static_cast<std::size_t>(k)]) throw UsageError("merge: shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing");

  const std::string model_path = a.model.empty() ? need(first["model"], a.parts[0], "file").get<std::string>() : a.model;
  const Model model = Model::load(model_path);
  if (model.sha256() != sha) throw InputError(model_path, "", "SHA-256 differs from the one the parts were computed for");
  BatchOptions o;
  SelectionSettings settings;
  batch_options_from_json(first["options"], a.parts[0], o, settings);
  const FaultPlant fp = selection_plant(model, settings.output_scale, a.parts[0] + ": options.output_scale");
  const auto S = first["signatures"].get<std::vector<std::vector<int>>>();
  if (first["faults"].get<std::vector<std::string>>() != fp.faults) throw InputError(a.parts[0], "faults", "not the model's faults");


  BatchResult batch;
  batch.faults = fp.faults;
  batch.candidates.resize(S.size());
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const json& list = parts[p]["candidates"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "candidates[" + std::to_string(i) + "]";
      CandidateResult c = candidate_from_json(list[i], a.parts[p], key, model.parameters());
      if (c.index < 0 || static_cast<std::size_t>(c.index) >= S.size()) throw InputError(a.parts[p], key + ".index", "out of range");
      if (c.signature != S[static_cast<std::size_t>(c.index)]) throw InputError(a.parts[p], key + ".signature", "not the signature of candidate " + std::to_string(c.index));
      if (static_cast<int>(c.index % n) != parts[p]["shard"][0].get<int>() - 1)
        throw InputError(a.parts[p], key + ".index", "candidate " + std::to_string(c.index) + " does not belong to this shard");
      if (batch.candidates[static_cast<std::size_t>(c.index)].computed)
        throw InputError(a.parts[p], key + ".index", "candidate " + std::to_string(c.index) + " given twice");
      batch.candidates[static_cast<std::size_t>(c.index)] = std::move(c);
    }
  }
  for (std::size_t k = 0; k < S.size(); ++k)
    if (!batch.candidates[k].computed) throw UsageError("merge: candidate " + std::to_string(k) + " is in no part (incomplete shard?)");
  finish_selection(model, fp, batch, o, settings, a.out, a.as_json, 0.0);
}

void add(CLI::App& app) {
  auto* cmd = app.add_subcommand("merge", "Merge the partial files of fdi select --shard and finish the selection");
  auto a = std::make_shared<Args>();
  cmd->add_option("PARTS", a->parts, "partial files (fdi-select-part/1), one per shard")->required();
  cmd->add_option("-o,--output", a->out, "design file to write (fdi-design/1)")->required();
  cmd->add_option("--model", a->model, "model file (default: the path recorded in the parts)");
  cmd->add_flag("--json", a->as_json, "print the result as JSON (as fdi select --json)");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(36, add);

}  // namespace
}  // namespace fdi::cli

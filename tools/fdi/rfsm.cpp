// fdi rfsm MODEL.toml [--json] [--log LOG.csv]: the robust fault signature matrix of the model's
// analytical redundancy relations (Touati et al. 2012, section 4, Table 1; fdi/arr/signature_matrix.h):
// per fault and per uncertain parameter (parametric fault) its signature over the residuals,
// detectability and isolability; with --log also the minimum detectable and isolable sizes along
// that log (the seed's 2 min / 2 max rule; parametric faults as relative changes theta).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "fdi/arr/signature_matrix.h"
#include "fdi/core/status.h"
#include "fdi/evaluation/log_file.h"

namespace fdi::cli {

// From arr.cpp.
void add_arr_options(CLI::App* cmd, arr::RelationOptions& r, arr::EvaluationOptions& e);
arr::RelationSet make_relations(const std::string& model_path, const arr::RelationOptions& r, const arr::EvaluationOptions& e);
Matrix known_signals(const arr::RelationSet& set, const Log& log, double& ts);
void check_filter_bandwidth(double bandwidth, double ts, const char* ts_source);

namespace {

struct Args {
  std::string model, log;
  arr::RelationOptions relations;
  arr::EvaluationOptions evaluation;
  bool as_json = false;
};

void run(const Args& a) {
  const arr::RelationSet set = make_relations(a.model, a.relations, a.evaluation);
  arr::SignatureMatrix m;
  Log log;
  Matrix z;
  double ts = 0;
  if (!a.log.empty()) {
    log = read_log(a.log);
    z = known_signals(set, log, ts);
    check_filter_bandwidth(a.evaluation.bandwidth, ts, "the log's sample time");
  }
  try {
    m = arr::robust_fault_signature_matrix(set);
    if (!a.log.empty()) {
      arr::sizes_along_log(m, set, z, ts, a.evaluation);
    }
  } catch (const NumericalError& e) {
    throw NumericalFailure(e.what());
  }
  if (a.as_json) {
    json rows = json::array(), rel = json::array();
    for (const auto& r : set.relations()) rel.push_back({{"name", r.name}, {"relation", r.text + " = 0"}, {"certified", r.certified}});
    for (const auto& r : m.rows) {
      json sig = json::array();
      for (bool b : r.signature) sig.push_back(b ? 1 : 0);
      json j = {{"name", r.name}, {"kind", r.parametric ? "parameter" : "fault"}, {"signature", sig},
                {"detectable", r.detectable}, {"isolable", r.isolable}};
      if (!r.parametric) {
        json g = json::array();
        for (Index k = 0; k < r.gain.size(); ++k) g.push_back(number(r.gain(k)));
        j["static_gain"] = g;
      }
      if (!a.log.empty()) {
        j["min_detectable"] = number(r.min_detectable);
        j["min_detectable_best"] = number(r.min_detectable_best);
        j["min_isolable"] = number(r.min_isolable);
      }
      rows.push_back(j);
    }
    json out = {{"residuals", m.residuals}, {"relations", rel}, {"rows", rows}};
    if (!a.log.empty()) out["log"] = a.log;
    std::cout << out.dump(2) << "\n";
    return;
  }
  for (const auto& r : set.relations()) std::printf("%-4s %s = 0\n", r.name.c_str(), r.text.c_str());
  std::printf("\n%-16s", "fault");
  for (const auto& n : m.residuals) std::printf(" %4s", n.c_str());
  std::printf("   Db   Ib");
  if (!a.log.empty()) std::printf(" %12s %12s %12s", "Dbc (sure)", "Dbc (best)", "Ibc");
  std::printf("\n");
  for (const auto& r : m.rows) {
    std::printf("%-16s", (r.name + (r.parametric ? " (p)" : "")).c_str());
    for (bool b : r.signature) std::printf(" %4d", b ? 1 : 0);
    std::printf(" %4d %4d", r.detectable ? 1 : 0, r.isolable ? 1 : 0);
    if (!a.log.empty()) std::printf(" %12.4g %12.4g %12.4g", r.min_detectable, r.min_detectable_best, r.min_isolable);
    std::printf("\n");
  }
  if (!a.log.empty()) std::printf("sizes along %s; parametric (p) rows as relative change theta\n", a.log.c_str());
}

void add_rfsm(CLI::App& app) {
  auto* cmd = app.add_subcommand("rfsm", "Robust fault signature matrix of the model's analytical redundancy relations");
  auto a = std::make_shared<Args>();
  cmd->add_option("MODEL", a->model, "model file (fdi-model/1, continuous time)")->required();
  cmd->add_option("--log", a->log, "log file: minimum detectable and isolable sizes along it");
  add_arr_options(cmd, a->relations, a->evaluation);
  cmd->add_flag("--json", a->as_json, "print one JSON object {\"residuals\", \"rows\": [...]}");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(93, add_rfsm);

}  // namespace
}  // namespace fdi::cli

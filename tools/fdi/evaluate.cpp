// fdi evaluate DESIGN.json MODEL.toml --scenario A.toml [--scenario B.toml ...] --runs N
// fdi evaluate DESIGN.json --logs a.csv,b.csv --labels SCEN.toml
// Detection delay, missed detections, false alarm rate and the isolation confusion matrix of a
// design over labelled runs: Monte Carlo simulations of each scenario (its own parameter choice
// and noise, seed run_seed(seed, r) for run r), labelled with the scenario's faults; or logs
// labelled with the faults of a scenario (e.g. the one they were simulated from).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "fdi/core/status.h"
#include "fdi/evaluation/metrics.h"
#include "fdi/evaluation/simulation.h"
#include "fdi/evaluation/thresholds.h"
#include "fdi/model/model_file.h"

namespace fdi::cli {
namespace {

struct Args {
  std::string design, model, logs, labels;
  std::vector<std::string> scenarios;
  std::size_t runs = 20;
  double grace = 0.0;
  std::int64_t seed = -1;
  bool as_json = false;
};

std::vector<FaultLabel> labels_of(const Scenario& s) {
  std::vector<FaultLabel> v;
  for (const auto& f : s.faults) v.push_back({f.name, f.start, std::min(f.end, s.duration)});
  return v;
}

void run(const Args& a) {
  const DesignSpec spec = read_design(a.design);
  const auto compiled = compile_design(spec, a.design);
  std::vector<LabelledRun> runs;
  ReplayOptions ro;
  ro.trace = true;
  if (!a.logs.empty()) {
    if (a.labels.empty()) throw UsageError("evaluate: --logs needs --labels SCEN.toml (the faults of the logs)");
    const auto labels = labels_of(load_scenario(a.labels));
    std::stringstream ss(a.logs);
    for (std::string p; std::getline(ss, p, ',');) {
      if (p.empty()) continue;
      runs.push_back(labelled_run(p, replay(*compiled, read_log(p), ro), labels));
    }
  } else {
    if (a.model.empty() || a.scenarios.empty())
      throw UsageError("evaluate: give MODEL.toml and --scenario SCEN.toml (or --logs with --labels)");
    if (a.runs < 1) throw UsageError("--runs: must be >= 1");
    if (a.runs > kMaxMonteCarloRuns) throw UsageError("--runs: at most " + std::to_string(kMaxMonteCarloRuns) + " Monte Carlo runs per scenario (the documented limit), asked for " + std::to_string(a.runs));
    const Model model = Model::load(a.model);
    for (const auto& sp : a.scenarios) {
      const Scenario s = load_scenario(sp);
      const std::uint64_t seed = a.seed >= 0 ? static_cast<std::uint64_t>(a.seed) : s.seed;
      for (std::size_t r = 0; r < a.runs; ++r) {
        ScenarioRunOptions opt;
        opt.seed = run_seed(seed, r);
        ScenarioRun sim;
        try {
          sim = simulate_scenario(model, s, opt);
        } catch (const NumericalError& e) {
          throw NumericalFailure(e.what());
        }
        runs.push_back(labelled_run(sp + "#" + std::to_string(r), replay(*compiled, sim.log, ro), labels_of(s)));
      }
    }
  }
  MetricsOptions mo;
  mo.grace = a.grace;
  const Metrics m = evaluate_runs(compiled->design().faults, runs, mo);

  if (a.as_json) {
    json j;
    j["runs"] = runs.size();
    j["labels"] = m.labels;
    j["detected"] = m.detected;
    j["missed"] = m.missed;
    j["correct"] = m.correct;
    j["exact"] = m.exact;
    j["mean_delay"] = m.mean_delay;
    j["max_delay"] = m.max_delay;
    j["false_alarms"] = m.false_alarms;
    j["false_alarm_runs"] = m.false_alarm_runs;
    j["fault_free_time"] = m.fault_free_time;
    j["false_alarm_rate"] = m.false_alarm_rate;
    j["faults"] = m.faults;
    std::vector<std::string> cols = m.faults;
    cols.push_back("none");
    j["confusion_columns"] = cols;
    j["confusion"] = m.confusion;
    json out = json::array();
    for (const auto& o : m.outcomes)
      out.push_back({{"run", runs[o.run].name}, {"fault", o.label.fault}, {"start", o.label.start},
                     {"end", o.label.end}, {"detected", o.detected}, {"delay", o.detected ? json(o.delay) : json(nullptr)},
                     {"isolated", o.isolated}, {"correct", o.correct}, {"exact", o.exact}});
    j["outcomes"] = out;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("%zu runs, %zu labelled faults: %zu detected, %zu missed; isolated correctly %zu (exactly %zu)\n",
              runs.size(), m.labels, m.detected, m.missed, m.correct, m.exact);
  std::printf("detection delay: mean %.4g s, max %.4g s\n", m.mean_delay, m.max_delay);
  std::printf("false alarms: %zu in %.4g s of fault-free time (%.4g per s), in %zu runs\n", m.false_alarms,
              m.fault_free_time, m.false_alarm_rate, m.false_alarm_runs);
  std::printf("confusion (rows: true fault, columns: isolated)\n%-12s", "");
  for (const auto& f : m.faults) std::printf(" %8.8s", f.c_str());
  std::printf(" %8s\n", "none");
  for (std::size_t i = 0; i < m.faults.size(); ++i) {
    std::size_t total = 0;
    for (auto c : m.confusion[i]) total += c;
    if (!total) continue;
    std::printf("%-12.12s", m.faults[i].c_str());
    for (auto c : m.confusion[i]) std::printf(" %8zu", c);
    std::printf("\n");
  }
}

void add_evaluate(CLI::App& app) {
  auto* cmd = app.add_subcommand("evaluate", "Detection delay, missed detections, false alarms and isolation confusion over labelled runs");
  auto a = std::make_shared<Args>();
  cmd->add_option("DESIGN", a->design, "design file (fdi-design/1) with thresholds")->required();
  cmd->add_option("MODEL", a->model, "model file, for simulated runs");
  cmd->add_option("--scenario", a->scenarios, "scenario(s) to simulate; their faults are the labels");
  cmd->add_option("--runs", a->runs, "Monte Carlo runs per scenario (default 20)");
  cmd->add_option("--seed", a->seed, "seed (default: each scenario's)");
  cmd->add_option("--logs", a->logs, "recorded logs instead, comma-separated");
  cmd->add_option("--labels", a->labels, "scenario whose faults label the logs");
  cmd->add_option("--grace", a->grace, "seconds after a fault's end its detection still counts (default 0)");
  cmd->add_flag("--json", a->as_json, "print one JSON object");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(95, add_evaluate);

}  // namespace
}  // namespace fdi::cli

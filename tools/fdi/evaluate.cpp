// fdi evaluate DESIGN.json MODEL.toml --scenario A.toml [--scenario B.toml ...] --runs N
// fdi evaluate DESIGN.json --logs a.csv,b.csv --labels SCEN.toml
// Detection delay, missed detections, false alarm rate and the isolation confusion matrix of a
// design over labelled runs: Monte Carlo simulations of each scenario (its own parameter choice
// and noise, seed run_seed(seed, r) for run r), labelled with the scenario's faults; or logs
// labelled with the faults of a scenario (e.g. the one they were simulated from).
// The simulated runs are work items (work_items.h): --threads per process, --shard k/N -o PART
// for a job array (joined by fdi merge, batch_parts.h), the ranks of mpirun; the report is the
// same for any of them (run r of scenario s is item s x runs + r, seeded by its index).
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli.h"
#include "fdi/core/status.h"
#include "fdi/evaluation/chi_square.h"
#include "fdi/evaluation/metrics.h"
#include "fdi/evaluation/simulation.h"
#include "fdi/evaluation/thresholds.h"
#include "fdi/model/model_file.h"
#include "batch_parts.h"
#include "fdi/core/input_error.h"
#include "work_items.h"

namespace fdi::cli {
namespace {

struct Args {
  std::string design, model, logs, labels, shard, out;
  unsigned threads = 1;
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

// The statistical keys of CONTRACTS section 11 (issue 19). The exact 99 % interval of a Poisson
// mean from a count n (Garwood) by chi-square quantiles.
std::pair<double, double> poisson_interval99(std::size_t n) {
  const double lo = n ? 0.5 * chi2_quantile_sf(0.995, 2.0 * static_cast<double>(n)) : 0.0;
  return {lo, 0.5 * chi2_quantile_sf(0.005, 2.0 * static_cast<double>(n) + 2.0)};
}

// What thresholds from theory promise for the decision (any row's alarm): the recorded per-row
// false-alarm probability P per sample (fdi thresholds --evaluation chi2/cusum/glr), for R rows with
// thresholds R P / ts alarms per second (independent rows), mtbfa its inverse. Null when the
// design's thresholds are not the recorded ones (set by Monte Carlo runs or logs, or edited since).
json theory_of(const runtime::Design& d) {
  json none = {{"false_alarm_rate", nullptr}, {"mtbfa", nullptr}, {"rule", nullptr}};
  if (!d.provenance || d.provenance->extra_json.empty() || !d.sample_time || !(*d.sample_time > 0)) return none;
  const json extra = json::parse(d.provenance->extra_json, nullptr, false);
  if (!extra.is_object() || !extra.contains("thresholds_theory")) return none;
  const json& t = extra["thresholds_theory"];
  std::vector<double> now;
  for (const auto& g : d.generators)
    if (g.threshold) now.push_back(*g.threshold);
  for (const auto& o : d.observers) now.insert(now.end(), o.thresholds.begin(), o.thresholds.end());
  if (!t.is_object() || !t.contains("thresholds") || !t["thresholds"].is_array() || !t.contains("false_alarm_rate") ||
      !t["false_alarm_rate"].is_number() || t["thresholds"].size() != now.size() || now.empty())
    return none;
  for (std::size_t i = 0; i < now.size(); ++i)
    if (!t["thresholds"][i].is_number() || t["thresholds"][i].get<double>() != now[i]) return none;
  const double P = t["false_alarm_rate"].get<double>();
  const double rate = static_cast<double>(now.size()) * P / *d.sample_time;
  return {{"false_alarm_rate", rate}, {"mtbfa", 1.0 / rate}, {"per_sample", P}, {"rows", now.size()},
          {"rule", t.value("rule", "")}};
}

// mtbfa, the intervals, detection_delay {detected, mean, max, ci99} and theory into j.
void statistical_keys(json& j, const Metrics& m, const runtime::Design& d) {
  j["mtbfa"] = m.false_alarms ? json(m.fault_free_time / static_cast<double>(m.false_alarms)) : json(nullptr);
  if (m.fault_free_time > 0) {
    const auto [lo, hi] = poisson_interval99(m.false_alarms);
    j["false_alarm_rate_ci99"] = {lo / m.fault_free_time, hi / m.fault_free_time};
    j["mtbfa_ci99"] = {m.fault_free_time / hi, lo > 0 ? json(m.fault_free_time / lo) : json(nullptr)};
  }
  std::vector<double> delay;
  for (const auto& o : m.outcomes)
    if (o.detected) delay.push_back(o.delay);
  json dd = {{"detected", delay.size()}, {"mean", nullptr}, {"max", nullptr}, {"ci99", nullptr}};
  if (!delay.empty()) {
    double s = 0, s2 = 0;
    for (double x : delay) s += x;
    const double n = static_cast<double>(delay.size()), mean = s / n;
    for (double x : delay) s2 += (x - mean) * (x - mean);
    dd["mean"] = m.mean_delay;
    dd["max"] = m.max_delay;
    if (delay.size() > 1) {
      const double half = 2.576 * std::sqrt(s2 / (n - 1) / n);
      dd["ci99"] = {mean - half, mean + half};
    }
  }
  j["detection_delay"] = dd;
  j["theory"] = theory_of(d);
}

// The arguments that decide the result, as a part file records them (batch_parts.h).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Args, design, model, scenarios, runs, seed, grace)

// A 0/1 sequence as run lengths, starting with a run of zeros: 0001100 -> [3, 2, 2].
json run_lengths(const std::vector<std::uint8_t>& v) {
  json r = json::array();
  std::uint8_t current = 0;
  std::size_t n = 0;
  for (std::uint8_t b : v) {
    const std::uint8_t bit = b ? 1 : 0;
    if (bit != current) {
      r.push_back(n);
      current = bit;
      n = 0;
    }
    ++n;
  }
  r.push_back(n);
  return r;
}

std::vector<std::uint8_t> from_run_lengths(const json& r) {
  std::vector<std::uint8_t> v;
  std::uint8_t bit = 0;
  for (const json& n : r) {
    v.insert(v.end(), n.get<std::size_t>(), bit);
    bit ^= 1;
  }
  return v;
}

// A labelled run as the text of a work item, and back (exact: shortest round-trip numbers).
std::string run_text(const LabelledRun& r) {
  json labels = json::array(), time = json::array(), sets = json::array();
  for (const auto& l : r.labels) labels.push_back({l.fault, l.start, l.end});
  for (Index k = 0; k < r.time.size(); ++k) time.push_back(r.time(k));
  for (Index j = 0; j < r.isolated_set.cols(); ++j) {
    std::vector<std::uint8_t> col(static_cast<std::size_t>(r.isolated_set.rows()));
    for (Index k = 0; k < r.isolated_set.rows(); ++k) col[static_cast<std::size_t>(k)] = r.isolated_set(k, j) != 0.0;
    sets.push_back(run_lengths(col));
  }
  return json{{"name", r.name}, {"labels", labels}, {"time", time}, {"detected", run_lengths(r.detected)},
              {"isolated", run_lengths(r.isolated)}, {"isolated_set", sets}}
      .dump();
}

LabelledRun run_from_json(const json& j, const std::string& path, std::size_t item) {
  LabelledRun r;
  try {
    r.name = j.at("name").get<std::string>();
    for (const json& l : j.at("labels")) r.labels.push_back({l.at(0).get<std::string>(), l.at(1).get<double>(), l.at(2).get<double>()});
    const json& t = j.at("time");
    r.time.resize(static_cast<Index>(t.size()));
    for (std::size_t k = 0; k < t.size(); ++k) r.time(static_cast<Index>(k)) = t[k].get<double>();
    r.detected = from_run_lengths(j.at("detected"));
    r.isolated = from_run_lengths(j.at("isolated"));
    const json& sets = j.at("isolated_set");
    r.isolated_set = Matrix::Zero(r.time.size(), static_cast<Index>(sets.size()));
    for (std::size_t c = 0; c < sets.size(); ++c) {
      const std::vector<std::uint8_t> col = from_run_lengths(sets[c]);
      if (col.size() != t.size()) throw InputError(path, "results[item " + std::to_string(item) + "]", "isolated_set: wrong length");
      for (std::size_t k = 0; k < col.size(); ++k) r.isolated_set(static_cast<Index>(k), static_cast<Index>(c)) = col[k];
    }
    if (r.detected.size() != t.size() || r.isolated.size() != t.size())
      throw InputError(path, "results[item " + std::to_string(item) + "]", "detected/isolated: wrong length");
  } catch (const json::exception& e) {
    throw InputError(path, "results[item " + std::to_string(item) + "]", std::string("not a labelled run: ") + e.what());
  }
  return r;
}

// The report, on stdout or into -o (text, or --json).
void report(const Args& a, const runtime::CompiledDesign& compiled, const std::vector<LabelledRun>& runs);

__attribute__((format(printf, 2, 3))) void appendf(std::string& text, const char* format, ...) {
  char line[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  text += line;
}

// `joined`: the results of a sharded run's parts (fdi merge), instead of running them.
void run(const Args& a, const JoinedParts* joined = nullptr) {
  if (!a.shard.empty() && a.out.empty()) throw UsageError("--shard: needs -o PART.json (the part file)");
  if (!a.shard.empty() && !a.logs.empty()) throw UsageError("--shard: only for simulated runs (not with --logs)");
  if (a.threads < 1) throw UsageError("--threads: must be >= 1");
  const Shard shard = a.shard.empty() ? Shard{} : parse_shard(a.shard);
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
    std::vector<Scenario> scenarios;
    for (const auto& sp : a.scenarios) scenarios.push_back(load_scenario(sp));
    const std::size_t count = scenarios.size() * a.runs;
    runs.resize(count);
    if (joined) {
      for (std::size_t i = 0; i < count; ++i) runs[i] = run_from_json(joined->results[i], joined->first, i);
    } else {
      // Item s x runs + r: run r of scenario s, seed run_seed(seed of s, r).
      auto compute = [&](std::size_t item, unsigned) {
        const std::size_t si = item / a.runs, r = item % a.runs;
        const Scenario& s = scenarios[si];
        ScenarioRunOptions opt;
        opt.seed = run_seed(a.seed >= 0 ? static_cast<std::uint64_t>(a.seed) : s.seed, r);
        ScenarioRun sim;
        try {
          sim = simulate_scenario(model, s, opt);
        } catch (const NumericalError& e) {
          throw NumericalFailure(e.what());
        }
        return run_text(labelled_run(a.scenarios[si] + "#" + std::to_string(r), replay(*compiled, sim.log, ro), labels_of(s)));
      };
      ItemOptions io;
      io.threads = a.threads;
      io.shard = shard;
      io.what = "fdi evaluate: runs";
      io.progress = !a.as_json;
      std::vector<std::string> files{a.design, a.model};
      files.insert(files.end(), a.scenarios.begin(), a.scenarios.end());
      const json inputs = input_checksums(files);
      io.fingerprint = json{{"command", json(a)}, {"inputs", inputs}, {"shard", a.shard}}.dump();
      const ItemResults items = run_items(count, compute, io);
      if (!items.combine) return;  // an MPI rank other than 0
      if (shard.sharded()) {
        write_file_atomic(a.out, part_file("fdi-evaluate-part/1", json(a), inputs, shard, count, items).dump(1) + "\n");
        if (a.as_json)
          std::cout << json{{"part", a.out}, {"shard", {shard.k, shard.n}}, {"computed", items.items.size()}}.dump(2) << "\n";
        else
          std::printf("wrote %s: shard %d/%d, %zu of %zu runs (merge the parts with fdi merge)\n", a.out.c_str(), shard.k,
                      shard.n, items.items.size(), count);
        return;
      }
      for (std::size_t p = 0; p < items.items.size(); ++p)
        runs[items.items[p]] = run_from_json(json::parse(items.results[p]), a.design, items.items[p]);
    }
  }
  report(a, *compiled, runs);
}

void report(const Args& a, const runtime::CompiledDesign& compiled, const std::vector<LabelledRun>& runs) {
  std::string text;
  MetricsOptions mo;
  mo.grace = a.grace;
  const Metrics m = evaluate_runs(compiled.design().faults, runs, mo);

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
    statistical_keys(j, m, compiled.design());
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
    text = j.dump(2) + "\n";
  } else {
    appendf(text, "%zu runs, %zu labelled faults: %zu detected, %zu missed; isolated correctly %zu (exactly %zu)\n",
                runs.size(), m.labels, m.detected, m.missed, m.correct, m.exact);
    appendf(text, "detection delay: mean %.4g s, max %.4g s\n", m.mean_delay, m.max_delay);
    appendf(text, "false alarms: %zu in %.4g s of fault-free time (%.4g per s), in %zu runs\n", m.false_alarms,
                m.fault_free_time, m.false_alarm_rate, m.false_alarm_runs);
    appendf(text, "confusion (rows: true fault, columns: isolated)\n%-12s", "");
    for (const auto& f : m.faults) appendf(text, " %8.8s", f.c_str());
    appendf(text, " %8s\n", "none");
    for (std::size_t i = 0; i < m.faults.size(); ++i) {
      std::size_t total = 0;
      for (auto c : m.confusion[i]) total += c;
      if (!total) continue;
      appendf(text, "%-12.12s", m.faults[i].c_str());
      for (auto c : m.confusion[i]) appendf(text, " %8zu", c);
      appendf(text, "\n");
    }
  }
  if (a.out.empty()) std::cout << text;
  else write_file_atomic(a.out, text);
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
  cmd->add_option("--threads", a->threads, "worker threads (default 1; under mpirun, per rank; the result does not depend on it)");
  cmd->add_option("--shard", a->shard, "simulate only the runs with item % N == k-1 (k/N) into the part file -o");
  cmd->add_option("-o,--output", a->out,
                  "write the report (text, or --json) to this file instead of stdout; with --shard the part file "
                  "(fdi-evaluate-part/1)");
  cmd->add_flag("--json", a->as_json, "print one JSON object");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(95, add_evaluate);

}  // namespace

void merge_evaluate(const JoinedParts& parts, const std::string& out, bool as_json) {
  Args a = recorded_arguments<Args>(parts, "evaluate");
  a.out = out;
  a.as_json = as_json;
  run(a, &parts);
}

}  // namespace fdi::cli

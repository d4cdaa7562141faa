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
#include "fdi/core/text_format.h"
#include "fdi/evaluation/chi_square.h"
#include "fdi/evaluation/metrics.h"
#include "fdi/evaluation/reconstruction_error.h"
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

// The alarm SAMPLES outside every label's window [start, end + grace] (the decision on at a sample),
// beside the onsets that false_alarms counts: what theory's rate of a chi2 or GLR test promises
// (their exceedances cluster, so onsets are fewer; a CUSUM restarts after each alarm, so the two
// agree there). alarm_samples, fault_free_samples, alarm_sample_fraction (per sample) and
// alarm_sample_rate (per second of fault-free time, the units of theory.false_alarm_rate).
void alarm_sample_keys(json& j, const std::vector<LabelledRun>& runs, double grace, const Metrics& m) {
  std::size_t alarm = 0, free = 0;
  for (const LabelledRun& r : runs)
    for (Index k = 0; k < r.time.size(); ++k) {
      const double t = r.time(k);
      bool in_window = false;
      for (const FaultLabel& l : r.labels) in_window = in_window || (t >= l.start && t <= l.end + grace);
      if (in_window) continue;
      ++free;
      if (static_cast<std::size_t>(k) < r.detected.size() && r.detected[static_cast<std::size_t>(k)]) ++alarm;
    }
  j["alarm_samples"] = alarm;
  j["fault_free_samples"] = free;
  j["alarm_sample_fraction"] = free ? json(static_cast<double>(alarm) / static_cast<double>(free)) : json(nullptr);
  j["alarm_sample_rate"] = m.fault_free_time > 0 ? json(static_cast<double>(alarm) / m.fault_free_time) : json(nullptr);
}

// True when some decision row of the design is a CUSUM or a fault-signature GLR (the rows with a
// change-time estimate).
bool has_cusum_row(const fdi_design_desc& d) {
  for (std::size_t i = 0; i < d.n_generators; ++i)
    if (d.generators[i].evaluation.kind == FDI_EVAL_CUSUM || d.generators[i].evaluation.profile) return true;
  for (std::size_t i = 0; i < d.n_observers; ++i)
    if (d.observers[i].evaluation.kind == FDI_EVAL_CUSUM) return true;
  return false;
}

// The test that names the change-time estimate in the text report: "CUSUM" unless the only rows
// with one are fault-signature GLR rows.
const char* change_time_test(const fdi_design_desc& d) {
  bool cusum = false;
  for (std::size_t i = 0; i < d.n_generators; ++i) cusum = cusum || d.generators[i].evaluation.kind == FDI_EVAL_CUSUM;
  for (std::size_t i = 0; i < d.n_observers; ++i) cusum = cusum || d.observers[i].evaluation.kind == FDI_EVAL_CUSUM;
  return cusum ? "CUSUM" : "GLR";
}

// The CUSUM's change-time estimate beside the detection delay (issue 19): over the detected labels
// with an estimate, the error e = change_time - start: {estimated, mean, mean_abs, max_abs, ci99}
// (ci99: the mean's normal 99 % interval). A top-level key beside detection_delay, for a design with
// a CUSUM row.
json change_time_error(const Metrics& m) {
  std::vector<double> e;
  for (const auto& o : m.outcomes)
    if (o.detected && std::isfinite(o.change_time)) e.push_back(o.change_time - o.label.start);
  json j = {{"estimated", e.size()}, {"mean", nullptr}, {"mean_abs", nullptr}, {"max_abs", nullptr}, {"ci99", nullptr}};
  if (e.empty()) return j;
  double s = 0, sa = 0, mx = 0, s2 = 0;
  for (double x : e) {
    s += x;
    sa += std::fabs(x);
    mx = std::max(mx, std::fabs(x));
  }
  const double n = static_cast<double>(e.size()), mean = s / n;
  for (double x : e) s2 += (x - mean) * (x - mean);
  j["mean"] = mean;
  j["mean_abs"] = sa / n;
  j["max_abs"] = mx;
  if (e.size() > 1) {
    const double half = 2.576 * std::sqrt(s2 / (n - 1) / n);
    j["ci99"] = {mean - half, mean + half};
  }
  return j;
}

// mtbfa, the intervals, detection_delay {detected, mean, max, ci99}, change_time_error (CUSUM) and theory into j.
void statistical_keys(json& j, const Metrics& m, const runtime::Design& d, bool cusum) {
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
  if (cusum) j["change_time_error"] = change_time_error(m);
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

// The reconstruction error of each observer estimate "<observer>.<fault>" of a replay against the
// scenario's profile of that fault (reconstruction_error.h): [{estimate, fault, rms, max_abs,
// samples, delay90: [per step episode]}]; empty for a design without observers. An observer whose
// evaluation is a low-pass filter (gamma > 0) adds "filtered": the same of its filtered estimate
// (filtered_estimate: the evaluation filter on the signed f_hat, unit DC gain) with its gamma.
json reconstruction_of(const ReplayResult& rr, const std::vector<ScenarioFault>& faults, const DesignSpec& spec) {
  json rows = json::array();
  auto error_json = [&](const Vector& v, const std::string& fault) {
    const ReconstructionError e = reconstruction_error(rr.trace.time, v, faults, fault);
    json d = json::array();
    for (double x : e.delay90) d.push_back(number(x));
    return json{{"rms", number(e.rms)}, {"max_abs", number(e.max_abs)}, {"samples", e.samples}, {"delay90", d}};
  };
  for (std::size_t i = 0; i < rr.fhat_names.size(); ++i) {
    const std::string& name = rr.fhat_names[i];
    const std::string fault = name.substr(name.rfind('.') + 1);
    const Vector raw = rr.trace.fhat.col(static_cast<Index>(i));
    json row = {{"estimate", name}, {"fault", fault}};
    row.update(error_json(raw, fault));
    for (const ObserverSpec& o : spec.observers) {
      const ResidualEvaluation& ev = o.evaluation;
      if (o.name != name.substr(0, name.rfind('.')) || ev.kind != EvaluationKind::filter || !(ev.gamma > 0) || !(rr.ts > 0) ||
          !(ev.alpha + ev.beta > 0))
        continue;
      json f = error_json(filtered_estimate(raw, ev.alpha, ev.beta, ev.gamma, rr.ts), fault);
      f["gamma"] = ev.gamma;
      row["filtered"] = f;
    }
    rows.push_back(row);
  }
  return rows;
}

// A labelled run as the text of a work item, and back (exact: shortest round-trip numbers),
// with its reconstruction errors (reconstruction_of) under "reconstruction".
std::string run_text(const LabelledRun& r, const json& reconstruction) {
  json labels = json::array(), time = json::array(), sets = json::array();
  for (const auto& l : r.labels) labels.push_back({l.fault, l.start, l.end});
  for (Index k = 0; k < r.time.size(); ++k) time.push_back(r.time(k));
  for (Index j = 0; j < r.isolated_set.cols(); ++j) {
    std::vector<std::uint8_t> col(static_cast<std::size_t>(r.isolated_set.rows()));
    for (Index k = 0; k < r.isolated_set.rows(); ++k) col[static_cast<std::size_t>(k)] = r.isolated_set(k, j) != 0.0;
    sets.push_back(run_lengths(col));
  }
  json j = {{"name", r.name}, {"labels", labels}, {"time", time}, {"detected", run_lengths(r.detected)},
            {"isolated", run_lengths(r.isolated)}, {"isolated_set", sets}, {"reconstruction", reconstruction}};
  // The change-time estimates (CUSUM rows), as [sample, value] where the value changes (null: NaN).
  if (!r.change_time.empty()) {
    json c = json::array();
    for (std::size_t k = 0; k < r.change_time.size(); ++k) {
      const double x = r.change_time[k], before = k ? r.change_time[k - 1] : std::nan("");
      if (k == 0 || !(x == before || (std::isnan(x) && std::isnan(before))))
        c.push_back({k, std::isnan(x) ? json(nullptr) : json(x)});
    }
    j["change_time"] = c;
  }
  return j.dump();
}

LabelledRun run_from_json(const json& j, const std::string& path, std::size_t item, json* reconstruction) {
  LabelledRun r;
  try {
    *reconstruction = j.at("reconstruction");
    if (!reconstruction->is_array()) throw InputError(path, "results[item " + std::to_string(item) + "]", "reconstruction: not an array");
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
    if (j.contains("change_time")) {
      r.change_time.assign(t.size(), std::nan(""));
      double x = std::nan("");
      std::size_t from = 0;
      for (const json& c : j.at("change_time")) {
        const std::size_t k = c.at(0).get<std::size_t>();
        if (k < from || k >= t.size())
          throw InputError(path, "results[item " + std::to_string(item) + "]", "change_time: sample out of order");
        for (std::size_t i = from; i < k; ++i) r.change_time[i] = x;
        x = c.at(1).is_null() ? std::nan("") : c.at(1).get<double>();
        from = k;
      }
      for (std::size_t i = from; i < t.size(); ++i) r.change_time[i] = x;
    }
  } catch (const json::exception& e) {
    throw InputError(path, "results[item " + std::to_string(item) + "]", std::string("not a labelled run: ") + e.what());
  }
  return r;
}

// The report, on stdout or into -o (text, or --json).
// recon[i]: run i's reconstruction rows (reconstruction_of).
void report(const Args& a, const runtime::CompiledDesign& compiled, const std::vector<LabelledRun>& runs,
            const std::vector<json>& recon);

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
  std::vector<json> recon;
  ReplayOptions ro;
  ro.trace = true;
  if (!a.logs.empty()) {
    if (a.labels.empty()) throw UsageError("evaluate: --logs needs --labels SCEN.toml (the faults of the logs)");
    const Scenario ls = load_scenario(a.labels);
    const auto labels = labels_of(ls);
    std::stringstream ss(a.logs);
    for (std::string p; std::getline(ss, p, ',');) {
      if (p.empty()) continue;
      const ReplayResult rr = replay(*compiled, read_log(p), ro);
      runs.push_back(labelled_run(p, rr, labels));
      recon.push_back(reconstruction_of(rr, ls.faults, spec));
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
    recon.resize(count);
    if (joined) {
      for (std::size_t i = 0; i < count; ++i) runs[i] = run_from_json(joined->results[i], joined->first, i, &recon[i]);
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
        const ReplayResult rr = replay(*compiled, sim.log, ro);
        return run_text(labelled_run(a.scenarios[si] + "#" + std::to_string(r), rr, labels_of(s)), reconstruction_of(rr, s.faults, spec));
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
        runs[items.items[p]] = run_from_json(json::parse(items.results[p]), a.design, items.items[p], &recon[items.items[p]]);
    }
  }
  report(a, *compiled, runs, recon);
}

// Per estimate over the runs: the mean and the largest RMS error, the largest |f_hat - f|, and per
// step episode the mean and largest delay to 90 % over the runs that reach it, and how many do not;
// the same of the filtered estimate under "filtered" when the runs have it.
json error_summary(const std::vector<json>& recon, std::size_t e, const char* part);

json reconstruction_summary(const std::vector<json>& recon) {
  json out = json::array();
  if (recon.empty() || recon.front().empty()) return out;
  for (std::size_t e = 0; e < recon.front().size(); ++e) {
    const json& first = recon.front()[e];
    json row = {{"estimate", first["estimate"]}, {"fault", first["fault"]}};
    row.update(error_summary(recon, e, nullptr));
    if (first.contains("filtered")) {
      json f = error_summary(recon, e, "filtered");
      f["gamma"] = first["filtered"]["gamma"];
      row["filtered"] = f;
    }
    out.push_back(row);
  }
  return out;
}

// The summary of part `part` (nullptr: the raw estimate's keys) of estimate e over the runs.
json error_summary(const std::vector<json>& recon, std::size_t e, const char* part) {
  const std::size_t ne = recon.front().size();
  double rms_sum = 0.0, rms_max = 0.0, max_abs = 0.0;
  std::size_t n = 0;
  std::vector<double> dsum, dmax;
  std::vector<std::size_t> dn, dmiss;
  for (const json& run : recon) {
    if (run.size() != ne) continue;
    if (part && !run[e].contains(part)) continue;
    const json& row = part ? run[e][part] : run[e];
    if (!row["rms"].is_number()) continue;
    const double rms = row["rms"].get<double>();
    rms_sum += rms;
    rms_max = std::max(rms_max, rms);
    max_abs = std::max(max_abs, row["max_abs"].get<double>());
    ++n;
    const json& d = row["delay90"];
    if (dsum.size() < d.size()) {
      dsum.resize(d.size(), 0.0);
      dmax.resize(d.size(), 0.0);
      dn.resize(d.size(), 0);
      dmiss.resize(d.size(), 0);
    }
    for (std::size_t k = 0; k < d.size(); ++k) {
      if (!d[k].is_number()) {
        ++dmiss[k];
        continue;
      }
      dsum[k] += d[k].get<double>();
      dmax[k] = std::max(dmax[k], d[k].get<double>());
      ++dn[k];
    }
  }
  json steps = json::array();
  for (std::size_t k = 0; k < dsum.size(); ++k)
    steps.push_back({{"mean", dn[k] ? json(dsum[k] / static_cast<double>(dn[k])) : json(nullptr)},
                     {"max", dn[k] ? json(dmax[k]) : json(nullptr)}, {"not_reached", dmiss[k]}});
  return json{{"runs", n}, {"rms_mean", n ? json(rms_sum / static_cast<double>(n)) : json(nullptr)},
              {"rms_max", n ? json(rms_max) : json(nullptr)}, {"max_abs", n ? json(max_abs) : json(nullptr)},
              {"delay90", steps}};
}

void report(const Args& a, const runtime::CompiledDesign& compiled, const std::vector<LabelledRun>& runs,
            const std::vector<json>& recon) {
  const json rec = reconstruction_summary(recon);
  std::string text;
  MetricsOptions mo;
  mo.grace = a.grace;
  const Metrics m = evaluate_runs(compiled.design().faults, runs, mo);
  const bool cusum = has_cusum_row(compiled.desc());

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
    statistical_keys(j, m, compiled.design(), cusum);
    alarm_sample_keys(j, runs, a.grace, m);
    j["faults"] = m.faults;
    std::vector<std::string> cols = m.faults;
    cols.push_back("none");
    j["confusion_columns"] = cols;
    j["confusion"] = m.confusion;
    json out = json::array();
    for (const auto& o : m.outcomes) {
      out.push_back({{"run", runs[o.run].name}, {"fault", o.label.fault}, {"start", o.label.start},
                     {"end", o.label.end}, {"detected", o.detected}, {"delay", o.detected ? json(o.delay) : json(nullptr)},
                     {"isolated", o.isolated}, {"correct", o.correct}, {"exact", o.exact}});
      if (!cusum) continue;
      const bool est = o.detected && std::isfinite(o.change_time);
      out.back()["change_time"] = est ? json(o.change_time) : json(nullptr);
      out.back()["change_time_error"] = est ? json(o.change_time - o.label.start) : json(nullptr);
    }
    j["outcomes"] = out;
    if (!rec.empty()) j["reconstruction"] = rec;
    text = j.dump(2) + "\n";
  } else {
    appendf(text, "%zu runs, %zu labelled faults: %zu detected, %zu missed; isolated correctly %zu (exactly %zu)\n",
                runs.size(), m.labels, m.detected, m.missed, m.correct, m.exact);
    appendf(text, "detection delay: mean %.4g s, max %.4g s\n", m.mean_delay, m.max_delay);
    if (cusum) {
      const json e = change_time_error(m);
      if (e["estimated"].get<std::size_t>() > 0)
        appendf(text, "change-time estimate (%s): error mean %.4g s, mean |error| %.4g s, max |error| %.4g s over %zu detections\n",
                change_time_test(compiled.desc()), e["mean"].get<double>(), e["mean_abs"].get<double>(), e["max_abs"].get<double>(),
                e["estimated"].get<std::size_t>());
    }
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
    if (!rec.empty()) appendf(text, "reconstruction error f_hat - f (over the runs)\n");
    for (const json& r : rec) {
      auto num = [](const json& x) { return x.is_number() ? x.get<double>() : std::nan(""); };
      appendf(text, "  %-24s RMS mean %.4g, max %.4g; max |e| %.4g", r["estimate"].get<std::string>().c_str(),
              num(r["rms_mean"]), num(r["rms_max"]), num(r["max_abs"]));
      for (const json& d : r["delay90"])
        appendf(text, "; step: 90 %% after %.4g s (max %.4g s, %zu runs not reaching it)", num(d["mean"]), num(d["max"]),
                d["not_reached"].get<std::size_t>());
      appendf(text, "\n");
      if (!r.contains("filtered")) continue;
      const json& f = r["filtered"];
      appendf(text, "  %-24s RMS mean %.4g, max %.4g; max |e| %.4g", format_double("filtered (gamma %.4g)", f["gamma"].get<double>()).c_str(),
              num(f["rms_mean"]), num(f["rms_max"]), num(f["max_abs"]));
      for (const json& d : f["delay90"])
        appendf(text, "; step: 90 %% after %.4g s (max %.4g s, %zu runs not reaching it)", num(d["mean"]), num(d["max"]),
                d["not_reached"].get<std::size_t>());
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

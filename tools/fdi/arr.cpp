// fdi arr MODEL.toml LOG.csv [--json] [-o OUT.csv]: the model's analytical redundancy relations
// evaluated on a log with their uncertainty-bounded adaptive thresholds (Touati et al. 2012;
// fdi/arr/evaluation.h), the alarms, the diagnosis events against the robust fault signature
// matrix, and the minimum detectable size of every fault over the log (CONTRACTS.md section 7).
// -o writes per sample: time, r_j, a_j (the bound), alarm_j (0/1), mdf_<fault> (2 min_j a_j/g_j);
// --plot an SVG with each |r_j| and its envelope a_j(t).
// --export DESIGN.json writes the relations for the runtime (fdi-design/1 with an "arr" section,
// fdi/arr/export_arr.h; LOG may then be left out, with --ts for a continuous model).
// Options shared with fdi rfsm: --known (disturbances given as log columns), --order, --bandwidth.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>

#include "cli.h"
#include "design_common.h"
#include "fdi/arr/export_arr.h"
#include "fdi/arr/signature_matrix.h"
#include "fdi/core/input_error.h"
#include "fdi/core/status.h"
#include "fdi/evaluation/log_file.h"
#include "fdi/evaluation/plot.h"
#include "fdi/model/model_file.h"
#include "fdi/version.h"

namespace fdi::cli {

// Shared with rfsm.cpp (declared there).
void add_arr_options(CLI::App* cmd, arr::RelationOptions& r, arr::EvaluationOptions& e) {
  cmd->add_option("--known", r.known_disturbances, "disturbances that are known signals (log columns), comma-separated; default: none (decoupled)")
      ->delimiter(',');
  cmd->add_option("--order", r.max_order, "highest derivative of a signal in a relation, 1..3 (default 2)");
  cmd->add_option("--bandwidth", e.bandwidth, "state-variable filter bandwidth w [rad/s] (default 50)");
  cmd->add_option("--skip", e.skip, "seconds without alarms at the start (default: filter settling, 5 (order+1)/w)");
  // Not given: IntervalBoundOptions::boxes stays 0, the engine's default. Given: 1 .. 2^20, the
  // sub-boxes an exported design may have (the runtime's limit; max_boxes = 1024 < 2^20).
  cmd->add_option_function<int>(
      "--boxes",
      [&e](const int& boxes) {
        if (boxes < 1 || boxes > (1 << 20)) throw UsageError("--boxes: expected 1 .. 2^20 (1048576), found " + std::to_string(boxes));
        e.interval.boxes = boxes;
      },
      "sub-boxes of the interval bound of a relation that is not multi-affine, 1 .. 2^20 (default 4 * 2^q, q its parameters, at most 1024)");
}

arr::RelationSet make_relations(const std::string& model_path, const arr::RelationOptions& r, const arr::EvaluationOptions& e) {
  if (r.max_order < 1 || r.max_order > 3) throw UsageError("--order: expected 1, 2 or 3");
  if (!(e.bandwidth > 0)) throw UsageError("--bandwidth: must be > 0");
  return arr::RelationSet(Model::load(model_path), r);
}

// The state-variable filter (s + w)^-n estimates the derivatives of the sampled signals: a bandwidth
// w at or above the Nyquist frequency pi / ts reads content the samples do not carry (the
// derivatives of the hold between samples, amplified by w^k; at w = 1e300 its coefficients w^n
// overflow). Refused once ts is known, before any output (docs/limits.md).
void check_filter_bandwidth(double bandwidth, double ts, const char* ts_source) {
  const double nyquist = 3.14159265358979323846 / ts;
  if (bandwidth < nyquist) return;
  char msg[256];
  std::snprintf(msg, sizeof msg, "--bandwidth: must be below the Nyquist frequency pi/ts = %.6g rad/s of %s %.6g s: '%.6g'",
                nyquist, ts_source, ts, bandwidth);
  throw UsageError(msg);
}

// The samples without alarms (--skip, or the filter's settling time 5 (order+1) / w of a
// continuous model) at most 1e9 of ts (docs/limits.md), refused naming the option once ts is known:
// --skip 1e300 or --ts 1e-300 reached an out-of-range float-to-int cast in the evaluator.
static void check_skip_samples(const arr::RelationSet& set, const arr::EvaluationOptions& e, double ts, const char* ts_source) {
  constexpr double kMaxSkipSamples = 1e9;
  char msg[320];
  if (e.skip >= 0 && !(std::ceil(e.skip / ts - 1e-9) <= kMaxSkipSamples)) {
    std::snprintf(msg, sizeof msg, "--skip: %.6g s is more than 1e9 samples of %s %.6g s", e.skip, ts_source, ts);
    throw UsageError(msg);
  }
  if (set.model().domain() == Domain::discrete) return;  // no filter
  const double settle = 5.0 * static_cast<double>(set.max_order() + 1) / e.bandwidth;
  if (settle / ts <= kMaxSkipSamples) return;
  std::snprintf(msg, sizeof msg,
                "--bandwidth: the filter's settling time 5 (order+1)/w = %.6g s at %.6g rad/s is more than 1e9 samples of "
                "%s %.6g s",
                settle, e.bandwidth, ts_source, ts);
  throw UsageError(msg);
}

Matrix known_signals(const arr::RelationSet& set, const Log& log, double& ts) {
  const Index N = log.samples();
  if (N < 2) throw InputError(log.file, "time", "the log needs at least two samples");
  ts = (log.time(N - 1) - log.time(0)) / static_cast<double>(N - 1);
  for (Index k = 1; k < N; ++k)
    if (std::abs(log.time(k) - log.time(k - 1) - ts) > 1e-6 * ts)
      throw InputError(log.file, "time", "not uniformly sampled (row " + std::to_string(k + 1) + "); the ARR filters need a fixed sample time");
  const double mts = set.model().ts();
  if (mts > 0 && std::abs(ts - mts) > 1e-9 * mts)
    throw InputError(log.file, "time", "sample time " + std::to_string(ts) + " s differs from the discrete model's ts = " +
                                           std::to_string(mts) + " s");
  Matrix z(N, static_cast<Index>(set.known().size()));
  for (std::size_t s = 0; s < set.known().size(); ++s) {
    const std::string& name = set.known()[s];
    const Index c = log.column(name);
    if (c < 0) throw InputError(log.file, name, "no such column; the relations of " + set.model().source() + " need it");
    for (Index k = 0; k < N; ++k) {
      if (!std::isfinite(log.values(k, c)))
        throw InputError(log.file, name, "missing sample at time " + std::to_string(log.time(k)));
      z(k, static_cast<Index>(s)) = log.values(k, c);
    }
  }
  return z;
}

namespace {

struct Args {
  std::string model, log, out, plot, exp;
  double ts = 0;
  arr::RelationOptions relations;
  arr::EvaluationOptions evaluation;
  long persist = 1;
  bool as_json = false;
};

std::string pattern_string(const std::vector<bool>& p) {
  std::string s;
  for (bool b : p) s += b ? '1' : '0';
  return s;
}

// The design file of the relations at sample time ts, with its provenance.
std::string export_text(const Args& a, const arr::RelationSet& set, double ts) {
  try {
    const arr::ArrEvaluator ev(set, ts, a.evaluation);
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&now, &tm);
    char created[32];
    std::strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", &tm);
    const json prov = {{"tool", "fdi"}, {"version", FDI_VERSION}, {"created", created}, {"model_file", a.model},
                       {"model_sha256", set.model().sha256()}, {"command", saved_command_line()}, {"method", "arr"},
                       {"order", set.max_order()}, {"bandwidth", a.evaluation.bandwidth}, {"known", a.relations.known_disturbances}};
    return arr::arr_design_json(ev, arr::robust_fault_signature_matrix(set), ts, prov.dump());
  } catch (const NumericalError& e) {
    throw NumericalFailure(e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

void run(const Args& a) {
  const arr::RelationSet set = make_relations(a.model, a.relations, a.evaluation);
  if (a.log.empty()) {
    if (a.exp.empty()) throw UsageError("a LOG.csv is needed (or --export alone)");
    const double mts = set.model().ts();
    if (mts > 0 && a.ts > 0 && std::abs(a.ts - mts) > 1e-9 * mts) throw UsageError("--ts: differs from the discrete model's ts");
    const double ts = mts > 0 ? mts : a.ts;
    if (!(ts > 0)) throw UsageError("--ts: the sample time of the runtime is needed for a continuous model (or give a LOG.csv)");
    check_filter_bandwidth(a.evaluation.bandwidth, ts, mts > 0 ? "the model's sample time" : "the sample time --ts");
    check_skip_samples(set, a.evaluation, ts, mts > 0 ? "the model's sample time" : "the sample time --ts");
    write_file_atomic(a.exp, export_text(a, set, ts));
    if (a.as_json) std::cout << json{{"export", a.exp}, {"ts", ts}}.dump(2) << "\n";
    else std::printf("wrote %s\n", a.exp.c_str());
    return;
  }
  const Log log = read_log(a.log);
  double ts = 0;
  const Matrix z = known_signals(set, log, ts);
  check_filter_bandwidth(a.evaluation.bandwidth, ts, "the log's sample time");
  check_skip_samples(set, a.evaluation, ts, "the log's sample time");
  if (a.persist < 1) throw UsageError("--persist: must be >= 1");
  arr::ArrTrace tr;
  arr::SignatureMatrix m;
  Vector a_meas;
  std::vector<std::string> bound, flag;  // per relation: the design file's word, the text flag
  try {
    arr::ArrEvaluator ev(set, ts, a.evaluation);
    tr = ev.evaluate(z);
    a_meas = ev.measurement_bound();
    for (Index r = 0; r < ev.relations(); ++r) {
      const arr::BoundKind k = ev.bound_kind(r);
      bound.push_back(arr::to_string(k));
      if (k == arr::BoundKind::interval)
        flag.push_back("  [sound by interval enclosure, " + std::to_string(ev.enclosure(r).boxes.size()) + " sub-boxes]");
      else if (k == arr::BoundKind::unavailable)
        flag.push_back("  [bound unavailable: " + ev.enclosure(r).message + "; never alarms]");
      else
        flag.emplace_back();
    }
    m = arr::robust_fault_signature_matrix(set);
  } catch (const NumericalError& e) {
    throw NumericalFailure(e.what());
  }
  const auto events = arr::diagnosis_events(m, tr, log.time, a.persist);
  const Vector mdf = tr.max_min_detectable();
  const auto& rel = set.relations();
  const Index nr = static_cast<Index>(rel.size()), nf = static_cast<Index>(set.faults().size());

  // The plot: |r_j| inside its envelope a_j (the J_/threshold_ columns of fdi plot).
  std::string svg;
  if (!a.plot.empty()) {
    Log pl;
    pl.time = log.time;
    for (const auto& r : rel) pl.names.push_back("J_" + r.name);
    for (const auto& r : rel) pl.names.push_back("threshold_" + r.name);
    pl.values.resize(log.samples(), 2 * nr);
    pl.values << tr.r.cwiseAbs(), tr.a;
    PlotOptions po;
    po.title = "ARRs of " + set.model().name() + " on " + a.log + ": |r_j| and the bound a_j(t)";
    svg = residual_plot_svg(pl, {}, po);
  }
  if (!a.out.empty()) {
    Log out;
    out.time = log.time;
    for (const auto& r : rel) out.names.push_back(r.name);
    for (const auto& r : rel) out.names.push_back("a_" + r.name);
    for (const auto& r : rel) out.names.push_back("alarm_" + r.name);
    for (const auto& f : set.faults()) out.names.push_back("mdf_" + f);
    out.values.resize(log.samples(), 3 * nr + nf);
    out.values << tr.r, tr.a, tr.alarm.cast<double>().matrix(), tr.min_detectable;
    write_log(out, a.out);
  }
  if (a.ts > 0 && std::abs(a.ts - ts) > 1e-9 * ts) throw UsageError("--ts: differs from the log's sample time");
  const std::string design = a.exp.empty() ? std::string() : export_text(a, set, ts);
  if (!a.plot.empty()) write_file_atomic(a.plot, svg);
  if (!a.exp.empty()) write_file_atomic(a.exp, design);

  if (a.as_json) {
    json j;
    json names = json::array(), relations = json::array(), md = json::object(), ev = json::array(), alarms = json::object();
    for (Index r = 0; r < nr; ++r) {
      const auto& x = rel[static_cast<std::size_t>(r)];
      names.push_back(x.name);
      relations.push_back({{"name", x.name}, {"relation", x.text + " = 0"}, {"order", x.order}, {"certified", x.certified},
                           {"bound", bound[static_cast<std::size_t>(r)]}, {"measurement_bound", number(a_meas(r))}});
      alarms[x.name] = tr.alarm.col(r).count();
    }
    for (Index f = 0; f < nf; ++f) md[set.faults()[static_cast<std::size_t>(f)]] = number(mdf(f));
    for (const auto& e : events)
      ev.push_back({{"time", e.time}, {"kind", e.isolated ? "isolated" : "detected"}, {"faults", e.faults},
                    {"pattern", pattern_string(e.pattern)}});
    j["residuals"] = names;
    j["min_detectable"] = md;
    j["events"] = ev;
    j["relations"] = relations;
    j["alarms"] = alarms;
    j["ts"] = ts;
    j["samples"] = log.samples();
    j["bandwidth"] = a.evaluation.bandwidth;
    j["skip_samples"] = tr.skip_samples;
    if (!a.exp.empty()) j["export"] = a.exp;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("model %s: %ld relations; log %s: %ld samples, ts = %g s\n", a.model.c_str(), static_cast<long>(nr),
              a.log.c_str(), static_cast<long>(log.samples()), ts);
  for (Index r = 0; r < nr; ++r) {
    const auto& x = rel[static_cast<std::size_t>(r)];
    std::printf("  %-4s %s = 0%s   alarms %ld\n", x.name.c_str(), x.text.c_str(), flag[static_cast<std::size_t>(r)].c_str(),
                static_cast<long>(tr.alarm.col(r).count()));
  }
  std::printf("minimum detectable fault (largest over the log of 2 min_j a_j/g_j):\n");
  for (Index f = 0; f < nf; ++f) std::printf("  %-16s %12.6g\n", set.faults()[static_cast<std::size_t>(f)].c_str(), mdf(f));
  if (events.empty()) std::printf("no alarm\n");
  for (const auto& e : events) {
    std::string faults;
    for (std::size_t i = 0; i < e.faults.size(); ++i) faults += (i ? ", " : "") + e.faults[i];
    std::printf("%10.4f  %-9s [%s] %s\n", e.time, e.isolated ? "isolated" : "detected", pattern_string(e.pattern).c_str(),
                faults.c_str());
  }
  if (!a.out.empty()) std::printf("wrote %s\n", a.out.c_str());
  if (!a.plot.empty()) std::printf("wrote %s\n", a.plot.c_str());
  if (!a.exp.empty()) std::printf("wrote %s\n", a.exp.c_str());
}

void add_arr(CLI::App& app) {
  auto* cmd = app.add_subcommand("arr", "Evaluate the model's analytical redundancy relations on a log with adaptive thresholds");
  auto a = std::make_shared<Args>();
  cmd->add_option("MODEL", a->model, "model file (fdi-model/1, continuous time)")->required();
  cmd->add_option("LOG", a->log, "log file (CSV: time, then the outputs and inputs); optional with --export");
  cmd->add_option("-o,--output", a->out, "write r_j, a_j, alarm_j and mdf_<fault> per sample (CSV)");
  cmd->add_option("--plot", a->plot, "write an SVG of each |r_j| with its bound a_j(t)");
  cmd->add_option("--export", a->exp, "write the design file (fdi-design/1 with an \"arr\" section) for the runtime");
  cmd->add_option("--ts", a->ts, "sample time of the exported design [s] (without a LOG, continuous models)");
  cmd->add_option("--persist", a->persist, "samples an alarm pattern must last to make an event (default 1)");
  add_arr_options(cmd, a->relations, a->evaluation);
  cmd->add_flag("--json", a->as_json, "print one JSON object {\"residuals\", \"min_detectable\", \"events\", ...}");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(92, add_arr);

}  // namespace
}  // namespace fdi::cli

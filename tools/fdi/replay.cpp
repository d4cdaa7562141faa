// fdi replay DESIGN.json LOG.csv [--json] [-o OUT.csv] [--resample]: runs the runtime evaluator
// over a log (columns matched by name) and prints the alarm onsets, isolated faults and clears
// with their times (CONTRACTS.md section 2); -o writes the residuals, evaluated values, bits and
// decisions per sample. A log at another sample time is rejected unless --resample.
//
// A design with an "arr" section: ARRs only, replay_arr.cpp; with residual generators or
// observers too, both parts run over the log, and the output extends the generators' one:
// --json "events" holds the events of both in time order, each with "source"
// ("residual_generators" or "arr"; an ARR event keeps its keys, e.g. "candidates"), the other
// keys are the generators' as before, plus "kind": "residual_generators+arr" and "arr": {"rows",
// "faults", "ts", "missing_samples", "invalid_samples"}; -o gets the generators' columns, then
// the ARR ones (r_j, a_j, alarm_j) prefixed "arr.". No --resample then (the ARR filters are
// designed for the design's sample time).
//
// Also here: fdi export-c DESIGN.json -o design.c [--symbol NAME], the design as C99 static
// arrays for targets without a file system (the runtime's generator, fdi::runtime::c_source.h):
// NAME() for the residual generators and observers, NAME_arr() for an "arr" section.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cli.h"
#include "fdi/core/bounded_read.h"
#include "fdi/core/input_error.h"
#include "fdi/evaluation/replay.h"
#include "fdi/runtime/c_source.h"
#include "fdi/runtime/load_design.h"
#include "fdi/runtime/runner.h"
#include "replay_arr.h"

namespace fdi::cli {
namespace {

struct Args {
  std::string design, log, out;
  bool as_json = false, resample = false;
};

// True when some row has a change-time estimate (a CUSUM or a fault-signature GLR row).
bool has_change_rows(const ReplayResult& r) {
  for (std::uint8_t c : r.cusum_rows)
    if (c) return true;
  return false;
}

// A "detected" event of a design with change-time rows gets "change_time": the earliest estimate
// among those rows whose J exceeds its threshold at the event's sample (null: none does), and with
// a fault-signature GLR row "fault_size": that row's size estimate (null for a CUSUM row).
// `k`: a cursor into the trace kept across the events; events come in time order, so the search
// for the event's sample (the first with time >= the event's) resumes where the last one stopped
// (O(N + events) over a replay); it restarts from 0 for an event earlier than the cursor.
void add_change_keys(json& j, const ReplayResult& r, double time, Index& k) {
  const ReplayTrace& tr = r.trace;
  if (k > 0 && !(tr.time(k - 1) < time)) k = 0;
  while (k < tr.time.size() && tr.time(k) < time) ++k;
  double best = std::numeric_limits<double>::quiet_NaN(), size = best;
  bool any_signature = false;
  for (std::size_t h = 0; h < r.rows.size(); ++h) {
    any_signature = any_signature || r.signature_rows[h];
    if (!r.cusum_rows[h] || k >= tr.time.size()) continue;
    const Index hc = static_cast<Index>(h);
    const double c = tr.change_time(k, hc);
    if (!(tr.value(k, hc) > r.thresholds[h]) || !std::isfinite(c) || !(std::isnan(best) || c < best)) continue;
    best = c;
    size = r.signature_rows[h] ? tr.fault_size(k, hc) : std::numeric_limits<double>::quiet_NaN();
  }
  j["change_time"] = std::isfinite(best) ? json(best) : json(nullptr);
  if (any_signature) j["fault_size"] = std::isfinite(size) ? json(size) : json(nullptr);
}

json generator_events(const ReplayResult& r) {
  json ev = json::array();
  const bool change = has_change_rows(r) && r.trace.time.size() > 0;
  Index cursor = 0;
  for (const auto& e : r.events) {
    json j = {{"time", e.time}, {"kind", e.kind}};
    if (e.kind == "isolated") j["faults"] = e.faults;
    if (e.kind == "detected" && change) add_change_keys(j, r, e.time, cursor);
    ev.push_back(j);
  }
  return ev;
}

// The events of both parts in time order (the generators' first at equal times), each with its
// "source"; every event keeps the keys it has in the replay of its part alone.
json merged_events(const json& gen, const json& arr) {
  json all = json::array();
  for (const auto* part : {&gen, &arr})
    for (json e : *part) {
      e["source"] = part == &gen ? "residual_generators" : "arr";
      all.push_back(e);
    }
  std::vector<json> v(all.begin(), all.end());
  std::stable_sort(v.begin(), v.end(), [](const json& x, const json& y) { return x["time"].get<double>() < y["time"].get<double>(); });
  return json(v);
}

// The generators' trace, then the ARR part's columns prefixed "arr." (the same samples).
Log merged_trace(const ReplayResult& r, const ArrReplay& ar) {
  Log t = r.trace_log();
  const Index c0 = t.values.cols(), c1 = ar.trace.values.cols();
  if (t.values.rows() != ar.trace.values.rows()) throw std::logic_error("replay: the two parts saw different samples");
  for (const auto& n : ar.trace.names) t.names.push_back("arr." + n);
  t.values.conservativeResize(t.values.rows(), c0 + c1);
  t.values.rightCols(c1) = ar.trace.values;
  return t;
}

// The design file, read once and parsed once by the runtime (its generators and observers, and
// its "arr" section when it has one).
runtime::DocumentParts read_parts(const std::string& design) {
  std::ifstream f(design, std::ios::binary);
  if (!f) throw InputError(design, "", "cannot read the file");
  const std::string text = fdi::read_at_most(f, runtime::JsonLimits::max_bytes + 1);
  try {
    return runtime::parse_document(text, design);
  } catch (const runtime::DesignError& e) {
    throw InputError(design, e.key(), e.problem());
  }
}

void run(const Args& a) {
  const runtime::DocumentParts parts = read_parts(a.design);
  const auto& arr = parts.arr;
  if (arr && !parts.units) {
    replay_arr(*arr, a.design, a.log, a.out, a.as_json, a.resample);  // a design of ARRs only
    return;
  }
  // Residual generators and observers, and the "arr" section when the document has one too: both
  // parts over the same log, each exactly as it runs alone (they share nothing but the samples).
  if (arr && a.resample)
    throw UsageError("--resample: not for a design with an \"arr\" section (its filters are designed for its sample time)");
  const auto& compiled = parts.units;
  const Log log = read_log(a.log);
  ReplayOptions opt;
  opt.resample = a.resample;
  // The trace also for --json of a design with change-time rows (add_change_keys reads it).
  bool change_rows = false;
  const fdi_design_desc& dd = compiled->desc();
  for (std::size_t i = 0; i < dd.n_generators; ++i)
    change_rows = change_rows || dd.generators[i].evaluation.kind == FDI_EVAL_CUSUM || dd.generators[i].evaluation.profile;
  for (std::size_t i = 0; i < dd.n_observers; ++i) change_rows = change_rows || dd.observers[i].evaluation.kind == FDI_EVAL_CUSUM;
  opt.trace = !a.out.empty() || (a.as_json && change_rows);
  const ReplayResult r = replay(*compiled, log, opt);
  const ArrReplay ar = arr ? replay_arr_log(*arr, log, !a.out.empty()) : ArrReplay{};
  if (!a.out.empty()) write_log(arr ? merged_trace(r, ar) : r.trace_log(), a.out);

  const json gen_events = generator_events(r);
  if (a.as_json) {
    json j;
    j["events"] = arr ? merged_events(gen_events, ar.events) : gen_events;
    j["samples"] = r.samples;
    j["missing_samples"] = r.missing_samples;
    j["invalid_samples"] = r.invalid_samples;
    j["ts"] = r.ts;
    j["log_ts"] = r.log_ts;
    j["resampled"] = r.resampled;
    j["faults"] = r.faults;
    j["rows"] = r.rows;
    if (arr) {
      j["kind"] = "residual_generators+arr";
      j["arr"] = {{"rows", ar.rows}, {"faults", arr->faults}, {"ts", arr->sample_time}, {"missing_samples", ar.missing},
                  {"invalid_samples", ar.invalid}};
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("design  %s: %zu rows, ts = %g s\n", a.design.c_str(), r.rows.size(), r.ts);
  if (arr) std::printf("        and %zu analytical redundancy relations\n", arr->relations.size());
  std::printf("log     %s: %ld samples%s, %ld with missing values\n", a.log.c_str(), static_cast<long>(r.samples),
              r.resampled ? " (resampled)" : "", static_cast<long>(r.missing_samples));
  print_events(arr ? merged_events(gen_events, ar.events) : gen_events);
  if (!a.out.empty()) std::printf("wrote %s\n", a.out.c_str());
}

void add_replay(CLI::App& app) {
  auto* cmd = app.add_subcommand("replay", "Run the runtime evaluator over a log and report what it detected and isolated");
  auto a = std::make_shared<Args>();
  cmd->add_option("DESIGN", a->design, "design file (fdi-design/1)")->required();
  cmd->add_option("LOG", a->log, "log file (CSV: time, then signals)")->required();
  cmd->add_option("-o,--output", a->out, "write residuals, evaluated values and decisions per sample (CSV)");
  cmd->add_flag("--resample", a->resample, "interpolate a log at another sample time onto the design's grid");
  cmd->add_flag("--json", a->as_json, "print one JSON object {\"events\": [...], ...}");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(80, add_replay);

struct CArgs {
  std::string design, out, symbol = "design";  // fdi_ names are fdi_runtime.h's (c_source.h)
};

void run_c(const CArgs& a) {
  std::string src;
  try {
    src = runtime::load_c_source(a.design, a.symbol);
  } catch (const runtime::DesignError& e) {
    throw InputError(a.design, e.key(), e.problem());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());  // "symbol: ..." (the only invalid_argument of load_c_source)
  }
  write_file_atomic(a.out, src);
  std::string what;
  if (src.find("const fdi_design_desc* " + a.symbol + "(void) {") != std::string::npos)
    what = "const fdi_design_desc* " + a.symbol + "(void)";
  if (src.find("const fdi_arr_desc* " + a.symbol + "_arr(void) {") != std::string::npos)
    what += (what.empty() ? "" : ", ") + std::string("const fdi_arr_desc* ") + a.symbol + "_arr(void)";
  std::printf("wrote %s: %s\n", a.out.c_str(), what.c_str());
}

void add_export_c(CLI::App& app) {
  auto* cmd = app.add_subcommand("export-c", "Write a design as C99 source (static arrays) for targets without a file system");
  auto a = std::make_shared<CArgs>();
  cmd->add_option("DESIGN", a->design, "design file (fdi-design/1)")->required();
  cmd->add_option("-o,--output", a->out, "C file to write")->required();
  cmd->add_option("--symbol", a->symbol, "name of the accessor function (default design; not beginning with fdi_)");
  cmd->callback([a] { run_c(*a); });
}
const bool registered_c = register_command(85, add_export_c);

}  // namespace
}  // namespace fdi::cli

// fdi replay DESIGN.json LOG.csv for the "arr" section of a design (replay_arr.h). Columns are
// matched by name (the design's signals); the log must be at the design's sample time (the
// filters and windows are designed for it; no resampling). Events: detected, isolated (with the
// single matching row), cleared (fdi/runtime/arr_unit.h, "Decision"); -o writes time, r_j, a_j,
// alarm_j per sample.
#include "replay_arr.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "fdi/core/input_error.h"
#include "fdi/runtime/design.h"
#include "fdi/runtime/runner.h"

namespace fdi::cli {

std::shared_ptr<const runtime::ArrDesign> read_arr_section(const std::string& design, bool& units) {
  units = false;
  std::ifstream f(design, std::ios::binary);
  if (!f) return nullptr;  // the generator path reports it
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  if (!runtime::has_arr_section(text)) return nullptr;
  units = runtime::has_units(text);
  try {
    // With generators: the whole document, so that a mismatch between the parts (their sample
    // times) is reported here, before anything runs.
    if (units) return runtime::parse_document(text, design).arr;
    return std::make_shared<const runtime::ArrDesign>(runtime::parse_arr(text, design));
  } catch (const runtime::DesignError& e) {
    throw InputError(design, e.key(), e.problem());
  }
}

ArrReplay replay_arr_log(const runtime::ArrDesign& d, const Log& log, bool trace) {
  ArrReplay out;
  const Index N = log.samples();
  if (N < 2) throw InputError(log.file, "time", "the log needs at least two samples");
  out.log_ts = (log.time(N - 1) - log.time(0)) / static_cast<double>(N - 1);
  if (std::abs(out.log_ts - d.sample_time) > 1e-6 * d.sample_time)
    throw InputError(log.file, "time", "sample time " + std::to_string(out.log_ts) + " s differs from the design's " +
                                           std::to_string(d.sample_time) + " s");
  std::vector<Index> col;
  for (const auto& s : d.layout) {
    const Index c = log.column(s);
    if (c < 0) throw InputError(log.file, s, "no such column; the design reads it");
    col.push_back(c);
  }
  runtime::HostedArrUnit unit(std::make_shared<const runtime::ArrDesign>(d));
  const std::size_t nr = d.relations.size();
  const Index n = static_cast<Index>(nr);
  std::vector<double> sample(col.size());
  out.trace.time = log.time;
  for (const char* prefix : {"", "a_", "alarm_"})
    for (const auto& r : d.relations) out.trace.names.push_back(prefix + r.name);
  if (trace) out.trace.values.resize(N, 3 * n);
  for (Index k = 0; k < N; ++k) {
    for (std::size_t i = 0; i < col.size(); ++i) sample[i] = log.values(k, col[i]);
    const runtime::ArrOutput& o = unit->step(log.time(k), sample.data());
    out.missing += o.missing;
    out.invalid += o.valid == 0;
    if (trace)
      for (Index j = 0; j < n; ++j) {
        out.trace.values(k, j) = o.r[j];
        out.trace.values(k, n + j) = o.a[j];
        out.trace.values(k, 2 * n + j) = o.alarm[j];
      }
    std::vector<std::string> cand;
    for (std::size_t i = 0; i < o.rows; ++i)
      if (o.candidate[i]) cand.push_back(d.faults[i]);
    const double t = log.time(k);
    if (o.events & runtime::kArrDetected) out.events.push_back({{"time", t}, {"kind", "detected"}, {"candidates", cand}});
    if (o.events & runtime::kArrIsolated) out.events.push_back({{"time", t}, {"kind", "isolated"}, {"faults", cand}});
    if (o.events & runtime::kArrCleared) out.events.push_back({{"time", t}, {"kind", "cleared"}});
  }
  for (const auto& r : d.relations) out.rows.push_back(r.name);
  return out;
}

void print_events(const json& events) {
  if (events.empty()) std::printf("no alarm\n");
  for (const auto& e : events) {
    std::string faults;
    for (const auto& x : e.value("faults", e.value("candidates", json::array()))) faults += (faults.empty() ? "" : ", ") + x.get<std::string>();
    const std::string source = e.contains("source") ? e["source"].get<std::string>() == "arr" ? "[arr]        " : "[generators] " : "";
    std::printf("%10.4f  %s%-9s %s\n", e["time"].get<double>(), source.c_str(), e["kind"].get<std::string>().c_str(), faults.c_str());
  }
}

void replay_arr(const runtime::ArrDesign& d, const std::string& design, const std::string& log_path, const std::string& out,
                bool as_json, bool resample) {
  if (resample) throw UsageError("--resample: not for an ARR design (its filters are designed for its sample time)");
  const Log log = read_log(log_path);
  const ArrReplay r = replay_arr_log(d, log, !out.empty());
  if (!out.empty()) write_log(r.trace, out);
  if (as_json) {
    json j;
    j["events"] = r.events;
    j["samples"] = log.samples();
    j["missing_samples"] = r.missing;
    j["invalid_samples"] = r.invalid;
    j["ts"] = d.sample_time;
    j["log_ts"] = r.log_ts;
    j["resampled"] = false;
    j["faults"] = d.faults;
    j["rows"] = r.rows;
    j["kind"] = "arr";
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("design  %s: %zu analytical redundancy relations, ts = %g s\n", design.c_str(), d.relations.size(), d.sample_time);
  std::printf("log     %s: %ld samples, %ld with missing values\n", log_path.c_str(), static_cast<long>(log.samples()), r.missing);
  print_events(r.events);
  if (!out.empty()) std::printf("wrote %s\n", out.c_str());
}

}  // namespace fdi::cli

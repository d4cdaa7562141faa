// fdi replay DESIGN.json LOG.csv for an ARR design (replay_arr.h). Columns are matched by name
// (the design's signals); the log must be at the design's sample time (the filters and windows
// are designed for it; no resampling). Events: detected, isolated (with the single matching row),
// cleared (fdi/runtime/arr_unit.h, "Decision"); -o writes time, r_j, a_j, alarm_j per sample.
#include "replay_arr.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "fdi/core/input_error.h"
#include "fdi/evaluation/log_file.h"
#include "fdi/runtime/arr_unit.h"
#include "fdi/runtime/design.h"

namespace fdi::cli {

bool replay_arr(const std::string& design, const std::string& log_path, const std::string& out, bool as_json, bool resample) {
  std::ifstream f(design, std::ios::binary);
  if (!f) return false;  // the generator path reports it
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  if (!runtime::has_arr_section(text)) return false;
  const json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded()) return false;
  const bool units = (doc.contains("residual_generators") && doc["residual_generators"].is_array() &&
                      !doc["residual_generators"].empty()) ||
                     (doc.contains("observers") && doc["observers"].is_array() && !doc["observers"].empty());
  if (units) return false;  // generators and observers are replayed; the "arr" section is not
  if (resample) throw UsageError("--resample: not for an ARR design (its filters are designed for its sample time)");
  auto d = std::make_shared<const runtime::ArrDesign>([&] {
    try {
      return runtime::parse_arr(text, design);
    } catch (const runtime::DesignError& e) {
      throw InputError(design, e.key(), e.problem());
    }
  }());
  const Log log = read_log(log_path);
  const Index N = log.samples();
  if (N < 2) throw InputError(log.file, "time", "the log needs at least two samples");
  const double ts = (log.time(N - 1) - log.time(0)) / static_cast<double>(N - 1);
  if (std::abs(ts - d->sample_time) > 1e-6 * d->sample_time)
    throw InputError(log.file, "time", "sample time " + std::to_string(ts) + " s differs from the design's " +
                                           std::to_string(d->sample_time) + " s");
  std::vector<Index> col;
  for (const auto& s : d->layout) {
    const Index c = log.column(s);
    if (c < 0) throw InputError(log.file, s, "no such column; the design reads it");
    col.push_back(c);
  }
  runtime::HostedArrUnit unit(d);
  const std::size_t nr = d->relations.size();
  std::vector<double> sample(col.size());
  json events = json::array();
  long missing = 0, invalid = 0;
  Log trace;
  trace.time = log.time;
  for (const auto& r : d->relations) trace.names.push_back(r.name);
  for (const auto& r : d->relations) trace.names.push_back("a_" + r.name);
  for (const auto& r : d->relations) trace.names.push_back("alarm_" + r.name);
  if (!out.empty()) trace.values.resize(N, static_cast<Index>(3 * nr));
  for (Index k = 0; k < N; ++k) {
    for (std::size_t i = 0; i < col.size(); ++i) sample[i] = log.values(k, col[i]);
    const runtime::ArrOutput& o = unit->step(log.time(k), sample.data());
    missing += o.missing;
    invalid += o.valid == 0;
    if (!out.empty())
      for (std::size_t j = 0; j < nr; ++j) {
        const Index jj = static_cast<Index>(j), n = static_cast<Index>(nr);
        trace.values(k, jj) = o.r[j];
        trace.values(k, n + jj) = o.a[j];
        trace.values(k, 2 * n + jj) = o.alarm[j];
      }
    std::vector<std::string> cand;
    for (std::size_t i = 0; i < o.rows; ++i)
      if (o.candidate[i]) cand.push_back(d->faults[i]);
    if (o.events & runtime::kArrDetected) events.push_back({{"time", log.time(k)}, {"kind", "detected"}, {"candidates", cand}});
    if (o.events & runtime::kArrIsolated) events.push_back({{"time", log.time(k)}, {"kind", "isolated"}, {"faults", cand}});
    if (o.events & runtime::kArrCleared) events.push_back({{"time", log.time(k)}, {"kind", "cleared"}});
  }
  if (!out.empty()) write_log(trace, out);
  json rows = json::array();
  for (const auto& r : d->relations) rows.push_back(r.name);
  if (as_json) {
    json j;
    j["events"] = events;
    j["samples"] = N;
    j["missing_samples"] = missing;
    j["invalid_samples"] = invalid;
    j["ts"] = d->sample_time;
    j["log_ts"] = ts;
    j["resampled"] = false;
    j["faults"] = d->faults;
    j["rows"] = rows;
    j["kind"] = "arr";
    std::cout << j.dump(2) << "\n";
    return true;
  }
  std::printf("design  %s: %zu analytical redundancy relations, ts = %g s\n", design.c_str(), nr, d->sample_time);
  std::printf("log     %s: %ld samples, %ld with missing values\n", log_path.c_str(), static_cast<long>(N), missing);
  if (events.empty()) std::printf("no alarm\n");
  for (const auto& e : events) {
    std::string faults;
    for (const auto& x : e.value("faults", e.value("candidates", json::array()))) faults += (faults.empty() ? "" : ", ") + x.get<std::string>();
    std::printf("%10.4f  %-9s %s\n", e["time"].get<double>(), e["kind"].get<std::string>().c_str(), faults.c_str());
  }
  if (!out.empty()) std::printf("wrote %s\n", out.c_str());
  return true;
}

}  // namespace fdi::cli

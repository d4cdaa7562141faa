// fdi replay DESIGN.json LOG.csv [--json] [-o OUT.csv] [--resample]: runs the runtime evaluator
// over a log (columns matched by name) and prints the alarm onsets, isolated faults and clears
// with their times (CONTRACTS.md section 2); -o writes the residuals, evaluated values, bits and
// decisions per sample. A log at another sample time is rejected unless --resample.
//
// Also here: fdi export-c DESIGN.json -o design.c [--symbol NAME], the design as C99 static
// arrays for targets without a file system (the runtime's generator, fdi::runtime::c_source.h).
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "fdi/core/input_error.h"
#include "fdi/evaluation/replay.h"
#include "fdi/runtime/c_source.h"
#include "fdi/runtime/load_design.h"
#include "replay_arr.h"

namespace fdi::cli {
namespace {

struct Args {
  std::string design, log, out;
  bool as_json = false, resample = false;
};

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

void run(const Args& a) {
  if (replay_arr(a.design, a.log, a.out, a.as_json, a.resample)) return;  // a design of ARRs only
  const DesignSpec spec = read_design(a.design);
  const auto compiled = compile_design(spec, a.design);
  const Log log = read_log(a.log);
  ReplayOptions opt;
  opt.resample = a.resample;
  opt.trace = !a.out.empty();
  const ReplayResult r = replay(*compiled, log, opt);
  if (!a.out.empty()) write_log(r.trace_log(), a.out);

  if (a.as_json) {
    json ev = json::array();
    for (const auto& e : r.events) {
      json j = {{"time", e.time}, {"kind", e.kind}};
      if (e.kind == "isolated") j["faults"] = e.faults;
      ev.push_back(j);
    }
    json j;
    j["events"] = ev;
    j["samples"] = r.samples;
    j["missing_samples"] = r.missing_samples;
    j["invalid_samples"] = r.invalid_samples;
    j["ts"] = r.ts;
    j["log_ts"] = r.log_ts;
    j["resampled"] = r.resampled;
    j["faults"] = r.faults;
    j["rows"] = r.rows;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("design  %s: %zu rows, ts = %g s\n", a.design.c_str(), r.rows.size(), r.ts);
  std::printf("log     %s: %ld samples%s, %ld with missing values\n", a.log.c_str(), static_cast<long>(r.samples),
              r.resampled ? " (resampled)" : "", static_cast<long>(r.missing_samples));
  if (r.events.empty()) std::printf("no alarm\n");
  for (const auto& e : r.events)
    std::printf("%10.4f  %-9s %s\n", e.time, e.kind.c_str(), e.kind == "isolated" ? join(e.faults, ", ").c_str() : "");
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
  std::string design, out, symbol = "fdi_design";
};

void run_c(const CArgs& a) {
  runtime::Design d;
  try {
    d = runtime::load_design(a.design);
  } catch (const runtime::DesignError& e) {
    throw InputError(a.design, e.key(), e.problem());
  }
  write_file_atomic(a.out, runtime::generate_c_source(d, a.symbol));
  std::printf("wrote %s: const fdi_design_desc* %s(void)\n", a.out.c_str(), a.symbol.c_str());
}

void add_export_c(CLI::App& app) {
  auto* cmd = app.add_subcommand("export-c", "Write a design as C99 source (static arrays) for targets without a file system");
  auto a = std::make_shared<CArgs>();
  cmd->add_option("DESIGN", a->design, "design file (fdi-design/1)")->required();
  cmd->add_option("-o,--output", a->out, "C file to write")->required();
  cmd->add_option("--symbol", a->symbol, "name of the accessor function (default fdi_design)");
  cmd->callback([a] { run_c(*a); });
}
const bool registered_c = register_command(85, add_export_c);

}  // namespace
}  // namespace fdi::cli

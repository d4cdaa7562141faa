// fdi pipeline MODEL.toml --scenario S.toml [--faultfree S0.toml] -o DIR [--runs N] [--seed K]
//              [--threads T] [--force] [--json]
// The design-and-evaluation pipeline with the options derived from the model and the scenario
// (fdi/evaluation/pipeline_defaults.h: fault normalisation, residual poles, noise-aware ranking,
// evaluation filter, hold, isolation delay): select -> thresholds (2N fault-free Monte Carlo runs of
// the fault-free scenario: --faultfree, else the scenario with its [[faults]] removed) -> simulate
// -> replay -> evaluate (min(N, 20) faulty runs and N fault-free runs on seeds K + 1000.., not the
// thresholds' runs) -> plot. Each step is this program run as a child process with the derived
// options, its command line printed so that it can be run by hand; the results are exactly those of
// the separate commands. DIR gets design.json, thresholds.json, log.csv, trace.csv, plot.svg,
// report.md (what was detected and isolated when, the false alarms of the fault-free runs, every
// derived option and why) and, without --faultfree, scenario_faultfree.toml.
// With step faults in the scenario, a selected generator blind at DC to a fault of its signature
// (|R_fj(0)| <= tol::dc_blind ||R_fj||_inf, fdi/selection/dc_blindness.h: the rule of fdi select,
// relative to the column's own H-inf gain) stops the pipeline (exit 1): no threshold can use it.
// The observer path: when fdi select keeps no generator (e.g. the open-loop unstable pendulum,
// whose one candidate has an unstable uncertainty map), the pipeline designs the sensor-fault
// reconstruction observer (fdi reconstruct at the scenario's ts) instead and thresholds it with the
// reconstruction's defaults (pipeline_defaults.h, observer_filter: the low-pass evaluation filter
// and the hold from the observer's bandwidth, the fault episode and ts); a model without the
// reconstruction problem still fails (exit 1, both reasons). The report says which path it took.
// A SIGINT, SIGTERM or SIGHUP removes the temporary directory (and the step running) before the
// pipeline dies of it; a step killed by a signal is reported as "killed by signal N".
// All or nothing: everything is built in a temporary directory beside DIR, renamed to DIR at the
// end; an existing non-empty DIR is refused unless --force.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "cli.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/core/input_error.h"
#include "fdi/evaluation/pipeline_defaults.h"
#include "fdi/evaluation/scenario.h"
#include "fdi/evaluation/thresholds.h"
#include "fdi/export/design_file.h"
#include "fdi/model/interconnect.h"
#include "fdi/model/log_file.h"
#include "fdi/model/model_file.h"
#include "fdi/selection/dc_blindness.h"
#include "fdi/selection/select_study.h"
#include "fdi/synthesis/residual_generator.h"

extern char** environ;

namespace fdi::cli {
namespace {

namespace fs = std::filesystem;

struct Args {
  std::string model, scenario, faultfree, dir;
  std::size_t runs = 100;
  std::int64_t seed = -1;
  unsigned threads = 1;
  bool force = false, as_json = false;
};

std::string quoted(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=.,:/@%") ==
                        std::string::npos)
    return s;
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A termination signal (SIGINT, SIGTERM, SIGHUP) received during the pipeline, and the step's
// process to pass it on to: the handler only records and forwards (async-signal-safe); the
// pipeline then unwinds (removing its temporary directory) and dies of the signal
// (run_with_signals).
volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_child = 0;

extern "C" void on_termination_signal(int sig) {
  g_signal = sig;
  if (g_child > 0) ::kill(static_cast<pid_t>(g_child), sig);
}

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("pipeline: interrupted by signal " + std::to_string(g_signal)) {}
};

void check_signal() {
  if (g_signal != 0) throw Interrupted();
}

// The temporary directory beside DIR; removed unless released.
struct TempDir {
  std::string path;
  bool keep = false;
  ~TempDir() {
    if (keep || path.empty()) return;
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// One step: this program with `args`, run in a child process (stdout and stderr to files in tmp).
struct Runner {
  std::string tmp, dir;
  bool quiet = false;
  std::vector<std::string> commands;  // as printed (paths of DIR)
  int count = 0;

  std::string shown(const std::string& a) const {
    if (a.compare(0, tmp.size(), tmp) == 0) return dir + a.substr(tmp.size());
    return a;
  }
  // Runs the step; its standard output returned. A failing step: its message (last line of its
  // standard error) rethrown with its exit status (2: bad input, else a numerical failure).
  std::string run(const std::vector<std::string>& args) {
    std::string line = "fdi";
    for (const std::string& a : args) line += " " + quoted(shown(a));
    commands.push_back(line);
    check_signal();
    if (!quiet) std::cout << "$ " << line << std::endl;
    const std::string out = tmp + "/.step" + std::to_string(++count) + ".out";
    const std::string err = tmp + "/.step" + std::to_string(count) + ".err";
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    std::vector<std::string> argv_s{"fdi"};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : argv_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, "/proc/self/exe", &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw NumericalFailure(std::string("pipeline: cannot start a step: ") + std::strerror(rc));
    g_child = pid;
    if (g_signal != 0) ::kill(pid, g_signal);  // arrived between the check and the spawn
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
      if (errno != EINTR) {
        g_child = 0;
        throw NumericalFailure("pipeline: waitpid failed");
      }
    g_child = 0;
    std::string text = read_text(out), etext = read_text(err);
    fs::remove(out);
    fs::remove(err);
    check_signal();
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return text;
    if (WIFSIGNALED(status))
      throw NumericalFailure("pipeline: step '" + line + "' killed by signal " + std::to_string(WTERMSIG(status)));
    std::string msg;
    std::istringstream es(etext);
    for (std::string l; std::getline(es, l);)
      if (!l.empty()) msg = l;
    for (const std::string p : {"fdi: ", "numerical failure: "})
      if (msg.compare(0, p.size(), p) == 0) msg = msg.substr(p.size());
    if (msg.empty()) msg = "step '" + line + "' failed";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 2) throw UsageError(msg);
    throw NumericalFailure(msg + " (step: " + line + ")");
  }
};

std::string fmt(double x) { return format_double(x); }
// A number for the report: 6 significant digits.
std::string short_fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}
// Markdown table cell text: '|' escaped.
std::string cell(const std::string& s) {
  std::string r;
  for (char c : s) r += c == '|' ? std::string("\\|") : std::string(1, c);
  return r;
}

std::string fault_set(const json& faults) {
  std::string s;
  for (const auto& f : faults) s += (s.empty() ? "" : ", ") + f.get<std::string>();
  return "{" + s + "}";
}

// ||R_fj||_inf per fault j of fp for a generator Q whose inputs are signals of fp.reads (by name, in
// any order): Q reads the plant through a selection of fp.reads, then the internal form R_f
// (residual_generator.h) column by column; inf for an unstable column.
std::vector<double> fault_hinf_gain(const StateSpace& Q, const FaultPlant& fp) {
  const std::vector<std::string> in = Q.input_names();
  Matrix S = Matrix::Zero(static_cast<Index>(in.size()), static_cast<Index>(fp.reads.size()));
  for (std::size_t k = 0; k < in.size(); ++k) {
    const auto r = std::find(fp.reads.begin(), fp.reads.end(), in[k]);
    if (r == fp.reads.end()) throw std::invalid_argument("fault_hinf_gain: the generator reads '" + in[k] + "', not a signal of the plant");
    S(static_cast<Index>(k), static_cast<Index>(r - fp.reads.begin())) = 1.0;
  }
  ResidualGenerator rg;
  rg.Q = series(StateSpace::gain(S, Q.ts()), Q);
  internal_form(fp, rg);
  std::vector<double> g;
  const StateSpace& R = rg.Rf;
  for (Index j = 0; j < R.num_inputs(); ++j) {
    const StateSpace col = R.is_descriptor() ? StateSpace(R.A(), R.E(), R.B().col(j), R.C(), R.D().col(j), R.ts())
                                             : StateSpace(R.A(), R.B().col(j), R.C(), R.D().col(j), R.ts());
    const HinfResult h = hinf_norm(col);
    const bool ok = h.stable && (h.status == Status::solved || h.status == Status::solved_inaccurate);
    g.push_back(ok ? h.value : std::numeric_limits<double>::infinity());
  }
  return g;
}

// DIR must be creatable: its parent exists, and DIR is absent, an empty directory, or --force.
fs::path checked_dir(const Args& a) {
  fs::path d = fs::path(a.dir).lexically_normal();
  if (d.filename().empty()) d = d.parent_path();
  if (d.empty()) throw InputError(a.dir, "-o", "not a directory name");
  const fs::path parent = d.has_parent_path() ? d.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) throw InputError(a.dir, "-o", "its parent directory does not exist");
  if (fs::exists(d, ec)) {
    if (!fs::is_directory(d, ec)) throw InputError(a.dir, "-o", "exists and is not a directory");
    if (!fs::is_empty(d, ec) && !a.force) throw InputError(a.dir, "-o", "exists and is not empty (give --force to replace it)");
    // --force never replaces a directory that holds an input of the run.
    const fs::path cd = fs::weakly_canonical(d, ec);
    for (const std::string& in : {a.model, a.scenario, a.faultfree}) {
      if (in.empty()) continue;
      const fs::path ci = fs::weakly_canonical(fs::path(in), ec);
      const auto [end, rest] = std::mismatch(cd.begin(), cd.end(), ci.begin(), ci.end());
      if (end == cd.end()) throw InputError(a.dir, "-o", "holds the input " + in + ": not replaced");
    }
  }
  return d;
}

void run(const Args& a) {
  if (a.runs < 1) throw UsageError("--runs: at least 1");
  // The thresholds step runs 2N fault-free Monte Carlo runs: refused here, before select runs.
  if (a.runs > kMaxMonteCarloRuns / 2)
    throw UsageError("--runs: at most " + std::to_string(kMaxMonteCarloRuns / 2) + " (the thresholds step runs 2N of at most " +
                     std::to_string(kMaxMonteCarloRuns) + " Monte Carlo runs), asked for " + std::to_string(a.runs));
  const fs::path dir = checked_dir(a);
  const Model model = Model::load(a.model);
  const Scenario scenario = load_scenario(a.scenario);
  check_scenario(scenario, model);
  if (!a.faultfree.empty()) {
    const Scenario ff = load_scenario(a.faultfree);
    check_scenario(ff, model);
    if (!ff.faults.empty()) throw InputError(a.faultfree, "faults", "a fault-free scenario has no [[faults]]");
  }
  const std::string ff_text =
      a.faultfree.empty()
          ? fault_free_scenario_text(read_text(a.scenario), a.scenario, fs::path(a.scenario).parent_path().string())
          : std::string();
  const PipelineDefaults d = pipeline_defaults(model, scenario);
  const std::uint64_t seed = a.seed >= 0 ? static_cast<std::uint64_t>(a.seed) : scenario.seed;
  const std::string threads = std::to_string(std::max(1u, a.threads));

  // The temporary directory beside DIR.
  TempDir tmp;
  {
    const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
    std::string pattern = (parent / ("." + dir.filename().string() + ".pipeline-XXXXXX")).string();
    if (!mkdtemp(pattern.data())) throw InputError(a.dir, "-o", std::string("cannot create a temporary directory beside it: ") + std::strerror(errno));
    tmp.path = pattern;
    const mode_t mask = ::umask(0);
    ::umask(mask);
    fs::permissions(tmp.path, static_cast<fs::perms>(0777 & ~mask));  // as mkdir would (mkdtemp gives 0700)
  }
  Runner step{tmp.path, dir.string(), a.as_json, {}, 0};
  const auto at = [&](const std::string& f) { return tmp.path + "/" + f; };
  std::string ff = a.faultfree;
  if (ff.empty()) {
    ff = at("scenario_faultfree.toml");
    std::ofstream o(ff, std::ios::binary);
    o << "# FAULT-FREE copy of " << a.scenario << " written by fdi pipeline ([[faults]] removed)\n" << ff_text;
    if (!o.good()) throw InputError(ff, "", "write failed");
  }

  // select
  std::vector<std::string> sel{"select", a.model};
  if (!d.output_scale.empty()) {
    std::string s;
    for (double x : d.output_scale) s += (s.empty() ? "" : ",") + fmt(x);
    sel.insert(sel.end(), {"--output-scale", s});
  }
  sel.insert(sel.end(), {"--sdeg", fmt(d.sdeg), "--rank", "noise-margin", "--noise-from", a.scenario, "--threads", threads,
                         "-o", at("design.json")});
  step.run(sel);

  // The path: the selected generators, or (select kept none) the reconstruction observer.
  DesignSpec design = read_design(at("design.json"));
  std::vector<DerivedOption> options;  // every derived option as used, in command order
  for (const DerivedOption& o : d.options)
    if (o.command == "select") options.push_back(o);
  std::string path = "nullspace", path_why = "fdi select kept " + std::to_string(design.generators.size()) + " residual generators";
  if (design.generators.empty()) {
    const std::string none = "fdi select kept no residual generator for " + a.model;
    try {
      step.run({"reconstruct", a.model, "--ts", fmt(scenario.ts), "-o", at("design.json")});
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      throw NumericalFailure("pipeline: " + none + " (see the candidate table of the select step, run by hand), and no " +
                             "reconstruction observer: " + e.what() + "; nothing to evaluate");
    }
    design = read_design(at("design.json"));
    if (design.observers.empty()) throw NumericalFailure("pipeline: " + none + ", and fdi reconstruct wrote no observer");
    path = "observer";
    path_why = none + " (see the candidate table of the select step): the sensor-fault reconstruction observer instead";
    ObserverFilter f;
    try {
      f = observer_filter(design.observers.front().system, scenario.ts, scenario.faults.empty() ? 0.0 : d.fault_time_scale);
    } catch (const std::invalid_argument& e) {
      throw NumericalFailure(std::string("pipeline: the reconstruction observer: ") + e.what());
    }
    options.push_back({"thresholds", "--evaluation", "filter:0," + fmt(f.gamma) + "," + fmt(f.gamma),
                       "the reconstruction's low-pass evaluation filter (unit DC gain): " + f.why});
    options.push_back({"thresholds", "--hold", fmt(f.hold), "the observer's slowest time constant 1/sigma (>= 2 ts)"});
    options.push_back({"thresholds", "--false-alarm", fmt(d.false_alarm),
                       "thresholds at the Gumbel quantile of the fault-free run peaks for unseen runs"});
  } else {
    for (const DerivedOption& o : d.options)
      if (o.command == "thresholds") options.push_back(o);
  }

  // The selected generators' DC fault gains (normalised faults, the design's scaling) and the DC
  // blindness of fdi select, relative to each column's H-inf gain (dc_blindness.h).
  const FaultPlant fp = selection_plant(model, d.output_scale);
  std::vector<std::vector<int>> sig;
  std::vector<std::vector<double>> dc, hinf;
  for (const ResidualGeneratorSpec& g : design.generators) {
    sig.push_back(g.signature);
    dc.push_back(dc_fault_gain(g.system, fp));
    hinf.push_back(fault_hinf_gain(g.system, fp));
  }
  for (std::size_t g = 0; g < sig.size() && d.step_faults; ++g) {
    const std::vector<Index> blind = dc_blind_faults(sig[g], dc[g], hinf[g]);
    if (blind.empty()) continue;
    const auto j = static_cast<std::size_t>(blind.front());
    throw NumericalFailure("pipeline: the selected generator " + design.generators[g].name + " has DC gain " + fmt(dc[g][j]) +
                           " for " + fp.faults[j] + " of its signature, at most 1e-4 x its H-inf gain " + fmt(hinf[g][j]) +
                           ": blind to it as a step");
  }

  // thresholds, the faulty log, its replay, the evaluations, the plot
  const std::string runs2 = std::to_string(2 * a.runs), runs = std::to_string(a.runs);
  const std::string faulty_runs = std::to_string(std::min<std::size_t>(a.runs, 20));
  const std::string check_seed = std::to_string(seed + 1000);
  std::vector<std::string> thr{"thresholds", at("design.json"), a.model, "--scenario", ff, "--runs", runs2, "--seed",
                               std::to_string(seed), "--threads", threads};
  for (const DerivedOption& o : options)
    if (o.command == "thresholds" && !o.value.empty()) thr.insert(thr.end(), {o.option, o.value});
  thr.insert(thr.end(), {"-o", at("thresholds.json")});
  step.run(thr);
  step.run({"simulate", a.model, "--scenario", a.scenario, "--seed", std::to_string(seed), "-o", at("log.csv")});
  const json replay = json::parse(step.run({"replay", at("thresholds.json"), at("log.csv"), "-o", at("trace.csv"), "--json"}));
  const json faulty = json::parse(step.run({"evaluate", at("thresholds.json"), a.model, "--scenario", a.scenario, "--runs",
                                            faulty_runs, "--seed", check_seed, "--threads", threads, "--json"}));
  const json free = json::parse(step.run({"evaluate", at("thresholds.json"), a.model, "--scenario", ff, "--runs", runs,
                                          "--seed", check_seed, "--threads", threads, "--json"}));
  step.run({"plot", at("trace.csv"), "--scenario", a.scenario, "-o", at("plot.svg")});

  // The report.
  const json& events = replay.at("events");
  std::ostringstream r;
  r << "# fdi pipeline: " << model.name() << "\n\n"
    << "Model `" << a.model << "`, scenario `" << a.scenario << "` (ts " << fmt(scenario.ts) << " s, " << fmt(scenario.duration)
    << " s), fault-free scenario `" << (a.faultfree.empty() ? "scenario_faultfree.toml" : a.faultfree) << "`, seed " << seed
    << ".\n\nPath: **" << (path == "observer" ? "reconstruction observer" : "residual generators (nullspace)") << "**: " << path_why
    << ".\n\n## What was detected and isolated (replay of log.csv)\n\n| fault | window [s] | first detected [s] | isolated sets in the window |\n|---|---|---|---|\n";
  for (const ScenarioFault& f : scenario.faults) {
    const double end = std::min(f.end, scenario.duration);
    std::string det = "–", sets;
    for (const json& e : events) {
      const double t = e.at("time").get<double>();
      if (t < f.start - time_tolerance(f.start) || t > end + time_tolerance(end)) continue;
      const std::string kind = e.at("kind").get<std::string>();
      if (kind == "detected" && det == "–") det = fmt(t);
      if (kind == "isolated") sets += (sets.empty() ? "" : ", ") + fault_set(e.at("faults")) + " at " + fmt(t);
    }
    r << "| " << f.name << " | " << fmt(f.start) << "-" << fmt(end) << " | " << det << " | " << (sets.empty() ? "–" : sets) << " |\n";
  }
  r << "\nEvents:";
  for (const json& e : events) {
    r << " " << fmt(e.at("time").get<double>()) << " " << e.at("kind").get<std::string>();
    if (e.contains("faults")) r << " " << fault_set(e.at("faults"));
    r << ";";
  }
  r << "\n\n## Monte Carlo (seeds from " << check_seed << ", not the thresholds' runs)\n\n"
    << "- faulty runs: " << faulty.value("runs", 0) << ", faults " << faulty.value("labels", 0) << ": detected "
    << faulty.value("detected", 0) << ", missed " << faulty.value("missed", 0) << ", first isolated set exactly the fault "
    << faulty.value("exact", 0) << "\n"
    << "- fault-free runs: " << free.value("runs", 0) << ": **" << free.value("false_alarms", 0) << " false alarms** in "
    << short_fmt(free.value("fault_free_time", 0.0)) << " s (" << free.value("false_alarm_runs", 0) << " runs with one)\n\n"
    << "## Derived options\n\nFault time scale T = " << fmt(d.fault_time_scale) << " s (" << d.time_scale_from
    << "); faults " << (d.step_faults ? "all steps (piecewise constant)" : "not all steps") << ".\n\n"
    << "| command | option | value | why |\n|---|---|---|---|\n";
  for (const DerivedOption& o : options)
    r << "| " << o.command << " | `" << o.option << "` | " << (o.value.empty() ? "(none)" : "`" + o.value + "`") << " | " << cell(o.why)
      << " |\n";
  if (!design.generators.empty())
    r << "\n## Selected generators\n\nSmallest DC gain over the faults of the signature (normalised faults, the design's scaling), and "
         "the noise-aware margin nu of fdi select (fault response over box part + 3 sigma noise; below 1 the fault is "
         "predicted under the fault-free level of that residual: expect it missed there).\n\n"
         "| generator | signature | smallest DC gain | fault | nu | weakest fault |\n|---|---|---|---|---|---|\n";
  for (std::size_t g = 0; g < design.generators.size(); ++g) {
    std::string s;
    double lo = std::numeric_limits<double>::infinity();
    std::string lo_f = "–";
    for (std::size_t j = 0; j < sig[g].size(); ++j) {
      s += sig[g][j] ? "1" : ".";
      if (sig[g][j] && !(dc[g][j] >= lo)) {
        lo = dc[g][j];
        lo_f = fp.faults[j];
      }
    }
    const json extra = design.generators[g].extra_json.empty() ? json::object() : json::parse(design.generators[g].extra_json);
    const json nu = extra.value("margin", json());
    r << "| " << design.generators[g].name << " | `" << s << "` | " << short_fmt(lo) << " | " << lo_f << " | "
      << (nu.is_number() ? short_fmt(nu.get<double>()) : std::string("–")) << " | " << extra.value("weakest_fault", std::string("–"))
      << " |\n";
  }
  if (!design.observers.empty()) {
    r << "\n## Reconstruction observers\n\n| observer | estimates | order | gamma (xi -> e_f) |\n|---|---|---|---|\n";
    for (const ObserverSpec& o : design.observers) {
      std::string est;
      for (const std::string& f : o.faults) est += (est.empty() ? "" : ", ") + f;
      r << "| " << o.name << " | " << est << " | " << o.system.order() << " | " << (o.gamma ? short_fmt(*o.gamma) : std::string("–"))
        << " |\n";
    }
  }
  r << "\n## Commands (each step as run)\n\n```\n";
  for (const std::string& c : step.commands) r << c << "\n";
  r << "```\n\n![residuals](plot.svg)\n";
  {
    std::ofstream o(at("report.md"), std::ios::binary);
    o << r.str();
    if (!o.good()) throw InputError(dir.string() + "/report.md", "", "write failed");
  }

  // All or nothing: the temporary directory becomes DIR.
  check_signal();
  std::error_code ec;
  std::string old;
  if (fs::exists(dir, ec)) {
    old = (dir.has_parent_path() ? dir.parent_path() : fs::path(".")).string() + "/." + dir.filename().string() + ".old-XXXXXX";
    if (!mkdtemp(old.data())) throw InputError(a.dir, "-o", "cannot move the old directory aside");
    fs::rename(dir, old + "/d", ec);
    if (ec) throw InputError(a.dir, "-o", "cannot move the old directory aside: " + ec.message());
  }
  fs::rename(tmp.path, dir, ec);
  if (ec) {
    std::error_code back;
    if (!old.empty()) fs::rename(old + "/d", dir, back);
    throw InputError(a.dir, "-o", "cannot rename the temporary directory: " + ec.message());
  }
  tmp.keep = true;
  if (!old.empty()) fs::remove_all(old, ec);

  if (a.as_json) {
    json opts = json::array();
    for (const DerivedOption& o : options)
      opts.push_back({{"command", o.command}, {"option", o.option}, {"value", o.value}, {"why", o.why}});
    json gens = json::array();
    for (std::size_t g = 0; g < design.generators.size(); ++g) {
      json gains = json::array();
      for (double x : dc[g]) gains.push_back(number(x));
      gens.push_back({{"name", design.generators[g].name}, {"signature", sig[g]}, {"dc_gain", gains}});
    }
    json j{{"dir", dir.string()},
           {"path", path},
           {"fault_time_scale", d.fault_time_scale},
           {"step_faults", d.step_faults},
           {"derived", opts},
           {"steps", step.commands},
           {"generators", gens},
           {"events", events},
           {"faulty", {{"runs", faulty.value("runs", 0)}, {"detected", faulty.value("detected", 0)},
                       {"missed", faulty.value("missed", 0)}, {"exact", faulty.value("exact", 0)}}},
           {"fault_free", {{"runs", free.value("runs", 0)}, {"false_alarms", free.value("false_alarms", 0)}}},
           {"files", {"design.json", "thresholds.json", "log.csv", "trace.csv", "plot.svg", "report.md"}}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "\nevents:";
  for (const json& e : events) {
    std::cout << "  " << fmt(e.at("time").get<double>()) << " " << e.at("kind").get<std::string>();
    if (e.contains("faults")) std::cout << " " << fault_set(e.at("faults"));
  }
  std::cout << "\nfaulty runs: " << faulty.value("detected", 0) << "/" << faulty.value("labels", 0) << " detected, "
            << faulty.value("exact", 0) << " isolated exactly; fault-free runs: " << free.value("false_alarms", 0)
            << " false alarms in " << free.value("runs", 0) << " runs\nwrote " << dir.string()
            << ": design.json thresholds.json log.csv trace.csv plot.svg report.md\n";
}

// run() with the termination signals caught: on one, the step running gets it too, run() unwinds
// (its temporary directory removed) and this process then dies of the same signal.
void run_with_signals(const Args& a) {
  struct sigaction sa{}, old[3];
  sa.sa_handler = on_termination_signal;
  sigemptyset(&sa.sa_mask);
  const int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
  for (int i = 0; i < 3; ++i) sigaction(sigs[i], &sa, &old[i]);
  const auto restore = [&] {
    for (int i = 0; i < 3; ++i) sigaction(sigs[i], &old[i], nullptr);
  };
  try {
    run(a);
  } catch (...) {
    restore();
    if (g_signal != 0) ::raise(g_signal);
    throw;
  }
  restore();
  if (g_signal != 0) ::raise(g_signal);
}

void add_pipeline(CLI::App& app) {
  auto* cmd = app.add_subcommand("pipeline",
                                 "select -> thresholds -> simulate -> replay -> evaluate -> plot with options derived from "
                                 "the model and the scenario; a report in DIR");
  auto a = std::make_shared<Args>();
  cmd->add_option("MODEL", a->model, "model file (fdi-model/1) with uncertain parameters")->required();
  cmd->add_option("--scenario", a->scenario, "scenario with the faults (fdi-scenario/1)")->required();
  cmd->add_option("--faultfree", a->faultfree, "fault-free scenario (default: the scenario with its [[faults]] removed)");
  cmd->add_option("-o,--dir", a->dir, "output directory (created; refused when not empty unless --force)")->required();
  cmd->add_option("--runs", a->runs, "fault-free runs of the false-alarm check (default 100; thresholds from 2 x runs)");
  cmd->add_option("--seed", a->seed, "seed of the thresholds' runs and the log (default: the scenario's); checks from seed + 1000");
  cmd->add_option("--threads", a->threads, "worker threads of each step (default 1; the result does not depend on it)");
  cmd->add_flag("--force", a->force, "replace an existing non-empty DIR");
  cmd->add_flag("--json", a->as_json, "print one JSON object instead of the step lines and the summary");
  cmd->callback([a] { run_with_signals(*a); });
}
const bool registered = register_command(97, add_pipeline);

}  // namespace
}  // namespace fdi::cli

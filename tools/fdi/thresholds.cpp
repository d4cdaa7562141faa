// fdi thresholds DESIGN.json MODEL.toml --scenario SCEN.toml --runs N [--margin m] -o OUT.json
// fdi thresholds DESIGN.json --logs a.csv,b.csv [--margin m] -o OUT.json
// Thresholds = margin x the largest evaluated value of each residual over fault-free runs
// (Ho & Ossmann 2014, V.B): Monte Carlo simulations of the scenario (faults ignored, parameters uniform in
// the box, noise), or recorded fault-free logs. Writes the design with its thresholds. A design
// still in continuous time is discretized first at --ts (default: the scenario's sample time).
// --false-alarm P: thresholds that a run the thresholds were not set from exceeds with
// probability <= P (Gumbel fit of the per-run peaks, quantile 1 - P/rows; thresholds.h), never
// below margin x the largest value. --isolation-delay: seconds a candidate set must persist
// before it is reported isolated (design decision.isolation_delay).
// --evaluation chi2:N with --false-alarm P (per sample) or --mtbfa T (seconds, P = ts / T): the
// thresholds from theory, no runs (CONTRACTS section 11): J = sum over N samples of |r|^2 of a
// whitened residual (fdi design --method kalman) is chi-square with N p degrees of freedom, the
// threshold its upper P quantile (fdi/evaluation/chi_square.h). --evaluation cusum:NU / glr:W likewise:
// the CUSUM's h for an average run length 1 / P samples by Page's integral equation (Siegmund's
// approximation outside its range), the GLR's by the Bonferroni bound over its window
// (fdi/evaluation/change_detection.h). Every generator must be whitened (fdi whiten, or a --method
// kalman design), else exit 2 naming it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli.h"
#include "fdi/core/did_you_mean.h"
#include "fdi/core/status.h"
#include "fdi/evaluation/change_detection.h"
#include "fdi/evaluation/chi_square.h"
#include "fdi/evaluation/glr_profile.h"
#include "fdi/evaluation/pipeline_defaults.h"
#include "fdi/evaluation/thresholds.h"
#include "fdi/model/model_file.h"
#include "fdi/runtime/design.h"
#include "batch_parts.h"
#include "work_items.h"

namespace fdi::cli {
namespace {

struct Args {
  std::string design, model, scenario, out, logs, method = "zoh", shard;
  std::size_t runs = 100;
  double margin = 1.2, skip = 0.0, ts = 0.0, prewarp = 0.0;
  unsigned threads = 0;
  std::int64_t seed = -1;
  bool as_json = false;
  std::string evaluation, decision;
  double hold = -1.0, false_alarm = 0.0, isolation_delay = -1.0;
  double mtbfa = 0.0;  // --mtbfa, with --evaluation chi2:N, cusum:NU or glr:W
};

// The window of --evaluation rms:N, chi2:N, glr:W: a whole number of samples in 1 .. the runtime's
// limit (fdi/runtime/design.h: a longer window would be refused by every reader of the file).
std::size_t evaluation_window(const std::string& text, const std::string& what) {
  const double w = parse_number(text, what);
  const auto max = static_cast<double>(runtime::kMaxEvaluationWindow);
  if (!(w >= 1 && w <= max) || w != std::floor(w))
    throw UsageError(what + ": " + what.back() + " must be a whole number of samples >= 1 and <= " +
                     std::to_string(runtime::kMaxEvaluationWindow) + " (the runtime's limit), found '" + text + "'");
  return static_cast<std::size_t>(w);
}

// --evaluation: "abs", "rms:N" (N samples) or "filter:alpha,beta,gamma" (Ho & Ossmann eq. 6).
ResidualEvaluation parse_evaluation(const std::string& text) {
  const std::string kind = text.substr(0, text.find(':'));
  const std::string rest = text.find(':') == std::string::npos ? "" : text.substr(text.find(':') + 1);
  if (kind == "abs" && rest.empty()) return ResidualEvaluation::absolute();
  if (kind == "rms") return ResidualEvaluation::moving_rms(evaluation_window(rest, "--evaluation rms:N"));
  if (kind == "chi2") return ResidualEvaluation::chi_square(evaluation_window(rest, "--evaluation chi2:N"));
  if (kind == "cusum") {
    const double nu = parse_number(rest, "--evaluation cusum:NU");
    if (!(nu > 0) || !std::isfinite(nu))
      throw UsageError("--evaluation cusum:NU: NU must be a mean change > 0 (standard deviations)");
    return ResidualEvaluation::cusum(nu);
  }
  if (kind == "glr") {
    // glr:W (a mean change) or glr:W:step:F / glr:W:ramp:F (the signature of fault F through the
    // generator; its profile is computed from MODEL.toml in theory_thresholds).
    const std::size_t c = rest.find(':');
    ResidualEvaluation e = ResidualEvaluation::glr(evaluation_window(rest.substr(0, c), "--evaluation glr:W"));
    if (c == std::string::npos) return e;
    const std::string tail = rest.substr(c + 1);
    const std::size_t c2 = tail.find(':');
    e.shape = tail.substr(0, c2);
    e.fault = c2 == std::string::npos ? "" : tail.substr(c2 + 1);
    if ((e.shape != "step" && e.shape != "ramp") || e.fault.empty())
      throw UsageError("--evaluation glr:W:SHAPE:F: SHAPE must be step or ramp and F a fault, got '" + text + "'");
    return e;
  }
  if (kind == "filter") {
    const std::vector<double> v = parse_numbers(rest, "--evaluation filter:alpha,beta,gamma");
    if (v.size() != 3 || v[0] < 0 || v[1] < 0 || v[2] < 0)
      throw UsageError("--evaluation filter:alpha,beta,gamma: three numbers >= 0 expected, got '" + rest + "'");
    return ResidualEvaluation::filter(v[0], v[1], v[2]);
  }
  throw UsageError("--evaluation: expected abs, rms:N, chi2:N, cusum:NU, glr:W or filter:alpha,beta,gamma, got '" + text +
                   "'");
}

std::string command_line(const Args& a) {
  std::ostringstream c;
  c << "fdi thresholds " << a.design;
  if (!a.logs.empty()) c << " --logs " << a.logs;
  else c << " " << a.model << " --scenario " << a.scenario << " --runs " << a.runs;
  c << " --margin " << a.margin;
  if (a.false_alarm > 0) c << " --false-alarm " << a.false_alarm;
  if (a.isolation_delay >= 0) c << " --isolation-delay " << a.isolation_delay;
  if (!a.evaluation.empty()) c << " --evaluation " << a.evaluation;
  if (a.hold >= 0) c << " --hold " << a.hold;
  if (!a.decision.empty()) c << " --decision " << a.decision;
  c << " -o " << a.out;
  return c.str();
}

// The arguments that decide the result, as a part file records them (batch_parts.h); not the
// output, the threads or --json.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Args, design, model, scenario, runs, margin, skip, ts, method, prewarp, seed, evaluation,
                                   decision, hold, false_alarm, isolation_delay)

// A run's peaks as the text of a work item (work_items.h), and back: exact (shortest round-trip
// numbers, an overflow to inf as null).
std::string peaks_text(const RunPeaks& p) {
  json peak = json::array(), time = json::array();
  for (double v : p.peak) peak.push_back(number(v));
  for (double v : p.time) time.push_back(number(v));
  return json{{"peak", peak}, {"time", time}, {"overflow_row", p.overflow_row}, {"overflow_time", number(p.overflow_time)}}.dump();
}

RunPeaks peaks_from_json(const json& j, const std::string& path, std::size_t item) {
  auto value = [](const json& v) { return v.is_null() ? std::numeric_limits<double>::infinity() : v.get<double>(); };
  RunPeaks p;
  try {
    for (const json& v : j.at("peak")) p.peak.push_back(value(v));
    for (const json& v : j.at("time")) p.time.push_back(value(v));
    p.overflow_row = j.at("overflow_row").get<Index>();
    p.overflow_time = value(j.at("overflow_time"));
  } catch (const json::exception& e) {
    throw InputError(path, "results[item " + std::to_string(item) + "]", std::string("not the peaks of a run: ") + e.what());
  }
  return p;
}

// --evaluation given (not "design", which keeps the design's evaluations as they are).
bool evaluation_given(const Args& a) { return !a.evaluation.empty() && a.evaluation != "design"; }

// The default evaluation of a reconstruction without --evaluation (pipeline_defaults.h,
// observer_filter): each observer whose evaluation is the plain |f_hat| gets the low-pass filter
// derived from its bandwidth, the design's sample time and the scenario's fault episodes (none:
// fault-free runs or logs). The design is discrete here. Returns what was set, for --json and the
// provenance.
json default_observer_filters(DesignSpec& design, const Args& a, const Scenario* scenario) {
  json set = json::array();
  if (!a.evaluation.empty()) return set;
  const double T = scenario && !scenario->faults.empty() ? fault_time_scale(*scenario).first : 0.0;
  // The hold (the observer's slowest time constant) when neither the design nor --hold sets one.
  const bool set_hold = a.hold == -1.0 && design.decision.hold_time <= 0.0;
  double hold = 0.0;
  for (auto& o : design.observers) {
    if (o.evaluation.kind != EvaluationKind::abs) continue;
    ObserverFilter f;
    try {
      f = observer_filter(o.system, design.sample_time, T);
    } catch (const std::invalid_argument& e) {
      throw InputError(a.design, "observers." + o.name, std::string(e.what()).substr(std::string("observer_filter: ").size()) +
                                                            " (give --evaluation)");
    }
    o.evaluation = ResidualEvaluation::filter(0.0, f.gamma, f.gamma);
    set.push_back({{"observer", o.name}, {"evaluation", "filter:0," + format_double(f.gamma) + "," + format_double(f.gamma)},
                   {"gamma", f.gamma}, {"decay", f.decay}, {"hold", set_hold ? json(f.hold) : json(nullptr)}, {"why", f.why}});
    if (set_hold) hold = std::max(hold, f.hold);
    design.provenance.notes.push_back("evaluation of observer " + o.name + ": filter:0," + format_double(f.gamma) + "," +
                                      format_double(f.gamma) + " (the reconstruction default: " + f.why +
                                      "; --evaluation design keeps |f_hat|)");
  }
  if (hold > 0.0) {
    design.decision.hold_time = hold;
    design.provenance.notes.push_back("decision hold " + format_double(hold) +
                                      " s: the slowest observer time constant (the reconstruction default; --hold sets another)");
  }
  return set;
}

// The decision's hold time and isolation delay at most 1e9 samples of the design's sample time (the
// runtime's limit, docs/limits.md), refused before any run naming the option that caused it: --ts
// 1e-12 ran every Monte Carlo run and then failed in the writer naming no option.
void check_decision_samples(const DesignSpec& design, const Args& a) {
  const double ts = design.sample_time;
  const auto check = [&](double value, const char* key, double given, const char* option) {
    if (!(value / ts > 1e9)) return;
    char msg[256];
    std::snprintf(msg, sizeof msg, "%.6g s is more than 1e9 samples of the sample time %.6g s", value, ts);
    const char* who = given >= 0 ? option : a.ts > 0 ? "--ts" : nullptr;  // the value's option first
    if (!who) throw InputError(a.design, std::string("decision.") + key, msg);
    throw UsageError(std::string(who) + ": decision." + key + " " + msg);
  };
  check(design.decision.hold_time, "hold_time", a.hold, "--hold");
  check(design.decision.isolation_delay, "isolation_delay", a.isolation_delay, "--isolation-delay");
}

// A statistical test on a whitened residual: thresholds from theory for a false-alarm level.
bool statistical(EvaluationKind k) {
  return k == EvaluationKind::chi2 || k == EvaluationKind::cusum || k == EvaluationKind::glr;
}

// The threshold of a row of `entries` whitened entries for false-alarm probability P per sample,
// with its degrees of freedom (chi2: N p; glr: p per window length; cusum: the entries).
double theory_threshold(const ResidualEvaluation& e, double P, std::size_t entries, double& dof) {
  switch (e.kind) {
    case EvaluationKind::chi2:
      dof = static_cast<double>(e.window) * static_cast<double>(entries);
      return chi2_quantile_sf(P, dof);
    case EvaluationKind::glr:
      // A fault signature: each onset's statistic is chi-square with 1 degree of freedom.
      dof = e.shape.empty() ? static_cast<double>(entries) : 1.0;
      return glr_threshold(P, e.window, e.shape.empty() ? entries : 1);
    default:
      dof = static_cast<double>(entries);
      try {
        return cusum_threshold(e.nu, 1.0 / P, entries);
      } catch (const std::invalid_argument& x) {
        throw UsageError(std::string("--evaluation cusum: ") + x.what());
      }
  }
}

// Thresholds from theory assume a whitened residual: every generator is a Kalman innovation one
// (fdi design --method kalman: provenance "method": "kalman") or whitened by fdi whiten ("whitened":
// true); observers never are. Else exit 2 naming the first unit and saying how to whiten it.
void require_whitened(const DesignSpec& design, const Args& a) {
  const json prov = design.provenance.extra_json.empty() ? json::object() : json::parse(design.provenance.extra_json);
  const bool kalman = prov.is_object() && prov.contains("method") && prov["method"] == "kalman";
  const std::string how = ": thresholds from theory (--evaluation chi2:N, cusum:NU or glr:W with --false-alarm or "
                          "--mtbfa) assume a whitened residual, N(0, I) and white without faults; whiten it first: "
                          "fdi whiten " + a.design + " MODEL.toml --scenario SCEN.toml -o WHITE.json (or design with "
                          "--method kalman)";
  for (std::size_t i = 0; i < design.generators.size(); ++i) {
    const ResidualGeneratorSpec& g = design.generators[i];
    const json extra = g.extra_json.empty() ? json::object() : json::parse(g.extra_json);
    const bool whitened = extra.is_object() && extra.contains("whitened") && extra["whitened"] == true;
    if (!kalman && !whitened)
      throw InputError(a.design, "residual_generators[" + std::to_string(i) + "]",
                       "generator \"" + g.name + "\" is not whitened" + how);
  }
  if (!design.observers.empty())
    throw InputError(a.design, "observers[0]",
                     "observer \"" + design.observers.front().name + "\" estimates faults, it is not a whitened residual" + how);
}

// The thresholds from theory (--evaluation chi2:N, cusum:NU or glr:W with --false-alarm P or --mtbfa
// T); false when the options do not ask for them. The design's evaluations become the one given.
bool theory_thresholds(const Args& a) {
  const bool chi2 = evaluation_given(a) && statistical(parse_evaluation(a.evaluation).kind);
  if (a.mtbfa != 0.0 && !chi2)
    throw UsageError("--mtbfa: only with --evaluation chi2:N, cusum:NU or glr:W (thresholds from theory)");
  if (!chi2 || (a.false_alarm <= 0 && a.mtbfa == 0.0)) return false;
  if (a.false_alarm > 0 && a.mtbfa != 0.0) throw UsageError("--false-alarm and --mtbfa exclude each other");
  if (!(a.false_alarm >= 0 && a.false_alarm < 1)) throw UsageError("--false-alarm: must be in (0, 1)");
  if (!a.logs.empty() || !a.decision.empty() || a.hold != -1.0 || a.isolation_delay != -1.0)
    throw UsageError("--logs, --decision, --hold, --isolation-delay: not with thresholds from theory "
                     "(--evaluation chi2:N, cusum:NU or glr:W with --false-alarm or --mtbfa)");
  DesignSpec design = read_design(a.design);
  require_whitened(design, a);
  const ResidualEvaluation e = parse_evaluation(a.evaluation);
  const bool signature = !e.shape.empty();  // glr:W:step:F or glr:W:ramp:F
  if (signature && a.model.empty())
    throw UsageError("--evaluation glr:W:" + e.shape + ":F: give MODEL.toml, the plant whose fault the GLR's profile follows");
  if (signature && std::find(design.faults.begin(), design.faults.end(), e.fault) == design.faults.end())
    throw UsageError("--evaluation glr:W:" + e.shape + ":F: \"" + e.fault + "\" is not a fault of " + a.design +
                     did_you_mean(e.fault, design.faults));
  for (auto& g : design.generators) g.evaluation = e;
  for (auto& o : design.observers) o.evaluation = e;
  if (a.mtbfa != 0.0 && !(a.mtbfa > 0 && std::isfinite(a.mtbfa))) throw UsageError("--mtbfa: must be > 0 seconds");
  ExportOptions ex;
  ex.ts = a.ts;
  if (!a.scenario.empty() && !(ex.ts > 0) && !(design.sample_time > 0)) ex.ts = load_scenario(a.scenario).ts;
  design = discretize_design(design, ex);
  if (!(design.sample_time > 0)) throw UsageError(a.design + ": a continuous-time design needs --ts");
  check_decision_samples(design, a);
  const double ts = design.sample_time;
  const double P = a.mtbfa > 0 ? ts / a.mtbfa : a.false_alarm;
  if (!(P > 0 && P < 1)) throw UsageError("--mtbfa: must exceed the sample time " + std::to_string(ts) + " s");
  const std::size_t N = e.window;
  const bool cusum = e.kind == EvaluationKind::cusum;
  json size_se = json::array();  // glr of a fault signature: 1 / sqrt(sum |g|^2) per row
  if (signature) {
    // The profile of each generator: its response to a unit step / ramp of the fault through the
    // plant at nominal parameters, discretized at the design's ts (fdi/evaluation/glr_profile.h).
    const Model model = Model::load(a.model);
    const auto& f_inputs = model.inputs("f");
    if (std::find(f_inputs.begin(), f_inputs.end(), e.fault) == f_inputs.end())
      throw InputError(a.model, "inputs.f", "no fault \"" + e.fault + "\" (--evaluation " + a.evaluation + ")" +
                                                did_you_mean(e.fault, f_inputs));
    constexpr double kSampleTimeRelTol = 1e-9;  // the runtime's rule for a unit's ts (validate())
    try {
      const StateSpace plant = model.evaluate();
      if (plant.is_discrete() && std::fabs(plant.ts() - ts) > kSampleTimeRelTol * ts)
        throw InputError(a.model, "ts", "the model is discrete at another sample time than the design's " + format_double(ts) + " s");
      // A generator that does not see F (decoupled from it by design) gets the zero profile: its
      // statistic is 0 at every sample, it never alarms, and its size_se is null. Exit 2 only when
      // no generator sees F.
      const FaultShape shape = e.shape == "ramp" ? FaultShape::ramp : FaultShape::step;
      std::size_t seen = 0;
      for (std::size_t i = 0; i < design.generators.size(); ++i) {
        ResidualGeneratorSpec& g = design.generators[i];
        Matrix profile = glr_fault_profile(g.system, plant, e.fault, shape, N, ts);
        if (fault_profile_is_zero(profile, glr_fault_profile_scale(g.system, plant, e.fault, shape, N, ts))) {
          profile.setZero();
          size_se.push_back(nullptr);
        } else {
          ++seen;
          size_se.push_back(1.0 / profile.norm());
        }
        g.evaluation = ResidualEvaluation::glr_signature(std::move(profile), e.fault, e.shape);
      }
      if (seen == 0 && !design.generators.empty())
        throw InputError(a.design, "residual_generators[0]",
                         "generator \"" + design.generators.front().name + "\" does not see fault \"" + e.fault + "\": its " +
                             e.shape + " response over " + std::to_string(N) + " samples is zero (every entry <= 1e-4 of its "
                             "scale without cancellation), and so is every generator's (--evaluation " + a.evaluation + ")");
    } catch (const NumericalError& x) {
      throw NumericalFailure(x.what());
    }
  }
  json rows = json::array(), thr = json::array(), dofs = json::array(), delays = json::array();
  for (auto& g : design.generators) {
    double k = 0;
    g.threshold = theory_threshold(e, P, static_cast<std::size_t>(g.system.num_outputs()), k);
    rows.push_back(g.name);
    thr.push_back(*g.threshold);
    dofs.push_back(k);
    if (cusum) delays.push_back(cusum_arl_one_sided(e.nu, *g.threshold, e.nu));
  }
  for (auto& o : design.observers) {
    double k = 0;
    o.thresholds.assign(static_cast<std::size_t>(o.system.num_outputs()), theory_threshold(e, P, 1, k));
    for (Index i = 0; i < o.system.num_outputs(); ++i) {
      rows.push_back(o.name + "." + (static_cast<std::size_t>(i) < o.faults.size() ? o.faults[static_cast<std::size_t>(i)]
                                                                                  : std::to_string(i + 1)));
      thr.push_back(o.thresholds[static_cast<std::size_t>(i)]);
      dofs.push_back(k);
      if (cusum) delays.push_back(cusum_arl_one_sided(e.nu, o.thresholds[static_cast<std::size_t>(i)], e.nu));
    }
  }
  const char* test = e.kind == EvaluationKind::chi2 ? "chi2" : cusum ? "cusum" : "glr";
  char what[96];
  // The ARL rule at the thresholds (the integral equation, or Siegmund's beyond its range).
  CusumArlRule rule = CusumArlRule::integral;
  for (const json& t : thr)
    if (cusum && cusum_arl_rule_used(e.nu, t.get<double>()) == CusumArlRule::siegmund) rule = CusumArlRule::siegmund;
  if (cusum)
    std::snprintf(what, sizeof what, "CUSUM nu %.6g (%s)", e.nu,
                  rule == CusumArlRule::integral ? "ARL by Page's integral equation" : "Siegmund's ARL");
  else if (signature)
    std::snprintf(what, sizeof what, "GLR of a %s of %.40s (Bonferroni bound) window %zu", e.shape.c_str(), e.fault.c_str(), N);
  else std::snprintf(what, sizeof what, "%s window %zu", e.kind == EvaluationKind::chi2 ? "chi-square" : "GLR (Bonferroni bound)", N);
  char note[320];
  std::snprintf(note, sizeof note,
                "thresholds from theory: %s, false-alarm probability %s%.6g per sample (mean time between alarm "
                "samples %.6g s), for a whitened residual N(0, I)",
                what, e.kind == EvaluationKind::glr ? "at most " : "", P, ts / P);
  design.provenance.notes.push_back(note);
  design.provenance.created.clear();
  // What the thresholds promise, for fdi evaluate's "theory" (it checks that the thresholds are still these).
  const char* method = cusum ? cusum_arl_rule_name(rule) : e.kind == EvaluationKind::glr ? "bonferroni_bound" : "chi2_quantile";
  json extra = design.provenance.extra_json.empty() ? json::object() : json::parse(design.provenance.extra_json);
  extra["thresholds_theory"] = {{"evaluation", test}, {"false_alarm_rate", P}, {"mtbfa", ts / P}, {"rule", method},
                                {"thresholds", thr}};
  design.provenance.extra_json = extra.dump();
  write_design(design, a.out);
  if (a.as_json) {
    json j;
    j["design"] = a.out;
    j["rows"] = rows;
    j["thresholds"] = thr;
    j["evaluation"] = test;
    if (cusum) {
      j["nu"] = e.nu;
      j["arl"] = 1.0 / P;
      j["delay_samples"] = delays;  // the one-sided ARL for a change of nu in one entry
    } else {
      j["window"] = N;
    }
    if (signature) {
      j["fault"] = e.fault;
      j["shape"] = e.shape;
      j["size_se"] = size_se;  // the size estimate's standard error at the true onset, full window
    }
    j["degrees_of_freedom"] = dofs;
    j["false_alarm"] = P;
    j["mtbfa"] = ts / P;
    j["theory"] = {{"false_alarm_rate", P}, {"mtbfa", ts / P}, {"rule", method}};
    std::cout << j.dump(2) << "\n";
    return true;
  }
  std::printf("%-24s %14s %6s\n", "row", "threshold", "dof");
  for (std::size_t h = 0; h < rows.size(); ++h)
    std::printf("%-24s %14.6g %6g\n", rows[h].get<std::string>().c_str(), thr[h].get<double>(), dofs[h].get<double>());
  if (signature)
    for (std::size_t h = 0; h < size_se.size(); ++h) {
      if (size_se[h].is_null())
        std::printf("%-24s does not see %s (zero profile: never alarms)\n", rows[h].get<std::string>().c_str(), e.fault.c_str());
      else
        std::printf("%-24s size standard error %.6g (a %s of %s, %zu samples after the onset)\n",
                    rows[h].get<std::string>().c_str(), size_se[h].get<double>(), e.shape.c_str(), e.fault.c_str(), N);
    }
  std::printf("%s thresholds from theory: false-alarm probability %s%g per sample (mtbfa %g s); wrote %s\n",
              e.kind == EvaluationKind::chi2 ? "chi-square" : cusum ? "CUSUM" : "GLR", e.kind == EvaluationKind::glr ? "at most " : "", P, ts / P, a.out.c_str());
  return true;
}

// `joined`: the results of a sharded run's parts (fdi merge), instead of running them.
void run(const Args& a, const JoinedParts* joined = nullptr) {
  if (!a.shard.empty() && (!a.logs.empty() || (evaluation_given(a) && parse_evaluation(a.evaluation).kind == EvaluationKind::chi2 &&
                                               (a.false_alarm > 0 || a.mtbfa != 0.0))))
    throw UsageError("--shard: only for Monte Carlo runs (not with --logs or thresholds from theory)");
  if (theory_thresholds(a)) return;
  // The GLR of a fault signature needs the plant's profile, which only the theory path computes:
  // a Monte Carlo or --logs run would write a mean-change GLR without it.
  if (evaluation_given(a) && !parse_evaluation(a.evaluation).shape.empty())
    throw UsageError("--evaluation glr:W:SHAPE:F: only with --false-alarm or --mtbfa (thresholds from theory)");
  if (a.logs.empty() && (a.model.empty() || a.scenario.empty()))
    throw UsageError("thresholds: give MODEL.toml and --scenario SCEN.toml, or --logs a.csv,b.csv");
  if (!a.logs.empty() && !a.scenario.empty()) throw UsageError("thresholds: --logs and --scenario exclude each other");
  DesignSpec design = read_design(a.design);
  if (evaluation_given(a)) {
    const ResidualEvaluation e = parse_evaluation(a.evaluation);
    for (auto& g : design.generators) g.evaluation = e;
    for (auto& o : design.observers) o.evaluation = e;
  }
  if (a.decision == "exact") design.decision.method = DecisionMethod::exact;
  else if (a.decision == "hamming") design.decision.method = DecisionMethod::hamming;
  else if (!a.decision.empty()) throw UsageError("--decision: expected exact or hamming, got '" + a.decision + "'");
  if (a.hold >= 0) design.decision.hold_time = a.hold;
  else if (a.hold != -1.0) throw UsageError("--hold: must be >= 0 seconds");
  if (a.isolation_delay >= 0) design.decision.isolation_delay = a.isolation_delay;
  else if (a.isolation_delay != -1.0) throw UsageError("--isolation-delay: must be >= 0 seconds");
  if (!(a.false_alarm >= 0 && a.false_alarm < 1)) throw UsageError("--false-alarm: must be in [0, 1)");
  ThresholdOptions opt;
  opt.runs = a.runs;
  opt.margin = a.margin;
  opt.threads = a.threads;
  opt.skip = a.skip;
  opt.false_alarm = a.false_alarm;
  if (a.seed >= 0) opt.seed = static_cast<std::uint64_t>(a.seed);
  if (!(a.margin >= 1)) throw UsageError("--margin: must be >= 1");
  if (a.runs < 1) throw UsageError("--runs: must be >= 1");
  if (a.runs > kMaxMonteCarloRuns) throw UsageError("--runs: at most " + std::to_string(kMaxMonteCarloRuns) + " Monte Carlo runs (the documented limit), asked for " + std::to_string(a.runs));
  if (a.false_alarm > 0 && (a.logs.empty() ? a.runs : split_list(a.logs).size()) < 20)
    throw UsageError("--false-alarm: the extreme-value fit needs at least 20 runs or logs");
  const Shard shard = a.shard.empty() ? Shard{} : parse_shard(a.shard);
  ExportOptions ex;
  ex.ts = a.ts;
  if (a.method == "tustin") ex.discretization.method = Discretization::tustin;
  else if (a.method != "zoh") throw UsageError("--method: expected zoh or tustin");
  ex.discretization.prewarp = a.prewarp;

  ThresholdResult r;
  json observer_filters = json::array();
  if (!a.logs.empty()) {
    std::vector<Log> logs;
    for (const auto& p : split_list(a.logs)) logs.push_back(read_log(p));
    if (logs.empty()) throw UsageError("--logs: no file given");
    design = discretize_design(design, ex);
    if (!(design.sample_time > 0)) throw UsageError(a.design + ": a continuous-time design needs --ts to be run on logs");
    observer_filters = default_observer_filters(design, a, nullptr);
    check_decision_samples(design, a);
    ProgressLine progress("fdi thresholds: logs", logs.size(), !a.as_json);
    opt.progress = [&progress](std::size_t done, std::size_t) { progress.update(done); };
    r = log_thresholds(design, logs, opt);
  } else {
    const Model model = Model::load(a.model);
    const Scenario scenario = load_scenario(a.scenario);
    if (!(ex.ts > 0) && !(design.sample_time > 0)) ex.ts = scenario.ts;
    // Every sample of a run inside --skip: each threshold 0 (with a warning), exit 0.
    if (a.skip >= scenario.duration)
      throw UsageError("--skip: " + format_double(a.skip) + " s is not below the scenario's duration " +
                       format_double(scenario.duration) + " s (no sample of a run would be scored)");
    design = discretize_design(design, ex);
    observer_filters = default_observer_filters(design, a, &scenario);
    check_decision_samples(design, a);
    // The runs as work items (work_items.h): one process, shards of a job array, or MPI ranks.
    const FaultFreeRuns study(design, model, scenario, opt);
    std::vector<RunPeaks> peaks(study.count());
    try {
      if (joined) {
        for (std::size_t i = 0; i < peaks.size(); ++i) peaks[i] = peaks_from_json(joined->results[i], joined->first, i);
      } else {
        ItemOptions io;
        io.threads = a.threads ? a.threads : std::max(1u, std::thread::hardware_concurrency());
        io.shard = shard;
        io.what = "fdi thresholds: runs";
        io.progress = !a.as_json;
        const json inputs = input_checksums({a.design, a.model, a.scenario});
        io.fingerprint = json{{"command", json(a)}, {"inputs", inputs}, {"shard", a.shard}}.dump();
        std::vector<ReplayScratch> scratch(io.threads);
        const ItemResults items = run_items(
            study.count(), [&](std::size_t run, unsigned t) { return peaks_text(study.run(run, scratch[t])); }, io);
        if (!items.combine) return;  // an MPI rank other than 0
        if (shard.sharded()) {
          write_file_atomic(a.out, part_file("fdi-thresholds-part/1", json(a), inputs, shard, study.count(), items)
                                       .dump(1) + "\n");
          if (a.as_json)
            std::cout << json{{"part", a.out}, {"shard", {shard.k, shard.n}}, {"computed", items.items.size()}}.dump(2) << "\n";
          else
            std::printf("wrote %s: shard %d/%d, %zu of %zu fault-free runs (merge the parts with fdi merge)\n",
                        a.out.c_str(), shard.k, shard.n, items.items.size(), study.count());
          return;
        }
        for (std::size_t p = 0; p < items.items.size(); ++p)
          peaks[items.items[p]] = peaks_from_json(json::parse(items.results[p]), a.out, items.items[p]);
      }
      r = study.reduce(peaks);
    } catch (const NumericalError& e) {
      throw NumericalFailure(e.what());
    }
  }
  DesignSpec out = apply_thresholds(design, r);
  std::ostringstream note;
  note << "thresholds: margin " << r.margin << " x the largest fault-free value";
  if (r.false_alarm > 0) note << ", or the Gumbel quantile for a false-alarm probability " << r.false_alarm << " per unseen run if larger";
  note << " over " << r.runs
       << (a.logs.empty() ? " Monte Carlo runs of " + a.scenario + " (seed " + std::to_string(r.seed) + ")"
                          : " logs (" + a.logs + ")");
  out.provenance.notes.push_back(note.str());
  out.provenance.notes.push_back("thresholds set by: " + command_line(a));
  out.provenance.created.clear();  // the time of this writing
  write_design(out, a.out);
  if (r.status != Status::solved) std::cerr << "fdi: warning: " << r.message << "\n";

  if (a.as_json) {
    json j;
    j["design"] = a.out;
    j["rows"] = r.rows;
    j["peak"] = r.peak;
    j["peak_run"] = r.peak_run;
    j["peak_time"] = r.peak_time;
    j["thresholds"] = r.thresholds;
    j["runs"] = r.runs;
    j["margin"] = r.margin;
    j["seed"] = r.seed;
    if (r.false_alarm > 0) {
      j["false_alarm"] = r.false_alarm;
      j["gumbel_location"] = r.gumbel_location;
      j["gumbel_scale"] = r.gumbel_scale;
      j["quantile"] = r.quantile;
    }
    j["status"] = std::string(to_string(r.status));
    if (!r.message.empty()) j["message"] = r.message;
    if (!observer_filters.empty()) j["observer_evaluation"] = observer_filters;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("%-24s %14s %14s %6s %10s\n", "row", "peak", "threshold", "run", "at [s]");
  for (std::size_t h = 0; h < r.rows.size(); ++h)
    std::printf("%-24s %14.6g %14.6g %6zu %10.4g\n", r.rows[h].c_str(), r.peak[h], r.thresholds[h], r.peak_run[h],
                r.peak_time[h]);
  for (const json& f : observer_filters)
    std::printf("observer %s: evaluation %s (%s)\n", f["observer"].get<std::string>().c_str(),
                f["evaluation"].get<std::string>().c_str(), f["why"].get<std::string>().c_str());
  std::printf("%zu fault-free runs, margin %g", r.runs, r.margin);
  if (r.false_alarm > 0) std::printf(", Gumbel quantile for false-alarm probability %g per unseen run where larger", r.false_alarm);
  std::printf("; wrote %s\n", a.out.c_str());
}

void add_thresholds(CLI::App& app) {
  auto* cmd = app.add_subcommand("thresholds", "Set the thresholds of a design from fault-free Monte Carlo runs or logs");
  auto a = std::make_shared<Args>();
  cmd->add_option("DESIGN", a->design, "design file (fdi-design/1)")->required();
  cmd->add_option("MODEL", a->model, "model file (fdi-model/1), for Monte Carlo runs");
  cmd->add_option("--scenario", a->scenario, "scenario file: the fault-free runs (its faults are ignored)");
  cmd->add_option("--logs", a->logs, "fault-free logs instead of simulations, comma-separated");
  cmd->add_option("--runs", a->runs, "Monte Carlo runs (default 100)");
  cmd->add_option("--margin", a->margin, "threshold = margin x largest fault-free value (default 1.2)");
  cmd->add_option("--threads", a->threads, "worker threads (default: all cores; under mpirun, per rank)");
  cmd->add_option("--shard", a->shard,
                  "compute only the runs with index % N == k-1 (k/N) into a partial file; join the parts with fdi merge");
  cmd->add_option("--seed", a->seed, "seed of the runs (default: the scenario's)");
  cmd->add_option("--skip", a->skip, "seconds at the start of each run not counted (default 0)");
  cmd->add_option("--ts", a->ts, "sample time for a continuous-time design (default: the scenario's)");
  cmd->add_option("--method", a->method, "discretization of a continuous design: zoh (default) or tustin");
  cmd->add_option("--prewarp", a->prewarp, "Tustin prewarp frequency [rad/s]");
  cmd->add_option("--evaluation", a->evaluation,
                  "residual evaluation set before the runs: abs, rms:N, chi2:N, cusum:NU, glr:W or "
                  "filter:alpha,beta,gamma, or design (keep the design's); default: the design's, except that an "
                  "observer's |f_hat| gets the low-pass filter derived from its bandwidth and the sample time");
  cmd->add_option("--decision", a->decision, "decision set in the design: exact or hamming (nearest signatures)");
  cmd->add_option("--false-alarm", a->false_alarm,
                  "per-run false-alarm probability for unseen runs: thresholds at least the Gumbel quantile of the "
                  "per-run peaks (>= 20 runs; default 0: margin x max only)");
  cmd->add_option("--isolation-delay", a->isolation_delay,
                  "seconds a candidate set must persist to be isolated, set in the design (default: the design's)");
  cmd->add_option("--mtbfa", a->mtbfa,
                  "with --evaluation chi2:N, cusum:NU or glr:W: mean time between false alarms [s]; the thresholds "
                  "from theory (or "
                  "--false-alarm P per sample)");
  cmd->add_option("--hold", a->hold, "decision hold time [s] set in the design (default: the design's)");
  cmd->add_option("-o,--output", a->out, "design file to write, with the thresholds")->required();
  cmd->add_flag("--json", a->as_json, "print one JSON object");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(70, add_thresholds);

}  // namespace

void merge_thresholds(const JoinedParts& parts, const std::string& out, bool as_json) {
  Args a = recorded_arguments<Args>(parts, "thresholds");
  a.out = out;
  a.as_json = as_json;
  run(a, &parts);
}

}  // namespace fdi::cli

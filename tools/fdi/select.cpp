// fdi select MODEL.toml [--threads N] [--budget N] [--polish N] [--grid N] [--seed S]
//            [--shard k/N] [--tune-budget N] [--output-scale N1,...] [--poles p,... | --sdeg x]
//            [--rank gamma|margin|noise-margin] [--noise-from SCEN.toml] [--fault-size f=x,...]
//            [--noise-peak k] [--keep-dc-blind] [--method approximate [--freq w,..]]
//            [--include robust-lmi [--max-work N]] -o DESIGN.json [--json]
//
// Robustness-ordered selection of structured residuals (Ho & Ossmann, vehicle dynamics FDI, 2014, sec. III.C, V.A):
//  1. every achievable signature (fdi signatures) is a candidate; candidate k gets the least-order
//     exact generator at the nominal parameters (seed S + k) and its robustness
//     gamma = max over the parameter box of ||Q [Gu Gd; I 0]||_inf (fdi/selection/robustness.h),
//     computed by a pool of --threads threads (fdi/selection/candidate_batch.h);
//     A candidate blind at DC to a fault of its signature (|R_fj(0)| <= 1e-4 ||R_fj||_inf,
//     fdi/selection/dc_blindness.h) is not ranked (listed with the reason, key "dc_blind" of its
//     row): a step fault would not show the isolation it claims. --keep-dc-blind ranks it.
//  2. the robust selection and the greedy minimum-count baseline (residual_selection.h), the
//     isolation matrix with partial firing and the isolability classes (isolation_matrix.h);
//  3. each selected generator tuned over its basis combination (generator_tuning.h) and its gamma
//     computed again;
//  4. the design file: the selected (tuned) generators with their gamma, the decision's isolation
//     matrix and classes, and the full ranked candidate table under the key "selection".
// --shard k/N computes only the candidates with index % N == k - 1 and writes a partial file
// (format fdi-select-part/1) instead of a design; `fdi merge` (merge.cpp) joins the parts and
// does steps 2-4. The results do not depend on --threads or on sharding.
// --output-scale N1,...,Np normalises the faults first (Ho & Ossmann sec. IV.C, fault_normalisation.h):
// the generators' scaling (smallest fault gain 1) and so gamma refer to normalised faults.
// --poles / --sdeg: the residual poles of every candidate, as in `fdi design` (design_common.h);
// gamma, the ranking and the tuning are those of the generators with these poles.
// --rank margin ranks by the detection margin mu = min over the signature of |R_fj(0)| / gamma
// (detection_margin.h, residual_selection.h) instead of gamma; meant with --output-scale, since
// mu compares faults with each other. Every candidate's margins are in the table either way.
// --rank noise-margin ranks by the noise-aware margin nu = min over the signature of
// |R_fj(0)| s_j / (b + k sigma_r) (noise_margin.h) for the scenario --noise-from: its [noise]
// standard deviations at its ts give sigma_r, the peaks of its inputs the box part b, its
// faults' sizes the s_j (overridden by --fault-size name=size,..., physical units; a fault
// without a size counts with one design unit, i.e. its minimum detectable size f_min under
// --output-scale); k = --noise-peak (default 3). Recorded in selection.options.noise_margin;
// each candidate's nu, b and sigma_r are in the table under "noise_margin".
// --method approximate (Varga, "Solving Fault Diagnosis Problems", 2017, Procedure AFD; CONTRACTS.md
// section 10): candidate k is the approximate fault detection filter of its signature
// (fdi/synthesis/approximate_detection.h: u, d and the faults outside the signature decoupled
// exactly, the noise w attenuated with the best fault-to-noise gap), ranked by descending
// gap = beta / gamma_w, gamma over the box the second key (rank "gap"); --freq gives beta over
// those frequencies; the selected filters are not tuned (their combination reaches the gap). Each
// candidate row has "approximate" {beta, gamma_w, gap, gap_bound, status, kind, rdim, basis_rows};
// the design's generators hold beta, gamma_w, gap, gap_bound among their norms and "approximate"
// {status, kind, rdim, basis_rows}, and --json lists them under "generators". A model without
// w: exit 2 naming inputs.w. Not with --rank (the gap is the ranking).
// --include robust-lmi (fdi/selection/robust_candidates.h; CONTRACTS.md section 15): after the batch, the
// robust LMI filters over the box (every fault, then one per fault with the others as disturbances; one SDP
// each, the summed work checked against the cap, --max-work, before anything is solved) join the candidate
// list with their weak signature, the nullspace candidates' scaling and the same gamma search, so one ranking
// and one selection hold both kinds; "kind", "gamma_guaranteed" (null for nullspace rows) and "robust_lmi"
// per row, a failed SDP a line of the report and of stderr, never a candidate. Not with --shard / mpirun or
// --method approximate.
// Ctrl-C stops the batch; nothing is written (exit 130). A progress line goes to stderr when it
// is a terminal.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli.h"
#include "design_common.h"
#include "fdi/core/input_error.h"
#include "fdi/evaluation/scenario_noise.h"
#include "fdi/export/from_selection.h"
#include "fdi/selection/candidate_batch.h"
#include "fdi/selection/detection_margin.h"
#include "fdi/selection/select_study.h"
#include "fdi/synthesis/achievable_signatures.h"
#include "select_common.h"
#include "process_group.h"
#include "work_items.h"

namespace fdi::cli {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

struct Args {
  std::string model, out, shard, output_scale, poles, rank = "gamma", noise_from, fault_size, method, freq, include;
  double sdeg = 0.0, noise_peak = 3.0;
  double max_work = 0.0;        // --max-work (--include robust-lmi: the cap of the SDPs' summed work)
  bool max_work_given = false;
  int threads = 1, budget = 300, polish = 60, grid = 3, tune_budget = 200;
  unsigned seed = 1;
  bool as_json = false, keep_dc_blind = false;
};

std::string bits(const std::vector<int>& s) {
  std::string r;
  for (int b : s) r += b ? '1' : '.';
  return r;
}

json matrix_json(const BoolMatrix& M) { return M; }

// The AFD figures of an approximate candidate or generator (CONTRACTS.md section 10); the status is
// the contract's (solved | solved_suboptimal), a non-finite gap or bound is null.
json approximate_json(const ApproximateFigures& f) {
  return {{"beta", number(f.beta)},
          {"gamma_w", number(f.gamma_w)},
          {"gap", number(f.gap)},
          {"gap_infinite", std::isinf(f.gap)},
          {"gap_bound", number(f.gap_bound)},
          {"gap_bound_infinite", std::isinf(f.gap_bound)},
          {"status", f.suboptimal ? "solved_suboptimal" : "solved"},
          {"kind", f.kind},
          {"rdim", f.rdim},
          {"basis_rows", f.basis_rows}};
}

json noise_margin_json(const NoiseMargin& m) {
  json per = json::array();
  for (double v : m.margin.per_fault) per.push_back(number(v));
  return {{"weakest", number(m.margin.weakest)}, {"per_fault", per}, {"box", number(m.box)},
          {"noise_std", number(m.noise_std)}, {"denominator", number(m.denominator)}};
}

// --fault-size name=size,...: positive sizes of model faults, in physical units.
std::map<std::string, double> parse_fault_sizes(const std::string& text, const std::vector<std::string>& faults) {
  std::map<std::string, double> r;
  for (const std::string& item : split_list(text)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw UsageError("--fault-size: expected name=size, found '" + item + "'");
    const std::vector<std::string> name_only = split_list(item.substr(0, eq));  // trimmed
    const std::string name = name_only.empty() ? std::string() : name_only.front();
    if (std::find(faults.begin(), faults.end(), name) == faults.end())
      throw UsageError("--fault-size: '" + name + "' is not a fault of the model");
    if (r.count(name)) throw UsageError("--fault-size: " + name + " given twice");
    const std::vector<double> v = parse_numbers(item.substr(eq + 1), "--fault-size " + name);
    if (v.size() != 1 || !(v[0] > 0.0) || !std::isfinite(v[0]))
      throw UsageError("--fault-size: " + name + ": expected one positive size");
    r[name] = v[0];
  }
  return r;
}

// The scenario data of --rank noise-margin (fdi/evaluation/scenario_noise.h).
NoiseSettings noise_settings(const Model& model, const std::vector<double>& oscale, const std::string& path,
                             const std::string& sizes, double kappa) {
  const Scenario sc = load_scenario(path);
  check_scenario(sc, model);
  return scenario_noise(model, oscale, sc, parse_fault_sizes(sizes, fault_plant(model.evaluate()).faults), kappa);
}

// The batch over the ranks of mpirun: nothing on ranks other than 0.
std::optional<BatchResult> distributed_batch(const Model& model, const FaultPlant& fp, const std::vector<std::vector<int>>& S,
                                             const SelectOptions& so, const Args& a) {
  const BatchOptions& o = so.batch;
  const ParameterSet& ps = model.parameters();
  ItemOptions io;
  io.threads = static_cast<unsigned>(a.threads);
  io.shard = {o.shard, o.shards};
  io.what = "fdi select: candidates";
  io.progress = !a.as_json;
  io.fingerprint = json{{"model", model.sha256()}, {"options", batch_options_json(so)}, {"shard", a.shard}, {"signatures", S}}.dump();
  const ItemResults items = run_items(
      S.size(),
      [&](std::size_t k, unsigned) {
        CandidateResult c;
        try {
          c = compute_candidate(model, fp, S[k], static_cast<Index>(k), o);
        } catch (const std::exception& e) {  // as run_batch: a candidate's failure is its status
          c.index = static_cast<Index>(k);
          c.signature = S[k];
          c.computed = true;
          c.status = Status::failed;
          c.message = e.what();
        }
        return candidate_json(c, ps).dump();
      },
      io);
  if (!items.combine) return std::nullopt;
  BatchResult batch;
  batch.faults = fp.faults;
  batch.candidates.resize(S.size());
  for (std::size_t k = 0; k < S.size(); ++k) {
    batch.candidates[k].index = static_cast<Index>(k);
    batch.candidates[k].signature = S[k];
  }
  for (std::size_t p = 0; p < items.items.size(); ++p)
    batch.candidates[items.items[p]] =
        candidate_from_json(json::parse(items.results[p]), a.model, "candidates[" + std::to_string(items.items[p]) + "]", ps);
  return batch;
}

// The evaluations one candidate may ask for (docs/limits.md): each is an H-inf norm of the plant and
// the candidate at one parameter point, O((n + nQ)^3), so 10^6 of them are hours per candidate at
// n ~ 50 (the defaults ask for 300 + 60 + 200); more is refused before any work.
constexpr int kMaxEvaluationsPerCandidate = 1'000'000;

void check_evaluations(const char* option, int n) {
  if (n > kMaxEvaluationsPerCandidate)
    throw UsageError(std::string(option) + ": at most " + std::to_string(kMaxEvaluationsPerCandidate) +
                     " evaluations per candidate (the documented limit), asked for " + std::to_string(n));
}

void run(const Args& a) {
  if (a.threads < 1) throw UsageError("--threads: must be >= 1");
  if (a.budget < 1) throw UsageError("--budget: must be >= 1");
  if (a.polish < 0) throw UsageError("--polish: must be >= 0");
  if (a.grid < 2) throw UsageError("--grid: must be >= 2");
  if (a.tune_budget < 0) throw UsageError("--tune-budget: must be >= 0 (0: no tuning)");
  check_evaluations("--budget", a.budget);
  check_evaluations("--polish", a.polish);
  check_evaluations("--tune-budget", a.tune_budget);
  if (a.rank != "gamma" && a.rank != "margin" && a.rank != "noise-margin")
    throw UsageError("--rank: expected gamma, margin or noise-margin, found '" + a.rank + "'");
  if (a.rank == "noise-margin" && a.noise_from.empty())
    throw UsageError("--rank noise-margin: needs --noise-from SCENARIO.toml (the measurement noise and inputs)");
  if (a.rank != "noise-margin" && (!a.noise_from.empty() || !a.fault_size.empty() || a.noise_peak != 3.0))
    throw UsageError("--noise-from, --fault-size, --noise-peak: only with --rank noise-margin");
  if (!(a.noise_peak > 0.0) || !std::isfinite(a.noise_peak)) throw UsageError("--noise-peak: must be positive");
  if (!a.method.empty() && a.method != "approximate" && a.method != "nullspace")
    throw UsageError("--method: expected nullspace (default) or approximate, found '" + a.method + "'");
  const bool approximate = a.method == "approximate";
  if (approximate && a.rank != "gamma")
    throw UsageError("--rank: not with --method approximate (the candidates are ranked by gap, then gamma)");
  if (!approximate && !a.freq.empty()) throw UsageError("--freq: only with --method approximate");
  // --include robust-lmi: the robust LMI filters as candidates beside the nullspace ones (robust_candidates.h).
  bool include_robust = false;
  for (const std::string& v : split_list(a.include)) {
    if (v != "robust-lmi") throw UsageError("--include: unknown value '" + v + "' (expected robust-lmi)");
    include_robust = true;
  }
  if (!a.include.empty() && !include_robust) throw UsageError("--include: no value (expected robust-lmi)");
  if (a.max_work_given && !include_robust) throw UsageError("--max-work: only with --include robust-lmi");
  if (a.max_work_given && !(std::isfinite(a.max_work) && a.max_work > 0.0))
    throw UsageError("--max-work: must be a finite number > 0");
  if (include_robust && approximate)
    throw UsageError("--include robust-lmi: not with --method approximate (those candidates are ranked by gap)");
  if (include_robust && (!a.shard.empty() || group::size() > 1))
    throw UsageError("--include robust-lmi: not with --shard or mpirun (the robust filters are designed in one process)");
  SelectOptions so;
  BatchOptions& o = so.batch;
  o.threads = a.threads;
  o.seed = a.seed;
  o.robustness.budget = a.budget;
  o.robustness.polish_budget = a.polish;
  o.robustness.grid = a.grid;
  if (!a.shard.empty()) {
    const Shard sh = parse_shard(a.shard);
    o.shard = sh.k;
    o.shards = sh.n;
  }
  check_output_path(a.out);
  const Model model = Model::load(a.model);
  const std::vector<double> oscale = a.output_scale.empty() ? std::vector<double>{} : parse_numbers(a.output_scale, "--output-scale");
  const FaultPlant fp = checked_selection_plant(model, oscale, "--output-scale");
  o.detection.poles = pole_options(a.poles, a.sdeg, fp.plant.is_discrete());
  so.tune_budget = a.tune_budget;
  so.output_scale = oscale;
  so.rank = *select_rank_from_string(a.rank);
  so.keep_dc_blind = a.keep_dc_blind;
  if (so.rank == SelectRank::noise_margin) so.noise = noise_settings(model, oscale, a.noise_from, a.fault_size, a.noise_peak);
  if (fp.nf == 0) throw UsageError(a.model + ": inputs.f: the model has no faults to select residuals for");
  if (approximate) {
    if (fp.nw == 0)
      throw InputError(a.model, "inputs.w",
                       "the model has no noise inputs; --method approximate attenuates the group w (without it, select exact generators)");
    so.rank = SelectRank::gap;
    o.approximate = true;
    if (!a.freq.empty()) o.approximate_options.freqs = parse_numbers(a.freq, "--freq");
    for (double w : o.approximate_options.freqs)
      if (!(w >= 0.0) || !std::isfinite(w)) throw UsageError("--freq: frequencies must be finite and >= 0 rad/s");
  }
  const auto S = achievable_signatures(fp).signatures;
  // The robust filters' plan, its work checked against the cap before anything is solved.
  RobustCandidateOptions rco;
  rco.max_work = a.max_work;
  std::optional<RobustCandidatePlan> plan;
  if (include_robust) plan = plan_robust_candidates(model, rco);

  const auto t0 = std::chrono::steady_clock::now();
  BatchResult batch;
  if (group::size() > 1) {
    // The ranks of mpirun (work_items.h): the candidates as work items, combined on rank 0 as
    // fdi merge combines the parts.
    std::optional<BatchResult> b = distributed_batch(model, fp, S, so, a);
    if (!b) return;  // an MPI rank other than 0
    batch = std::move(*b);
  } else {
    const Shard shard{o.shard, o.shards};
    std::size_t jobs = 0;
    for (std::size_t k = 0; k < S.size(); ++k) jobs += shard.owns(k);
    ProgressLine progress("fdi select: candidates", jobs, !a.as_json);
    if (progress.enabled()) o.progress = [&progress](std::size_t done, std::size_t) { progress.update(done); };
    g_interrupted.store(false);
    o.cancel = &g_interrupted;
    auto previous = std::signal(SIGINT, on_sigint);
    batch = run_batch(model, fp, S, o);
    std::signal(SIGINT, previous);
  }
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RobustIncluded robust;
  if (plan && !batch.cancelled) {
    const auto t1 = std::chrono::steady_clock::now();
    BatchOptions ro = o;
    ro.progress = nullptr;
    g_interrupted.store(false);
    ro.cancel = &g_interrupted;
    auto previous = std::signal(SIGINT, on_sigint);
    RobustCandidates rc = robust_lmi_candidates(model, fp, *plan, static_cast<Index>(batch.candidates.size()), ro, rco);
    std::signal(SIGINT, previous);
    batch.cancelled = rc.cancelled;
    for (CandidateResult& c : rc.candidates) batch.candidates.push_back(std::move(c));
    for (const RobustCandidateAttempt& at : rc.attempts)
      if (at.candidate < 0) {
        std::string which;
        for (std::size_t j = 0; j < at.faults.size(); ++j)
          if (at.faults[j]) which += (which.empty() ? "" : ",") + fp.faults[j];
        std::cerr << "fdi: select: robust-lmi filter {" << which << "} is not a candidate (sdp_status " << at.sdp_status
                  << "): " << at.message << "\n";
      }
    robust.plan = &*plan;
    robust.attempts = std::move(rc.attempts);
    robust.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    seconds += robust.seconds;
  }
  if (batch.cancelled) {
    std::cerr << "fdi: select: interrupted; nothing written\n";
    std::exit(130);
  }
  if (o.shards > 1) {
    json part;
    part["format"] = "fdi-select-part/1";
    part["model"] = {{"file", model.source()}, {"sha256", model.sha256()}};
    part["options"] = batch_options_json(so);
    part["shard"] = {o.shard, o.shards};
    part["faults"] = fp.faults;
    part["signatures"] = S;
    json c = json::array();
    for (const auto& x : batch.candidates)
      if (x.computed) c.push_back(candidate_json(x, model.parameters()));
    part["candidates"] = c;
    write_file_atomic(a.out, part.dump(1) + "\n");
    if (a.as_json) {
      std::cout << json{{"part", a.out}, {"shard", {o.shard, o.shards}}, {"computed", c.size()}, {"candidates", c}}.dump(2) << "\n";
    } else {
      std::cout << "wrote " << a.out << ": shard " << o.shard << "/" << o.shards << ", " << c.size() << " of "
                << S.size() << " candidates in " << seconds << " s (merge the parts with fdi merge)\n";
    }
    return;
  }
  finish_selection(model, fp, batch, so, a.out, a.as_json, seconds, plan ? &robust : nullptr);
}

void add(CLI::App& app) {
  auto* cmd = app.add_subcommand("select", "Rank all candidate residuals by robustness (gamma) and select a set (Ho & Ossmann 2014)");
  auto a = std::make_shared<Args>();
  cmd->add_option("MODEL", a->model, "model file (fdi-model/1) with uncertain parameters")->required();
  cmd->add_option("-o,--output", a->out, "design file to write (fdi-design/1); with --shard the partial file")->required();
  cmd->add_option("--threads", a->threads, "worker threads (default 1; the result does not depend on it)");
  cmd->add_option("--budget", a->budget, "DIRECT-L evaluations per candidate (default 300)");
  cmd->add_option("--polish", a->polish, "BOBYQA evaluations after DIRECT-L (default 60)");
  cmd->add_option("--grid", a->grid, "grid points per parameter of the lower bound, ends included (default 3)");
  cmd->add_option("--seed", a->seed, "design seed; candidate k uses seed + k (default 1)");
  cmd->add_option("--shard", a->shard, "compute only the candidates with index % N == k-1 (k/N) into a partial file");
  cmd->add_option("--tune-budget", a->tune_budget, "BOBYQA evaluations to tune each selected generator (default 200; 0: none)");
  cmd->add_option("--output-scale", a->output_scale,
                  "normalise the faults first (Ho & Ossmann 2014, IV.C): each output's maximum in normal operation, in output order");
  cmd->add_option("--poles", a->poles, "residual poles of every candidate, e.g. -10,-12 (as fdi design; default: all at --sdeg)");
  cmd->add_option("--sdeg", a->sdeg, "pole for the slots --poles leaves (default -1; discrete 0.5)");
  cmd->add_option("--rank", a->rank,
                  "gamma (default: ascending robustness gamma, Ho & Ossmann), margin (descending weakest-fault "
                  "detection margin |R_fj(0)|/gamma; with --output-scale) or noise-margin (descending "
                  "|R_fj(0)| s_j / (box part + k x residual noise std) for the scenario of --noise-from)");
  cmd->add_option("--noise-from", a->noise_from,
                  "scenario (fdi-scenario/1) of --rank noise-margin: its [noise] std at its ts, its input peaks "
                  "and its fault sizes");
  cmd->add_option("--fault-size", a->fault_size,
                  "fault sizes of interest for --rank noise-margin, physical units, e.g. f_TML=160,f_r=0.1 "
                  "(default: the scenario's; others one design unit)");
  cmd->add_option("--noise-peak", a->noise_peak, "peak factor k of the residual noise std for --rank noise-margin (default 3)");
  cmd->add_flag("--keep-dc-blind", a->keep_dc_blind,
                "rank candidates whose DC gain for a fault of their signature is <= 1e-4 of its H-inf gain "
                "(default: not ranked, since a step fault would not show the isolation they claim)");
  cmd->add_option("--method", a->method,
                  "nullspace (default: least-order exact generators) or approximate (AFD filters attenuating w, "
                  "ranked by fault-to-noise gap, then gamma; Varga 2017)");
  cmd->add_option("--freq", a->freq, "--method approximate: frequencies [rad/s] of beta (default: H-inf norms)");
  cmd->add_option("--include", a->include,
                  "robust-lmi: also the robust LMI filters over the parameter box (all faults, then one per fault, "
                  "the others as disturbances; one SDP each) as candidates, ranked by the same gamma");
  cmd->add_option("--max-work", a->max_work,
                  "--include robust-lmi: the cap of the SDPs' summed work (vertices x unknowns^2 x LMI order^2; "
                  "default 1e9) above which the selection is refused before any solve");
  cmd->add_flag("--json", a->as_json, "print the result as JSON (CONTRACTS.md section 2)");
  cmd->callback([a, cmd] {
    a->max_work_given = cmd->count("--max-work") > 0;
    run(*a);
  });
}
const bool registered = register_command(35, add);

}  // namespace

void check_output_path(const std::string& out) {
  namespace fs = std::filesystem;
  const fs::path p(out);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw UsageError("-o: " + out + ": the directory does not exist");
}

json batch_options_json(const SelectOptions& s) {
  const BatchOptions& o = s.batch;
  json poles = json::array();
  for (const Complex& p : o.detection.poles.poles) poles.push_back({p.real(), p.imag()});
  json j = {{"budget", o.robustness.budget}, {"polish_budget", o.robustness.polish_budget}, {"grid", o.robustness.grid},
            {"seed", o.seed}, {"tune_budget", s.tune_budget}, {"strong", o.detection.strong},
            {"output_scale", s.output_scale}, {"poles", poles}, {"sdeg", o.detection.poles.sdeg},
            {"rank", std::string(to_string(s.rank))}};
  if (s.keep_dc_blind) j["keep_dc_blind"] = true;  // absent: the default (dropped)
  if (o.approximate) j["approximate"] = {{"freqs", o.approximate_options.freqs}};  // absent: exact candidates
  if (s.rank == SelectRank::noise_margin) {
    const NoiseSettings& n = s.noise;
    j["noise_margin"] = {{"scenario", n.scenario}, {"ts", n.ts}, {"noise_std", n.noise_std}, {"input_peak", n.input_peak},
                         {"fault_size", n.fault_size}, {"fault_unit", n.fault_unit}, {"kappa", n.kappa}};
  }
  return j;
}

void batch_options_from_json(const json& opt, const std::string& path, SelectOptions& s) {
  BatchOptions& o = s.batch;
  std::string rank;
  try {
    o.robustness.budget = opt.at("budget").get<int>();
    o.robustness.polish_budget = opt.at("polish_budget").get<int>();
    o.robustness.grid = opt.at("grid").get<int>();
    o.seed = opt.at("seed").get<unsigned>();
    o.detection.strong = opt.at("strong").get<bool>();
    s.tune_budget = opt.value("tune_budget", 200);
    s.output_scale = opt.at("output_scale").get<std::vector<double>>();
    rank = opt.value("rank", std::string("gamma"));
    s.keep_dc_blind = opt.value("keep_dc_blind", false);
    o.approximate = opt.contains("approximate");
    if (o.approximate) o.approximate_options.freqs = opt.at("approximate").at("freqs").get<std::vector<double>>();
    if (opt.contains("noise_margin")) {
      const json& n = opt.at("noise_margin");
      s.noise.scenario = n.at("scenario").get<std::string>();
      s.noise.ts = n.at("ts").get<double>();
      s.noise.noise_std = n.at("noise_std").get<std::vector<double>>();
      s.noise.input_peak = n.at("input_peak").get<std::map<std::string, double>>();
      s.noise.fault_size = n.at("fault_size").get<std::vector<double>>();
      s.noise.fault_unit = n.at("fault_unit").get<std::vector<double>>();
      s.noise.kappa = n.at("kappa").get<double>();
    }
    o.detection.poles.sdeg = opt.value("sdeg", 0.0);
    o.detection.poles.poles.clear();
    if (opt.contains("poles"))
      for (const auto& p : opt.at("poles")) o.detection.poles.poles.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  } catch (const json::exception& e) {
    throw InputError(path, "options", e.what());
  }
  const std::optional<SelectRank> r = select_rank_from_string(rank);
  if (!r) throw InputError(path, "options.rank", "expected gamma, margin, noise-margin or gap");
  if ((*r == SelectRank::gap) != o.approximate)
    throw InputError(path, "options.rank", "rank gap goes with approximate candidates (options.approximate) and only with them");
  s.rank = *r;
  if (s.rank == SelectRank::noise_margin && (s.noise.fault_size.size() != s.noise.fault_unit.size() || !(s.noise.ts > 0.0)))
    throw InputError(path, "options.noise_margin", "fault_size/fault_unit sizes differ or ts is not positive");
  if (batch_options_json(s) != opt) throw InputError(path, "options", "unknown or inconsistent options");
}

FaultPlant checked_selection_plant(const Model& model, const std::vector<double>& output_scale, const std::string& what) {
  try {
    return selection_plant(model, output_scale);
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    const std::string key = "output_scale:";  // selection_plant()'s own checks
    if (m.compare(0, key.size(), key) != 0) throw;
    throw UsageError(what + m.substr(key.size() - 1));
  }
}

json candidate_json(const CandidateResult& c, const ParameterSet& ps) {
  json j;
  j["index"] = c.index;
  j["signature"] = c.signature;
  j["status"] = std::string(to_string(c.status));
  j["message"] = c.message;
  j["order"] = c.order >= 0 ? json(c.order) : json(nullptr);
  const RobustnessResult& r = c.robustness;
  json dc = json::array();
  for (double v : c.generator.fault_dc_gain) dc.push_back(number(v));
  j["fault_gain_dc"] = dc;
  json hinf = json::array();
  for (double v : c.generator.fault_gain) hinf.push_back(number(v));
  j["fault_gain_hinf"] = hinf;
  if (c.order >= 0 && c.generator.fault_dc_gain.size() == c.signature.size() && r.gamma >= 0) {
    const DetectionMargin m = detection_margin(c.generator.fault_dc_gain, c.signature, r.gamma, r.exact);
    json per = json::array();
    for (double v : m.per_fault) per.push_back(number(v));
    j["margin"] = number(m.weakest);
    j["margin_per_fault"] = per;
  }
  j["gamma"] = number(r.gamma);
  j["gamma_lower_bound"] = number(r.lower_bound);
  j["gamma_exact_zero"] = r.exact;
  j["scale"] = number(r.scale);
  j["evaluations"] = r.evaluations;
  j["peak_frequency"] = number(r.peak_frequency);
  json m = json::object();
  for (Index i = 0; i < r.maximiser.size(); ++i) m[ps.uncertain_names()[static_cast<std::size_t>(i)]] = r.maximiser(i);
  j["maximiser"] = m;
  json g = json::object();
  for (std::size_t i = 0; i < r.inputs.size(); ++i) g[r.inputs[i]] = number(r.input_gain[i]);
  j["input_gain"] = g;
  if (r.dominant_input >= 0) {
    j["dominant_input"] = r.inputs[static_cast<std::size_t>(r.dominant_input)];
    j["dominant_group"] = r.input_groups[static_cast<std::size_t>(r.dominant_input)];
  }
  if (c.figures) j["approximate"] = approximate_json(*c.figures);
  return j;
}

static double number_of(const json& j, const std::string& path, const std::string& key) {
  if (j.is_null()) return std::numeric_limits<double>::infinity();  // written for a non-finite value
  if (!j.is_number()) throw InputError(path, key, "must be a number");
  return j.get<double>();
}

CandidateResult candidate_from_json(const json& c, const std::string& path, const std::string& key,
                                    const ParameterSet& ps) {
  CandidateResult r;
  try {
    r.index = c.at("index").get<Index>();
    r.signature = c.at("signature").get<std::vector<int>>();
    r.message = c.at("message").get<std::string>();
    r.order = c.at("order").is_null() ? -1 : c.at("order").get<Index>();
    const std::string st = c.at("status").get<std::string>();
    bool known = false;
    for (Status s : {Status::solved, Status::solved_inaccurate, Status::no_solution, Status::infeasible,
                     Status::unbounded, Status::failed})
      if (to_string(s) == st) {
        r.status = s;
        known = true;
      }
    if (!known) throw InputError(path, key + ".status", "unknown status '" + st + "'");
    RobustnessResult& g = r.robustness;
    g.gamma = number_of(c.at("gamma"), path, key + ".gamma");
    g.lower_bound = number_of(c.at("gamma_lower_bound"), path, key + ".gamma_lower_bound");
    g.exact = c.at("gamma_exact_zero").get<bool>();
    g.scale = number_of(c.at("scale"), path, key + ".scale");
    g.evaluations = c.at("evaluations").get<long>();
    g.peak_frequency = number_of(c.at("peak_frequency"), path, key + ".peak_frequency");
    for (const auto& v : c.at("fault_gain_dc")) r.generator.fault_dc_gain.push_back(number_of(v, path, key + ".fault_gain_dc"));
    for (const auto& v : c.at("fault_gain_hinf")) r.generator.fault_gain.push_back(number_of(v, path, key + ".fault_gain_hinf"));
    const json& m = c.at("maximiser");
    if (!m.empty()) {
      g.maximiser.resize(static_cast<Index>(ps.num_uncertain()));
      for (std::size_t i = 0; i < ps.num_uncertain(); ++i)
        g.maximiser(static_cast<Index>(i)) = m.at(ps.uncertain_names()[i]).get<double>();
    }
    for (const auto& [name, v] : c.at("input_gain").items()) {
      g.inputs.push_back(name);
      g.input_gain.push_back(number_of(v, path, key + ".input_gain." + name));
    }
    if (c.contains("approximate")) {
      const json& x = c.at("approximate");
      ApproximateFigures f;
      auto value = [&](const char* k, const char* inf) {
        const json& v = x.at(k);
        if (v.is_null()) return x.at(inf).get<bool>() ? std::numeric_limits<double>::infinity() : ApproximateFigures::nan;
        return number_of(v, path, key + ".approximate." + k);
      };
      f.beta = number_of(x.at("beta"), path, key + ".approximate.beta");
      f.gamma_w = number_of(x.at("gamma_w"), path, key + ".approximate.gamma_w");
      f.gap = value("gap", "gap_infinite");
      f.gap_bound = value("gap_bound", "gap_bound_infinite");
      const std::string status = x.at("status").get<std::string>();
      if (status != "solved" && status != "solved_suboptimal")
        throw InputError(path, key + ".approximate.status", "expected solved or solved_suboptimal, found '" + status + "'");
      f.suboptimal = status == "solved_suboptimal";
      f.kind = x.at("kind").get<std::string>();
      f.rdim = x.at("rdim").get<Index>();
      f.basis_rows = x.at("basis_rows").get<Index>();
      r.figures = f;
    }
    if (c.contains("dominant_input")) {
      const std::string d = c.at("dominant_input").get<std::string>();
      for (std::size_t i = 0; i < g.inputs.size(); ++i)
        if (g.inputs[i] == d) g.dominant_input = static_cast<Index>(i);
      g.input_groups.assign(g.inputs.size(), "");
      if (g.dominant_input >= 0) g.input_groups[static_cast<std::size_t>(g.dominant_input)] = c.at("dominant_group").get<std::string>();
    }
  } catch (const json::exception& e) {
    throw InputError(path, key, std::string("malformed candidate: ") + e.what());
  }
  r.computed = true;
  return r;
}

// The faults of a 0/1 mask, by name.
static json mask_fault_names(const std::vector<int>& mask, const std::vector<std::string>& faults) {
  json names = json::array();
  for (std::size_t j = 0; j < mask.size() && j < faults.size(); ++j)
    if (mask[j]) names.push_back(faults[j]);
  return names;
}

// A robust candidate's LMI figures (--include robust-lmi; CONTRACTS.md section 15).
static json robust_lmi_figures_json(const RobustLmiFigures& f, const std::vector<std::string>& faults) {
  return {{"gamma_guaranteed", number(f.gamma_guaranteed)}, {"scale", number(f.scale)},
          {"detected_faults", mask_fault_names(f.detected, faults)}, {"vertices", f.vertices}, {"sdp_status", f.sdp_status}};
}

void finish_selection(const Model& model, const FaultPlant& fp, const BatchResult& batch, const SelectOptions& so,
                      const std::string& out, bool as_json, double seconds, const RobustIncluded* robust) {
  const SelectStudy st = select_study(model, fp, batch, so);
  if (st.status != Status::solved)
    throw NumericalFailure(model.source() + ": " + (st.noise_margin_unavailable ? "--rank noise-margin: " : "") + st.message);
  const BatchOptions& opt = so.batch;
  const std::vector<double>& output_scale = so.output_scale;
  const std::size_t nc = batch.candidates.size();
  const bool noisy = so.rank == SelectRank::noise_margin;
  const bool by_margin = so.rank != SelectRank::gamma;
  const bool by_gap = so.rank == SelectRank::gap;
  const std::vector<Index>& selected = st.selected;
  const std::vector<Index>& greedy_sel = st.greedy_selected;
  const std::vector<Index>& ranking = st.ranking;
  const std::vector<Index>& rank_of = st.rank_of;
  const std::vector<ResidualGenerator>& gens = st.generators;

  json tuning = json::array();
  for (const SelectTuning& x : st.tuning) {
    json t;
    t["candidate"] = x.candidate;
    t["gamma_before"] = number(x.gamma_before);
    t["ratio_before"] = number(x.ratio_before);
    if (x.tuned) {
      t["free_parameters"] = x.free_parameters;
      t["evaluations"] = x.evaluations;
      t["improved"] = x.improved;
      t["message"] = x.message;
    }
    t["ratio_after"] = number(x.ratio_after);
    t["gamma_after"] = number(x.gamma_after);
    t["margin_before"] = number(x.margin_before);
    t["margin_after"] = number(x.margin_after);
    t["weakest_fault"] = x.weakest_fault >= 0 ? json(fp.faults[static_cast<std::size_t>(x.weakest_fault)]) : json(nullptr);
    tuning.push_back(t);
  }

  DesignSpec spec = design_from_selection(model, fp, batch, st, saved_command_line());
  const std::vector<std::vector<std::string>>& classes = spec.decision.isolability_classes;
  json cands = json::array();
  for (const auto& c : batch.candidates) {
    const auto k = static_cast<std::size_t>(c.index);
    json j = candidate_json(c, model.parameters());
    j["rank"] = rank_of[k] >= 0 ? json(rank_of[k]) : json(nullptr);
    if (!st.dc_blind[k].empty()) {
      json blind = json::array();
      for (Index f : st.dc_blind[k]) blind.push_back(fp.faults[static_cast<std::size_t>(f)]);
      j["dc_blind"] = blind;
    }
    if (const auto& n = st.noise[k]) j["noise_margin"] = noise_margin_json(*n);
    else if (!st.noise_error[k].empty()) j["noise_margin"] = {{"error", st.noise_error[k]}};
    if (robust) {  // --include robust-lmi: every row says its kind; the LMI's bound, null for nullspace rows
      j["kind"] = c.robust_lmi ? "robust-lmi" : "nullspace";
      j["gamma_guaranteed"] = c.robust_lmi ? number(c.robust_lmi->gamma_guaranteed) : json(nullptr);
      if (c.robust_lmi) j["robust_lmi"] = robust_lmi_figures_json(*c.robust_lmi, fp.faults);
    }
    cands.push_back(j);
  }
  json sel;
  sel["faults"] = fp.faults;
  sel["options"] = batch_options_json(so);
  if (robust) {
    sel["options"]["include"] = {"robust-lmi"};
    const RobustCandidatePlan& p = *robust->plan;
    json filters = json::array();
    for (const RobustCandidateAttempt& at : robust->attempts)
      filters.push_back({{"faults", mask_fault_names(at.faults, fp.faults)},
                         {"status", std::string(to_string(at.status))},
                         {"sdp_status", at.sdp_status},
                         {"candidate", at.candidate >= 0 ? json(at.candidate) : json(nullptr)},
                         {"message", at.message}});
    sel["robust_lmi"] = {{"filters", filters},
                         {"vertices", p.poly.vertices()},
                         {"work_per_filter", number(p.work_per_filter)},
                         {"work", number(p.work)},
                         {"max_work", number(p.max_work)},
                         {"seconds", robust->seconds}};
  }
  sel["candidates"] = cands;
  sel["ranking"] = ranking;
  sel["selected"] = selected;
  sel["isolation_matrix"] = matrix_json(st.isolation);
  sel["isolability_classes"] = classes;
  sel["removed_as_redundant"] = st.removed;
  sel["greedy"] = {{"selected", greedy_sel}, {"isolation_matrix", matrix_json(st.greedy_isolation)}};
  sel["tuning"] = tuning;

  json approx_gens = json::array();  // rank gap: the selected filters (CONTRACTS.md section 10)
  for (std::size_t s = 0; s < gens.size(); ++s) {
    const Index c = selected[s];
    json extra = json{{"candidate", c}, {"rank", rank_of[static_cast<std::size_t>(c)]},
                      {"margin", tuning[s]["margin_after"]}, {"weakest_fault", tuning[s]["weakest_fault"]}};
    if (const auto& f = batch.candidates[static_cast<std::size_t>(c)].robust_lmi) extra["robust_lmi"] = robust_lmi_figures_json(*f, fp.faults);
    if (by_gap) {
      const ApproximateFigures& f = st.figures[s];
      ResidualGeneratorSpec& g = spec.generators[s];
      g.norms["beta"] = f.beta;
      g.norms["gamma_w"] = f.gamma_w;
      g.norms["gap"] = f.gap;
      g.norms["gap_bound"] = f.gap_bound;
      extra["approximate"] = {{"status", f.suboptimal ? "solved_suboptimal" : "solved"}, {"kind", f.kind}, {"rdim", f.rdim},
                              {"basis_rows", f.basis_rows}};
      json gj = approximate_json(f);
      gj["name"] = gens[s].name;
      gj["candidate"] = c;
      gj["order"] = gens[s].order();
      gj["signature"] = batch.candidates[static_cast<std::size_t>(c)].signature;
      gj["gamma"] = number(tuning[s]["gamma_after"].is_number() ? tuning[s]["gamma_after"].get<double>()
                                                                 : std::numeric_limits<double>::infinity());
      approx_gens.push_back(gj);
    }
    spec.generators[s].extra_json = extra.dump();
  }
  if (by_gap) sel["generators"] = approx_gens;
  spec.extra_json = json{{"selection", sel}}.dump();
  spec.provenance.notes.push_back("fdi select: " + std::to_string(nc) + " candidates, " + std::to_string(selected.size()) +
                                  (by_gap ? " approximate filters (Varga 2017, Procedure AFD) selected by fault-to-noise gap, then gamma"
                                   : noisy ? " selected by noise-aware detection margin (min_j |R_fj(0)| s_j / (box + k sigma_r), " +
                                               so.noise.scenario + ")"
                                   : by_margin ? " selected by detection margin (min_j |R_fj(0)|/gamma)"
                                             : " selected by robustness (Ho & Ossmann 2014, III.C)") +
                                  pole_note(opt.detection.poles) + ", greedy baseline " +
                                  std::to_string(greedy_sel.size()) +
                                  (output_scale.empty() ? "" : "; faults normalised (Ho & Ossmann 2014, IV.C) before the design") +
                                  (robust ? "; with the robust LMI filters over the box (Zhong, Ding, Lam & Wang 2003) as candidates" : ""));
  write_design(spec, out);

  if (as_json) {
    json j = sel;
    j["design"] = out;
    std::cout << j.dump(2) << "\n";
    return;
  }
  const ParameterSet& ps = model.parameters();
  std::cout << model.name() << ": " << nc << " candidates, ranked by "
            << (by_gap ? std::string("gap = beta / gamma_w of the approximate filters (Varga 2017, Procedure AFD), gamma")
                : noisy ? "noise margin = min over the signature of |R_fj(0)| s_j / (box + k sigma_r) for " +
                            so.noise.scenario + ", gamma"
                : by_margin ? std::string("margin = min over the signature of |R_fj(0)| / gamma, gamma")
                          : std::string("gamma"))
            << " = max over the box of ||Q [Gu Gd; I 0]||_inf (" << seconds << " s" << pole_note(opt.detection.poles)
            << ")\n  box:";
  for (std::size_t i = 0; i < ps.num_uncertain(); ++i)
    std::cout << " " << ps.uncertain_names()[i] << " in [" << ps.lower()(static_cast<Index>(i)) << ", "
              << ps.upper()(static_cast<Index>(i)) << "]";
  std::cout << (by_gap ? "\n\n  rank  cand  order  signature  gamma       gap         evals  dominant  maximiser\n"
                       : "\n\n  rank  cand  order  signature  gamma       margin      evals  dominant  maximiser\n");
  for (Index k : ranking) {
    const CandidateResult& c = batch.candidates[static_cast<std::size_t>(k)];
    const RobustnessResult& r = c.robustness;
    const bool is_sel = std::find(selected.begin(), selected.end(), k) != selected.end();
    char line[256];
    std::snprintf(line, sizeof line, " %c%4ld  %4ld  %5ld  %s  %-10.4g  %-10.4g  %5ld  %-8s ", is_sel ? '*' : ' ',
                  static_cast<long>(rank_of[static_cast<std::size_t>(k)] + 1), static_cast<long>(k + 1),
                  static_cast<long>(c.order), bits(c.signature).c_str(), r.gamma, st.margin[static_cast<std::size_t>(k)], r.evaluations,
                  r.dominant_input >= 0 ? r.inputs[static_cast<std::size_t>(r.dominant_input)].c_str() : "-");
    std::cout << line << (r.exact ? "(exact: no uncertainty reaches it)" : ps.describe(r.maximiser));
    if (c.robust_lmi) {
      char b[96];
      std::snprintf(b, sizeof b, "  [robust-lmi, gamma_guaranteed %.4g]", c.robust_lmi->gamma_guaranteed);
      std::cout << b;
    }
    std::cout << "\n";
  }
  if (robust) {
    const RobustCandidatePlan& p = *robust->plan;
    char b[240];
    std::snprintf(b, sizeof b, "  robust-lmi: %zu filters over %ld vertices, SDP work %.3g each, %.3g in all (limit %.3g), %.3g s\n",
                  robust->attempts.size(), static_cast<long>(p.poly.vertices()), p.work_per_filter, p.work, p.max_work,
                  robust->seconds);
    std::cout << b;
    for (const RobustCandidateAttempt& at : robust->attempts) {
      std::string which;
      for (std::size_t j = 0; j < at.faults.size(); ++j)
        if (at.faults[j]) which += (which.empty() ? "" : ",") + fp.faults[j];
      if (at.candidate >= 0)
        std::cout << "    {" << which << "}: candidate " << at.candidate + 1 << "\n";
      else
        std::cout << "    {" << which << "}: not a candidate (sdp_status " << at.sdp_status << "): " << at.message << "\n";
    }
  }
  for (const auto& c : batch.candidates)
    if (!usable(c.status)) std::cout << "  candidate " << c.index + 1 << (ranked_candidate(c) ? ": " : " not ranked: ") << c.message << "\n";
  for (const auto& c : batch.candidates) {
    const std::vector<Index>& blind = st.dc_blind[static_cast<std::size_t>(c.index)];
    if (blind.empty()) continue;
    std::cout << "  candidate " << c.index + 1 << (so.keep_dc_blind ? " (kept: --keep-dc-blind)" : " not ranked") << ": blind at DC to";
    for (Index f : blind) {
      const auto j = static_cast<std::size_t>(f);
      char b[160];
      std::snprintf(b, sizeof b, " %s (|R(0)| %.3g, ||R||_inf %.3g)", fp.faults[j].c_str(), c.generator.fault_dc_gain[j],
                    c.generator.fault_gain[j]);
      std::cout << b;
    }
    std::cout << "\n";
  }
  std::cout << "\n  " << (by_gap ? "gap" : by_margin ? "margin" : "robust") << " selection (*): " << selected.size() << " generators, orders";
  for (const auto& g : gens) std::cout << " " << g.order();
  std::cout << "\n  greedy minimum-count baseline: " << greedy_sel.size() << " generators (candidates";
  for (Index k : greedy_sel) std::cout << " " << k + 1;
  std::cout << "), " << (st.greedy_isolation == st.isolation ? "same" : "different") << " isolation matrix\n";
  std::cout << "\n  isolation matrix (row: occurred fault, column: interpreted as)\n";
  for (std::size_t i = 0; i < fp.faults.size(); ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "  %-10s ", fp.faults[i].c_str());
    std::cout << b << bits(st.isolation[i]) << "\n";
  }
  std::cout << "  isolability classes:";
  for (const auto& cl : classes) {
    std::cout << " {";
    for (std::size_t i = 0; i < cl.size(); ++i) std::cout << (i ? "," : "") << cl[i];
    std::cout << "}";
  }
  if (by_gap) {
    std::cout << "\n\n  approximate filters (not tuned: the combination reaches the gap)\n";
    std::cout << "  name  cand  order  rdim  beta        gamma_w     gap         gap_bound   gamma       status\n";
    auto fmt = [](double x) {
      char b[32];
      std::snprintf(b, sizeof b, "%-10.6g", x);
      return std::string(b);
    };
    for (std::size_t s = 0; s < gens.size(); ++s) {
      const ApproximateFigures& f = st.figures[s];
      char line[240];
      std::snprintf(line, sizeof line, "  %-5s %4ld  %5ld  %4ld  %s  %s  %s  %s  %s  %s\n", gens[s].name.c_str(),
                    static_cast<long>(selected[s] + 1), static_cast<long>(gens[s].order()), static_cast<long>(f.rdim),
                    fmt(f.beta).c_str(), fmt(f.gamma_w).c_str(), fmt(f.gap).c_str(), fmt(f.gap_bound).c_str(),
                    fmt(st.tuning[s].gamma_after).c_str(), f.suboptimal ? "solved_suboptimal" : "solved");
      std::cout << line;
    }
    std::cout << "\nwrote " << out << "\n";
    return;
  }
  std::cout << "\n\n  tuning (max/min fault gain over the signature, BOBYQA over the basis combination)\n";
  std::cout << "  name  cand  ratio before  ratio after  gamma before  gamma after  margin after  weakest\n";
  for (std::size_t s = 0; s < gens.size(); ++s) {
    const json& t = tuning[s];
    auto num = [](const json& x) { return x.is_number() ? x.get<double>() : std::numeric_limits<double>::infinity(); };
    char line[200];
    const std::string weakest = t["weakest_fault"].is_string() ? t["weakest_fault"].get<std::string>() : "-";
    std::snprintf(line, sizeof line, "  %-5s %4ld  %12.4g  %11.4g  %12.4g  %11.4g  %12.4g  %s\n", gens[s].name.c_str(),
                  static_cast<long>(selected[s] + 1), num(t["ratio_before"]), num(t["ratio_after"]),
                  num(t["gamma_before"]), num(t["gamma_after"]), num(t["margin_after"]), weakest.c_str());
    std::cout << line;
  }
  std::cout << "\nwrote " << out << "\n";
}

}  // namespace fdi::cli

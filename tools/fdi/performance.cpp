// fdi performance DESIGN.json MODEL.toml [--freq w1,w2,..] [--json]
//
// The performance measures of every residual generator of a design file against a model
// (fdi/synthesis/performance.h; CONTRACTS.md section 10): the internal form R = Q [Gu Gd Gw Gf; I 0 0 0]
// by series connection and minimal realization, then beta (min over the signature's faults of
// ||Rf_j||_inf, or of max over --freq of ||Rf_j(jw)||), gamma_w = ||Rw||_inf, gap = beta / gamma_w
// (null in JSON when infinite: no noise reaches the residual), fscond = hinf_max / beta, hinf_max
// (max over the signature's faults), hinf_max_off (max over the other faults), exact_u = ||Ru||_inf,
// exact_d = ||Rd||_inf, q_norm = ||Q||_inf, all by the certified H-inf norm.
// A discrete generator of a continuous model is measured against the model discretized at the
// generator's sample time with the method the file records (zoh unless "tustin"): "compared_with".
// Observers of the file are not measured (they estimate faults, they do not decouple).
// --reference MR.toml: a model whose inputs are faults of MODEL (by name; the others are zero
// columns) and whose outputs are the residuals: per generator mm_error = ||[Rf - Mr, Rw]||_inf and
// mm_error_f = ||Rf - Mr||_inf (fdimmperf of Varga's FaultDetectionTools; model_matching_error in
// performance.h). Exit 2 naming the reference file when an input is not a fault of MODEL, when its
// outputs are not as many as a generator's residuals, or when its domain or sample time differs.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "cli.h"
#include "design_model_matching.h"
#include "fdi/core/input_error.h"
#include "fdi/core/tolerance.h"
#include "fdi/export/design_file.h"
#include "fdi/model/model_file.h"
#include "fdi/synthesis/performance.h"

namespace fdi::cli {
namespace {

struct Args {
  std::string design, model, freq, reference;
  bool as_json = false;
};

std::string fmt(double x) {
  if (std::isnan(x)) return "-";
  if (std::isinf(x)) return "inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

void run(const Args& a) {
  PerformanceOptions po;
  if (!a.freq.empty()) po.freqs = parse_numbers(a.freq, "--freq");
  for (double w : po.freqs)
    if (w < 0) throw UsageError("--freq: frequencies must be >= 0 rad/s");
  const DesignSpec design = read_design(a.design);
  const Model model = Model::load(a.model);
  const StateSpace plant = model.evaluate();
  if (design.generators.empty()) throw InputError(a.design, "residual_generators", "the design has no residual generators to measure");
  const FaultPlant fp0 = fault_plant(plant);
  // The reference over the model's faults (zero columns for the faults it leaves out).
  std::optional<StateSpace> Mr;
  if (!a.reference.empty()) Mr = reference_over_faults(a.reference, a.model, fp0.faults);
  // The design's faults among the model's.
  std::vector<std::size_t> where(design.faults.size());
  for (std::size_t k = 0; k < design.faults.size(); ++k) {
    const auto it = std::find(fp0.faults.begin(), fp0.faults.end(), design.faults[k]);
    if (it == fp0.faults.end())
      throw InputError(a.design, "faults[" + std::to_string(k) + "]", "'" + design.faults[k] + "' is not a fault of " + a.model);
    where[k] = static_cast<std::size_t>(it - fp0.faults.begin());
  }
  DiscretizeOptions dopt;
  if (design.discretization.method == "tustin") {
    dopt.method = Discretization::tustin;
    dopt.prewarp = design.discretization.prewarp.value_or(0.0);
  }
  json gens = json::array();
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < design.generators.size(); ++i) {
    const ResidualGeneratorSpec& g = design.generators[i];
    const std::string key = "residual_generators[" + std::to_string(i) + "]";
    const StateSpace& Q = g.system;
    for (Index k = 0; k < Q.num_inputs(); ++k) {
      const std::string& n = Q.inputs()[static_cast<std::size_t>(k)].name;
      if (std::find(fp0.reads.begin(), fp0.reads.end(), n) == fp0.reads.end())
        throw InputError(a.design, key + ".inputs[" + std::to_string(k) + "]",
                         "'" + n + "' is not an output or control input of " + a.model);
    }
    if (plant.is_discrete() && !Q.is_discrete())
      throw InputError(a.design, key + ".domain", "a continuous-time generator of the discrete-time model " + a.model);
    if (plant.is_discrete() && !tol::same_sample_time(plant.ts(), Q.ts()))
      throw InputError(a.design, key + ".ts", "sample time " + fmt(Q.ts()) + " s, the model's is " + fmt(plant.ts()) + " s");
    std::string compared = "model";
    FaultPlant fp = fp0;
    if (Q.is_discrete() && !plant.is_discrete()) {
      fp = fault_plant(plant_in_domain_of(plant, Q, dopt));
      char b[120];
      std::snprintf(b, sizeof b, "model discretized at ts = %.17g s (%s)", Q.ts(), std::string(to_string(dopt.method)).c_str());
      compared = b;
    }
    std::vector<int> sig(fp.faults.size(), 0);
    for (std::size_t k = 0; k < where.size() && k < g.signature.size(); ++k) sig[where[k]] = g.signature[k];
    const PerformanceResult r = generator_performance(fp, Q, sig, po);
    std::optional<ModelMatchingError> mm;
    if (Mr) {
      if (Mr->num_outputs() != Q.num_outputs())
        throw InputError(a.reference, "outputs", std::to_string(Mr->num_outputs()) + " outputs, but " + g.name + " of " + a.design +
                                                     " has " + std::to_string(Q.num_outputs()) + " residuals");
      if (Mr->is_discrete() != Q.is_discrete() || (Q.is_discrete() && !tol::same_sample_time(Mr->ts(), Q.ts())))
        throw InputError(a.reference, Mr->is_discrete() ? "ts" : "domain",
                         "the reference is " + std::string(Mr->is_discrete() ? "discrete at ts = " + fmt(Mr->ts()) + " s" : "continuous") +
                             ", " + g.name + " is " + (Q.is_discrete() ? "discrete at ts = " + fmt(Q.ts()) + " s" : std::string("continuous")));
      mm = model_matching_error(r.forms, *Mr, po.hinf);
    }
    json j;
    j["name"] = g.name;
    j["order"] = Q.order();
    j["signature"] = g.signature;
    j["beta"] = number(r.beta);
    j["gamma_w"] = number(r.gamma_w);
    j["gap"] = number(r.gap);
    j["gap_infinite"] = std::isinf(r.gap);
    j["fscond"] = number(r.fscond);
    j["hinf_max"] = number(r.hinf_max);
    j["hinf_max_off"] = number(r.hinf_max_off);
    j["exact_u"] = number(r.exact_u);
    j["exact_d"] = number(r.exact_d);
    j["q_norm"] = number(r.q_norm);
    j["stable"] = r.stable;
    j["status"] = std::string(to_string(r.status));
    if (!r.message.empty()) j["message"] = r.message;
    j["compared_with"] = compared;
    if (mm) {
      j["mm_error"] = number(mm->error);
      j["mm_error_f"] = number(mm->error_f);
    }
    json fg = json::object(), ff = json::object();
    for (std::size_t k = 0; k < fp.faults.size(); ++k) {
      fg[fp.faults[k]] = number(r.fault_gain[k]);
      if (!r.fault_gain_freq.empty()) ff[fp.faults[k]] = number(r.fault_gain_freq[k]);
    }
    j["fault_gain_hinf"] = fg;
    if (!r.fault_gain_freq.empty()) j["fault_gain_freq"] = ff;
    gens.push_back(j);
    char line[256];
    std::snprintf(line, sizeof line, "  %-8s %5ld %10s %10s %10s %8s %10s %10s %10s%s\n", g.name.c_str(), static_cast<long>(Q.order()),
                  fmt(r.beta).c_str(), fmt(r.gamma_w).c_str(), fmt(r.gap).c_str(), fmt(r.fscond).c_str(), fmt(r.hinf_max).c_str(),
                  fmt(r.exact_u).c_str(), fmt(r.exact_d).c_str(), r.stable ? "" : "  (unstable: L-inf norms)");
    lines.push_back(line);
    if (compared != "model") lines.push_back("           against the " + compared + "\n");
    if (mm) lines.push_back("           model matching: ||[Rf - Mr, Rw]|| = " + fmt(mm->error) + ", ||Rf - Mr|| = " + fmt(mm->error_f) + "\n");
  }
  if (a.as_json) {
    json j;
    j["design"] = a.design;
    j["model"] = a.model;
    j["faults"] = fp0.faults;
    j["freqs"] = po.freqs;
    if (Mr) j["reference"] = a.reference;
    j["generators"] = gens;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << a.design << " against " << a.model << (po.freqs.empty() ? "" : " (beta over --freq)") << "\n";
  std::cout << "  name     order       beta    gamma_w        gap   fscond   hinf_max    exact_u    exact_d\n";
  for (const auto& l : lines) std::cout << l;
}

void add(CLI::App& app) {
  auto* cmd = app.add_subcommand("performance", "Fault-to-noise gap, sensitivity and exactness of a design's generators");
  auto a = std::make_shared<Args>();
  cmd->add_option("DESIGN", a->design, "design file (fdi-design/1)")->required();
  cmd->add_option("MODEL", a->model, "model file (fdi-model/1)")->required();
  cmd->add_option("--freq", a->freq, "frequencies [rad/s] for beta: min_j max_w ||Rf_j(jw)|| (default: H-inf norms)");
  cmd->add_option("--reference", a->reference, "reference model Mr (faults -> residuals): the model-matching errors ||[Rf - Mr, Rw]||, ||Rf - Mr||");
  cmd->add_flag("--json", a->as_json, "print JSON (CONTRACTS.md section 10)");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(72, add);

}  // namespace
}  // namespace fdi::cli

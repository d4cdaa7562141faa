// fdi whiten DESIGN.json MODEL.toml --scenario SCEN.toml -o OUT.json [--json]
// Whitens every residual generator of a design for the scenario's noise (issue 19 item 1b,
// fdi/synthesis/whitening.h): its [noise] standard deviations of the measured outputs and of the w
// inputs (white, w held over each sample: the plant at nominal parameters discretized by ZOH at the
// design's / scenario's ts, as fdi simulate drives it). Each generator Q becomes W^-1 Q, W the
// spectral factor of its residual's spectrum (static Sigma_r^-1/2 when the residual is white
// already), so that its output is N(0, I) and white without faults, and records
// "whitened": true with "whitened_for" (the scenario, ts, the noise and the covariances). The
// thresholds are removed (they were for the old residual); informational norms too. Then
// `fdi thresholds OUT.json --evaluation chi2:N|cusum:NU|glr:W --false-alarm P` applies.
// Observers are kept as they are (their outputs estimate faults one by one). Errors: a residual
// that is not stationary or has a singular covariance under this noise exits 2 naming the
// generator.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "fdi/analysis/discretize.h"
#include "fdi/core/input_error.h"
#include "fdi/core/text_format.h"
#include "fdi/core/tolerance.h"
#include "fdi/evaluation/scenario.h"
#include "fdi/export/design_file.h"
#include "fdi/model/model_file.h"
#include "fdi/synthesis/whitening.h"

namespace fdi::cli {
namespace {

struct WhitenArgs {
  std::string design, model, scenario, out;
  bool as_json = false;
};

void run_whiten(const WhitenArgs& a) {
  DesignSpec design = read_design(a.design);
  const Model model = Model::load(a.model);
  if (!design.model.name.empty() && design.model.name != model_info(model).name)
    throw InputError(a.model, "model.name", "the design " + a.design + " is for model \"" + design.model.name +
                                                "\", this file describes \"" + model_info(model).name + "\"");
  const Scenario sc = load_scenario(a.scenario);
  check_scenario(sc, model);
  if (design.sample_time > 0 && !tol::same_sample_time(design.sample_time, sc.ts))
    throw InputError(a.scenario, "ts", "the design samples at " + format_double("%.15g", design.sample_time) +
                                           " s, the scenario at " + format_double("%.15g", sc.ts) + " s");
  if (design.generators.empty()) throw InputError(a.design, "residual_generators", "no residual generator to whiten");
  ExportOptions ex;
  ex.ts = sc.ts;
  design = discretize_design(design, ex);
  const double ts = design.sample_time;

  StateSpace plant = model.evaluate();
  if (plant.is_discrete()) {
    if (!tol::same_sample_time(plant.ts(), ts))
      throw InputError(a.model, "ts", "the model samples at " + format_double("%.15g", plant.ts()) +
                                          " s, the design at " + format_double("%.15g", ts) + " s");
  } else {
    plant = c2d(plant, ts);
  }
  const auto sd = [&](const std::string& name) {
    const auto it = sc.noise.find(name);
    return it == sc.noise.end() ? 0.0 : it->second;
  };
  const std::vector<Index> iw = plant.input_indices("w");
  KalmanNoise noise{Matrix::Zero(static_cast<Index>(iw.size()), static_cast<Index>(iw.size())),
                    Matrix::Zero(plant.num_outputs(), plant.num_outputs())};
  json used = json::object();
  for (std::size_t k = 0; k < iw.size(); ++k) {
    const std::string& name = plant.inputs()[static_cast<std::size_t>(iw[k])].name;
    noise.Qw(static_cast<Index>(k), static_cast<Index>(k)) = std::pow(sd(name), 2);
    if (sd(name) > 0) used[name] = sd(name);
  }
  for (Index i = 0; i < plant.num_outputs(); ++i) {
    const std::string& name = plant.outputs()[static_cast<std::size_t>(i)].name;
    noise.Rv(i, i) = std::pow(sd(name), 2);
    if (sd(name) > 0) used[name] = sd(name);
  }

  json rows = json::array();
  for (std::size_t i = 0; i < design.generators.size(); ++i) {
    ResidualGeneratorSpec& g = design.generators[i];
    const std::string key = "residual_generators[" + std::to_string(i) + "] (" + g.name + ")";
    const Whitening w = whiten_generator(g.system, plant, noise);
    if (!usable(w.status))
      throw InputError(a.design, key, "cannot be whitened for the noise of " + a.scenario + ": " + w.message);
    const Index before = g.system.order();
    g.system = w.generator;
    g.realization.reset();
    g.row_first = 0;
    g.threshold.reset();
    g.norms.clear();
    g.gamma_robustness.reset();
    json extra = g.extra_json.empty() ? json::object() : json::parse(g.extra_json);
    extra["whitened"] = true;
    extra["whitened_for"] = {{"scenario", a.scenario},
                             {"ts", ts},
                             {"noise", used},
                             {"residual_covariance", matrix(w.covariance)},
                             {"innovation_covariance", matrix(w.innovation_covariance)},
                             {"static", w.static_whitening}};
    g.extra_json = extra.dump();
    rows.push_back({{"name", g.name},
                    {"order_before", before},
                    {"order", g.system.order()},
                    {"noise_order", w.noise_order},
                    {"static", w.static_whitening},
                    {"residual_covariance", matrix(w.covariance)},
                    {"innovation_covariance", matrix(w.innovation_covariance)},
                    {"identity_error", number(w.identity_error)},
                    {"lag_error", number(w.lag_error)},
                    {"riccati_residual", number(w.riccati_residual)},
                    {"lyapunov_residual", number(w.lyapunov_residual)}});
  }
  design.shared_realizations.clear();
  design.provenance.notes.push_back("residual generators whitened for the noise of " + a.scenario +
                                    " (fdi whiten): N(0, I) and white without faults; thresholds removed");
  design.provenance.created.clear();
  write_design(design, a.out);
  if (a.as_json) {
    json j;
    j["design"] = a.out;
    j["scenario"] = a.scenario;
    j["ts"] = ts;
    j["noise"] = used;
    j["generators"] = rows;
    std::cout << j.dump(2) << "\n";
    return;
  }
  const auto value = [](const json& v) { return v.is_null() ? std::nan("") : v.get<double>(); };
  for (const json& r : rows) {
    char line[240];
    std::snprintf(line, sizeof line, "%-16s order %ld -> %ld (%s), Cov(e_w) - I %.1e, autocovariance %.1e\n",
                  r["name"].get<std::string>().c_str(), r["order_before"].get<long>(), r["order"].get<long>(),
                  r["static"].get<bool>() ? "static Sigma_r^-1/2" : "spectral factor", value(r["identity_error"]),
                  value(r["lag_error"]));
    std::cout << line;
  }
  std::cout << "wrote " << a.out << ": " << rows.size() << " whitened generator(s) at ts = " << format_double("%g", ts)
            << " s; set thresholds with fdi thresholds " << a.out << " --evaluation chi2:N|cusum:NU|glr:W --false-alarm P\n";
}

void add_whiten(CLI::App& app) {
  auto* cmd = app.add_subcommand("whiten", "Whiten the residual generators of a design for a scenario's noise");
  auto a = std::make_shared<WhitenArgs>();
  cmd->add_option("DESIGN", a->design, "design file (fdi-design/1)")->required();
  cmd->add_option("MODEL", a->model, "model file (fdi-model/1) the design was made for (nominal parameters)")->required();
  cmd->add_option("--scenario", a->scenario,
                  "scenario file: its [noise] (measured outputs and w inputs) and ts")->required();
  cmd->add_option("-o,--output", a->out, "design file to write, with the whitened generators")->required();
  cmd->add_flag("--json", a->as_json, "print one JSON object");
  cmd->callback([a] { run_whiten(*a); });
}
const bool registered = register_command(68, add_whiten);

}  // namespace
}  // namespace fdi::cli

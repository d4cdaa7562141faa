// fdi design --method kalman: the noise covariances from a scenario's [noise] (--noise-from:
// standard deviations of the measured outputs and of the w inputs; the sample time is the
// scenario's ts) or, without one, unit-variance white w inputs and no measurement noise at the
// model's ts (discrete) or --ts. A continuous plant is discretized by ZOH at that ts (the noise
// held over each sample, as the scenarios simulate it). The generator reads [y; u] and outputs
// e_w = Sigma^-1/2 (y - C xh - Du u): N(0, I) at every sample without faults.
#include "design_kalman.h"

#include <cmath>
#include <iostream>
#include <stdexcept>

#include "cli.h"
#include "design_common.h"
#include "fdi/core/input_error.h"
#include "fdi/core/text_format.h"
#include "fdi/core/tolerance.h"
#include "fdi/evaluation/scenario.h"
#include "fdi/export/from_synthesis.h"
#include "fdi/model/model_file.h"
#include "fdi/synthesis/kalman_innovation.h"

namespace fdi::cli {

bool is_kalman_method(const std::string& method) {
  for (const auto& item : split_list(method))
    if (item == "kalman") return true;
  return false;
}

void run_kalman_design(const KalmanDesignArgs& a) {
  if (a.other_options)
    throw UsageError("--method kalman: --faults, --decouple, --exclusive, --spec, --all, --poles, --sdeg, --strong, "
                     "--freq and --prewarp do not apply (the filter sees every fault its innovation sees)");
  const Model model = Model::load(a.model);
  const StateSpace plant = model.evaluate();
  const FaultPlant fp = fault_plant(plant);

  // Covariances (diagonal: independent white noises) and the sample time.
  KalmanNoise noise{Matrix::Identity(fp.nw, fp.nw), Matrix::Zero(fp.ny, fp.ny)};
  double ts = a.ts;
  std::string noise_file = a.model, noise_key = "inputs.w";
  if (!a.noise_from.empty()) {
    const Scenario sc = load_scenario(a.noise_from);
    check_scenario(sc, model);
    if (ts > 0 && !tol::same_sample_time(ts, sc.ts))
      throw UsageError("--ts: the scenario " + a.noise_from + " samples at ts = " + format_double("%.15g", sc.ts) +
                       " s; the filter runs at the scenario's ts (leave --ts out)");
    ts = sc.ts;
    noise_file = a.noise_from;
    noise_key = "noise";
    const auto sd = [&](const std::string& name) {
      const auto it = sc.noise.find(name);
      return it == sc.noise.end() ? 0.0 : it->second;
    };
    const std::vector<Index> iw = plant.input_indices("w");
    for (Index k = 0; k < fp.nw; ++k)
      noise.Qw(k, k) = std::pow(sd(plant.inputs()[static_cast<std::size_t>(iw[static_cast<std::size_t>(k)])].name), 2);
    for (Index i = 0; i < fp.ny; ++i) noise.Rv(i, i) = std::pow(sd(plant.outputs()[static_cast<std::size_t>(i)].name), 2);
  }
  if (plant.is_discrete()) {
    if (ts > 0 && !tol::same_sample_time(ts, plant.ts()))
      throw UsageError("--method kalman: " + a.model + " is discrete-time at ts = " + format_double("%.15g", plant.ts()) +
                       " s; the filter runs at that sample time, found " + format_double("%.15g", ts));
    ts = plant.ts();
  } else if (!(ts > 0)) {
    throw UsageError("--method kalman: " + a.model +
                     " is continuous-time; give --noise-from SCEN.toml (its ts) or --ts <seconds> for the filter's "
                     "sample time");
  }
  KalmanInnovationOptions o;
  o.ts = plant.is_discrete() ? 0.0 : ts;
  KalmanInnovation k;
  try {
    k = kalman_innovation(fp, noise, o);
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    if (what.find("Rv + Dw Qw Dw'") != std::string::npos)
      throw InputError(noise_file, noise_key,
                       "the measurement noise covariance is singular: every output needs noise (a standard "
                       "deviation > 0 in [noise], or a w input feeding it)");
    throw InputError(noise_file, noise_key, what);
  }
  if (k.status == Status::no_solution) throw InputError(noise_file, noise_key, k.message);
  if (!usable(k.status)) throw NumericalFailure(k.message);
  k.generator.name = "kalman";

  DesignSpec spec = design_from_generators(model, k.plant, {k.generator}, saved_command_line());
  double rho = 0.0;
  for (const Complex& l : k.riccati.closed_loop) rho = std::max(rho, std::abs(l));
  json prov = {{"method", "kalman"},
               {"kalman",
                {{"ts", ts},
                 {"noise_from", a.noise_from.empty() ? json(nullptr) : json(a.noise_from)},
                 {"process_covariance", matrix(noise.Qw)},
                 {"measurement_covariance", matrix(noise.Rv)},
                 {"innovation_covariance", matrix(k.Sigma)},
                 {"riccati_residual", number(k.riccati.residual)},
                 {"spectral_radius", number(rho)}}}};
  spec.provenance.extra_json = prov.dump();
  spec.provenance.notes.push_back("whitened Kalman innovation e_w = Sigma^-1/2 (y - C xh - Du u): N(0, I) per sample "
                                  "without faults (|e_w|^2 chi-square with " + std::to_string(fp.ny) +
                                  " degrees of freedom)");
  if (fp.nd > 0) spec.provenance.notes.push_back("the disturbances d are not decoupled (they act like faults)");
  ExportOptions xo;
  xo.ts = ts;
  write_design(spec, a.out, xo);
  if (a.as_json) {
    json j;
    j["design"] = a.out;
    j["method"] = "kalman";
    j["faults"] = fp.faults;
    j["ts"] = ts;
    j["generators"] = json::array({generator_summary(k.generator, fp.faults)});
    j["innovation_covariance"] = matrix(k.Sigma);
    j["whitening"] = matrix(k.W);
    j["gain"] = matrix(k.L);
    j["riccati_residual"] = number(k.riccati.residual);
    j["spectral_radius"] = number(rho);
    j["riccati_status"] = std::string(to_string(k.riccati.status));
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::string sig;
  for (int b : k.generator.signature) sig += b ? '1' : '.';
  char line[240];
  std::snprintf(line, sizeof line,
                "wrote %s: the whitened Kalman innovation (order %ld, %ld outputs) at ts = %g s\n"
                "  signature %s, Riccati residual %.2e, spectral radius of A - L C %.4f\n",
                a.out.c_str(), static_cast<long>(k.generator.order()), static_cast<long>(fp.ny), ts, sig.c_str(),
                k.riccati.residual, rho);
  std::cout << line;
}

}  // namespace fdi::cli

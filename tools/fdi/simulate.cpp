// fdi simulate MODEL.toml --scenario SCEN.toml -o LOG.csv: the log (CONTRACTS.md section 4) of a
// scenario (docs/scenario_file.md) simulated on the model: faults through the f inputs, noise on
// the measured outputs, parameters nominal, drawn from the box, or from a table; in closed loop
// with the scenario's [controller]. Seeded.
#include <iostream>

#include "cli.h"
#include "fdi/core/status.h"
#include "fdi/evaluation/simulation.h"
#include "fdi/model/model_file.h"

namespace fdi::cli {
namespace {

struct Args {
  std::string model, scenario, out, parameters;
  std::int64_t seed = -1;
  bool no_faults = false, no_noise = false, as_json = false, allow_unstable = false;
};

void run(const Args& a) {
  const Model model = Model::load(a.model);
  const Scenario scenario = load_scenario(a.scenario);
  ScenarioRunOptions opt;
  opt.faults = !a.no_faults;
  opt.noise = !a.no_noise;
  opt.allow_unstable = a.allow_unstable;
  if (a.seed >= 0) opt.seed = static_cast<std::uint64_t>(a.seed);
  if (a.parameters == "nominal") opt.parameters = ParameterChoice::nominal;
  else if (a.parameters == "random") opt.parameters = ParameterChoice::random;
  else if (!a.parameters.empty()) throw UsageError("--parameters: expected nominal or random, found " + a.parameters);
  ScenarioRun r;
  try {
    r = simulate_scenario(model, scenario, opt);
  } catch (const NumericalError& e) {
    throw NumericalFailure(e.what());
  }
  write_log(r.log, a.out);
  const auto& names = model.parameters().uncertain_names();
  if (a.as_json) {
    json j;
    j["log"] = a.out;
    j["samples"] = r.log.samples();
    j["columns"] = r.log.names;
    j["seed"] = r.seed;
    json p = json::object();
    for (std::size_t i = 0; i < names.size(); ++i) p[names[i]] = r.parameters(static_cast<Index>(i));
    j["parameters"] = p;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "wrote " << a.out << ": " << r.log.samples() << " samples of time";
  for (const auto& n : r.log.names) std::cout << ", " << n;
  std::cout << "\nseed " << r.seed;
  for (std::size_t i = 0; i < names.size(); ++i) std::cout << "  " << names[i] << " = " << r.parameters(static_cast<Index>(i));
  std::cout << "\n";
}

void add_simulate(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Simulate a scenario on a model and write the log (CSV)");
  auto a = std::make_shared<Args>();
  cmd->add_option("MODEL", a->model, "model file (fdi-model/1)")->required();
  cmd->add_option("--scenario", a->scenario, "scenario file (fdi-scenario/1)")->required();
  cmd->add_option("-o,--output", a->out, "log file to write (CSV)")->required();
  cmd->add_option("--seed", a->seed, "seed (default: the scenario's)");
  cmd->add_option("--parameters", a->parameters, "override the scenario's parameters: nominal or random");
  cmd->add_flag("--no-faults", a->no_faults, "ignore the scenario's faults");
  cmd->add_flag("--no-noise", a->no_noise, "no measurement noise");
  cmd->add_flag("--allow-unstable", a->allow_unstable, "simulate a closed loop ([controller]) that is unstable");
  cmd->add_flag("--json", a->as_json, "print a JSON summary");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(60, add_simulate);

}  // namespace
}  // namespace fdi::cli

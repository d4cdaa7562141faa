// Simulation of a scenario on a model (`fdi simulate`): the log a plant with the scenario's
// inputs, faults, noise and parameters would record.
//
//   u, d, w  the scenario's input signals sampled at t_k = k ts (absent ones 0);
//   f        the sum of the scenario's fault profiles of each fault, at t_k;
//   plant    the model at the chosen parameter point (nominal, uniform in the box, or a table),
//            simulated by fdi::simulate: continuous models exactly for inputs held constant over
//            each sample interval (ZOH, one matrix exponential per run), discrete models by
//            their recursion (the scenario's ts must be the model's);
//   y_m      y(t_k) + n_k, n_k white Gaussian with the scenario's standard deviation per output.
//   w        plus white Gaussian process noise where [noise] names a w input: its standard
//            deviation, held over each sample (ZOH; in a discrete model w[k] itself).
//   loop     with a [controller] (ScenarioController), the loop is closed at ts on the measured
//            outputs (faults and noise included): the plant's ZOH discretization (a discrete
//            model as it is) stepped with the controller, u held over each sample; an unstable
//            closed loop or an ill-posed one (I + Dc D singular) is an InputError naming the key.
// The log (CONTRACTS.md section 4) has `time`, then the model's outputs, then its u inputs (as
// applied, in closed loop).
//
// Reproducible: one seed gives the same log on every platform (random.h of this layer: a
// xoshiro256** stream; the parameter draws first, in the order of the model's uncertain
// parameters, then the process noise of the w inputs that have one, sample by sample in the
// order of the w inputs, then the output noise, sample by sample in the order of the outputs).
// Cost: O(N (n^2 + n m)) for N samples, plus one (n+m)^3 exponential.
#pragma once

#include <cstdint>
#include <optional>

#include "fdi/evaluation/log_file.h"
#include "fdi/evaluation/scenario.h"

namespace fdi {

class Model;

struct ScenarioRunOptions {
  bool faults = true;   // false: the scenario's faults are ignored (a fault-free run)
  bool noise = true;    // false: no measurement noise and no process noise on w
  std::optional<ParameterChoice> parameters;  // overrides the scenario's choice
  std::optional<std::uint64_t> seed;          // overrides the scenario's seed
  bool allow_unstable = false;  // simulate an unstable closed loop (as [controller] allow_unstable)
};

struct ScenarioRun {
  Log log;
  Vector parameters;    // the uncertain parameter values used (the model's uncertain order)
  std::uint64_t seed = 0;
};

// The seed of run r of a Monte Carlo study with seed s (independent streams per run, so results
// do not depend on how runs are spread over threads).
std::uint64_t run_seed(std::uint64_t seed, std::uint64_t run);

// Throws InputError when the scenario does not fit the model (check_scenario), and
// fdi::NumericalError when the model cannot be evaluated at the drawn parameter point.
ScenarioRun simulate_scenario(const Model& model, const Scenario& scenario, const ScenarioRunOptions& options = {});

}  // namespace fdi

// Test scenarios, the TOML file "fdi-scenario/1" (CONTRACTS.md section 5, extended; the format
// is specified in docs/scenario_file.md): the inputs of a simulation as functions of time, the
// faults with their profiles, measurement noise, how the uncertain parameters are chosen, and
// a seed.
//
//   inputs   u_j(t): an expression in t (fdi::Expression; comparisons give 1 or 0), a number,
//            or a column of a CSV file (linear interpolation or hold between its samples);
//            d and w inputs of the model may be given the same way; absent inputs are 0
//   faults   f_i(t), 0 outside [start, end]:
//              step          size
//              ramp          size * min(1, (t - start) / rise), rise = end - start by default
//              intermittent  size while (t - start) mod period < duty * period
//              expression    value(t) (an expression in t); size is informative
//   noise    white Gaussian noise of the given standard deviation on a measured output
//   parameters  "nominal", "random" (uniform in each interval of the model's box) or a table
//            of values of uncertain parameters (the others nominal)
//   controller  a digital controller closing the loop (ScenarioController): the inputs it sets
//            take their [inputs] expression as the reference u_ref
//
// Times are compared with a tolerance of 1e-9 s relative, so a step at t = 2.5 is on at the
// sample k = 250 of ts = 0.01 even though 250 * 0.01 is not exactly 2.5 in binary.
//
// Errors: every problem of a file throws fdi::InputError "<file>: <key>: <problem>" with the key
// as in the file and 1-BASED indices like the model file (faults[2].shape, inputs.deltaF);
// check_scenario() finds the names that do not exist in the model the same way.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fdi/core/types.h"
#include "fdi/model/expression.h"

namespace fdi {

class Model;

inline constexpr std::string_view kScenarioFormat = "fdi-scenario/1";

// One input signal of the scenario.
struct ScenarioSignal {
  enum class Kind { expression, table };
  std::string name;
  Kind kind = Kind::expression;
  Expression expression;                 // Kind::expression: of t (slot 0)
  std::vector<double> time, value;       // Kind::table: samples of a CSV column
  bool linear = true;                    // table: linear interpolation, else hold previous
  std::string source;                    // the expression text or "file.csv:column"
  double at(double t) const;
};

struct ScenarioFault {
  enum class Shape { step, ramp, intermittent, expression };
  std::string name;
  Shape shape = Shape::step;
  double size = 0.0;
  double start = 0.0;
  double end = std::numeric_limits<double>::infinity();
  double rise = 0.0;     // ramp: seconds from 0 to size (default end - start)
  double period = 0.0;   // intermittent
  double duty = 0.5;     // intermittent: fraction of each period the fault is on, in (0, 1]
  Expression value;      // expression
  double at(double t) const;
  // True when t is within [start, end] (with the time tolerance).
  bool active(double t) const;
};

enum class ParameterChoice { nominal, random, table };

// A digital controller closing the loop at the scenario's ts ([controller], docs/scenario_file.md):
//   xc[k+1] = Ac xc[k] + Bc y_m[k],   u[k] = u_ref(t_k) - (Cc xc[k] + Dc y_m[k]),
// y_m the measured outputs (faults and noise included) named by `measured`, u the control inputs
// named by `controls`, u_ref their [inputs] expressions (0 when absent); u is held over each
// sample (ZOH) and logged as applied. A static output feedback u = u_ref - K y_m has no state
// (Ac 0 x 0, Dc = K).
struct ScenarioController {
  Matrix Ac, Bc, Cc, Dc;
  std::vector<std::string> measured;  // outputs fed back; empty: all, in the model's order
  std::vector<std::string> controls;  // u inputs set; empty: all u inputs, in the model's order
  bool allow_unstable = false;        // simulate an unstable closed loop instead of refusing it
  Index order() const { return Ac.rows(); }
};

struct Scenario {
  std::string file;         // as given to load_scenario (or the label)
  std::string description;
  double duration = 0.0;    // seconds
  double ts = 0.0;          // sample time of the log
  std::uint64_t seed = 0;
  ParameterChoice parameters = ParameterChoice::nominal;
  std::map<std::string, double> parameter_values;  // ParameterChoice::table
  std::vector<ScenarioSignal> inputs;
  std::map<std::string, double> noise;             // output -> standard deviation
  std::vector<ScenarioFault> faults;
  std::optional<ScenarioController> controller;    // closed loop; none: open loop

  // Number of log samples: t_k = k ts for k = 0 .. samples()-1, the last <= duration.
  std::size_t samples() const;
  double time(std::size_t k) const { return static_cast<double>(k) * ts; }
  const ScenarioSignal* input(std::string_view name) const;
};

// Parses scenario text. CSV files named in it are read relative to `base_dir` (the scenario
// file's directory; "" = the working directory). Throws InputError.
Scenario parse_scenario(std::string_view toml, const std::string& file_label,
                        const std::string& base_dir = "");
Scenario load_scenario(const std::string& path);

// Checks the scenario's names against a model: inputs among its u, d, w inputs; faults among
// its f inputs; noise among its outputs; a parameter table among its uncertain parameters, with
// values where the model evaluates; for a discrete model, ts equal to the model's. InputError
// naming the scenario key.
void check_scenario(const Scenario& s, const Model& model);

// The tolerance of time comparisons: 1e-9 * max(1, |t|) seconds.
inline double time_tolerance(double t) { return 1e-9 * (t < 0 ? (t < -1 ? -t : 1.0) : (t > 1 ? t : 1.0)); }

}  // namespace fdi

#include "fdi/evaluation/pipeline_defaults.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <stdexcept>

#include "fdi/core/input_error.h"
#include "fdi/core/text_format.h"
#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/tolerance.h"
#include "fdi/evaluation/simulation.h"
#include "fdi/model/log_file.h"
#include "fdi/model/model_file.h"

namespace fdi {
namespace {

// The episode length of one fault as a time scale (0: none usable).
double episode(const ScenarioFault& f, double duration) {
  switch (f.shape) {
    case ScenarioFault::Shape::ramp: return f.rise > 0.0 ? f.rise : std::min(f.end, duration) - f.start;
    case ScenarioFault::Shape::intermittent: return f.duty * f.period;
    default: return std::min(f.end, duration) - f.start;
  }
}

std::string number_text(double x) { return format_double(x); }

std::string list_text(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + number_text(v[i]);
  return s;
}

// Peak |y_k| of a nominal, noise-free, fault-free run, per model output.
std::vector<double> normal_peaks(const Model& model, const Scenario& scenario) {
  ScenarioRunOptions o;
  o.faults = false;
  o.noise = false;
  o.parameters = ParameterChoice::nominal;
  const ScenarioRun run = simulate_scenario(model, scenario, o);
  std::vector<double> peak;
  for (const std::string& y : model.outputs()) {
    const Index c = run.log.column(y);
    double m = 0.0;
    if (c >= 0)
      for (Index k = 0; k < run.log.samples(); ++k) m = std::max(m, std::abs(run.log.values(k, c)));
    peak.push_back(m);
  }
  return peak;
}

}  // namespace

bool step_faults(const Scenario& scenario) {
  if (scenario.faults.empty()) return false;
  for (const ScenarioFault& f : scenario.faults)
    if (f.shape != ScenarioFault::Shape::step && f.shape != ScenarioFault::Shape::intermittent) return false;
  return true;
}

std::pair<double, std::string> fault_time_scale(const Scenario& scenario) {
  double t = std::numeric_limits<double>::infinity();
  std::string from = "duration";
  for (const ScenarioFault& f : scenario.faults) {
    const double e = episode(f, scenario.duration);
    if (e > 0.0 && std::isfinite(e) && e < t) {
      t = e;
      from = f.name;
    }
  }
  if (!std::isfinite(t)) t = scenario.duration;
  return {t, from};
}

PipelineDefaults pipeline_defaults(const Model& model, const Scenario& scenario) {
  if (!(scenario.ts > 0.0)) throw std::invalid_argument("pipeline_defaults: scenario ts must be positive");
  PipelineDefaults d;
  std::tie(d.fault_time_scale, d.time_scale_from) = fault_time_scale(scenario);
  d.step_faults = step_faults(scenario);
  const double T = d.fault_time_scale;
  const std::string t_text = number_text(T) + " s" +
                             (d.time_scale_from == "duration" ? " (the scenario's duration: no fault episode)"
                                                              : " (the episode of " + d.time_scale_from + ")");

  // Output scales: normal operation of the scenario.
  const std::vector<double> peak = normal_peaks(model, scenario);
  const double largest = peak.empty() ? 0.0 : *std::max_element(peak.begin(), peak.end());
  const std::vector<std::string>& ys = model.outputs();
  const auto at_rest = [&](std::size_t k) { return !(peak[k] > tol::fd_weak * largest) || !(largest > 0.0); };
  bool normalise = largest > 0.0;
  std::string why = "the peak |y| of a nominal, noise-free, fault-free run of the scenario (its normal operation)";
  std::vector<double> scale(peak);
  std::vector<std::string> from(ys.size(), "peak");
  for (std::size_t k = 0; k < ys.size() && normalise; ++k) {
    if (!at_rest(k)) continue;
    const std::string unit = model.unit(ys[k]);
    double best = 0.0;
    std::size_t best_j = ys.size();
    for (std::size_t j = 0; j < ys.size(); ++j)
      if (!at_rest(j) && !unit.empty() && model.unit(ys[j]) == unit && peak[j] > best) {
        best = peak[j];
        best_j = j;
      }
    if (best_j == ys.size()) {
      normalise = false;
      why = "not normalised: " + ys[k] + " is at rest in the scenario and no active output has its unit";
      break;
    }
    scale[k] = best;
    from[k] = ys[best_j];
    why += "; " + ys[k] + " is at rest: the peak of " + ys[best_j] + " (same unit, " + unit + ")";
  }
  if (normalise) {
    d.output_scale = scale;
    d.scale_from = from;
    d.options.push_back({"select", "--output-scale", list_text(scale), why});
  } else {
    d.options.push_back({"select", "--output-scale", "", why});
  }

  // Residual poles.
  const double limit = 0.1 / scenario.ts;
  d.pole = -std::min(5.0 / T, limit);
  const bool discrete = model.domain() == Domain::discrete;
  d.sdeg = discrete ? std::exp(d.pole * scenario.ts) : d.pole;
  d.options.push_back({"select", "--sdeg", number_text(d.sdeg),
                       "p = -5/T with T = " + t_text + " (a residual settles to 1 % within one episode), |p| <= 0.1/ts = " +
                           number_text(limit) + " 1/s" + (discrete ? "; discrete: z = exp(p ts)" : "")});
  d.options.push_back({"select", "--rank", "noise-margin",
                       "the noise-aware margin for the scenario (its noise, input peaks and fault sizes)"});

  const double tau = 1.0 / std::abs(d.pole);
  d.filter_gamma = std::min(3.0 / T, std::abs(d.pole));
  d.hold = std::max(tau, 2.0 * scenario.ts);
  d.isolation_delay = std::max(2.0 * tau, 2.0 * scenario.ts);
  d.options.push_back({"thresholds", "--evaluation", "filter:0,1," + number_text(d.filter_gamma),
                       "Ho & Ossmann eq. 6, gamma = 3/T (95 % of a step within one episode), at most |p|"});
  d.options.push_back({"thresholds", "--decision", "hamming", "nearest signature (a missing bit does not hide the fault)"});
  d.options.push_back({"thresholds", "--hold", number_text(d.hold), "the residual's time constant 1/|p| (>= 2 ts)"});
  d.options.push_back({"thresholds", "--isolation-delay", number_text(d.isolation_delay),
                       "2/|p| (>= 2 ts): shorter candidate sets are onset or clearing transients"});
  d.options.push_back({"thresholds", "--false-alarm", number_text(d.false_alarm),
                       "thresholds at the Gumbel quantile of the fault-free run peaks for unseen runs"});
  return d;
}

ObserverFilter observer_filter(const StateSpace& observer, double ts, double fault_time_scale) {
  if (!(ts > 0.0)) throw std::invalid_argument("observer_filter: ts must be positive");
  ObserverFilter f;
  const double limit = 0.1 / ts;
  const auto g4 = [](double x) { return format_double("%.4g", x); };  // the reason's numbers
  const Poles p = poles(observer);
  double sigma = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < p.finite.size(); ++i) {
    const std::complex<double> z = p.finite(i);
    const double d = observer.is_discrete() ? -std::log(std::abs(z)) / observer.ts() : -z.real();
    sigma = std::min(sigma, d);
  }
  if (!(sigma > 0.0))
    throw std::invalid_argument("observer_filter: the observer has a pole that does not decay (decay rate " +
                                g4(sigma) + " 1/s): no bandwidth for an evaluation filter");
  f.gamma = limit;
  f.why = "gamma = min(";
  if (std::isfinite(sigma)) {
    f.decay = sigma;
    f.gamma = std::min(f.gamma, sigma / 5.0);
    f.why += "sigma/5 = " + g4(sigma / 5.0) + " (sigma = " + g4(sigma) +
             " 1/s, the observer's slowest error decay rate: J averages five of its time constants), ";
  } else {
    f.why += "(a static observer: no decay rate), ";
  }
  if (fault_time_scale > 0.0) {
    f.gamma = std::min(f.gamma, 3.0 / fault_time_scale);
    f.why += "3/T = " + g4(3.0 / fault_time_scale) + " (T = " + g4(fault_time_scale) +
             " s, the shortest fault episode: J carries over a slow fault's zero crossings), ";
  }
  f.why += "0.1/ts = " + g4(limit) + ") 1/s";
  f.hold = std::max(f.decay > 0.0 ? 1.0 / f.decay : 0.0, 2.0 * ts);
  return f;
}

std::vector<double> dc_fault_gain(const StateSpace& Q, const FaultPlant& fp) {
  const std::vector<Index> cols = fault_columns(fp, fp.faults);
  const std::vector<std::string> reads = Q.input_names();
  const std::vector<std::string> ys = fp.plant.output_names();
  Matrix gf(fp.plant.num_outputs(), static_cast<Index>(cols.size()));
  const std::optional<Matrix> g0 = dc_gain(fp.plant);
  const std::optional<Matrix> q0 = dc_gain(Q);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!g0 || !q0) return std::vector<double>(cols.size(), nan);
  for (std::size_t j = 0; j < cols.size(); ++j) gf.col(static_cast<Index>(j)) = g0->col(cols[j]);
  Matrix rf = Matrix::Zero(Q.num_outputs(), gf.cols());  // control inputs carry no fault
  for (std::size_t k = 0; k < reads.size(); ++k) {
    const auto y = std::find(ys.begin(), ys.end(), reads[k]);
    if (y != ys.end()) {
      rf += q0->col(static_cast<Index>(k)) * gf.row(static_cast<Index>(y - ys.begin()));
    } else if (std::find(fp.reads.begin(), fp.reads.end(), reads[k]) == fp.reads.end()) {
      throw std::invalid_argument("dc_fault_gain: the generator reads '" + reads[k] + "', not a signal of the plant");
    }
  }
  std::vector<double> r;
  for (Index j = 0; j < rf.cols(); ++j) r.push_back(rf.col(j).norm());
  return r;
}

std::vector<BlindFault> dc_blind_faults(const std::vector<std::vector<int>>& signatures,
                                        const std::vector<std::vector<double>>& dc_gain, double tol) {
  if (signatures.size() != dc_gain.size())
    throw std::invalid_argument("dc_blind_faults: signatures and dc_gain differ in size");
  const double t = tol::resolve(tol, tol::fd_weak);
  std::vector<BlindFault> r;
  for (std::size_t g = 0; g < signatures.size(); ++g) {
    if (signatures[g].size() != dc_gain[g].size())
      throw std::invalid_argument("dc_blind_faults: signature and dc_gain of generator " + std::to_string(g) + " differ in size");
    for (std::size_t j = 0; j < signatures[g].size(); ++j)
      if (signatures[g][j] != 0 && std::abs(dc_gain[g][j]) < t) r.push_back({g, j, dc_gain[g][j]});
  }
  return r;
}

std::string fault_free_scenario_text(std::string_view toml, const std::string& file, const std::string& base_dir) {
  std::string out;
  bool skipping = false;
  std::size_t pos = 0;
  while (pos < toml.size()) {
    std::size_t eol = toml.find('\n', pos);
    const std::size_t next = eol == std::string_view::npos ? toml.size() : eol + 1;
    const std::string_view line = toml.substr(pos, next - pos);
    const std::size_t first = line.find_first_not_of(" \t");
    if (first != std::string_view::npos && line[first] == '[') {
      std::string head;
      for (char c : line.substr(first)) {
        if (c == '#' || c == '\n' || c == '\r') break;
        if (c != ' ' && c != '\t') head += c;
      }
      skipping = head == "[[faults]]";
    }
    if (!skipping) out += line;
    pos = next;
  }
  const Scenario copy = parse_scenario(out, file, base_dir);
  if (!copy.faults.empty())
    throw InputError(file, "faults", "the fault-free copy still has faults (not as [[faults]] tables): give --faultfree");
  for (const ScenarioSignal& s : copy.inputs)
    if (s.kind == ScenarioSignal::Kind::table)
      throw InputError(file, "inputs." + s.name, "reads a CSV file, which a copy elsewhere cannot find: give --faultfree");
  return out;
}

}  // namespace fdi

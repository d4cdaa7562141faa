#include "design_common.h"

#include <algorithm>
#include <cmath>

namespace fdi::cli {

std::string& saved_command_line() {
  static std::string s;
  return s;
}

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

PoleSpec pole_options(const std::string& poles, double sdeg, bool discrete) {
  if (!poles.empty() && sdeg != 0.0) throw UsageError("--poles and --sdeg exclude each other");
  PoleSpec spec;
  if (!poles.empty()) spec.poles = parse_complex_list(poles, "--poles");
  spec.sdeg = sdeg;
  for (const Complex& p : spec.poles) {
    const bool ok = discrete ? std::abs(p) < 1.0 : p.real() < 0.0;
    if (!ok) throw UsageError("--poles: " + std::to_string(p.real()) + (p.imag() ? "+" + std::to_string(p.imag()) + "j" : "") + " is not stable");
  }
  if (sdeg != 0.0 && (discrete ? !(sdeg >= 0 && sdeg < 1) : !(sdeg < 0)))
    throw UsageError("--sdeg: must be < 0 (continuous) or in [0, 1) (discrete)");
  return spec;
}

FaultChoice fault_choice(const std::vector<std::string>& faults, const std::string& detect, const std::string& decouple,
                         bool exclusive) {
  FaultChoice c{split_list(detect), split_list(decouple)};
  auto known = [&](const std::string& f) { return std::find(faults.begin(), faults.end(), f) != faults.end(); };
  for (const auto& f : c.detect)
    if (!known(f)) throw UsageError("--faults: unknown fault '" + f + "'");
  for (const auto& f : c.decouple)
    if (!known(f)) throw UsageError("--decouple: unknown fault '" + f + "'");
  if (exclusive) {
    if (c.detect.empty()) throw UsageError("--exclusive needs --faults");
    c.decouple.clear();
    for (const auto& f : faults)
      if (std::find(c.detect.begin(), c.detect.end(), f) == c.detect.end()) c.decouple.push_back(f);
  }
  return c;
}

void check_rank_tolerances(double atol, double rtol) {
  if (!(atol >= 0.0) || !std::isfinite(atol)) throw UsageError("--atol: must be a finite number >= 0 (0: the default rule)");
  if (!(rtol >= 0.0) || !(rtol < 1.0)) throw UsageError("--rtol: must be in [0, 1) (0: the default rule)");
}

ExportOptions export_options(double ts, const std::string& method, double prewarp) {
  ExportOptions o;
  o.ts = ts;
  if (method == "zoh")
    o.discretization.method = Discretization::zoh;
  else if (method == "tustin")
    o.discretization.method = Discretization::tustin;
  else
    throw UsageError("--method: expected zoh or tustin, found '" + method + "'");
  o.discretization.prewarp = prewarp;
  return o;
}

json generator_summary(const ResidualGenerator& g, const std::vector<std::string>& faults) {
  json j;
  j["name"] = g.name;
  j["signature"] = g.signature;
  j["strong_signature"] = g.strong_signature;
  j["order"] = g.order();
  j["decoupling_residual"] = number(g.decoupling_residual);
  json gains = json::object(), dc = json::object();
  for (std::size_t k = 0; k < faults.size(); ++k) {
    if (k < g.fault_gain.size()) gains[faults[k]] = number(g.fault_gain[k]);
    if (k < g.fault_dc_gain.size()) dc[faults[k]] = number(g.fault_dc_gain[k]);
  }
  j["fault_gain_hinf"] = gains;
  j["fault_gain_dc"] = dc;
  return j;
}

}  // namespace fdi::cli

// Logs of the wheel drive for the ARR tests: the model simulated at a parameter point with the
// proposed scenario input of designs/wheel_drive/scenario.toml, bounded measurement errors added.
#pragma once

#include <cmath>
#include <random>
#include <string>

#include "fdi/analysis/simulate.h"
#include "fdi/arr/relations.h"

namespace fdi::arr::test {

inline double scenario_voltage(double t) {
  return 8 * t * (t < 3) + 24 * (t >= 3) * (t < 10) + (24 - 6 * (t - 10)) * (t >= 10) * (t < 12) + 12 * (t >= 12);
}

enum class Errors { none, uniform, extreme };

struct LogSpec {
  Vector p;                  // uncertain parameter values
  double duration = 15.0, ts = 1e-3;
  Errors errors = Errors::uniform;
  std::uint64_t seed = 1;
  std::string fault;         // name of an additive fault, "" for none
  double fault_size = 0, fault_start = 6.0;
  InputHold hold = InputHold::zoh;
};

// Known signals (RelationSet::known() order) of one run; y from the model at spec.p.
inline Matrix simulate_known(const RelationSet& set, const LogSpec& spec, Vector* time = nullptr) {
  const Model& model = set.model();
  const StateSpace sys = model.evaluate(spec.p);
  const Index N = static_cast<Index>(std::llround(spec.duration / spec.ts)) + 1;
  Vector t = Vector::LinSpaced(N, 0.0, spec.ts * static_cast<double>(N - 1));
  Matrix u = Matrix::Zero(N, sys.num_inputs());
  const Index iu = sys.input_index("U");
  const Index iff = spec.fault.empty() ? -1 : sys.input_index(spec.fault);
  for (Index k = 0; k < N; ++k) {
    u(k, iu) = scenario_voltage(t(k));
    if (iff >= 0 && t(k) >= spec.fault_start - 1e-12) u(k, iff) = spec.fault_size;
  }
  SimulationOptions so;
  so.hold = spec.hold;
  const SimulationResult res = simulate(sys, u, t, Vector(), so);
  std::mt19937_64 gen(spec.seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Index nk = static_cast<Index>(set.known().size());
  Matrix z = Matrix::Zero(N, nk);
  for (Index s = 0; s < nk; ++s) {
    const std::string& name = set.known()[static_cast<std::size_t>(s)];
    const Index yo = sys.output_index(name);
    const double b = set.known_bound()(s);
    for (Index k = 0; k < N; ++k) {
      if (yo >= 0) {
        double e = 0;
        if (spec.errors == Errors::uniform) e = b * uni(gen);
        if (spec.errors == Errors::extreme) e = uni(gen) < 0 ? -b : b;
        z(k, s) = res.y(k, yo) + e;
      } else {
        z(k, s) = u(k, sys.input_index(name));  // controls and known disturbances, exact
      }
    }
  }
  if (time) *time = t;
  return z;
}

}  // namespace fdi::arr::test

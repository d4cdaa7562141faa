// Hand-built designs for the runtime tests.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "fdi/runtime/design.h"

namespace fdi::runtime::test {

inline Matrix mat(std::size_t r, std::size_t c, std::vector<double> v) {
  Matrix m(r, c);
  m.data = std::move(v);
  return m;
}

// A design with the given signals (all "outputs") and faults, sample time ts, no generator yet.
inline Design empty_design(std::vector<std::string> signals, std::vector<std::string> faults, double ts) {
  Design d;
  d.model_name = "test";
  d.model_domain = "discrete";
  d.model_ts = ts;
  for (auto& s : signals) d.outputs.push_back({s, ""});
  d.faults = std::move(faults);
  d.sample_time = ts;
  return d;
}

// A 0-order generator r = sum_j D_j v_j.
inline ResidualGenerator static_generator(std::string name, std::vector<std::string> inputs,
                                          std::vector<double> D, std::vector<std::uint8_t> sig,
                                          double ts) {
  ResidualGenerator g;
  g.name = std::move(name);
  g.order = 0;
  g.ts = ts;
  const std::size_t m = inputs.size();
  g.inputs = std::move(inputs);
  g.A = Matrix(0, 0);
  g.B = Matrix(0, m);
  g.C = Matrix(1, 0);
  g.D = mat(1, m, std::move(D));
  g.signature = std::move(sig);
  return g;
}

// r_h = y_h (one static generator per signal), signatures = rows of `structure`, thresholds 0.5.
inline Design table_design(const std::vector<std::vector<std::uint8_t>>& structure,
                           std::vector<std::string> faults, double ts = 0.1) {
  std::vector<std::string> sig;
  for (std::size_t h = 0; h < structure.size(); ++h) sig.push_back("y" + std::to_string(h + 1));
  Design d = empty_design(sig, std::move(faults), ts);
  for (std::size_t h = 0; h < structure.size(); ++h) {
    auto g = static_generator("r" + std::to_string(h + 1), {sig[h]}, {1.0}, structure[h], ts);
    g.threshold = 0.5;
    d.generators.push_back(g);
  }
  return d;
}

}  // namespace fdi::runtime::test

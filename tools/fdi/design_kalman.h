// fdi design MODEL.toml --method kalman [--noise-from SCEN.toml] [--ts h] -o DESIGN.json [--json]
// (CONTRACTS section 11): the whitened steady-state Kalman innovation generator
// (fdi/synthesis/kalman_innovation.h) written as an ordinary residual generator of the design.
#pragma once

#include <string>

namespace fdi::cli {

struct KalmanDesignArgs {
  std::string model, out, noise_from;
  double ts = 0.0;
  bool as_json = false;
  bool other_options = false;  // an option of the nullspace/parity designs was given too
};

// True when the --method list names "kalman".
bool is_kalman_method(const std::string& method);

void run_kalman_design(const KalmanDesignArgs& a);

}  // namespace fdi::cli

// fdi design MODEL --method approximate: the approximate fault detection filter of
// fdi/synthesis/approximate_detection.h (Procedure AFD of Varga 2017), written as an ordinary
// residual generator of a design file; with --spec one filter per row of a structure matrix
// (fdi/synthesis/approximate_isolation.h, Procedure AFDI); CONTRACTS.md section 10.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace fdi::cli {

struct ApproximateDesignArgs {
  std::string model, out, faults, decouple, poles, freq;
  std::string discretization = "zoh";  // of --ts at export
  double sdeg = 0.0, ts = 0.0, prewarp = 0.0;
  long rdim = 0;                       // 0: all rows of the nullspace (the optimal gap)
  bool exclusive = false, as_json = false;
  // --spec: the rows of the structure matrix for the model's faults (design.cpp's reader); set:
  // one filter per row (AFDI). --attenuate-other: the off-row faults attenuated with w.
  std::function<std::vector<std::vector<int>>(const std::vector<std::string>&)> read_spec;
  bool attenuate_other = false;
  double gamma_level = 0.0;            // --gamma-level: ||Rw||_inf of each filter (0: unscaled)
};

void run_approximate_design(const ApproximateDesignArgs& a);

}  // namespace fdi::cli

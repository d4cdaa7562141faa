// Approximate fault detection and isolation bank (Procedure AFDI of Varga, "Solving Fault
// Diagnosis Problems", Springer 2017, sec. 5.5; afdisyn of FaultDetectionTools.jl): one
// approximate fault detection filter (approximate_detection.h) per row of a structure matrix S
// (rows: residuals, columns: faults). Row i detects the faults with S(i, j) = 1 and attenuates w
// with the best fault-to-noise gap; the other faults are
//   - decoupled exactly (treated as disturbances: `others` = "decoupled"), when the row has such a
//     solution; or
//   - attenuated together with w (`others` = "attenuated": the row's problem is solved with those
//     faults regrouped into w), when exact decoupling has no solution or `attenuate_other` is set.
//     The design is then suboptimal for the isolation problem (status solved_inaccurate,
//     `suboptimal`): the faults outside the row still reach the residual, with at most
//     gamma_other = ||[Rf_j, j not in row]||_inf; gap_combined = beta / ||[Rw Rf_other]||_inf is
//     the gap of the problem solved (its optimum gap_bound in the standard case).
// The generator's signature is the row (the weak structure of Rf for decoupled rows; the intended
// one for attenuated rows, whose off-row gains are hinf_max_off of the performance measures);
// beta, gamma_w, gap of each generator are measured against the original plant (performance.h:
// gamma_w over the plant's w only). Cost: one approximate design per row (two when the exact
// decoupling fails).
#pragma once

#include <string>
#include <vector>

#include "fdi/synthesis/approximate_detection.h"

namespace fdi {

struct ApproximateIsolationOptions {
  ApproximateOptions base;       // rdim, poles, freqs, regularization, tol, seed (detect/decouple ignored)
  bool attenuate_other = false;  // attenuate the off-row faults with w on every row
};

struct ApproximateIsolationRow {
  ApproximateResult result;      // the generator (signature = the row), measures against the plant
  std::string others;            // "decoupled" | "attenuated" | "none" (the row detects every fault)
  std::string decoupling_failure;  // why exact decoupling of the off-row faults failed (attenuated rows)
  double gamma_other = 0.0;      // ||[Rf_j, j not in row]||_inf (0 for decoupled rows up to rounding)
  double gap_combined = ApproximateResult::nan;  // beta / ||[Rw Rf_other]||_inf
};

struct ApproximateIsolationBank {
  Status status = Status::not_run;  // solved: every row usable; else the worst row's
  std::string message;              // the rows without a solution, and why
  std::vector<ApproximateIsolationRow> rows;
};

// std::invalid_argument: a plant without w, a row of the wrong length or detecting no fault.
ApproximateIsolationBank approximate_isolation_bank(const FaultPlant& fp, const std::vector<std::vector<int>>& S,
                                                    const ApproximateIsolationOptions& opt = {});

}  // namespace fdi

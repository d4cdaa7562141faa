// The parameter-estimation diagnosis file (TOML, format = "fdi-estimation/1"; CONTRACTS.md section 6,
// specified in full in docs/estimation_file.md): the sample time, the two forgetting factors, the
// faults (signals whose sensor or actuator bias is diagnosed), the estimation sets (discrete MISO
// ARMAX sets, continuous regression sets, or sets derived from others or from a model file by
// eliminating a signal), optional parity residuals, and the options of the diagnosis.
//
// Errors: every problem throws fdi::InputError "<file>: <key>: <problem>" (keys as written, with
// 1-based indices: sets[2].inputs[1].nb), " (line N)" where the TOML node has one; unknown keys are
// errors with a suggestion.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fdi/estimation/armax.h"
#include "fdi/estimation/regression.h"
#include "fdi/estimation/signature_table.h"
#include "fdi/estimation/square_root_rls.h"

namespace fdi::estimation {

enum class SetKind { armax, regression };
enum class Method { els, rls };  // rls: plain RLS on the a, b part (any C part ignored)

struct SetSpec {
  std::string name;
  SetKind kind = SetKind::armax;
  ArmaxStructure armax;              // kind armax (derived sets: the derived structure)
  RegressionStructure regression;    // kind regression
  std::string derived_from;          // "" or how the set was obtained, for reports
  std::vector<std::string> symptom_parameters;  // parameters that make u_h (default: a and b / all)
  std::optional<std::vector<int>> signature;    // override of the column D(., h) over the faults
  std::vector<std::string> used_signals;        // every signal the set reads (filled by the parser)
  const std::vector<std::string>& signals() const { return used_signals; }
  std::vector<std::string> parameter_names(Method m) const;
};

struct ResidualSpec {
  std::string name;
  std::string expression;  // signals, der(), constants and parameters of regression sets
};

struct SvfSpec {
  int order = 0;           // <= 0: highest derivative used + 1
  double bandwidth = 0.0;  // rad/s; <= 0: defaults::svf_bandwidth(ts)
};

struct DiagnosisOptions {
  double long_forgetting = 1.0;
  double short_forgetting = 0.99;
  Method method = Method::els;
  double threshold_factor = 0.0;  // <= 0: defaults::threshold_factor
  double large_factor = 0.0;      // <= 0: defaults::large_factor
  double relative_threshold = 0.0;  // thresholds never below this times |theta_long| (0: none)
  double warmup = 0.0;            // seconds from the first sample before symptoms count
  std::optional<double> long_until;  // seconds from the first sample: the long estimator freezes after
  bool decide_by_multiple = true; // candidates by F_m (the paper's figures) or by F
  double isolation_delay = 0.0;   // seconds a candidate set must persist before "isolated"
  RlsOptions rls;                 // forgetting set per estimator; prior, anti-windup, floor
};

class EstimationSpec {
 public:
  // The durations warmup, long_until and isolation_delay are counted in samples of ts at export:
  // at most this many samples, so that the count is an exact integer (isolation_delay = 1e300
  // was exported as -2^63 samples). Integers (na, nc, nb, delay, svf.order) are range-checked on
  // the 64-bit value read, never truncated.
  static constexpr double max_duration_samples = 1e12;

  static EstimationSpec load(const std::string& path);
  static EstimationSpec parse(std::string_view toml, const std::string& file_label,
                              const std::string& base_dir = ".");

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  double ts() const { return ts_; }
  const std::vector<FaultSignals>& faults() const { return faults_; }
  const std::vector<SetSpec>& sets() const { return sets_; }
  const std::vector<ResidualSpec>& residuals() const { return residuals_; }
  const Constants& constants() const { return constants_; }
  const SvfSpec& svf() const { return svf_; }
  const DiagnosisOptions& options() const { return options_; }
  DiagnosisOptions& options() { return options_; }

  // D(fault, set): from the signals each set uses, then the sets' `signature` overrides.
  SignatureTable signature_table() const;
  // Every signal a set or residual reads (order of first use).
  std::vector<std::string> signals() const;
  // The sets in `names` only (for comparisons such as Table 1 vs Table 2). Throws
  // std::invalid_argument for an unknown name.
  EstimationSpec with_sets(const std::vector<std::string>& names) const;

 private:
  friend class SpecParser;
  std::string name_, source_;
  double ts_ = 0.0;
  std::vector<FaultSignals> faults_;
  std::vector<SetSpec> sets_;
  std::vector<ResidualSpec> residuals_;
  Constants constants_;
  SvfSpec svf_;
  DiagnosisOptions options_;
};

}  // namespace fdi::estimation

// The engine side of the design file "fdi-design/1" (docs/design_file.md). The runtime owns the
// format: its document type (fdi::runtime::Design), parser, checks and writer. This layer is a
// typed converter between the engine's DesignSpec (StateSpace units, named signals) and that
// document, with the engine's work on the way out (discretization by fdi::c2d, unused inputs).
//
// A DesignSpec describes a diagnosis design independently of how it was synthesised: the plant
// model it was made for, the signals it reads (with units), the faults, the residual generators
//
//     r = Q(s) [y; u]                       (a StateSpace whose inputs are named y and u signals)
//
// each with its signature over the faults, its evaluation (|r|, a moving RMS, or the filter of
// Ho & Ossmann 2014 eq. 6) and threshold, the reconstruction observers (Tan & Habib: inputs [y; u], outputs
// the estimated faults), the decision (method, hold time, latch, isolation matrix and classes)
// and the provenance (tool version, time, command line, model checksum, solver status, norms).
//
// write_design() makes the file the runtime evaluates: continuous-time units are discretized at
// the chosen sample time with fdi::c2d (ZOH, exact for piecewise-constant inputs, or Tustin with
// optional prewarping) and the file records how ("discretization"); inputs whose columns of B and
// D are exactly zero are dropped (the runtime then needs fewer signals); every matrix is written as
// arrays of rows with numbers that read back bit for bit (the runtime's writer, to_json, from
// design_document()); the file is written to a temporary file in the same directory and renamed,
// so it appears whole or not at all.
//
// read_design() reads a file back (thresholds, replay, plot) with the runtime's parser
// (runtime::parse_design_document: the checks of the format, continuous-time units allowed) and
// converts the document to a spec (design_spec); a bad file throws fdi::InputError
// "<file>: <key>: <problem>" with the runtime's key and message, 0-based, e.g.
// "residual_generators[2].A[1][0]". Keys this version does not know are kept (extra_json: the
// compact text of an object of those keys) and written back (docs/design_file.md, Conventions).
//
// Error channels: an inconsistent DesignSpec given to write_design()/design_json() is API misuse
// (std::invalid_argument naming the field, e.g. "generators[1].signature: 3 bits for 2 faults");
// a discretization that fails (e.g. Tustin with a pole at 2/ts) throws fdi::NumericalError from
// fdi::c2d; an output file that cannot be written throws fdi::InputError naming the path.
// Cost: one c2d per continuous unit ((n+m)^3), then linear in the size of the file.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fdi/analysis/discretize.h"
#include "fdi/model/state_space.h"
#include "fdi/runtime/design.h"

namespace fdi {

class Model;

inline constexpr std::string_view kDesignFormat = "fdi-design/1";

// How a residual r becomes the value J compared with the threshold (docs/design_file.md,
// "evaluation"); |r| is the Euclidean norm for a vector residual. The runtime's enumeration, so
// that the engine and the runtime number the kinds alike.
using EvaluationKind = runtime::EvaluationKind;

struct ResidualEvaluation {
  EvaluationKind kind = EvaluationKind::abs;
  double alpha = 1.0;      // filter: weight of the instantaneous |r|       (>= 0)
  double beta = 0.0;       // filter: weight of the past |r|                (>= 0)
  double gamma = 0.0;      // filter: pole, 1/s                              (>= 0)
  std::size_t window = 1;  // rms, chi2, glr: samples                        (>= 1)
  double nu = 1.0;         // cusum: mean change in standard deviations of r (> 0)
  // glr of a fault signature (runtime::Evaluation; empty profile: the GLR of a mean change): the
  // whitened residual's response g_k (row k, window x outputs) to a unit step / ramp (f = t - t0,
  // seconds) of `fault` from sample 0 (fdi/evaluation/glr_profile.h computes it).
  Matrix profile{};
  std::string fault{};  // a fault of DesignSpec::faults
  std::string shape{};  // "step" or "ramp"

  static ResidualEvaluation absolute() { return {}; }
  static ResidualEvaluation moving_rms(std::size_t window_samples) {
    ResidualEvaluation e;
    e.kind = EvaluationKind::rms;
    e.window = window_samples;
    return e;
  }
  static ResidualEvaluation chi_square(std::size_t window_samples) {
    ResidualEvaluation e;
    e.kind = EvaluationKind::chi2;
    e.window = window_samples;
    return e;
  }
  static ResidualEvaluation cusum(double nu) {
    ResidualEvaluation e;
    e.kind = EvaluationKind::cusum;
    e.nu = nu;
    return e;
  }
  static ResidualEvaluation glr(std::size_t window_samples) {
    ResidualEvaluation e;
    e.kind = EvaluationKind::glr;
    e.window = window_samples;
    return e;
  }
  // The GLR of a fault signature over profile.rows() samples.
  static ResidualEvaluation glr_signature(Matrix g, std::string fault_name, std::string shape_name) {
    ResidualEvaluation e = glr(static_cast<std::size_t>(g.rows()));
    e.profile = std::move(g);
    e.fault = std::move(fault_name);
    e.shape = std::move(shape_name);
    return e;
  }
  static ResidualEvaluation filter(double alpha, double beta, double gamma) {
    ResidualEvaluation e;
    e.kind = EvaluationKind::filter;
    e.alpha = alpha;
    e.beta = beta;
    e.gamma = gamma;
    return e;
  }
  bool operator==(const ResidualEvaluation& o) const {
    return kind == o.kind && alpha == o.alpha && beta == o.beta && gamma == o.gamma && window == o.window &&
           nu == o.nu && fault == o.fault && shape == o.shape && profile.rows() == o.profile.rows() &&
           profile.cols() == o.profile.cols() && profile == o.profile;
  }
};

// The plant model a design was made for.
struct DesignModelInfo {
  std::string name;
  Domain domain = Domain::continuous;
  double ts = 0.0;      // the model's sample time; 0 in continuous time
  std::string file;     // the model file (as given on the command line)
  std::string sha256;   // SHA-256 of its bytes, 64 hex digits
  bool operator==(const DesignModelInfo&) const = default;
};
// name, domain, ts, file (Model::source()) and sha256 of a loaded model.
DesignModelInfo model_info(const Model& model);

struct ResidualGeneratorSpec {
  std::string name;                   // unique among generators and observers
  std::vector<int> signature;         // one 0/1 per fault of DesignSpec::faults
  // The generator: inputs named after signals of DesignSpec::outputs / controls (groups "y",
  // "u"), outputs the residual (p >= 1). Continuous or discrete; a descriptor system must be
  // proper (standardize()).
  StateSpace system;
  ResidualEvaluation evaluation;
  std::optional<double> threshold;         // none: the residual never fires (before thresholds)
  std::optional<double> gamma_robustness;  // informational (e.g. worst-case gain over the box)
  std::map<std::string, double> norms;     // informational, e.g. {"hinf_f": x}; NaN written null
  std::string extra_json;                  // unknown keys of a file read back (a JSON object)
  // Set: the generator is written as rows [row_first, row_first + outputs) of
  // DesignSpec::shared_realizations[*realization] (docs/design_file.md, "shared_realizations")
  // instead of its own matrices; `system` is still the generator (read back: those rows of the
  // shared realization), so everything offline works on it as on any other.
  std::optional<std::size_t> realization;
  std::size_t row_first = 0;
};

// One realization shared by several generators (e.g. the bank's global minimal realization,
// fdi/synthesis/bank_realization.h): inputs named y / u signals, outputs the rows of its
// generators in order.
struct SharedRealizationSpec {
  std::string name;
  StateSpace system;
};

// Sensor-fault reconstruction observer (Tan & Habib, c. 2004): fhat = O(s) [y; u].
struct ObserverSpec {
  std::string name;
  StateSpace system;                // inputs named y / u signals; output j estimates faults[j]
  std::vector<std::string> faults;  // the fault of each output; empty: the output names
  ResidualEvaluation evaluation;    // of each |fhat_j| on its own
  // Empty (no decision rows), one value for every output, or one per output.
  std::vector<double> thresholds;
  std::optional<double> gamma;          // informational: the achieved L2 gain xi -> e_f
  std::map<std::string, double> norms;  // informational
  std::string extra_json;
};

enum class DecisionMethod { exact, hamming };

struct DecisionSpec {
  DecisionMethod method = DecisionMethod::exact;
  double hold_time = 0.0;        // seconds a bit stays set after J drops below its threshold
  bool latch = false;            // bits stay set until reset
  double isolation_delay = 0.0;  // seconds a candidate set must persist to be isolated
  // Informational: [i][j] = 1 when fault i can be taken for fault j (CONTRACTS fdi select);
  // empty or faults x faults.
  std::vector<std::vector<int>> isolation_matrix;
  std::vector<std::vector<std::string>> isolability_classes;  // names among the faults
  bool operator==(const DecisionSpec&) const = default;
};

struct SolverInfo {
  std::string name;     // e.g. "sdp_barrier (Ipopt)"
  std::string status;   // fdi::to_string(Status), e.g. "solved"
  std::string message;
  std::optional<double> gamma;
  std::optional<long> iterations;
  bool operator==(const SolverInfo&) const = default;
};

struct Provenance {
  std::string tool = "fdi";
  std::string version;   // empty: FDI_VERSION when written
  std::string created;   // ISO-8601 UTC; empty: the time of writing
  std::string command;   // the command line that produced the design
  std::optional<SolverInfo> solver;
  std::map<std::string, double> norms;  // achieved norms of the design as a whole
  std::vector<std::string> notes;
  std::string extra_json;
  bool operator==(const Provenance&) const = default;
};

// How the units of a written design were discretized (the file's "discretization").
struct DiscretizationRecord {
  std::string method = "none";     // "zoh", "tustin", "none" (designed in discrete time)
  std::optional<double> prewarp;   // rad/s, Tustin
  std::optional<double> from_ts;   // discrete units resampled from this sample time
  bool operator==(const DiscretizationRecord&) const = default;
};

struct DesignSpec {
  DesignModelInfo model;
  // The plant's measured outputs and control inputs the units may read, with units. Both empty:
  // the units' inputs in order of first appearance, group "u" as controls, the others outputs.
  Signals outputs, controls;
  std::vector<std::string> faults;
  std::vector<ResidualGeneratorSpec> generators;
  std::vector<SharedRealizationSpec> shared_realizations;  // referred to by generators (realization)
  std::vector<ObserverSpec> observers;
  DecisionSpec decision;
  Provenance provenance;
  // Of a design read back (write_design() sets them in what it writes): the runtime's sample
  // time (0: not yet discretized) and how the units were discretized.
  double sample_time = 0.0;
  DiscretizationRecord discretization;
  // The runtime's own sections of a design read back, written back as read (runtime::Design).
  std::optional<runtime::EstimationDesign> estimation;
  std::optional<runtime::ArrDesign> arr;
  std::string extra_json;  // unknown top-level keys
};

struct ExportOptions {
  // Sample time of the runtime [s]. <= 0: the spec's sample_time, else the common sample time of
  // its discrete units; required (> 0) when some unit is continuous.
  double ts = 0.0;
  DiscretizeOptions discretization;  // ZOH (default) or Tustin, prewarp [rad/s]
  // A discrete unit at another sample time: an error, or (true) resampled by d2c then c2d with
  // the same method (recorded as from_ts).
  bool resample = false;
  // Drop inputs whose columns of B and D are exactly zero (decided before discretization), and
  // write only the signals some unit reads.
  bool drop_unused_inputs = true;
};

// Checks a spec (names, sizes, 0/1 signatures, finiteness, signals); std::invalid_argument
// naming the field.
void validate_design(const DesignSpec& spec);

// The design as it will be written: every unit discrete at one sample time, sample_time and
// discretization set, unused inputs dropped (options), signals completed with the units' inputs.
DesignSpec discretize_design(const DesignSpec& spec, const ExportOptions& options = {});

// The runtime's document of the design as it will be written (discretize_design() first).
// Provenance tool/version/created are filled in if empty.
runtime::Design design_document(const DesignSpec& spec, const ExportOptions& options = {});

// The file text: runtime::to_json(design_document(spec, options)).
std::string design_json(const DesignSpec& spec, const ExportOptions& options = {});

// design_json() written atomically to `path` (temporary file in the same directory + rename).
void write_design(const DesignSpec& spec, const std::string& path, const ExportOptions& options = {});

// A document as a spec: units as StateSpace (a discrete unit without ts at the document's
// sample_time), inputs with their group ("y" outputs, "u" controls) and unit from the signals,
// outputs named after the generator (name, or name[k] for a vector residual) or the observer's
// faults. The inverse of design_document() on a discretized spec.
DesignSpec design_spec(const runtime::Design& doc);

// Reading back. `file_label` names the text in messages.
DesignSpec parse_design_json(std::string_view text, const std::string& file_label);
DesignSpec read_design(const std::string& path);

// Writes `text` to `path` atomically (temporary file in the same directory, then rename);
// fdi::InputError naming the path when the directory does not exist or cannot be written.
void write_text_atomic(const std::string& path, std::string_view text);

// The row names of the decision as the runtime numbers them: the generators, then each observer
// output as "<observer>.<fault>".
std::vector<std::string> decision_row_names(const DesignSpec& spec);

}  // namespace fdi

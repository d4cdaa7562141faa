// The content of a design file "fdi-design/1" (docs/design_file.md), as a plain value type.
//
// The runtime owns this format: the design engine's export writes it, the runtime reads it
// (load_design.h), checks it (validate) and evaluates it (evaluator.h) through the flat C view
// of compiled_design.h; write_design.h writes it (the one writer of the format: the engine's
// export fills a Design and calls it). Matrices are row-major. Informational parts (provenance,
// norms, isolation matrix, gamma) are typed; keys this version does not know are kept as the
// compact JSON text of an object ("extra_json", per object that has them) and written back
// after the known keys (docs/design_file.md, "Unknown keys").
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fdi/error/input_error.h"
#include "fdi/runtime/arr_design.h"
#include "fdi/runtime/estimation_design.h"

namespace fdi::runtime {

// A design that cannot be used: the project's one input-error type (fdi/error/input_error.h),
// DesignError(file, key, problem): `file()` the design file (empty for a text or a description),
// `key()` the key path ("residual_generators[2].A[1][3]"), `problem()` what is wrong; what() is
// "<file>: <key>: <problem>", an empty file or key left out ("<key>: <problem>").
using DesignError = fdi::InputError;

// Row-major dense matrix; element (i, j) is data[i * cols + j].
struct Matrix {
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;
  Matrix() = default;
  Matrix(std::size_t r, std::size_t c, double v = 0.0) : rows(r), cols(c), data(r * c, v) {}
  double& operator()(std::size_t i, std::size_t j) { return data[i * cols + j]; }
  double operator()(std::size_t i, std::size_t j) const { return data[i * cols + j]; }
  bool operator==(const Matrix&) const = default;
};

struct Signal {
  std::string name;
  std::string unit;
  bool operator==(const Signal&) const = default;
};

// The engine's fdi::EvaluationKind is this type (export/design_file.h).
enum class EvaluationKind {
  abs,     // J = |r|
  rms,     // J = sqrt(mean of |r|^2 over the last `window` samples)
  filter,  // Ho & Ossmann 2014 eq. 6: xi' = -gamma xi + beta |r|, J = xi + alpha |r| (exact ZOH at ts)
  chi2,    // J = sum of |r|^2 over the last `window` samples (chi-square with window * p degrees of
           // freedom for a whitened residual, e.g. the Kalman innovation; fewer samples at the start)
  cusum,   // two-sided CUSUM of each entry r_i for a mean change of `nu`: g+ = max(0, g+ + r_i - nu/2),
           // g- = max(0, g- - r_i - nu/2), J = max over entries of g+ and g-; every g restarts at 0
           // after a sample with J > threshold (Basseville & Nikiforov 1993, section 2.2)
  glr,     // window-limited GLR of an unknown mean change: J = max over L = 1 .. `window` of
           // |sum of the last L residuals|^2 / L (chi-square with p degrees of freedom for each L);
           // with a `profile` g_0 .. g_{W-1} (Evaluation), the GLR of that fault signature of unknown
           // size: J = max over onsets k0 in the window of (sum_i g_{i-k0}' r_i)^2 / sum_i |g_{i-k0}|^2
           // (chi-square with 1 degree of freedom for each onset; Willsky & Jones 1976)
};

// Informational norms by name, in the order written; a NaN is written null.
using Norms = std::vector<std::pair<std::string, double>>;

// The longest evaluation window (samples): the window is held in the caller's workspace (8 bytes
// per residual entry and sample) and a GLR step costs O(window) per entry, so a design asking for
// more (a typing slip of 1e9: an 8 GB workspace per entry) is refused by validate().
inline constexpr std::size_t kMaxEvaluationWindow = 1000000;  // = FDI_MAX_EVALUATION_WINDOW (fdi_runtime.h)

// How a residual becomes the value J compared with the threshold.
struct Evaluation {
  EvaluationKind kind = EvaluationKind::abs;
  double alpha = 1.0, beta = 0.0, gamma = 0.0;  // filter: J = xi + alpha|r|, xi' = -gamma xi + beta|r|
  std::size_t window = 1;                       // rms, chi2, glr: samples, 1 .. kMaxEvaluationWindow
  double nu = 1.0;                              // cusum: the mean change, in standard deviations of r
  // glr of a fault signature (generators only; empty profile: the GLR of a mean change): the
  // whitened residual's response g_k (row k, window x p) to a unit step / ramp (f = t - t0, s) of
  // `fault` starting at sample 0, computed offline by the engine at the design's sample time.
  Matrix profile{};
  std::string fault{};  // a name of Design::faults
  std::string shape{};  // "step" or "ramp"
  bool operator==(const Evaluation&) const = default;
};

// One realization shared by several residual generators (docs/design_file.md,
// "shared_realizations"): x[k+1] = A x + B v, [r_1; ...; r_N] = C x + D v, e.g. the global minimal
// realization of a bank (order 6 for a bank whose generators' orders sum to 32). Each generator
// that refers to it is a consecutive block of its output rows.
struct SharedRealization {
  std::string name;
  std::size_t order = 0;                // n
  std::vector<std::string> inputs;      // signal names, mapped to the columns of B and D
  std::string domain = "discrete";
  std::optional<double> ts;
  Matrix A, B, C, D;                    // n x n, n x m, p x n, p x m (p: the rows of its generators)
  std::string extra_json;               // unknown keys
  std::size_t outputs() const { return C.rows; }
  bool operator==(const SharedRealization&) const = default;
};

struct ResidualGenerator {
  std::string name;
  std::vector<std::uint8_t> signature;  // one 0/1 per fault of Design::faults
  // Set: the residual is rows [row_first, row_first + row_count) of
  // Design::shared_realizations[*realization]; then order is 0 and inputs, A, B, C, D are empty
  // (the realization reads the signals), domain and ts are the realization's.
  std::optional<std::size_t> realization;
  std::size_t row_first = 0, row_count = 0;
  std::size_t order = 0;                // n
  std::vector<std::string> inputs;      // signal names, mapped to the columns of B and D
  std::string domain = "discrete";      // the runtime evaluates "discrete" only
  std::optional<double> ts;
  Matrix A, B, C, D;                    // n x n, n x m, p x n, p x m
  Evaluation evaluation;
  std::optional<double> threshold;
  std::optional<double> gamma_robustness;  // informational
  Norms norms;                             // informational ("norms"; empty: left out)
  std::string extra_json;                  // unknown keys (a JSON object's text, or empty)
  std::size_t outputs() const { return realization ? row_count : C.rows; }
  bool operator==(const ResidualGenerator&) const = default;
};

// Sensor-fault reconstruction observer (Tan & Habib, c. 2004): xhat[k+1] = A xhat + B v, fhat = C xhat + D v.
struct Observer {
  std::string name;
  std::string kind = "reconstruction";
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;     // the fault each row of fhat estimates (in Design::faults)
  std::string domain = "discrete";
  std::optional<double> ts;
  Matrix A, B, C, D;
  Evaluation evaluation;                // of |fhat_j|, each output on its own (default: abs)
  std::vector<double> thresholds;       // empty (none), or one per output
  bool one_threshold = false;           // the file gave one number for every output
  std::optional<double> gamma;          // informational: the achieved L2 gain
  Norms norms;                          // informational
  std::string extra_json;               // unknown keys
  std::size_t order() const { return A.rows; }
  bool operator==(const Observer&) const = default;
};

enum class DecisionMethod { exact, hamming };

struct Decision {
  DecisionMethod method = DecisionMethod::exact;
  double hold_time = 0.0;        // seconds a bit stays set after J drops below the threshold
  bool latch = false;            // bits stay set until reset
  double isolation_delay = 0.0;  // seconds a candidate set must persist before it is isolated
  std::vector<std::vector<std::uint8_t>> isolation_matrix;    // informational, faults x faults
  std::vector<std::vector<std::string>> isolability_classes;  // informational
  bool operator==(const Decision&) const = default;
};

struct Discretization {
  std::string method = "none";   // "zoh", "tustin", "none" (designed in discrete time)
  std::optional<double> prewarp; // rad/s, Tustin only
  std::optional<double> from_ts; // a discrete design resampled from this ts
  bool operator==(const Discretization&) const = default;
};

struct SolverRecord {
  std::string name, status, message;  // empty name / message: left out
  std::optional<double> gamma;
  std::optional<long> iterations;
  std::string extra_json;  // unknown keys of provenance.solver, kept (see Provenance)
  bool operator==(const SolverRecord&) const = default;
};

// Where a design comes from (informational). Empty strings are left out.
struct Provenance {
  std::string tool, version, created, model_file, model_sha256, command;
  std::optional<SolverRecord> solver;
  Norms norms;                     // achieved norms of the design as a whole
  std::vector<std::string> notes;
  std::string extra_json;          // unknown keys
  bool operator==(const Provenance&) const = default;
};

// Provenance's text keys and their members, in the order the writer puts them (one table for the
// parser and the writer).
inline constexpr std::pair<const char*, std::string Provenance::*> kProvenanceTextKeys[] = {
    {"tool", &Provenance::tool},          {"version", &Provenance::version},
    {"created", &Provenance::created},    {"model_file", &Provenance::model_file},
    {"model_sha256", &Provenance::model_sha256}, {"command", &Provenance::command}};

struct Design {
  std::string format = "fdi-design/1";
  std::optional<Provenance> provenance;
  std::string model_name;
  std::string model_domain = "continuous";
  std::optional<double> model_ts;
  std::string model_file, model_sha256;  // informational; empty: left out
  std::vector<Signal> outputs;   // the plant's measured outputs a generator may read
  std::vector<Signal> controls;  // the plant's control inputs a generator may read
  std::vector<std::string> faults;
  std::optional<double> sample_time;
  Discretization discretization;
  std::vector<ResidualGenerator> generators;
  std::vector<SharedRealization> shared_realizations;  // empty: every generator has its own
  std::vector<Observer> observers;
  Decision decision;
  // The runtime's own sections, typed (estimation_design.h, arr_design.h; run by estimator.h and
  // arr_unit.h); null: the document has none (then a key of that name kept in extra_json is
  // written back as read).
  std::optional<EstimationDesign> estimation;
  std::optional<ArrDesign> arr;
  // When not empty, the document's provenance as given (an object's JSON text, written as is by
  // to_json instead of `provenance`): a tool's own record (fdi arr --export). The readers leave it
  // empty (they fill `provenance`).
  std::string provenance_raw_json;
  std::string extra_json;        // unknown top-level keys (e.g. "selection"; "estimation", "arr" when not typed)

  // The sample layout of the runtime: outputs, then controls.
  std::vector<std::string> signal_names() const;
  bool operator==(const Design&) const = default;
};

// Checks everything the runtime needs (dimensions, names, finiteness, 0/1 signatures of the
// right length, sample time > 0, discrete generators at that sample time, evaluation
// parameters); throws DesignError naming the key. `file` only prefixes the message.
void validate(const Design& d, const std::string& file = {});

// The checks of the format alone, without the runtime's own requirements: what the design
// engine's reader (fdi::read_design) needs, which also reads continuous-time units (ts null) and
// designs without a sample time. Names, sizes, 0/1 bits, finiteness, evaluation parameters,
// thresholds, the units' sample times against sample_time, the decision, the typed sections
// (validate of estimator.h / arr_unit.h). validate() makes them too.
void check_document(const Design& d, const std::string& file = {});

}  // namespace fdi::runtime

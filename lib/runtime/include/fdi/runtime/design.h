// The content of a design file "fdi-design/1" (docs/design_file.md), as a plain value type.
//
// The runtime owns this format: the design engine's export writes it, the runtime reads it
// (load_design.h), checks it (validate) and evaluates it (evaluator.h) through the flat C view
// of compiled_design.h. Matrices are row-major. Informational parts (provenance, norms,
// isolation matrix) are kept as compact JSON text so that to_json() writes them back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fdi::runtime {

// A design that cannot be used: `key()` is the key path ("residual_generators[2].A[1][3]"),
// `problem()` what is wrong; what() is "<key>: <problem>" (or "<file>: <key>: <problem>").
class DesignError : public std::runtime_error {
 public:
  DesignError(std::string key, std::string problem, std::string file = {})
      : std::runtime_error(format(file, key, problem)),
        key_(std::move(key)), problem_(std::move(problem)), file_(std::move(file)) {}
  const std::string& key() const noexcept { return key_; }
  const std::string& problem() const noexcept { return problem_; }
  const std::string& file() const noexcept { return file_; }

 private:
  static std::string format(const std::string& f, const std::string& k, const std::string& p) {
    std::string s = f.empty() ? std::string() : f + ": ";
    if (!k.empty()) s += k + ": ";
    return s + p;
  }
  std::string key_, problem_, file_;
};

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

enum class EvaluationKind { abs, filter, rms };

// How a residual becomes the value J compared with the threshold.
struct Evaluation {
  EvaluationKind kind = EvaluationKind::abs;
  double alpha = 1.0, beta = 0.0, gamma = 0.0;  // filter: J = xi + alpha|r|, xi' = -gamma xi + beta|r|
  std::size_t window = 1;                       // rms: samples
  bool operator==(const Evaluation&) const = default;
};

struct ResidualGenerator {
  std::string name;
  std::vector<std::uint8_t> signature;  // one 0/1 per fault of Design::faults
  std::size_t order = 0;                // n
  std::vector<std::string> inputs;      // signal names, mapped to the columns of B and D
  std::string domain = "discrete";      // the runtime evaluates "discrete" only
  std::optional<double> ts;
  Matrix A, B, C, D;                    // n x n, n x m, p x n, p x m
  Evaluation evaluation;
  std::optional<double> threshold;
  std::optional<double> gamma_robustness;  // informational
  std::string norms_json;                  // informational: the "norms" object, or empty
  std::size_t outputs() const { return C.rows; }
  bool operator==(const ResidualGenerator&) const = default;
};

// Sensor-fault reconstruction observer (seed 004): xhat[k+1] = A xhat + B v, fhat = C xhat + D v.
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
  std::size_t order() const { return A.rows; }
  bool operator==(const Observer&) const = default;
};

enum class DecisionMethod { exact, hamming };

struct Decision {
  DecisionMethod method = DecisionMethod::exact;
  double hold_time = 0.0;        // seconds a bit stays set after J drops below the threshold
  bool latch = false;            // bits stay set until reset
  double isolation_delay = 0.0;  // seconds a candidate set must persist before it is isolated
  std::string isolation_matrix_json;                   // informational
  std::vector<std::vector<std::string>> isolability_classes;  // informational
  bool operator==(const Decision&) const = default;
};

struct Discretization {
  std::string method = "none";   // "zoh", "tustin", "none" (designed in discrete time)
  std::optional<double> prewarp; // rad/s, Tustin only
  std::optional<double> from_ts; // a discrete design resampled from this ts
  bool operator==(const Discretization&) const = default;
};

struct Design {
  std::string format = "fdi-design/1";
  std::string provenance_json;   // the "provenance" object as compact JSON, or empty
  std::string model_name;
  std::string model_domain = "continuous";
  std::optional<double> model_ts;
  std::vector<Signal> outputs;   // the plant's measured outputs a generator may read
  std::vector<Signal> controls;  // the plant's control inputs a generator may read
  std::vector<std::string> faults;
  std::optional<double> sample_time;
  Discretization discretization;
  std::vector<ResidualGenerator> generators;
  std::vector<Observer> observers;
  Decision decision;

  // The sample layout of the runtime: outputs, then controls.
  std::vector<std::string> signal_names() const;
  bool operator==(const Design&) const = default;
};

// Checks everything the runtime needs (dimensions, names, finiteness, 0/1 signatures of the
// right length, sample time > 0, discrete generators at that sample time, evaluation
// parameters); throws DesignError naming the key. `file` only prefixes the message.
void validate(const Design& d, const std::string& file = {});

}  // namespace fdi::runtime

// The model file (TOML, format = "fdi-model/1", CONTRACTS.md section 1) and the parametric
// plant it defines:
//
//     E x' = A x + Bu u + Bd d + Bw w + Bf f        (x[k+1] in discrete time)
//        y = C x + Du u + Dd d + Dw w + Df f
//
// with entries that are expressions (expression.h) of the parameters (parameters.h). A file is
// parsed and checked once; evaluate() then gives the StateSpace at any point of the
// uncertainty box by running the compiled expressions only (no TOML, no strings): the
// evaluate(values, ModelMatrices&) form allocates nothing once its output is sized, the
// StateSpace form allocates only its result. A Model is immutable after parsing; evaluate() is
// const and may run in several threads at once.
//
// Signals: states in group "x", outputs in group "y", inputs ordered u, then d, then w, then f
// (groups "u", "d", "w", "f"), units from [units]. Absent matrices are zero, an absent E is
// the identity (a standard system; a given E makes a descriptor system unless it is I).
//
// Errors: every problem of a file throws fdi::InputError "<file>: <key>: <problem>", with
// " (line N)" at the end of the problem where the TOML node has a source line. Keys are
// written as in the file, with 1-BASED indices in brackets:
//     matrices.A[2][1]   row 2, column 1 of A           matrices.A[2]   row 2 of A
//     inputs.f[3]        the third name of inputs.f     faults[2].sensor  the second [[faults]]
//     parameters.mc.min  a field of an uncertain parameter
// A TOML syntax error has an empty key; its problem gives the line and column.
//
// Beyond CONTRACTS.md, a file may use (each optional):
// - `name` may be omitted (default: the file name without directory and extension);
//   `domain` may be omitted (default "continuous"); a top-level `description` string.
// - Unknown keys are an ERROR, not ignored (a misspelt `paramters` would otherwise silently
//   drop every parameter); the message suggests the closest known key.
// - `ts` with domain = "continuous" is an error (most likely a forgotten domain = "discrete").
// - Parameters: `name = { value = 2.5, unit = "V" }` (known; value may be an expression),
//   `name = { nominal = x, min = a, max = b, unit = "kg" }` (uncertain). A unit may be given
//   there or in [units] (both: they must agree).
// - [units] may name parameters as well as signals.
// - [measurement_bounds] values may be expressions of the parameters (evaluated once, at the
//   nominal point), e.g. "2*pi/5000"; a bound must be >= 0 (0: an exact measurement).
// - [[faults]] entries may carry a `description` string.
// - Expressions: the functions and comparisons listed in expression.h (more than CONTRACTS'
//   sqrt exp log sin cos tan abs).
// Names of signals and parameters must be identifiers (letter or '_', then letters, digits,
// '_'), distinct across states, outputs, inputs and parameters (later layers mix them in
// expressions, logs and scenario files).
//
// Transfer-function models (CONTRACTS.md section 9): a `[transfer]` table gives each input group
// as a rational matrix (rows = outputs, columns = the group's inputs) of expressions in s
// (continuous) or z (discrete) and the parameters, instead of `states` and `[matrices]`; a group
// absent there is zero. [[faults]] work as for matrices (sensor: the entry 1 on the output;
// actuator: the column of transfer.u), or the faults come from transfer.f. evaluate() realizes
// the matrix at the point, exactly and as one system (transfer_function.h: E = I when every
// entry is proper, a nilpotent E block for a polynomial part), NOT minimally: the states are
// x1.. of that realization; fdi/analysis/minimal_descriptor_realization.h reduces it. The
// parameter called like the variable (s or z) is an error; an entry where the variable enters a
// function, or that divides by zero, is an error at the nominal point (InputError naming
// transfer.<group>[i][j]) and a NumericalError elsewhere. matrix() and the ModelMatrices form of
// evaluate() have no fixed matrices for such a model: they throw InputError(file, "transfer", ...)
// (a command that needs [matrices], e.g. ARRs, says so).
//
// Evaluation at a point where an entry (or a derived parameter) is NaN or Inf throws
// fdi::NumericalError naming the entry and the point: a numerical outcome of that point. At the
// nominal point the same is a bad file, found by parse() as an InputError.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fdi/core/types.h"
#include "fdi/model/expression_matrix.h"
#include "fdi/model/parameters.h"
#include "fdi/model/state_space.h"
#include "fdi/model/transfer_function.h"

namespace fdi {

// How the columns of one fault enter the model.
struct FaultDefinition {
  enum class Kind {
    matrix,    // columns of matrices.Bf / matrices.Df
    sensor,    // additive on an output: Df column = unit vector, Bf column = 0
    actuator,  // additive on a control input: Bf column = Bu column, Df column = Du column
  };
  std::string name;
  Kind kind = Kind::matrix;
  std::string target;  // the output (sensor) or control input (actuator); "" for matrix
  std::string description;
};

// The evaluated matrices of a model, reused across evaluations (no allocation once sized).
// B = [Bu Bd Bw Bf], D = [Du Dd Dw Df]; E is the identity for a standard system.
struct ModelMatrices {
  Vector parameters;  // all parameter values (ParameterSet order)
  Matrix A, E, B, C, D;
};

class Model {
 public:
  // Reads and parses a model file. Throws InputError (also when the file cannot be read).
  static Model load(const std::string& path);
  // Parses model text; `file_label` names it in messages and in source().
  static Model parse(std::string_view toml, const std::string& file_label);

  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  // Provenance: the path given to load() (or the label given to parse()), and the SHA-256 of
  // the file bytes as 64 hexadecimal digits.
  const std::string& source() const { return source_; }
  const std::string& sha256() const { return sha256_; }

  Domain domain() const { return ts_ > 0.0 ? Domain::discrete : Domain::continuous; }
  double ts() const { return ts_; }  // 0 for continuous time
  // True if the file gives E.
  bool has_descriptor() const { return given_[1]; }
  // True if the file gives the plant as [transfer] (see above).
  bool is_transfer() const { return transfer_; }
  // An entry of [transfer]: output i, input k (u, d, w, f order, input_names()); an expression
  // of the parameters and of the variable in slot parameters().size(). Its file key
  // ("transfer.u[2][1]", "faults[1].sensor" for a fault column from [[faults]]).
  const Expression& transfer_entry(Index i, Index k) const;
  const std::string& transfer_key(Index i, Index k) const;
  // "s" or "z".
  std::string_view transfer_variable() const { return ts_ > 0.0 ? "z" : "s"; }
  // The entries as fractions at the uncertain values (column-major, outputs x inputs). Throws
  // fdi::NumericalError naming the entry and the point on a problem there.
  std::vector<RationalFunction> transfer_at(const Vector& uncertain_values) const;

  const std::vector<std::string>& states() const { return states_; }
  const std::vector<std::string>& outputs() const { return outputs_; }
  // Inputs of a group "u", "d", "w" or "f" (std::invalid_argument for another group).
  const std::vector<std::string>& inputs(std::string_view group) const;
  // All inputs: u, then d, then w, then f.
  std::vector<std::string> input_names() const;
  // The unit of a signal or parameter ("" if none is given).
  std::string unit(std::string_view name) const;
  const std::map<std::string, std::string, std::less<>>& units() const { return units_; }
  // [measurement_bounds]: the largest absolute measurement error of an output, if given.
  std::optional<double> measurement_bound(std::string_view output) const;
  const std::map<std::string, double, std::less<>>& measurement_bounds() const { return bounds_; }
  // One definition per fault, in the order of inputs.f.
  const std::vector<FaultDefinition>& faults() const { return faults_; }

  const ParameterSet& parameters() const { return parameters_; }
  // A matrix as expressions of the parameter values, by name: A, E, Bu, Bd, Bw, Bf, C, Du, Dd,
  // Dw, Df (absent ones as zeros, E as the identity; Bf/Df filled in from [[faults]]).
  // Throws std::invalid_argument for another name.
  const ExpressionMatrix& matrix(std::string_view name) const;
  // True if the file gives that matrix.
  bool given(std::string_view name) const;

  // The plant at the nominal point.
  StateSpace evaluate() const;
  // The plant for the uncertain parameter values (parameters().uncertain_names() order).
  // Throws std::invalid_argument for a wrong size, fdi::NumericalError for a NaN/Inf entry.
  StateSpace evaluate(const Vector& uncertain_values) const;
  // The matrices only, into `out`: no allocation after the first call with the same `out`.
  // InputError for a transfer-function model (see above).
  void evaluate(const Vector& uncertain_values, ModelMatrices& out) const;

  static constexpr int kMatrices = 11;  // A E Bu Bd Bw Bf C Du Dd Dw Df

 private:
  friend class ModelParser;

  // One entry of an evaluated matrix that depends on the parameters.
  struct Entry {
    Index row, col;            // in the evaluated (stacked) matrix
    int matrix;                // the file's matrix, for messages
    Index file_row, file_col;  // 0-based position there
    Expression expression;
  };
  // A target matrix: its constant part, plus the entries to compute.
  struct Plan {
    Matrix base;
    std::vector<Entry> entries;
  };
  void evaluate_plan(const Plan& plan, const Vector& p, const Vector& uncertain, Matrix& out) const;
  [[noreturn]] void throw_no_matrices() const;

  std::string name_, description_, source_, sha256_;
  double ts_ = 0.0;
  std::vector<std::string> states_, outputs_;
  std::vector<std::string> inputs_[4];  // u d w f
  std::map<std::string, std::string, std::less<>> units_;
  std::map<std::string, double, std::less<>> bounds_;
  std::vector<FaultDefinition> faults_;
  ParameterSet parameters_;
  ExpressionMatrix matrices_[kMatrices];
  bool given_[kMatrices] = {};
  Plan plans_[5];  // A E B C D
  Signals state_signals_, input_signals_, output_signals_;
  bool transfer_ = false;
  std::vector<Expression> transfer_entries_;  // outputs x inputs, column-major
  std::vector<std::string> transfer_keys_;
};

}  // namespace fdi

// A linear time-invariant system in (descriptor) state-space form with named, grouped signals:
//
//     E x' = A x + B u,   y = C x + D u          (continuous time, x' = dx/dt)
//     E x[k+1] = A x[k] + B u[k],  y[k] = ...    (discrete time, sample time ts > 0)
//
// E is the identity for a standard system (is_descriptor() == false). Every state, input and
// output carries a Signal: a name, a group and a unit. Input groups are the diagnosis classes
// "u" (controls), "d" (disturbances), "w" (noise/uncertainty), "f" (faults); outputs of a plant
// are in group "y", of a residual generator in group "r". Every operation of the toolbox
// carries the signals through (interconnect.h, discretize.h, minimal_realization.h, ...).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "fdi/core/types.h"

namespace fdi {

enum class Domain { continuous, discrete };

struct Signal {
  std::string name;
  std::string group;
  std::string unit;
  bool operator==(const Signal&) const = default;
};
using Signals = std::vector<Signal>;

// Signals named prefix1..prefixN, all in `group`.
Signals numbered_signals(std::string_view prefix, Index n, std::string_view group = "");

class StateSpace {
 public:
  // The empty system: no states, inputs or outputs, continuous time.
  StateSpace() = default;
  // Standard system (E = I). ts = 0 means continuous time, ts > 0 discrete time.
  // Throws std::invalid_argument on inconsistent dimensions or a negative/non-finite ts.
  StateSpace(Matrix A, Matrix B, Matrix C, Matrix D, double ts = 0.0);
  // Descriptor system. E need not be invertible.
  StateSpace(Matrix A, Matrix E, Matrix B, Matrix C, Matrix D, double ts = 0.0);
  // Static gain y = D u (no states).
  static StateSpace gain(Matrix D, double ts = 0.0);

  const Matrix& A() const { return a_; }
  const Matrix& E() const { return e_; }  // the identity for a standard system
  const Matrix& B() const { return b_; }
  const Matrix& C() const { return c_; }
  const Matrix& D() const { return d_; }

  Index order() const { return a_.rows(); }
  Index num_inputs() const { return b_.cols(); }
  Index num_outputs() const { return c_.rows(); }
  bool is_descriptor() const { return descriptor_; }
  bool is_discrete() const { return ts_ > 0.0; }
  Domain domain() const { return is_discrete() ? Domain::discrete : Domain::continuous; }
  double ts() const { return ts_; }  // 0 for continuous time

  const Signals& states() const { return states_; }
  const Signals& inputs() const { return inputs_; }
  const Signals& outputs() const { return outputs_; }
  void set_states(Signals s);
  void set_inputs(Signals s);
  void set_outputs(Signals s);
  void set_input_group(std::string_view group);   // every input
  void set_output_group(std::string_view group);  // every output

  // Positions of the inputs/outputs in `group`, in order. Empty if none.
  std::vector<Index> input_indices(std::string_view group) const;
  std::vector<Index> output_indices(std::string_view group) const;
  // Position of the signal with this name, or -1.
  Index input_index(std::string_view name) const;
  Index output_index(std::string_view name) const;
  Index state_index(std::string_view name) const;
  // Names, for convenience.
  std::vector<std::string> input_names() const;
  std::vector<std::string> output_names() const;
  std::vector<std::string> state_names() const;

  // The map from the selected inputs to the selected outputs (same states), signals kept.
  StateSpace subsystem(const std::vector<Index>& outputs, const std::vector<Index>& inputs) const;
  // All outputs, only the inputs of `group`.
  StateSpace input_group(std::string_view group) const;

  // Replaces the matrices, keeping the signals; the new matrices must have the same sizes
  // (order may change only if `states` is given too).
  StateSpace with_matrices(Matrix A, Matrix E, Matrix B, Matrix C, Matrix D) const;
  StateSpace with_matrices(Matrix A, Matrix E, Matrix B, Matrix C, Matrix D,
                           Signals states) const;

 private:
  void check() const;
  Matrix a_, e_, b_, c_, d_;
  double ts_ = 0.0;
  bool descriptor_ = false;
  Signals states_, inputs_, outputs_;
};

// True if both systems are in the same domain with the same sample time (to 1e-12 relative).
bool same_domain(const StateSpace& a, const StateSpace& b);

}  // namespace fdi

// The parameters of a model: known values, uncertain values in an interval (the "uncertainty
// box"), and parameters derived from others by an expression (expression.h), in any order.
//
// The set is checked and compiled once: names resolved, dependencies sorted topologically
// (depth-first with an explicit stack, so that each derived parameter is evaluated after the ones
// it uses; O(n log n) in the number of parameters plus linear in the references, no recursion),
// cycles reported by name ("a -> b -> a"; a long one by its first 8 members and its length),
// every parameter evaluated at the nominal point. It then
// evaluates all parameters at any point of the box: a vector of the uncertain parameters, in
// their order of declaration, from which everything else follows.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fdi/core/types.h"
#include "fdi/model/expression.h"

namespace fdi {

// One parameter definition as written in a file.
struct ParameterSpec {
  enum class Kind {
    known,      // a number
    uncertain,  // a number in [min, max]; `value` is the nominal
    derived,    // an expression of other parameters (or of constants only)
  };
  std::string name;
  Kind kind = Kind::known;
  double value = 0.0;           // known: the value; uncertain: the nominal
  double min = 0.0, max = 0.0;  // uncertain only
  std::string expression;       // derived only
  std::string unit;
  int line = 0;  // source line, quoted in error messages when > 0
};

class ParameterSet {
 public:
  // No parameters.
  ParameterSet() = default;
  // Checks and compiles the definitions. Throws InputError(file, "parameters.<name>", problem)
  // on: an invalid or reserved name ("pi"), a duplicate name, a non-finite number, min > max,
  // a nominal outside [min, max], an expression that does not parse or uses an unknown name,
  // a cyclic definition, or a parameter that is NaN/Inf at the nominal point.
  explicit ParameterSet(std::vector<ParameterSpec> specs, const std::string& file = "");

  // All parameters, in declaration order; their position is their slot in evaluate()'s result.
  std::size_t size() const { return specs_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const ParameterSpec& spec(std::size_t i) const { return specs_.at(i); }
  std::optional<std::size_t> index(std::string_view name) const;
  // The compiled expression of a derived parameter (a constant for the others).
  const Expression& expression(std::size_t i) const { return expressions_.at(i); }
  // Derived parameters, in evaluation order (each after those it uses).
  const std::vector<std::size_t>& evaluation_order() const { return order_; }

  // The uncertainty box: the uncertain parameters in declaration order.
  std::size_t num_uncertain() const { return uncertain_.size(); }
  const std::vector<std::string>& uncertain_names() const { return uncertain_names_; }
  const std::vector<std::size_t>& uncertain_indices() const { return uncertain_; }
  const Vector& nominal() const { return nominal_; }
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }

  // All parameter values at the nominal point (computed once).
  const Vector& nominal_values() const { return nominal_values_; }
  // All parameter values for the given uncertain values (any point, inside the box or not).
  // Throws std::invalid_argument if uncertain.size() != num_uncertain(), and
  // fdi::NumericalError if a derived parameter is NaN or Inf there (naming it and the point).
  Vector evaluate(const Vector& uncertain) const;
  // The same into `all`; no allocation when all.size() == size().
  void evaluate(const Vector& uncertain, Vector& all) const;

  // "mc = 1.3, mp = 0.11": the point, for messages.
  std::string describe(const Vector& uncertain) const;

 private:
  std::vector<ParameterSpec> specs_;
  std::vector<std::string> names_, uncertain_names_;
  std::vector<std::pair<std::string, std::size_t>> by_name_;  // (name, slot), sorted by name
  std::vector<Expression> expressions_;
  std::vector<std::size_t> order_, uncertain_;
  Vector nominal_, lower_, upper_, nominal_values_;
};

}  // namespace fdi

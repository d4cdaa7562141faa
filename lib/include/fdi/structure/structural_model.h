// A structural model: which variables appear in which equation, and nothing else.
//
// Variables are unknown (x, to be eliminated), known (measured signals and control inputs, z)
// or faults (f). An equation is algebraic (a relation among its variables) or a differential
// constraint  dx = d/dt x  that links a derivative variable dx to its integral variable x
// (Frisk, Krysander, Jung, "A toolbox for analysis and design of model based diagnosis systems
// for large scale models", IFAC World Congress 2017: the Linkoping Fault Diagnosis Toolbox).
// Structural analysis (Dulmage-Mendelsohn, MSO sets, detectability, isolability, sensor
// placement) looks at the bipartite graph equations x unknowns; known variables and faults
// only say which equations a fault enters and which signals a residual reads.
//
// Storage is sparse: the unknowns, known variables and faults of each equation are kept in
// three compressed rows (sorted variable ids), so a model of 10^5 equations with a few
// variables each costs a few megabytes; building one is linear in its number of entries.
//
// Sources: structure_file.h (fdi-structure/1 files, CONTRACTS.md section 8) and
// model_structure.h (the state and output equations of a linear model, fdi-model/1).
//
// Faults in several equations: the analysis of this layer reads "fault f is in equation e" and
// "an MSO is sensitive to f when it contains the equation of f" (CONTRACTS.md 8). A fault that
// enters several equations is first given its own equation, sig(f) = f, with a new unknown
// sig(f) in place of f in those equations (split_faults()); a residual that does not use that
// equation has sig(f) as an unknown, i.e. the fault decoupled, which is what exact decoupling
// means numerically. Both sources do this by default.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "fdi/core/types.h"

namespace fdi {

enum class VariableKind { unknown, known, fault };
enum class EquationKind { algebraic, differential };

constexpr std::string_view to_string(VariableKind k) {
  return k == VariableKind::unknown ? "unknown" : k == VariableKind::known ? "known" : "fault";
}

class StructuralModel {
 public:
  StructuralModel() = default;
  explicit StructuralModel(std::string name) : name_(std::move(name)) {}

  // ---- building ----------------------------------------------------------------------------
  // A new variable; its id is returned (ids count all variables, 0, 1, ...). Throws
  // std::invalid_argument for an empty or duplicate name (variable names are unique).
  Index add_variable(std::string name, VariableKind kind);
  // A new algebraic equation over the given variable ids (any order; a repeated id counts
  // once). Throws std::invalid_argument for an empty or duplicate equation name, an id out of
  // range, or no variables at all.
  Index add_equation(std::string name, std::span<const Index> variables);
  Index add_equation(std::string name, std::initializer_list<Index> variables) {
    return add_equation(std::move(name), std::span<const Index>(variables.begin(), variables.size()));
  }
  // A differential constraint  derivative = d/dt integral. The derivative must be an unknown;
  // the integral variable an unknown or a known signal (then its derivative is computable).
  Index add_differential(std::string name, Index derivative, Index integral);
  // Room for this many variables, equations and (equation, variable) entries (optional).
  void reserve(Index variables, Index equations, Index entries);
  void set_name(std::string name) { name_ = std::move(name); }
  void set_description(std::string d) { description_ = std::move(d); }
  // Candidate sensors for sensor_placement.h: unknowns that could be measured. Empty = every
  // unknown that is not the derivative variable of a differential constraint.
  void set_sensor_candidates(std::vector<Index> unknowns);

  // ---- reading -----------------------------------------------------------------------------
  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }

  Index num_variables() const { return static_cast<Index>(var_name_.size()); }
  Index num_equations() const { return static_cast<Index>(eq_name_.size()); }
  const std::string& variable_name(Index v) const { return var_name_.at(static_cast<std::size_t>(v)); }
  VariableKind variable_kind(Index v) const { return var_kind_.at(static_cast<std::size_t>(v)); }
  const std::string& equation_name(Index e) const { return eq_name_.at(static_cast<std::size_t>(e)); }
  EquationKind equation_kind(Index e) const { return eq_kind_.at(static_cast<std::size_t>(e)); }
  std::optional<Index> find_variable(std::string_view name) const;
  std::optional<Index> find_equation(std::string_view name) const;

  // Variable ids of each kind, in the order they were added.
  const std::vector<Index>& unknowns() const { return by_kind_[0]; }
  const std::vector<Index>& known() const { return by_kind_[1]; }
  const std::vector<Index>& faults() const { return by_kind_[2]; }
  // Position of a variable in unknowns() / known() / faults() (its column in incidence
  // matrices): rank(v) with unknowns()[rank(v)] == v for an unknown v.
  Index rank(Index v) const { return var_rank_.at(static_cast<std::size_t>(v)); }

  // The variables of equation e of one kind, sorted by id.
  std::span<const Index> unknowns_of(Index e) const { return row(0, e); }
  std::span<const Index> known_of(Index e) const { return row(1, e); }
  std::span<const Index> faults_of(Index e) const { return row(2, e); }
  // Differential constraints: the derivative and integral variable (-1 for an algebraic one).
  Index derivative_of(Index e) const { return diff_.at(static_cast<std::size_t>(e)).first; }
  Index integral_of(Index e) const { return diff_.at(static_cast<std::size_t>(e)).second; }

  // For each fault (faults() order) the equations it enters, sorted.
  std::vector<std::vector<Index>> fault_equations() const;
  // For each unknown (unknowns() order) the equations it enters, sorted.
  std::vector<std::vector<Index>> unknown_equations() const;
  // Candidate sensors (unknown variable ids), see set_sensor_candidates().
  std::vector<Index> sensor_candidates() const;

  // Number of (equation, unknown) incidences.
  Index num_unknown_entries() const { return static_cast<Index>(idx_[0].size()); }

 private:
  std::span<const Index> row(int kind, Index e) const;
  Index add_row(std::string name, EquationKind kind, std::span<const Index> variables);

  std::string name_, description_;
  std::vector<std::string> var_name_;
  std::vector<VariableKind> var_kind_;
  std::vector<Index> var_rank_;
  std::vector<Index> by_kind_[3];
  std::unordered_map<std::string, Index> var_index_, eq_index_;
  std::vector<std::string> eq_name_;
  std::vector<EquationKind> eq_kind_;
  std::vector<std::pair<Index, Index>> diff_;
  // Compressed rows per kind: equation e has idx_[k][ptr_[k][e] .. ptr_[k][e+1]).
  std::vector<Index> ptr_[3] = {{0}, {0}, {0}};
  std::vector<Index> idx_[3];
  std::vector<Index> sensors_;
};

// The same model in which every fault that enters more than one equation has an equation of
// its own: for such a fault f, a new unknown `signal(f)` replaces f in its equations and a new
// equation {signal(f), f} is appended, named "sig(<f>)" and "fault(<f>)" by default. Equations
// and variables keep their ids; the new ones come after the existing ones. A fault in one
// equation or in none is left as it is.
struct SplitFaultNames {
  std::string signal_prefix = "sig(";
  std::string signal_suffix = ")";
  std::string equation_prefix = "fault(";
  std::string equation_suffix = ")";
};
StructuralModel split_faults(const StructuralModel& model, const SplitFaultNames& names = {});

}  // namespace fdi

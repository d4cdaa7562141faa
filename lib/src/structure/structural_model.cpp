#include "fdi/structure/structural_model.h"

#include <algorithm>
#include <stdexcept>

namespace fdi {

namespace {
int kind_slot(VariableKind k) { return k == VariableKind::unknown ? 0 : k == VariableKind::known ? 1 : 2; }
}  // namespace

Index StructuralModel::add_variable(std::string name, VariableKind kind) {
  if (name.empty()) throw std::invalid_argument("StructuralModel::add_variable: empty name");
  const Index id = num_variables();
  if (!var_index_.emplace(name, id).second)
    throw std::invalid_argument("StructuralModel::add_variable: duplicate variable '" + name + "'");
  var_name_.push_back(std::move(name));
  var_kind_.push_back(kind);
  auto& list = by_kind_[kind_slot(kind)];
  var_rank_.push_back(static_cast<Index>(list.size()));
  list.push_back(id);
  return id;
}

void StructuralModel::reserve(Index variables, Index equations, Index entries) {
  const auto v = static_cast<std::size_t>(std::max<Index>(variables, 0));
  const auto e = static_cast<std::size_t>(std::max<Index>(equations, 0));
  var_name_.reserve(v);
  var_kind_.reserve(v);
  var_rank_.reserve(v);
  var_index_.reserve(v);
  eq_index_.reserve(e);
  eq_name_.reserve(e);
  eq_kind_.reserve(e);
  diff_.reserve(e);
  for (int k = 0; k < 3; ++k) ptr_[k].reserve(e + 1);
  idx_[0].reserve(static_cast<std::size_t>(std::max<Index>(entries, 0)));
}

Index StructuralModel::add_row(std::string name, EquationKind kind, std::span<const Index> variables) {
  if (name.empty()) throw std::invalid_argument("StructuralModel::add_equation: empty name");
  if (variables.empty())
    throw std::invalid_argument("StructuralModel::add_equation: equation '" + name + "' has no variables");
  for (Index v : variables)
    if (v < 0 || v >= num_variables())
      throw std::invalid_argument("StructuralModel::add_equation: variable id " + std::to_string(v) +
                                  " out of range in equation '" + name + "'");
  const Index id = num_equations();
  if (!eq_index_.emplace(name, id).second)
    throw std::invalid_argument("StructuralModel::add_equation: duplicate equation '" + name + "'");
  std::vector<Index> sorted(variables.begin(), variables.end());
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  for (Index v : sorted) idx_[kind_slot(var_kind_[static_cast<std::size_t>(v)])].push_back(v);
  for (int k = 0; k < 3; ++k) ptr_[k].push_back(static_cast<Index>(idx_[k].size()));
  eq_name_.push_back(std::move(name));
  eq_kind_.push_back(kind);
  diff_.emplace_back(-1, -1);
  return id;
}

Index StructuralModel::add_equation(std::string name, std::span<const Index> variables) {
  return add_row(std::move(name), EquationKind::algebraic, variables);
}

Index StructuralModel::add_differential(std::string name, Index derivative, Index integral) {
  for (Index v : {derivative, integral})
    if (v < 0 || v >= num_variables())
      throw std::invalid_argument("StructuralModel::add_differential: variable id out of range in '" + name + "'");
  if (derivative == integral)
    throw std::invalid_argument("StructuralModel::add_differential: '" + name +
                                "': derivative and integral are the same variable");
  if (variable_kind(derivative) != VariableKind::unknown)
    throw std::invalid_argument("StructuralModel::add_differential: '" + name + "': the derivative '" +
                                variable_name(derivative) + "' must be an unknown");
  if (variable_kind(integral) == VariableKind::fault)
    throw std::invalid_argument("StructuralModel::add_differential: '" + name + "': the integral '" +
                                variable_name(integral) + "' is a fault");
  const Index both[2] = {derivative, integral};
  const Index e = add_row(std::move(name), EquationKind::differential, both);
  diff_.back() = {derivative, integral};
  return e;
}

void StructuralModel::set_sensor_candidates(std::vector<Index> unknowns) {
  for (Index v : unknowns)
    if (v < 0 || v >= num_variables() || variable_kind(v) != VariableKind::unknown)
      throw std::invalid_argument("StructuralModel::set_sensor_candidates: variable " + std::to_string(v) +
                                  " is not an unknown");
  std::sort(unknowns.begin(), unknowns.end());
  unknowns.erase(std::unique(unknowns.begin(), unknowns.end()), unknowns.end());
  sensors_ = std::move(unknowns);
}

std::optional<Index> StructuralModel::find_variable(std::string_view name) const {
  const auto it = var_index_.find(std::string(name));
  if (it == var_index_.end()) return std::nullopt;
  return it->second;
}

std::optional<Index> StructuralModel::find_equation(std::string_view name) const {
  const auto it = eq_index_.find(std::string(name));
  if (it == eq_index_.end()) return std::nullopt;
  return it->second;
}

std::span<const Index> StructuralModel::row(int kind, Index e) const {
  if (e < 0 || e >= num_equations()) throw std::out_of_range("StructuralModel: equation id out of range");
  const auto& p = ptr_[kind];
  const auto b = static_cast<std::size_t>(p[static_cast<std::size_t>(e)]);
  const auto n = static_cast<std::size_t>(p[static_cast<std::size_t>(e) + 1]) - b;
  return std::span<const Index>(idx_[kind].data() + b, n);
}

std::vector<std::vector<Index>> StructuralModel::fault_equations() const {
  std::vector<std::vector<Index>> out(faults().size());
  for (Index e = 0; e < num_equations(); ++e)
    for (Index f : faults_of(e)) out[static_cast<std::size_t>(rank(f))].push_back(e);
  return out;
}

std::vector<std::vector<Index>> StructuralModel::unknown_equations() const {
  std::vector<std::vector<Index>> out(unknowns().size());
  for (Index e = 0; e < num_equations(); ++e)
    for (Index x : unknowns_of(e)) out[static_cast<std::size_t>(rank(x))].push_back(e);
  return out;
}

std::vector<Index> StructuralModel::sensor_candidates() const {
  if (!sensors_.empty()) return sensors_;
  std::vector<bool> derivative(static_cast<std::size_t>(num_variables()), false);
  for (Index e = 0; e < num_equations(); ++e)
    if (derivative_of(e) >= 0) derivative[static_cast<std::size_t>(derivative_of(e))] = true;
  std::vector<Index> c;
  for (Index x : unknowns())
    if (!derivative[static_cast<std::size_t>(x)]) c.push_back(x);
  return c;
}

StructuralModel split_faults(const StructuralModel& m, const SplitFaultNames& names) {
  const auto feq = m.fault_equations();
  StructuralModel out(m.name());
  out.set_description(m.description());
  for (Index v = 0; v < m.num_variables(); ++v) out.add_variable(m.variable_name(v), m.variable_kind(v));
  // The signal variable of each split fault.
  std::vector<Index> signal(m.faults().size(), -1);
  for (std::size_t k = 0; k < feq.size(); ++k)
    if (feq[k].size() > 1) {
      const std::string& f = m.variable_name(m.faults()[k]);
      signal[k] = out.add_variable(names.signal_prefix + f + names.signal_suffix, VariableKind::unknown);
    }
  std::vector<Index> vars;
  for (Index e = 0; e < m.num_equations(); ++e) {
    if (m.equation_kind(e) == EquationKind::differential) {
      out.add_differential(m.equation_name(e), m.derivative_of(e), m.integral_of(e));
      continue;
    }
    vars.clear();
    vars.insert(vars.end(), m.unknowns_of(e).begin(), m.unknowns_of(e).end());
    vars.insert(vars.end(), m.known_of(e).begin(), m.known_of(e).end());
    for (Index f : m.faults_of(e)) {
      const Index s = signal[static_cast<std::size_t>(m.rank(f))];
      vars.push_back(s >= 0 ? s : f);
    }
    out.add_equation(m.equation_name(e), vars);
  }
  for (std::size_t k = 0; k < feq.size(); ++k)
    if (signal[k] >= 0) {
      const Index f = m.faults()[k];
      out.add_equation(names.equation_prefix + m.variable_name(f) + names.equation_suffix, {signal[k], f});
    }
  const auto cand = m.sensor_candidates();
  out.set_sensor_candidates(cand);
  return out;
}

}  // namespace fdi

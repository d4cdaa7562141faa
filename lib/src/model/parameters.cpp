#include "fdi/model/parameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fdi/core/input_error.h"
#include "fdi/core/status.h"
#include "fdi/core/text_format.h"
#include "text.h"

namespace fdi {
namespace {

std::string at_line(int line) { return line > 0 ? " (line " + std::to_string(line) + ")" : ""; }

// A cycle of the depth-first search (stack[start..] then back to stack[start]), as "a -> b -> a";
// a long one by its first members, its length and its last member.
template <class Stack>
std::string cycle_text(const Stack& stack, std::size_t start, const std::vector<std::string>& names) {
  constexpr std::size_t kShown = 8;
  const std::size_t len = stack.size() - start;
  std::string s;
  if (len > kShown + 1) s = "of " + std::to_string(len) + " parameters ";
  for (std::size_t k = 0; k < len; ++k) {
    if (len > kShown + 1 && k == kShown) {
      s += "... -> ";
      k = len - 1;
    }
    s += names[stack[start + k].node] + " -> ";
  }
  return s + names[stack[start].node];
}

}  // namespace

ParameterSet::ParameterSet(std::vector<ParameterSpec> specs, const std::string& file)
    : specs_(std::move(specs)) {
  const std::size_t n = specs_.size();
  auto fail = [&](std::size_t i, const std::string& problem) -> void {
    throw InputError(file, "parameters." + specs_[i].name, problem + at_line(specs_[i].line));
  };

  // Names, sorted once (stable: equal names in declaration order), for index() and duplicates:
  // first_[i] is the earlier definition of the same name, or n.
  by_name_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) by_name_.emplace_back(specs_[i].name, i);
  std::stable_sort(by_name_.begin(), by_name_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::size_t> first(n, n);
  for (std::size_t k = 1, head = 0; k < n; ++k) {
    if (by_name_[k].first != by_name_[head].first)
      head = k;
    else
      first[by_name_[k].second] = by_name_[head].second;
  }

  // Names and numbers.
  for (std::size_t i = 0; i < n; ++i) {
    const ParameterSpec& p = specs_[i];
    if (!detail::is_identifier(p.name))
      fail(i, "'" + p.name +
                  "' is not a valid name (letters, digits and '_', not starting with a digit)");
    if (p.name == "pi") fail(i, "'pi' is the built-in constant and cannot be redefined");
    if (first[i] < n) fail(i, "defined twice" + at_line(specs_[first[i]].line));
    names_.push_back(p.name);
    if (p.kind != ParameterSpec::Kind::derived && !std::isfinite(p.value))
      fail(i, "value " + detail::format_number(p.value) + " is not a finite number");
    if (p.kind == ParameterSpec::Kind::uncertain) {
      if (!std::isfinite(p.min) || !std::isfinite(p.max))
        fail(i, "the interval [" + detail::format_number(p.min) + ", " +
                    detail::format_number(p.max) + "] is not finite");
      if (p.min > p.max)
        fail(i, "min = " + detail::format_number(p.min) +
                    " is greater than max = " + detail::format_number(p.max));
      if (p.value < p.min || p.value > p.max)
        fail(i, "nominal = " + detail::format_number(p.value) + " is outside [min, max] = [" +
                    detail::format_number(p.min) + ", " + detail::format_number(p.max) + "]");
      uncertain_.push_back(i);
      uncertain_names_.push_back(p.name);
    }
  }

  // Compile the expressions.
  const NameResolver resolve = [this](std::string_view name) { return index(name); };
  expressions_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ParameterSpec& p = specs_[i];
    if (p.kind != ParameterSpec::Kind::derived) {
      expressions_[i] = Expression::constant(p.value);
      continue;
    }
    try {
      expressions_[i] = Expression::compile(p.expression, resolve);
    } catch (const ExpressionError& e) {
      std::string problem = "in " + quote_excerpt(p.expression) + ": ";
      if (!e.unknown_name().empty())
        problem += "unknown parameter '" + e.unknown_name() + "'" +
                   detail::did_you_mean(e.unknown_name(), names_);
      else
        problem += e.what();
      fail(i, problem);
    }
  }

  // Topological order by depth-first search, iterative (an explicit stack: 50,000 parameters
  // defined in reverse order are 50,000 levels), O(parameters + references); a reference to a
  // parameter on the stack closes a cycle.
  enum class Mark { none, active, done };
  std::vector<Mark> mark(n, Mark::none);
  struct Visit {
    std::size_t node, next;  // the parameter and the next of its references to follow
  };
  std::vector<Visit> stack;
  for (std::size_t root = 0; root < n; ++root) {
    if (mark[root] != Mark::none) continue;
    mark[root] = Mark::active;
    stack.push_back({root, 0});
    while (!stack.empty()) {
      const std::size_t i = stack.back().node;
      const std::vector<std::size_t>& uses = expressions_[i].variables();
      if (stack.back().next < uses.size()) {
        const std::size_t j = uses[stack.back().next++];
        if (mark[j] == Mark::done) continue;
        if (mark[j] == Mark::active) {
          std::size_t start = stack.size() - 1;
          while (stack[start].node != j) --start;
          fail(j, "cyclic definition " + cycle_text(stack, start, names_));
        }
        mark[j] = Mark::active;
        stack.push_back({j, 0});
        continue;
      }
      mark[i] = Mark::done;
      if (specs_[i].kind == ParameterSpec::Kind::derived) order_.push_back(i);
      stack.pop_back();
    }
  }

  // The box and the nominal point.
  const auto m = static_cast<Index>(uncertain_.size());
  nominal_.resize(m);
  lower_.resize(m);
  upper_.resize(m);
  for (Index k = 0; k < m; ++k) {
    const ParameterSpec& p = specs_[uncertain_[static_cast<std::size_t>(k)]];
    nominal_[k] = p.value;
    lower_[k] = p.min;
    upper_[k] = p.max;
  }
  nominal_values_.resize(static_cast<Index>(n));
  for (std::size_t i = 0; i < n; ++i) nominal_values_[static_cast<Index>(i)] = specs_[i].value;
  for (std::size_t i : order_) {
    const double v = expressions_[i].evaluate({nominal_values_.data(), n});
    if (!std::isfinite(v))
      fail(i, "\"" + specs_[i].expression + "\" evaluates to " + detail::format_number(v) +
                  " at the nominal parameter values");
    nominal_values_[static_cast<Index>(i)] = v;
  }
}

std::optional<std::size_t> ParameterSet::index(std::string_view name) const {
  const auto it = std::lower_bound(by_name_.begin(), by_name_.end(), name,
                                   [](const auto& e, std::string_view k) { return e.first < k; });
  if (it == by_name_.end() || it->first != name) return std::nullopt;
  return it->second;
}

Vector ParameterSet::evaluate(const Vector& uncertain) const {
  Vector all(static_cast<Index>(size()));
  evaluate(uncertain, all);
  return all;
}

void ParameterSet::evaluate(const Vector& uncertain, Vector& all) const {
  if (uncertain.size() != static_cast<Index>(uncertain_.size()))
    throw std::invalid_argument("ParameterSet::evaluate: " + std::to_string(uncertain.size()) +
                                " values given for " + std::to_string(uncertain_.size()) +
                                " uncertain parameters");
  all = nominal_values_;  // known values (no allocation when the size matches)
  for (std::size_t k = 0; k < uncertain_.size(); ++k)
    all[static_cast<Index>(uncertain_[k])] = uncertain[static_cast<Index>(k)];
  const std::span<const double> values(all.data(), size());
  for (std::size_t i : order_) {
    const double v = expressions_[i].evaluate(values);
    if (!std::isfinite(v))
      throw NumericalError("parameter '" + names_[i] + "' = \"" + specs_[i].expression +
                           "\" evaluates to " + detail::format_number(v) + " at " +
                           describe(uncertain));
    all[static_cast<Index>(i)] = v;
  }
}

std::string ParameterSet::describe(const Vector& uncertain) const {
  if (uncertain_.empty()) return "the nominal point (no uncertain parameters)";
  std::string s;
  for (std::size_t k = 0; k < uncertain_.size() && static_cast<Index>(k) < uncertain.size(); ++k) {
    if (k > 0) s += ", ";
    s += uncertain_names_[k] + " = " + detail::format_number(uncertain[static_cast<Index>(k)]);
  }
  return s;
}

}  // namespace fdi

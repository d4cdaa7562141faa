// Internal: a small checked reader over toml++ for the estimation file (keys with 1-based indices,
// line numbers, unknown keys with suggestions). toml++ is built as a shared library here
// (tomlplusplus::tomlplusplus, linked by the model layer).
#pragma once

#ifndef TOML_HEADER_ONLY
#define TOML_HEADER_ONLY 0
#endif
#ifndef TOML_SHARED_LIB
#define TOML_SHARED_LIB 1
#endif
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "fdi/core/input_error.h"

namespace fdi::estimation::detail {

inline std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

template <typename Range>
std::string did_you_mean(std::string_view word, const Range& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = std::string(c);
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

inline std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

inline std::string index_key(const std::string& key, std::size_t i) { return key + "[" + std::to_string(i + 1) + "]"; }
inline std::string sub_key(const std::string& key, std::string_view k) {
  return key.empty() ? std::string(k) : key + "." + std::string(k);
}

class TomlReader {
 public:
  explicit TomlReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  toml::table parse(std::string_view text) const {
    try {
      return toml::parse(text, file_);
    } catch (const toml::parse_error& e) {
      throw InputError(file_, "",
                       "TOML syntax error at line " + std::to_string(e.source().begin.line) + ", column " +
                           std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& problem, const toml::node* at = nullptr) const {
    throw InputError(file_, key, problem + line(at));
  }
  static std::string line(const toml::node* n) {
    if (!n || n->source().begin.line == 0) return "";
    return " (line " + std::to_string(n->source().begin.line) + ")";
  }

  void check_keys(const toml::table& t, const std::string& prefix, std::initializer_list<std::string_view> known) const {
    for (auto&& [k, n] : t) {
      const std::string_view name = k.str();
      if (std::find(known.begin(), known.end(), name) != known.end()) continue;
      throw InputError(file_, sub_key(prefix, name),
                       "unknown key" + did_you_mean(name, known) + line(&n));
    }
  }

  const toml::node* get(const toml::table& t, std::string_view k) const { return t.get(k); }

  double number(const toml::node& n, const std::string& key) const {
    if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
    if (n.is_floating_point()) {
      const double v = n.as_floating_point()->get();
      if (!std::isfinite(v)) fail(key, "is " + format_number(v) + ", expected a finite number", &n);
      return v;
    }
    fail(key, "expected a number, found " + type_name(n), &n);
  }
  double number(const toml::table& t, std::string_view k, const std::string& key, double dflt) const {
    const toml::node* n = t.get(k);
    return n ? number(*n, key) : dflt;
  }
  long integer(const toml::node& n, const std::string& key) const {
    if (!n.is_integer()) fail(key, "expected an integer, found " + type_name(n), &n);
    return static_cast<long>(n.as_integer()->get());
  }
  long integer(const toml::table& t, std::string_view k, const std::string& key, long dflt) const {
    const toml::node* n = t.get(k);
    return n ? integer(*n, key) : dflt;
  }
  std::string string(const toml::node& n, const std::string& key) const {
    if (!n.is_string()) fail(key, "expected a string, found " + type_name(n), &n);
    return n.as_string()->get();
  }
  std::string string(const toml::table& t, std::string_view k, const std::string& key, const std::string& dflt) const {
    const toml::node* n = t.get(k);
    return n ? string(*n, key) : dflt;
  }
  bool boolean(const toml::table& t, std::string_view k, const std::string& key, bool dflt) const {
    const toml::node* n = t.get(k);
    if (!n) return dflt;
    if (!n->is_boolean()) fail(key, "expected true or false, found " + type_name(*n), n);
    return n->as_boolean()->get();
  }
  const toml::array& array(const toml::node& n, const std::string& key, const std::string& what) const {
    if (!n.is_array()) fail(key, "expected " + what + ", found " + type_name(n), &n);
    return *n.as_array();
  }
  const toml::table& table(const toml::node& n, const std::string& key) const {
    if (!n.is_table()) fail(key, "expected a table, found " + type_name(n), &n);
    return *n.as_table();
  }
  std::vector<std::string> strings(const toml::node& n, const std::string& key) const {
    const auto& a = array(n, key, "an array of strings");
    std::vector<std::string> v;
    for (std::size_t i = 0; i < a.size(); ++i) v.push_back(string(a[i], index_key(key, i)));
    return v;
  }

 private:
  std::string file_;
};

}  // namespace fdi::estimation::detail

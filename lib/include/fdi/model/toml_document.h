// The one TOML reader of the project: model, scenario, estimation and structure files.
//
// parse_toml() parses with toml++ (TOML 1.0, the library linked privately by the model layer, so
// this header does not include it) and copies the result into a plain tree, TomlValue, that keeps
// the keys of every table in file order and the line of every value and key. The copy is
// iterative (an explicit stack), so no input reaches a recursion deeper than toml++'s own bound
// of 256 nested arrays / inline tables, and it enforces the limits below. TomlReader adds the
// checked accessors that every reader shares: each problem is an fdi::InputError
// "<file>: <key>: <problem> (line L)", keys written as in the file (`sets[2].inputs[1].nb`:
// 1-based indices), unknown keys with a "did you mean" suggestion.
//
// Errors of the parse itself: key "", problem "TOML syntax error at line L, column C: <toml++'s
// description>". Beyond a limit: key "" (or the key reached), problem naming the limit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fdi {

// Limits of every TOML input file (documented constants; the readers of issue-18 hardening add
// theirs here). An input beyond one is bad input (exit 2) naming the limit.
struct TomlLimits {
  static constexpr std::size_t max_bytes = std::size_t{32} << 20;  // 32 MiB of text
  // Nesting of tables and arrays below the root (a model matrix entry is at depth 4, the deepest
  // estimation key at 6); dotted keys count one level per part.
  static constexpr int max_depth = 32;
  static constexpr std::size_t max_values = 4'000'000;  // values (tables, arrays, scalars) in all
  static constexpr std::size_t max_key_bytes = 1024;    // one key
};

class TomlValue {
 public:
  enum class Type { string, integer, floating, boolean, datetime, array, table };
  Type type = Type::table;
  int line = 0;      // where the value begins (1-based; 0 when unknown)
  int column = 0;
  int key_line = 0;  // an entry of a table: where its key is written
  std::string text;  // a string; a date-time as ISO 8601 text
  std::int64_t integer = 0;
  double floating = 0;
  bool boolean = false;
  // Arrays: the elements (empty keys). Tables: the entries in file order.
  std::vector<std::pair<std::string, TomlValue>> items;

  bool is_string() const { return type == Type::string; }
  bool is_integer() const { return type == Type::integer; }
  bool is_floating_point() const { return type == Type::floating; }
  bool is_number() const { return is_integer() || is_floating_point(); }
  bool is_boolean() const { return type == Type::boolean; }
  bool is_array() const { return type == Type::array; }
  bool is_table() const { return type == Type::table; }
  // An integer or a float, as a double.
  double number() const { return is_integer() ? static_cast<double>(integer) : floating; }

  std::size_t size() const { return items.size(); }
  bool empty() const { return items.empty(); }
  const TomlValue& operator[](std::size_t i) const { return items[i].second; }
  // A table's entry, or nullptr (O(log n)).
  const TomlValue* get(std::string_view key) const;
  // The value at a dotted path of bare keys ("inputs.f"), or nullptr.
  const TomlValue* at_path(std::string_view path) const;

 private:
  friend class TomlBuilder;
  std::vector<std::uint32_t> index_;  // tables: positions in items, sorted by key
};

// The whole document (a table). Throws InputError as above.
TomlValue parse_toml(std::string_view text, const std::string& file);

// "a string", "an integer", "a number" (a float), "a boolean", "a date/time", "an array", "a table".
std::string type_name(const TomlValue& v);

// A key as it would be written in TOML (quoted when it is not a bare key), for messages.
std::string toml_key(std::string_view key);

// A number for a message: 12 significant digits; "nan", "inf", "-inf".
std::string format_number(double v);

// "key[i+1]", "key.sub" (sub alone when key is empty).
std::string index_key(const std::string& key, std::size_t i);
std::string sub_key(const std::string& key, std::string_view sub);

// Checked access to the values of one file; every failure an InputError naming the file.
class TomlReader {
 public:
  explicit TomlReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  TomlValue parse(std::string_view text) const { return parse_toml(text, file_); }

  [[noreturn]] void fail(const std::string& key, const std::string& problem,
                         const TomlValue* at = nullptr) const;
  // " (line L)" for a value with a known line, else "".
  static std::string line(const TomlValue* v);

  // The first entry of `t` (in file order) not in `known`: "<prefix.key>: unknown key (did you
  // mean ...?) (line L)".
  void check_keys(const TomlValue& t, const std::string& prefix,
                  std::initializer_list<std::string_view> known) const;

  double number(const TomlValue& v, const std::string& key) const;  // finite
  double number(const TomlValue& t, std::string_view k, const std::string& key, double dflt) const;
  long integer(const TomlValue& v, const std::string& key) const;
  long integer(const TomlValue& t, std::string_view k, const std::string& key, long dflt) const;
  // An integer in [lo, hi], else "must be in lo .. hi": checked on the 64-bit value read, so a
  // value beyond int is refused, never truncated (na = 4294967298 was read as 2).
  int integer_in(const TomlValue& v, const std::string& key, int lo, int hi) const;
  int integer_in(const TomlValue& t, std::string_view k, const std::string& key, int dflt, int lo, int hi) const;
  std::string string(const TomlValue& v, const std::string& key) const;
  std::string string(const TomlValue& t, std::string_view k, const std::string& key,
                     const std::string& dflt) const;
  bool boolean(const TomlValue& t, std::string_view k, const std::string& key, bool dflt) const;
  // `what` describes the expected array in the message ("an array of strings").
  const TomlValue& array(const TomlValue& v, const std::string& key, const std::string& what) const;
  const TomlValue& table(const TomlValue& v, const std::string& key) const;
  std::vector<std::string> strings(const TomlValue& v, const std::string& key) const;

 private:
  std::string file_;
};

}  // namespace fdi

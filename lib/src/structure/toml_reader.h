// A small TOML 1.0 reader for the structure layer (internal).
//
// Why here: the structure layer is declared in lib/CMakeLists.txt with SuiteSparse as its only
// private dependency, so it cannot use toml++ (which the model layer links privately). A
// fdi-structure/1 file needs only strings, arrays and tables, but users write TOML, so this
// reader accepts the whole TOML syntax that can occur in such a file: comments, bare / quoted /
// dotted keys, [table] and [[array of tables]] headers, basic / literal / multi-line strings
// with every escape, integers (decimal, hex, octal, binary, '_' separators), floats (inf, nan),
// booleans, offset/local date-times (kept as text), arrays over several lines with trailing
// commas, and inline tables. Duplicate keys and redefined tables are errors, as TOML requires.
// Key order is kept as written (the equations of a structure are listed in file order).
//
// Errors throw fdi::InputError(file, key, "<problem> (line L, column C)"), key = the dotted
// path of the value where one is known.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fdi::detail {

struct TomlValue {
  enum class Type { string, integer, floating, boolean, datetime, array, table };
  Type type = Type::table;
  int line = 0;
  std::string text;  // string value; the literal for numbers, booleans and date-times
  // Arrays: the items, with empty keys. Tables: the entries, in file order.
  std::vector<std::pair<std::string, TomlValue>> items;
  bool defined = false;  // table headers: defined by a [header] or a key/value (not implicitly)
  bool inline_table = false;
  bool table_array = false;  // an array created by [[header]]
  int id = -1;               // tables: the reader's index of their keys

  const TomlValue* find(std::string_view key) const;
};

// "a string", "an array", ... for messages.
const char* type_name(TomlValue::Type t);

// Parses a whole document; the result is a table.
TomlValue parse_toml(std::string_view text, const std::string& file);

// A key as it would be written in TOML (quoted when it is not a bare key), for messages.
std::string toml_key(std::string_view key);

}  // namespace fdi::detail

#include "toml_reader.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include "fdi/core/input_error.h"

namespace fdi::detail {

const TomlValue* TomlValue::find(std::string_view key) const {
  for (const auto& [k, v] : items)
    if (k == key) return &v;
  return nullptr;
}

const char* type_name(TomlValue::Type t) {
  switch (t) {
    case TomlValue::Type::string: return "a string";
    case TomlValue::Type::integer: return "an integer";
    case TomlValue::Type::floating: return "a float";
    case TomlValue::Type::boolean: return "a boolean";
    case TomlValue::Type::datetime: return "a date-time";
    case TomlValue::Type::array: return "an array";
    case TomlValue::Type::table: return "a table";
  }
  return "a value";
}

namespace {

bool bare_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::string join(const std::vector<std::string>& path, std::size_t n) {
  std::string s;
  for (std::size_t k = 0; k < n && k < path.size(); ++k) {
    if (k) s += '.';
    s += toml_key(path[k]);
  }
  return s;
}

// The dotted path of a value, joined only for an error message.
struct Path {
  const std::vector<std::string>& table;
  const std::vector<std::string>& key;
  std::string str() const {
    std::vector<std::string> all = table;
    all.insert(all.end(), key.begin(), key.end());
    return join(all, all.size());
  }
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : s_(text), file_(file) {
    root_.type = TomlValue::Type::table;
    root_.defined = true;
    root_.id = new_table_id();
  }

  TomlValue run() {
    // A UTF-8 byte order mark is allowed at the start.
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") i_ = 3;
    current_ = &root_;
    while (true) {
      skip_blank_lines();
      if (eof()) break;
      if (peek() == '[') {
        header();
      } else {
        key_value(*current_, current_path_);
      }
      end_of_line();
    }
    return std::move(root_);
  }

 private:
  // ---- characters -------------------------------------------------------------------------
  bool eof() const { return i_ >= s_.size(); }
  char peek(std::size_t k = 0) const { return i_ + k < s_.size() ? s_[i_ + k] : '\0'; }
  void advance() {
    if (s_[i_] == '\n') {
      ++line_;
      line_start_ = i_ + 1;
    }
    ++i_;
  }
  [[noreturn]] void fail(const std::string& problem, const std::string& key = "") const {
    throw InputError(file_, key,
                     problem + " (line " + std::to_string(line_) + ", column " +
                         std::to_string(i_ - line_start_ + 1) + ")");
  }
  void skip_ws() {
    while (!eof() && (peek() == ' ' || peek() == '\t')) advance();
  }
  void skip_comment() {
    if (peek() != '#') return;
    while (!eof() && peek() != '\n') {
      const unsigned char c = static_cast<unsigned char>(peek());
      if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F) fail("control character in a comment");
      if (c == '\r' && peek(1) != '\n') fail("a bare carriage return");
      advance();
    }
  }
  bool newline() {
    if (peek() == '\n') {
      advance();
      return true;
    }
    if (peek() == '\r' && peek(1) == '\n') {
      advance();
      advance();
      return true;
    }
    return false;
  }
  void skip_blank_lines() {
    while (true) {
      skip_ws();
      skip_comment();
      if (!newline()) return;
    }
  }
  // Whitespace, comments and newlines inside arrays.
  void skip_array_space() {
    while (true) {
      skip_ws();
      skip_comment();
      if (!newline()) return;
    }
  }
  void end_of_line() {
    skip_ws();
    skip_comment();
    if (eof()) return;
    if (!newline()) fail("expected the end of the line after a value or header");
  }

  // ---- keys -------------------------------------------------------------------------------
  std::string simple_key() {
    if (peek() == '"') {
      if (peek(1) == '"' && peek(2) == '"') fail("a multi-line string cannot be a key");
      return basic_string();
    }
    if (peek() == '\'') {
      if (peek(1) == '\'' && peek(2) == '\'') fail("a multi-line string cannot be a key");
      return literal_string();
    }
    const std::size_t start = i_;
    while (!eof() && bare_char(peek())) advance();
    if (i_ == start) fail("expected a key");
    return std::string(s_.substr(start, i_ - start));
  }
  std::vector<std::string> dotted_key() {
    std::vector<std::string> k;
    k.push_back(simple_key());
    while (true) {
      skip_ws();
      if (peek() != '.') break;
      advance();
      skip_ws();
      k.push_back(simple_key());
    }
    return k;
  }

  // ---- table navigation -------------------------------------------------------------------
  // Keys of each (non-inline) table, by the table's id (ids, not pointers: vectors reallocate).
  int new_table_id() {
    keys_.emplace_back();
    return static_cast<int>(keys_.size()) - 1;
  }
  TomlValue* child(TomlValue& parent, const std::string& key) {
    auto& k = keys_[static_cast<std::size_t>(parent.id)];
    const auto it = k.find(key);
    if (it == k.end()) return nullptr;
    return &parent.items[it->second].second;
  }
  TomlValue& add_child(TomlValue& parent, const std::string& key, TomlValue v) {
    keys_[static_cast<std::size_t>(parent.id)].emplace(key, parent.items.size());
    parent.items.emplace_back(key, std::move(v));
    return parent.items.back().second;
  }
  TomlValue table_at(int line, bool defined) {
    TomlValue t;
    t.type = TomlValue::Type::table;
    t.line = line;
    t.defined = defined;
    t.id = new_table_id();
    return t;
  }

  void header() {
    advance();  // '['
    const bool array = peek() == '[';
    if (array) advance();
    skip_ws();
    const std::vector<std::string> key = dotted_key();
    skip_ws();
    if (peek() != ']') fail("expected ']' to close the table header");
    advance();
    if (array) {
      if (peek() != ']') fail("expected ']]' to close the array-of-tables header");
      advance();
    }
    const int line = line_;
    TomlValue* t = &root_;
    for (std::size_t k = 0; k < key.size(); ++k) {
      const bool last = k + 1 == key.size();
      TomlValue* c = child(*t, key[k]);
      if (!c) {
        if (last && array) {
          TomlValue arr;
          arr.type = TomlValue::Type::array;
          arr.table_array = true;
          arr.line = line;
          c = &add_child(*t, key[k], std::move(arr));
        } else {
          c = &add_child(*t, key[k], table_at(line, last));
        }
      } else if (c->type == TomlValue::Type::array && c->table_array) {
        if (last && !array)
          fail("'" + join(key, k + 1) + "' is an array of tables, not a table", join(key, k + 1));
        if (!last) {
          // Continue in the last element of the array of tables.
          t = &c->items.back().second;
          continue;
        }
      } else if (c->type != TomlValue::Type::table || c->inline_table) {
        fail("'" + join(key, k + 1) + "' is already " + type_name(c->type) +
                 (c->inline_table ? " (an inline table cannot be extended)" : ""),
             join(key, k + 1));
      } else if (last) {
        if (array) fail("'" + join(key, k + 1) + "' is already a table", join(key, k + 1));
        if (c->defined) fail("table [" + join(key, k + 1) + "] defined twice", join(key, k + 1));
        c->defined = true;
      }
      if (last && array) {
        if (c->type != TomlValue::Type::array || !c->table_array)
          fail("'" + join(key, k + 1) + "' is not an array of tables", join(key, k + 1));
        c->items.emplace_back("", table_at(line, true));
        t = &c->items.back().second;
      } else {
        t = c;
      }
    }
    current_ = t;
    current_path_ = key;
  }

  // key = value into `table` (whose path is given, for messages).
  void key_value(TomlValue& table, const std::vector<std::string>& table_path) {
    const std::vector<std::string> key = dotted_key();
    skip_ws();
    if (peek() != '=') fail("expected '=' after the key '" + join(key, key.size()) + "'");
    advance();
    skip_ws();
    const Path path{table_path, key};
    TomlValue v = value(path);
    TomlValue* t = &table;
    for (std::size_t k = 0; k + 1 < key.size(); ++k) {
      TomlValue* c = child(*t, key[k]);
      if (!c) {
        c = &add_child(*t, key[k], table_at(v.line, false));
        c->defined = true;  // a dotted key defines the table; a later [header] may not
      } else if (c->type != TomlValue::Type::table || c->inline_table) {
        const std::vector<std::string> head(key.begin(), key.begin() + static_cast<std::ptrdiff_t>(k) + 1);
        const std::string where = Path{table_path, head}.str();
        fail("'" + where + "' is already " + type_name(c->type), where);
      }
      t = c;
    }
    if (child(*t, key.back())) fail("duplicate key '" + path.str() + "'", path.str());
    add_child(*t, key.back(), std::move(v));
  }

  // ---- values -----------------------------------------------------------------------------
  TomlValue value(const Path& path) {
    TomlValue v;
    v.line = line_;
    const char c = peek();
    if (c == '"') {
      v.type = TomlValue::Type::string;
      v.text = (peek(1) == '"' && peek(2) == '"') ? multiline_basic() : basic_string();
    } else if (c == '\'') {
      v.type = TomlValue::Type::string;
      v.text = (peek(1) == '\'' && peek(2) == '\'') ? multiline_literal() : literal_string();
    } else if (c == '[') {
      v.type = TomlValue::Type::array;
      advance();
      while (true) {
        skip_array_space();
        if (peek() == ']') break;
        if (eof()) fail("unterminated array", path.str());
        v.items.emplace_back("", value(path));
        skip_array_space();
        if (peek() == ',') {
          advance();
          continue;
        }
        if (eof()) fail("unterminated array", path.str());
        if (peek() != ']') fail("expected ',' or ']' in an array", path.str());
      }
      advance();
    } else if (c == '{') {
      v = inline_table(path);
    } else if (c == '\0' && eof()) {
      fail("expected a value", path.str());
    } else {
      scalar(v, path);
    }
    return v;
  }

  TomlValue inline_table(const Path& outer) {
    const std::vector<std::string> pathv = [&] {
      std::vector<std::string> a = outer.table;
      a.insert(a.end(), outer.key.begin(), outer.key.end());
      return a;
    }();
    const std::vector<std::string>& path = pathv;
    TomlValue t = table_at(line_, true);
    t.inline_table = true;
    advance();  // '{'
    skip_ws();
    if (peek() == '}') {
      advance();
      return t;
    }
    std::unordered_set<std::string> seen;
    while (true) {
      skip_ws();
      const std::vector<std::string> key = dotted_key();
      skip_ws();
      if (peek() != '=') fail("expected '=' in an inline table", join(path, path.size()));
      advance();
      skip_ws();
      std::vector<std::string> sub = path;
      sub.insert(sub.end(), key.begin(), key.end());
      TomlValue v = value(Path{path, key});
      TomlValue* cur = &t;
      std::string id;
      for (std::size_t k = 0; k < key.size(); ++k) {
        id += '\x1f';
        id += key[k];
        const bool last = k + 1 == key.size();
        TomlValue* c = nullptr;
        for (auto& [kk, vv] : cur->items)
          if (kk == key[k]) c = &vv;
        if (last) {
          if (c || !seen.insert(id).second)
            fail("duplicate key '" + join(sub, sub.size()) + "'", join(sub, sub.size()));
          cur->items.emplace_back(key[k], std::move(v));
          break;
        }
        if (!c) {
          seen.insert(id);
          TomlValue nt = table_at(line_, true);
          nt.inline_table = true;
          cur->items.emplace_back(key[k], std::move(nt));
          c = &cur->items.back().second;
        } else if (c->type != TomlValue::Type::table || c->inline_table) {
          fail("'" + join(sub, path.size() + k + 1) + "' is already " + type_name(c->type),
               join(sub, path.size() + k + 1));
        }
        cur = c;
      }
      skip_ws();
      if (peek() == ',') {
        advance();
        skip_ws();
        if (peek() == '}') fail("trailing comma in an inline table", join(path, path.size()));
        continue;
      }
      if (peek() == '}') {
        advance();
        return t;
      }
      fail("expected ',' or '}' in an inline table (an inline table is on one line)",
           join(path, path.size()));
    }
  }

  // Numbers, booleans, date-times: one token up to a delimiter, then classified.
  void scalar(TomlValue& v, const Path& path) {
    const std::size_t start = i_;
    while (!eof()) {
      const char c = peek();
      if (c == ',' || c == ']' || c == '}' || c == '#' || c == '\n' || c == '\r' || c == '\t') break;
      if (c == ' ') {
        // A date and a time may be separated by one space: 1979-05-27 07:32:00.
        const std::string_view sofar = s_.substr(start, i_ - start);
        if (sofar.size() == 10 && sofar[4] == '-' && sofar[7] == '-' && peek(1) >= '0' && peek(1) <= '9') {
          advance();
          continue;
        }
        break;
      }
      advance();
    }
    const std::string tok(s_.substr(start, i_ - start));
    if (tok.empty()) fail("expected a value", path.str());
    v.text = tok;
    if (tok == "true" || tok == "false") {
      v.type = TomlValue::Type::boolean;
      return;
    }
    if (is_integer(tok)) {
      v.type = TomlValue::Type::integer;
      return;
    }
    if (is_float(tok)) {
      v.type = TomlValue::Type::floating;
      return;
    }
    if (is_datetime(tok)) {
      v.type = TomlValue::Type::datetime;
      return;
    }
    i_ = start;
    fail("'" + tok + "' is not a TOML value (a string must be quoted)", path.str());
  }

  static bool digits(std::string_view t, bool (*ok)(char)) {
    if (t.empty() || t.front() == '_' || t.back() == '_') return false;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] == '_') {
        if (t[k + 1] == '_') return false;
        continue;
      }
      if (!ok(t[k])) return false;
    }
    return true;
  }
  static bool dec(char c) { return c >= '0' && c <= '9'; }
  static bool hex(char c) { return dec(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
  static bool oct(char c) { return c >= '0' && c <= '7'; }
  static bool bin(char c) { return c == '0' || c == '1'; }
  static bool is_integer(std::string_view t) {
    if (t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'o' || t[1] == 'b'))
      return digits(t.substr(2), t[1] == 'x' ? hex : t[1] == 'o' ? oct : bin);
    if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.remove_prefix(1);
    if (t.size() > 1 && t[0] == '0') return false;  // no leading zeros
    return digits(t, dec);
  }
  static bool is_float(std::string_view t) {
    if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.remove_prefix(1);
    if (t == "inf" || t == "nan") return true;
    const std::size_t e = t.find_first_of("eE");
    std::string_view mant = t.substr(0, e);
    const std::size_t dot = mant.find('.');
    std::string_view ip = mant.substr(0, dot);
    if (!digits(ip, dec) || (ip.size() > 1 && ip[0] == '0')) return false;
    if (dot != std::string_view::npos && !digits(mant.substr(dot + 1), dec)) return false;
    if (e != std::string_view::npos) {
      std::string_view ex = t.substr(e + 1);
      if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) ex.remove_prefix(1);
      if (!digits(ex, dec)) return false;
    }
    return dot != std::string_view::npos || e != std::string_view::npos;
  }
  static bool is_datetime(std::string_view t) {
    // Shape check only: digits with '-', ':', 'T', ' ', '.', 'Z', '+' in date/time positions.
    const bool date = t.size() >= 10 && dec(t[0]) && dec(t[3]) && t[4] == '-' && t[7] == '-';
    const bool time = t.size() >= 8 && dec(t[0]) && dec(t[1]) && t[2] == ':' && t[5] == ':';
    if (!date && !time) return false;
    for (char c : t)
      if (!(dec(c) || c == '-' || c == ':' || c == 'T' || c == 't' || c == ' ' || c == '.' ||
            c == 'Z' || c == 'z' || c == '+'))
        return false;
    return true;
  }

  // ---- strings ----------------------------------------------------------------------------
  void check_char(char c) const {
    const unsigned char u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t') || u == 0x7F) fail("control character in a string (use an escape)");
  }
  std::uint32_t unicode(int n) {
    std::uint32_t cp = 0;
    for (int k = 0; k < n; ++k) {
      const char c = peek();
      if (!hex(c)) fail("expected " + std::to_string(n) + " hexadecimal digits after \\" + (n == 4 ? "u" : "U"));
      cp = cp * 16 + static_cast<std::uint32_t>(dec(c) ? c - '0' : (c | 0x20) - 'a' + 10);
      advance();
    }
    if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) fail("escape is not a Unicode scalar value");
    return cp;
  }
  void escape(std::string& out) {
    advance();  // '\'
    const char c = peek();
    if (eof()) fail("unterminated string");
    advance();
    switch (c) {
      case 'b': out += '\b'; break;
      case 't': out += '\t'; break;
      case 'n': out += '\n'; break;
      case 'f': out += '\f'; break;
      case 'r': out += '\r'; break;
      case '"': out += '"'; break;
      case '\\': out += '\\'; break;
      case 'u': append_utf8(out, unicode(4)); break;
      case 'U': append_utf8(out, unicode(8)); break;
      default: fail(std::string("unknown escape \\") + c);
    }
  }
  std::string basic_string() {
    advance();  // '"'
    std::string out;
    while (true) {
      if (eof() || peek() == '\n' || peek() == '\r') fail("unterminated string");
      const char c = peek();
      if (c == '"') {
        advance();
        return out;
      }
      if (c == '\\') {
        escape(out);
        continue;
      }
      check_char(c);
      out += c;
      advance();
    }
  }
  std::string literal_string() {
    advance();  // '\''
    std::string out;
    while (true) {
      if (eof() || peek() == '\n' || peek() == '\r') fail("unterminated string");
      const char c = peek();
      if (c == '\'') {
        advance();
        return out;
      }
      check_char(c);
      out += c;
      advance();
    }
  }
  std::string multiline_basic() {
    advance();
    advance();
    advance();
    newline();  // a newline right after the opening delimiter is trimmed
    std::string out;
    while (true) {
      if (eof()) fail("unterminated multi-line string");
      if (peek() == '"' && peek(1) == '"' && peek(2) == '"') {
        // Up to two quotes may precede the closing delimiter.
        int extra = 0;
        while (peek(3 + static_cast<std::size_t>(extra)) == '"' && extra < 2) ++extra;
        for (int k = 0; k < extra; ++k) {
          out += '"';
          advance();
        }
        advance();
        advance();
        advance();
        return out;
      }
      if (peek() == '\\') {
        // Line-ending backslash: trims whitespace and newlines up to the next text.
        std::size_t k = 1;
        while (peek(k) == ' ' || peek(k) == '\t') ++k;
        if (peek(k) == '\n' || (peek(k) == '\r' && peek(k + 1) == '\n')) {
          advance();
          while (!eof() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r')) advance();
          continue;
        }
        escape(out);
        continue;
      }
      if (newline()) {
        out += '\n';
        continue;
      }
      check_char(peek());
      out += peek();
      advance();
    }
  }
  std::string multiline_literal() {
    advance();
    advance();
    advance();
    newline();
    std::string out;
    while (true) {
      if (eof()) fail("unterminated multi-line string");
      if (peek() == '\'' && peek(1) == '\'' && peek(2) == '\'') {
        int extra = 0;
        while (peek(3 + static_cast<std::size_t>(extra)) == '\'' && extra < 2) ++extra;
        for (int k = 0; k < extra; ++k) {
          out += '\'';
          advance();
        }
        advance();
        advance();
        advance();
        return out;
      }
      if (newline()) {
        out += '\n';
        continue;
      }
      check_char(peek());
      out += peek();
      advance();
    }
  }

  std::string_view s_;
  const std::string& file_;
  std::size_t i_ = 0, line_start_ = 0;
  int line_ = 1;
  TomlValue root_;
  TomlValue* current_ = nullptr;
  std::vector<std::string> current_path_;
  std::vector<std::unordered_map<std::string, std::size_t>> keys_;
};

}  // namespace

std::string toml_key(std::string_view key) {
  bool bare = !key.empty();
  for (char c : key) bare = bare && bare_char(c);
  if (bare) return std::string(key);
  std::string q = "\"";
  for (char c : key) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

TomlValue parse_toml(std::string_view text, const std::string& file) {
  return Parser(text, file).run();
}

}  // namespace fdi::detail

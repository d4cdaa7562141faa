#include "fdi/model/toml_document.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "fdi/core/did_you_mean.h"
#include "fdi/core/input_error.h"

namespace fdi {

const TomlValue* TomlValue::get(std::string_view key) const {
  if (type != Type::table) return nullptr;
  const auto it = std::lower_bound(index_.begin(), index_.end(), key,
                                   [this](std::uint32_t i, std::string_view k) { return items[i].first < k; });
  if (it == index_.end() || items[*it].first != key) return nullptr;
  return &items[*it].second;
}

const TomlValue* TomlValue::at_path(std::string_view path) const {
  const TomlValue* v = this;
  while (v) {
    const std::size_t dot = path.find('.');
    v = v->get(path.substr(0, dot));
    if (dot == std::string_view::npos) break;
    path.remove_prefix(dot + 1);
  }
  return v;
}

std::string type_name(const TomlValue& v) {
  switch (v.type) {
    case TomlValue::Type::string: return "a string";
    case TomlValue::Type::integer: return "an integer";
    case TomlValue::Type::floating: return "a number";
    case TomlValue::Type::boolean: return "a boolean";
    case TomlValue::Type::datetime: return "a date/time";
    case TomlValue::Type::array: return "an array";
    case TomlValue::Type::table: return "a table";
  }
  return "a value";
}

std::string toml_key(std::string_view key) {
  auto bare_char = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  };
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

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::string index_key(const std::string& key, std::size_t i) { return key + "[" + std::to_string(i + 1) + "]"; }
std::string sub_key(const std::string& key, std::string_view sub) {
  return key.empty() ? std::string(sub) : key + "." + std::string(sub);
}

// Copies a toml++ tree into TomlValues without recursion: every container's items are sized
// before its children are visited, so the pointers on the stack stay valid.
class TomlBuilder {
 public:
  explicit TomlBuilder(const std::string& file) : file_(file) {}

  TomlValue build(const toml::table& root) {
    TomlValue out;
    stack_.push_back({&root, &out, 0, -1, {}});
    while (!stack_.empty()) {
      const Item it = std::move(stack_.back());
      stack_.pop_back();
      visit(it);
    }
    return out;
  }

 private:
  struct Item {
    const toml::node* src;
    TomlValue* dst;
    int depth;
    int parent;        // frame of the container holding it (-1: the root)
    std::string step;  // its key in that container, "[i]" for an array element
  };
  struct Frame {
    int parent;
    std::string step;
  };

  std::string path(int frame, const std::string& last) const {
    std::vector<const std::string*> steps{&last};
    for (int f = frame; f >= 0; f = frames_[static_cast<std::size_t>(f)].parent)
      steps.push_back(&frames_[static_cast<std::size_t>(f)].step);
    std::string s;
    for (auto k = steps.rbegin(); k != steps.rend(); ++k) {
      if (!s.empty() && !(*k)->empty() && (**k)[0] != '[') s += '.';
      s += **k;
    }
    return s;
  }

  void visit(const Item& it) {
    const toml::node& n = *it.src;
    TomlValue& v = *it.dst;
    if (++count_ > TomlLimits::max_values)
      throw InputError(file_, path(it.parent, it.step),
                       "more than " + std::to_string(TomlLimits::max_values) + " values (TomlLimits::max_values)");
    if (it.depth > TomlLimits::max_depth)
      throw InputError(file_, path(it.parent, it.step),
                       "nested deeper than " + std::to_string(TomlLimits::max_depth) +
                           " tables and arrays (TomlLimits::max_depth)");
    v.line = static_cast<int>(n.source().begin.line);
    v.column = static_cast<int>(n.source().begin.column);
    switch (n.type()) {
      case toml::node_type::string:
        v.type = TomlValue::Type::string;
        v.text = n.as_string()->get();
        return;
      case toml::node_type::integer:
        v.type = TomlValue::Type::integer;
        v.integer = n.as_integer()->get();
        return;
      case toml::node_type::floating_point:
        v.type = TomlValue::Type::floating;
        v.floating = n.as_floating_point()->get();
        return;
      case toml::node_type::boolean:
        v.type = TomlValue::Type::boolean;
        v.boolean = n.as_boolean()->get();
        return;
      case toml::node_type::date:
      case toml::node_type::time:
      case toml::node_type::date_time: {
        v.type = TomlValue::Type::datetime;
        std::ostringstream s;
        if (const auto* d = n.as_date()) s << *d;
        if (const auto* t = n.as_time()) s << *t;
        if (const auto* dt = n.as_date_time()) s << *dt;
        v.text = s.str();
        return;
      }
      case toml::node_type::array: {
        v.type = TomlValue::Type::array;
        const toml::array& a = *n.as_array();
        const int frame = push_frame(it);
        v.items.resize(a.size());
        for (std::size_t i = a.size(); i-- > 0;)
          stack_.push_back({&a[i], &v.items[i].second, it.depth + 1, frame, "[" + std::to_string(i + 1) + "]"});
        return;
      }
      case toml::node_type::table: {
        v.type = TomlValue::Type::table;
        const toml::table& t = *n.as_table();
        const int frame = push_frame(it);
        std::vector<std::pair<const toml::key*, const toml::node*>> entries;
        entries.reserve(t.size());
        for (auto&& [k, c] : t) entries.emplace_back(&k, &c);
        // toml++ keeps a table sorted by key; the readers want file order.
        std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
          const auto& sa = a.first->source().begin;
          const auto& sb = b.first->source().begin;
          return sa.line != sb.line ? sa.line < sb.line : sa.column < sb.column;
        });
        v.items.resize(entries.size());
        v.index_.resize(entries.size());
        for (std::size_t i = 0; i < entries.size(); ++i) {
          const toml::key& k = *entries[i].first;
          if (k.str().size() > TomlLimits::max_key_bytes)
            throw InputError(file_, path(frame, ""),
                             "a key longer than " + std::to_string(TomlLimits::max_key_bytes) +
                                 " bytes (TomlLimits::max_key_bytes)");
          v.items[i].first = std::string(k.str());
          v.items[i].second.key_line = static_cast<int>(k.source().begin.line);
          v.index_[i] = static_cast<std::uint32_t>(i);
        }
        std::sort(v.index_.begin(), v.index_.end(),
                  [&v](std::uint32_t a, std::uint32_t b) { return v.items[a].first < v.items[b].first; });
        for (std::size_t i = entries.size(); i-- > 0;)
          stack_.push_back({entries[i].second, &v.items[i].second, it.depth + 1, frame, toml_key(v.items[i].first)});
        return;
      }
      default:
        throw InputError(file_, path(it.parent, it.step), "unsupported TOML value");
    }
  }

  int push_frame(const Item& it) {
    frames_.push_back({it.parent, it.step});
    return static_cast<int>(frames_.size()) - 1;
  }

  const std::string& file_;
  std::vector<Item> stack_;
  std::vector<Frame> frames_;
  std::size_t count_ = 0;
};

// The nesting depth of the document, from its text, as TomlBuilder counts it (a table header's
// parts, an array of tables and its element, dotted keys one level per part, arrays and inline
// tables), checked before toml++ sees the text: toml++ bounds nested arrays and inline tables
// (256) but not dotted keys or headers, and builds and destroys its tree recursively (a dotted key
// of 10^6 parts crashed it). The scan is one pass without recursion; it reads only what decides
// the depth (keys, brackets, strings, comments) and leaves every syntax error to toml++: where it
// cannot follow the text it skips to the next line.
class NestingScan {
 public:
  NestingScan(std::string_view text, const std::string& file) : s_(text), file_(file) {}

  void run() {
    if (at("\xEF\xBB\xBF")) i_ = 3;  // a UTF-8 byte order mark
    while (i_ < s_.size()) {
      skip_blank();
      if (i_ >= s_.size()) break;
      const char c = s_[i_];
      if (c == '\n' || c == '#') {
        next_line();
      } else if (c == '[') {
        header();
      } else {
        key_value(header_depth_, header_path_);
      }
    }
  }

 private:
  static constexpr int kMax = TomlLimits::max_depth;

  [[noreturn]] void too_deep(const std::string& key) const {
    throw InputError(file_, key,
                     "nested deeper than " + std::to_string(kMax) + " tables and arrays (TomlLimits::max_depth) (line " +
                         std::to_string(line_) + ")");
  }
  bool at(char c) const { return i_ < s_.size() && s_[i_] == c; }
  bool at(std::string_view w) const { return s_.substr(i_, w.size()) == w; }
  void skip_blank() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  // Blanks, newlines and comments (inside an array).
  void skip_space() {
    for (;;) {
      skip_blank();
      if (at('\n')) {
        ++i_;
        ++line_;
      } else if (at('#')) {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
      } else {
        return;
      }
    }
  }
  void next_line() {
    while (i_ < s_.size() && s_[i_] != '\n') ++i_;
    if (i_ < s_.size()) {
      ++i_;
      ++line_;
    }
  }
  // A string of any of the four kinds at i_; its content when `out` is given.
  void string(std::string* out) {
    const char q = s_[i_];
    const bool multi = at(q == '"' ? std::string_view("\"\"\"") : std::string_view("'''"));
    i_ += multi ? 3 : 1;
    const std::size_t start = i_;
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\\' && q == '"') {
        if (i_ + 1 < s_.size() && s_[i_ + 1] == '\n') ++line_;
        i_ += 2;
        continue;
      }
      if (c == '\n') {
        if (!multi) break;  // toml++ reports the unterminated string
        ++line_;
      }
      if (c == q && (!multi || (i_ + 2 < s_.size() && s_[i_ + 1] == q && s_[i_ + 2] == q))) {
        if (out) *out = std::string(s_.substr(start, i_ - start));
        i_ += multi ? 3 : 1;
        while (multi && at(q)) ++i_;  // up to two quotes of the content before the closing ones
        return;
      }
      ++i_;
    }
  }
  // One part of a key (bare or quoted), appended to `path`; false when there is none.
  bool part(std::string& path) {
    skip_blank();
    std::string name;
    if (at('"') || at('\'')) {
      string(&name);
    } else {
      const std::size_t b = i_;
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' || s_[i_] == '-'))
        ++i_;
      if (b == i_) return false;
      name = std::string(s_.substr(b, i_ - b));
    }
    path = sub_key(path, toml_key(name));
    skip_blank();
    return true;
  }
  // A dotted key in a table at `depth`: one level per part.
  bool key(int& depth, std::string& path) {
    for (;;) {
      if (!part(path)) return false;
      if (++depth > kMax) too_deep(path);
      if (!at('.')) return true;
      ++i_;
    }
  }
  // [a.b] or [[a.b]]: the depth of its table. A part that names an array of tables stands for the
  // array and its last element (two levels), as does the last part of [[...]].
  void header() {
    const bool array = at("[[");
    i_ += array ? 2 : 1;
    int depth = 0;
    std::string path;
    for (;;) {
      if (!part(path)) return next_line();
      const bool last = at(']');
      depth += (last && array) || (!last && arrays_.count(path)) ? 2 : 1;
      if (depth > kMax) too_deep(path);
      if (last) break;
      if (!at('.')) return next_line();
      ++i_;
    }
    if (array) arrays_.insert(path);
    header_depth_ = depth;
    header_path_ = path;
    next_line();
  }
  // `key = value` in a table at `depth` (the header's, or an inline table's).
  void key_value(int depth, const std::string& path) {
    std::string p = path;
    if (!key(depth, p)) return next_line();
    skip_blank();
    if (!at('=')) return next_line();
    ++i_;
    value(depth, p);
  }
  // A value at `depth` and its nested arrays and inline tables, with an explicit stack.
  void value(int depth, const std::string& path) {
    struct Open {
      char close;
      int depth;
      std::string path;
      std::size_t count;
    };
    std::vector<Open> open;
    std::string p = path;
    for (;;) {
      // A value begins.
      open.empty() ? skip_blank() : skip_space();
      if (at('[')) {
        ++i_;
        open.push_back({']', depth, p, 0});
      } else if (at('{')) {
        ++i_;
        open.push_back({'}', depth, p, 0});
      } else if (at('"') || at('\'')) {
        string(nullptr);
      } else {
        while (i_ < s_.size() && std::string_view(",]}#\n").find(s_[i_]) == std::string_view::npos) ++i_;
      }
      // What follows it: a closing bracket, a separator, or the next element.
      for (;;) {
        if (open.empty()) return next_line();
        Open& o = open.back();
        o.close == ']' ? skip_space() : skip_blank();
        if (at(o.close)) {
          ++i_;
          open.pop_back();
          continue;
        }
        if (at(',')) {
          ++i_;
          if (o.close == '}') skip_blank();
        } else if (o.count > 0 || i_ >= s_.size()) {
          return next_line();  // not a value toml++ will accept
        }
        if (o.close == ']' && (skip_space(), at(']'))) continue;  // a trailing comma
        if (o.close == '}' && at('}')) continue;
        ++o.count;
        if (o.close == ']') {
          depth = o.depth + 1;
          p = o.path + "[" + std::to_string(o.count) + "]";
          if (depth > kMax) too_deep(p);
          break;
        }
        depth = o.depth;
        p = o.path;
        if (!key(depth, p)) return next_line();
        skip_blank();
        if (!at('=')) return next_line();
        ++i_;
        break;
      }
    }
  }

  std::string_view s_;
  const std::string& file_;
  std::size_t i_ = 0;
  int line_ = 1;
  int header_depth_ = 0;
  std::string header_path_;
  std::set<std::string> arrays_;  // the paths of [[headers]], as sub_key() writes them
};

TomlValue parse_toml(std::string_view text, const std::string& file) {
  if (text.size() > TomlLimits::max_bytes)
    throw InputError(file, "",
                     "larger than " + std::to_string(TomlLimits::max_bytes >> 20) + " MiB (TomlLimits::max_bytes)");
  NestingScan(text, file).run();
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, "",
                     "TOML syntax error at line " + std::to_string(e.source().begin.line) + ", column " +
                         std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
  return TomlBuilder(file).build(root);
}

// ---- TomlReader --------------------------------------------------------------------------------

void TomlReader::fail(const std::string& key, const std::string& problem, const TomlValue* at) const {
  throw InputError(file_, key, problem + line(at));
}

std::string TomlReader::line(const TomlValue* v) {
  if (!v || v->line <= 0) return "";
  return " (line " + std::to_string(v->line) + ")";
}

void TomlReader::check_keys(const TomlValue& t, const std::string& prefix,
                            std::initializer_list<std::string_view> known) const {
  for (const auto& [name, v] : t.items) {
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    const int ln = v.key_line > 0 ? v.key_line : v.line;
    throw InputError(file_, sub_key(prefix, name),
                     "unknown key" + did_you_mean(name, known) + (ln > 0 ? " (line " + std::to_string(ln) + ")" : ""));
  }
}

double TomlReader::number(const TomlValue& v, const std::string& key) const {
  if (v.is_integer()) return static_cast<double>(v.integer);
  if (v.is_floating_point()) {
    if (!std::isfinite(v.floating)) fail(key, "is " + format_number(v.floating) + ", expected a finite number", &v);
    return v.floating;
  }
  fail(key, "expected a number, found " + type_name(v), &v);
}
double TomlReader::number(const TomlValue& t, std::string_view k, const std::string& key, double dflt) const {
  const TomlValue* v = t.get(k);
  return v ? number(*v, key) : dflt;
}
long TomlReader::integer(const TomlValue& v, const std::string& key) const {
  if (!v.is_integer()) fail(key, "expected an integer, found " + type_name(v), &v);
  return static_cast<long>(v.integer);
}
long TomlReader::integer(const TomlValue& t, std::string_view k, const std::string& key, long dflt) const {
  const TomlValue* v = t.get(k);
  return v ? integer(*v, key) : dflt;
}
int TomlReader::integer_in(const TomlValue& v, const std::string& key, int lo, int hi) const {
  const long x = integer(v, key);
  if (x < lo || x > hi) fail(key, "must be in " + std::to_string(lo) + " .. " + std::to_string(hi), &v);
  return static_cast<int>(x);
}
int TomlReader::integer_in(const TomlValue& t, std::string_view k, const std::string& key, int dflt, int lo,
                           int hi) const {
  const TomlValue* v = t.get(k);
  return v ? integer_in(*v, key, lo, hi) : dflt;
}
std::string TomlReader::string(const TomlValue& v, const std::string& key) const {
  if (!v.is_string()) fail(key, "expected a string, found " + type_name(v), &v);
  return v.text;
}
std::string TomlReader::string(const TomlValue& t, std::string_view k, const std::string& key,
                               const std::string& dflt) const {
  const TomlValue* v = t.get(k);
  return v ? string(*v, key) : dflt;
}
bool TomlReader::boolean(const TomlValue& t, std::string_view k, const std::string& key, bool dflt) const {
  const TomlValue* v = t.get(k);
  if (!v) return dflt;
  if (!v->is_boolean()) fail(key, "expected true or false, found " + type_name(*v), v);
  return v->boolean;
}
const TomlValue& TomlReader::array(const TomlValue& v, const std::string& key, const std::string& what) const {
  if (!v.is_array()) fail(key, "expected " + what + ", found " + type_name(v), &v);
  return v;
}
const TomlValue& TomlReader::table(const TomlValue& v, const std::string& key) const {
  if (!v.is_table()) fail(key, "expected a table, found " + type_name(v), &v);
  return v;
}
std::vector<std::string> TomlReader::strings(const TomlValue& v, const std::string& key) const {
  const TomlValue& a = array(v, key, "an array of strings");
  std::vector<std::string> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(string(a[i], index_key(key, i)));
  return out;
}

}  // namespace fdi

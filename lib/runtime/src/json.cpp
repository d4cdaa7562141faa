#include "json.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unordered_set>

#include "fdi/runtime/design.h"
#include "fdi/runtime/load_design.h"

namespace fdi::runtime::detail {

const Json* Json::find(std::string_view key) const {
  for (const auto& [k, v] : members)
    if (k == key) return &v;
  return nullptr;
}

const char* type_name(Json::Type t) {
  switch (t) {
    case Json::Type::null: return "null";
    case Json::Type::boolean: return "a boolean";
    case Json::Type::number: return "a number";
    case Json::Type::string: return "a string";
    case Json::Type::array: return "an array";
    case Json::Type::object: return "an object";
  }
  return "?";
}

namespace {


class Parser {
 public:
  Parser(std::string_view s, const std::string& file) : s_(s), file_(file) {}

  Json document() {
    skip_ws();
    Json v = value(0);
    skip_ws();
    if (pos_ != s_.size()) fail("unexpected text after the end of the document");
    return v;
  }

 private:
  struct Seg {
    std::string key;
    long index = -1;
  };

  [[noreturn]] void fail(const std::string& what) const {
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < pos_ && i < s_.size(); ++i) {
      if (s_[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string path;
    for (const auto& seg : path_) {
      if (seg.index >= 0) {
        path += "[" + std::to_string(seg.index) + "]";
      } else {
        if (!path.empty()) path += ".";
        path += seg.key;
      }
    }
    throw DesignError(file_, path.empty() ? std::string("(document)") : path,
                      what + " (line " + std::to_string(line) + ", column " +
                          std::to_string(col) + ")");
  }

  bool eof() const { return pos_ >= s_.size(); }
  char peek() const { return eof() ? '\0' : s_[pos_]; }

  void skip_ws() {
    while (!eof()) {
      const char c = s_[pos_];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r')
        ++pos_;
      else
        break;
    }
  }

  void expect(char c, const char* what) {
    if (eof()) fail(std::string("unexpected end of input: expected ") + what);
    if (s_[pos_] != c) fail(std::string("expected ") + what);
    ++pos_;
  }

  Json value(int depth) {
    if (depth > JsonLimits::max_depth)
      fail("nesting deeper than " + std::to_string(JsonLimits::max_depth) + " levels (JsonLimits::max_depth)");
    if (eof()) fail("unexpected end of input: expected a value");
    const char c = s_[pos_];
    Json v;
    switch (c) {
      case '{': return object(depth);
      case '[': return array(depth);
      case '"':
        v.type = Json::Type::string;
        v.text = string();
        return v;
      case 't': literal("true"); v.type = Json::Type::boolean; v.boolean = true; return v;
      case 'f': literal("false"); v.type = Json::Type::boolean; return v;
      case 'n': literal("null"); return v;
      default:
        if (c == '-' || (c >= '0' && c <= '9')) return number_value();
        if (c == 'N' || c == 'I' || c == '+')
          fail("not a JSON number (NaN, Infinity and a leading + are not JSON; a design "
               "holds finite numbers only)");
        fail(std::string("unexpected character '") + c + "'");
    }
  }

  void literal(const char* word) {
    const std::size_t n = std::strlen(word);
    if (s_.substr(pos_, n) != word) {
      if (s_.size() - pos_ < n && s_.substr(pos_) == std::string_view(word).substr(0, s_.size() - pos_))
        fail("unexpected end of input in a literal");
      fail("invalid literal");
    }
    pos_ += n;
  }

  Json number_value() {
    const std::size_t start = pos_;
    bool integer = true;
    if (peek() == '-') ++pos_;
    if (eof()) fail("unexpected end of input in a number");
    if (peek() == '0') {
      ++pos_;
    } else if (peek() >= '1' && peek() <= '9') {
      while (!eof() && std::isdigit(static_cast<unsigned char>(peek()))) ++pos_;
    } else {
      fail("invalid number");
    }
    if (peek() == '.') {
      integer = false;
      ++pos_;
      if (eof()) fail("unexpected end of input in a number");
      if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("invalid number: digit expected after '.'");
      while (!eof() && std::isdigit(static_cast<unsigned char>(peek()))) ++pos_;
    }
    if (peek() == 'e' || peek() == 'E') {
      integer = false;
      ++pos_;
      if (peek() == '+' || peek() == '-') ++pos_;
      if (eof()) fail("unexpected end of input in a number");
      if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("invalid number: digit expected in the exponent");
      while (!eof() && std::isdigit(static_cast<unsigned char>(peek()))) ++pos_;
    }
    Json v;
    v.type = Json::Type::number;
    v.integer = integer;
    v.text = std::string(s_.substr(start, pos_ - start));
    const char* b = s_.data() + start;
    const char* e = s_.data() + pos_;
    auto [p, ec] = std::from_chars(b, e, v.number);
    if (ec == std::errc::result_out_of_range) {
      // Too small is a finite 0 (underflow); too large (overflow) is not finite.
      const std::string_view lit(b, static_cast<std::size_t>(e - b));
      const std::size_t ex = lit.find_first_of("eE");
      const bool underflow = ex != std::string_view::npos && ex + 1 < lit.size() && lit[ex + 1] == '-';
      v.finite = underflow;
      v.number = underflow ? 0.0 : (*b == '-' ? -HUGE_VAL : HUGE_VAL);
    } else if (ec != std::errc() || p != e) {
      fail("invalid number");
    }
    if (!std::isfinite(v.number)) v.finite = false;
    return v;
  }

  static void put_utf8(std::string& out, unsigned cp) {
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

  unsigned hex4() {
    if (s_.size() - pos_ < 4) fail("unexpected end of input in a \\u escape");
    unsigned cp = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = s_[pos_++];
      cp <<= 4;
      if (c >= '0' && c <= '9') cp |= static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f') cp |= static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') cp |= static_cast<unsigned>(c - 'A' + 10);
      else fail("invalid \\u escape");
    }
    return cp;
  }

  std::string string() {
    expect('"', "'\"'");
    std::string out;
    while (true) {
      if (eof()) fail("unexpected end of input in a string");
      const unsigned char c = static_cast<unsigned char>(s_[pos_]);
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (c < 0x20) fail("control character in a string");
      if (c == '\\') {
        ++pos_;
        if (eof()) fail("unexpected end of input in a string");
        const char e = s_[pos_++];
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case 'u': {
            unsigned cp = hex4();
            if (cp >= 0xD800 && cp <= 0xDBFF) {
              if (s_.substr(pos_, 2) != "\\u") fail("unpaired surrogate in a \\u escape");
              pos_ += 2;
              const unsigned lo = hex4();
              if (lo < 0xDC00 || lo > 0xDFFF) fail("unpaired surrogate in a \\u escape");
              cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
              fail("unpaired surrogate in a \\u escape");
            }
            put_utf8(out, cp);
            break;
          }
          default: --pos_; fail("invalid escape in a string");
        }
        continue;
      }
      // UTF-8: validate the sequence length and continuation bytes.
      std::size_t n = 0;
      if (c < 0x80) n = 1;
      else if ((c & 0xE0) == 0xC0 && c >= 0xC2) n = 2;
      else if ((c & 0xF0) == 0xE0) n = 3;
      else if ((c & 0xF8) == 0xF0 && c <= 0xF4) n = 4;
      else fail("invalid UTF-8 in a string");
      if (s_.size() - pos_ < n) fail("unexpected end of input in a string");
      for (std::size_t i = 1; i < n; ++i)
        if ((static_cast<unsigned char>(s_[pos_ + i]) & 0xC0) != 0x80) fail("invalid UTF-8 in a string");
      out.append(s_.substr(pos_, n));
      pos_ += n;
    }
  }

  Json array(int depth) {
    expect('[', "'['");
    Json v;
    v.type = Json::Type::array;
    skip_ws();
    if (peek() == ']') {
      ++pos_;
      return v;
    }
    while (true) {
      path_.push_back({{}, static_cast<long>(v.items.size())});
      skip_ws();
      v.items.push_back(value(depth + 1));
      skip_ws();
      path_.pop_back();
      if (eof()) {
        path_.push_back({{}, static_cast<long>(v.items.size() - 1)});
        fail("unexpected end of input: expected ',' or ']'");
      }
      if (peek() == ',') {
        ++pos_;
        skip_ws();
        if (peek() == ']') fail("trailing comma in an array");
        continue;
      }
      if (peek() == ']') {
        ++pos_;
        return v;
      }
      fail("expected ',' or ']' in an array");
    }
  }

  Json object(int depth) {
    expect('{', "'{'");
    Json v;
    v.type = Json::Type::object;
    skip_ws();
    if (peek() == '}') {
      ++pos_;
      return v;
    }
    // The keys seen so far, hashed: a scan of the members per key was quadratic (400,000 keys in
    // 4.5 MB of text took > 2 minutes); a short object is still scanned (no allocation).
    std::unordered_set<std::string> seen;
    constexpr std::size_t kScanned = 16;
    while (true) {
      skip_ws();
      if (eof()) fail("unexpected end of input: expected a key");
      if (peek() != '"') fail("expected a key (a string)");
      std::string key = string();
      bool duplicate = false;
      if (v.members.size() < kScanned) {
        for (const auto& m : v.members) duplicate = duplicate || m.key == key;
      } else {
        if (seen.empty())
          for (const auto& m : v.members) seen.insert(m.key);
        duplicate = !seen.insert(key).second;
      }
      if (duplicate) {
        path_.push_back({key, -1});
        fail("duplicate key");
      }
      path_.push_back({key, -1});
      skip_ws();
      expect(':', "':'");
      skip_ws();
      Json item = value(depth + 1);
      skip_ws();
      if (eof()) fail("unexpected end of input: expected ',' or '}'");
      path_.pop_back();
      v.members.emplace_back(std::move(key), std::move(item));
      if (peek() == ',') {
        ++pos_;
        skip_ws();
        if (peek() == '}') fail("trailing comma in an object");
        continue;
      }
      if (peek() == '}') {
        ++pos_;
        return v;
      }
      fail("expected ',' or '}' in an object");
    }
  }

  std::string_view s_;
  const std::string& file_;
  std::size_t pos_ = 0;
  std::vector<Seg> path_;
};

}  // namespace

Json parse_json(std::string_view text, const std::string& file) {
  if (text.size() > JsonLimits::max_bytes)
    throw DesignError(file, "(document)",
                      "larger than " + std::to_string(JsonLimits::max_bytes >> 20) + " MiB (JsonLimits::max_bytes)");
  return Parser(text, file).document();
}

std::string quote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  if (x == std::floor(x) && std::fabs(x) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", x);
    if (x == 0 && std::signbit(x)) return "-0.0";
    return buf;
  }
  char buf[40];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
  (void)ec;
  return std::string(buf, p);
}

std::string dump(const Json& j) {
  switch (j.type) {
    case Json::Type::null: return "null";
    case Json::Type::boolean: return j.boolean ? "true" : "false";
    case Json::Type::number: return j.text;
    case Json::Type::string: return quote(j.text);
    case Json::Type::array: {
      std::string s = "[";
      for (std::size_t i = 0; i < j.items.size(); ++i) {
        if (i) s += ",";
        s += dump(j.items[i]);
      }
      return s + "]";
    }
    case Json::Type::object: {
      std::string s = "{";
      for (std::size_t i = 0; i < j.members.size(); ++i) {
        if (i) s += ",";
        s += quote(j.members[i].key) + ":" + dump(j.members[i].value);
      }
      return s + "}";
    }
  }
  return "null";
}

}  // namespace fdi::runtime::detail

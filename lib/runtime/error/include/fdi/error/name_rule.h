// The name rule of every reader, engine and runtime alike (header-only, in fdi::error, the one
// target both link, so there is one text of it): a name is 1 to kMaxNameBytes (255) bytes of
// well-formed UTF-8 without control characters (U+0000-U+001F, U+007F, U+0080-U+009F), without
// ',' and '"' (the separator and the quote of the CSV headers and the C string literals the outputs
// write), and without a leading or trailing space. name_problem() returns "" for a valid name, else
// the problem, e.g. `the name "a,b" contains ','` (non-printable bytes shown as \xNN).
// fdi/core/name_rule.h (engine) and fdi/runtime/name_rule.h (runtime) give it their namespaces.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace fdi::names {

inline constexpr std::size_t kMaxNameBytes = 255;

namespace detail {

// The name as it may appear in a one-line message: printable ASCII kept, '"' and '\' escaped,
// every other byte as \xNN; at most 64 bytes of the name shown.
inline std::string shown(std::string_view s) {
  static const char* hex = "0123456789abcdef";
  std::string out = "\"";
  const std::size_t n = s.size() < 64 ? s.size() : 64;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 0xF];
    }
  }
  if (n < s.size()) out += "...";
  return out + "\"";
}

// Length of the well-formed UTF-8 sequence at s[i] (RFC 3629: no overlong forms, no
// surrogates, at most U+10FFFF), 0 if there is none.
inline std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  std::size_t len = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) len = 2;
  else if (c == 0xE0) len = 3, lo = 0xA0;
  else if (c >= 0xE1 && c <= 0xEC) len = 3;
  else if (c == 0xED) len = 3, hi = 0x9F;
  else if (c >= 0xEE && c <= 0xEF) len = 3;
  else if (c == 0xF0) len = 4, lo = 0x90;
  else if (c >= 0xF1 && c <= 0xF3) len = 4;
  else if (c == 0xF4) len = 4, hi = 0x8F;
  else return 0;
  if (i + len > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < len; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return len;
}

}  // namespace detail

inline std::string name_problem(std::string_view name) {
  if (name.empty()) return "empty name";
  if (name.size() > kMaxNameBytes)
    return "the name " + detail::shown(name) + " is " + std::to_string(name.size()) + " bytes, more than the limit of " +
           std::to_string(kMaxNameBytes);
  if (name.front() == ' ') return "the name " + detail::shown(name) + " begins with a space";
  if (name.back() == ' ') return "the name " + detail::shown(name) + " ends with a space";
  for (std::size_t i = 0; i < name.size();) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c < 0x20 || c == 0x7F) return "the name " + detail::shown(name) + " contains a control character";
    if (c == ',') return "the name " + detail::shown(name) + " contains ','";
    if (c == '"') return "the name " + detail::shown(name) + " contains '\"'";
    const std::size_t len = detail::utf8_length(name, i);
    if (len == 0) return "the name " + detail::shown(name) + " is not valid UTF-8";
    if (len == 2 && c == 0xC2 && static_cast<unsigned char>(name[i + 1]) < 0xA0)
      return "the name " + detail::shown(name) + " contains a control character";  // U+0080-U+009F
    i += len;
  }
  return "";
}

}  // namespace fdi::names

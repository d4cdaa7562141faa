#include "fdi/core/text_format.h"

#include <cstdio>

namespace fdi {

std::string xml_escape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string quote_excerpt(std::string_view s, std::size_t max_chars) {
  std::string o = "\"";
  std::size_t chars = 0;  // UTF-8 characters begun (continuation bytes 10xxxxxx do not count)
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if ((c & 0xC0) != 0x80 && chars++ == max_chars) {
      o += "...";
      break;
    }
    if (c == '"' || c == '\\') {
      o += '\\';
      o += static_cast<char>(c);
    } else if (c == '\n') {
      o += "\\n";
    } else if (c == '\t') {
      o += "\\t";
    } else if (c < 0x20 || c == 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02X", static_cast<unsigned>(c));
      o += b;
    } else {
      o += static_cast<char>(c);
    }
  }
  return o + "\"";
}

std::string format_double(const char* printf_format, double x) {
  char b[64];
  // The callers' format strings are checked against one double by the header's format attribute.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
  const int n = std::snprintf(b, sizeof b, printf_format, x);
#pragma GCC diagnostic pop
  return n < 0 ? std::string() : std::string(b, static_cast<std::size_t>(n) < sizeof b ? static_cast<std::size_t>(n) : sizeof b - 1);
}

}  // namespace fdi

// Small text formatting shared by the writers of SVG plots and reports.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace fdi {

// `s` as XML/SVG character data or attribute value: & < > " ' as entities.
std::string xml_escape(std::string_view s);

// `s` between double quotes for a one-line message: '"', '\\' and control characters escaped
// (\n, \t, \x01), cut after `max_chars` characters of `s` with "..." (an expression of 80 KB
// quoted whole made a message of 80 KB).
std::string quote_excerpt(std::string_view s, std::size_t max_chars = 60);

// One double through a printf conversion, e.g. format_double("%.4g", x).
[[gnu::format(printf, 1, 0)]] std::string format_double(const char* printf_format, double x);

}  // namespace fdi

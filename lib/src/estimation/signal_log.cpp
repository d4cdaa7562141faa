#include "fdi/estimation/signal_log.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "fdi/core/input_error.h"

namespace fdi::estimation {
namespace {

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r' || s[b] == '"')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r' || s[e - 1] == '"')) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> f;
  std::size_t b = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      f.push_back(trim(line.substr(b, i - b)));
      b = i + 1;
    }
  return f;
}

}  // namespace

Index SignalLog::column(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<Index>(i);
  return -1;
}

SignalLog parse_signal_log(std::string_view text, const std::string& file) {
  SignalLog log;
  std::vector<std::vector<double>> rows;
  std::size_t pos = 0, lineno = 0;
  std::size_t ncol = 0;
  auto fail = [&](const std::string& p) -> void { throw InputError(file, "line " + std::to_string(lineno), p); };
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++lineno;
    if (trim(line).empty()) continue;
    const auto f = split(line);
    if (log.names.empty() && ncol == 0) {
      if (f.empty() || f[0] != "time") fail("the first column must be \"time\"");
      std::set<std::string> seen;
      for (std::size_t i = 1; i < f.size(); ++i) {
        if (f[i].empty()) fail("column " + std::to_string(i + 1) + " has no name");
        if (!seen.insert(f[i]).second) fail("column \"" + f[i] + "\" appears twice");
        log.names.push_back(f[i]);
      }
      ncol = f.size();
      continue;
    }
    if (f.size() != ncol) fail(std::to_string(f.size()) + " fields, the header has " + std::to_string(ncol));
    std::vector<double> r(ncol);
    for (std::size_t i = 0; i < ncol; ++i) {
      const std::string& c = f[i];
      if (c.empty() || c == "nan" || c == "NaN" || c == "NA") {
        if (i == 0) fail("the time is missing");
        r[i] = std::nan("");
        continue;
      }
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(c.c_str(), &end);
      if (end == c.c_str() || *end != '\0') fail("\"" + c + "\" is not a number (column " + std::to_string(i + 1) + ")");
      r[i] = v;
    }
    if (!std::isfinite(r[0])) fail("the time must be finite");
    if (!rows.empty() && !(r[0] > rows.back()[0])) fail("times must increase");
    rows.push_back(std::move(r));
  }
  if (ncol == 0) throw InputError(file, "", "empty log (no header row)");
  const Index N = static_cast<Index>(rows.size()), m = static_cast<Index>(ncol) - 1;
  log.time.resize(N);
  log.values.resize(N, m);
  for (Index k = 0; k < N; ++k) {
    log.time(k) = rows[static_cast<std::size_t>(k)][0];
    for (Index j = 0; j < m; ++j) log.values(k, j) = rows[static_cast<std::size_t>(k)][static_cast<std::size_t>(j) + 1];
  }
  return log;
}

SignalLog read_signal_log(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot read the file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_signal_log(ss.str(), path);
}

}  // namespace fdi::estimation

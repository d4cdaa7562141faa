#include "cli.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <limits>

namespace fdi::cli {

namespace {
std::vector<std::pair<int, AddCommand>>& registry() {
  static std::vector<std::pair<int, AddCommand>> r;
  return r;
}
}  // namespace

bool register_command(int order, AddCommand add) {
  registry().emplace_back(order, add);
  return true;
}

void add_registered_commands(CLI::App& app) {
  auto r = registry();
  std::stable_sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, add] : r) add(app);
}

namespace {
// CLI11 2.1 converts an integer with strtoll/strtoull in base 0 (so "0x10" is 16, "010" is 8)
// without looking at errno (so 99999999999999999999 saturates to INT64_MAX, and an unsigned "-1"
// wraps), and a floating value with strtold (hex floats "0x1p3", "inf", "nan"). This validator
// lets through only a decimal number as a whole: [-+]?[0-9]+ within 64 bits for INT (leading zeros
// dropped, so that base 0 reads it as decimal), +?[0-9]+ for UINT; [-+]?digits[.digits][e[-+]digits]
// or [-+]inf / infinity for FLOAT (no hex, no nan; an infinite value is left to the option's own
// finiteness check). A narrower target type is range-checked by CLI11 ("Could not convert").
std::string strict_number(std::string& s, const std::string& type) {
  const bool integral = type == "INT" || type == "UINT";
  std::size_t i = 0;
  const bool sign = !s.empty() && (s[0] == '+' || s[0] == '-');
  if (sign) {
    if (s[0] == '-' && type == "UINT") return "not a whole number >= 0: '" + s + "'";
    i = 1;
  }
  const auto digits = [&s](std::size_t from) {
    std::size_t k = from;
    while (k < s.size() && s[k] >= '0' && s[k] <= '9') ++k;
    return k;
  };
  std::size_t k = digits(i);
  if (integral) {
    if (k == i || k != s.size()) return "not a decimal integer: '" + s + "'";
    std::size_t first = i;
    while (first + 1 < s.size() && s[first] == '0') ++first;  // "010" is ten, not octal eight
    s = s.substr(0, i) + s.substr(first);
    errno = 0;
    if (type == "UINT")
      (void)std::strtoull(s.c_str(), nullptr, 10);
    else
      (void)std::strtoll(s.c_str(), nullptr, 10);
    if (errno == ERANGE) return "out of range: '" + s + "'";
    return {};
  }
  // inf / infinity (any case) and a decimal overflow (1e999) go to the option's own check, which
  // names what the option needs ("--atol: must be a finite number >= 0"); nan is never a value.
  std::string word = s.substr(i);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (word == "inf" || word == "infinity") return {};
  bool mantissa = k > i;
  if (k < s.size() && s[k] == '.') {
    const std::size_t f = digits(k + 1);
    mantissa = mantissa || f > k + 1;
    k = f;
  }
  if (mantissa && k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
    std::size_t e = k + 1;
    if (e < s.size() && (s[e] == '+' || s[e] == '-')) ++e;
    const std::size_t x = digits(e);
    k = x > e ? x : std::string::npos;
  }
  if (!mantissa || k != s.size()) return "not a decimal number: '" + s + "'";
  return {};
}
}  // namespace

namespace {
// The range of a numeric option whose command has no check of its own for some meaningless value
// (inf, a negative or zero value, a sentinel such as -1 or 0 that the command reads as "not
// given"; issue 18). Every range is finite; `lo`/`hi` closed unless `lo_open`/`hi_open`. The
// other numeric options are checked where their command reads them (docs/limits.md lists all).
struct OptionRange {
  const char* command;
  const char* option;
  double lo;
  bool lo_open;
  double hi;
  bool hi_open;
  const char* problem;                 // "--opt: <problem>: '<value>'" (exit 2)
  const char* zero_problem = nullptr;  // when set, 0 (in the range) is refused: "--opt: <zero_problem>"
  // An integer option's upper bound compared exactly (as an integer: a double holds 2^63 - 1000 only
  // to 1024, so 9223372036854775000 passed hi in double).
  std::int64_t int_hi = std::numeric_limits<std::int64_t>::max();
};
constexpr double kUnbounded = std::numeric_limits<double>::max();
constexpr const char* kZeroSdeg = "0 is not a stability degree (< 0 for a continuous model, in (0, 1) for a discrete one)";
constexpr OptionRange kOptionRanges[] = {
    // --sdeg: the sign and (0, 1) by the model's domain in pole_options (design_common.cpp); 0 stands
    // for "not given" in the commands' arguments, so it is refused when given.
    {"design", "--sdeg", -kUnbounded, false, kUnbounded, false, "must be a finite stability degree", kZeroSdeg},
    {"select", "--sdeg", -kUnbounded, false, kUnbounded, false, "must be a finite stability degree", kZeroSdeg},
    {"signatures", "--fdtol", 0, false, 1, true, "must be in [0, 1) (0: the default 1e-4)"},
    {"design", "--fdtol", 0, false, 1, true, "must be in [0, 1) (0: the default 1e-4)"},
    {"signatures", "--fdgaintol", 0, false, 1, false, "must be in [0, 1] (0: the default 0.01)"},
    {"design", "--fdgaintol", 0, false, 1, false, "must be in [0, 1] (0: the default 0.01)"},
    {"design", "--ts", 0, false, kUnbounded, false, "must be a finite sample time >= 0 [s] (0: no discretization)"},
    {"design", "--prewarp", 0, false, kUnbounded, false, "must be a finite frequency >= 0 [rad/s] (0: no prewarping)"},
    {"design", "--rdim", 1, false, kUnbounded, false, "must be at least 1 (the number of residual outputs)"},
    {"design", "--gamma-level", 0, true, kUnbounded, false, "must be a finite noise level > 0 (the admissible ||Rw||_inf)"},
    {"design", "--gamma-max", 0, true, kUnbounded, false, "must be a finite number > 0"},
    {"reconstruct", "--margin", 0, false, kUnbounded, false, "must be a finite number >= 0 (0: P > 0)"},
    {"reconstruct", "--trace-bound", 0, false, kUnbounded, false, "must be a finite number >= 0 (0: none)"},
    {"reconstruct", "--slack", 0, true, kUnbounded, false, "must be a finite number > 0"},
    {"reconstruct", "--ts", 0, true, kUnbounded, false, "must be a finite sample time > 0 [s] (the runtime is discrete-time)"},
    {"reconstruct", "--prewarp", 0, false, kUnbounded, false, "must be a finite frequency >= 0 [rad/s] (0: no prewarping)"},
    {"thresholds", "--margin", 1, false, kUnbounded, false, "must be a finite number >= 1"},
    {"thresholds", "--skip", 0, false, kUnbounded, false, "must be a finite number of seconds >= 0"},
    {"thresholds", "--ts", 0, true, kUnbounded, false, "must be a finite sample time > 0 [s]"},
    {"thresholds", "--prewarp", 0, false, kUnbounded, false, "must be a finite frequency >= 0 [rad/s] (0: no prewarping)"},
    {"thresholds", "--isolation-delay", 0, false, kUnbounded, false, "must be a finite number of seconds >= 0"},
    {"thresholds", "--hold", 0, false, kUnbounded, false, "must be a finite number of seconds >= 0"},
    {"thresholds", "--mtbfa", 0, true, kUnbounded, false, "must be a finite number of seconds > 0"},
    {"plot", "--width", 0, true, 1e5, false, "must be a width in (0, 100000] pixels"},
    {"plot", "--panel-height", 0, true, 1e5, false, "must be a height in (0, 100000] pixels"},
    {"arr", "--ts", 0, true, kUnbounded, false, "must be a finite sample time > 0 [s]"},
    {"arr", "--bandwidth", 0, true, kUnbounded, false, "must be a finite frequency > 0 [rad/s]"},
    {"arr", "--skip", 0, false, kUnbounded, false, "must be a finite number of seconds >= 0"},
    {"rfsm", "--bandwidth", 0, true, kUnbounded, false, "must be a finite frequency > 0 [rad/s]"},
    {"rfsm", "--skip", 0, false, kUnbounded, false, "must be a finite number of seconds >= 0"},
    {"evaluate", "--grace", 0, false, kUnbounded, false, "must be a finite number of seconds >= 0"},
    // --seed: a negative value stands for "not given" (the scenario's seed) in the arguments.
    {"simulate", "--seed", 0, false, kUnbounded, false, "must be >= 0 (absent: the scenario's seed)"},
    {"thresholds", "--seed", 0, false, kUnbounded, false, "must be >= 0 (absent: the scenario's seed)"},
    {"evaluate", "--seed", 0, false, kUnbounded, false, "must be >= 0 (absent: each scenario's seed)"},
    // pipeline --seed K: its checks (fdi evaluate) run on seeds from K + 1000, so K <= INT64_MAX - 1000
    // (above, select and thresholds ran before evaluate refused a seed the user never gave).
    {"pipeline", "--seed", 0, false, kUnbounded, false,
     "must be in [0, INT64_MAX - 1000 = 9223372036854774807] (absent: the scenario's seed; the checks run from seed + 1000)",
     nullptr, std::numeric_limits<std::int64_t>::max() - 1000},
    {"pipeline", "--threads", 1, false, kUnbounded, false, "must be >= 1 (as fdi select and fdi evaluate)"},
};

std::string out_of_option_range(const std::string& s, const OptionRange& r) {
  const double x = std::strtod(s.c_str(), nullptr);  // a decimal number or inf (strict_number ran first)
  const bool above_lo = r.lo_open ? x > r.lo : x >= r.lo;
  const bool below_hi = r.hi_open ? x < r.hi : x <= r.hi;
  if (r.zero_problem && x == 0.0) return r.zero_problem;
  bool int_ok = true;
  if (r.int_hi != std::numeric_limits<std::int64_t>::max() && s.find_first_not_of("+-0123456789") == std::string::npos) {
    errno = 0;
    const long long k = std::strtoll(s.c_str(), nullptr, 10);
    int_ok = errno != ERANGE && k <= r.int_hi;
  }
  if (std::isfinite(x) && above_lo && below_hi && int_ok) return {};
  return std::string(r.problem) + ": '" + s + "'";
}

void strict_numeric_options_of(CLI::App& app, const std::string& command, std::size_t& ranges_attached) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    if (type != "INT" && type != "UINT" && type != "FLOAT") continue;
    opt->transform(CLI::Validator([type](std::string& s) { return strict_number(s, type); }, "", "strict " + type));
    for (const OptionRange& r : kOptionRanges)
      if (command == r.command && opt->check_name(r.option)) {
        opt->check(CLI::Validator([r](std::string& s) { return out_of_option_range(s, r); }, "", "range"));
        ++ranges_attached;
      }
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    strict_numeric_options_of(*sub, sub->get_name(), ranges_attached);
}
}  // namespace

void strict_numeric_options(CLI::App& app) {
  std::size_t attached = 0;
  strict_numeric_options_of(app, app.get_name(), attached);
  // A row naming no numeric option of its command (a renamed option) would check nothing: a bug.
  if (attached != std::size(kOptionRanges))
    throw std::logic_error("strict_numeric_options: " + std::to_string(std::size(kOptionRanges) - attached) +
                           " rows of kOptionRanges name no numeric option");
}

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json matrix(const Matrix& m) {
  json rows = json::array();
  for (Index i = 0; i < m.rows(); ++i) {
    json r = json::array();
    for (Index j = 0; j < m.cols(); ++j) r.push_back(number(m(i, j)));
    rows.push_back(std::move(r));
  }
  return rows;
}

json complex_list(const CVector& z) {
  json a = json::array();
  for (Index i = 0; i < z.size(); ++i) a.push_back({number(z(i).real()), number(z(i).imag())});
  return a;
}

json string_list(const std::vector<std::string>& v) { return json(v); }

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> v;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',') {
      const auto b = cur.find_first_not_of(" \t"), e = cur.find_last_not_of(" \t");
      if (b != std::string::npos) v.push_back(cur.substr(b, e - b + 1));
      cur.clear();
    } else {
      cur += c;
    }
  }
  return v;
}

double parse_number(const std::string& s, const std::string& what) {
  std::size_t pos = 0;
  double v = 0.0;
  // A decimal number as a whole: stod alone also takes hex ("0x10" as 16) and leading blanks.
  if (s.find_first_not_of("0123456789+-.eE") == std::string::npos) {
    try {
      v = std::stod(s, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
  }
  if (s.empty() || pos != s.size() || !std::isfinite(v)) throw UsageError(what + ": not a number: '" + s + "'");
  return v;
}

std::vector<double> parse_numbers(const std::string& s, const std::string& what) {
  std::vector<double> v;
  for (const auto& x : split_list(s)) v.push_back(parse_number(x, what));
  return v;
}

std::vector<Complex> parse_complex_list(const std::string& s, const std::string& what) {
  std::vector<Complex> out;
  for (std::string x : split_list(s)) {
    x.erase(std::remove(x.begin(), x.end(), ' '), x.end());
    if (!x.empty() && (x.back() == 'j' || x.back() == 'i')) {
      x.pop_back();
      // split at the last + or - that is not an exponent sign or the leading sign
      std::size_t k = std::string::npos;
      for (std::size_t i = x.size(); i-- > 1;)
        if ((x[i] == '+' || x[i] == '-') && x[i - 1] != 'e' && x[i - 1] != 'E') {
          k = i;
          break;
        }
      if (k == std::string::npos) {
        const std::string im = x.empty() || x == "+" || x == "-" ? x + "1" : x;
        out.emplace_back(0.0, parse_number(im, what));
      } else {
        std::string im = x.substr(k);
        if (im == "+" || im == "-") im += "1";
        out.emplace_back(parse_number(x.substr(0, k), what), parse_number(im, what));
      }
    } else {
      out.emplace_back(parse_number(x, what), 0.0);
    }
  }
  return out;
}

}  // namespace fdi::cli

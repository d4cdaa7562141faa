#include "fdi/estimation/regression.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

namespace fdi::estimation {
namespace {

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

struct DerParser {
  std::string_view t;
  std::size_t i = 0;
  int depth = 0;  // nested der( being read
  void skip() {
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
  }
  [[noreturn]] void fail(const std::string& what) const { throw ExpressionError(i + 1, what); }
  std::string ident() {
    skip();
    if (i >= t.size() || !ident_start(t[i])) fail("der(): expected a signal name");
    const std::size_t b = i;
    while (i < t.size() && ident_char(t[i])) ++i;
    return std::string(t.substr(b, i - b));
  }
  // After "der": "(" arg ["," k] ")"; returns (signal, order).
  std::pair<std::string, int> der() {
    skip();
    if (i >= t.size() || t[i] != '(') fail("der: expected '('");
    ++i;
    skip();
    std::pair<std::string, int> inner;
    const std::size_t save = i;
    std::string name = ident();
    skip();
    if (name == "der" && i < t.size() && t[i] == '(') {
      // der(der(...)) recurses once per level; beyond order 9 it is an error anyway.
      if (++depth > 8) fail("der(): derivatives of order at most 9");
      inner = der();
      --depth;
      inner.second += 1;
    } else {
      i = save;
      inner = {ident(), 1};
    }
    skip();
    if (i < t.size() && t[i] == ',') {
      ++i;
      skip();
      const std::size_t b = i;
      while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i;
      if (b == i) fail("der(x, k): k must be a positive integer");
      // k in 1 .. 9 read digit by digit (std::stoi threw out_of_range on 4294967297: exit 1).
      std::size_t first = b;
      while (first + 1 < i && t[first] == '0') ++first;
      const int k = i - first == 1 ? t[first] - '0' : 10;
      if (k < 1 || k > 9) fail("der(x, k): k must be between 1 and 9");
      inner.second += k - 1;
      skip();
    }
    if (i >= t.size() || t[i] != ')') fail("der(): expected ')'");
    ++i;
    return inner;
  }
};

}  // namespace

std::string rewrite_derivatives(std::string_view text) {
  std::string out;
  DerParser p{text};
  while (p.i < text.size()) {
    const char c = text[p.i];
    if (ident_start(c)) {
      const std::size_t b = p.i;
      while (p.i < text.size() && ident_char(text[p.i])) ++p.i;
      const std::string_view name = text.substr(b, p.i - b);
      std::size_t j = p.i;
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
      if (name == "der" && j < text.size() && text[j] == '(') {
        const auto [sig, k] = p.der();
        out += "__d" + std::to_string(k) + "__" + sig;
      } else {
        if (name.substr(0, 3) == "__d") throw ExpressionError(b + 1, "names starting with __d are reserved");
        out += name;
      }
    } else {
      out += c;
      ++p.i;
    }
  }
  return out;
}

SignalExpressions::SignalExpressions(Constants constants, std::vector<std::string> extra)
    : constants_(std::move(constants)), extra_(std::move(extra)) {}

std::size_t SignalExpressions::slot_of(std::string_view name) {
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (slots_[i].name == name) return i;
  Slot s;
  s.name = std::string(name);
  const auto ex = std::find(extra_.begin(), extra_.end(), name);
  if (ex != extra_.end()) {
    s.kind = Slot::Kind::extra;
    s.extra = static_cast<std::size_t>(ex - extra_.begin());
  } else if (auto c = constants_.find(name); c != constants_.end()) {
    s.kind = Slot::Kind::constant;
    s.value = c->second;
  } else if (name.substr(0, 3) == "__d") {
    const std::size_t sep = name.find("__", 3);
    s.kind = Slot::Kind::channel;
    s.channel.derivative = std::stoi(std::string(name.substr(3, sep - 3)));
    s.channel.signal = std::string(name.substr(sep + 2));
  } else {
    s.kind = Slot::Kind::channel;
    s.channel.signal = std::string(name);
  }
  slots_.push_back(std::move(s));
  return slots_.size() - 1;
}

Expression SignalExpressions::compile(std::string_view text) {
  const std::string rewritten = rewrite_derivatives(text);
  return Expression::compile(rewritten, [this](std::string_view name) -> std::optional<std::size_t> {
    return slot_of(name);
  });
}

void SignalExpressions::fill_constants(std::span<double> values) const {
  for (std::size_t i = 0; i < slots_.size() && i < values.size(); ++i)
    if (slots_[i].kind == Slot::Kind::constant) values[i] = slots_[i].value;
}

RegressionModel::RegressionModel(const RegressionStructure& s, const Constants& constants)
    : s_(s), ex_(constants) {
  if (s.regressors.empty()) throw std::invalid_argument("a regression set needs at least one regressor");
  if (s.parameters.size() != s.regressors.size())
    throw std::invalid_argument("a regression set needs one parameter name per regressor (" +
                                std::to_string(s.regressors.size()) + " regressors, " +
                                std::to_string(s.parameters.size()) + " parameters)");
  std::set<std::string> seen;
  for (const auto& p : s.parameters) {
    if (p.empty()) throw std::invalid_argument("an empty parameter name");
    if (!seen.insert(p).second) throw std::invalid_argument("parameter " + p + " is named twice");
  }
  out_ = ex_.compile(s.output);
  for (const auto& r : s.regressors) reg_.push_back(ex_.compile(r));
}

int RegressionModel::max_derivative() const {
  int m = 0;
  for (const auto& sl : ex_.slots())
    if (sl.kind == SignalExpressions::Slot::Kind::channel) m = std::max(m, sl.channel.derivative);
  return m;
}

std::vector<std::string> RegressionModel::signals() const {
  std::vector<std::string> v;
  for (const auto& sl : ex_.slots())
    if (sl.kind == SignalExpressions::Slot::Kind::channel &&
        std::find(v.begin(), v.end(), sl.channel.signal) == v.end())
      v.push_back(sl.channel.signal);
  return v;
}

void RegressionModel::evaluate(std::span<const double> values, double& y, double* phi) const {
  y = out_.evaluate(values);
  for (std::size_t i = 0; i < reg_.size(); ++i) phi[i] = reg_[i].evaluate(values);
}

}  // namespace fdi::estimation

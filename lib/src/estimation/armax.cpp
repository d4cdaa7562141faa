#include "fdi/estimation/armax.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace fdi::estimation {

void ArmaxStructure::validate() const {
  if (output.empty()) throw std::invalid_argument("ARMAX set: the output signal is empty");
  if (na < 0) throw std::invalid_argument("ARMAX set: na must be >= 0");
  if (nc < 0) throw std::invalid_argument("ARMAX set: nc must be >= 0");
  std::set<std::string> seen{output};
  for (const auto& in : inputs) {
    if (in.signal.empty()) throw std::invalid_argument("ARMAX set: an input signal is empty");
    if (in.nb < 1) throw std::invalid_argument("ARMAX set: input " + in.signal + ": nb must be >= 1");
    if (in.delay < 0) throw std::invalid_argument("ARMAX set: input " + in.signal + ": delay must be >= 0");
    if (!seen.insert(in.signal).second)
      throw std::invalid_argument("ARMAX set: signal " + in.signal +
                                  (in.signal == output ? " is the output and an input" : " is listed twice"));
  }
  if (size_ab() == 0) throw std::invalid_argument("ARMAX set: no a or b parameter (na = 0 and no input)");
}

Index ArmaxStructure::size_ab() const {
  Index n = na;
  for (const auto& in : inputs) n += in.nb;
  return n;
}

Index ArmaxStructure::size() const { return size_ab() + nc; }

std::vector<std::string> ArmaxStructure::parameter_names() const {
  std::vector<std::string> n;
  for (int i = 1; i <= na; ++i) n.push_back("a" + std::to_string(i));
  for (const auto& in : inputs)
    for (int j = 0; j < in.nb; ++j) n.push_back("b_" + in.signal + "_" + std::to_string(j));
  for (int i = 1; i <= nc; ++i) n.push_back("c" + std::to_string(i));
  return n;
}

std::vector<std::string> ArmaxStructure::signals() const {
  std::vector<std::string> s{output};
  for (const auto& in : inputs) s.push_back(in.signal);
  return s;
}

int ArmaxStructure::max_lag() const {
  int m = na;
  for (const auto& in : inputs) m = std::max(m, in.delay + in.nb - 1);
  return m;
}

Vector to_parameters(const ArmaxStructure& s, const ArmaxPolynomials& p) {
  if (p.a.size() != s.na || p.c.size() != s.nc || p.b.size() != s.inputs.size())
    throw std::invalid_argument("to_parameters: the polynomials do not fit the structure");
  Vector th(s.size());
  Index k = 0;
  for (Index i = 0; i < s.na; ++i) th(k++) = p.a(i);
  for (std::size_t l = 0; l < s.inputs.size(); ++l) {
    if (p.b[l].size() != s.inputs[l].nb) throw std::invalid_argument("to_parameters: b of input " + s.inputs[l].signal);
    for (Index j = 0; j < s.inputs[l].nb; ++j) th(k++) = p.b[l](j);
  }
  for (Index i = 0; i < s.nc; ++i) th(k++) = p.c(i);
  return th;
}

ArmaxPolynomials to_polynomials(const ArmaxStructure& s, const Vector& theta) {
  if (theta.size() != s.size()) throw std::invalid_argument("to_polynomials: theta has the wrong size");
  ArmaxPolynomials p;
  Index k = 0;
  p.a = theta.segment(k, s.na);
  k += s.na;
  for (const auto& in : s.inputs) {
    p.b.push_back(theta.segment(k, in.nb));
    k += in.nb;
  }
  p.c = theta.segment(k, s.nc);
  return p;
}

ArmaxRegressor::ArmaxRegressor(const ArmaxStructure& s) : s_(s) {
  s_.validate();
  len_ = static_cast<std::size_t>(s_.max_lag()) + 1;
  reset();
}

void ArmaxRegressor::reset() {
  ring_.assign((1 + s_.inputs.size()) * len_, std::nan(""));
  count_ = 0;
}

void ArmaxRegressor::push(double y, std::span<const double> u) {
  if (u.size() != s_.inputs.size()) throw std::invalid_argument("ArmaxRegressor::push: one value per input");
  const std::size_t slot = static_cast<std::size_t>(count_ % static_cast<long>(len_));
  ring_[slot] = y;
  for (std::size_t l = 0; l < u.size(); ++l) ring_[(l + 1) * len_ + slot] = u[l];
  ++count_;
}

double ArmaxRegressor::at(std::size_t signal, int lag) const {
  if (lag >= count_) return std::nan("");
  const long k = count_ - 1 - lag;
  return ring_[signal * len_ + static_cast<std::size_t>(k % static_cast<long>(len_))];
}

bool ArmaxRegressor::build(double* phi, double& y) const {
  if (count_ == 0) return false;
  y = at(0, 0);
  if (!std::isfinite(y)) return false;
  std::size_t k = 0;
  for (int i = 1; i <= s_.na; ++i) {
    const double v = at(0, i);
    if (!std::isfinite(v)) return false;
    phi[k++] = -v;
  }
  for (std::size_t l = 0; l < s_.inputs.size(); ++l) {
    const auto& in = s_.inputs[l];
    for (int j = 0; j < in.nb; ++j) {
      const double v = at(l + 1, in.delay + j);
      if (!std::isfinite(v)) return false;
      phi[k++] = v;
    }
  }
  return true;
}

}  // namespace fdi::estimation

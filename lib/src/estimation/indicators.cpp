#include "fdi/estimation/indicators.h"

#include <cmath>
#include <stdexcept>

#include "fdi/estimation/defaults.h"

namespace fdi::estimation {

FaultIndicators fault_indicators(const SignatureTable& t, std::span<const double> u) {
  const std::size_t H = t.sets.size(), N = t.faults.size();
  if (u.size() != H)
    throw std::invalid_argument("fault_indicators: " + std::to_string(u.size()) + " degrees of variation for " +
                                std::to_string(H) + " sets");
  for (double v : u)
    if (!(v >= 0.0 && v <= 1.0)) throw std::invalid_argument("fault_indicators: a degree of variation must be in [0, 1]");
  FaultIndicators r;
  r.F = Vector::Zero(static_cast<Index>(N));
  r.Fm = Vector::Zero(static_cast<Index>(N));
  for (double v : u) r.detected = r.detected || v > 0.0;
  for (std::size_t n = 0; n < N; ++n) {
    double all = 0.0, mine = 0.0;
    int w = 0;
    for (std::size_t h = 0; h < H; ++h) {
      const double d = std::abs(u[h] - t.D[n][h]);
      all += d;
      if (t.D[n][h]) {
        mine += d;
        ++w;
      }
    }
    r.F(static_cast<Index>(n)) = H > 0 ? 1.0 - all / static_cast<double>(H) : 0.0;
    r.Fm(static_cast<Index>(n)) = w > 0 ? 1.0 - mine / static_cast<double>(w) : 0.0;
  }
  return r;
}

std::string_view to_string(FaultState s) {
  switch (s) {
    case FaultState::no_fault: return "no_fault";
    case FaultState::suspicion: return "suspicion";
    case FaultState::fault: return "fault";
  }
  return "unknown";
}

FaultState fault_state(double indicator, bool detected, double tie) {
  const double t = tie > 0 ? tie : defaults::indicator_tie;
  if (!detected || indicator <= t) return FaultState::no_fault;
  if (indicator >= 1.0 - t) return FaultState::fault;
  return FaultState::suspicion;
}

std::vector<std::size_t> candidates(const FaultIndicators& ind, IndicatorKind kind, double tie) {
  std::vector<std::size_t> c;
  if (!ind.detected) return c;
  const Vector& v = kind == IndicatorKind::single ? ind.F : ind.Fm;
  if (v.size() == 0) return c;
  const double t = tie > 0 ? tie : defaults::indicator_tie;
  const double top = v.maxCoeff();
  if (!(top > t)) return c;
  for (Index n = 0; n < v.size(); ++n)
    if (v(n) >= top - t) c.push_back(static_cast<std::size_t>(n));
  return c;
}

}  // namespace fdi::estimation

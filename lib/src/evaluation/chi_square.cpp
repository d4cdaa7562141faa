#include "fdi/evaluation/chi_square.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace fdi {
namespace {

constexpr double kRel = 1e-15;   // series / continued fraction truncation (relative)
constexpr int kMaxTerms = 100000;

void check(double a, double x) {
  if (!(a > 0) || !std::isfinite(a)) throw std::invalid_argument("incomplete gamma: a must be > 0 and finite");
  if (!(x >= 0)) throw std::invalid_argument("incomplete gamma: x must be >= 0");
}

// log(x^a e^-x / Gamma(a)), the common prefactor.
double log_prefactor(double a, double x) { return a * std::log(x) - x - std::lgamma(a); }

// P(a, x) by the series sum x^n / (a (a+1) ... (a+n)), for x < a + 1.
double p_series(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < kMaxTerms; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < kRel * std::abs(sum)) break;
  }
  return sum * std::exp(log_prefactor(a, x));
}

// Q(a, x) by its continued fraction (modified Lentz), for x >= a + 1.
double q_fraction(double a, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < kMaxTerms; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kRel) break;
  }
  return std::exp(log_prefactor(a, x)) * h;
}

}  // namespace

double gamma_p(double a, double x) {
  check(a, x);
  if (x == 0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return x < a + 1.0 ? p_series(a, x) : 1.0 - q_fraction(a, x);
}

double gamma_q(double a, double x) {
  check(a, x);
  if (x == 0) return 1.0;
  if (std::isinf(x)) return 0.0;
  return x < a + 1.0 ? 1.0 - p_series(a, x) : q_fraction(a, x);
}

double chi2_sf(double x, double k) {
  if (x <= 0) return 1.0;
  return gamma_q(0.5 * k, 0.5 * x);
}

double chi2_quantile_sf(double P, double k) {
  if (!(P > 0 && P < 1)) throw std::invalid_argument("chi2_quantile_sf: P must be in (0, 1)");
  if (!(k > 0) || !std::isfinite(k)) throw std::invalid_argument("chi2_quantile_sf: k must be > 0");
  // Bracket: sf decreases from 1 at 0; double hi until sf(hi) < P.
  double lo = 0.0, hi = std::max(1.0, k);
  while (chi2_sf(hi, k) > P) {
    lo = hi;
    hi *= 2.0;
    if (!std::isfinite(hi)) return std::numeric_limits<double>::infinity();
  }
  // Bisection to a relative 1e-6, then Newton on g(x) = log sf(x) - log P (sf'(x) = -density).
  for (int i = 0; i < 200 && hi - lo > 1e-6 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi2_sf(mid, k) > P ? lo : hi) = mid;
  }
  double x = 0.5 * (lo + hi);
  const double a = 0.5 * k, logP = std::log(P);
  for (int i = 0; i < 20; ++i) {
    const double sf = chi2_sf(x, k);
    if (!(sf > 0)) break;
    // density f(x) = (x/2)^(a-1) e^(-x/2) / (2 Gamma(a)).
    const double logf = (a - 1.0) * std::log(0.5 * x) - 0.5 * x - std::log(2.0) - std::lgamma(a);
    const double step = (std::log(sf) - logP) / std::exp(logf - std::log(sf));
    const double next = std::min(hi, std::max(lo, x + step));
    if (std::abs(next - x) <= 4 * std::numeric_limits<double>::epsilon() * x) {
      x = next;
      break;
    }
    x = next;
  }
  return x;
}

}  // namespace fdi

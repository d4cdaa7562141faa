// The chi-square distribution for thresholds from theory (issue 19, `fdi thresholds --evaluation
// chi2:N --false-alarm P`): the statistic sum_{k in window} |e_w[k]|^2 of a whitened residual
// (e_w ~ N(0, I_p) white) is chi-square with k = N p degrees of freedom.
//
//   chi2_sf(x, k)        = Q(k/2, x/2), the upper tail P(X > x), Q the regularized upper
//                          incomplete gamma function;
//   chi2_quantile_sf(P, k) = the x with chi2_sf(x, k) = P (the threshold of false-alarm
//                          probability P per sample).
// Method: the series of P(a, x) for x < a + 1 and the continued fraction of Q(a, x) (modified
// Lentz) otherwise (Abramowitz & Stegun 6.5.29 and 6.5.31; Press et al., "Numerical Recipes",
// 3rd ed. 2007, section 6.2), each to a relative 1e-15; the upper tail is computed directly, so
// P down to 1e-300 keeps its relative accuracy. The quantile by bisection on a bracket, refined
// by Newton steps on log Q (the density is known in closed form). Checked against SciPy's
// chi2.sf / chi2.isf (tests/reference/chi2/).
#pragma once

namespace fdi {

// Regularized incomplete gamma functions, a > 0, x >= 0 (std::invalid_argument otherwise).
double gamma_p(double a, double x);
double gamma_q(double a, double x);

double chi2_sf(double x, double k);
// 0 < P < 1, k > 0.
double chi2_quantile_sf(double P, double k);

}  // namespace fdi

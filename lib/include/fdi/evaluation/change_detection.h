// Thresholds from theory for the change-detection tests of the runtime (issue 19, `fdi thresholds
// --evaluation cusum:NU | glr:W --false-alarm P | --mtbfa T`), for a whitened residual: each entry
// z[k] ~ N(0, 1), white and independent without faults (fdi design --method kalman).
//
// CUSUM (runtime kind "cusum"): per entry g+ = max(0, g+ + z - nu/2), g- likewise on -z, alarm when
// the largest g exceeds h, all restarted at 0 after an alarm (so alarms are renewals: the mean time
// between them is the average run length, ARL, and the false-alarm rate per sample is 1 / ARL).
//   cusum_arl_siegmund(nu, h, mu): Siegmund's approximation of the one-sided ARL for increments
//     z + mu - nu/2 with z ~ N(0, 1) (Siegmund, "Sequential Analysis", 1985; Basseville & Nikiforov,
//     "Detection of Abrupt Changes", 1993, section 5.2):  with m = mu - nu/2 and b = h + 1.166,
//       ARL = (exp(-2 m b) + 2 m b - 1) / (2 m^2),   b^2 at m = 0;
//     mu = 0 gives the ARL without a change, mu = delta the mean delay for a change of delta.
//   cusum_arl_integral(nu, h, mu): the same one-sided ARL by Page's integral equation
//       L(x) = 1 + L(0) Phi(-x - m) + int_0^h L(y) phi(y - x - m) dy,
//     solved by the Nystrom method on Gauss-Legendre nodes (Basseville & Nikiforov, section 5.2;
//     the reference values of the tests), O(n^3) with n = 96 nodes; relative accuracy about
//     1e-9 + ARL x 1e-14 (the condition number of the system grows like the ARL).
//     Its range: h <= 50 and a one-sided ARL <= 1e10 (96 nodes agree with SciPy's 400 to 1e-9 at
//     h = 50; beyond 1e10 the conditioning costs more than 1e-4); outside it Siegmund's is used
//     (within 1 % of the integral there: b is large against the overshoot's error).
//   cusum_arl(nu, h, entries, rule): the two-sided test on `entries` independent entries, i.e. the
//     q = 2 entries one-sided tests started together at 0 and racing (the first alarm restarts all):
//     CusumArlRule::integral (the default): ARL = sum over k >= 0 of S(k)^q, S(k) the probability
//       that a one-sided test started at 0 has not alarmed after k samples, by the Nystrom operator
//       of Page's equation iterated (Brook & Evans' Markov chain method, "An approach to the
//       probability distribution of CUSUM run length", Biometrika, 1972, on the quadrature nodes),
//       the tail a geometric series once S(k) / S(k-1) has settled (its rate from the one-sided ARL
//       of the linear solve); it ignores only the dependence of g+ and g- of one entry. Outside the
//       integral equation's range, Siegmund's rule below;
//     CusumArlRule::siegmund: 1 / ARL = q / ARL_one-sided(Siegmund) (Basseville & Nikiforov, section
//       5.2; exact for independent geometric run lengths, but a run from 0 is not geometric: 5 % low
//       at nu = 2, h = 3.53 with 3 entries, where a threshold from it gives a measured ARL of 934 for
//       1000 asked; the integral rule predicts 949 there).
//   cusum_arl_rule_used(nu, h, rule): the rule cusum_arl applies at h (to record it).
//   cusum_threshold(nu, arl, entries, rule): the h >= 0 with cusum_arl(nu, h, entries, rule) = arl,
//     by bisection on log ARL to a relative 1e-12 in h (the ARL increases with h under both rules,
//     also across the switch to Siegmund's, which lies above the integral there in every case the tests
//     compute); std::invalid_argument
//     when arl is below the ARL at h = 0 (a false-alarm rate the test cannot be made that frequent).
//
// GLR (runtime kind "glr"): J = max over L = 1..W of |S_L|^2 / L, S_L the sum of the last L
// residual vectors of p entries; for each L, |S_L|^2 / L is chi-square with p degrees of freedom.
//   glr_threshold(P, W, p) = chi2_quantile_sf(P / W, p): by Bonferroni's inequality
//     P(J > h) <= sum over L of P(chi2_p > h) = P, so the false-alarm probability per sample is AT
//     MOST P (a documented bound, not an equality: the W statistics are positively correlated and
//     the measured rate is lower; tests/unit/evaluation/change_detection_test.cpp measures it).
#pragma once

#include <cstddef>

namespace fdi {

inline constexpr double kSiegmundCorrection = 1.166;  // 2 x 0.583, the overshoot of the boundary

double cusum_arl_siegmund(double nu, double h, double mu = 0.0);
double cusum_arl_integral(double nu, double h, double mu = 0.0);
// How the one-sided ARL of cusum_arl and cusum_threshold is computed.
enum class CusumArlRule { integral, siegmund };
const char* cusum_arl_rule_name(CusumArlRule rule);  // "page_integral", "siegmund"

// The one-sided ARL by `rule` (the integral equation within its range, else Siegmund's).
double cusum_arl_one_sided(double nu, double h, double mu, CusumArlRule rule = CusumArlRule::integral);
CusumArlRule cusum_arl_rule_used(double nu, double h, CusumArlRule rule = CusumArlRule::integral);
double cusum_arl(double nu, double h, std::size_t entries, CusumArlRule rule = CusumArlRule::integral);
double cusum_threshold(double nu, double arl, std::size_t entries, CusumArlRule rule = CusumArlRule::integral);

double glr_threshold(double P, std::size_t window, std::size_t entries);

}  // namespace fdi

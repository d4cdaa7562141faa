#include "fdi/evaluation/change_detection.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "fdi/evaluation/chi_square.h"

namespace fdi {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNewton = 1e-15;     // Legendre root: Newton step below this (|z| <= 1)
constexpr double kDriftZero = 1e-8;   // |m| below this: the m = 0 limit b^2 (its error ~ |m| b^3)
constexpr double kBisection = 1e-12;  // threshold: relative width of the final bracket
constexpr std::size_t kNodes = 96;    // Gauss-Legendre nodes of the integral equation
// The range of the integral equation on kNodes nodes (change_detection.h): beyond it Siegmund's.
constexpr double kIntegralMaxH = 50.0;     // 96 nodes against 400 (SciPy): 1e-9 relative at h = 50
constexpr double kIntegralMaxArl = 1e10;   // I - K's conditioning: about ARL x 1e-14 relative
constexpr double kRaceSettled = 1e-13;     // S(k) / S(k-1) settled: its change per sample below this
constexpr int kRaceIterations = 100000;    // samples of the survival recursion at most (O(n^2) each)

void check_nu(double nu, const char* fn) {
  if (!(nu > 0) || !std::isfinite(nu)) throw std::invalid_argument(std::string(fn) + ": nu must be > 0 and finite");
}

double phi(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * kPi); }
double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Gauss-Legendre nodes and weights on [a, b] (Newton on P_n from the Chebyshev guesses; Golub &
// Welsch give the same nodes as eigenvalues).
void gauss_legendre(std::size_t n, double a, double b, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0.0);
  w.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double z = std::cos(kPi * (static_cast<double>(i) + 0.75) / (static_cast<double>(n) + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (std::size_t k = 2; k <= n; ++k) {
        const double pk = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / static_cast<double>(k);
        p0 = p1;
        p1 = pk;
      }
      dp = static_cast<double>(n) * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < kNewton) break;
    }
    x[i] = 0.5 * (a + b) - 0.5 * (b - a) * z;
    w[i] = (b - a) / ((1 - z * z) * dp * dp);
  }
}

}  // namespace

double cusum_arl_siegmund(double nu, double h, double mu) {
  check_nu(nu, "cusum_arl_siegmund");
  if (!(h >= 0)) throw std::invalid_argument("cusum_arl_siegmund: h must be >= 0");
  const double m = mu - 0.5 * nu, b = h + kSiegmundCorrection;
  if (std::abs(m) < kDriftZero) return b * b;
  const double x = 2 * m * b;
  // exp(-x) + x - 1 without cancellation for small |x|: expm1(-x) + x.
  return (std::expm1(-x) + x) / (2 * m * m);
}

namespace {

// The Nystrom operator of Page's equation on the nodes 0, x_1 .. x_n: (K L)_i = L(0) Phi(-x_i - m) +
// sum_j w_j phi(x_j - x_i - m) L(x_j), x_0 = 0 (the one-step transition of g restricted to [0, h]).
Eigen::MatrixXd page_operator(double m, double h) {
  constexpr std::size_t n = kNodes;
  std::vector<double> x, w;
  gauss_legendre(n, 0.0, h, x, w);
  Eigen::MatrixXd K(n + 1, n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const double xi = i == 0 ? 0.0 : x[i - 1];
    K(static_cast<Eigen::Index>(i), 0) = Phi(-xi - m);
    for (std::size_t j = 0; j < n; ++j) K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j + 1)) = w[j] * phi(x[j] - xi - m);
  }
  return K;
}

// sum over k >= 0 of S(k)^q, S(k) = P(one-sided run length > k | g = 0) = (K^k 1)(0): the ARL of q
// independent one-sided tests racing from 0. Once S(k) / S(k-1) has settled to the quasi-stationary
// rate lambda (the shape of K^k 1 is K's dominant eigenvector), the rest is a geometric series; lambda
// itself comes from the one-sided ARL L1 = sum S(k) (the linear solve), which gives 1 - lambda
// without cancellation: L1 = partial + S(k) / (1 - lambda).
double race_arl(const Eigen::MatrixXd& K, double L1, double q) {
  Eigen::VectorXd s = Eigen::VectorXd::Ones(K.rows());
  double total = 1.0, one_sided = 1.0, prev = 1.0, rate = 0.0;
  for (int k = 1; k <= kRaceIterations; ++k) {
    s = K * s;
    const double S = s(0), r = S / prev;
    if (k > 2 && std::abs(r - rate) <= kRaceSettled) {
      const double one_minus = S / (L1 - one_sided);  // L1 - (sum S(0..k-1)) = S(k) / (1 - lambda)
      if (one_minus > 0 && one_minus < 1) {
        const double lq = std::pow(1.0 - one_minus, q);
        return total + std::pow(S, q) / (1.0 - lq);
      }
    }
    total += std::pow(S, q);
    one_sided += S;
    prev = S;
    rate = r;
  }
  throw std::invalid_argument("cusum_arl: the run-length distribution did not settle in " +
                              std::to_string(kRaceIterations) + " samples");
}

}  // namespace

double cusum_arl_integral(double nu, double h, double mu) {
  check_nu(nu, "cusum_arl_integral");
  if (!(h >= 0)) throw std::invalid_argument("cusum_arl_integral: h must be >= 0");
  // (I - K) L = 1 for L(0), L(x_1) .. L(x_n).
  const Eigen::MatrixXd K = page_operator(mu - 0.5 * nu, h);
  const Eigen::MatrixXd IK = Eigen::MatrixXd::Identity(K.rows(), K.cols()) - K;
  const Eigen::VectorXd L = IK.colPivHouseholderQr().solve(Eigen::VectorXd::Ones(K.rows()));
  return L(0);
}

CusumArlRule cusum_arl_rule_used(double nu, double h, CusumArlRule rule) {
  if (rule == CusumArlRule::siegmund || !(h <= kIntegralMaxH)) return CusumArlRule::siegmund;
  return cusum_arl_integral(nu, h) <= kIntegralMaxArl ? CusumArlRule::integral : CusumArlRule::siegmund;
}

double cusum_arl_one_sided(double nu, double h, double mu, CusumArlRule rule) {
  if (rule == CusumArlRule::integral && h <= kIntegralMaxH) {
    const double L = cusum_arl_integral(nu, h, mu);
    if (L <= kIntegralMaxArl) return L;
  }
  return cusum_arl_siegmund(nu, h, mu);
}

double cusum_arl(double nu, double h, std::size_t entries, CusumArlRule rule) {
  if (entries < 1) throw std::invalid_argument("cusum_arl: entries must be >= 1");
  const double q = 2.0 * static_cast<double>(entries);
  if (rule == CusumArlRule::integral && h <= kIntegralMaxH) {
    const double L1 = cusum_arl_integral(nu, h);
    if (L1 <= kIntegralMaxArl) return race_arl(page_operator(-0.5 * nu, h), L1, q);
  }
  return cusum_arl_siegmund(nu, h) / q;
}

const char* cusum_arl_rule_name(CusumArlRule rule) {
  return rule == CusumArlRule::integral ? "page_integral" : "siegmund";
}

double cusum_threshold(double nu, double arl, std::size_t entries, CusumArlRule rule) {
  check_nu(nu, "cusum_threshold");
  if (!(arl > 0) || !std::isfinite(arl)) throw std::invalid_argument("cusum_threshold: the ARL must be > 0 and finite");
  const double at0 = cusum_arl(nu, 0.0, entries, rule);
  if (arl < at0)
    throw std::invalid_argument("cusum_threshold: a mean time between false alarms of " + std::to_string(arl) +
                                " samples is below the CUSUM's " + std::to_string(at0) + " at h = 0 (nu " +
                                std::to_string(nu) + ", " + std::to_string(entries) + " entries)");
  const double target = std::log(arl);
  double lo = 0.0, hi = 1.0;
  while (std::log(cusum_arl(nu, hi, entries, rule)) < target) {
    lo = hi;
    hi *= 2;
    if (hi > 1e12) throw std::invalid_argument("cusum_threshold: no finite threshold for this ARL");
  }
  for (int i = 0; i < 200 && hi - lo > kBisection * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::log(cusum_arl(nu, mid, entries, rule)) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double glr_threshold(double P, std::size_t window, std::size_t entries) {
  if (window < 1 || entries < 1) throw std::invalid_argument("glr_threshold: window and entries must be >= 1");
  if (!(P > 0 && P < 1)) throw std::invalid_argument("glr_threshold: P must be in (0, 1)");
  return chi2_quantile_sf(P / static_cast<double>(window), static_cast<double>(entries));
}

}  // namespace fdi

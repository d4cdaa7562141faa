// The chi-square tail and quantile against SciPy's chi2.sf / chi2.isf (tests/reference/chi2/,
// make_chi2_reference.py with /usr/bin/python3), and the defining properties: the quantile's tail
// is P, gamma_p + gamma_q = 1, the closed forms for k = 2 (sf = e^(-x/2)).
#include "fdi/evaluation/chi_square.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fdi {
namespace {

TEST(ChiSquare, AgreesWithScipy) {
  std::string path(FDI_SOURCE_DIR);
  path.append("/tests/reference/chi2/chi2_reference.txt");
  std::ifstream f(path);
  ASSERT_TRUE(f) << path;
  std::string line;
  int n_sf = 0, n_isf = 0;
  double worst_sf = 0, worst_isf = 0;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string kind;
    double k = 0, a = 0, b = 0;
    in >> kind >> k >> a >> b;
    ASSERT_TRUE(in) << line;
    if (kind == "sf") {
      const double got = chi2_sf(a, k);
      // Relative accuracy where the tail is representable; absolute near 1.
      const double err = std::abs(got - b) / std::max(b, 1e-300);
      EXPECT_LE(err, 1e-12) << line << " got " << got;
      worst_sf = std::max(worst_sf, err);
      ++n_sf;
    } else {
      const double got = chi2_quantile_sf(a, k);
      const double err = std::abs(got - b) / b;
      EXPECT_LE(err, 1e-12) << line << " got " << got;
      worst_isf = std::max(worst_isf, err);
      ++n_isf;
    }
  }
  EXPECT_EQ(n_sf, 180);
  EXPECT_EQ(n_isf, 135);
  std::printf("chi2 vs SciPy: worst relative error sf %.2e (%d values), isf %.2e (%d values)\n", worst_sf, n_sf,
              worst_isf, n_isf);
}

TEST(ChiSquare, DefiningProperties) {
  for (double x : {0.01, 0.7, 3.0, 40.0, 300.0})
    EXPECT_NEAR(chi2_sf(x, 2.0), std::exp(-0.5 * x), 1e-15 * std::max(1.0, std::exp(-0.5 * x)) + 1e-300);
  for (double a : {0.5, 1.0, 7.5, 60.0})
    for (double x : {0.1, a, 3 * a + 5})
      EXPECT_NEAR(gamma_p(a, x) + gamma_q(a, x), 1.0, 1e-14);
  for (double k : {1.0, 4.0, 100.0})
    for (double P : {0.2, 1e-3, 1e-8}) {
      const double x = chi2_quantile_sf(P, k);
      EXPECT_NEAR(chi2_sf(x, k), P, 1e-12 * P);
    }
  EXPECT_THROW(chi2_quantile_sf(0.0, 2.0), std::invalid_argument);
  EXPECT_THROW(chi2_quantile_sf(0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(gamma_q(-1.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

// The Riccati solvers against SciPy's solve_discrete_are / solve_continuous_are on 56 seeded
// random problems (n 1..12, m 1..4, with and without the cross term S and a descriptor E).
// Data and generator: tests/reference/riccati/ (make_riccati_reference.py, run with
// /usr/bin/python3). Each solution is certified by its own equation first; SciPy's X is the
// independent reference it must agree with.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "fdi/analysis/riccati.h"
#include "fdi/core/tolerance.h"
#include "matrix_compare.h"

namespace fdi {
namespace {

using nlohmann::json;

const json& scipy_reference() {
  static const json j = [] {
    std::string path(FDI_SOURCE_DIR);
    path.append("/tests/reference/riccati/riccati_reference.json");
    std::ifstream f(path);
    return json::parse(f);
  }();
  return j;
}

Matrix mat(const json& j) {
  const auto r = static_cast<Index>(j.size());
  const auto c = r > 0 ? static_cast<Index>(j.at(0).size()) : 0;
  Matrix m(r, c);
  for (Index i = 0; i < r; ++i)
    for (Index k = 0; k < c; ++k)
      m(i, k) = j.at(static_cast<std::size_t>(i)).at(static_cast<std::size_t>(k)).get<double>();
  return m;
}

TEST(RiccatiReference, AgreesWithScipyOnSeededProblems) {
  const json& cases = scipy_reference().at("cases");
  ASSERT_EQ(cases.size(), 56u);
  double worst_residual = 0, worst_diff = 0;
  for (const json& c : cases) {
    SCOPED_TRACE(c.at("kind").get<std::string>() + " seed " + std::to_string(c.at("seed").get<int>()));
    const Matrix A = mat(c.at("A")), B = mat(c.at("B")), Q = mat(c.at("Q")), R = mat(c.at("R"));
    const Matrix S = c.contains("S") ? mat(c.at("S")) : Matrix();
    const Matrix E = c.contains("E") ? mat(c.at("E")) : Matrix();
    const Matrix Xs = mat(c.at("X"));
    const RiccatiResult r = c.at("kind") == "dare" ? solve_dare(A, B, Q, R, S, E) : solve_care(A, B, Q, R, S, E);
    ASSERT_EQ(r.status, Status::solved) << r.message;
    EXPECT_LE(r.residual, tol::riccati_residual(A.rows(), B.cols()));
    // SciPy's own residual reaches 6.5e-11 on these problems; X agrees to that conditioning.
    const double diff = (r.X - Xs).norm() / Xs.norm();
    EXPECT_LE(diff, 1e-8);
    worst_residual = std::max(worst_residual, r.residual);
    worst_diff = std::max(worst_diff, diff);
  }
  std::printf("riccati reference: worst residual %.3g, worst |X - X_scipy| / |X_scipy| %.3g\n", worst_residual,
              worst_diff);
}

}  // namespace
}  // namespace fdi

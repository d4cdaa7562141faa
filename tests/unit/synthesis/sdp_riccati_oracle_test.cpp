// The SDP solver against an exact oracle (issue 16, item 4): the plain BRL observer problem
//
//   minimise eta  s.t.  [A'P + PA - C'Y' - YC + I,  P Bw - Y Dw;  *,  -eta I] <= 0,  P >= 0
//
// (bench/sdp's family, Y = P L) has the infimum eta* = gamma*^2 of the H-infinity filtering problem
// "estimate z = x from y = C x + Dw w": with Y = P L the LMI is the Bounded Real Lemma of the error
// system (A - LC, Bw - L Dw, I), and the optimal full-order filter is observer-based (the central
// filter). gamma* is computed without any SDP: gamma is achievable iff the dual (filter) Riccati
// equation
//
//   A X + X A' - (X C' + Bw Dw') (Dw Dw')^-1 (C X + Dw Bw') + gamma^-2 X X + Bw Bw' = 0
//
// has a stabilizing solution X >= 0 (Doyle, Glover, Khargonekar & Francis, "State-space solutions
// to standard H2 and H-infinity control problems", IEEE TAC 34(8), 1989; Nagpal & Khargonekar,
// "Filtering and smoothing in an H-infinity setting", IEEE TAC 36(2), 1991), solved by the
// project's QZ Riccati solver as a CARE with the indefinite weight R = diag(Dw Dw', -gamma^2 I),
// and gamma* is bisected to 1e-12 relative. The solver's eta must agree to 1e-7 relative; its
// gain L = P^-1 Y is certified by the H-infinity norm of the error system (<= sqrt(eta)).
// Measured (eta vs eta*, relative): 6.8e-10 (n = 5), 7.2e-11 (10), 7.4e-8 (20), 2.0e-8 (40:
// FDI_SDP_ORACLE_LARGE=1 build/tests/unit/synthesis/synthesis_tests --gtest_filter="*SdpRiccati*").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/riccati.h"
#include "fdi/core/lapack.h"
#include "fdi/model/state_space.h"
#include "fdi/solvers/lmi_problem.h"
#include "fdi/solvers/sdp_barrier.h"

namespace fdi {
namespace {

using solvers::Lmi;
using solvers::LmiProblem;
using solvers::Var;

struct Plant {
  Matrix A, C, Bw, Dw;
};

// bench/sdp's family in structure (brl_family.py, variant "u": A mildly unstable, so Y = 0 is
// infeasible and the gain matters), drawn here from a seeded std::mt19937_64.
Plant draw(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  auto gauss = [&](Index r, Index c, double scale) {
    Matrix M(r, c);
    for (Index j = 0; j < c; ++j)
      for (Index i = 0; i < r; ++i) M(i, j) = scale * N(rng);
    return M;
  };
  const int p = std::max(2, n / 5), nq = p;
  Plant d;
  Matrix A0 = gauss(n, n, 1.0 / std::sqrt(n));
  d.C = gauss(p, n, 1.0 / std::sqrt(n));
  const Matrix B1 = gauss(n, nq, 1.0 / std::sqrt(nq));
  CVector lambda;
  EXPECT_TRUE(lapack::eigenvalues(A0, lambda));
  d.A = A0 + (0.1 - lambda.real().maxCoeff()) * Matrix::Identity(n, n);
  d.Bw = Matrix::Zero(n, nq + p);
  d.Bw.leftCols(nq) = B1;
  d.Dw = Matrix::Zero(p, nq + p);
  d.Dw.rightCols(p) = 0.1 * Matrix::Identity(p, p);
  return d;
}

// True when the filter Riccati equation at gamma has a stabilizing solution X >= 0.
bool achievable(const Plant& d, double gamma) {
  const Index n = d.A.rows(), p = d.C.rows();
  Matrix B(n, p + n);
  B << d.C.transpose(), Matrix::Identity(n, n);
  Matrix R = Matrix::Zero(p + n, p + n);
  R.topLeftCorner(p, p) = d.Dw * d.Dw.transpose();
  R.bottomRightCorner(n, n) = -gamma * gamma * Matrix::Identity(n, n);
  Matrix S = Matrix::Zero(n, p + n);
  S.leftCols(p) = d.Bw * d.Dw.transpose();
  const RiccatiResult r = solve_care(d.A.transpose(), B, d.Bw * d.Bw.transpose(), R, S);
  if (!usable(r.status)) return false;
  CVector ev;
  if (!lapack::eigenvalues(r.X, ev)) return false;
  return ev.real().minCoeff() >= -1e-9 * std::max(1.0, r.X.norm());
}

// gamma* by bisection on achievable(): the smallest achievable level, to `rel` relative.
double optimal_gamma(const Plant& d, double rel) {
  double hi = 1.0;
  while (!achievable(d, hi)) hi *= 2.0;
  double lo = hi / 2.0;
  while (achievable(d, lo) && lo > 1e-12) hi = lo, lo /= 2.0;
  while (hi - lo > rel * hi) {
    const double mid = 0.5 * (lo + hi);
    (achievable(d, mid) ? hi : lo) = mid;
  }
  return hi;
}

struct SdpSolution {
  solvers::SdpResult result;
  Matrix L;
  double cond_P = 0.0;  // spectral condition number of P
};

SdpSolution solve_brl(const Plant& d) {
  const Index n = d.A.rows(), p = d.C.rows(), nw = d.Bw.cols();
  LmiProblem prob;
  const Var P = prob.add_symmetric(n, "P");
  const Var Y = prob.add_matrix(n, p, "Y");
  const Var eta = prob.add_scalar("eta");
  Lmi brl({n, nw}, "BRL");
  brl.add_term(0, 0, P, d.A).add_term(0, 0, Y, -d.C).add_constant(0, 0, Matrix::Identity(n, n));
  brl.add_term(0, 1, P, d.Bw).add_term(0, 1, Y, -d.Dw);
  brl.add_scalar_term(1, 1, eta, -Matrix::Identity(nw, nw));
  prob.add_lmi(brl);
  prob.add_lmi(Lmi({n}, "P>=0").add_congruence(0, P, -1.0), solvers::Strictness::nonstrict, 0.0);
  prob.minimize(solvers::LinearForm().add(eta, 1.0));
  SdpSolution s;
  s.result = solvers::solve_sdp(prob, solvers::SdpOptions{});
  if (s.result.x.size() > 0) {
    const Matrix Pv = prob.value(P, s.result.x), Yv = prob.value(Y, s.result.x);
    s.L = Pv.ldlt().solve(Yv);
    CVector ev;
    EXPECT_TRUE(lapack::eigenvalues(Pv, ev));
    s.cond_P = ev.real().maxCoeff() / ev.real().minCoeff();
  }
  return s;
}

class SdpRiccatiOracle : public ::testing::TestWithParam<int> {};

TEST_P(SdpRiccatiOracle, EtaIsTheFilterRiccatiOptimum) {
  const int n = GetParam();
  // n = 40 takes 5-14 s (the SDP has 1141 variables): run with FDI_SDP_ORACLE_LARGE=1.
  if (n > 20 && std::getenv("FDI_SDP_ORACLE_LARGE") == nullptr) GTEST_SKIP() << "n = 40: set FDI_SDP_ORACLE_LARGE=1";
  const Plant d = draw(n, 20261224u + static_cast<unsigned>(n));
  const double gamma_star = optimal_gamma(d, 1e-12);
  // The bisection's bracket is a certificate in itself: just above gamma* the equation has its
  // solution, just below it has none.
  ASSERT_TRUE(achievable(d, gamma_star * (1 + 1e-9)));
  ASSERT_FALSE(achievable(d, gamma_star * (1 - 1e-9)));

  const SdpSolution s = solve_brl(d);
  ASSERT_TRUE(s.result.status == solvers::SdpStatus::solved || s.result.status == solvers::SdpStatus::solved_inaccurate)
      << s.result.message;
  const double eta_star = gamma_star * gamma_star;
  std::printf("n = %d: eta = %.15g, eta* = %.15g (Riccati), relative difference %.2e, %d Newton steps\n", n,
              s.result.objective, eta_star, std::abs(s.result.objective - eta_star) / eta_star, s.result.ipopt_iterations);
  EXPECT_NEAR(s.result.objective, eta_star, 1e-7 * eta_star) << "n = " << n << ", gamma* = " << gamma_star;
  EXPECT_GE(s.result.objective, eta_star * (1 - 1e-10));  // an interior point is never below the infimum

  // The gain the SDP returns achieves its level on the error system (A - LC, Bw - L Dw, I, 0), to
  // 1e-5: the infimum of the plain problem is approached as lambda_min(P) -> 0 (cond(P) reaches
  // 5e13 at n = 20 and 40), so L = P^-1 Y carries more than the solver's gap (measured: 6e-7 at
  // n = 20, 1.0e-6 at n = 40, below 1e-9 at n = 5 and 10, where cond(P) <= 2e5).
  const StateSpace err(d.A - s.L * d.C, d.Bw - s.L * d.Dw, Matrix::Identity(n, n), Matrix::Zero(n, d.Bw.cols()));
  const HinfResult h = hinf_norm(err);
  ASSERT_TRUE(usable(h.status)) << h.message;
  std::printf("n = %d: ||error system||_inf = %.12g, sqrt(eta) = %.12g, gamma* = %.12g, cond(P) = %.2e\n", n, h.value,
              std::sqrt(s.result.objective), gamma_star, s.cond_P);
  EXPECT_LE(h.value, std::sqrt(s.result.objective) * (1 + 1e-5));
  EXPECT_GE(h.value, gamma_star * (1 - 1e-6));  // and no filter beats gamma*
}

INSTANTIATE_TEST_SUITE_P(Sizes, SdpRiccatiOracle, ::testing::Values(5, 10, 20, 40));

}  // namespace
}  // namespace fdi

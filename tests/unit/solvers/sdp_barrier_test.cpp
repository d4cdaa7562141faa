// solve_sdp: certificates, not printed digits. Every returned point is re-checked here by its own
// eigenvalue computation; objectives are compared with independent references (CVXOPT/CSDP
// values, H-inf norms computed in this file by a frequency sweep).
#include "fdi/solvers/sdp_barrier.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fdi/solvers/lmi_problem.h"
#include "matrix_compare.h"

namespace fdi::solvers {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Options of the tests; SDP_VERBOSE=1 in the environment prints the path (for debugging).
SdpOptions opts() {
  SdpOptions o;
  o.verbose = std::getenv("SDP_VERBOSE") != nullptr;
  if (const char* pl = std::getenv("SDP_IPOPT_PRINT")) o.ipopt_print_level = std::atoi(pl);
  return o;
}

double lambda_max(const MatrixXd& F) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (F + F.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

// Re-check every LMI of a returned point: lambda_max(F_b(x)) <= -margin_b (+ roundoff).
void expect_feasible(const LmiProblem& p, const SdpResult& r) {
  ASSERT_EQ(r.x.size(), p.num_scalars());
  for (std::size_t b = 0; b < p.lmis().size(); ++b) {
    const MatrixXd F = p.evaluate(static_cast<int>(b), r.x);
    const double lmax = lambda_max(F);
    EXPECT_LE(lmax, -r.lmi_margin[b] + 1e3 * 2.2e-16 * F.norm()) << "LMI " << p.lmis()[b].name;
    EXPECT_NEAR(-lmax, r.lmi_min_eig[b], 1e-9 * (1 + F.norm()));
  }
}

// ---------------------------------------------------------------- H-inf norm, independently
double sigma_max(const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, const MatrixXd& D, double w) {
  using CM = Eigen::MatrixXcd;
  const Eigen::Index n = A.rows();
  const CM jwA = std::complex<double>(0, w) * CM::Identity(n, n) - A.cast<std::complex<double>>();
  const CM G = C.cast<std::complex<double>>() * jwA.partialPivLu().solve(B.cast<std::complex<double>>()) +
               D.cast<std::complex<double>>();
  return Eigen::JacobiSVD<CM>(G).singularValues()(0);
}

// sup_w sigma_max(G(jw)): dense log grid over [1e-4, 1e4] rad/s around the eigenvalue
// frequencies, then golden-section search on the bracket of the best grid point.
double hinf_norm_sweep(const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, const MatrixXd& D) {
  double best = sigma_max(A, B, C, D, 0.0), wbest = 0.0;
  const int N = 4000;
  std::vector<double> ws;
  for (int k = 0; k < N; ++k) ws.push_back(std::pow(10.0, -4.0 + 8.0 * k / (N - 1)));
  for (std::size_t k = 0; k < ws.size(); ++k) {
    const double s = sigma_max(A, B, C, D, ws[k]);
    if (s > best) best = s, wbest = static_cast<double>(k);
  }
  if (wbest == 0.0 && sigma_max(A, B, C, D, ws[0]) < best) return best;
  const std::size_t k = static_cast<std::size_t>(wbest);
  double a = ws[k > 0 ? k - 1 : 0], b = ws[std::min(k + 1, ws.size() - 1)];
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = sigma_max(A, B, C, D, c), fd = sigma_max(A, B, C, D, d);
  for (int it = 0; it < 200 && b - a > 1e-14 * b; ++it) {
    if (fc > fd) { b = d; d = c; fd = fc; c = b - g * (b - a); fc = sigma_max(A, B, C, D, c); }
    else { a = c; c = d; fc = fd; d = a + g * (b - a); fd = sigma_max(A, B, C, D, d); }
  }
  return std::max({best, fc, fd});
}

// min gamma s.t. [A'P + PA, PB, C'; B'P, -gamma I, D'; C, D, -gamma I] < 0, P > 0.
struct HinfLmi {
  LmiProblem p;
  Var P, g;
};
HinfLmi hinf_lmi(const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, const MatrixXd& D) {
  HinfLmi h;
  const Eigen::Index n = A.rows(), m = B.cols(), q = C.rows();
  h.P = h.p.add_symmetric(n, "P");
  h.g = h.p.add_scalar("gamma");
  Lmi brl({n, m, q}, "BRL");
  brl.add_term(0, 0, h.P, A).add_term(0, 1, h.P, B).add_constant(2, 0, C).add_constant(2, 1, D);
  brl.add_scalar_term(1, 1, h.g, -MatrixXd::Identity(m, m)).add_scalar_term(2, 2, h.g, -MatrixXd::Identity(q, q));
  h.p.add_lmi(brl, Strictness::strict);
  h.p.add_lmi(Lmi({n}, "P>0").add_congruence(0, h.P, -1.0), Strictness::strict);
  h.p.minimize(LinearForm().add(h.g, 1.0));
  return h;
}

struct Sys {
  MatrixXd A, B, C, D;
};
Sys random_stable(int n, int m, int q, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> N01;
  auto rnd = [&](int r, int c) { MatrixXd M(r, c); for (int j = 0; j < c; ++j) for (int i = 0; i < r; ++i) M(i, j) = N01(gen); return M; };
  Sys s{rnd(n, n), rnd(n, m), rnd(q, n), 0.3 * rnd(q, m)};
  const double a = Eigen::EigenSolver<MatrixXd>(s.A).eigenvalues().real().maxCoeff();
  s.A -= (a + 0.3) * MatrixXd::Identity(n, n);  // spectral abscissa -0.3
  return s;
}

TEST(SdpBarrier, RandomBrlMatchesHinfNorm) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Sys s = random_stable(4 + static_cast<int>(seed), 2, 2, seed);
    const double ref = hinf_norm_sweep(s.A, s.B, s.C, s.D);
    HinfLmi h = hinf_lmi(s.A, s.B, s.C, s.D);
    const SdpResult r = solve_sdp(h.p, opts());
    ASSERT_EQ(r.status, SdpStatus::solved) << r.message;
    expect_feasible(h.p, r);
    EXPECT_TRUE(test::near(r.objective, ref, 1e-6)) << "seed " << seed;
    EXPECT_LE(r.gap_bound, 1e-8 * std::max(1.0, r.objective));
  }
}

TEST(SdpBarrier, BadlyScaledBrl) {
  // A similarity T = diag(1e-3, 1e-1, 1e1, 1e3) spreads the entries over 1e-6 .. 1e6 and leaves the
  // H-inf norm unchanged.
  const Sys s = random_stable(4, 2, 2, 11);
  const VectorXd t = (VectorXd(4) << 1e-3, 1e-1, 1e1, 1e3).finished();
  const MatrixXd T = t.asDiagonal(), Ti = t.cwiseInverse().asDiagonal();
  const MatrixXd A = T * s.A * Ti, B = T * s.B, C = s.C * Ti;
  EXPECT_GT(A.cwiseAbs().maxCoeff() / A.cwiseAbs().minCoeff(), 1e9);
  const double ref = hinf_norm_sweep(s.A, s.B, s.C, s.D);
  HinfLmi h = hinf_lmi(A, B, C, s.D);
  const SdpResult r = solve_sdp(h.p, opts());
  ASSERT_EQ(r.status, SdpStatus::solved) << r.message;
  expect_feasible(h.p, r);
  EXPECT_TRUE(test::near(r.objective, ref, 1e-6));
}

// ---------------------------------------------------------------- the pendulum of Tan & Habib
TEST(SdpBarrier, PendulumTanHabib) {
  const double l = 0.402, g = 9.81, mc = 1.12, mp = 0.11, fc = 0.05, J = 0.0136;
  const double a = l * l + J / (mc + mp), mu = l * (mc + mp);
  MatrixXd A(4, 4);
  A << 0, 0, 1, 0, 0, 0, 0, 1, 0, l * mu * g / J, -a * fc / J, 0, 0, mu * g / J, -l * fc / J, 0;
  const MatrixXd Q = (MatrixXd(4, 1) << 0, 0, a / J, l / J).finished() * (2.5 / 17.463);  // Q = B
  MatrixXd Tr(4, 4);  // paper's row order: flipud(Q') of the Householder QR of F = e_2
  Tr << 0, 0, 0, 1, 0, 0, 1, 0, -1, 0, 0, 0, 0, -1, 0, 0;
  const MatrixXd TC = Tr;  // C = I
  const MatrixXd C1 = TC.topRows(3), C2 = TC.bottomRows(1);
  const double F2 = (Tr * (MatrixXd(4, 1) << 0, 1, 0, 0).finished())(3, 0);
  const MatrixXd Vi = (VectorXd(3) << 1e-5, 1e-4, 1.0).finished().asDiagonal();
  LmiProblem p;
  const Var P = p.add_symmetric(4, "P"), W1 = p.add_matrix(1, 3, "W1"), gam = p.add_scalar("gamma");
  Lmi lmi({4, 1, 1}, "BRL");
  lmi.add_term(0, 0, P, A).add_constant(0, 0, -2.0 * C1.transpose() * Vi * C1).add_term(0, 1, P, Q);
  lmi.add_term(2, 0, W1, C1).add_constant(2, 0, C2 / F2);  // W Tr C = W1 C1 + F2^-1 C2
  lmi.add_scalar_term(1, 1, gam, -MatrixXd::Ones(1, 1)).add_scalar_term(2, 2, gam, -MatrixXd::Ones(1, 1));
  p.add_lmi(lmi, Strictness::strict);
  p.add_lmi(Lmi({4}, "P>0").add_congruence(0, P, -1.0), Strictness::strict);
  p.minimize(LinearForm().add(gam, 1.0));
  const SdpResult r = solve_sdp(p, opts());
  ASSERT_EQ(r.status, SdpStatus::solved) << r.message;
  expect_feasible(p, r);
  EXPECT_TRUE(test::near(r.objective, 0.0097327905, 1e-6)) << r.message;
  const MatrixXd Pv = p.value(P, r.x);
  const MatrixXd L = Pv.ldlt().solve(C1.transpose() * Vi);
  EXPECT_LT(Eigen::EigenSolver<MatrixXd>(A - L * C1).eigenvalues().real().maxCoeff(), 0.0);

  // Second stage: the analytic centre at gamma <= (1 + 1e-6) gamma* keeps P further from singular.
  SdpOptions o = opts();
  o.recentre = true;
  const SdpResult rc = solve_sdp(p, o);
  ASSERT_EQ(rc.status, SdpStatus::solved) << rc.message;
  expect_feasible(p, rc);
  EXPECT_LE(rc.objective, rc.objective_before_recentre * (1 + 1e-6) * (1 + 1e-12));
  EXPECT_GT(rc.lmi_min_eig[1], r.lmi_min_eig[1]);
}

// ---------------------------------------------------------------- BRL observer family
struct BrlData {
  int n, p, nq, nw;
  double eps;
  MatrixXd A, C, Bw, Dw;
};
BrlData read_brl(const std::string& tag) {
  std::ifstream f(std::string(FDI_SOLVERS_TEST_DATA "/").append(tag).append(".txt"));
  BrlData d{};
  f >> d.n >> d.p >> d.nq >> d.nw >> d.eps;
  auto rd = [&](int r, int c) { MatrixXd M(r, c); for (int i = 0; i < r; ++i) for (int j = 0; j < c; ++j) f >> M(i, j); return M; };
  d.A = rd(d.n, d.n);
  d.C = rd(d.p, d.n);
  d.Bw = rd(d.n, d.nw);
  d.Dw = rd(d.p, d.nw);
  EXPECT_TRUE(static_cast<bool>(f)) << tag;
  return d;
}

// min eta s.t. the BRL block `brl` <= 0 and P >= eps I, solved and its point re-checked; eta0 > 0:
// phase I starts at P = 0, eta = eta0 (else at 0).
SdpResult solve_brl(LmiProblem& p, const Lmi& brl, const Var& P, const Var& eta, const BrlData& d, const char* tag,
                    double eta0 = 0.0) {
  p.add_lmi(brl);
  p.add_lmi(Lmi({d.n}).add_congruence(0, P, -1.0), Strictness::nonstrict, d.eps);
  p.minimize(LinearForm().add(eta, 1.0));
  SdpOptions o = opts();
  if (eta0 > 0) {
    o.x0 = Eigen::VectorXd::Zero(p.num_scalars());
    o.x0(p.index(eta, 0)) = eta0;
  }
  SdpResult r = solve_sdp(p, o);
  EXPECT_EQ(r.status, SdpStatus::solved) << tag << ": " << r.message;
  if (r.status == SdpStatus::solved) expect_feasible(p, r);
  return r;
}

TEST(SdpBarrier, BrlFamilyAgainstCvxoptAndCsdp) {
  // eta* of CVXOPT and CSDP on brl_family.py's SDPA files (data/README.md): {CVXOPT, CSDP}.
  const struct { const char* tag; double cvxopt, csdp; } cases[] = {
      {"brl_u_n005", 3.037815609796897, 3.0378179818114277},
      {"brl_u_n005_PgeI1", 3.7397476919057993, 3.7397483889671266},
      {"brl_u_n010", 0.8776335495257396, 0.8776338234240287},
      {"brl_u_n010_PgeI1", 1.9893678605169414, 1.989368265515299},
  };
  for (const auto& c : cases) {
    const BrlData d = read_brl(c.tag);
    LmiProblem p;
    const Var P = p.add_symmetric(d.n), Y = p.add_matrix(d.n, d.p), eta = p.add_scalar();
    Lmi brl({d.n, d.nw});
    brl.add_term(0, 0, P, d.A).add_term(0, 0, Y, -d.C).add_constant(0, 0, MatrixXd::Identity(d.n, d.n));
    brl.add_term(0, 1, P, d.Bw).add_term(0, 1, Y, -d.Dw).add_scalar_term(1, 1, eta, -MatrixXd::Identity(d.nw, d.nw));
    const SdpResult r = solve_brl(p, brl, P, eta, d, c.tag);
    ASSERT_EQ(r.status, SdpStatus::solved);
    // The two references differ by up to 8e-7 relative; ours must be within 1e-6 of the better
    // (lower: both are feasible points of a minimisation) and not below it by more than the gap.
    const double ref = std::min(c.cvxopt, c.csdp);
    EXPECT_TRUE(test::near(r.objective, ref, 1e-6)) << c.tag;
    EXPECT_GE(r.objective, ref - 1e-6 * ref) << c.tag;
    if (d.eps > 0) {
      EXPECT_NEAR(r.lmi_min_eig[1], 1.0, 1e-6);  // P >= I active at the optimum
    }
  }
}

// The projection lemma (issue 16): on brl_family's data (Bw = [B1, 0], Dw = [0, 0.1 I], so Bw Dw' = 0)
// the gain is eliminated: min eta s.t. [[A'P + P A + I - eta C'R^-1 C, P B1], [B1'P, -eta I]] <= 0,
// P >= eps I (R = Dw Dw'), whose minimiser gives the full problem's Y* = eta C' R^-1 in closed form.
// Certified: that (P, Y*, eta) is feasible for the full BRL LMI (its own eigenvalues) and eta is
// CVXOPT's / CSDP's optimum of the full problem. Phase I starts at P = 0, eta = 1 (bench/sdp's
// reduced_start: from eta = 0 the path raises eta only geometrically; the plain n = 10 case then ended
// solved_inaccurate after 66 Newton steps, 20 from eta = 1).
TEST(SdpBarrier, BrlFamilyWithTheGainEliminated) {
  const struct { const char* tag; double cvxopt, csdp; } cases[] = {
      {"brl_u_n005", 3.037815609796897, 3.0378179818114277},
      {"brl_u_n005_PgeI1", 3.7397476919057993, 3.7397483889671266},
      {"brl_u_n010", 0.8776335495257396, 0.8776338234240287},
      {"brl_u_n010_PgeI1", 1.9893678605169414, 1.989368265515299},
  };
  for (const auto& c : cases) {
    const BrlData d = read_brl(c.tag);
    ASSERT_LT((d.Bw * d.Dw.transpose()).norm(), 1e-15) << c.tag;  // the family's structure
    const MatrixXd Ri = (d.Dw * d.Dw.transpose()).inverse(), B1 = d.Bw.leftCols(d.nq);
    LmiProblem red;
    const Var P = red.add_symmetric(d.n), eta = red.add_scalar();
    Lmi brl({d.n, d.nq});
    brl.add_term(0, 0, P, d.A).add_constant(0, 0, MatrixXd::Identity(d.n, d.n));
    brl.add_scalar_term(0, 0, eta, -d.C.transpose() * Ri * d.C).add_term(0, 1, P, B1);
    brl.add_scalar_term(1, 1, eta, -MatrixXd::Identity(d.nq, d.nq));
    const SdpResult r = solve_brl(red, brl, P, eta, d, c.tag, 1.0);
    ASSERT_EQ(r.status, SdpStatus::solved);
    EXPECT_LE(r.phase1_iterations, 8) << c.tag;  // 2-3 measured; from eta = 0 up to 26 (n = 20)
    const MatrixXd Pv = red.value(P, r.x);
    const double e = r.objective;
    const MatrixXd Y = e * d.C.transpose() * Ri;
    // The full BRL block at (P, Y*, eta), assembled here from the matrices.
    MatrixXd M(d.n + d.nw, d.n + d.nw);
    M.topLeftCorner(d.n, d.n) = d.A.transpose() * Pv + Pv * d.A - d.C.transpose() * Y.transpose() - Y * d.C +
                                MatrixXd::Identity(d.n, d.n);
    M.topRightCorner(d.n, d.nw) = Pv * d.Bw - Y * d.Dw;
    M.bottomLeftCorner(d.nw, d.n) = M.topRightCorner(d.n, d.nw).transpose();
    M.bottomRightCorner(d.nw, d.nw) = -e * MatrixXd::Identity(d.nw, d.nw);
    EXPECT_LE(lambda_max(M), 1e3 * 2.2e-16 * M.norm()) << c.tag;
    const double ref = std::min(c.cvxopt, c.csdp);
    EXPECT_TRUE(test::near(e, ref, 1e-6)) << c.tag << ": " << e;
    EXPECT_GE(e, ref - 1e-6 * ref) << c.tag;
    if (d.eps > 0) {
      EXPECT_NEAR(r.lmi_min_eig[1], 1.0, 1e-6);  // P >= I active at the optimum, as in the full problem
    }
  }
}

// ---------------------------------------------------------------- classification
TEST(SdpBarrier, InfeasibleLyapunovIsCertified) {
  // A unstable: no P >= I with A'P + PA <= -I.
  MatrixXd A(2, 2);
  A << 0.5, 1, 0, -1;
  LmiProblem p;
  const Var P = p.add_symmetric(2);
  p.add_lmi(Lmi({2}).add_term(0, 0, P, A).add_constant(0, 0, MatrixXd::Identity(2, 2)));
  p.add_lmi(Lmi({2}).add_congruence(0, P, -1.0).add_constant(0, 0, MatrixXd::Identity(2, 2)));
  const SdpResult r = solve_sdp(p, opts());
  EXPECT_EQ(r.status, SdpStatus::infeasible) << r.message;
  EXPECT_LT(r.phase1_bound, 0.0);
}

TEST(SdpBarrier, InfeasibleBoundsAndInequality) {
  // x >= 1 (as a 1x1 LMI), x <= 0.5 (as an inequality).
  LmiProblem p;
  const Var x = p.add_scalar();
  p.add_lmi(Lmi({1}).add_scalar_term(0, 0, x, -MatrixXd::Ones(1, 1)).add_constant(0, 0, MatrixXd::Ones(1, 1)));
  p.add_inequality(LinearForm().add(x, 1.0), 0.5);
  p.minimize(LinearForm().add(x, 1.0));
  const SdpResult r = solve_sdp(p, opts());
  EXPECT_EQ(r.status, SdpStatus::infeasible) << r.message;
  EXPECT_LT(r.phase1_bound, 0.0);
  EXPECT_NEAR(r.phase1_bound, -0.25, 0.05);  // max t: 1 - x + t <= 0, x - 0.5 + t <= 0 -> t* = -1/4
}

// Phase I's certificate (certified_gap in sdp_barrier.cpp): max t <= t(x) + gap with Nesterov's
// bound from the Newton decrement, at any point. A problem whose phase-I optimum t* is known
// exactly: A = diag(0.5, -1) with P12 = 0 (an equality row) decouples into scalar rows, and
// max t s.t. A'P + PA + (1 + t) I <= 0, -P + (1 + t) I <= 0 is t* = -1 (P11 + 1 + t <= 0 and
// -P11 + 1 + t <= 0 meet at P11 = 0). The reported bound is an upper bound on t*, below 0.
LmiProblem infeasible_with_equality() {
  MatrixXd A = MatrixXd::Zero(2, 2);
  A.diagonal() << 0.5, -1;
  LmiProblem p;
  const Var P = p.add_symmetric(2);
  p.add_lmi(Lmi({2}).add_term(0, 0, P, A).add_constant(0, 0, MatrixXd::Identity(2, 2)));
  p.add_lmi(Lmi({2}).add_congruence(0, P, -1.0).add_constant(0, 0, MatrixXd::Identity(2, 2)));
  MatrixXd e12 = MatrixXd::Zero(2, 2);
  e12(0, 1) = 1.0;
  p.add_equality(LinearForm().add(P, e12), 0.0);
  p.minimize(LinearForm().add(P, 1.0));
  return p;
}

TEST(SdpBarrier, InfeasibleIsCertifiedByAnUpperBoundOnPhaseI) {
  const LmiProblem p = infeasible_with_equality();
  const SdpResult r = solve_sdp(p, opts());
  ASSERT_EQ(r.status, SdpStatus::infeasible) << r.message;
  EXPECT_GE(r.phase1_bound, -1.0 - 1e-12) << r.message;  // a bound on t* = -1, never below it
  EXPECT_LT(r.phase1_bound, -1.0 + 1e-6) << r.message;   // and tight on the converged path
  // Cut short (iteration limits): either still certified by a valid bound, or failed; never a
  // bound below t*.
  for (int limit : {1, 2, 3}) {
    SdpOptions o = opts();
    o.max_outer_iterations = limit;
    const SdpResult c = solve_sdp(p, o);
    EXPECT_TRUE(c.status == SdpStatus::infeasible || c.status == SdpStatus::failed) << c.message;
    if (c.status == SdpStatus::infeasible) {
      EXPECT_GE(c.phase1_bound, -1.0 - 1e-12) << limit << ": " << c.message;
    }
    o = opts();
    o.max_newton_per_centering = limit;
    const SdpResult d = solve_sdp(p, o);
    EXPECT_TRUE(d.status == SdpStatus::infeasible || d.status == SdpStatus::failed) << d.message;
    if (d.status == SdpStatus::infeasible) {
      EXPECT_GE(d.phase1_bound, -1.0 - 1e-12) << limit << ": " << d.message;
    }
  }
}

// Feasible problems whose phase-I path is cut short (iteration limits) before t > 0: the phase-I
// point is then not a converged centre, and t + theta / tau there proves nothing. They must not be
// reported infeasible: failed, with the message saying there is no certificate. (Whether the
// former rule, t + theta / tau at the returned point, read these as infeasible was not measured.)
TEST(SdpBarrier, PhaseICutShortOnAFeasibleProblemIsNotInfeasible) {
  std::vector<std::pair<std::string, LmiProblem>> problems;
  for (double delta : {1e-3, 1e-1}) {
    // 1 <= x <= 1 + 2 delta: max t = delta.
    LmiProblem p;
    const Var x = p.add_scalar();
    p.add_lmi(Lmi({1}).add_scalar_term(0, 0, x, -MatrixXd::Ones(1, 1)).add_constant(0, 0, MatrixXd::Ones(1, 1)));
    p.add_inequality(LinearForm().add(x, 1.0), 1.0 + 2 * delta);
    p.minimize(LinearForm().add(x, 1.0));
    problems.emplace_back("interval " + std::to_string(delta), p);
  }
  {
    // A Lyapunov LMI of a slow stable mode (eigenvalue -1e-2): feasible, P large, from P = 0.
    MatrixXd A(2, 2);
    A << -1e-2, 1, 0, -1;
    LmiProblem p;
    const Var P = p.add_symmetric(2);
    p.add_lmi(Lmi({2}).add_term(0, 0, P, A).add_constant(0, 0, MatrixXd::Identity(2, 2)));
    p.add_lmi(Lmi({2}).add_congruence(0, P, -1.0).add_constant(0, 0, MatrixXd::Identity(2, 2)));
    p.minimize(LinearForm().add(P, 1.0));
    problems.emplace_back("slow Lyapunov", p);
  }
  for (const auto& [tag, p] : problems) {
    const SdpResult full = solve_sdp(p, opts());
    ASSERT_EQ(full.status, SdpStatus::solved) << tag << ": " << full.message;
    for (int limit : {1, 2, 3}) {
      for (bool newton : {false, true}) {
        SdpOptions o = opts();
        (newton ? o.max_newton_per_centering : o.max_outer_iterations) = limit;
        const SdpResult r = solve_sdp(p, o);
        const std::string what = tag + (newton ? ", Newton steps " : ", centerings ") + std::to_string(limit);
        EXPECT_NE(r.status, SdpStatus::infeasible) << what << ": " << r.message;
        if (r.status == SdpStatus::failed && r.phase1_iterations > 0 && r.message.rfind("phase I", 0) == 0) {
          EXPECT_NE(r.message.find("no certificate"), std::string::npos) << what << ": " << r.message;
        }
      }
    }
  }
}

TEST(SdpBarrier, UnboundedIsClassified) {
  // min tr X s.t. X <= 0.
  LmiProblem p;
  const Var X = p.add_symmetric(2);
  p.add_lmi(Lmi({2}).add_congruence(0, X));
  p.minimize(LinearForm().add(X, 1.0));
  const SdpResult r = solve_sdp(p, opts());
  EXPECT_EQ(r.status, SdpStatus::unbounded) << r.message;
}

TEST(SdpBarrier, EqualitiesAndBounds) {
  // min x1 + x2 s.t. [x1 1; 1 x2] >= 0, x1 = 2 x2, x2 <= 10  ->  x2 = 1/sqrt 2, obj = 3/sqrt 2.
  LmiProblem p;
  const Var x1 = p.add_scalar(), x2 = p.add_scalar();
  Lmi lmi({1, 1});
  lmi.add_scalar_term(0, 0, x1, -MatrixXd::Ones(1, 1)).add_scalar_term(1, 1, x2, -MatrixXd::Ones(1, 1));
  lmi.add_constant(1, 0, -MatrixXd::Ones(1, 1));
  p.add_lmi(lmi);
  p.add_equality(LinearForm().add(x1, 1.0).add(x2, -2.0), 0.0);
  p.set_bounds(x2.offset, -LmiProblem::inf, 10.0);
  p.minimize(LinearForm().add(x1, 1.0).add(x2, 1.0));
  const SdpResult r = solve_sdp(p, opts());
  ASSERT_EQ(r.status, SdpStatus::solved) << r.message;
  expect_feasible(p, r);
  EXPECT_TRUE(test::near(r.objective, 3.0 / std::sqrt(2.0), 1e-7));
  EXPECT_LT(r.equality_residual, 1e-9);
  // Ipopt's KKT matrix [H E'; E 0] has one negative eigenvalue: its inertia check accepted the
  // dense LDL' (dense_ma27.h) at every Newton step.
  EXPECT_GE(r.profile.kkt_factorizations, r.ipopt_iterations);
}

// ---------------------------------------------------------------- derivatives
// Matrices with entries uniform in [-1, 1], column by column, from one seeded generator.
struct UniformMatrices {
  explicit UniformMatrices(unsigned seed) : gen(seed) {}
  double scalar() { return U(gen); }
  MatrixXd operator()(int r, int c) {
    MatrixXd M(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) M(i, j) = U(gen);
    return M;
  }
  std::mt19937 gen;
  std::uniform_real_distribution<double> U{-1, 1};
};

TEST(SdpBarrier, GradientAndHessianMatchFiniteDifferences) {
  // Every kind of term: symmetric and full variables with left/right factors, a congruence, a
  // scalar term, an inequality and a bound; at an interior point.
  const int n = 3;
  UniformMatrices rnd(5);
  LmiProblem p;
  const Var P = p.add_symmetric(n), Y = p.add_matrix(n, 2), g = p.add_scalar();
  Lmi a({n, 2});
  a.add_term(0, 0, rnd(n, n), P, rnd(n, n)).add_term(0, 0, Y, rnd(2, n)).add_term(0, 1, P, rnd(n, 2));
  a.add_term(1, 0, rnd(2, n), P, rnd(n, n)).add_scalar_term(1, 1, g, MatrixXd::Identity(2, 2));
  a.add_constant(0, 0, -20.0 * MatrixXd::Identity(n, n)).add_constant(1, 1, -20.0 * MatrixXd::Identity(2, 2));
  p.add_lmi(a);
  p.add_lmi(Lmi({n}).add_congruence(0, P, rnd(n, n), 0.7).add_constant(0, 0, -10.0 * MatrixXd::Identity(n, n)));
  p.add_inequality(LinearForm().add(g, 1.0).add(Y, rnd(n, 2)), 5.0);
  p.set_bounds(g.offset, -3.0, 3.0);
  VectorXd x(p.num_scalars());
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = 0.2 * rnd.scalar();
  const BarrierValue v = evaluate_barrier(p, x);
  ASSERT_TRUE(v.inside);
  const double h = 1e-5;
  VectorXd gfd(x.size());
  MatrixXd Hfd(x.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    const BarrierValue vp = evaluate_barrier(p, xp), vm = evaluate_barrier(p, xm);
    gfd(i) = (vp.value - vm.value) / (2 * h);
    Hfd.col(i) = (vp.gradient - vm.gradient) / (2 * h);
  }
  EXPECT_TRUE(test::near(v.gradient, gfd, 1e-7));
  EXPECT_TRUE(test::near(v.hessian, Hfd, 1e-7));
  EXPECT_TRUE(test::near(v.hessian, MatrixXd(v.hessian.transpose()), 1e-14));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(v.hessian).eigenvalues().minCoeff(), 0.0);
}

TEST(SdpBarrier, HessianIsTheTraceFormOfTheExpandedCoefficients) {
  // The defining property H_ij = sum_b tr(S_b F_bi S_b F_bj), S_b = (-F_b(x))^-1, with F_bi from
  // LmiProblem::coefficients (the terms expanded entry by entry, not the barrier's structured
  // products): every pair of terms the structured assembly distinguishes (a term with itself,
  // symmetric or full; two symmetric or two full variables; symmetric with full; left factors
  // other than I; a congruence; a scalar), plus the linear rows' part sum_r a_r a_r' / s_r^2,
  // s_r = b_r - a_r'x, over the inequalities and the finite bounds (two-sided and one-sided), at an
  // interior point, to roundoff (1e-12 of max |H|).
  const int n = 6;
  UniformMatrices rnd(11);
  LmiProblem p;
  const Var P = p.add_symmetric(n), Q = p.add_symmetric(n), Y = p.add_matrix(n, 3), Z = p.add_matrix(2, n);
  const Var g = p.add_scalar();
  Lmi a({n, 3});
  a.add_term(0, 0, P, rnd(n, n)).add_term(0, 0, rnd(n, n), Q, rnd(n, n)).add_term(0, 0, Y, rnd(3, n));
  a.add_term(0, 1, P, rnd(n, 3)).add_term(0, 1, Y, rnd(3, 3)).add_term(0, 0, rnd(n, 2), Z, rnd(n, n));
  a.add_scalar_term(1, 1, g, -MatrixXd::Identity(3, 3));
  a.add_constant(0, 0, -30.0 * MatrixXd::Identity(n, n)).add_constant(1, 1, -30.0 * MatrixXd::Identity(3, 3));
  p.add_lmi(a);
  p.add_lmi(Lmi({n}).add_congruence(0, P, rnd(n, n), -0.7).add_congruence(0, Q, 0.4).add_constant(0, 0, -10.0 * MatrixXd::Identity(n, n)));
  VectorXd x(p.num_scalars());
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = 0.1 * rnd.scalar();
  p.add_inequality(LinearForm().add(g, 1.0).add(Y, rnd(n, 3)), 5.0);
  p.add_inequality(LinearForm().add(Z, rnd(2, n)).add(g, -0.5), 4.0);
  p.set_bounds(g, -3.0, 3.0);
  p.set_bounds(p.index(Z, 0, 1), -1.0, LmiProblem::inf);
  p.set_bounds(p.index(Y, 2, 1), -LmiProblem::inf, 0.5);
  const BarrierValue v = evaluate_barrier(p, x);
  ASSERT_TRUE(v.inside);
  const Eigen::Index m = x.size();
  MatrixXd H = MatrixXd::Zero(m, m);
  // Linear rows from LmiProblem's own inspection (not the barrier's stacked A): a'x <= b, -x_i <=
  // -l_i, x_i <= u_i.
  int rows = 0;
  auto add_row = [&](const VectorXd& ar, double br) {
    const double s = br - ar.dot(x);
    ASSERT_GT(s, 0.0);
    H += ar * ar.transpose() / (s * s);
    ++rows;
  };
  for (const LinearRow& q : p.inequalities()) add_row(VectorXd(q.a), q.b);
  for (Eigen::Index i = 0; i < m; ++i) {
    if (std::isfinite(p.lower()(i))) add_row(-VectorXd::Unit(m, i), -p.lower()(i));
    if (std::isfinite(p.upper()(i))) add_row(VectorXd::Unit(m, i), p.upper()(i));
  }
  ASSERT_EQ(rows, 2 + 2 + 1 + 1);
  const MatrixXd H_rows = H;
  for (int b = 0; b < static_cast<int>(p.lmis().size()); ++b) {
    const Eigen::Index N = p.lmis()[b].size;
    const MatrixXd S = MatrixXd(-p.evaluate(b, x)).inverse();
    const MatrixXd Fc = MatrixXd(p.coefficients(b));  // column i = vec(F_bi)
    std::vector<MatrixXd> SF(static_cast<std::size_t>(m));
    for (Eigen::Index i = 0; i < m; ++i) SF[i] = S * Eigen::Map<const MatrixXd>(Fc.col(i).data(), N, N);
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < m; ++j) H(i, j) += (SF[i] * SF[j]).trace();
  }
  ASSERT_GT(H.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((v.hessian - H).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
  // The rows' part is not lost in roundoff of the LMIs' part: leaving it out fails the check.
  EXPECT_GT((v.hessian - (H - H_rows)).cwiseAbs().maxCoeff(), 1e-6 * H.cwiseAbs().maxCoeff());
  EXPECT_EQ(v.hessian, MatrixXd(v.hessian.transpose()));  // exactly symmetric
}

TEST(SdpBarrier, MisuseThrows) {
  LmiProblem p;
  const Var X = p.add_symmetric(2);
  p.add_lmi(Lmi({2}).add_congruence(0, X));
  SdpOptions o;
  o.x0 = VectorXd::Zero(5);
  EXPECT_THROW(solve_sdp(p, o), std::invalid_argument);
  EXPECT_THROW(solve_sdp(LmiProblem()), std::invalid_argument);
  EXPECT_THROW(evaluate_barrier(p, VectorXd::Zero(2)), std::invalid_argument);
}

}  // namespace
}  // namespace fdi::solvers

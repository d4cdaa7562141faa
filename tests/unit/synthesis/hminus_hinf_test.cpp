// hminus_hinf_observer: the certificates of the mixed H-/H-inf observer, recomputed here from the
// returned gains by other means than the library's: the vertex BRLs assembled from the plant's
// vertex matrices and factorised in long double; ||(u, d, w) -> r||_inf (Hamiltonian level sets)
// at seeded random points of the box, through the series connection plant -> generator; the H-
// index of the generator's internal form Rf (series connection and minimal realization,
// certify_generator) on a grid twice as fine as the library's; the first SDP re-solved by CSDP
// (tests/reference/hminus_hinf).
#include "fdi/synthesis/hminus_hinf.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/interconnect.h"
#include "fdi/model/model_file.h"

namespace fdi {
namespace {

std::string hh_data(const std::string& name) { return std::string(FDI_SYNTHESIS_TEST_DATA) + "/" + name; }

using HhLMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

double hh_test_sigma_min(const StateSpace& G, double w) {
  return Eigen::JacobiSVD<CMatrix>(frequency_response(G, Complex(0.0, w))).singularValues().minCoeff();
}

// The (x, e) error system of vertex k from (u, d, w) to r, from the definitions (robust_lmi.h).
HhLMatrix hh_vertex_brl(const ParameterPolytope& poly, std::size_t k, const HminusHinfResult& r) {
  const StateSpace& P0 = poly.nominal;
  const Index n = P0.order(), q = r.V.rows();
  std::vector<Index> v = P0.input_indices("u");
  for (const char* g : {"d", "w"})
    for (Index j : P0.input_indices(g)) v.push_back(j);
  const Index nv = static_cast<Index>(v.size()), nx = r.state_in_lmi ? n : 0, ns = nx + n;
  Matrix A = Matrix::Zero(ns, ns), B(ns, nv), C(q, ns), D(q, nv), Bt(n, nv), Dt(P0.num_outputs(), nv);
  const std::vector<Index> u = P0.input_indices("u");
  for (Index c = 0; c < nv; ++c) {
    const Index j = v[static_cast<std::size_t>(c)];
    const bool control = c < static_cast<Index>(u.size());
    Bt.col(c) = poly.B[k].col(j);
    if (control) Bt.col(c) -= P0.B().col(j);
    Dt.col(c) = poly.D[k].col(j);
    if (control) Dt.col(c) -= P0.D().col(j);
    if (nx) B.col(c).head(n) = poly.B[k].col(j);
  }
  if (nx) {
    A.topLeftCorner(n, n) = poly.A[k];
    A.bottomLeftCorner(n, n) = poly.A[k] - P0.A() - r.L * (poly.C[k] - P0.C());
    C.leftCols(n) = r.V * (poly.C[k] - P0.C());
  }
  A.bottomRightCorner(n, n) = P0.A() - r.L * P0.C();
  B.bottomRows(n) = Bt - r.L * Dt;
  C.rightCols(n) = r.V * P0.C();
  D = r.V * Dt;
  Matrix P = Matrix::Zero(ns, ns);
  if (nx) P.topLeftCorner(n, n) = r.P1;
  P.bottomRightCorner(n, n) = r.P2;
  const HhLMatrix Al = A.cast<long double>(), Bl = B.cast<long double>(), Cl = C.cast<long double>(),
                  Dl = D.cast<long double>(), Pl = P.cast<long double>();
  const long double g = r.gamma_guaranteed;
  HhLMatrix M = HhLMatrix::Zero(ns + nv + q, ns + nv + q);
  M.topLeftCorner(ns, ns) = Al.transpose() * Pl + Pl * Al;
  M.block(0, ns, ns, nv) = Pl * Bl;
  M.block(ns, 0, nv, ns) = (Pl * Bl).transpose();
  M.block(ns, ns, nv, nv) = -g * HhLMatrix::Identity(nv, nv);
  M.block(ns + nv, 0, q, ns) = Cl;
  M.block(0, ns + nv, ns, q) = Cl.transpose();
  M.block(ns + nv, ns, q, nv) = Dl;
  M.block(ns, ns + nv, nv, q) = Dl.transpose();
  M.block(ns + nv, ns + nv, q, q) = -g * HhLMatrix::Identity(q, q);
  return M;
}

bool hh_negative_ld(const HhLMatrix& M) {
  const long double margin = 100.0L * static_cast<long double>(tol::eps) * M.cwiseAbs().maxCoeff();
  return Eigen::LLT<HhLMatrix>(-M - margin * HhLMatrix::Identity(M.rows(), M.cols())).info() == Eigen::Success;
}

// A plant with uncertain A (x in the LMI), u, d, w and two faults: beta grows over the iterations
// and every certificate holds.
TEST(HminusHinf, BetaGrowsAndTheCertificatesHold) {
  const Model model = Model::load(hh_data("robust_affine.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  HminusHinfOptions o;
  o.w1 = 0.0;
  o.w2 = 2.0;
  const HminusHinfResult r = hminus_hinf_observer(poly, o);
  ASSERT_TRUE(usable(r.status)) << r.message;
  ASSERT_TRUE(r.state_in_lmi);
  EXPECT_EQ(r.vertices, 4);
  EXPECT_EQ(r.gamma_guaranteed, 1.0);
  // Monotone: no accepted step lowers the LMI's beta; the last is well above the first (measured 0.5325 -> 0.625..0.777,
  // depending on where the scheme stalls).
  ASSERT_GE(r.steps.size(), 4u);
  for (std::size_t k = 1; k < r.steps.size(); ++k) EXPECT_GE(r.steps[k].beta, r.steps[k - 1].beta) << "step " << k;
  EXPECT_GE(r.beta_lmi, 1.1 * r.beta_initial);
  // The GKYP bound is exact at the final gains: the LMI's beta is a lower bound of the grid's.
  EXPECT_LE(r.beta_lmi, r.beta_grid * (1 + 1e-9));
  ASSERT_TRUE(r.hamiltonian_certified);
  // H-inf: the vertex BRLs with diag(P1, P2) and gamma, in long double; P1, P2 > 0.
  EXPECT_EQ(Eigen::LLT<Matrix>(r.P1).info(), Eigen::Success);
  EXPECT_EQ(Eigen::LLT<Matrix>(r.P2).info(), Eigen::Success);
  for (std::size_t k = 0; k < poly.A.size(); ++k) EXPECT_TRUE(hh_negative_ld(hh_vertex_brl(poly, k, r))) << "vertex " << k;
  EXPECT_LE(r.gamma_vertex_max, r.gamma_guaranteed);
  EXPECT_TRUE(is_stable(poles(r.generator.Q), false));
  // H- of the generator's internal form (independent realization) on a grid twice as fine.
  const StateSpace& Rf = r.generator.Rf;
  ASSERT_EQ(Rf.num_inputs(), 2);
  double lowest = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 4000; ++k) lowest = std::min(lowest, hh_test_sigma_min(Rf, o.w1 + (o.w2 - o.w1) * k / 4000.0));
  EXPECT_GE(lowest, r.beta * (1 - 1e-9));
  EXPECT_LE(lowest, r.beta * (1 + 1e-4));  // not vacuous: the certified value is the band's minimum
  // ||(u, d, w) -> r||_inf at 300 seeded points of the box, through the plant there.
  const ParameterSet& ps = model.parameters();
  std::mt19937_64 rng(2007);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Index> udw = poly.nominal.input_indices("u");
  for (const char* g : {"d", "w"})
    for (Index j : poly.nominal.input_indices(g)) udw.push_back(j);
  double worst = 0.0;
  for (int s = 0; s < 300; ++s) {
    Vector pt(static_cast<Index>(ps.num_uncertain()));
    for (Index i = 0; i < pt.size(); ++i) pt(i) = ps.lower()(i) + unit(rng) * (ps.upper()(i) - ps.lower()(i));
    const FaultPlant fp = fault_plant(model.evaluate(pt));
    const HinfResult h = hinf_norm(series(plant_to_reads(fp, udw), r.generator.Q));
    ASSERT_TRUE(usable(h.status)) << h.message;
    EXPECT_LE(h.value, r.gamma_guaranteed * (1 + 1e-9)) << ps.describe(pt);
    worst = std::max(worst, h.value);
  }
  EXPECT_GT(worst, 0.5 * r.gamma_guaranteed);  // the bound is active, not vacuous
  std::printf("beta first step %.6g -> %.6g after %d iterations (certified %.8g, grid %.8g at w = %.4g); gamma 1, "
              "vertex max %.6g, sampled worst %.6g\n",
              r.beta_initial, r.beta_lmi, r.iterations, r.beta, r.beta_grid, r.beta_frequency, r.gamma_vertex_max, worst);
}

// The band certificate sees a dip inside the band that the ends do not: G = (s^2 + 1)/(s^2 + 0.2 s + 1)
// (sigma 0 at w = 1, 1 at w = 0, ~1 far from 1).
TEST(HminusHinf, BandCertificateSeesAnInteriorDip) {
  const StateSpace notch(Matrix{{0, 1}, {-1, -0.2}}, Matrix{{0}, {1}}, Matrix{{0, -0.2}}, Matrix{{1}});
  EXPECT_GT(hh_test_sigma_min(notch, 0.5), 0.3);
  EXPECT_GT(hh_test_sigma_min(notch, 2.0), 0.3);
  EXPECT_FALSE(hminus_band_certified(notch, 0.5, 2.0, 0.3));
  const double above = hminus_index_grid(notch, 3.0, 5.0, 400);
  EXPECT_TRUE(hminus_band_certified(notch, 3.0, 5.0, 0.999 * above));
  EXPECT_FALSE(hminus_band_certified(notch, 3.0, 5.0, 1.001 * above));
  double at = 0.0;
  EXPECT_LT(hminus_index_grid(notch, 0.5, 2.0, 301, &at), 1e-12);  // the grid hits w = 1
  EXPECT_NEAR(at, 1.0, 1e-12);
}

TEST(HminusHinf, MisuseIsRefused) {
  const ParameterPolytope poly = parameter_polytope(Model::load(hh_data("robust_affine.toml")));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const auto& [w1, w2] : std::vector<std::pair<double, double>>{{2, 1}, {1, 1}, {-1, 1}, {nan, 1}, {0, inf}}) {
    HminusHinfOptions o;
    o.w1 = w1;
    o.w2 = w2;
    EXPECT_THROW(hminus_hinf_observer(poly, o), std::invalid_argument) << w1 << " " << w2;
  }
  HminusHinfOptions o;
  o.w1 = 0.1;
  o.w2 = 1.0;
  EXPECT_THROW(hminus_hinf_observer(parameter_polytope(Model::load(hh_data("robust_discrete.toml"))), o),
               std::invalid_argument);
  o.L0 = Matrix::Zero(1, 1);
  EXPECT_THROW(hminus_hinf_observer(poly, o), std::invalid_argument);
}

// An unstable plant with uncertain A: the plant state is in the LMI and P1 A + A' P1 < 0 has no
// solution; the design is not "solved" and writes no generator.
TEST(HminusHinf, NoStrictPointIsNotSolved) {
  const ParameterPolytope poly = parameter_polytope(Model::load(hh_data("robust_unstable.toml")));
  HminusHinfOptions o;
  o.w1 = 0.0;
  o.w2 = 1.0;
  const HminusHinfResult r = hminus_hinf_observer(poly, o);
  EXPECT_FALSE(usable(r.status)) << r.message;
  EXPECT_TRUE(r.status == Status::infeasible || r.status == Status::failed) << to_string(r.status);
  EXPECT_EQ(r.generator.Q.num_outputs(), 0);
  EXPECT_TRUE(std::isinf(r.gamma_guaranteed));
  std::printf("unstable: %s: %s\n", std::string(to_string(r.status)).c_str(), r.message.c_str());
}

// A stable plant without a common Lyapunov matrix over its vertices (the oscillator of
// robust_lmi_test.cpp, Shorten & Narendra's criterion): certified infeasible before any H-/H-inf SDP.
TEST(HminusHinf, NoCommonPlantLyapunovMatrixIsInfeasible) {
  const ParameterPolytope poly = parameter_polytope(Model::load(hh_data("robust_oscillator.toml")));
  HminusHinfOptions o;
  o.w1 = 0.0;
  o.w2 = 1.0;
  const HminusHinfResult r = hminus_hinf_observer(poly, o);
  EXPECT_EQ(r.status, Status::infeasible) << r.message;
  EXPECT_EQ(r.sdp_status, solvers::SdpStatus::infeasible);
  EXPECT_NE(r.message.find("no common Lyapunov matrix of the plant"), std::string::npos) << r.message;
  EXPECT_TRUE(r.steps.empty());
  EXPECT_EQ(r.generator.Q.num_outputs(), 0);
}

// The first SDP (step A at the initial gains) re-solved by CSDP on the SDPA file the CLI writes
// (tests/reference/hminus_hinf/make_reference.sh). Minus CSDP's primal objective bounds beta^2 from
// above (weak duality; CSDP's primal X is feasible to 1e-10 in every case): our strictly feasible
// point is never above it, and where CSDP reports Success the two agree to 1e-5 relative. (On
// robust_affine [0, 2] CSDP stops with "lack of progress", its y violating the LMIs by 0.2: only the
// bound is used there.)
TEST(HminusHinf, FirstSdpAgreesWithCsdp) {
  std::ifstream in(std::string(FDI_SOURCE_DIR) + "/tests/reference/hminus_hinf/csdp_beta2.txt");
  ASSERT_TRUE(in.good());
  std::string line;
  int cases = 0, compared = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name, rest;
    double w1 = 0, w2 = 0, primal = 0, at_y = 0;
    ls >> name >> w1 >> w2 >> primal >> at_y;
    std::getline(ls, rest);
    const bool success = rest.find("# Success") != std::string::npos;
    const ParameterPolytope poly = parameter_polytope(Model::load(hh_data(name + ".toml")));
    HminusHinfOptions o;
    o.w1 = w1;
    o.w2 = w2;
    const solvers::LmiProblem pr = hminus_hinf_first_problem(poly, o);
    solvers::SdpOptions so;
    so.gap_tolerance = 1e-9;
    const solvers::SdpResult s = solvers::solve_sdp(pr, so);
    ASSERT_TRUE(s.status == solvers::SdpStatus::solved || s.status == solvers::SdpStatus::solved_inaccurate) << s.message;
    for (double e : s.lmi_min_eig) EXPECT_GT(e, 0.0) << name;  // the point is feasible (eigenvalues of -F)
    EXPECT_LE(s.objective, primal * (1 + 1e-7)) << name << " [" << w1 << ", " << w2 << "]";
    if (success) {
      EXPECT_LE(std::abs(s.objective - primal), 1e-5 * std::abs(primal)) << name << ": " << s.objective << " vs " << primal;
      ++compared;
    }
    std::printf("%s [%g, %g]: beta^2 %.10g, CSDP primal bound %.10g (%s), relative difference %.2e\n", name.c_str(), w1, w2,
                s.objective, primal, success ? "Success" : "not solved", (s.objective - primal) / primal);
    ++cases;
  }
  EXPECT_GE(cases, 4);
  EXPECT_GE(compared, 3);
}

}  // namespace
}  // namespace fdi

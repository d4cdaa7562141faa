// robust_lmi_filter: certificates of the guarantee. At every vertex the BRL matrix of the closed
// loop is assembled HERE from the plant's vertex matrices and the returned L, V (not by the LMI
// builder) and shown negative definite by a Cholesky factorisation of its negation in long
// double; at 1000 seeded random points of the box the H-infinity norm (Hamiltonian level sets,
// fdi::hinf_norm) of (u, d, w) -> r and of (u, d, w, f) -> r - Mr f stays below gamma_guaranteed.
#include "fdi/synthesis/robust_lmi.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/input_error.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/interconnect.h"
#include "fdi/model/model_file.h"

namespace fdi {
namespace {

std::string data(const std::string& name) { return std::string(FDI_SYNTHESIS_TEST_DATA) + "/" + name; }

using LMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

// The closed loop (x, e) of vertex k with input v = [u d w f] and output r - Mr f, from the
// plant matrices there and the filter (A0, C0, Bu0, Du0 nominal; L, V), built from the definitions.
struct ClosedLoop {
  Matrix A, B, C, D;
};
ClosedLoop closed_loop(const ParameterPolytope& poly, std::size_t k, const RobustLmiResult& r, bool with_state) {
  const StateSpace& P0 = poly.nominal;
  const Index n = P0.order(), nv = P0.num_inputs(), q = r.V.rows();
  Matrix Bu0 = Matrix::Zero(n, nv), Du0 = Matrix::Zero(P0.num_outputs(), nv), Mref = Matrix::Zero(q, nv);
  for (Index j : P0.input_indices("u")) Bu0.col(j) = P0.B().col(j), Du0.col(j) = P0.D().col(j);
  const auto f = P0.input_indices("f");
  for (std::size_t j = 0; j < f.size(); ++j) Mref.col(f[j]) = r.Mr.col(static_cast<Index>(j));
  const Matrix dA = poly.A[k] - P0.A(), dC = poly.C[k] - P0.C();
  const Matrix Bt = poly.B[k] - Bu0, Dt = poly.D[k] - Du0;
  const Index nx = with_state ? n : 0;
  ClosedLoop c{Matrix::Zero(nx + n, nx + n), Matrix(nx + n, nv), Matrix(q, nx + n), r.V * Dt - Mref};
  if (with_state) {
    c.A.topLeftCorner(n, n) = poly.A[k];
    c.A.bottomLeftCorner(n, n) = dA - r.L * dC;
    c.B.topRows(n) = poly.B[k];
    c.C.leftCols(n) = r.V * dC;
  }
  c.A.bottomRightCorner(n, n) = P0.A() - r.L * P0.C();
  c.B.bottomRows(n) = Bt - r.L * Dt;
  c.C.rightCols(n) = r.V * P0.C();
  return c;
}

// The BRL matrix of (A, B, C, D) with Lyapunov matrix P and level g, in long double.
LMatrix brl(const ClosedLoop& s, const Matrix& Pd, double g, bool discrete) {
  const LMatrix A = s.A.cast<long double>(), B = s.B.cast<long double>(), C = s.C.cast<long double>(),
                D = s.D.cast<long double>(), P = Pd.cast<long double>();
  const Index n = A.rows(), m = B.cols(), p = C.rows();
  const long double lg = g;
  LMatrix M = LMatrix::Zero(n + m + p, n + m + p);
  if (discrete) {
    M.topLeftCorner(n, n) = A.transpose() * P * A - P;
    M.block(0, n, n, m) = A.transpose() * P * B;
    M.block(n, n, m, m) = B.transpose() * P * B - lg * LMatrix::Identity(m, m);
  } else {
    M.topLeftCorner(n, n) = A.transpose() * P + P * A;
    M.block(0, n, n, m) = P * B;
    M.block(n, n, m, m) = -lg * LMatrix::Identity(m, m);
  }
  M.block(n, 0, m, n) = M.block(0, n, n, m).transpose();
  M.block(n + m, 0, p, n) = C;
  M.block(0, n + m, n, p) = C.transpose();
  M.block(n + m, n, p, m) = D;
  M.block(n, n + m, m, p) = D.transpose();
  M.block(n + m, n + m, p, p) = -lg * LMatrix::Identity(p, p);
  return M;
}

// -M positive definite with margin: Cholesky of -M - margin I succeeds (long double).
bool negative_with_margin(const LMatrix& M, long double margin) {
  const LMatrix N = -M - margin * LMatrix::Identity(M.rows(), M.cols());
  return Eigen::LLT<LMatrix>(N).info() == Eigen::Success;
}

void certify(const Model& model, const ParameterPolytope& poly, const RobustLmiResult& r) {
  ASSERT_TRUE(usable(r.status)) << r.message;
  ASSERT_TRUE(std::isfinite(r.gamma_guaranteed));
  const RobustLmiProblem h = robust_lmi_problem(poly, r.Mr);
  ASSERT_EQ(h.problem.num_scalars(), r.x.size());
  const Index n = poly.nominal.order();
  Matrix P = Matrix::Zero((h.state_in_lmi ? 2 : 1) * n, (h.state_in_lmi ? 2 : 1) * n);
  if (h.state_in_lmi) P.topLeftCorner(n, n) = h.problem.value(h.P1, r.x);
  P.bottomRightCorner(n, n) = h.problem.value(h.P2, r.x);
  // Y = P2 L as returned (the change of variables is consistent).
  const Matrix Y = h.problem.value(h.Y, r.x);
  EXPECT_LE((P.bottomRightCorner(n, n) * r.L - Y).norm(), 1e-8 * std::max(1.0, Y.norm()));
  EXPECT_TRUE(Eigen::LLT<Matrix>(P).info() == Eigen::Success);
  const bool discrete = poly.nominal.is_discrete();
  for (std::size_t k = 0; k < poly.A.size(); ++k) {
    const ClosedLoop c = closed_loop(poly, k, r, h.state_in_lmi);
    const LMatrix M = brl(c, P, r.gamma_guaranteed, discrete);
    // Margin: 100 eps of the entries' size, the rule the library certifies its point with, here
    // on a matrix assembled independently and factorised in long double.
    const long double scale = M.cwiseAbs().maxCoeff();
    const long double margin = 100.0L * static_cast<long double>(tol::eps) * scale;
    EXPECT_TRUE(negative_with_margin(M, margin)) << "vertex " << k << ", margin " << static_cast<double>(margin)
                                                 << ", scale " << static_cast<double>(scale);
  }
  // Not the trivial filter r = 0 (which achieves gamma = ||Mr||_2).
  EXPECT_LT(r.gamma_guaranteed, 0.999 * r.reference_norm);
  // The generator's state matrix is stable (the e block of the LMI).
  EXPECT_TRUE(is_stable(poles(r.generator.Q), discrete));

  // Sampled box points: ||(u, d, w) -> r|| and ||(u, d, w, f) -> r - Mr f|| below the guarantee.
  const ParameterSet& ps = model.parameters();
  std::mt19937_64 rng(20031);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const FaultPlant fp0 = fault_plant(poly.nominal);
  std::vector<Index> udw = poly.nominal.input_indices("u");
  for (const char* g : {"d", "w"})
    for (Index j : poly.nominal.input_indices(g)) udw.push_back(j);
  std::vector<Index> all = udw;
  for (Index j : poly.nominal.input_indices("f")) all.push_back(j);
  const Index nf = static_cast<Index>(poly.nominal.input_indices("f").size());
  double worst = 0.0;
  for (int s = 0; s < 1000; ++s) {
    Vector p(static_cast<Index>(ps.num_uncertain()));
    for (Index i = 0; i < p.size(); ++i) p(i) = ps.lower()(i) + unit(rng) * (ps.upper()(i) - ps.lower()(i));
    const FaultPlant fp = fault_plant(model.evaluate(p));
    StateSpace R = series(plant_to_reads(fp, all), r.generator.Q);
    // Without uncertainty in A and C the plant's (possibly unstable) modes cancel in r: removed
    // by the minimal realization (orthogonal staircase) before the norm.
    if (!h.state_in_lmi) R = minimal_realization(R).system;
    const HinfResult h1 = hinf_norm(R.subsystem([&] {
      std::vector<Index> o(static_cast<std::size_t>(R.num_outputs()));
      for (Index i = 0; i < R.num_outputs(); ++i) o[static_cast<std::size_t>(i)] = i;
      return o;
    }(), [&] {
      std::vector<Index> c(udw.size());
      for (std::size_t i = 0; i < udw.size(); ++i) c[i] = static_cast<Index>(i);
      return c;
    }()));
    ASSERT_TRUE(usable(h1.status)) << h1.message;
    Matrix Dref = R.D();
    Dref.rightCols(nf) -= r.Mr;
    const HinfResult h2 = hinf_norm(R.with_matrices(R.A(), R.E(), R.B(), R.C(), Dref));
    ASSERT_TRUE(usable(h2.status)) << h2.message;
    EXPECT_LE(h1.value, r.gamma_guaranteed * (1 + 1e-6)) << ps.describe(p);
    EXPECT_LE(h2.value, r.gamma_guaranteed * (1 + 1e-6)) << ps.describe(p);
    worst = std::max(worst, h2.value);
  }
  // The guarantee is not vacuous: the sampled worst case is of its size (the LMI is a
  // conservative bound, by the common Lyapunov matrix and the over-bound).
  EXPECT_GT(worst, 0.05 * r.gamma_guaranteed);
  ::testing::Test::RecordProperty("gamma_guaranteed", std::to_string(r.gamma_guaranteed));
  ::testing::Test::RecordProperty("gamma_sampled_worst", std::to_string(worst));
  std::printf("gamma_guaranteed %.6g, sampled worst %.6g\n", r.gamma_guaranteed, worst);
}

TEST(RobustLmi, MultiAffinePlantIsDetectedAndItsCornersAreTheVertices) {
  const Model model = Model::load(data("robust_affine.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  EXPECT_TRUE(poly.theta.empty());
  EXPECT_EQ(poly.parameters, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(poly.vertices(), 4);
  EXPECT_TRUE(poly.dynamic_uncertainty);
  // Corner 3 (both bits set) is (a, b) = (1.2, 1.1).
  EXPECT_DOUBLE_EQ(poly.A[3](0, 0), -1.2);
  EXPECT_DOUBLE_EQ(poly.A[3](1, 0), 0.2 * 1.2 * 1.1);
}

TEST(RobustLmi, NonMultiAffineEntriesBecomeIntervalCoordinates) {
  const Model model = Model::load(data("robust_nonaffine.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  std::vector<std::string> keys;
  for (const auto& t : poly.theta) keys.push_back(t.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"matrices.A[1][1]", "matrices.A[2][2]"}));
  EXPECT_EQ(poly.parameters, (std::vector<std::string>{"a", "b"}));  // A[2][1] = a, Bu[1][1] = b
  EXPECT_EQ(poly.vertices(), 16);
  // The enclosures hold the sampled values (k in [1, 1 + 2 * 0.3^2], 1/(R C) over the box).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const ParameterSet& ps = model.parameters();
  for (int s = 0; s < 200; ++s) {
    Vector p(4);
    for (Index i = 0; i < 4; ++i) p(i) = ps.lower()(i) + unit(rng) * (ps.upper()(i) - ps.lower()(i));
    const StateSpace g = model.evaluate(p);
    for (const auto& t : poly.theta) {
      EXPECT_LE(t.lower, g.A()(t.row, t.col));
      EXPECT_GE(t.upper, g.A()(t.row, t.col));
    }
  }
  EXPECT_NEAR(poly.theta[0].lower, -(1 + 2 * 0.09), 1e-12);
  EXPECT_NEAR(poly.theta[0].upper, -1.0, 1e-12);
  PolytopeOptions o;
  o.max_vertices = 8;
  try {
    (void)parameter_polytope(model, o);
    ADD_FAILURE() << "no InputError beyond max_vertices";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robust_nonaffine.toml: parameters:"), std::string::npos) << e.what();
  }
}

TEST(RobustLmi, DependentNonAffineEntriesAreCombinationsOfABasis) {
  // A[1][1] = -c/m, A[1][2] = 2c/m + 1 (a combination of A[1][1]), Bu[1][1] = 1/m (independent).
  const Model model = Model::parse(R"(format = "fdi-model/1"
name = "dependent"
states = ["x1", "x2"]
outputs = ["y"]
[inputs]
u = ["u"]
[parameters]
m = { nominal = 1.0, min = 0.9, max = 1.1 }
c = { nominal = 2.0, min = 1.8, max = 2.2 }
[matrices]
A = [["-c/m", "2*c/m + 1"], [0, -1]]
Bu = [["1/m"], [1]]
C = [[1, 0]]
)", "dependent.toml");
  const ParameterPolytope poly = parameter_polytope(model);
  ASSERT_EQ(poly.theta.size(), 2u);
  EXPECT_EQ(poly.theta[0].key, "matrices.A[1][1]");
  EXPECT_EQ(poly.theta[1].key, "matrices.Bu[1][1]");
  ASSERT_EQ(poly.dependent.size(), 1u);
  EXPECT_EQ(poly.dependent[0].key, "matrices.A[1][2]");
  EXPECT_NEAR(poly.dependent[0].constant, 1.0, 1e-9);
  EXPECT_NEAR(poly.dependent[0].coefficients[0], -2.0, 1e-9);
  EXPECT_EQ(poly.vertices(), 4);
  // The entry follows its combination at the vertices: A12 = 1 - 2 A11.
  for (const Matrix& A : poly.A) EXPECT_NEAR(A(0, 1), 1.0 - 2.0 * A(0, 0), 1e-12);
}

TEST(RobustLmi, VehicleRationalEntriesSpanThreeCoordinates) {
  // designs/vehicle: 17 entries rational in (m, cF, cR) are affine combinations of cF/m, cR/m and
  // 1/m (up to the order of the basis found); with cF, cR of the affine entries: 2^5 vertices.
  const Model model = Model::load(std::string(FDI_SOURCE_DIR) + "/designs/vehicle/model.toml");
  const ParameterPolytope poly = parameter_polytope(model);
  EXPECT_EQ(poly.parameters, (std::vector<std::string>{"cF", "cR"}));
  EXPECT_EQ(poly.theta.size(), 3u);
  EXPECT_EQ(poly.theta.size() + poly.dependent.size(), 17u);
  EXPECT_EQ(poly.vertices(), 32);
  // Every vertex value of an entry lies within the interval enclosure of that entry.
  for (const auto& t : poly.theta)
    for (std::size_t k = 0; k < poly.A.size(); ++k) {
      const Matrix& M = t.matrix == 0 ? poly.A[k] : t.matrix == 1 ? poly.B[k] : t.matrix == 2 ? poly.C[k] : poly.D[k];
      EXPECT_TRUE(M(t.row, t.col) == t.lower || M(t.row, t.col) == t.upper);
    }
}

TEST(RobustLmi, ContinuousFilterIsCertifiedOverTheBox) {
  const Model model = Model::load(data("robust_affine.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  const RobustLmiResult r = robust_lmi_filter(poly);
  ASSERT_TRUE(r.state_in_lmi);
  certify(model, poly, r);
  EXPECT_EQ(r.generator.signature, (std::vector<int>{1, 1}));
}

TEST(RobustLmi, NonMultiAffinePlantIsCertifiedOverTheBox) {
  const Model model = Model::load(data("robust_nonaffine.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  const RobustLmiResult r = robust_lmi_filter(poly);
  certify(model, poly, r);
}

TEST(RobustLmi, DiscreteFilterIsCertifiedOverTheBox) {
  const Model model = Model::load(data("robust_discrete.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  const RobustLmiResult r = robust_lmi_filter(poly);
  EXPECT_TRUE(r.state_in_lmi);
  certify(model, poly, r);
}

TEST(RobustLmi, UnstablePlantWithUncertainDynamicsHasNoFilter) {
  // P1 A + A' P1 < 0 has no solution for A = a > 0; the problem is homogeneous but for the
  // reference, so phase I ends at t -> 0 without a certificate: failed, never a filter.
  const Model model = Model::load(data("robust_unstable.toml"));
  const RobustLmiResult r = robust_lmi_filter(parameter_polytope(model));
  EXPECT_FALSE(usable(r.status)) << r.message;
  EXPECT_EQ(r.generator.Q.num_outputs(), 0);
  EXPECT_FALSE(std::isfinite(r.gamma_guaranteed));
}

TEST(RobustLmi, BoundBelowTheReferenceIsCertifiedInfeasible) {
  // Actuator fault, Df = 0: at high frequency r - Mr f -> -Mr f, so gamma >= ||Mr||_2 for every
  // filter; gamma_max = ||Mr|| / 2 is strictly infeasible (phase-I certificate).
  const Model model = Model::load(data("robust_affine.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  RobustLmiOptions o;
  o.Mr = default_reference(poly).leftCols(1);
  o.Mr = (Matrix(2, 2) << o.Mr(0, 0), 0.0, o.Mr(1, 0), 0.0).finished();
  o.gamma_max = 0.25 * o.Mr.norm();  // Frobenius <= 2 x spectral for 2 columns
  const RobustLmiResult r = robust_lmi_filter(poly, o);
  EXPECT_EQ(r.status, Status::infeasible) << r.message;
  EXPECT_EQ(r.sdp.status, solvers::SdpStatus::infeasible);
  EXPECT_EQ(r.generator.Q.num_outputs(), 0);
  EXPECT_FALSE(std::isfinite(r.gamma_guaranteed));
}

TEST(RobustLmi, WrittenGainIsCertifiedAndAPlantedMismatchIsRejected) {
  // The certificate is of L as written (Y := P2 L), not of the SDP point: the returned L passes;
  // L + t 1 1' (so P2 L != Y by t P2 1 1', whose symmetric part in the (e, e) block is indefinite)
  // and a non-finite L do not.
  const Model model = Model::load(data("robust_affine.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  const RobustLmiResult r = robust_lmi_filter(poly);
  ASSERT_TRUE(usable(r.status)) << r.message;
  const RobustLmiProblem h = robust_lmi_problem(poly, r.Mr);
  EXPECT_TRUE(robust_lmi_certifies(h, r.x, r.L));
  const double t = 1e6 * (1.0 + r.L.cwiseAbs().maxCoeff());
  EXPECT_FALSE(robust_lmi_certifies(h, r.x, r.L + t * Matrix::Ones(r.L.rows(), r.L.cols())));
  Matrix bad = r.L;
  bad(0, 0) = std::nan("");
  EXPECT_FALSE(robust_lmi_certifies(h, r.x, bad));
  EXPECT_FALSE(robust_lmi_certifies(h, r.x, r.L.leftCols(r.L.cols() - 1)));
}

TEST(RobustLmi, BoxOnTheUnknownsDoesNotBoundGamma) {
  // dc_motor: ||Mr||_2 = 1166.7; the unbounded problem's path has no strict point, and the re-solves
  // bound P1, P2, Y, V only, so gamma (> 100) is not cut off by the box |x_i| <= 100.
  const Model model = Model::load(std::string(FDI_SOURCE_DIR) + "/designs/dc_motor/model.toml");
  const ParameterPolytope poly = parameter_polytope(model);
  const RobustLmiResult r = robust_lmi_filter(poly);
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_GT(r.gamma_guaranteed, 100.0);
  EXPECT_LT(r.gamma_guaranteed, r.reference_norm);
  const RobustLmiProblem h = robust_lmi_problem(poly, r.Mr);
  EXPECT_TRUE(robust_lmi_certifies(h, r.x, r.L));
  std::printf("dc_motor: gamma_guaranteed %.6g, ||Mr|| %.6g, box %g\n", r.gamma_guaranteed, r.reference_norm,
              r.unknowns_box);
}

}  // namespace
}  // namespace fdi

namespace fdi {
namespace {

// Independent re-solution: CSDP 6.2.0 on the SDPA files of the same problems (written by the
// project's SDPA writer; tests/reference/robust_lmi/make_reference.sh). CSDP computes the infimum
// of the non-strict problem; the filter's gamma is that of a strictly feasible point, so it lies
// above it, within 1e-5 relative.
// The lines "model value # CSDP's verdict" of a reference table, each checked "Success: SDP solved".
std::vector<std::pair<std::string, double>> csdp_table(const std::string& file) {
  std::ifstream in(std::string(FDI_SOURCE_DIR) + "/tests/reference/robust_lmi/" + file);
  EXPECT_TRUE(in.good()) << file;
  std::vector<std::pair<std::string, double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name;
    double value = 0.0;
    ls >> name >> value;
    EXPECT_TRUE(ls) << line;
    EXPECT_NE(line.find("Success: SDP solved"), std::string::npos) << line;
    if (ls) rows.emplace_back(name, value);
  }
  return rows;
}

TEST(RobustLmi, GammaAgreesWithCsdp) {
  const auto rows = csdp_table("csdp_gamma.txt");
  for (const auto& [name, csdp] : rows) {
    const RobustLmiResult r = robust_lmi_filter(parameter_polytope(Model::load(data(name + ".toml"))));
    ASSERT_TRUE(usable(r.status)) << name << ": " << r.message;
    EXPECT_LE(std::abs(r.gamma_guaranteed - csdp), 1e-5 * csdp) << name << ": " << r.gamma_guaranteed << " vs " << csdp;
    EXPECT_GE(r.gamma_guaranteed, csdp * (1 - 1e-7)) << name;
    std::printf("%s: gamma %.10g, CSDP %.10g, relative difference %.2e\n", name.c_str(), r.gamma_guaranteed, csdp,
                (r.gamma_guaranteed - csdp) / csdp);
  }
  EXPECT_EQ(rows.size(), 3u);
}

}  // namespace
}  // namespace fdi

// Dynamic reference Mr(s) (the nominal exact generator's Rf, normalised): certificates of the two
// channel bounds. At every vertex the two BRL matrices of the augmented error system (plant x,
// filter error e, reference xr) are assembled here from the plant's vertex matrices, the returned
// L, V and the reference's realization, and shown negative definite in long double; at 1000 seeded
// random points of the box the certified H-inf norms of the maps the CLI samples (the full map
// (u, d, w, f) -> r - Mr f and its two channels, robust_lmi_sample) stay below the guarantees.
namespace fdi {
namespace {

// The error system of vertex k over the plant input columns `cols`, states (x, e[, xr]), from the
// definitions: x' = A x + B v, e' = (dA - L dC) x + (A0 - L C0) e + (Bt - L Dt) v,
// xr' = Ar xr + Br v, r - Mr v = V dC x + V C0 e - Cr xr + (V Dt - Dr) v.
ClosedLoop ref_loop(const ParameterPolytope& poly, std::size_t k, const RobustLmiResult& r, const std::vector<Index>& cols,
                 bool with_state, const StateSpace* ref) {
  const StateSpace& P0 = poly.nominal;
  const Index n = P0.order(), nv = P0.num_inputs(), q = r.V.rows(), nc = static_cast<Index>(cols.size());
  Matrix Bu0 = Matrix::Zero(n, nv), Du0 = Matrix::Zero(P0.num_outputs(), nv);
  for (Index j : P0.input_indices("u")) Bu0.col(j) = P0.B().col(j), Du0.col(j) = P0.D().col(j);
  Matrix B(n, nc), Bt(n, nc), Dt(P0.num_outputs(), nc);
  for (Index j = 0; j < nc; ++j) {
    B.col(j) = poly.B[k].col(cols[static_cast<std::size_t>(j)]);
    Bt.col(j) = (poly.B[k] - Bu0).col(cols[static_cast<std::size_t>(j)]);
    Dt.col(j) = (poly.D[k] - Du0).col(cols[static_cast<std::size_t>(j)]);
  }
  const Matrix dA = poly.A[k] - P0.A(), dC = poly.C[k] - P0.C();
  const Index nx = with_state ? n : 0, nr = ref ? ref->order() : 0, N = nx + n + nr;
  ClosedLoop c{Matrix::Zero(N, N), Matrix::Zero(N, nc), Matrix::Zero(q, N), r.V * Dt};
  if (with_state) {
    c.A.topLeftCorner(n, n) = poly.A[k];
    c.A.block(nx, 0, n, n) = dA - r.L * dC;
    c.B.topRows(n) = B;
    c.C.leftCols(n) = r.V * dC;
  }
  c.A.block(nx, nx, n, n) = P0.A() - r.L * P0.C();
  c.B.middleRows(nx, n) = Bt - r.L * Dt;
  c.C.middleCols(nx, n) = r.V * P0.C();
  if (ref) {
    if (nr > 0) {
      c.A.bottomRightCorner(nr, nr) = ref->A();
      c.B.bottomRows(nr) = ref->B();
      c.C.rightCols(nr) = -ref->C();
    }
    c.D -= ref->D();
  }
  return c;
}

// -M negative definite with the margin of 100 eps of its entries (the library's rule), in long double.
bool ref_negative(const LMatrix& M) {
  return negative_with_margin(M, 100.0L * static_cast<long double>(tol::eps) * M.cwiseAbs().maxCoeff());
}

struct RefOutcome {
  RobustLmiResult r;
  RobustLmiSample s;
};

RefOutcome certify_reference(const Model& model) {
  RefOutcome out;
  const ParameterPolytope poly = parameter_polytope(model);
  const ExactReference ref = exact_reference(poly);
  EXPECT_TRUE(usable(ref.status)) << ref.message;
  if (!usable(ref.status)) return out;
  EXPECT_NEAR(hinf_norm(ref.system).value, 1.0, 1e-9);
  RobustLmiOptions o;
  o.reference = ref.system;
  o.coupled = false;  // the block-diagonal stage (the coupled one: robust_lmi_coupled_test.cpp)
  out.r = robust_lmi_filter(poly, o);
  const RobustLmiResult& r = out.r;
  EXPECT_TRUE(usable(r.status)) << r.message;
  if (!usable(r.status)) return out;
  EXPECT_TRUE(r.dynamic_reference);
  EXPECT_NEAR(r.gamma_guaranteed, std::hypot(r.gamma_ud, r.gamma_f), 1e-12 * r.gamma_guaranteed);
  const RobustLmiProblem h = robust_lmi_problem(poly, ref.system);
  EXPECT_TRUE(robust_lmi_certifies(h, r.x, r.L));
  const Index n = poly.nominal.order(), nr = ref.system.order(), nx = h.state_in_lmi ? n : 0;
  Matrix P = Matrix::Zero(nx + n + nr, nx + n + nr);
  if (h.state_in_lmi) P.topLeftCorner(n, n) = h.problem.value(h.P1, r.x);
  P.block(nx, nx, n, n) = h.problem.value(h.P2, r.x);
  if (nr > 0) P.bottomRightCorner(nr, nr) = h.problem.value(h.P3, r.x);
  EXPECT_TRUE(Eigen::LLT<Matrix>(P).info() == Eigen::Success);
  std::vector<Index> udw = poly.nominal.input_indices("u");
  for (const char* g : {"d", "w"})
    for (Index j : poly.nominal.input_indices(g)) udw.push_back(j);
  const std::vector<Index> f = poly.nominal.input_indices("f");
  const bool discrete = poly.nominal.is_discrete();
  for (std::size_t k = 0; k < poly.A.size(); ++k) {
    const ClosedLoop cu = ref_loop(poly, k, r, udw, h.state_in_lmi, nullptr);
    EXPECT_TRUE(ref_negative(brl(cu, P.topLeftCorner(nx + n, nx + n), r.gamma_ud, discrete))) << "vertex " << k << " (u, d, w)";
    const ClosedLoop cf = ref_loop(poly, k, r, f, h.state_in_lmi, &ref.system);
    EXPECT_TRUE(ref_negative(brl(cf, P, r.gamma_f, discrete))) << "vertex " << k << " (f)";
  }
  EXPECT_TRUE(is_stable(poles(r.generator.Q), discrete));
  // The maps the CLI reports as gamma_sampled_max, at 1000 seeded points of the box.
  RobustLmiSampleOptions so;
  so.points = 1000;
  out.s = robust_lmi_sample(model, r, so);
  EXPECT_TRUE(usable(out.s.status)) << out.s.message;
  EXPECT_LE(out.s.ud, r.gamma_ud * (1 + 1e-6));
  EXPECT_LE(out.s.f, r.gamma_f * (1 + 1e-6));
  EXPECT_LE(out.s.full, r.gamma_guaranteed * (1 + 1e-6));
  // The full map is at least each channel (its columns).
  EXPECT_GE(out.s.full, std::max(out.s.ud, out.s.f) * (1 - 1e-9));
  std::printf("%s: gamma_ud %.6g (sampled %.6g), gamma_f %.6g (sampled %.6g), guaranteed %.6g (sampled full %.6g, "
              "nominal %.6g), ||Mr|| %.6g, %ld vertices, reference order %ld\n",
              model.source().c_str(), r.gamma_ud, out.s.ud, r.gamma_f, out.s.f, r.gamma_guaranteed, out.s.full,
              out.s.nominal, r.reference_norm, static_cast<long>(r.vertices), static_cast<long>(nr));
  return out;
}

TEST(RobustLmiReference, AffinePlantFollowsTheExactReference) {
  const RefOutcome o = certify_reference(Model::load(data("robust_affine.toml")));
  ASSERT_TRUE(usable(o.r.status));
  // Not the trivial filter r = 0 (gamma_f = ||Mr|| = 1, gamma_ud = 0).
  EXPECT_LT(o.r.gamma_f, 0.999 * o.r.reference_norm);
}

TEST(RobustLmiReference, DiscretePlantFollowsTheExactReference) {
  const RefOutcome o = certify_reference(Model::load(data("robust_discrete.toml")));
  ASSERT_TRUE(usable(o.r.status));
  EXPECT_LT(o.r.gamma_f, 0.999 * o.r.reference_norm);
}

TEST(RobustLmiReference, VehicleGuaranteeIsFarBelowTheReferenceNorm) {
  // designs/vehicle: the exact generator is a static parity relation Qy (y - Du u) with Qy C = 0,
  // which the observer form reproduces at the nominal point (V = Qy), so the fault channel can be
  // followed at every frequency: the guarantee is not the reference's own norm.
  const RefOutcome o = certify_reference(Model::load(std::string(FDI_SOURCE_DIR) + "/designs/vehicle/model.toml"));
  ASSERT_TRUE(usable(o.r.status));
  EXPECT_LT(o.r.gamma_guaranteed, 0.5 * o.r.reference_norm);
}

TEST(RobustLmiReference, SampledMapIsTheGuaranteedMap) {
  // robust_lmi_error_system (what the CLI samples) at a corner of a multi-affine box equals the
  // error system of that vertex built here from the definitions, column block by column block, at
  // s = j w: the sampled map is the bounded one, not a weaker one.
  const Model model = Model::load(data("robust_affine.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  RobustLmiOptions o;
  o.reference = exact_reference(poly).system;
  o.coupled = false;
  const RobustLmiResult r = robust_lmi_filter(poly, o);
  ASSERT_TRUE(usable(r.status)) << r.message;
  std::vector<Index> udw = poly.nominal.input_indices("u");
  for (const char* g : {"d", "w"})
    for (Index j : poly.nominal.input_indices(g)) udw.push_back(j);
  const std::vector<Index> f = poly.nominal.input_indices("f");
  const auto response = [](const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, double w) {
    const CMatrix M = Complex(0.0, w) * CMatrix::Identity(A.rows(), A.cols()) - A.cast<Complex>();
    return CMatrix(C.cast<Complex>() * M.partialPivLu().solve(B.cast<Complex>()) + D.cast<Complex>());
  };
  const ParameterSet& ps = model.parameters();
  // Rounding of the two evaluations grows with the gain (the error is the difference of terms of
  // the size ||L||): relative 1e-13 of that size.
  const double size = 1.0 + r.L.norm() * (1.0 + r.V.norm());
  std::printf("||L|| %.3g, ||V|| %.3g\n", r.L.norm(), r.V.norm());
  for (std::size_t k = 0; k < poly.A.size(); ++k) {
    Vector p(2);  // vertex bit i = parameter i (a, b) at its upper bound
    for (Index i = 0; i < 2; ++i) p(i) = (k >> i) & 1 ? ps.upper()(i) : ps.lower()(i);
    const StateSpace E = robust_lmi_error_system(model, r, p);
    const ClosedLoop cu = ref_loop(poly, k, r, udw, true, nullptr), cf = ref_loop(poly, k, r, f, true, &*o.reference);
    for (double w : {0.0, 0.3, 2.0, 30.0}) {
      const CMatrix e = response(E.A(), E.B(), E.C(), E.D(), w);
      const CMatrix gu = response(cu.A, cu.B, cu.C, cu.D, w), gf = response(cf.A, cf.B, cf.C, cf.D, w);
      EXPECT_LE((e.leftCols(gu.cols()) - gu).norm(), 1e-13 * size * (1 + gu.norm())) << "vertex " << k << ", w " << w;
      EXPECT_LE((e.rightCols(gf.cols()) - gf).norm(), 1e-13 * size * (1 + gf.norm())) << "vertex " << k << ", w " << w;
    }
  }
}

TEST(RobustLmiReference, BadReferencesAreRefused) {
  const ParameterPolytope poly = parameter_polytope(Model::load(data("robust_affine.toml")));
  const StateSpace good = exact_reference(poly).system;
  // Unstable: a pole at +1.
  const StateSpace unstable(Matrix::Constant(1, 1, 1.0), Matrix::Ones(1, 2), Matrix::Ones(1, 1), Matrix::Zero(1, 2), 0.0);
  EXPECT_THROW((void)robust_lmi_problem(poly, unstable), std::invalid_argument);
  // One fault column short.
  const StateSpace narrow(Matrix::Constant(1, 1, -1.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1), 0.0);
  EXPECT_THROW((void)robust_lmi_problem(poly, narrow), std::invalid_argument);
  // Another domain.
  const StateSpace discrete(Matrix::Constant(1, 1, 0.5), Matrix::Ones(1, 2), Matrix::Ones(1, 1), Matrix::Zero(1, 2), 0.1);
  EXPECT_THROW((void)robust_lmi_problem(poly, discrete), std::invalid_argument);
  EXPECT_NO_THROW((void)robust_lmi_problem(poly, good));
}

TEST(RobustLmiReference, WorkAboveTheCapIsRefusedNamingTheCoordinates) {
  // robust_nonaffine: 16 vertices over a, b and two interval coordinates. The work is the formula
  // of the header, recomputed here from the dimensions; a cap just below it refuses before any
  // solve, naming the file, "parameters" and every coordinate; the cap at the work accepts.
  const Model model = Model::load(data("robust_nonaffine.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  const Matrix Mr = default_reference(poly);
  const double work = robust_lmi_work(poly, Mr.rows(), 0, false);
  const Index n = poly.nominal.order(), ny = poly.nominal.num_outputs(), nv = poly.nominal.num_inputs(), q = Mr.rows();
  const double m = n * (n + 1) + n * ny + q * ny + 1.0, N = 2.0 * n + nv + q;  // P1, P2 (state in the LMI)
  ASSERT_TRUE(poly.dynamic_uncertainty);
  EXPECT_DOUBLE_EQ(work, 16.0 * m * m * N * N);
  RobustLmiOptions o;
  o.max_work = 0.999 * work;
  try {
    (void)robust_lmi_filter(poly, o);
    ADD_FAILURE() << "no InputError above max_work";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("robust_nonaffine.toml: parameters: robust-lmi: 16 vertices of the box coordinates (a, b, "
                     "matrices.A[1][1], matrices.A[2][2])"),
              std::string::npos)
        << w;
  }
  o.max_work = work;
  EXPECT_TRUE(usable(robust_lmi_filter(poly, o).status));
  // The default cap admits every design of the repository that has a filter (wheel_drive: 1.8e8).
  EXPECT_LT(work, kMaxRobustLmiWork);
}

TEST(RobustLmiReference, ObjectiveAgreesWithCsdp) {
  // Independent re-solution of the two-channel problems (--reference exact) by CSDP 6.2.0 on the
  // SDPA files of tests/reference/robust_lmi (make_reference.sh): CSDP's c'y = gamma_ud + gamma_f is
  // the infimum of the non-strict problem; the filter's, at a strictly feasible point, lies above
  // it, within 1e-5 relative at the solve's gap tolerance 1e-10 (robust_nonaffine: 1.4e-7; at the
  // default 1e-8 it stopped 2.0e-5 above). These are the block-diagonal stage's problems (o.coupled
  // = false; the coupled ones: robust_lmi_coupled_test.cpp).
  const auto rows = csdp_table("csdp_reference.txt");
  for (const auto& [name, csdp] : rows) {
    const ParameterPolytope poly = parameter_polytope(Model::load(data(name + ".toml")));
    RobustLmiOptions o;
    o.reference = exact_reference(poly).system;
    o.coupled = false;  // the first stage's problem, as in the SDPA files
    o.sdp.gap_tolerance = 1e-10;
    const RobustLmiResult r = robust_lmi_filter(poly, o);
    ASSERT_TRUE(usable(r.status)) << name << ": " << r.message;
    const double ours = r.gamma_ud + r.gamma_f;
    EXPECT_LE(std::abs(ours - csdp), 1e-5 * csdp) << name << ": " << ours << " vs " << csdp;
    EXPECT_GE(ours, csdp * (1 - 1e-7)) << name;
    std::printf("%s: gamma_ud + gamma_f %.10g, CSDP %.10g, relative difference %.2e\n", name.c_str(), ours, csdp,
                (ours - csdp) / csdp);
  }
  EXPECT_EQ(rows.size(), 3u);
}

}  // namespace
}  // namespace fdi

// Independent re-solution by a second solver: CVXOPT 1.3.0 (cvxopt.solvers.sdp at abstol = reltol
// = feastol = 1e-9) on every SDPA file of tests/reference/robust_lmi (cvxopt_reference.py wrote
// cvxopt.txt; CVXOPT is not needed here). Its objective c'x is the infimum of the non-strict
// problem: gamma for the static reference (robust_affine, ...), gamma_ud + gamma_f for the
// two-channel block-diagonal problems (*_exact, solved with o.coupled = false) and the coupled ones
// (*_coupled). Ours, at a strictly feasible point, lies above it, within 1e-5 relative.
namespace fdi {
namespace {

TEST(RobustLmi, ObjectiveAgreesWithCvxopt) {
  std::ifstream in(std::string(FDI_SOURCE_DIR) + "/tests/reference/robust_lmi/cvxopt.txt");
  ASSERT_TRUE(in.good());
  int rows = 0;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    EXPECT_NE(line.find("# optimal,"), std::string::npos) << line;
    std::istringstream ls(line);
    std::string stem;
    double cvx = 0.0;
    ls >> stem >> cvx;
    ASSERT_TRUE(ls && cvx > 0) << line;
    const auto ends = [&stem](const std::string& s) {
      return stem.size() > s.size() && stem.compare(stem.size() - s.size(), s.size(), s) == 0;
    };
    const bool exact = ends("_exact"), coupled = ends("_coupled");
    const std::string name = exact ? stem.substr(0, stem.size() - 6) : coupled ? stem.substr(0, stem.size() - 8) : stem;
    const ParameterPolytope poly = parameter_polytope(Model::load(data(name + ".toml")));
    RobustLmiOptions o;
    if (exact || coupled) o.reference = exact_reference(poly).system;
    if (exact) {
      o.coupled = false;  // the first stage's problem, as in the SDPA file
      o.sdp.gap_tolerance = 1e-10;
    }
    const RobustLmiResult r = robust_lmi_filter(poly, o);
    ASSERT_TRUE(usable(r.status)) << stem << ": " << r.message;
    if (coupled) {
      EXPECT_TRUE(r.coupled) << stem << ": " << r.coupled_message;
    }
    const double ours = exact || coupled ? r.gamma_ud + r.gamma_f : r.gamma_guaranteed;
    EXPECT_LE(std::abs(ours - cvx), 1e-5 * cvx) << stem << ": " << ours << " vs " << cvx;
    EXPECT_GE(ours, cvx * (1 - 1e-7)) << stem;
    std::printf("%s: ours %.10g, CVXOPT %.10g, relative difference %.2e\n", stem.c_str(), ours, cvx, (ours - cvx) / cvx);
    ++rows;
  }
  EXPECT_EQ(rows, 8);  // 3 static, 3 block-diagonal two-channel, 2 coupled problems
}

}  // namespace
}  // namespace fdi

// The common Lyapunov matrix of the plant over the vertices (plant_common_lyapunov), necessary for
// every robust filter when A is uncertain. Known answers from an independent criterion: for two
// stable second-order matrices a common quadratic Lyapunov function exists iff A1 A2 and A1 A2^-1
// have no negative real eigenvalue (Shorten & Narendra, "Necessary and sufficient conditions for the
// existence of a common quadratic Lyapunov function for a finite number of stable second order
// linear time-invariant systems", 2002), evaluated here on the two vertices of the oscillator
// x'' = -k x - 0.05 x': none for k in [1, 1.2], one for k in [1, 1.05].
namespace fdi {
namespace {

bool shorten_narendra_cqlf(const Matrix& A1, const Matrix& A2) {
  for (const Matrix& M : {Matrix(A1 * A2), Matrix(A1 * A2.inverse())}) {
    const Eigen::EigenSolver<Matrix> es(M);
    for (Index i = 0; i < 2; ++i)
      if (std::abs(es.eigenvalues()(i).imag()) <= 1e-12 * std::abs(es.eigenvalues()(i)) && es.eigenvalues()(i).real() < 0)
        return false;
  }
  return true;
}

TEST(PlantCommonLyapunov, NoneForTheOscillatorOverAWideStiffnessRange) {
  const Model model = Model::load(data("robust_oscillator.toml"));
  const ParameterPolytope poly = parameter_polytope(model);
  ASSERT_EQ(poly.vertices(), 2);
  ASSERT_TRUE(poly.dynamic_uncertainty);
  for (const Matrix& A : poly.A) EXPECT_LT(Eigen::EigenSolver<Matrix>(A).eigenvalues().real().maxCoeff(), 0.0);
  EXPECT_FALSE(shorten_narendra_cqlf(poly.A[0], poly.A[1]));
  const PlantLyapunov pl = plant_common_lyapunov(poly);
  EXPECT_EQ(pl.status, Status::infeasible) << pl.message;
  EXPECT_EQ(pl.sdp.status, solvers::SdpStatus::infeasible);
  // The robust filter then reports the design infeasible at any gamma, without solving its SDP.
  for (const bool exact : {false, true}) {
    RobustLmiOptions o;
    if (exact) o.reference = exact_reference(poly).system;
    const RobustLmiResult r = robust_lmi_filter(poly, o);
    EXPECT_EQ(r.status, Status::infeasible) << r.message;
    EXPECT_EQ(r.plant_lyapunov, Status::infeasible);
    EXPECT_NE(r.message.find("no common Lyapunov matrix of the plant over the 2 vertices"), std::string::npos) << r.message;
    EXPECT_EQ(r.generator.Q.num_outputs(), 0);
    if (exact) {
      EXPECT_NE(r.coupled_message.find("not solved"), std::string::npos) << r.coupled_message;
    }
  }
}

TEST(PlantCommonLyapunov, FoundAndCertifiedOverANarrowRange) {
  const ParameterPolytope poly = parameter_polytope(Model::load(data("robust_oscillator_near.toml")));
  ASSERT_EQ(poly.vertices(), 2);
  EXPECT_TRUE(shorten_narendra_cqlf(poly.A[0], poly.A[1]));
  const PlantLyapunov pl = plant_common_lyapunov(poly);
  ASSERT_EQ(pl.status, Status::solved) << pl.message;
  // The certificate in the model's coordinates, recomputed here in long double.
  using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const MatrixL P = pl.P.cast<long double>();
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixL>(P).eigenvalues().minCoeff(), 0.0L);
  for (const Matrix& A : poly.A) {
    const MatrixL Al = A.cast<long double>();
    const MatrixL H = P * Al + Al.transpose() * P;
    EXPECT_LT(Eigen::SelfAdjointEigenSolver<MatrixL>(H).eigenvalues().maxCoeff(), 0.0L);
  }
  // And the robust filter is designed (the check does not stand in its way).
  const RobustLmiResult r = robust_lmi_filter(poly);
  EXPECT_TRUE(usable(r.status)) << r.message;
  EXPECT_EQ(r.plant_lyapunov, Status::solved);
}

}  // namespace
}  // namespace fdi

// Minimal realization of improper descriptor systems: the transfer matrix is kept (at sampled
// points, to 1e-12 relative), the known uncontrollable / unobservable finite and infinite parts
// and non-dynamic modes are removed, and the result is minimal by the rank tests (finite and
// infinite controllability and observability, no non-dynamic mode). H-infinity of an improper
// map is infinite with the reason.
#include "fdi/analysis/minimal_descriptor_realization.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/analysis/standardize.h"
#include "fdi/model/transfer_function.h"
#include "random_systems.h"

namespace fdi {
namespace {

CMatrix response(const StateSpace& s, Complex l) {
  if (s.order() == 0) return s.D().cast<Complex>();
  const CMatrix P = l * s.E().cast<Complex>() - s.A().cast<Complex>();
  return s.C().cast<Complex>() * P.fullPivLu().solve(s.B().cast<Complex>()) + s.D().cast<Complex>();
}

double response_error(const StateSpace& a, const StateSpace& b) {
  double worst = 0.0;
  for (Complex l : {Complex(0.3, 0.7), Complex(-1.1, 2.0), Complex(0.0, 2.5), Complex(4.0, -1.0),
                    Complex(-0.5, 0.1), Complex(7.0, 3.0)}) {
    const CMatrix ga = response(a, l), gb = response(b, l);
    worst = std::max(worst, (ga - gb).norm() / std::max(ga.norm(), 1e-300));
  }
  return worst;
}

template <typename M>
Index rank_of(const M& m, double tol) {
  if (m.size() == 0) return 0;
  const auto s = Eigen::JacobiSVD<Eigen::Matrix<typename M::Scalar, Eigen::Dynamic, Eigen::Dynamic>>(m).singularValues();
  Index r = 0;
  while (r < s.size() && s(r) > tol) ++r;
  return r;
}

// The rank tests of minimality (Varga 1990): rank [A - lE, B] = rank [A - lE; C] = n at every
// finite pole l, rank [E, B] = rank [E; C] = n, and no non-dynamic mode (U2' A V2 = 0 for the
// null spaces U2 of E', V2 of E).
testing::AssertionResult minimal_by_rank_tests(const StateSpace& s, double tol) {
  const Index n = s.order(), m = s.num_inputs(), p = s.num_outputs();
  if (n == 0) return testing::AssertionSuccess();
  const Poles P = poles(s);
  for (Index k = 0; k < P.finite.size(); ++k) {
    const CMatrix pencil = s.A().cast<Complex>() - P.finite(k) * s.E().cast<Complex>();
    CMatrix h(n, n + m), v(n + p, n);
    h << pencil, s.B().cast<Complex>();
    v << pencil, s.C().cast<Complex>();
    if (rank_of(h, tol) < n) return testing::AssertionFailure() << "uncontrollable pole " << P.finite(k);
    if (rank_of(v, tol) < n) return testing::AssertionFailure() << "unobservable pole " << P.finite(k);
  }
  Matrix h(n, n + m), v(n + p, n);
  h << s.E(), s.B();
  v << s.E(), s.C();
  if (rank_of(h, tol) < n) return testing::AssertionFailure() << "uncontrollable at infinity";
  if (rank_of(v, tol) < n) return testing::AssertionFailure() << "unobservable at infinity";
  const Eigen::JacobiSVD<Matrix> se(s.E(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Index r = rank_of(s.E(), tol);
  const Matrix A22 = se.matrixU().rightCols(n - r).transpose() * s.A() * se.matrixV().rightCols(n - r);
  if (rank_of(A22, tol) > 0) return testing::AssertionFailure() << rank_of(A22, tol) << " non-dynamic modes";
  return testing::AssertionSuccess();
}

StateSpace from_transfer(const std::vector<std::string>& texts, Index rows, Index cols) {
  std::vector<RationalFunction> g;
  for (const auto& t : texts) {
    const Expression e = Expression::compile(t, [](std::string_view) -> std::optional<std::size_t> { return 0; });
    g.push_back(evaluate_rational(e, {}, 0));
  }
  const ExactRealization r = realize_transfer(g, rows, cols);
  return r.proper ? StateSpace(r.A, r.B, r.C, r.D) : StateSpace(r.A, r.E, r.B, r.C, r.D);
}

TEST(MinimalDescriptorRealization, DerivativeNeedsTwoStates) {
  const StateSpace s = from_transfer({"s"}, 1, 1);
  const MinimalDescriptorRealization m = minimal_descriptor_realization(s);
  EXPECT_EQ(m.system.order(), 2);
  EXPECT_EQ(m.rank_e, 1);
  EXPECT_FALSE(m.proper);
  EXPECT_LE(response_error(s, m.system), 1e-12);
  EXPECT_TRUE(minimal_by_rank_tests(m.system, 1e-9));
  EXPECT_FALSE(is_proper(s));
}

// Known parts: a minimal core (2 finite stable states, a polynomial part of degree 2 on 3 states
// with rank E = 2), and around it an uncontrollable finite state, an unobservable finite state, an
// uncontrollable non-dynamic state, an unobservable nilpotent pair and one controllable,
// observable non-dynamic mode; hidden by random orthogonal Q, Z. Three inputs and outputs: the
// infinite eigenvalue has three Jordan blocks that the inputs (outputs) must reach (see).
TEST(MinimalDescriptorRealization, RemovesTheKnownParts) {
  test::Rng rng(1717);
  const Index m = 3, p = 3;
  const Index n = 2 + 3 + 1 + 1 + 1 + 2 + 1;
  Matrix A = Matrix::Zero(n, n), E = Matrix::Zero(n, n), B = Matrix::Zero(n, m), C = Matrix::Zero(p, n);
  // core finite part
  A.block(0, 0, 2, 2) << -1.0, 0.5, -0.3, -2.0;
  E.block(0, 0, 2, 2).setIdentity();
  B.topRows(2) = rng.normal(2, m);
  C.leftCols(2) = rng.normal(p, 2);
  // core polynomial part: E = N3, A = I, B = e3 b', C random
  A.block(2, 2, 3, 3).setIdentity();
  E(2, 3) = E(3, 4) = 1.0;
  B.row(4) = rng.normal(1, m);
  C.middleCols(2, 3) = rng.normal(p, 3);
  // uncontrollable finite (state 5), unobservable finite (6)
  A(5, 5) = -3.0;
  E(5, 5) = 1.0;
  C.col(5) = rng.normal(p, 1);
  A(6, 6) = -4.0;
  E(6, 6) = 1.0;
  B.row(6) = rng.normal(1, m);
  // uncontrollable non-dynamic (7): E = 0, A = 1, B = 0
  A(7, 7) = 1.0;
  C.col(7) = rng.normal(p, 1);
  // unobservable nilpotent pair (8, 9)
  A.block(8, 8, 2, 2).setIdentity();
  E(8, 9) = 1.0;
  B.middleRows(8, 2) = rng.normal(2, m);
  // controllable, observable non-dynamic mode (10): contributes -C B / a to D
  A(10, 10) = 2.5;
  B.row(10) = rng.normal(1, m);
  C.col(10) = rng.normal(p, 1);
  const Matrix Q = rng.orthogonal(n), Z = rng.orthogonal(n);
  const StateSpace s(Q * A * Z, Q * E * Z, Q * B, C * Z, rng.normal(p, m));
  const MinimalDescriptorRealization r = minimal_descriptor_realization(s);
  EXPECT_EQ(r.system.order(), 5);
  EXPECT_EQ(r.rank_e, 4);
  EXPECT_FALSE(r.proper);
  EXPECT_EQ(r.uncontrollable_finite + r.uncontrollable_infinite, 2);
  EXPECT_EQ(r.unobservable_finite + r.unobservable_infinite, 3);
  EXPECT_EQ(r.nondynamic, 1);
  EXPECT_LE(response_error(s, r.system), 1e-12);
  EXPECT_TRUE(minimal_by_rank_tests(r.system, 1e-8));
  EXPECT_EQ(r.system.inputs(), s.inputs());
  EXPECT_EQ(r.system.outputs(), s.outputs());
}

// Varga Ex. 5.4, [Gu Gd Gf]: proper, poles 2, 3, -2: the McMillan degree is 3 although the
// entries realized one by one have 5 states.
TEST(MinimalDescriptorRealization, ProperTransferMatrixToItsMcMillanDegree) {
  const StateSpace s = from_transfer({"(s+1)/(s-2)", "(s+2)/(s-3)", "(s-1)/(s+2)", "0",
                                      "(s+1)/(s-2)", "(s+2)/(s-3)", "0", "1"},
                                     2, 4);
  EXPECT_EQ(s.order(), 5);
  const MinimalDescriptorRealization r = minimal_descriptor_realization(s);
  EXPECT_FALSE(r.system.is_descriptor());
  EXPECT_EQ(r.system.order(), 3);
  EXPECT_TRUE(r.proper);
  EXPECT_LE(response_error(s, r.system), 1e-12);
  EXPECT_TRUE(minimal_by_rank_tests(r.system, 1e-9));
}

// The Zuniga-Henrion polynomial matrix (improper, no finite pole); and a mixed matrix with
// shared poles and polynomial parts.
TEST(MinimalDescriptorRealization, PolynomialAndMixedMatrices) {
  const StateSpace zh = from_transfer({"1", "-2", "2", "-2*s^2", "-2+s^3", "2", "s", "2*s", "s^3", "s+s^3"}, 5, 2);
  const MinimalDescriptorRealization r = minimal_descriptor_realization(zh);
  EXPECT_LT(r.system.order(), zh.order());
  EXPECT_FALSE(r.proper);
  EXPECT_LE(response_error(zh, r.system), 1e-12);
  EXPECT_TRUE(minimal_by_rank_tests(r.system, 1e-8));
  // A polynomial matrix has no finite pole: every eigenvalue of its realization is infinite (QZ
  // alone reported 4 of these, of the index-4 block of s^3, as finite "poles" near 5e4).
  const Poles zp = poles(r.system);
  EXPECT_EQ(zp.finite.size(), 0);
  EXPECT_EQ(zp.infinite, r.system.order());
  const StateSpace mixed = from_transfer({"s^2/(s+1)", "1/(s+1)", "(s+3)/(s+1)", "s", "2*s", "1/(s+1)^2"}, 2, 3);
  const MinimalDescriptorRealization q = minimal_descriptor_realization(mixed);
  EXPECT_LE(response_error(mixed, q.system), 1e-12);
  EXPECT_TRUE(minimal_by_rank_tests(q.system, 1e-8));
  EXPECT_FALSE(q.proper);
}

// An index-1 descriptor system (E singular, proper): is_proper, and its H-infinity norm equals
// the standardized system's; y = s u has an infinite norm with the reason.
TEST(MinimalDescriptorRealization, HinfOfImproperAndProperDescriptorSystems) {
  Matrix A(2, 2), E = Matrix::Zero(2, 2), B(2, 1), C(1, 2), D = Matrix::Zero(1, 1);
  A << -1.0, 1.0, 0.5, -2.0;
  E(0, 0) = 1.0;
  B << 1.0, 1.0;
  C << 1.0, 1.0;
  const StateSpace index1(A, E, B, C, D);
  EXPECT_TRUE(is_proper(index1));
  const HinfResult h1 = hinf_norm(index1);
  const HinfResult h2 = hinf_norm(standardize(index1).system);
  EXPECT_NEAR(h1.value, h2.value, 1e-10 * h2.value);
  EXPECT_TRUE(std::isfinite(h1.value));
  const HinfResult hs = hinf_norm(from_transfer({"s"}, 1, 1));
  EXPECT_TRUE(std::isinf(hs.value));
  EXPECT_EQ(hs.status, Status::solved);
  EXPECT_EQ(hs.message, "improper: a pole at infinity");
  EXPECT_FALSE(hs.stable);
}

// minimal_realization of a singular E (the pencil path): a proper result comes back with E = I,
// an improper one keeps its singular E; both keep the transfer matrix. standardize() refuses the
// improper minimal realization, whose A22 block is rounding noise (a relative rank decision took
// it for invertible), and accepts the index-1 system.
TEST(MinimalDescriptorRealization, MinimalRealizationAndStandardizeOfASingularE) {
  Matrix A(2, 2), E = Matrix::Zero(2, 2), B(2, 1), C(1, 2), D = Matrix::Zero(1, 1);
  A << -1.0, 1.0, 0.5, -2.0;
  E(0, 0) = 1.0;
  B << 1.0, 1.0;
  C << 1.0, 1.0;
  const StateSpace index1(A, E, B, C, D);
  const StateSpace m1 = minimal_realization(index1).system;
  EXPECT_FALSE(m1.is_descriptor());
  EXPECT_EQ(m1.order(), 1);
  EXPECT_LE(response_error(index1, m1), 1e-12);
  EXPECT_EQ(standardize(index1).status, Status::solved);
  const StateSpace zh = from_transfer({"1", "-2", "2", "-2*s^2", "-2+s^3", "2", "s", "2*s", "s^3", "s+s^3"}, 5, 2);
  const StateSpace mz = minimal_realization(zh).system;
  EXPECT_TRUE(mz.is_descriptor());
  EXPECT_EQ(mz.order(), 8);
  EXPECT_LE(response_error(zh, mz), 1e-12);
  EXPECT_TRUE(minimal_by_rank_tests(mz, 1e-8));
  EXPECT_EQ(standardize(mz).status, Status::failed);
  EXPECT_EQ(standardize(zh).status, Status::failed);
}

// A polynomial minus itself, realized as two hidden copies (E singular, transfer matrix 0,
// proper): H-inf is 0 to rounding (it runs on the minimal realization; sampling the pencil at high
// frequency would multiply the rounding of the cancelled coefficients by w^3).
TEST(MinimalDescriptorRealization, HinfOfACancelledPolynomialPartIsZero) {
  const StateSpace g = from_transfer({"2*s^3 - s + 1"}, 1, 1);
  test::Rng rng(3);
  const Index n = g.order();
  const Matrix Q = rng.orthogonal(n), Z = rng.orthogonal(n);
  Matrix A = Matrix::Zero(2 * n, 2 * n), E = Matrix::Zero(2 * n, 2 * n), B(2 * n, 1), C(1, 2 * n);
  A.topLeftCorner(n, n) = g.A();
  A.bottomRightCorner(n, n) = Q * g.A() * Z;
  E.topLeftCorner(n, n) = g.E();
  E.bottomRightCorner(n, n) = Q * g.E() * Z;
  B << g.B(), Q * g.B();
  C << g.C(), -g.C() * Z;
  const StateSpace zero(A, E, B, C, Matrix::Zero(1, 1));
  EXPECT_TRUE(is_proper(zero));
  const HinfResult h = hinf_norm(zero);
  EXPECT_EQ(h.status, Status::solved);
  EXPECT_LT(h.value, 1e-10);
}

// A hidden unstable mode behind a singular E: x2 (pole +1) is not reached by u. The E = I path
// calls such a realization unstable (norm infinite); the singular-E path must say the same and not
// measure the minimal realization, which has dropped the mode. Asked for the L-infinity norm, both
// give sup |jw / (jw + 1)| = 1 of the transfer function 1/(s+1) - 1.
TEST(MinimalDescriptorRealization, HinfOfAHiddenUnstableModeBehindASingularEIsInfinite) {
  Matrix A = Matrix::Zero(3, 3), E = Matrix::Zero(3, 3), B(3, 1), C(1, 3), D = Matrix::Zero(1, 1);
  A(0, 0) = -1.0;
  A(1, 1) = 1.0;
  A(2, 2) = 1.0;
  E(0, 0) = E(1, 1) = 1.0;
  B << 1.0, 0.0, 1.0;
  C << 1.0, 1.0, 1.0;
  const StateSpace g(A, E, B, C, D);
  ASSERT_TRUE(is_proper(g));
  const HinfResult h = hinf_norm(g);
  EXPECT_EQ(h.status, Status::solved);
  EXPECT_FALSE(h.stable);
  EXPECT_TRUE(std::isinf(h.value));
  HinfOptions linf;
  linf.allow_unstable = true;
  const HinfResult l = hinf_norm(g, linf);
  EXPECT_EQ(l.status, Status::solved);
  EXPECT_NEAR(l.value, 1.0, 1e-8);
}

}  // namespace
}  // namespace fdi

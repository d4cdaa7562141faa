// Approximate model matching (approximate_model_matching.h), certified by its defining properties
// with plain Eigen on frequency responses of the plant, Q and M (dense complex LU solves, not the
// synthesis code):
//  - Q [Gu Gd; I 0] = 0 relative to ||Q|| ||[Gu Gd; I 0]|| (exact decoupling), Q stable;
//  - the cost J(Q) = ||[Q [Gf; 0] - M Mr, Q [Gw; 0]]||: H-inf, its sampled maximum <= the reported
//    mm_error (certified, hinf_norm.h) and within 1e-6 of it at the peak; H2, the integral of
//    ||E(jw)||_F^2 over a log grid against the reported mm_error to 1e-3;
//  - optimality: H-inf, the pointwise (Parrott) bound max_w ||F (I - G~^+ G~)(jw)|| <= mm_error and,
//    for the book's examples, mm_error against SLICOT's H-inf optimum of the same problem (Octave's
//    control package, data/ammsyn_reference.m -> .txt: independent of this project) to 1e-3; H2,
//    no stable perturbation Q + t dQ (random seeded filters, both signs) has a smaller cost.
// Data of Varga, "Solving Fault Diagnosis Problems" (Springer 2017), Examples 5.14 to 5.17, as
// FaultDetectionTools.jl's Examples/Ex5_14.jl .. Ex5_17.jl enter them.
#include "fdi/synthesis/approximate_model_matching.h"

#include "fdi/analysis/h2_norm.h"
#include "fdi/analysis/hinf_norm.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include "matching_test_util.h"
#include "random_systems.h"

namespace fdi {
namespace {

// The error E = [Q Gf - M Mr, Q Gw] of a generator Q (reads every output and control in order) at
// frequency w: s = jw, or z = exp(j w) (w = theta in [0, pi], discrete).
CMatrix amt_error(const StateSpace& P, const StateSpace& Q, const StateSpace& MMr, double w) {
  const Complex s = P.is_discrete() ? std::exp(Complex(0.0, w)) : Complex(0.0, w);
  const CMatrix G = test::matching_response(P, s), Qv = test::matching_response(Q, s);
  const CMatrix Gf = test::matching_reads(P, G, "f"), Gw = test::matching_reads(P, G, "w");
  CMatrix E(Qv.rows(), Gf.cols() + Gw.cols());
  E << Qv * Gf - test::matching_response(MMr, s), Qv * Gw;
  return E;
}

std::vector<double> amt_grid(int n) {
  std::vector<double> w{0.0};
  for (int k = 0; k <= n; ++k) w.push_back(std::pow(10.0, -4.0 + 9.0 * k / n));
  return w;
}

double amt_sampled_hinf(const StateSpace& P, const StateSpace& Q, const StateSpace& MMr) {
  double m = 0.0;
  if (P.is_discrete()) {
    for (int k = 0; k <= 6000; ++k) m = std::max(m, test::matching_sigma_max(amt_error(P, Q, MMr, M_PI * k / 6000.0)));
    return m;
  }
  for (double w : amt_grid(3000)) m = std::max(m, test::matching_sigma_max(amt_error(P, Q, MMr, w)));
  return m;
}

// sqrt((1/pi) int_0^inf ||E(jw)||_F^2 dw) by the trapezoidal rule on a log grid (10^-5 .. 10^5).
double amt_sampled_h2(const StateSpace& P, const StateSpace& Q, const StateSpace& MMr) {
  const int n = 20000;
  if (P.is_discrete()) {  // (1/pi) int_0^pi ||E(e^{j theta})||_F^2 d theta, trapezoidal
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) sum += (k == 0 || k == n ? 0.5 : 1.0) * amt_error(P, Q, MMr, M_PI * k / n).squaredNorm();
    return std::sqrt(sum / n);
  }
  // [0, 1e-5] with the value at 1e-5 (a plant pole at s = 0, e.g. the pendulum's cart, makes E(0)
  // a 0/0 of the series; E itself is continuous there).
  double sum = 0.0, wp = 0.0, fp = amt_error(P, Q, MMr, 1e-5).squaredNorm();
  for (int k = 0; k <= n; ++k) {
    const double w = std::pow(10.0, -5.0 + 10.0 * k / n);
    const double f = amt_error(P, Q, MMr, w).squaredNorm();
    sum += 0.5 * (f + fp) * (w - wp);
    wp = w;
    fp = f;
  }
  return std::sqrt(sum / M_PI);
}

double amt_decoupling(const StateSpace& P, const StateSpace& Q) {
  double worst = 0.0;
  for (double w : amt_grid(40)) {
    const Complex s(0.3, w);
    const CMatrix G = test::matching_response(P, s), Qv = test::matching_response(Q, s);
    for (const char* g : {"u", "d"}) {
      const CMatrix Gg = test::matching_reads(P, G, g);
      if (Gg.cols() == 0) continue;
      worst = std::max(worst, test::matching_sigma_max(Qv * Gg) / (test::matching_sigma_max(Qv) * test::matching_sigma_max(Gg)));
    }
  }
  return worst;
}

StateSpace amt_series(const StateSpace& Mr, const StateSpace& M) {
  if (M.order() == 0) return StateSpace(Mr.A(), Mr.B(), M.D() * Mr.C(), M.D() * Mr.D(), Mr.ts());
  const Index n1 = Mr.order(), n2 = M.order();
  Matrix A = Matrix::Zero(n1 + n2, n1 + n2), B(n1 + n2, Mr.num_inputs()), C(M.num_outputs(), n1 + n2);
  A.topLeftCorner(n1, n1) = Mr.A();
  A.bottomLeftCorner(n2, n1) = M.B() * Mr.C();
  A.bottomRightCorner(n2, n2) = M.A();
  B << Mr.B(), M.B() * Mr.D();
  C << M.D() * Mr.C(), M.C();
  return StateSpace(A, B, C, M.D() * Mr.D(), Mr.ts());
}

// The reference values of data/ammsyn_reference.txt ("key value" lines).
std::map<std::string, double> amt_reference() {
  std::ifstream in(std::string(FDI_SYNTHESIS_TEST_DATA) + "/ammsyn_reference.txt");
  std::map<std::string, double> v;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string k;
    double x = 0.0;
    if (ls >> k >> x) v[k] = x;
  }
  return v;
}

// Examples 5.14 / 5.15: Gf = 1/(s+1), Gw = 1/(s+2) (no u, d), Mr = 1/(s+3).
FaultPlant amt_example_5_14() {
  Matrix A = Matrix::Zero(2, 2), B = Matrix::Identity(2, 2), C(1, 2), D = Matrix::Zero(1, 2);
  A.diagonal() << -1, -2;
  C << 1, 1;
  StateSpace P(A, B, C, D);
  P.set_inputs({{"f1", "f", ""}, {"w1", "w", ""}});
  P.set_outputs(numbered_signals("y", 1, "y"));
  return fault_plant(P);
}
StateSpace amt_mr_5_14() { return StateSpace(Matrix::Constant(1, 1, -3.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1)); }

// Examples 5.16 / 5.17: the book's third-order plant with actuator faults (Bf = Bu) and noise.
FaultPlant amt_example_5_16() {
  Matrix A(3, 3), Bu(3, 2), Bw(3, 2), C(2, 3);
  A << -.8, 0, 0, 0, -.5, .6, 0, -.6, -.5;
  Bu << 1, 1, 1, 0, 0, 1;
  Bw << 0, 0, 0, 1, 1, 0;
  Bw *= 0.25;
  C << 0, 1, 1, 1, 1, 0;
  Matrix B(3, 6);
  B << Bu, Bw, Bu;
  StateSpace P(A, B, C, Matrix::Zero(2, 6));
  P.set_inputs({{"u1", "u", ""}, {"u2", "u", ""}, {"w1", "w", ""}, {"w2", "w", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  P.set_outputs(numbered_signals("y", 2, "y"));
  return fault_plant(P);
}

// The properties every design has: Q stable, u and d decoupled, the certified cost equal to the
// sampled one (H-inf: never above it, attained to 1e-6; H2: to 1e-3), the H-inf cost above the
// pointwise lower bound.
void amt_expect_certified(const FaultPlant& fp, const ApproximateModelMatchingResult& r, const StateSpace& Mr, MatchingNorm norm) {
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_TRUE(test::matching_stable(r.generator.Q));
  EXPECT_TRUE(test::matching_stable(r.M));
  EXPECT_LT(amt_decoupling(fp.plant, r.generator.Q), 1e-10);
  const StateSpace MMr = amt_series(Mr, r.M);
  if (norm == MatchingNorm::hinf) {
    const double sampled = amt_sampled_hinf(fp.plant, r.generator.Q, MMr);
    EXPECT_LE(sampled, r.mm_error * (1.0 + 1e-9));
    EXPECT_GE(sampled, r.mm_error * (1.0 - 1e-3));
    EXPECT_LE(r.gamma_lower_bound, r.mm_error * (1.0 + 1e-9));
    EXPECT_LE(r.mm_error, r.gamma_opt * (1.0 + 1e-9));  // the regularized cost bounds the true one
    EXPECT_LE(r.gamma_lower, r.gamma_opt);
  } else {
    EXPECT_NEAR(amt_sampled_h2(fp.plant, r.generator.Q, MMr), r.mm_error, 1e-3 * r.mm_error);
  }
}

// No seeded stable perturbation Q + t c/(s + a) b' Q (still decoupling u and d) lowers the H2 cost
// (both signs of t).
void amt_expect_h2_stationary(const FaultPlant& fp, const ApproximateModelMatchingResult& r, const StateSpace& Mr) {
  const StateSpace MMr = amt_series(Mr, r.M);
  const StateSpace& Q = r.generator.Q;
  const double J = amt_sampled_h2(fp.plant, Q, MMr);
  test::Rng rng(5);
  for (int k = 0; k < 3; ++k) {
    const Index n = Q.order(), q = Q.num_outputs(), m = Q.num_inputs();
    const double a = 0.5 + 2.0 * k;
    const Matrix b = rng.normal(1, q), c = rng.normal(q, 1);
    for (double t : {0.05, -0.05}) {
      Matrix A = Matrix::Zero(n + 1, n + 1), B(n + 1, m), C(q, n + 1);
      A.topLeftCorner(n, n) = Q.A();
      A.bottomLeftCorner(1, n) = b * Q.C();
      A(n, n) = Q.is_discrete() ? 1.0 / (1.0 + a) : -a;
      B << Q.B(), b * Q.D();
      C << Q.C(), t * c;
      const StateSpace Qp(A, B, C, Q.D(), Q.ts());
      EXPECT_GE(amt_sampled_h2(fp.plant, Qp, MMr), J * (1.0 - 1e-6)) << "perturbation " << k << " t " << t;
    }
  }
}

TEST(ApproximateModelMatching, VargaExample5_14Hinf) {
  const FaultPlant fp = amt_example_5_14();
  const StateSpace Mr = amt_mr_5_14();
  ApproximateModelMatchingOptions o;
  o.poles.sdeg = -1.0;
  const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
  amt_expect_certified(fp, r, Mr, MatchingNorm::hinf);
  // G~ strictly proper: the non-standard case (the infimum needs an improper Q).
  EXPECT_EQ(r.kind, "regularized");
  EXPECT_TRUE(r.suboptimal);
  EXPECT_TRUE(r.identity_factor);  // Mr strictly proper: no updating needed
  const auto ref = amt_reference();
  ASSERT_TRUE(ref.count("ex5_14_hinf_eps0.001"));
  // Within 1e-3 of SLICOT's optimum of the regularized problem, and of the lower bound.
  EXPECT_NEAR(r.gamma_opt, ref.at("ex5_14_hinf_eps0.001"), 1e-3 * r.gamma_opt);
  EXPECT_LE(r.gamma_opt, r.gamma_lower_bound * (1.0 + 1e-3));
  std::printf("Example 5.14: order %ld, mm_error %.8g, gamma_opt %.8g, lower bound %.8g, SLICOT %.8g, %d steps\n",
              static_cast<long>(r.generator.order()), r.mm_error, r.gamma_opt, r.gamma_lower_bound,
              ref.at("ex5_14_hinf_eps0.001"), r.iterations);
}

TEST(ApproximateModelMatching, VargaExample5_15H2) {
  const FaultPlant fp = amt_example_5_14();
  const StateSpace Mr = amt_mr_5_14();
  ApproximateModelMatchingOptions o;
  o.poles.sdeg = -1.0;
  o.norm = MatchingNorm::h2;
  const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
  amt_expect_certified(fp, r, Mr, MatchingNorm::h2);
  EXPECT_TRUE(r.identity_factor);
  EXPECT_LE(r.mm_error, r.gamma_opt * (1.0 + 1e-9));
  amt_expect_h2_stationary(fp, r, Mr);
  std::printf("Example 5.15: order %ld, H2 mm_error %.8g (regularized %.8g), H-inf %.8g\n", static_cast<long>(r.generator.order()),
              r.mm_error, r.gamma_opt, r.mm_error_f);
}

TEST(ApproximateModelMatching, VargaExample5_16HinfUpdatesTheReference) {
  const FaultPlant fp = amt_example_5_16();
  const StateSpace Mr = StateSpace::gain(Matrix::Identity(2, 2));
  ApproximateModelMatchingOptions o;
  o.poles.sdeg = -10.0;
  const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
  amt_expect_certified(fp, r, Mr, MatchingNorm::hinf);
  // Mr = I with a strictly proper G~: M = 10/(s+10) I, M(0) = I.
  EXPECT_FALSE(r.identity_factor);
  EXPECT_EQ(r.M.order(), 2);
  const CMatrix M0 = test::matching_response(r.M, Complex(0.0, 0.0));
  EXPECT_LT((M0 - CMatrix::Identity(2, 2)).norm(), 1e-14);
  const auto ref = amt_reference();
  ASSERT_TRUE(ref.count("ex5_16_lowpass_eps0.001"));
  EXPECT_NEAR(r.gamma_opt, ref.at("ex5_16_lowpass_eps0.001"), 1e-3 * r.gamma_opt);
  std::printf("Example 5.16: order %ld, mm_error %.8g, gamma_opt %.8g, lower bound %.8g, SLICOT %.8g, %d steps\n",
              static_cast<long>(r.generator.order()), r.mm_error, r.gamma_opt, r.gamma_lower_bound,
              ref.at("ex5_16_lowpass_eps0.001"), r.iterations);
}

TEST(ApproximateModelMatching, VargaExample5_17H2) {
  const FaultPlant fp = amt_example_5_16();
  Matrix a = -10.0 * Matrix::Identity(2, 2), b = 10.0 * Matrix::Identity(2, 2);
  const StateSpace Mr(a, b, Matrix::Identity(2, 2), Matrix::Zero(2, 2));
  ApproximateModelMatchingOptions o;
  o.poles.sdeg = -10.0;
  o.norm = MatchingNorm::h2;
  const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
  amt_expect_certified(fp, r, Mr, MatchingNorm::h2);
  EXPECT_TRUE(r.identity_factor);
  amt_expect_h2_stationary(fp, r, Mr);
  std::printf("Example 5.17: order %ld, H2 mm_error %.8g\n", static_cast<long>(r.generator.order()), r.mm_error);
}

// The inverted pendulum on a cart of Tan and Habib (designs/pendulum/model.toml, nominal cart
// mass): Bw = Bu, an angle-sensor fault, poles 0, -0.04, -19.19 and the unstable +18.59.
FaultPlant amt_pendulum() {
  const double l = 0.402, g = 9.81, mc = 1.12, mp = 0.11, fc = 0.05, J = 0.0136, kv = 2.5 / 17.463;
  const double a = l * l + J / (mc + mp), mu = l * (mc + mp);
  Matrix A = Matrix::Zero(4, 4), B = Matrix::Zero(4, 3), C = Matrix::Identity(4, 4);
  A(0, 2) = 1.0;
  A(1, 3) = 1.0;
  A(2, 1) = l * mu * g / J;
  A(2, 2) = -a * fc / J;
  A(3, 1) = mu * g / J;
  A(3, 2) = -l * fc / J;
  B(2, 0) = B(2, 1) = kv * a / J;
  B(3, 0) = B(3, 1) = kv * l / J;
  Matrix D = Matrix::Zero(4, 3);
  D(1, 2) = 1.0;  // the sensor fault on theta
  StateSpace P(A, B, C, D);
  P.set_inputs({{"V", "u", ""}, {"xi", "w", ""}, {"f_theta", "f", ""}});
  P.set_outputs(numbered_signals("y", 4, "y"));
  return fault_plant(P);
}

// H2, Mr = I: the optimum makes Rw = Q [Gw; 0] ~ 0 through the unstable plant. The series
// connection keeps the plant's modes +18.59 and 0 in Rw (the staircase cannot decide that cancellation
// of a map ~ 1e-7); the internal form on Q's states (performance.h: the plant's states unobservable,
// C_Q X + D_Q C at its rank tolerance) certifies it. At the default stability degree the design is
// accepted: Q and every internal form stable, u decoupled, and the certified Rw equal to
// Q(jw) [Gw(jw); 0] from plain Eigen frequency responses of Q and the plant (relative to ||Q|| ||Gw||),
// its cost the sampled H2 cost; with sdeg -3 the same holds (before, the default degree failed: the
// series form of Rw had order 9 with the +18.59 mode and an L-inf norm of 51.6).
TEST(ApproximateModelMatching, PendulumH2CertifiedAtTheDefaultDegreeAndAtMinus3) {
  const FaultPlant fp = amt_pendulum();
  const StateSpace Mr = StateSpace::gain(Matrix::Identity(1, 1));
  ApproximateModelMatchingOptions o;
  o.norm = MatchingNorm::h2;
  const ApproximateModelMatchingResult r0 = approximate_model_matching(fp, Mr, o);
  ASSERT_TRUE(usable(r0.status)) << r0.message;
  EXPECT_TRUE(r0.performance.stable) << r0.performance.message;
  EXPECT_TRUE(test::matching_stable(r0.generator.Q));
  EXPECT_TRUE(test::matching_stable(r0.performance.forms.Rw));
  EXPECT_TRUE(test::matching_stable(r0.performance.forms.Rf));
  EXPECT_TRUE(test::matching_stable(r0.generator.Rw));
  EXPECT_LE(r0.performance.forms.Rw.order(), r0.generator.Q.order());
  EXPECT_LT(amt_decoupling(fp.plant, r0.generator.Q), 1e-10);
  double worst = 0.0;
  for (double w : {1e-3, 0.1, 0.5, 1.0, 3.0, 18.59, 100.0, 1e4}) {
    const Complex s(0.0, w);
    const CMatrix G = test::matching_response(fp.plant, s), Qv = test::matching_response(r0.generator.Q, s);
    const CMatrix Gw = test::matching_reads(fp.plant, G, "w");
    const CMatrix Rw = test::matching_response(r0.performance.forms.Rw, s);
    worst = std::max(worst, (Rw - Qv * Gw).norm() / (Qv.norm() * Gw.norm()));
  }
  // 1e-9 of ||Q|| ||Gw|| (measured 3.2e-10): the plain product Q(jw) Gw(jw) cancels its factors down to
  // ~1e-7 and carries their rounding (Gw through the plant's integrator and +18.59 mode); Rw ~ 1e-7 is
  // then known to ~1 %, as the sampled H2 cost below confirms.
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(r0.performance.gamma_w, 1e-5);
  const StateSpace MMr0 = amt_series(Mr, r0.M);
  const double sampled0 = amt_sampled_h2(fp.plant, r0.generator.Q, MMr0);
  EXPECT_NEAR(sampled0, r0.mm_error, 2e-2 * r0.mm_error);
  amt_expect_h2_stationary(fp, r0, Mr);
  std::printf("pendulum H2 (default degree): order %ld, Rw order %ld, gamma_w %.3g, mm_error %.6g, sampled %.6g, "
              "Rw - Q Gw %.1e\n", static_cast<long>(r0.generator.order()), static_cast<long>(r0.performance.forms.Rw.order()),
              r0.performance.gamma_w, r0.mm_error, sampled0, worst);
  o.poles.sdeg = -3.0;
  const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_TRUE(test::matching_stable(r.generator.Q));
  EXPECT_TRUE(test::matching_stable(r.M));
  EXPECT_LT(amt_decoupling(fp.plant, r.generator.Q), 1e-10);
  // The optimum nearly attains the infimum 0 (regularization 1e-4): cost ~ 1e-7 of ||M Mr||_2 =
  // sqrt(3/2); the sampled cost agrees with the reported one to 2 % (measured 1.3 %: the
  // frequency sum of a cost at 1e-7 through the plant's pole at 0 carries that error).
  const StateSpace MMr = amt_series(Mr, r.M);
  const double sampled = amt_sampled_h2(fp.plant, r.generator.Q, MMr);
  EXPECT_NEAR(sampled, r.mm_error, 2e-2 * r.mm_error);
  EXPECT_LT(r.mm_error, 1e-6 * std::sqrt(1.5));
  amt_expect_h2_stationary(fp, r, Mr);
  std::printf("pendulum H2 (sdeg -3): order %ld, mm_error %.6g\n", static_cast<long>(r.generator.order()), r.mm_error);
}

// A seeded plant with a full-row-rank noise feedthrough (the standard case): inputs u, w, f;
// Mr = 1/(s+2) I (discrete: 0.5/(z-0.5) I) over the faults, strictly proper so that M = I.
FaultPlant amt_standard_plant(std::uint64_t seed, bool discrete) {
  test::Rng rng(seed);
  const Index n = 4, ny = 3, nu = 1, nw = 3, nf = 2;
  Signals in;
  for (Index i = 0; i < nu; ++i) in.push_back({"u" + std::to_string(i + 1), "u", ""});
  for (Index i = 0; i < nw; ++i) in.push_back({"w" + std::to_string(i + 1), "w", ""});
  for (Index i = 0; i < nf; ++i) in.push_back({"f" + std::to_string(i + 1), "f", ""});
  Matrix D = Matrix::Zero(ny, nu + nw + nf);
  D.middleCols(nu, nw) = rng.normal(ny, nw);
  D.rightCols(nf) = 0.3 * rng.normal(ny, nf);
  StateSpace p(test::matrix_with_eigenvalues(rng, test::stable_eigenvalues(rng, n, discrete)), rng.normal(n, nu + nw + nf),
               rng.normal(ny, n), D, discrete ? 0.1 : 0.0);
  p.set_inputs(in);
  p.set_outputs(numbered_signals("y", ny, "y"));
  return fault_plant(p);
}
StateSpace amt_standard_reference(bool discrete) {
  const Matrix I = Matrix::Identity(2, 2);
  return discrete ? StateSpace(0.5 * I, I, 0.5 * I, Matrix::Zero(2, 2), 0.1) : StateSpace(-2.0 * I, I, I, Matrix::Zero(2, 2));
}

TEST(ApproximateModelMatching, StandardCaseHinfReachesTheLevelAndNoPerturbationBeatsIt) {
  for (bool disc : {false, true}) {
    for (std::uint64_t seed : {3u, 8u}) {
      const FaultPlant fp = amt_standard_plant(seed, disc);
      const StateSpace Mr = amt_standard_reference(disc);
      const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr);
      SCOPED_TRACE((disc ? "discrete seed " : "continuous seed ") + std::to_string(seed));
      amt_expect_certified(fp, r, Mr, MatchingNorm::hinf);
      EXPECT_EQ(r.status, Status::solved) << r.message;
      EXPECT_EQ(r.kind, "standard");
      EXPECT_TRUE(r.identity_factor);
      EXPECT_LE(r.gamma_opt - r.gamma_lower, 1e-4 * r.gamma_opt);
      EXPECT_NEAR(r.mm_error, r.gamma_opt, 1e-9 * r.gamma_opt);  // no regularization: the level is the cost
      // No seeded perturbation of Q does better than the level the iteration did not reach.
      test::Rng rng(seed + 100);
      const StateSpace& Q = r.generator.Q;
      for (int k = 0; k < 4; ++k) {
        const Matrix T = Matrix::Identity(Q.num_outputs(), Q.num_outputs()) + 0.02 * rng.normal(Q.num_outputs(), Q.num_outputs());
        const StateSpace Qp(Q.A(), Q.B(), T * Q.C(), T * Q.D(), Q.ts());  // (I + 0.02 X) Q: still decoupling
        EXPECT_GE(amt_sampled_hinf(fp.plant, Qp, amt_series(Mr, r.M)), r.gamma_lower * (1.0 - 1e-6)) << "perturbation " << k;
      }
      std::printf("standard %s seed %lu: order %ld, mm_error %.8g, bracket [%.8g, %.8g], lower bound %.8g, %d steps\n",
                  disc ? "discrete" : "continuous", static_cast<unsigned long>(seed), static_cast<long>(r.generator.order()),
                  r.mm_error, r.gamma_lower, r.gamma_opt, r.gamma_lower_bound, r.iterations);
    }
  }
}

TEST(ApproximateModelMatching, StandardCaseH2IsStationary) {
  for (bool disc : {false, true}) {
    const FaultPlant fp = amt_standard_plant(3, disc);
    const StateSpace Mr = amt_standard_reference(disc);
    ApproximateModelMatchingOptions o;
    o.norm = MatchingNorm::h2;
    const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
    SCOPED_TRACE(disc ? "discrete" : "continuous");
    amt_expect_certified(fp, r, Mr, MatchingNorm::h2);
    EXPECT_EQ(r.status, Status::solved) << r.message;
    EXPECT_EQ(r.kind, "standard");
    EXPECT_NEAR(r.mm_error, r.gamma_opt, 1e-8 * r.gamma_opt);
    amt_expect_h2_stationary(fp, r, Mr);
  }
}

// A gamma-iteration stopped early (max_iterations 1 on Example 5.16, regularized) is reported as
// such: solved_inaccurate with `inaccurate` set and the bracket in the message (the CLI keeps it
// solved_inaccurate instead of calling it solved_suboptimal); the full iteration is not inaccurate.
TEST(ApproximateModelMatching, StoppedIterationIsInaccurateNotJustSuboptimal) {
  const FaultPlant fp = amt_example_5_16();
  const StateSpace Mr = StateSpace::gain(Matrix::Identity(2, 2));
  ApproximateModelMatchingOptions o;
  o.poles.sdeg = -10.0;
  o.max_iterations = 1;
  const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_TRUE(r.suboptimal);
  EXPECT_TRUE(r.inaccurate);
  EXPECT_EQ(r.status, Status::solved_inaccurate);
  EXPECT_NE(r.message.find("stopped after 1 steps"), std::string::npos) << r.message;
  EXPECT_GT(r.gamma_opt - r.gamma_lower, 1e-4 * r.gamma_opt);
  o.max_iterations = 60;
  const ApproximateModelMatchingResult full = approximate_model_matching(fp, Mr, o);
  ASSERT_TRUE(usable(full.status)) << full.message;
  EXPECT_TRUE(full.suboptimal);
  EXPECT_FALSE(full.inaccurate) << full.message;
  EXPECT_LE(full.gamma_opt, r.gamma_opt * (1 + 1e-12));
}

// A seeded plant whose faults (and noise) have relative degree rho on both outputs and no finite
// zeros: two chains of rho integrators y_i, y_i', .., y_i^(rho-1) closed by stable polynomials
// (poles -1.5 - k, -2 - k), every input entering the last state of each chain (the fault block
// invertible), hidden by a random orthogonal similarity. Inputs u1 (decoupled), w1 (with `noise`),
// f1, f2; outputs y1, y2. C A^k B = 0 for k < rho - 1: [Gf~ Gw~] has its infinite zeros of order rho.
FaultPlant amt_relative_degree_plant(std::uint64_t seed, int rho, bool noise) {
  test::Rng rng(seed);
  const Index r = rho, n = 2 * r, nu = 1, nw = noise ? 1 : 0, nf = 2, m = nu + nw + nf;
  Matrix Az = Matrix::Zero(n, n), Bz = Matrix::Zero(n, m), Cz = Matrix::Zero(2, n);
  for (Index i = 0; i < 2; ++i) {
    std::vector<double> c{1.0};  // prod (s - pole_k): coefficients, lowest degree first
    for (Index k = 0; k < r; ++k) {
      const double pole = -(1.5 + 0.5 * static_cast<double>(i) + static_cast<double>(k));
      std::vector<double> next(c.size() + 1, 0.0);
      for (std::size_t j = 0; j < c.size(); ++j) {
        next[j] -= pole * c[j];
        next[j + 1] += c[j];
      }
      c = next;
    }
    for (Index k = 0; k + 1 < r; ++k) Az(i * r + k, i * r + k + 1) = 1.0;
    for (Index k = 0; k < r; ++k) Az(i * r + r - 1, i * r + k) = -c[static_cast<std::size_t>(k)];
    Cz(i, i * r) = 1.0;
  }
  Matrix Bl = rng.normal(2, m);
  Bl.rightCols(nf) = Matrix::Identity(2, 2) + 0.3 * rng.normal(2, 2);
  Bz.row(r - 1) = Bl.row(0);
  Bz.row(2 * r - 1) = Bl.row(1);
  const Matrix T = rng.orthogonal(n);
  StateSpace P(T * Az * T.transpose(), T * Bz, Cz * T.transpose(), Matrix::Zero(2, m));
  Signals in{{"u1", "u", ""}};
  if (noise) in.push_back({"w1", "w", ""});
  in.push_back({"f1", "f", ""});
  in.push_back({"f2", "f", ""});
  P.set_inputs(in);
  P.set_outputs(numbered_signals("y", 2, "y"));
  return fault_plant(P);
}

// The error system E = [Q [Gf; 0] - M Mr, Q [Gw; 0]] (inputs [f; w]) by series and parallel
// connection of the plant, Q and M Mr, unreduced (a realization of its own, not the design's
// internal form).
StateSpace amt_error_realization(const StateSpace& P, const StateSpace& Q, const StateSpace& MMr) {
  std::vector<Index> cols = P.input_indices("f");
  const std::vector<Index> wc = P.input_indices("w");
  const Index mf = static_cast<Index>(cols.size());
  cols.insert(cols.end(), wc.begin(), wc.end());
  const Index np = P.order(), nq = Q.order(), nm = MMr.order(), ny = P.num_outputs(), nu = static_cast<Index>(P.input_indices("u").size());
  const Index m = static_cast<Index>(cols.size()), q = Q.num_outputs();
  Matrix Bp(np, m), Dh = Matrix::Zero(ny + nu, m);
  for (Index k = 0; k < m; ++k) {
    Bp.col(k) = P.B().col(cols[static_cast<std::size_t>(k)]);
    Dh.block(0, k, ny, 1) = P.D().col(cols[static_cast<std::size_t>(k)]);
  }
  Matrix Ch = Matrix::Zero(ny + nu, np);
  Ch.topRows(ny) = P.C();
  Matrix A = Matrix::Zero(np + nq + nm, np + nq + nm), B = Matrix::Zero(np + nq + nm, m), C(q, np + nq + nm);
  A.topLeftCorner(np, np) = P.A();
  A.block(np, 0, nq, np) = Q.B() * Ch;
  A.block(np, np, nq, nq) = Q.A();
  A.bottomRightCorner(nm, nm) = MMr.A();
  B.topRows(np) = Bp;
  B.middleRows(np, nq) = Q.B() * Dh;
  B.bottomRows(nm).leftCols(mf) = MMr.B();
  C << Q.D() * Ch, Q.C(), -MMr.C();
  Matrix D = Q.D() * Dh;
  D.leftCols(mf) -= MMr.D();
  return StateSpace(A, B, C, D);
}

// Relative degree 2 and 3 (H-inf and H2, Mr = I, without and with noise): the updating factor is
// M = (a / (s + a))^rho I (a = 1), of McMillan degree 2 rho. Certified: Q stable and proper, Ru at
// the rounding level relative to ||Q|| (sampled), the reported mm_error equal to the certified norm
// (hinf_norm / h2_norm) of an independent realization of [Q Gf~ - M Mr, Q Gw~] to 1e-8 relative.
// The fixed first-order factor of before (the same problem with Mr = a/(s + a) I and M = I) cannot
// be met by Q G~ of relative degree rho: its optimum is improper, the regularized design only
// approaches it and ||Q||_inf grows without bound as the regularization eps -> 0 (measured: by
// about eps^(-(rho-1)/rho)), while with the new M ||Q||_inf converges (the optimum Q = M G~^-1 of
// the noise-free plant is proper) and, noise-free, the cost tends to 0 with eps. Measured (eps 1e-4 ->
// 1e-6): first-order ||Q||_inf 206 -> 2067 (rho 2), 3765 -> 81747 (rho 3, whose H-inf error then is
// 45.5, worse than Q = 0's 1); with the new M 7.568 -> 7.568 and 37.985 -> 37.985.
TEST(ApproximateModelMatching, RelativeDegreeTwoAndThreeGetAnUpdatingFactorOfThatOrder) {
  for (int rho : {2, 3}) {
    for (bool noise : {false, true}) {
      const FaultPlant fp = amt_relative_degree_plant(40 + static_cast<std::uint64_t>(rho), rho, noise);
      ASSERT_TRUE(test::matching_stable(fp.plant));
      const StateSpace Mr = StateSpace::gain(Matrix::Identity(2, 2));
      const StateSpace Mr_first(-Matrix::Identity(2, 2), Matrix::Identity(2, 2), Matrix::Identity(2, 2), Matrix::Zero(2, 2));
      for (MatchingNorm norm : {MatchingNorm::hinf, MatchingNorm::h2}) {
        SCOPED_TRACE("rho " + std::to_string(rho) + (noise ? " noise" : " noise-free") + (norm == MatchingNorm::hinf ? " hinf" : " h2"));
        double qnorm[2] = {0.0, 0.0}, qnorm_first[2] = {0.0, 0.0}, cost[2] = {0.0, 0.0};
        for (int k = 0; k < 2; ++k) {
          ApproximateModelMatchingOptions o;
          o.norm = norm;
          o.regularization = k == 0 ? 1e-4 : 1e-6;
          const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
          ASSERT_TRUE(usable(r.status)) << r.message;
          EXPECT_EQ(r.infinite_zero_order, rho);
          EXPECT_EQ(r.factor_orders, std::vector<int>(2, rho));
          EXPECT_FALSE(r.identity_factor);
          EXPECT_EQ(r.M.order(), 2 * rho);
          const CMatrix M0 = test::matching_response(r.M, Complex(0.0, 0.0));
          EXPECT_LT((M0 - CMatrix::Identity(2, 2)).norm(), 1e-14);
          const CMatrix Mw = test::matching_response(r.M, Complex(0.0, 10.0));  // (1 / (1 + 10 j))^rho
          EXPECT_NEAR(std::abs(Mw(0, 0)), std::pow(1.0 / std::sqrt(101.0), rho), 1e-14);
          EXPECT_LT(std::abs(Mw(0, 1)), 1e-14);
          const StateSpace& Q = r.generator.Q;
          EXPECT_TRUE(test::matching_stable(Q));
          EXPECT_FALSE(Q.is_descriptor());  // proper
          // Relative to ||Q|| ||[Gu; I]||: measured 1.4e-10 at eps 1e-6 (Q's roll-off poles are fast there:
          // the sampled responses carry that condition), below 1e-10 at eps 1e-4.
          EXPECT_LT(amt_decoupling(fp.plant, Q), k == 0 ? 1e-10 : 1e-9);
          const StateSpace MMr = amt_series(Mr, r.M);
          const StateSpace E = amt_error_realization(fp.plant, Q, MMr);
          const double recomputed = norm == MatchingNorm::hinf ? hinf_norm(E).value : h2_norm(E).value;
          qnorm[k] = hinf_norm(Q).value;
          // 1e-8 of the value, or of ||Q||_inf when the value is a cancellation far below it (noise-free:
          // mm_error ~ eps): the internal form the design reports from is certified to sqrt(eps) ||Q|| ||G||
          // (performance.h), measured 1.3e-8 of the value (1e-9 of ||Q||) at worst here.
          EXPECT_NEAR(recomputed, r.mm_error, 1e-8 * std::max(r.mm_error, qnorm[k]));
          cost[k] = r.mm_error;
          // The same problem with the fixed first-order factor of before.
          const ApproximateModelMatchingResult f = approximate_model_matching(fp, Mr_first, o);
          // At eps 1e-6 the old factor's regularized problem degenerates (||Q||_inf 81747 at rho 3 on reference
          // BLAS): on OpenBLAS serial its filter Riccati pencil cannot be reordered (rho 3 with noise, hinf and h2).
          // That failure is the unboundedness this comparison documents, so there it counts as ||Q|| = inf; every
          // other case, and eps 1e-4 always, must design.
          if (k == 1 && rho == 3 && noise && !usable(f.status)) {
            EXPECT_NE(f.message.find("Riccati"), std::string::npos) << f.message;
            qnorm_first[k] = std::numeric_limits<double>::infinity();
            std::printf("rho %d %s %s eps %.0e: first-order M: %s\n", rho, noise ? "noise" : "noise-free",
                        norm == MatchingNorm::hinf ? "hinf" : "h2", o.regularization, f.message.c_str());
            continue;
          }
          ASSERT_TRUE(usable(f.status)) << f.message;
          EXPECT_TRUE(f.identity_factor);
          qnorm_first[k] = hinf_norm(f.generator.Q).value;
          std::printf("rho %d %s %s eps %.0e: new M order %ld ||Q|| %.6g mm_error %.6g (recomputed %.6g); first-order M: "
                      "||Q|| %.6g mm_error %.6g\n", rho, noise ? "noise" : "noise-free", norm == MatchingNorm::hinf ? "hinf" : "h2",
                      o.regularization, static_cast<long>(r.M.order()), qnorm[k], r.mm_error, recomputed, qnorm_first[k], f.mm_error);
        }
        EXPECT_GT(qnorm_first[1], 3.0 * qnorm_first[0]);  // unbounded as eps -> 0
        if (!noise) {
          EXPECT_LT(qnorm[1], 1.05 * qnorm[0]);  // converges
          EXPECT_LT(cost[1], 0.1 * cost[0]);     // the infimum 0 is attained in the limit
        }
      }
    }
  }
}

// The updating factor's order where Markov parameters cannot give it: f1 reaches y1 with relative
// degree 1 through a slow mode and `fast` parallel modes at -1e3 .. -1e4, f2 reaches y2 through a
// slow chain of relative degree 5 (couplings ~1, poles ~-1), u1 enters nowhere (N = [I 0]); a random
// orthogonal similarity. [Gf~] has infinite zeros of orders 1 and 5. Its Markov parameters scaled
// to one size (G(alpha s), alpha = ||A||_1) carry the order-5 zero at < 1e-16 of the largest block:
// the Toeplitz count that 20c3997 replaced said 'could not be decided' and the design failed. The
// pencil reduction (infinite_zeros.h) gives 5, so M = (1/(s+1))^5 I: Q stable, proper, and Ru = 0.
FaultPlant amt_fast_and_slow_plant(std::uint64_t seed, Index fast) {
  test::Rng rng(seed);
  const Index n = 1 + 5 + fast;
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 3), C = Matrix::Zero(2, n);
  A(0, 0) = -1.0;
  B(0, 1) = 1.0;
  C(0, 0) = 1.0;
  for (Index k = 0; k < 5; ++k) {
    A(1 + k, 1 + k) = -rng.uniform(0.8, 1.5);
    if (k + 1 < 5) A(1 + k, 2 + k) = rng.uniform(0.5, 2.0);
  }
  B(5, 2) = 1.0;
  C(1, 1) = 1.0;
  for (Index k = 0; k < fast; ++k) {
    A(6 + k, 6 + k) = -std::exp(rng.uniform(std::log(1e3), std::log(1e4)));
    B(6 + k, 1) = rng.uniform(0.5, 2.0);
    C(0, 6 + k) = rng.uniform(0.5, 2.0);
  }
  const Matrix T = rng.orthogonal(n);
  StateSpace P(T * A * T.transpose(), T * B, C * T.transpose(), Matrix::Zero(2, 3));
  P.set_inputs({{"u1", "u", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  P.set_outputs(numbered_signals("y", 2, "y"));
  return fault_plant(P);
}

TEST(ApproximateModelMatching, SlowHighRelativeDegreeBesideFastModesGetsItsOrder) {
  const FaultPlant fp = amt_fast_and_slow_plant(77, 20);
  const StateSpace Mr = StateSpace::gain(Matrix::Identity(2, 2));
  for (MatchingNorm norm : {MatchingNorm::hinf, MatchingNorm::h2}) {
    ApproximateModelMatchingOptions o;
    o.norm = norm;
    const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
    std::printf("norm %s: status %s, order %d, factor_orders %d %d, mm_error %.6g: %s\n", norm == MatchingNorm::hinf ? "hinf" : "h2",
                std::string(to_string(r.status)).c_str(), (int)r.generator.Q.order(), r.factor_orders.size() > 0 ? r.factor_orders[0] : -9,
                r.factor_orders.size() > 1 ? r.factor_orders[1] : -9, r.mm_error, r.message.c_str());
    ASSERT_TRUE(usable(r.status)) << r.message;
    EXPECT_EQ(r.infinite_zero_order, 5);
    // Row 1 (relative degree 1) would need 1 by hand, but the direct reduction of the stacked
    // [G~; F_1] loses an order beside the fast modes (reads 2) and its transpose reads 1: the
    // readings disagree, so amm_row_order does not trust either and the row keeps r = 5.
    EXPECT_EQ(r.factor_orders, std::vector<int>(2, 5));
    EXPECT_TRUE(test::matching_stable(r.generator.Q));
    EXPECT_FALSE(r.generator.Q.is_descriptor());
    EXPECT_LT(amt_decoupling(fp.plant, r.generator.Q), 1e-10);
  }
}

TEST(ApproximateModelMatching, BadArguments) {
  const FaultPlant fp = amt_example_5_14();
  EXPECT_THROW(approximate_model_matching(fp, StateSpace::gain(Matrix::Identity(2, 2))), std::invalid_argument);
  EXPECT_THROW(approximate_model_matching(fp, StateSpace::gain(Matrix::Zero(1, 1))), std::invalid_argument);
  EXPECT_THROW(approximate_model_matching(fp, StateSpace(Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1))),
               std::invalid_argument);
}

// Per-row least order of the updating factor. f1 -> channel 1 of relative degree 1 (pole -1),
// f2 -> channel 2 of relative degree 3 (a chain, poles -1.2, -2, -3, couplings ~1); with `nmp` the
// second channel is a chain of four with a zero at s = +1 added (relative degree 3 still). The
// outputs are mixed by a random orthogonal U and the states by a random orthogonal similarity; u1
// enters nowhere. No noise: G~ is square, F_i = Mr_i lies in its row space, and the exact row
// X_i = Mr_i G~^-1 = Mr_i diag(g1, g2)^-1 U' N1^-1 has a pole at infinity of order
// max_k (rho_k - v(Mr_ik)) (rho = 1, 3; v the relative degree of the target entry).
FaultPlant amt_row_order_plant(std::uint64_t seed, bool nmp) {
  test::Rng rng(seed);
  const Index nc = nmp ? 4 : 3, n = 1 + nc;
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 3), Cx = Matrix::Zero(2, n);
  A(0, 0) = -1.0;
  B(0, 1) = rng.uniform(0.5, 2.0);
  Cx(0, 0) = 1.0;
  const double poles[4] = {-1.2, -2.0, -3.0, -4.0};
  for (Index k = 0; k < nc; ++k) {
    A(1 + k, 1 + k) = poles[k];
    if (k + 1 < nc) A(1 + k, 2 + k) = rng.uniform(0.5, 2.0);
  }
  B(nc, 2) = rng.uniform(0.5, 2.0);
  Cx(1, 1) = 1.0;
  // y2 = x1 + beta x2: the numerator c1 + beta (s + 1.2) vanishes at s = +1.
  if (nmp) Cx(1, 2) = -A(1, 2) / 2.2;
  const Matrix T = rng.orthogonal(n), U = rng.orthogonal(2);
  StateSpace P(T * A * T.transpose(), T * B, U * Cx * T.transpose(), Matrix::Zero(2, 3));
  P.set_inputs({{"u1", "u", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  P.set_outputs(numbered_signals("y", 2, "y"));
  return fault_plant(P);
}

// The certificates of the designs below: Q stable and proper, Ru at the rounding level, M stable
// with M(0) = I, and mm_error equal to the certified norm of an independent realization of
// [Q Gf~ - M Mr, Q Gw~] (to 1e-8 of max(mm_error, ||Q||_inf), as RelativeDegreeTwoAndThree...).
// Returns ||Q||_inf.
double amt_expect_row_design(const FaultPlant& fp, const StateSpace& Mr, const ApproximateModelMatchingResult& r, MatchingNorm norm) {
  EXPECT_TRUE(usable(r.status)) << r.message;
  const StateSpace& Q = r.generator.Q;
  EXPECT_TRUE(test::matching_stable(Q));
  EXPECT_FALSE(Q.is_descriptor());
  EXPECT_TRUE(test::matching_stable(r.M));
  EXPECT_LT((test::matching_response(r.M, Complex(0.0, 0.0)) - CMatrix::Identity(2, 2)).norm(), 1e-14);
  EXPECT_LT(amt_decoupling(fp.plant, Q), 1e-9);
  const StateSpace E = amt_error_realization(fp.plant, Q, amt_series(Mr, r.M));
  const double recomputed = norm == MatchingNorm::hinf ? hinf_norm(E).value : h2_norm(E).value;
  const double qn = hinf_norm(Q).value;
  EXPECT_NEAR(recomputed, r.mm_error, 1e-8 * std::max(r.mm_error, qn));
  int sum = 0;
  for (int k : r.factor_orders) sum += k;
  EXPECT_EQ(r.M.order(), sum);
  return qn;
}

// Relative degrees 1 and 3, Mr = I: factor_orders [1, 3] (row 1 needs only the first-order lag; the
// largest order 3 was given to every row before). A target that rolls off in row 2 needs less:
// row 2 = [1, 2/(s+2)^2] (f2 rolled off by 2 of the 3) gets 1, row 2 = [0, 1/(s+2)^3] gets 0. With
// the orders found, M Mr G~^-1 is proper: noise-free, ||Q||_inf converges and the cost tends to 0
// as the regularization eps -> 0 (1e-4 -> 1e-6). Least: with one order less in row 2 (the target
// diag(a/(s+a), (a/(s+a))^2), whose feedthrough is 0, so the design adds nothing) ||Q||_inf grows.
TEST(ApproximateModelMatching, EachRowOfTheUpdatingFactorGetsItsOwnLeastOrder) {
  const FaultPlant fp = amt_row_order_plant(15, false);
  ASSERT_TRUE(test::matching_stable(fp.plant));
  auto design = [&fp](const StateSpace& Mr, MatchingNorm norm, double eps) {
    ApproximateModelMatchingOptions o;
    o.norm = norm;
    o.regularization = eps;
    return approximate_model_matching(fp, Mr, o);
  };
  // (s + 2)^-k as a chain of first-order lags, gain g.
  auto lag = [](int k, double g) {
    Matrix A = Matrix::Zero(k, k), B = Matrix::Zero(k, 1), C = Matrix::Zero(1, k);
    for (int j = 0; j < k; ++j) {
      A(j, j) = -2.0;
      if (j > 0) A(j, j - 1) = 1.0;
    }
    B(0, 0) = g;
    C(0, k - 1) = 1.0;
    return StateSpace(A, B, C, Matrix::Zero(1, 1));
  };
  const StateSpace L2 = lag(2, 2.0), L3 = lag(3, 1.0);
  // Mr = [1 0; d1 L(s)]: rows of a 2 x 2 reference with the chain L on (2, 2) and feedthrough d1 at (2, 1).
  auto reference = [](const StateSpace& L, double d1) {
    const Index k = L.order();
    Matrix B = Matrix::Zero(k, 2), C = Matrix::Zero(2, k), D = Matrix::Zero(2, 2);
    B.col(1) = L.B();
    C.row(1) = L.C();
    D(0, 0) = 1.0;
    D(1, 0) = d1;
    return StateSpace(L.A(), B, C, D);
  };
  struct Case {
    const char* name;
    StateSpace Mr;
    std::vector<int> orders;
  };
  const std::vector<Case> cases{{"identity", StateSpace::gain(Matrix::Identity(2, 2)), {1, 3}},
                                {"row 2 [1, 2/(s+2)^2]", reference(L2, 1.0), {1, 1}},
                                {"row 2 [0, 1/(s+2)^3]", reference(L3, 0.0), {1, 0}}};
  for (const Case& c : cases)
    for (MatchingNorm norm : {MatchingNorm::hinf, MatchingNorm::h2}) {
      SCOPED_TRACE(std::string(c.name) + (norm == MatchingNorm::hinf ? " hinf" : " h2"));
      double qn[2] = {0.0, 0.0}, cost[2] = {0.0, 0.0};
      for (int k = 0; k < 2; ++k) {
        const double eps = k == 0 ? 1e-4 : 1e-6;
        const ApproximateModelMatchingResult r = design(c.Mr, norm, eps);
        ASSERT_TRUE(usable(r.status)) << r.message;
        EXPECT_EQ(r.infinite_zero_order, 3);
        EXPECT_EQ(r.factor_orders, c.orders);
        qn[k] = amt_expect_row_design(fp, c.Mr, r, norm);
        cost[k] = r.mm_error;
        std::printf("%s %s eps %.0e: factor_orders %d %d, ||Q|| %.6g, mm_error %.3g\n", c.name, norm == MatchingNorm::hinf ? "hinf" : "h2",
                    eps, r.factor_orders[0], r.factor_orders[1], qn[k], r.mm_error);
      }
      EXPECT_LT(qn[1], 1.1 * qn[0]);  // bounded (H2 converges as sqrt(eps): 1.125 -> 1.189 for row 2 = [0, 1/(s+2)^3])
      EXPECT_LT(cost[1], 0.1 * cost[0]);
    }
  // One order less in row 2 than the rule gives for Mr = I.
  Matrix Ad = Matrix::Zero(3, 3), Bd = Matrix::Zero(3, 2), Cd = Matrix::Zero(2, 3);
  Ad(0, 0) = Ad(1, 1) = Ad(2, 2) = -1.0;
  Ad(2, 1) = 1.0;
  Bd(0, 0) = Bd(1, 1) = 1.0;
  Cd(0, 0) = Cd(1, 2) = 1.0;
  const StateSpace short_mr(Ad, Bd, Cd, Matrix::Zero(2, 2));  // diag(1/(s+1), 1/(s+1)^2)
  for (MatchingNorm norm : {MatchingNorm::hinf, MatchingNorm::h2}) {
    SCOPED_TRACE(norm == MatchingNorm::hinf ? "short hinf" : "short h2");
    double qn[2] = {0.0, 0.0};
    for (int k = 0; k < 2; ++k) {
      const double eps = k == 0 ? 1e-4 : 1e-6;
      const ApproximateModelMatchingResult r = design(short_mr, norm, eps);
      // The degeneration this baseline documents: at eps 1e-6 its filter Riccati pencil may not be
      // reordered (reference BLAS, hinf); that counts as ||Q|| = inf, as in RelativeDegreeTwoAndThree....
      if (k == 1 && !usable(r.status)) {
        EXPECT_NE(r.message.find("Riccati"), std::string::npos) << r.message;
        qn[k] = std::numeric_limits<double>::infinity();
        continue;
      }
      ASSERT_TRUE(usable(r.status)) << r.message;
      EXPECT_EQ(r.factor_orders, std::vector<int>(2, 0));
      EXPECT_TRUE(test::matching_stable(r.generator.Q));
      qn[k] = hinf_norm(r.generator.Q).value;
      std::printf("short %s eps %.0e: ||Q|| %.6g, mm_error %.3g\n", norm == MatchingNorm::hinf ? "hinf" : "h2", eps, qn[k],
                  r.mm_error);
    }
    EXPECT_GT(qn[1], 2.0 * qn[0]);  // unbounded as eps -> 0: row 2's optimum is improper
  }
}

// Where the exact row is not stable, the rule does not lower the order: with a zero of G~ at
// s = +1 (channel 2), X = G~^-1 is unstable, the optimum is not M X, and every row that needs the
// factor keeps the largest order (3, 3), as before; the design is still certified.
TEST(ApproximateModelMatching, RowOrderRuleKeepsTheLargestOrderForANonMinimumPhasePlant) {
  const FaultPlant fp = amt_row_order_plant(16, true);
  const StateSpace Mr = StateSpace::gain(Matrix::Identity(2, 2));
  for (MatchingNorm norm : {MatchingNorm::hinf, MatchingNorm::h2}) {
    ApproximateModelMatchingOptions o;
    o.norm = norm;
    const ApproximateModelMatchingResult r = approximate_model_matching(fp, Mr, o);
    ASSERT_TRUE(usable(r.status)) << r.message;
    EXPECT_EQ(r.infinite_zero_order, 3);
    EXPECT_EQ(r.factor_orders, std::vector<int>(2, 3));
    amt_expect_row_design(fp, Mr, r, norm);
  }
}

}  // namespace
}  // namespace fdi

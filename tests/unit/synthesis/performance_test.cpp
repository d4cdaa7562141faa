// Performance measures (performance.h) on cases whose norms are known in closed form, and the
// exactness residuals of the exact designs of the repository's plants (at the rounding level).
//
// The hand-built plant (continuous, one state):
//     x' = -x + u + 0.3 w + 2 f1,   y1 = x + 0.5 f2,   y2 = d
// and the generator r = y1 - 1/(s+1) u (reads y1 and u; realized with a redundant state):
//     Ru = 1/(s+1) - 1/(s+1) = 0,  Rd = 0,  Rw = 0.3/(s+1),  Rf = [2/(s+1), 0.5],
// so ||Rw|| = 0.3, ||Rf1|| = 2 (at DC), ||Rf2|| = 0.5: beta = 0.5, hinf_max = 2, fscond = 4,
// gap = 0.5 / 0.3; at w = 1: |Rf1(j)| = sqrt(2), |Rf2| = 0.5.
#include "fdi/synthesis/performance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fdi/analysis/discretize.h"
#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/model_file.h"
#include "fdi/synthesis/exact_detection.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

using test::near;

StateSpace hand_plant() {
  Matrix A(1, 1), B(1, 5), C(2, 1), D = Matrix::Zero(2, 5);
  A << -1;
  B << 1, 0, 0.3, 2, 0;  // u d w f1 f2
  C << 1, 0;
  D(0, 4) = 0.5;
  D(1, 1) = 1.0;
  StateSpace p(A, B, C, D);
  p.set_inputs({{"u", "u", ""}, {"d", "d", ""}, {"w", "w", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  p.set_outputs({{"y1", "y", ""}, {"y2", "y", ""}});
  return p;
}

// r = y1 - 1/(s+1) u, inputs in the order [u, y1] (a subset of the reads, permuted), with an
// uncontrollable extra state at -3 coupled into the output.
StateSpace hand_generator(double d_weight = 0.0) {
  Matrix A(2, 2), B(2, 2), C(1, 2), D(1, 2);
  A << -1, 0, 0, -3;
  B << 1, 0, 0, 0;
  C << -1, 0.7;
  D << 0, 1;
  StateSpace q(A, B, C, D);
  q.set_inputs({{"u", "u", ""}, {"y1", "y", ""}});
  q.set_outputs({{"r", "r", ""}});
  if (d_weight == 0.0) return q;
  // Also reads y2 = d with this weight: Rd = d_weight.
  Matrix B2(2, 3), D2(1, 3);
  B2 << B, Matrix::Zero(2, 1);
  D2 << D, d_weight;
  StateSpace q2(A, B2, C, D2);
  q2.set_inputs({{"u", "u", ""}, {"y1", "y", ""}, {"y2", "y", ""}});
  q2.set_outputs({{"r", "r", ""}});
  return q2;
}

// r = (y1 - 1/(s+1) u) / (s+2): exact, with dynamics on the y1 path (ZOH then breaks exactness).
StateSpace filtered_generator() {
  Matrix A(2, 2), B(2, 2), C(1, 2), D = Matrix::Zero(1, 2);
  A << -1, 0, -1, -2;
  B << 0, 1, 1, 0;  // inputs [y1, u]
  C << 0, 1;
  StateSpace q(A, B, C, D);
  q.set_inputs({{"y1", "y", ""}, {"u", "u", ""}});
  q.set_outputs({{"r", "r", ""}});
  return q;
}

TEST(Performance, HandBuiltNormsInClosedForm) {
  const FaultPlant fp = fault_plant(hand_plant());
  const PerformanceResult r = generator_performance(fp, hand_generator(), {1, 1});
  ASSERT_EQ(r.status, Status::solved) << r.message;
  EXPECT_TRUE(r.stable);
  EXPECT_LT(r.exact_u, 1e-14);
  EXPECT_EQ(r.exact_d, 0.0);
  EXPECT_TRUE(near(r.gamma_w, 0.3, 1e-11));
  ASSERT_EQ(r.fault_gain.size(), 2u);
  EXPECT_TRUE(near(r.fault_gain[0], 2.0, 1e-11));
  EXPECT_TRUE(near(r.fault_gain[1], 0.5, 1e-11));
  EXPECT_TRUE(near(r.beta, 0.5, 1e-11));
  EXPECT_TRUE(near(r.hinf_max, 2.0, 1e-11));
  EXPECT_TRUE(near(r.fscond, 4.0, 1e-11));
  EXPECT_TRUE(near(r.gap, 0.5 / 0.3, 1e-11));
  EXPECT_EQ(r.hinf_max_off, 0.0);
  // The minimal realization removed the uncontrollable state: Rf has order 1.
  EXPECT_EQ(r.forms.Rf.order(), 1);
  EXPECT_EQ(r.forms.Ru.order(), 0);
}

TEST(Performance, SignatureSelectsTheFaults) {
  const FaultPlant fp = fault_plant(hand_plant());
  const PerformanceResult r = generator_performance(fp, hand_generator(), {1, 0});
  EXPECT_TRUE(near(r.beta, 2.0, 1e-11));
  EXPECT_TRUE(near(r.fscond, 1.0, 1e-11));
  EXPECT_TRUE(near(r.hinf_max_off, 0.5, 1e-11));  // f2 reaches a residual that should not see it
  const PerformanceResult none = generator_performance(fp, hand_generator(), {0, 0});
  EXPECT_TRUE(std::isnan(none.beta));
  EXPECT_TRUE(std::isnan(none.gap));
}

TEST(Performance, FrequencySetForBeta) {
  const FaultPlant fp = fault_plant(hand_plant());
  PerformanceOptions o;
  o.freqs = {1.0};
  const PerformanceResult r = generator_performance(fp, hand_generator(), {1, 1}, o);
  ASSERT_EQ(r.fault_gain_freq.size(), 2u);
  EXPECT_TRUE(near(r.fault_gain_freq[0], std::sqrt(2.0), 1e-13));
  EXPECT_TRUE(near(r.fault_gain_freq[1], 0.5, 1e-13));
  EXPECT_TRUE(near(r.beta, 0.5, 1e-13));
  EXPECT_TRUE(near(r.hinf_max, std::sqrt(2.0), 1e-13));
  EXPECT_TRUE(near(r.gamma_w, 0.3, 1e-11));  // gamma_w stays the H-inf norm
  o.freqs = {0.0, 1.0};                       // max over the set: f1 at DC
  EXPECT_TRUE(near(generator_performance(fp, hand_generator(), {1, 0}, o).beta, 2.0, 1e-13));
}

TEST(Performance, NonExactGeneratorAndNoNoise) {
  const FaultPlant fp = fault_plant(hand_plant());
  const PerformanceResult r = generator_performance(fp, hand_generator(0.7), {1, 1});
  EXPECT_TRUE(near(r.exact_d, 0.7, 1e-11));
  // A static generator r = y2 - ... sees no w: gap infinite.
  StateSpace q = StateSpace::gain(Matrix::Constant(1, 1, 1.0));
  q.set_inputs({{"y2", "y", ""}});
  const PerformanceResult s = generator_performance(fp, q, {1, 1});
  EXPECT_EQ(s.gamma_w, 0.0);
  EXPECT_EQ(s.beta, 0.0);
  EXPECT_TRUE(near(s.exact_d, 1.0, 1e-12));
}

TEST(Performance, UnstableGeneratorIsFlagged) {
  const FaultPlant fp = fault_plant(hand_plant());
  Matrix A(1, 1), B(1, 1), C(1, 1), D(1, 1);
  A << 0.5;
  B << 1;
  C << 1;
  D << 0;
  StateSpace q(A, B, C, D);
  q.set_inputs({{"y1", "y", ""}});
  const PerformanceResult r = generator_performance(fp, q, {1, 1});
  EXPECT_FALSE(r.stable);
  EXPECT_EQ(r.status, Status::solved_inaccurate);
  // L-inf of 2/((s-0.5)(s+1)) at DC: 4.
  EXPECT_TRUE(near(r.fault_gain[0], 4.0, 1e-10));
}

TEST(Performance, MisuseIsRejected) {
  const FaultPlant fp = fault_plant(hand_plant());
  EXPECT_THROW(generator_performance(fp, hand_generator(), {1}), std::invalid_argument);
  StateSpace q = StateSpace::gain(Matrix::Constant(1, 1, 1.0));
  q.set_inputs({{"z", "y", ""}});
  EXPECT_THROW(generator_performance(fp, q, {1, 1}), std::invalid_argument);
  const StateSpace qd = c2d(hand_generator(), 0.1);
  EXPECT_THROW(generator_performance(fp, qd, {1, 1}), std::invalid_argument);
  EXPECT_THROW(plant_in_domain_of(c2d(hand_plant(), 0.1), hand_generator()), std::invalid_argument);
  EXPECT_THROW(plant_in_domain_of(c2d(hand_plant(), 0.1), c2d(hand_generator(), 0.2)), std::invalid_argument);
}

// Tustin is a change of variable: the discretized exact generator stays exact against the
// plant discretized the same way, with the same H-inf norms (the same values on the circle);
// ZOH is not (c2d(Q) c2d(Gu) != c2d(Q Gu) when Q filters y): exact_u is O(ts).
TEST(Performance, DiscreteGeneratorOfAContinuousPlant) {
  const StateSpace plant = hand_plant();
  const FaultPlant fpc = fault_plant(plant);
  const PerformanceResult c = generator_performance(fpc, filtered_generator(), {1, 1});
  EXPECT_LT(c.exact_u, 1e-14);
  EXPECT_TRUE(near(c.gamma_w, 0.15, 1e-11));  // 0.3 / ((s+1)(s+2)) at DC
  EXPECT_TRUE(near(c.beta, 0.25, 1e-11));     // 0.5 / (s+2) at DC
  DiscretizeOptions tu;
  tu.method = Discretization::tustin;
  const StateSpace qt = c2d(filtered_generator(), 0.05, tu);
  const PerformanceResult t = generator_performance(fault_plant(plant_in_domain_of(plant, qt, tu)), qt, {1, 1});
  EXPECT_LT(t.exact_u, 1e-13);
  EXPECT_TRUE(near(t.gamma_w, c.gamma_w, 1e-10));
  EXPECT_TRUE(near(t.beta, c.beta, 1e-10));
  const StateSpace qz = c2d(filtered_generator(), 0.05);
  const PerformanceResult z = generator_performance(fault_plant(plant_in_domain_of(plant, qz)), qz, {1, 1});
  EXPECT_GT(z.exact_u, 1e-4);
  EXPECT_LT(z.exact_u, 0.05);
}

// The exact designs of the repository's plants: Ru, Rd at the rounding level relative to ||Q||
// and the plant's size, beta = 1 (the designs scale the weakest fault gain to 1).
TEST(Performance, ExactDesignsOfTheRepositoryPlantsAreExact) {
  for (const char* m : {"pendulum", "wheel_drive", "vehicle", "dc_motor", "winding"}) {
    const FaultPlant fp = fault_plant(Model::load(std::string(FDI_SOURCE_DIR "/designs/").append(m).append("/model.toml")).evaluate());
    DetectionOptions o;
    o.strong = false;
    const DetectionResult d = exact_fault_detection(fp, o);
    ASSERT_TRUE(usable(d.status)) << m << ": " << d.message;
    const PerformanceResult r = generator_performance(fp, d.generator.Q, d.generator.signature);
    ASSERT_TRUE(usable(r.status)) << m << ": " << r.message;
    EXPECT_TRUE(r.stable) << m;
    const double scale = r.q_norm * std::max(1.0, tol::scale_of(fp.plant.A(), fp.plant.B(), fp.plant.C(), fp.plant.D()));
    EXPECT_LT(r.exact_u, 1e-9 * scale) << m << " q_norm " << r.q_norm;
    EXPECT_LT(r.exact_d, 1e-9 * scale) << m;
    EXPECT_TRUE(near(r.beta, 1.0, 1e-8)) << m;
    // fault_gain agrees with the design's own internal form (the same H-inf norms).
    for (std::size_t j = 0; j < fp.faults.size(); ++j)
      EXPECT_TRUE(near(r.fault_gain[j], d.generator.fault_gain[j], 1e-7, 1e-9)) << m << " " << fp.faults[j];
  }
}

// A stiff generator: the f_r robust LMI filter `fdi select designs/vehicle/model.toml --include
// robust-lmi --budget 40 --polish 0 --tune-budget 0` selects (poles -16.1 and -1.19e11; its
// system matrix is 1e11), against the vehicle model (Ho & Ossmann 2014) at m = 1292.5, cF = 69300,
// cR = 48600, a corner of the box where it is not exact. The staircase cut the slow mode that
// carries Ru, and exact_u read 3.6e-10. The reference is independent of the project's realization
// code: max over frequencies of ||Q(jw) [Gu(jw); I]||_2 from plain Eigen solves of (jw I - A) \ B
// (an exact rational evaluation at w = 0 gives 0.02173 too).
CMatrix plain_response(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, double w) {
  const CMatrix M = Complex(0, w) * CMatrix::Identity(A.rows(), A.rows()) - A.cast<Complex>();
  return C.cast<Complex>() * M.partialPivLu().solve(B.cast<Complex>()) + D.cast<Complex>();
}

TEST(Performance, StiffGeneratorKeepsTheModeThatCarriesRu) {
  const double m = 1292.5, cF = 69300, cR = 48600, lF = 1.2, lR = 1.2, Jz = 1692, v = 10, rw = 0.27, bT = 0.75;
  const double mz = bT / (Jz * rw), ax = 1 / (m * rw);
  Matrix A(2, 2), Bu(2, 4), C(4, 2), Du = Matrix::Zero(4, 4);
  A << -(cF + cR) / (m * v), (cR * lR - cF * lF) / (m * v * v) - 1, (cR * lR - cF * lF) / Jz, -(cF * lF * lF + cR * lR * lR) / (Jz * v);
  Bu << cF / (m * v), cR / (m * v), 0, 0, cF * lF / Jz, -cR * lR / Jz, -mz, mz;
  C << 1, 0, 0, 1, -(cF + cR) / m, (cR * lR - cF * lF) / (m * v), 0, 0;
  Du.row(2) << cF / m, cR / m, 0, 0;
  Du.row(3) << 0, 0, ax, ax;
  Matrix B(2, 5), D = Matrix::Zero(4, 5);  // u, then the sensor fault f_r
  B << Bu, Matrix::Zero(2, 1);
  D << Du, Matrix::Zero(4, 1);
  D(1, 4) = 1.0;
  StateSpace plant(A, B, C, D);
  plant.set_inputs({{"deltaF", "u", ""}, {"deltaR", "u", ""}, {"MwL", "u", ""}, {"MwR", "u", ""}, {"f_r", "f", ""}});
  plant.set_outputs({{"beta_m", "y", ""}, {"r_m", "y", ""}, {"ay_m", "y", ""}, {"axbar_m", "y", ""}});

  Matrix Aq(2, 2), Bq(2, 8), Cq = Matrix::Zero(4, 2), Dq = Matrix::Zero(4, 8);
  Aq << -6164264450.221687, 19533889595.472267, 35709926433.84168, -113160908000.728;
  Bq << 3376390230.375099, -19559623820.04008, -27997882.022390947, -8.154047987275648e-05, 1501163041.4558551,
      1286711178.3907328, 2.5702278919702597e-07, 2.5702278919702597e-07, -19559616193.135098, 113309987777.66676,
      162193286.6694892, 0.00047236853135696887, -8696320857.598145, -7453989383.10844, -0.0016432015819217976,
      0.0016402236873190742;
  Cq.row(1) << -1.3913916019766514e-08, -1.000000000039636;
  Dq.row(1) << 9.620020402879688e-09, 1.0, -4.312245598155573e-11, 3.958666192070276e-15, 2.312097639862137e-09,
      1.981797977024689e-09, -1.2478065223231763e-17, -1.2478065223231763e-17;
  StateSpace Q(Aq, Bq, Cq, Dq);
  Q.set_inputs({{"beta_m", "y", ""}, {"r_m", "y", ""}, {"ay_m", "y", ""}, {"axbar_m", "y", ""},
                {"deltaF", "u", ""}, {"deltaR", "u", ""}, {"MwL", "u", ""}, {"MwR", "u", ""}});
  Q.set_outputs({{"r1", "r", ""}, {"r2", "r", ""}, {"r3", "r", ""}, {"r4", "r", ""}});

  double sampled = 0.0;
  Matrix lower = Matrix::Zero(4, 4);
  lower.setIdentity();
  for (int k = 0; k <= 400; ++k) {
    const double w = k == 0 ? 0.0 : std::pow(10.0, -3.0 + 7.0 * (k - 1) / 399.0);
    CMatrix M(8, 4);
    M << plain_response(A, Bu, C, Du, w), lower.cast<Complex>();
    const CMatrix R = plain_response(Aq, Bq, Cq, Dq, w) * M;
    sampled = std::max(sampled, Eigen::JacobiSVD<CMatrix>(R).singularValues()(0));
  }
  ASSERT_GT(sampled, 0.02);  // the map is not small: the filter is not exact at this point
  const PerformanceResult r = generator_performance(fault_plant(plant), Q, {1});
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_TRUE(r.stable);
  // A grid bounds the supremum from below; the certified norm must not be below it.
  EXPECT_GE(r.exact_u, sampled * (1 - 1e-6));
  EXPECT_LE(r.exact_u, sampled * (1 + 1e-3));
}

// ExactInternalForm::of (residual_generator.h) accepts a form whose mismatch with Q(l) G(l) is at
// the rounding level of the product, 1e3 eps ||Q(l)|| ||G(l)||, also when the block itself is zero:
// Ru of an exact generator. Before, that floor was multiplied by kCheck (2e-22 relative, below
// rounding), so a zero block was refused and the caller fell back on the series connection.
// The plant x' = -1.37 x + 0.83 u, y = 0.61 x and its observer-based generator
//     xq' = -1.37 xq + 0.83 u + L (y - 0.61 xq),  r = y - 0.61 xq   (L = 2.3),
// whose Ru is zero; its numbers round.
TEST(Performance, ExactInternalFormAcceptsAZeroBlockAtTheRoundingLevel) {
  Matrix A(1, 1), B(1, 1), C(1, 1), D = Matrix::Zero(1, 1);
  A << -1.37;
  B << 0.83;
  C << 0.61;
  StateSpace plant(A, B, C, D);
  plant.set_inputs({{"u", "u", ""}});
  plant.set_outputs({{"y", "y", ""}});
  const FaultPlant fp = fault_plant(plant);
  const double L = 2.3;
  Matrix Aq(1, 1), Bq(1, 2), Cq(1, 1), Dq(1, 2);
  Aq << -1.37 - 0.61 * L;
  Bq << L, 0.83;  // inputs [y, u]
  Cq << -0.61;
  Dq << 1.0, 0.0;
  StateSpace Q(Aq, Bq, Cq, Dq);
  Q.set_inputs({{"y", "y", ""}, {"u", "u", ""}});
  Q.set_outputs({{"r", "r", ""}});
  const ExactInternalForm xf(fp, fp.plant.input_indices("u"));
  const std::optional<StateSpace> R = xf.of(Q);
  ASSERT_TRUE(R.has_value());
  // Its defining property: R = Q [Gu; I] at points of the axis, here zero to the rounding level.
  const FrequencyResponse fr(*R);
  for (double w : {0.0, 0.5, 3.0, 40.0}) EXPECT_LT(fr.at_frequency(w).norm(), 1e-14) << w;
}

// The cancellation certificate (performance.h, cancellation_certificate) on an unstable plant
//     x' = A x + Bu u + Bw w,  y = x,  A = [1 0.4 0; 0 0.5 0.3; 0 0 -2] (modes 1, 0.5 unstable, -2),
// and its observer-based generator with L = A + diag(2, 3, 4), i.e. A - L C = -diag(2, 3, 4):
//     xq' = -diag(2, 3, 4) xq + L y + Bu u,  r = y - (1 + delta) xq.
// delta = 0 cancels both unstable modes exactly (Ru = 0, Rw = (sI + diag(2, 3, 4))^-1 Bw); delta != 0
// leaves Ru = -delta (sI - A)^-1 Bu, a pole at 1 and 0.5 with residue delta: not a rounding error.
FaultPlant cancellation_plant() {
  Matrix A(3, 3), B(3, 2);
  A << 1, 0.4, 0, 0, 0.5, 0.3, 0, 0, -2;
  B << 1, 0.2, -0.5, 1, 0.25, -0.7;  // u, w
  StateSpace p(A, B, Matrix::Identity(3, 3), Matrix::Zero(3, 2));
  p.set_inputs({{"u", "u", ""}, {"w", "w", ""}});
  p.set_outputs({{"y1", "y", ""}, {"y2", "y", ""}, {"y3", "y", ""}});
  return fault_plant(p);
}

StateSpace cancelling_observer(const FaultPlant& fp, double delta) {
  const Matrix& A = fp.plant.A();
  const Matrix L = A + Vector::LinSpaced(3, 2, 4).asDiagonal().toDenseMatrix();
  Matrix Bq(3, 4), Dq = Matrix::Zero(3, 4);
  Bq << L, fp.plant.B().col(0);  // inputs [y1 y2 y3 u]
  Dq.leftCols(3).setIdentity();
  StateSpace q(A - L, Bq, -(1.0 + delta) * Matrix::Identity(3, 3), Dq);
  q.set_inputs({{"y1", "y", ""}, {"y2", "y", ""}, {"y3", "y", ""}, {"u", "u", ""}});
  q.set_outputs(numbered_signals("r", 3, "r"));
  return generator_on_reads(fp, q);
}

TEST(Performance, CancellationCertificateAcceptsAnExactCancellation) {
  const FaultPlant fp = cancellation_plant();
  const StateSpace Q = cancelling_observer(fp, 0.0);
  for (const char* group : {"u", "w"}) {
    const StateSpace G = plant_to_reads(fp, fp.plant.input_indices(group));
    const CancellationCertificate c = cancellation_certificate(G, Q);
    ASSERT_TRUE(c.accepted) << group << ": " << c.why;
    EXPECT_EQ(c.unstable_modes, 2);
    EXPECT_LE(c.worst_mode, 1.0);
    EXPECT_LE(c.sylvester, 1.0);
    std::printf("  %s: worst mode %.3g, Sylvester %.3g times the rounding level\n", group, c.worst_mode, c.sylvester);
    EXPECT_EQ(c.form.order(), 1 + 3);  // the stable plant mode and Q's states
    EXPECT_TRUE(is_stable(c.form));
    // Its defining property: the form is Q(jw) G(jw) (evaluated apart) at points of the axis, and,
    // in closed form, Ru = 0 and Rw = (jw I + diag(2, 3, 4))^-1 Bw.
    const FrequencyResponse fq(Q), fg(G), fr(c.form);
    for (double w : {0.0, 0.3, 2.0, 17.0}) {
      const CMatrix qg = fq.at_frequency(w) * fg.at_frequency(w), r = fr.at_frequency(w);
      EXPECT_LE((r - qg).norm(), 1e-13 * fq.at_frequency(w).norm() * fg.at_frequency(w).norm()) << group << " " << w;
      CMatrix want = CMatrix::Zero(3, 1);
      if (std::string(group) == "w")
        for (Index i = 0; i < 3; ++i) want(i, 0) = fp.plant.B()(i, 1) / Complex(2.0 + i, w);
      EXPECT_LE((r - want).norm(), 1e-14) << group << " " << w;
    }
  }
  // Through the measures: stable, Ru zero at the rounding level.
  const PerformanceResult r = generator_performance(fp, Q, {});
  EXPECT_TRUE(r.stable) << r.message;
  EXPECT_LE(r.exact_u, 1e-13 * r.q_norm);
}

TEST(Performance, CancellationCertificateRefusesASmallButNonzeroResidue) {
  const FaultPlant fp = cancellation_plant();
  const StateSpace G = plant_to_reads(fp, fp.plant.input_indices("u"));
  // 1e-10: the threshold of the former rank-tolerance test; 1e-7: plainly a pole with a small residue.
  for (double delta : {1e-10, 1e-7}) {
    const CancellationCertificate c = cancellation_certificate(G, cancelling_observer(fp, delta));
    EXPECT_FALSE(c.accepted) << delta;
    EXPECT_GT(c.worst_mode, 10.0) << delta;
    EXPECT_LE(c.sylvester, 1.0) << delta;  // X is fine: it is H1 = C_Q X1 + D_Q C U1 that is not zero
    std::printf("  delta %.0e: worst mode %.3g times the rounding level\n", delta, c.worst_mode);
  }
  const PerformanceResult r = generator_performance(fp, cancelling_observer(fp, 1e-7), {});
  EXPECT_FALSE(r.stable);
  EXPECT_NE(r.message.find("Ru"), std::string::npos) << r.message;
  EXPECT_EQ(r.status, Status::solved_inaccurate);
}

// More unstable modes than rows of Z = [X1; C U1] (k = 3 > nq + p = 1 + 1): Z has a right nullspace,
// so `joint` is +inf (performance.h), and the verdict is the per-mode test's. The plant
//     x' = A x + b u,  y = x1 + x4,  A = [1 0 0 0; 0 2 0.5 0; 0 0 3 0; 0 0 0 -2],  b = [1 1 1 1]'
// has three unstable modes (1, 2, 3; 2 and 3 unobservable) and its transfer function is
// 1/(s - 1) + 1/(s + 2); the order-1 generator Q = 1 + c/(s + 1) cancels the mode at 1 for c = -2
// (Q = (s - 1)/(s + 1), R = Q G = 1/(s + 1) + (s - 1)/((s + 1)(s + 2))), and leaves it in R with
// residue 1e-7 / 2 for c = -2 (1 + 1e-7).
TEST(Performance, CancellationCertificateWithMoreUnstableModesThanRowsOfZ) {
  Matrix A = Matrix::Zero(4, 4);
  A.diagonal() << 1, 2, 3, -2;
  A(1, 2) = 0.5;
  Matrix C(1, 4);
  C << 1, 0, 0, 1;
  const StateSpace G(A, Matrix::Ones(4, 1), C, Matrix::Zero(1, 1));
  for (double delta : {0.0, 1e-7}) {
    const StateSpace Q(Matrix::Constant(1, 1, -1.0), Matrix::Ones(1, 1), Matrix::Constant(1, 1, -2.0 * (1.0 + delta)),
                       Matrix::Ones(1, 1));
    const CancellationCertificate c = cancellation_certificate(G, Q);
    EXPECT_EQ(c.unstable_modes, 3) << delta;
    EXPECT_LE(c.sylvester, 1.0) << delta;
    EXPECT_TRUE(std::isinf(c.joint) && c.joint > 0) << delta << ": joint " << c.joint;
    EXPECT_EQ(c.accepted, c.worst_mode <= 1.0 && c.sylvester <= 1.0) << delta << ": " << c.why;
    EXPECT_EQ(c.accepted, delta == 0.0) << delta << ": worst mode " << c.worst_mode << ", " << c.why;
    std::printf("  delta %.0e: worst mode %.3g, joint %g (times their rounding levels)\n", delta, c.worst_mode, c.joint);
    if (!c.accepted) {
      EXPECT_GT(c.worst_mode, 10.0) << delta;
      continue;
    }
    EXPECT_EQ(c.form.order(), 1 + 1);  // the stable plant mode and Q's state
    EXPECT_TRUE(is_stable(c.form));
    const FrequencyResponse fq(Q), fg(G), fr(c.form);
    for (double w : {0.0, 0.3, 2.0, 17.0}) {
      const CMatrix qg = fq.at_frequency(w) * fg.at_frequency(w), r = fr.at_frequency(w);
      EXPECT_LE((r - qg).norm(), 1e-13 * fq.at_frequency(w).norm() * fg.at_frequency(w).norm()) << w;
      const Complex s(0.0, w), want = 1.0 / (s + 1.0) + (s - 1.0) / ((s + 1.0) * (s + 2.0));
      EXPECT_LE(std::abs(r(0, 0) - want), 1e-14) << w;
    }
  }
}

// The certificate's verdict does not depend on the coordinates. A plant of order 100, y = x,
// x' = A x + Bu u + Bw w, A non-normal (test::matrix_with_eigenvalues: 6 unstable modes 0.3, 1.1,
// 0.2 +- 2i, 0.05 +- 0.7i and 94 stable ones in [-8, -0.1], upper-triangular coupling 0.05 under an
// orthogonal similarity), and its observer generator xq' = (A - L) xq + L y + Bu u,
// r = y - (1 + delta) xq with L = A + diag(2 .. 5) (A_Q = -diag(2 .. 5)): delta = 0 cancels the six
// modes exactly, delta = 1e-9 and 1e-7 leave them in Ru with residue delta (2 and 205 times the
// bound: the level grows with n + nq, performance.h). The same generators are
// measured against the plant in the coordinates z = V' x (A -> V' A V, B -> V' B, C = I -> V: the
// same transfer matrix, so the same cancellation) and with their own states rotated by W, for
// random orthogonal V, W: every verdict is the one of the original coordinates.
FaultPlant perf_cert_plant_in(const Matrix& A, const Matrix& B, const Matrix& V) {
  const Index n = A.rows();
  StateSpace p(V.transpose() * A * V, V.transpose() * B, V, Matrix::Zero(n, 2));
  p.set_inputs({{"u", "u", ""}, {"w", "w", ""}});
  p.set_outputs(numbered_signals("y", n, "y"));
  return fault_plant(p);
}

StateSpace perf_cert_observer(const FaultPlant& fp, const Matrix& A, const Matrix& B, double delta, const Matrix& W) {
  const Index n = A.rows();
  const Matrix L = A + Vector::LinSpaced(n, 2, 5).asDiagonal().toDenseMatrix();
  Matrix Bq(n, n + 1), Dq = Matrix::Zero(n, n + 1);
  Bq << L, B.col(0);  // inputs [y1 .. yn u]
  Dq.leftCols(n).setIdentity();
  StateSpace q(W.transpose() * (A - L) * W, W.transpose() * Bq, -(1.0 + delta) * W, Dq);
  Signals in = numbered_signals("y", n, "y");
  in.push_back({"u", "u", ""});
  q.set_inputs(in);
  q.set_outputs(numbered_signals("r", n, "r"));
  return generator_on_reads(fp, q);
}

TEST(Performance, CancellationCertificateVerdictIsInvariantUnderOrthogonalSimilarity) {
  const Index n = 100;
  test::Rng rng(1515);
  std::vector<Complex> eig{{0.3, 0.0}, {1.1, 0.0}, {0.2, 2.0}, {0.05, 0.7}};
  for (Index i = 0; i < n - 6; ++i) eig.push_back({-rng.uniform(0.1, 8.0), 0.0});
  const Matrix A = test::matrix_with_eigenvalues(rng, eig, 0.05), B = rng.normal(n, 2);
  const Matrix I = Matrix::Identity(n, n);
  for (double delta : {0.0, 1e-9, 1e-7}) {
    const FaultPlant fp0 = perf_cert_plant_in(A, B, I);
    const CancellationCertificate c0 =
        cancellation_certificate(plant_to_reads(fp0, fp0.plant.input_indices("u")), perf_cert_observer(fp0, A, B, delta, I));
    EXPECT_EQ(c0.unstable_modes, 6);
    EXPECT_EQ(c0.accepted, delta == 0.0) << delta << ": " << c0.why;
    std::printf("  delta %.0e, original coordinates: worst mode %.3g, joint %.3g, Sylvester %.3g (times their rounding levels)\n",
                delta, c0.worst_mode, c0.joint, c0.sylvester);
    for (int k = 0; k < 4; ++k) {
      const Matrix V = rng.orthogonal(n), W = k % 2 == 0 ? I : rng.orthogonal(n);
      const FaultPlant fp = perf_cert_plant_in(A, B, V);
      const StateSpace G = plant_to_reads(fp, fp.plant.input_indices("u"));
      const CancellationCertificate c = cancellation_certificate(G, perf_cert_observer(fp, A, B, delta, W));
      EXPECT_EQ(c.unstable_modes, 6) << k;
      EXPECT_EQ(c.accepted, c0.accepted) << "delta " << delta << ", similarity " << k << ": " << c.why;
      EXPECT_LE(c.sylvester, 1.0) << k;
      // The worst mode and the joint perturbation are the same numbers in every coordinate system (to the rounding).
      EXPECT_NEAR(c.worst_mode, c0.worst_mode, 1e-3 * c0.worst_mode + 1e-4) << k;
      EXPECT_NEAR(c.joint, c0.joint, 1e-3 * c0.joint + 1e-4) << k;
      EXPECT_EQ(c.joint <= 1.0, delta == 0.0) << k;
      std::printf("  delta %.0e, similarity %d%s: worst mode %.3g, joint %.3g, Sylvester %.3g\n", delta, k, k % 2 ? " (and W)" : "",
                  c.worst_mode, c.joint, c.sylvester);
    }
  }
}

}  // namespace
}  // namespace fdi

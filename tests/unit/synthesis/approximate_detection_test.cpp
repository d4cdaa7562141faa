// Approximate fault detection (approximate_detection.h), certified by its defining properties
// with plain Eigen on frequency samples of the model, not with the synthesis code:
//  - Q [Gu Gd; I 0] = 0 relative to ||Q|| (exact decoupling), Q stable;
//  - Rw(jw) Rw(jw)^H = I at sampled frequencies (co-inner), with Rw = Q [Gw; 0] from the
//    frequency responses of Q and of the plant (C (jwI - A)^-1 B + D by a dense LU solve);
//  - optimality: gap = gap* = min_j sup_w sqrt(Gf~_j^H (Gw~ Gw~^H)^-1 Gf~_j), where at each
//    frequency Gf~, Gw~ come from an orthonormal basis of the left nullspace of [Gu Gd; I 0](jw)
//    (SVD; the value does not depend on the basis, so no nullspace code of the project is used),
//    the supremum over a log grid refined by golden-section search; and no rdim < full beats it.
// Seeded random plants with known structure (stable poles placed, generic Dw so that Gw~ has full
// row rank at infinity: the standard case).
#include "fdi/synthesis/approximate_detection.h"

#include "fdi/synthesis/approximate_isolation.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>

#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/model/model_file.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

using test::near;

// G(lambda) of a standard system, by a dense complex LU solve.
CMatrix response(const StateSpace& s, Complex lambda) {
  const Index n = s.order();
  CMatrix G = s.D().cast<Complex>();
  if (n == 0) return G;
  const CMatrix M = lambda * CMatrix::Identity(n, n) - s.A().cast<Complex>();
  return G + s.C().cast<Complex>() * M.partialPivLu().solve(s.B().cast<Complex>());
}

Complex point(const StateSpace& s, double w) { return s.is_discrete() ? std::exp(Complex(0.0, w * s.ts())) : Complex(0.0, w); }

// Columns of the plant by group.
CMatrix columns(const CMatrix& G, const std::vector<Index>& cols) {
  CMatrix out(G.rows(), static_cast<Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k) out.col(static_cast<Index>(k)) = G.col(cols[k]);
  return out;
}

// The pointwise optimal gap value of fault column j at frequency w (the formula).
struct Bound {
  const StateSpace& plant;
  std::vector<Index> dec, wc, fc;
  double value(double w, std::size_t j) const {
    const CMatrix G = response(plant, point(plant, w));
    const Index ny = plant.num_outputs(), nu = static_cast<Index>(plant.input_indices("u").size());
    const std::vector<Index> uc = plant.input_indices("u");
    // [Gu Gd; I 0], [Gw; 0], [Gf; 0]
    auto stack = [&](const std::vector<Index>& cols, bool identity_on_u) {
      CMatrix M = CMatrix::Zero(ny + nu, static_cast<Index>(cols.size()));
      M.topRows(ny) = columns(G, cols);
      if (identity_on_u)
        for (std::size_t k = 0; k < cols.size(); ++k)
          for (Index a = 0; a < nu; ++a)
            if (uc[static_cast<std::size_t>(a)] == cols[k]) M(ny + a, static_cast<Index>(k)) = 1.0;
      return M;
    };
    const CMatrix G1 = stack(dec, true), Gw = stack(wc, false), Gf = stack(fc, false);
    Eigen::JacobiSVD<CMatrix> svd(G1, Eigen::ComputeFullU);
    Index r = 0;
    const double s0 = svd.singularValues().size() ? svd.singularValues()(0) : 0.0;
    for (Index k = 0; k < svd.singularValues().size(); ++k)
      if (svd.singularValues()(k) > 1e-10 * std::max(1.0, s0)) ++r;
    const CMatrix N = svd.matrixU().rightCols(G1.rows() - r).adjoint();
    const CMatrix Nw = N * Gw, nf = N * Gf.col(static_cast<Index>(j));
    // ||Nw^+ nf|| (= sqrt(nf^H (Nw Nw^H)^-1 nf) for Nw of full row rank); infinite when nf leaves
    // the range of Nw (a lower-rank Gw~: that fault is seen by a noise-free row).
    const Eigen::JacobiSVD<CMatrix> sw(Nw, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const auto& sv = sw.singularValues();
    Index rw = 0;
    for (Index k = 0; k < sv.size(); ++k)
      if (sv(k) > 1e-10 * std::max(1.0, sv.size() ? sv(0) : 0.0)) ++rw;
    const CMatrix U1 = sw.matrixU().leftCols(rw);
    const CMatrix outside = nf - U1 * (U1.adjoint() * nf);
    if (outside.norm() > 1e-8 * std::max(1.0, nf.norm())) return std::numeric_limits<double>::infinity();
    const CMatrix x = sw.matrixV().leftCols(rw) * (sv.head(rw).cwiseInverse().asDiagonal() * (U1.adjoint() * nf));
    return x.norm();
  }
  // sup over w: a log grid (continuous: 1e-4 .. 1e5, plus 0 and 1e8; discrete: [0, pi/ts]), then
  // golden-section search around the best grid point.
  double sup(std::size_t j) const {
    std::vector<double> grid{0.0};
    if (plant.is_discrete()) {
      for (int k = 1; k <= 2000; ++k) grid.push_back(M_PI / plant.ts() * k / 2000.0);
    } else {
      for (int k = 0; k <= 2000; ++k) grid.push_back(std::pow(10.0, -4.0 + 9.0 * k / 2000.0));
      grid.push_back(1e8);
    }
    std::size_t best = 0;
    double vbest = -1;
    for (std::size_t k = 0; k < grid.size(); ++k) {
      const double v = value(grid[k], j);
      if (v > vbest) {
        vbest = v;
        best = k;
      }
    }
    double a = grid[best > 0 ? best - 1 : 0], b = grid[std::min(best + 1, grid.size() - 1)];
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 200 && b - a > 1e-14 * std::max(1.0, b); ++it) {
      const double c = b - g * (b - a), d = a + g * (b - a);
      if (value(c, j) > value(d, j)) b = d; else a = c;
    }
    return std::max(vbest, value(0.5 * (a + b), j));
  }
};

double gap_star(const FaultPlant& fp) {
  const StateSpace& P = fp.plant;
  Bound b{P, P.input_indices("u"), P.input_indices("w"), P.input_indices("f")};
  for (Index j : P.input_indices("d")) b.dec.push_back(j);
  double g = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < b.fc.size(); ++j) g = std::min(g, b.sup(j));
  return g;
}

// A seeded random plant: n stable poles, ny outputs, nu controls, nd disturbances, nw noises
// (with a generic feedthrough so that Gw~ has full row rank at infinity), nf faults.
StateSpace random_plant(std::uint64_t seed, Index n, Index ny, Index nu, Index nd, Index nw, Index nf, bool discrete) {
  test::Rng rng(seed);
  const Matrix A = test::matrix_with_eigenvalues(rng, test::stable_eigenvalues(rng, n, discrete));
  const Index m = nu + nd + nw + nf;
  Matrix B = rng.normal(n, m), C = rng.normal(ny, n), D = Matrix::Zero(ny, m);
  D.middleCols(nu + nd, nw) = rng.normal(ny, nw);
  D.rightCols(nf) = 0.5 * rng.normal(ny, nf);
  StateSpace p(A, B, C, D, discrete ? 0.1 : 0.0);
  Signals in;
  for (Index k = 0; k < nu; ++k) in.push_back({"u" + std::to_string(k + 1), "u", ""});
  for (Index k = 0; k < nd; ++k) in.push_back({"d" + std::to_string(k + 1), "d", ""});
  for (Index k = 0; k < nw; ++k) in.push_back({"w" + std::to_string(k + 1), "w", ""});
  for (Index k = 0; k < nf; ++k) in.push_back({"f" + std::to_string(k + 1), "f", ""});
  p.set_inputs(in);
  p.set_outputs(numbered_signals("y", ny, "y"));
  return p;
}

// The certificates of a design, computed with plain Eigen from the model and Q.
void certify(const FaultPlant& fp, const ApproximateResult& r, bool coinner) {
  const StateSpace& Q = r.generator.Q;
  ASSERT_TRUE(is_stable(Q));
  const StateSpace& P = fp.plant;
  const Index ny = P.num_outputs();
  const std::vector<Index> uc = P.input_indices("u"), dc = P.input_indices("d"), wc = P.input_indices("w");
  double worst_exact = 0, worst_coinner = 0;
  for (double w : {0.0, 0.013, 0.1, 0.37, 1.0, 2.9, 7.0, 30.0, 1e3}) {
    if (P.is_discrete() && w * P.ts() > M_PI) continue;
    const CMatrix G = response(P, point(P, w)), Qw = response(Q, point(P, w));
    const Index nu = static_cast<Index>(uc.size());
    CMatrix G1 = CMatrix::Zero(ny + nu, nu + static_cast<Index>(dc.size()));
    G1.topLeftCorner(ny, nu) = columns(G, uc);
    G1.topRightCorner(ny, static_cast<Index>(dc.size())) = columns(G, dc);
    G1.bottomLeftCorner(nu, nu) = CMatrix::Identity(nu, nu);
    worst_exact = std::max(worst_exact, (Qw * G1).norm() / (Qw.norm() * std::max(1.0, G1.norm())));
    const CMatrix Rw = Qw.leftCols(ny) * columns(G, wc);
    worst_coinner = std::max(worst_coinner, (Rw * Rw.adjoint() - CMatrix::Identity(Rw.rows(), Rw.rows())).norm());
  }
  EXPECT_LT(worst_exact, 1e-10);
  if (coinner) {
    EXPECT_LT(worst_coinner, 1e-10);
    EXPECT_TRUE(near(r.performance.gamma_w, 1.0, 1e-9));
  }
  EXPECT_LT(r.performance.exact_u, 1e-9 * std::max(1.0, r.performance.q_norm));
  EXPECT_LT(r.performance.exact_d, 1e-9 * std::max(1.0, r.performance.q_norm));
}

TEST(ApproximateDetection, RandomPlantsReachTheOptimalGap) {
  struct Case {
    std::uint64_t seed;
    Index n, ny, nu, nd, nw, nf;
    bool discrete;
  };
  for (const Case& c : {Case{11, 3, 3, 1, 1, 2, 2, false}, Case{12, 4, 3, 1, 0, 3, 2, false},
                        Case{13, 5, 4, 1, 1, 3, 3, false}, Case{14, 4, 3, 1, 1, 2, 2, true},
                        Case{15, 6, 4, 2, 1, 4, 2, false}}) {
    SCOPED_TRACE("seed " + std::to_string(c.seed));
    const FaultPlant fp = fault_plant(random_plant(c.seed, c.n, c.ny, c.nu, c.nd, c.nw, c.nf, c.discrete));
    const ApproximateResult r = approximate_fault_detection(fp);
    ASSERT_EQ(r.status, Status::solved) << r.message;
    EXPECT_EQ(r.kind, "standard");
    certify(fp, r, true);
    const double gs = gap_star(fp);
    EXPECT_TRUE(near(r.performance.gap, gs, 1e-6)) << "gap " << r.performance.gap << " gap* " << gs;
    EXPECT_TRUE(near(r.gap_bound, gs, 1e-6));
    std::printf("  seed %lu: order %ld, rows %ld, gap %.12g, gap* (samples) %.12g, rel. diff %.2e, gamma_w %.12g, coinner %.1e\n",
                static_cast<unsigned long>(c.seed), static_cast<long>(r.generator.Q.order()), static_cast<long>(r.basis_rows),
                r.performance.gap, gs, std::abs(r.performance.gap - gs) / gs, r.performance.gamma_w, r.coinner_error);
    // No design of a smaller dimension exceeds it.
    for (Index k = 1; k < r.basis_rows; ++k) {
      ApproximateOptions o;
      o.rdim = k;
      const ApproximateResult rk = approximate_fault_detection(fp, o);
      ASSERT_TRUE(usable(rk.status)) << rk.message;
      EXPECT_EQ(rk.rdim, k);
      certify(fp, rk, true);
      EXPECT_LE(rk.performance.gap, gs * (1 + 1e-6));
      std::printf("    rdim %ld: gap %.6g\n", static_cast<long>(k), rk.performance.gap);
    }
  }
}

// When w can be decoupled exactly while the faults stay visible, the noise-free generator is
// returned: Rw = 0, gap = gap_bound = inf.
TEST(ApproximateDetection, NoiseFreeWhenTheNoiseCanBeDecoupled) {
  // ny = 4 outputs, one noise input: the nullspace has rows that do not see w.
  const FaultPlant fp = fault_plant(random_plant(21, 3, 4, 1, 0, 1, 2, false));
  const ApproximateResult r = approximate_fault_detection(fp);
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_EQ(r.kind, "noise_free");
  EXPECT_TRUE(std::isinf(r.gap_bound));
  EXPECT_LT(r.performance.gamma_w, 1e-9 * std::max(1.0, r.performance.q_norm));
  certify(fp, r, false);
}

// Non-standard case: the noise has no feedthrough (Gw~ strictly proper: it loses rank at
// infinity, while the faults with a feedthrough do not), so gap* is infinite and not attained. The
// regularized factorization gives a stable exact generator flagged suboptimal, with a finite gap
// that grows as the regularization shrinks.
TEST(ApproximateDetection, NonStandardCaseIsRegularized) {
  StateSpace p = random_plant(41, 4, 3, 1, 1, 2, 2, false);
  Matrix D = p.D();
  D.middleCols(2, 2).setZero();
  p = p.with_matrices(p.A(), p.E(), p.B(), p.C(), D);
  const FaultPlant fp = fault_plant(p);
  double last_gap = 0.0;
  for (double eps : {1e-2, 1e-3, 1e-4}) {
    ApproximateOptions o;
    o.regularization = eps;
    const ApproximateResult r = approximate_fault_detection(fp, o);
    ASSERT_TRUE(usable(r.status)) << r.message;
    EXPECT_EQ(r.kind, "regularized");
    EXPECT_TRUE(r.suboptimal);
    // Both fault columns have a feedthrough outside the range of Dw = 0: the bound is unbounded.
    EXPECT_TRUE(std::isinf(r.gap_bound));
    certify(fp, r, false);
    EXPECT_TRUE(std::isfinite(r.performance.gap));
    EXPECT_GT(r.performance.gap, last_gap);
    std::printf("  eps %.0e: gap %.6g, gamma_w %.6g\n", eps, r.performance.gap, r.performance.gamma_w);
    last_gap = r.performance.gap;
  }
}

TEST(ApproximateDetection, MisuseAndNoSolution) {
  // No w group.
  const FaultPlant no_w = fault_plant(random_plant(31, 3, 3, 1, 0, 0, 2, false));
  EXPECT_THROW(approximate_fault_detection(no_w), std::invalid_argument);
  // A fault entering exactly like the disturbance cannot be detected.
  StateSpace p = random_plant(32, 3, 3, 1, 1, 2, 2, false);
  Matrix B = p.B(), D = p.D();
  B.col(5) = B.col(1);
  D.col(5) = D.col(1);
  p = p.with_matrices(p.A(), p.E(), B, p.C(), D);
  const ApproximateResult r = approximate_fault_detection(fault_plant(p));
  EXPECT_EQ(r.status, Status::no_solution);
  ASSERT_EQ(r.undetectable.size(), 1u);
  EXPECT_EQ(r.undetectable[0], "f2");
}

// AFDI (approximate_isolation.h): one filter per row of a structure matrix. A row whose off-row
// faults can be decoupled reaches the gap* of its own problem (u, d and the off-row faults in the
// decoupled group of the formula) with [Ru Rd Rf_off] = 0; a row where they cannot (more faults
// than the outputs allow) attenuates them with w: its gap_combined reaches the gap* of the problem
// with the off-row faults in the noise group, and the row is flagged suboptimal.
TEST(ApproximateIsolation, RowsDecoupleOrAttenuateTheOtherFaults) {
  // 4 outputs, 1 control, 1 disturbance, 3 noises, 3 faults: rank [Gu Gd; I 0] = 2, nullspace
  // rows 3; decoupling one more fault leaves 2 rows, two more leave 1.
  const FaultPlant fp = fault_plant(random_plant(51, 4, 4, 1, 1, 3, 3, false));
  const std::vector<std::vector<int>> S = {{1, 1, 0}, {0, 1, 1}, {1, 0, 1}};
  const ApproximateIsolationBank bank = approximate_isolation_bank(fp, S);
  ASSERT_EQ(bank.rows.size(), 3u);
  ASSERT_EQ(bank.status, Status::solved) << bank.message;
  const StateSpace& P = fp.plant;
  const std::vector<Index> fc = P.input_indices("f");
  for (std::size_t i = 0; i < S.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i + 1));
    const ApproximateIsolationRow& row = bank.rows[i];
    EXPECT_EQ(row.others, "decoupled");
    EXPECT_EQ(row.result.generator.signature, S[i]);
    certify(fp, row.result, true);
    Bound b{P, P.input_indices("u"), P.input_indices("w"), {}};
    for (Index j : P.input_indices("d")) b.dec.push_back(j);
    for (std::size_t j = 0; j < S[i].size(); ++j) (S[i][j] ? b.fc : b.dec).push_back(fc[j]);
    double gs = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < b.fc.size(); ++j) gs = std::min(gs, b.sup(j));
    EXPECT_TRUE(near(row.result.performance.gap, gs, 1e-6)) << row.result.performance.gap << " vs " << gs;
    EXPECT_LT(row.gamma_other, 1e-9 * std::max(1.0, row.result.performance.q_norm));
    std::printf("  row %zu: gap %.12g, gap* %.12g, order %ld\n", i + 1, row.result.performance.gap, gs,
                static_cast<long>(row.result.generator.order()));
  }
  // Attenuated rows (forced): the off-row faults join w.
  ApproximateIsolationOptions o;
  o.attenuate_other = true;
  const ApproximateIsolationBank att = approximate_isolation_bank(fp, S, o);
  ASSERT_EQ(att.status, Status::solved_inaccurate) << att.message;
  for (std::size_t i = 0; i < S.size(); ++i) {
    SCOPED_TRACE("attenuated row " + std::to_string(i + 1));
    const ApproximateIsolationRow& row = att.rows[i];
    EXPECT_EQ(row.others, "attenuated");
    EXPECT_TRUE(row.result.suboptimal);
    EXPECT_EQ(row.result.generator.signature, S[i]);
    certify(fp, row.result, false);
    Bound b{P, P.input_indices("u"), P.input_indices("w"), {}};
    for (Index j : P.input_indices("d")) b.dec.push_back(j);
    for (std::size_t j = 0; j < S[i].size(); ++j) (S[i][j] ? b.fc : b.wc).push_back(fc[j]);
    double gs = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < b.fc.size(); ++j) gs = std::min(gs, b.sup(j));
    EXPECT_TRUE(near(row.gap_combined, gs, 1e-6)) << row.gap_combined << " vs " << gs;
    EXPECT_GT(row.gamma_other, 0.0);
    // Measured against the plant: gamma_w over w alone is at most the combined gamma (= 1).
    EXPECT_LE(row.result.performance.gamma_w, 1.0 + 1e-9);
    EXPECT_GE(row.result.performance.gap, row.gap_combined * (1 - 1e-9));
  }
}

// A row whose off-row faults cannot be decoupled (no nullspace left) falls back to attenuation.
TEST(ApproximateIsolation, NoDecouplingFallsBackToAttenuation) {
  // 3 outputs, 1 control, 1 disturbance: nullspace rows 2; a row detecting f1 while decoupling
  // f2, f3 has none left.
  const FaultPlant fp = fault_plant(random_plant(52, 4, 3, 1, 1, 2, 3, false));
  const ApproximateIsolationBank bank = approximate_isolation_bank(fp, {{1, 0, 0}, {1, 1, 0}});
  ASSERT_EQ(bank.rows.size(), 2u);
  EXPECT_EQ(bank.rows[0].others, "attenuated");
  EXPECT_FALSE(bank.rows[0].decoupling_failure.empty());
  EXPECT_EQ(bank.rows[0].result.status, Status::solved_inaccurate);
  certify(fp, bank.rows[0].result, false);
  EXPECT_EQ(bank.rows[1].others, "decoupled");
  EXPECT_EQ(bank.rows[1].result.status, Status::solved) << bank.rows[1].result.message;
  EXPECT_THROW(approximate_isolation_bank(fp, {{0, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(approximate_isolation_bank(fp, {{1, 0}}), std::invalid_argument);
}

// Varga 2017, Example 5.11 (AFDIP, structure matrix I): Gu = [(s+1)/(s+2); (s+2)/(s+3)],
// Gw = [1/(s+2); 0], Gf = [(s+1)/(s+2) 0; 0 1], realized by hand (one state per first-order
// entry). Published by FaultDetectionTools.jl (A. Varga, Examples/Ex5_11c.jl, afdisyn with
// smarg = sdeg = -3): fdif2ngap(R, SFDI) = info.gap = [3, Inf]. Row 2 (f2, f1 decoupled) is
// noise-free: gap Inf as published. Row 1 (f1, f2 decoupled) leaves r = q (y1 - Gu1 u) with
// Rw = q/(s+2) strictly proper: the non-standard case, whose supremum is infinite; the published 3
// is afdisyn's choice q = (s+2)/(s+3) (its sdeg = -3). Ours is the regularized design: suboptimal,
// exact, stable, and its gap is not below the published one.
// The plant of Varga 2017, Examples 5.6 and 5.11 (the same Gu, Gw, Gf), realized by hand.
FaultPlant varga_example_plant() {
  Matrix A = Matrix::Zero(4, 4), B = Matrix::Zero(4, 4), C(2, 4), D(2, 4);
  A.diagonal() << -2, -3, -2, -2;
  B(0, 0) = B(1, 0) = 1;  // u
  B(2, 1) = 1;            // w
  B(3, 2) = 1;            // f1
  C << -1, 0, 1, -1, 0, -1, 0, 0;
  D << 1, 0, 1, 0, 1, 0, 0, 1;
  StateSpace p(A, B, C, D);
  p.set_inputs({{"u", "u", ""}, {"w", "w", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  p.set_outputs(numbered_signals("y", 2, "y"));
  return fault_plant(p);
}

// A hand-made generator on the reads [y1, y2, u] of varga_example_plant().
StateSpace varga_generator(const FaultPlant& fp, Matrix A, Matrix B, Matrix C, Matrix D) {
  StateSpace q(std::move(A), std::move(B), std::move(C), std::move(D));
  Signals in;
  for (const std::string& r : fp.reads) in.push_back({r, r == "u" ? "u" : "y", ""});
  q.set_inputs(std::move(in));
  q.set_outputs(numbered_signals("r", q.num_outputs(), "r"));
  return q;
}

TEST(ApproximateIsolation, VargaExample5_11) {
  const FaultPlant fp = varga_example_plant();
  const double published_gap[2] = {3.0, std::numeric_limits<double>::infinity()};
  const ApproximateIsolationBank bank = approximate_isolation_bank(fp, {{1, 0}, {0, 1}});
  ASSERT_EQ(bank.rows.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE("row " + std::to_string(i + 1));
    const ApproximateIsolationRow& row = bank.rows[static_cast<std::size_t>(i)];
    ASSERT_TRUE(usable(row.result.status)) << row.result.message;
    EXPECT_EQ(row.others, "decoupled");
    certify(fp, row.result, false);
    EXPECT_LT(row.gamma_other, 1e-9 * std::max(1.0, row.result.performance.q_norm));
    std::printf("  row %d: kind %s, gap %.6g (published %g), beta %.6g, gamma_w %.6g\n", i + 1, row.result.kind.c_str(),
                row.result.performance.gap, published_gap[i], row.result.performance.beta, row.result.performance.gamma_w);
  }
  EXPECT_EQ(bank.rows[1].result.kind, "noise_free");
  EXPECT_TRUE(std::isinf(bank.rows[1].result.performance.gap));
  EXPECT_EQ(bank.rows[0].result.kind, "regularized");
  EXPECT_TRUE(bank.rows[0].result.suboptimal);
  EXPECT_TRUE(std::isfinite(bank.rows[0].result.performance.gap));
  EXPECT_GE(bank.rows[0].result.performance.gap, published_gap[0]);
}

// Example 5.11 row 1 with afdisyn's own filter (the review of the test above: the published 3 is
// that of a particular q, not of ours): r = q (y1 - Gu1 u) with q = (s+2)/(s+3), i.e.
// Q = [(s+2)/(s+3), 0, -(s+1)/(s+3)] = (A, B, C, D) = (-3, [-1 0 2], 1, [1 0 -1]). Then
// Rw = 1/(s+3) (gamma_w = 1/3), Rf1 = (s+1)/(s+3) (beta = 1, at infinity), Rf2 = 0: the
// performance measures give gap = 3, the published figure (FaultDetectionTools.jl, Examples/Ex5_11c.jl:
// fdif2ngap(R, SFDI) = [3, Inf]), to the certified H-inf norm's accuracy.
TEST(ApproximateIsolation, VargaExample5_11PublishedFilterHasGap3) {
  const FaultPlant fp = varga_example_plant();
  Matrix A(1, 1), B(1, 3), C(1, 1), D(1, 3);
  A << -3;
  B << -1, 0, 2;
  C << 1;
  D << 1, 0, -1;
  const StateSpace q = varga_generator(fp, A, B, C, D);
  const PerformanceResult p = generator_performance(fp, q, {1, 0});
  ASSERT_TRUE(p.stable);
  EXPECT_LT(p.exact_u, 1e-12);
  EXPECT_LT(p.hinf_max_off, 1e-12);  // f2 decoupled
  EXPECT_TRUE(near(p.gamma_w, 1.0 / 3.0, 1e-10)) << p.gamma_w;
  EXPECT_TRUE(near(p.beta, 1.0, 1e-10)) << p.beta;
  EXPECT_TRUE(near(p.gap, 3.0, 1e-8)) << p.gap;
}

// Varga 2017, Example 5.6 (AFDP, both faults detected, w attenuated): with h = [1 1], Rw = 1/(s+2)
// is strictly proper (the non-standard case); the book's filter, after the co-outer factor and the
// coprime factorization with stability degree -3 normalized to ||M||_inf = 1, is
// Q = 3 (s+2)/(s+3) [1, 1, -(Gu1 + Gu2)], with Rf = [3 (s+1)/(s+3), 3 (s+2)/(s+3)], Rw = 3/(s+3):
// gap = 3, the published figure (FaultDetectionTools.jl, Examples/Ex5_6.jl and Ex5_6c.jl: "the
// achieved gap of 3"). Realized here (order 2: poles -3, -3) and measured: gap 3 to 1e-8; our own
// design of the problem is the regularized one (status solved_inaccurate, suboptimal), exact and
// stable, with a gap not below the published one; with gamma_level 1 (afdsyn's default gamma) its
// gamma_w is 1 and its gap the same.
TEST(ApproximateDetection, VargaExample5_6) {
  const FaultPlant fp = varga_example_plant();
  // -3 (s+2)/(s+3) (Gu1 + Gu2) = -3 (s+1)/(s+3) - 3 (s+2)^2/(s+3)^2 = -6 + 12/(s+3) - 3/(s+3)^2 and
  // 3 (s+2)/(s+3) = 3 - 3/(s+3): states x1 = (y1 + y2)/(s+3), x3 = u/(s+3), x2 = x3/(s+3).
  Matrix A(3, 3), B(3, 3), C(1, 3), D(1, 3);
  A << -3, 0, 0, 0, -3, 1, 0, 0, -3;
  B << 1, 1, 0, 0, 0, 0, 0, 0, 1;
  C << -3, -3, 12;
  D << 3, 3, -6;
  const StateSpace q = minimal_realization(varga_generator(fp, A, B, C, D)).system;
  EXPECT_EQ(q.order(), 2);
  const PerformanceResult p = generator_performance(fp, q, {1, 1});
  ASSERT_TRUE(p.stable);
  EXPECT_LT(p.exact_u, 1e-12 * p.q_norm);
  EXPECT_TRUE(near(p.gamma_w, 1.0, 1e-10)) << p.gamma_w;
  EXPECT_TRUE(near(p.fault_gain[0], 3.0, 1e-10)) << p.fault_gain[0];
  EXPECT_TRUE(near(p.fault_gain[1], 3.0, 1e-10)) << p.fault_gain[1];
  EXPECT_TRUE(near(p.gap, 3.0, 1e-8)) << p.gap;

  ApproximateOptions o;
  const ApproximateResult r = approximate_fault_detection(fp, o);
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_EQ(r.kind, "regularized");
  EXPECT_TRUE(r.suboptimal);
  certify(fp, r, false);
  EXPECT_GE(r.performance.gap, 3.0);
  o.gamma_level = 1.0;
  const ApproximateResult g = approximate_fault_detection(fp, o);
  ASSERT_TRUE(usable(g.status)) << g.message;
  EXPECT_TRUE(near(g.performance.gamma_w, 1.0, 1e-10));
  EXPECT_TRUE(near(g.performance.gap, r.performance.gap, 1e-8));
  // Rw = 1/(s+2) loses rank at infinity while Rf = [(s+1)/(s+2), 1] does not: the supremum of the
  // pointwise bound is infinite (the optimum is approached, not attained), reported as the bound.
  EXPECT_TRUE(std::isinf(r.gap_bound));
  EXPECT_TRUE(std::isinf(g.gap_bound));
  std::printf("  Example 5.6: published filter gap %.10g; ours (regularized) gap %.6g, with gamma_level 1: beta %.6g, "
              "gamma_w %.6g\n", p.gap, r.performance.gap, g.performance.beta, g.performance.gamma_w);
}

// A seeded plant whose noise map Gw~ has normal rank 2 below the 3 rows of N (3 outputs, one
// control, two noises): f1 enters through a stable 2-state filter v(s) into the noise channels
// (Gf1 = Gw v, inside the range of Gw: no noise-free row sees it), f2 is generic. Step 2b gives one
// noise-free row that detects f2 and two rows, co-inner in Rw, whose gap for f1 is the bound
// sup_w ||Gw~^+ Gf~_1||, computed here from SVDs of frequency samples of the model.
StateSpace lower_rank_plant(std::uint64_t seed) {
  const StateSpace b = random_plant(seed, 3, 3, 1, 0, 2, 2, false);  // inputs u1 w1 w2 f1 f2
  const Matrix Bu = b.B().col(0), Bw = b.B().middleCols(1, 2), Bf2 = b.B().col(4);
  const Matrix Dw = b.D().middleCols(1, 2), Df2 = b.D().col(4);
  Matrix Av(2, 2), bv(2, 1), Cv(2, 2), dv(2, 1);
  Av << -0.5, 1.0, 0.0, -2.0;
  bv << 1.0, 1.0;
  Cv << 1.0, 0.0, 0.0, 2.0;
  dv << 0.3, -0.2;
  Matrix A = Matrix::Zero(5, 5), B = Matrix::Zero(5, 5), C(3, 5), D = Matrix::Zero(3, 5);
  A.topLeftCorner(3, 3) = b.A();
  A.topRightCorner(3, 2) = Bw * Cv;
  A.bottomRightCorner(2, 2) = Av;
  B.block(0, 0, 3, 1) = Bu;
  B.block(0, 1, 3, 2) = Bw;
  B.block(0, 3, 3, 1) = Bw * dv;
  B.block(3, 3, 2, 1) = bv;
  B.block(0, 4, 3, 1) = Bf2;
  C << b.C(), Dw * Cv;
  D.middleCols(1, 2) = Dw;
  D.col(3) = Dw * dv;
  D.col(4) = Df2;
  StateSpace p(A, B, C, D);
  p.set_inputs(b.inputs());
  p.set_outputs(b.outputs());
  return p;
}

TEST(ApproximateDetection, LowerRankNoiseGivesNoiseFreeRowsAndTheOptimalRest) {
  for (std::uint64_t seed : {51u, 52u, 53u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FaultPlant fp = fault_plant(lower_rank_plant(seed));
    const ApproximateResult r = approximate_fault_detection(fp);
    ASSERT_EQ(r.status, Status::solved) << r.message;
    EXPECT_EQ(r.kind, "standard");
    EXPECT_EQ(r.basis_rows, 3);
    ASSERT_EQ(r.noise_free_rows, 1);
    ASSERT_EQ(r.noise_free_detects, std::vector<std::string>{"f2"});
    EXPECT_EQ(r.rdim, 3);
    certify(fp, r, false);
    // Rw from frequency responses of Q and the plant: row 1 zero, rows 2..3 co-inner.
    const StateSpace& P = fp.plant;
    const std::vector<Index> wc = P.input_indices("w");
    double free_w = 0.0, coinner = 0.0;
    for (double w : {0.0, 0.013, 0.1, 0.37, 1.0, 2.9, 7.0, 30.0, 1e3, 1e5}) {
      const CMatrix Rw = response(r.generator.Q, point(P, w)).leftCols(P.num_outputs()) * columns(response(P, point(P, w)), wc);
      free_w = std::max(free_w, Rw.row(0).norm() / r.performance.q_norm);
      const CMatrix R2 = Rw.bottomRows(2);
      coinner = std::max(coinner, (R2 * R2.adjoint() - CMatrix::Identity(2, 2)).norm());
    }
    EXPECT_LT(free_w, 1e-10);
    EXPECT_LT(coinner, 1e-10);
    EXPECT_LT(r.coinner_error, 1e-10);
    EXPECT_TRUE(near(r.performance.gamma_w, 1.0, 1e-9));
    // The bound: f2 leaves the range of Gw~ (infinite), f1's supremum is the gap.
    const double gs = gap_star(fp);
    ASSERT_TRUE(std::isfinite(gs));
    EXPECT_TRUE(near(r.performance.gap, gs, 1e-6)) << "gap " << r.performance.gap << " gap* " << gs;
    EXPECT_TRUE(near(r.gap_bound, gs, 1e-6)) << r.gap_bound;
    std::printf("  seed %lu: order %ld, gap %.12g, gap* (samples) %.12g, beta f1 %.6g f2 %.6g\n", static_cast<unsigned long>(seed),
                static_cast<long>(r.generator.Q.order()), r.performance.gap, gs, r.performance.fault_gain[0],
                r.performance.fault_gain[1]);
    // No design of a smaller dimension beats it (rdim < 3: the noise-free row is added into the first
    // attenuating row, LowerRankNoiseBelowFullRdim.. below).
    for (Index k = 1; k < 3; ++k) {
      ApproximateOptions o;
      o.rdim = k;
      const ApproximateResult rk = approximate_fault_detection(fp, o);
      ASSERT_TRUE(usable(rk.status)) << rk.message;
      EXPECT_EQ(rk.noise_free_rows, 0);
      certify(fp, rk, false);
      EXPECT_LE(rk.performance.gap, gs * (1 + 1e-6));
      std::printf("    rdim %ld: gap %.6g (%s)\n", static_cast<long>(k), rk.performance.gap, rk.kind.c_str());
    }
  }
}

// y = Dw w + Df f, 3 outputs, rank Dw = 1, f1 generic, f2 = Dw (inside the range of Dw).
StateSpace static_rank_deficient_plant() {
  Matrix D(3, 4);
  D << 0, 1.0, 0.3, 1.0,  //
      0, 2.0, -1.1, 2.0,  //
      0, -1.0, 0.7, -1.0;
  StateSpace p(Matrix::Zero(0, 0), Matrix::Zero(0, 4), Matrix::Zero(3, 0), D);
  p.set_inputs({{"u", "u", ""}, {"w", "w", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  p.set_outputs(numbered_signals("y", 3, "y"));
  return p;
}

// rdim below the rows of N with a rank-deficient Gw~ (step 2b for every rdim): the noise-free
// direction and the best attenuating rows for that rdim. The lower-rank plants (p = 3, rank Gw~ = 2,
// f1 inside the range of Gw~, f2 generic): rdim 2 = rank Gw~ keeps both attenuating rows (co-inner)
// with the noise-free row added into the first, so the gap is the bound; rdim 1 the best of the
// seeded combinations, never above it. The static plant (rank Dw = 1 below 3 rows): rdim 2 stacks one
// noise-free row (Rw = 0) on the co-inner row (gap = bound = 1); rdim 1 adds it into that row.
// Bounds from frequency samples of the model (gap_star: plain Eigen SVDs).
TEST(ApproximateDetection, LowerRankNoiseBelowFullRdimCombinesNoiseFreeAndOptimalRows) {
  const std::vector<double> grid{0.0, 0.013, 0.1, 0.37, 1.0, 2.9, 7.0, 30.0, 1e3, 1e5};
  for (std::uint64_t seed : {51u, 52u, 53u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FaultPlant fp = fault_plant(lower_rank_plant(seed));
    const double gs = gap_star(fp);
    ASSERT_TRUE(std::isfinite(gs));
    const StateSpace& P = fp.plant;
    const std::vector<Index> wc = P.input_indices("w");
    for (Index k = 1; k <= 2; ++k) {
      ApproximateOptions o;
      o.rdim = k;
      const ApproximateResult r = approximate_fault_detection(fp, o);
      ASSERT_EQ(r.status, Status::solved) << r.message;
      EXPECT_EQ(r.kind, "standard");
      EXPECT_EQ(r.rdim, k);
      EXPECT_EQ(r.noise_free_rows, 0);  // the noise-free row is added into the first row
      EXPECT_EQ(r.noise_free_detects, std::vector<std::string>{"f2"});
      certify(fp, r, true);  // every row of Rw co-inner (sampled, 1e-10), gamma_w = 1
      EXPECT_GT(r.performance.fault_gain[0], 0.0);
      EXPECT_GT(r.performance.fault_gain[1], 0.0);
      // gap_bound is the optimum of the problem: rdim 2 = rank Gw~ attains gap*; for rdim 1 < rank Gw~
      // the optimum is not computed (gap* of all rows only bounds it from above): null, said in the message.
      if (k == 2) {
        EXPECT_TRUE(near(r.gap_bound, gs, 1e-6)) << r.gap_bound;
      } else {
        EXPECT_TRUE(std::isnan(r.gap_bound)) << r.gap_bound;
        EXPECT_NE(r.message.find("gap_bound not computed for rdim 1 < rank Gw~ = 2"), std::string::npos) << r.message;
      }
      EXPECT_LE(r.performance.gap, gs * (1 + 1e-6));
      if (k == 2) {
        EXPECT_TRUE(near(r.performance.gap, gs, 1e-6)) << "gap " << r.performance.gap << " gap* " << gs;
      }
      std::printf("  seed %lu rdim %ld: order %ld, gap %.10g (gap* %.10g)\n", static_cast<unsigned long>(seed),
                  static_cast<long>(k), static_cast<long>(r.generator.Q.order()), r.performance.gap, gs);
    }
  }
  const FaultPlant fs = fault_plant(static_rank_deficient_plant());
  const Matrix& D = fs.plant.D();
  for (Index k = 1; k <= 2; ++k) {
    SCOPED_TRACE("static, rdim " + std::to_string(k));
    ApproximateOptions o;
    o.rdim = k;
    const ApproximateResult r = approximate_fault_detection(fs, o);
    ASSERT_EQ(r.status, Status::solved) << r.message;
    EXPECT_EQ(r.rdim, k);
    EXPECT_EQ(r.noise_free_rows, k - 1);
    EXPECT_EQ(r.noise_free_detects, std::vector<std::string>{"f1"});
    certify(fs, r, false);
    const CMatrix Rw = response(r.generator.Q, Complex(0.0, 0.0)).leftCols(3) * D.col(1).cast<Complex>();
    if (k == 2) {
      EXPECT_LT(Rw.row(0).norm() / r.performance.q_norm, 1e-12);  // Rw = 0 on the noise-free row
    }
    EXPECT_TRUE(near(Rw.row(k - 1).squaredNorm(), 1.0, 1e-10));           // the attenuating row co-inner
    EXPECT_TRUE(near(r.performance.gap, 1.0, 1e-9)) << r.performance.gap;
    EXPECT_TRUE(near(r.gap_bound, 1.0, 1e-9)) << r.gap_bound;
    EXPECT_GT(r.performance.fault_gain[0], 0.0);
  }
}

// Varga 2017, Example 5.9 (the plant of Examples 5.6 and 5.11, both faults detected, all rows:
// FaultDetectionTools.jl Examples/Ex5_9.jl, afdsyn with rdim = 2): Gw~ = N [Gw; 0] has rank 1 below
// the 2 rows of N, the noise-free row y2 - Gu2 u sees f2 only, and f1 is attenuated by the other
// row; Gf1 = (s+1) Gw, so sup_w ||Gw~^+ Gf~_1|| is infinite (not attained: the regularized
// factorization, suboptimal). Ex5_9.jl checks its gap against fdif2ngap and states no fixed figure;
// here the defining properties: exact, stable, Rw's first row zero, each fault seen.
TEST(ApproximateDetection, VargaExample5_9NoiseFreeRowAndAttenuatedRow) {
  const FaultPlant fp = varga_example_plant();
  const ApproximateResult r = approximate_fault_detection(fp);
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_EQ(r.kind, "regularized");
  EXPECT_TRUE(r.suboptimal);
  EXPECT_EQ(r.rdim, 2);
  ASSERT_EQ(r.noise_free_rows, 1);
  ASSERT_EQ(r.noise_free_detects, std::vector<std::string>{"f2"});
  certify(fp, r, false);
  EXPECT_TRUE(std::isinf(r.gap_bound));
  const StateSpace& P = fp.plant;
  double free_w = 0.0;
  for (double w : {0.0, 0.1, 1.0, 7.0, 1e3}) {
    const CMatrix G = response(P, point(P, w)), Qw = response(r.generator.Q, point(P, w));
    free_w = std::max(free_w, (Qw.row(0).leftCols(2) * columns(G, P.input_indices("w"))).norm() / r.performance.q_norm);
  }
  EXPECT_LT(free_w, 1e-10);
  EXPECT_GT(r.performance.fault_gain[0], 0.0);
  EXPECT_GT(r.performance.fault_gain[1], 0.0);
  std::printf("  Example 5.9: order %ld, gap %.6g, beta %.6g, gamma_w %.6g\n", static_cast<long>(r.generator.Q.order()),
              r.performance.gap, r.performance.beta, r.performance.gamma_w);
}

// gamma_level (Varga's admissible noise level, afdsyn's gamma): the filter is the optimal one scaled
// so that ||Rw||_inf = g: Rw Rw^H = g^2 I at sampled frequencies (measured from the frequency
// responses), gap and gap_bound unchanged, beta = g gap; a negative level is misuse.
// A plant of order m + 2 with no u effect and poles alpha * -(1 .. 4): y = v g(s) (w + f2) + Gf1(s) f1,
// with v = [1; 2], g strictly proper of order m and Gf1 of order 2 (rank Gw~ = 1 < 2 rows, Dw = 0: the
// complement of step 2b comes from the Markov parameters). Gf2 = Gw, so Rf2 = Rw for every Q: gap 1.
FaultPlant markov_plant(Index m, double alpha) {
  const Index n = m + 2;
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 4), C = Matrix::Zero(2, n), D = Matrix::Zero(2, 4);
  for (Index i = 0; i < m; ++i) {
    A(i, i) = -alpha * (1.0 + 3.0 * static_cast<double>(i) / static_cast<double>(m));
    B(i, 1) = B(i, 3) = alpha;  // w, f2
    C(0, i) = 1.0;
    C(1, i) = 2.0;
  }
  A(m, m) = -alpha * 0.7;
  A(m + 1, m + 1) = -alpha * 2.3;
  B(m, 2) = alpha;  // f1
  B(m + 1, 2) = 2.0 * alpha;
  C(0, m) = 1.0;
  C(1, m + 1) = -1.0;
  D(0, 2) = 0.5;
  StateSpace p(A, B, C, D);
  p.set_inputs({{"u", "u", ""}, {"w", "w", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  p.set_outputs(numbered_signals("y", 2, "y"));
  return fault_plant(p);
}

// Step 2b's Markov parameters C A^k Bw of a basis of order 52 with ||A|| = 4e6: A^k Bw overflows
// double after ~47 products unless renormalised (then Nc was NaN). The time-scaled plant G(s / alpha)
// has the same gap (1, since Rf2 = Rw), the same noise-free row and the same kind as G(s).
TEST(ApproximateDetection, HighOrderMarkovParametersDoNotOverflow) {
  const ApproximateResult r1 = approximate_fault_detection(markov_plant(50, 1.0));
  ASSERT_TRUE(usable(r1.status)) << r1.message;
  const FaultPlant fp = markov_plant(50, 1e6);
  const ApproximateResult r = approximate_fault_detection(fp);
  ASSERT_TRUE(usable(r.status)) << r.message;
  EXPECT_EQ(r.kind, r1.kind);
  EXPECT_EQ(r.noise_free_rows, 1);
  EXPECT_EQ(r.noise_free_detects, std::vector<std::string>{"f1"});
  certify(fp, r, false);
  EXPECT_TRUE(near(r1.performance.gap, 1.0, 1e-6)) << r1.performance.gap;
  EXPECT_TRUE(near(r.performance.gap, 1.0, 1e-6)) << r.performance.gap;
}

// A static basis (order 0): y = Dw w + Df f with rank Dw = 1 below 3 rows, f1 generic, f2 = Dw
// (inside the range). Step 2b runs on it: two noise-free rows see f1, one row attenuates f2 with
// the bound ||Dw^+ Df2|| = 1 attained (standard: Nc Dw has full row rank), Rw of that row co-inner.
TEST(ApproximateDetection, StaticRankDeficientNoiseGivesNoiseFreeRows) {
  const FaultPlant fp = fault_plant(static_rank_deficient_plant());
  const Matrix& D = fp.plant.D();
  const ApproximateResult r = approximate_fault_detection(fp);
  ASSERT_EQ(r.status, Status::solved) << r.message;
  EXPECT_EQ(r.kind, "standard");
  EXPECT_EQ(r.noise_free_rows, 2);
  EXPECT_EQ(r.noise_free_detects, std::vector<std::string>{"f1"});
  certify(fp, r, false);
  const CMatrix Rw = response(r.generator.Q, Complex(0.0, 0.0)).leftCols(3) * D.col(1).cast<Complex>();
  EXPECT_LT(Rw.topRows(2).norm() / r.performance.q_norm, 1e-12);
  EXPECT_TRUE(near(Rw(2, 0).real() * Rw(2, 0).real(), 1.0, 1e-10));
  EXPECT_TRUE(near(r.performance.gap, 1.0, 1e-9)) << r.performance.gap;
  EXPECT_TRUE(near(r.gap_bound, 1.0, 1e-9)) << r.gap_bound;
  EXPECT_TRUE(near(gap_star(fp), 1.0, 1e-9));
}

TEST(ApproximateDetection, GammaLevelScalesTheNoiseGainNotTheGap) {
  const FaultPlant fp = fault_plant(random_plant(11, 3, 3, 1, 1, 2, 2, false));
  const ApproximateResult r0 = approximate_fault_detection(fp);
  ASSERT_EQ(r0.status, Status::solved) << r0.message;
  ASSERT_EQ(r0.kind, "standard");
  for (double g : {0.25, 4.0}) {
    ApproximateOptions o;
    o.gamma_level = g;
    const ApproximateResult r = approximate_fault_detection(fp, o);
    ASSERT_EQ(r.status, Status::solved) << r.message;
    EXPECT_TRUE(near(r.performance.gamma_w, g, 1e-9)) << r.performance.gamma_w;
    EXPECT_TRUE(near(r.performance.gap, r0.performance.gap, 1e-9));
    EXPECT_TRUE(near(r.gap_bound, r0.gap_bound, 1e-12));
    EXPECT_TRUE(near(r.performance.beta, g * r0.performance.gap, 1e-9));
    const StateSpace& P = fp.plant;
    const std::vector<Index> wc = P.input_indices("w");
    double worst = 0.0;
    for (double w : {0.0, 0.1, 1.0, 7.0, 1e3}) {
      const CMatrix Rw = response(r.generator.Q, point(P, w)).leftCols(P.num_outputs()) * columns(response(P, point(P, w)), wc);
      worst = std::max(worst, (Rw * Rw.adjoint() - g * g * CMatrix::Identity(Rw.rows(), Rw.rows())).norm() / (g * g));
    }
    EXPECT_LT(worst, 1e-10);
  }
  ApproximateOptions bad;
  bad.gamma_level = -1.0;
  EXPECT_THROW(approximate_fault_detection(fp, bad), std::invalid_argument);
}

// A level whose scaled generator's sums of squares overflow (sqrt(DBL_MAX / N) ~ 1.34e154 / sqrt(N)) is a numerical failure
// naming the overflow; before, NaN reached DGEEV (an internal error with LAPACK's XERBLA text) or the
// faults read as undetected ("below FDtol"). A level below the limit still meets the defining
// property ||Rw||_inf = g with the gap unchanged.
TEST(ApproximateDetection, GammaLevelWhoseSquaresOverflowIsANumericalFailure) {
  const FaultPlant fp = fault_plant(random_plant(11, 3, 3, 1, 1, 2, 2, false));
  const ApproximateResult r0 = approximate_fault_detection(fp);
  ASSERT_EQ(r0.status, Status::solved) << r0.message;
  ApproximateOptions o;
  o.gamma_level = 1e150;
  const ApproximateResult r = approximate_fault_detection(fp, o);
  ASSERT_EQ(r.status, Status::solved) << r.message;
  EXPECT_TRUE(near(r.performance.gamma_w, 1e150, 1e-9)) << r.performance.gamma_w;
  EXPECT_TRUE(near(r.performance.gap, r0.performance.gap, 1e-9));
  EXPECT_EQ(r.generator.signature, r0.generator.signature);
  for (double g : {1.4e154, 1e170, 1e300}) {
    o.gamma_level = g;
    const ApproximateResult big = approximate_fault_detection(fp, o);
    EXPECT_EQ(big.status, Status::failed) << g;
    EXPECT_NE(big.message.find("the scaled generator overflows"), std::string::npos) << big.message;
    EXPECT_NE(big.message.find("exceeds sqrt(DBL_MAX / "), std::string::npos) << big.message;
  }
}

// Model-matching error (performance.h, fdimmperf): against the fault part of the internal form
// itself the fault error vanishes and the whole error is gamma_w; against a zero reference it is
// ||Rf||_inf, at least the largest column norm; a reference of another size is refused.
TEST(ModelMatching, DefiningProperties) {
  const FaultPlant fp = fault_plant(random_plant(11, 3, 3, 1, 1, 2, 2, false));
  const ApproximateResult r = approximate_fault_detection(fp);
  ASSERT_EQ(r.status, Status::solved) << r.message;
  const InternalForms& f = r.performance.forms;
  const ModelMatchingError e0 = model_matching_error(f, f.Rf);
  EXPECT_TRUE(e0.stable);
  EXPECT_LT(e0.error_f, 1e-10 * r.performance.hinf_max);
  EXPECT_TRUE(near(e0.error, r.performance.gamma_w, 1e-9));
  const StateSpace zero = StateSpace::gain(Matrix::Zero(f.Rf.num_outputs(), f.Rf.num_inputs()));
  const ModelMatchingError e1 = model_matching_error(f, zero);
  EXPECT_TRUE(near(e1.error_f, hinf_norm(f.Rf).value, 1e-9));
  EXPECT_GE(e1.error_f, r.performance.hinf_max * (1 - 1e-9));
  EXPECT_GE(e1.error, e1.error_f * (1 - 1e-9));
  EXPECT_THROW(model_matching_error(f, StateSpace::gain(Matrix::Zero(f.Rf.num_outputs() + 1, f.Rf.num_inputs()))),
               std::invalid_argument);
}

}  // namespace
}  // namespace fdi

#include "fdi/synthesis/approximate_detection.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/pole_assignment.h"
#include "fdi/analysis/poles.h"
#include "fdi/analysis/riccati.h"
#include "fdi/analysis/standardize.h"
#include "fdi/analysis/system_pencil.h"
#include "fdi/core/tolerance.h"
#include "fdi/synthesis/exact_detection.h"
#include "fdi/synthesis/nullspace_products.h"
#include "fdi/synthesis/structure_matrix.h"

#include "decoupled_products.h"
#include "output_injection.h"

namespace fdi {
namespace {

// Default relative regularization eps of the non-standard case (header, step 5).
constexpr double kDefaultRegularization = 1e-4;
// The co-inner certificate: max ||Rw Rw^H - I||_2 over the sampled frequencies above this marks
// the design solved_inaccurate (the Riccati residual is at 1e-14 on well-posed problems; the
// internal form recomputed through the plant adds the minimal realization's rounding).
constexpr double kCoinnerBound = 1e-8;
// Draws of the combination h of step 4.
constexpr int kDraws = 16;

// The sampled frequencies of the co-inner certificate: DC, 40 log-spaced points over six decades
// around the system's scale, and (continuous) a large frequency; discrete: [0, pi/ts].
std::vector<double> certificate_grid(const StateSpace& s) {
  std::vector<double> w{0.0};
  if (s.is_discrete()) {
    const double pi = std::acos(-1.0);
    for (int k = 1; k <= 40; ++k) w.push_back(pi / s.ts() * k / 40.0);
    return w;
  }
  double scale = 1.0;
  if (s.order() > 0) scale = std::max(1e-3, s.A().cwiseAbs().colwise().sum().maxCoeff());
  for (int k = 0; k < 40; ++k) w.push_back(scale * std::pow(10.0, -3.0 + 6.0 * k / 39.0));
  w.push_back(1e6 * scale);
  return w;
}

double coinner_error(const StateSpace& Rw) {
  if (Rw.num_outputs() == 0) return 0.0;
  const FrequencyResponse fr(Rw);
  double worst = 0.0;
  for (double w : certificate_grid(Rw)) {
    const CMatrix G = fr.at_frequency(w);
    const CMatrix E = G * G.adjoint() - CMatrix::Identity(G.rows(), G.rows());
    worst = std::max(worst, Eigen::JacobiSVD<CMatrix>(E).singularValues()(0));
  }
  return worst;
}

// The plant with its w inputs regrouped as disturbances (step 0).
FaultPlant noise_as_disturbance(const FaultPlant& fp) {
  Signals in = fp.plant.inputs();
  for (auto& s : in)
    if (s.group == "w") s.group = "d";
  StateSpace p = fp.plant;
  p.set_inputs(std::move(in));
  return fault_plant(p);
}

StateSpace row_system(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, double ts) {
  return StateSpace(A, B, C, D, ts);
}

// Step 2b: the noise-free rows of a basis whose noise map Gw~ has normal rank rw below its p rows.
struct NoiseFreePart {
  StateSpace Q;                     // Q1 = Nw N (p - rw rows; inputs as N's), stable; no rows: none
  StateSpace Gf;                    // Q1 Gf~ (its fault columns)
  std::vector<double> fault_gain;   // ||Q1 Gf~_j||_inf per fault column of Gf~
  std::vector<bool> detects;        // above the detection rule of step 1
};

// Nw: a minimal proper left nullspace basis of Gw~ = (A, Bw, C, Dw) with [Nw N, Nw Gf~] on its own
// state matrix (nullspace_products.h), stabilized by output injection as in step 2 (Q1 = Nw N).
// The complement: Nc (rw x p, orthonormal rows) spanning the range of Dw when rank Dw = rw (Nc Dw
// then has full row rank at infinity), else the leading left singular vectors of the scaled Markov
// parameters [Dw, C Bw, C A Bw, ..]; Nc Gw~ has rank rw at almost every point and, where its
// factorization is standard (full row rank on the extended axis), Nc is injective on the range of
// Gw~ there, so Q2 = Go^-1 Nc N reaches the bound sup_w ||Gw~^+ Gf~_j|| of every fault Q1 does not
// see (those Gf~_j lie in the range of Gw~). C, Dn, Dw, Df are replaced by their Nc products.
bool noise_free_part(Matrix& A, Matrix& Bn, Matrix& Bw, Matrix& Bf, Matrix& C, Matrix& Dn, Matrix& Dw, Matrix& Df, Index rw,
                     const ApproximateOptions& opt, bool disc, double ts, NoiseFreePart& out, std::string& why) {
  const Index n = A.rows(), p = C.rows(), nr = Bn.cols(), mw = Bw.cols(), mf = Bf.cols();
  Matrix Bg(n, mw + nr + mf), Dg(p, mw + nr + mf);
  Bg << Bw, Bn, Bf;
  Dg << Dw, Dn, Df;
  NullspaceProductsOptions no;
  no.tol = opt.tol;
  const NullspaceProducts np = left_nullspace_products(StateSpace(A, Bg, C, Dg, ts), mw, no);
  if (np.rows != p - rw) {
    why = "the left nullspace of Gw~ has " + std::to_string(np.rows) + " rows, not " + std::to_string(p - rw);
    return false;
  }
  StateSpace S = np.stacked;
  if (S.is_descriptor()) {
    const Standardized st = standardize(S, opt.tol);
    if (!usable(st.status)) {
      why = "its realization could not be standardized: " + st.message;
      return false;
    }
    S = st.system;
  }
  Matrix A1 = S.A(), C1 = S.C();
  Matrix B1n = S.B().middleCols(p, nr), B1f = S.B().rightCols(mf), D1n = S.D().middleCols(p, nr), D1f = S.D().rightCols(mf);
  if (A1.rows() > 0 && !is_stable(S)) {
    const double target = opt.poles.sdeg != 0.0 ? opt.poles.sdeg : (disc ? 0.5 : -1.0);
    const PoleAssignment k = detail::stabilize_realization(A1, C1, {{&B1n, &D1n}, {&B1f, &D1f}}, opt.poles, disc,
                                                           disc ? tol::sdeg_discrete : tol::sdeg_continuous, target);
    if (!usable(k.status)) {
      why = "stabilization of its basis: " + k.message;
      return false;
    }
  }
  StaircaseOptions so;
  so.tol = opt.tol;
  out.Q = minimal_realization(row_system(A1, B1n, C1, D1n, ts), so).system;
  out.Gf = row_system(A1, B1f, C1, D1f, ts);
  out.fault_gain = column_norms(out.Gf);
  const double ftol = tol::rank(p - rw, mf, std::max(1.0, tol::scale_of(A1, B1f, C1, D1f)));
  out.detects.assign(static_cast<std::size_t>(mf), false);
  for (Index j = 0; j < mf; ++j) out.detects[static_cast<std::size_t>(j)] = out.fault_gain[static_cast<std::size_t>(j)] > ftol;

  const double scale = std::max(tol::scale_of(A, Bw, C, Dw), std::numeric_limits<double>::min());
  const Eigen::JacobiSVD<Matrix> sd(Dw, Eigen::ComputeFullU);
  const Index rd = static_cast<Index>((sd.singularValues().array() > tol::rank(p, mw, scale)).count());
  Matrix Nc;
  if (rd == rw) {
    Nc = sd.matrixU().leftCols(rw).transpose();
  } else {
    Matrix M(p, mw * (n + 1));
    M.leftCols(mw) = Dw / std::max(Dw.norm(), scale);
    Matrix K = Bw;
    for (Index k = 0; k < n; ++k) {
      const Matrix CK = C * K;
      M.middleCols(mw * (k + 1), mw) = CK / std::max(CK.norm(), std::numeric_limits<double>::min());
      // Only the directions of A^k Bw matter (each block is normalised above): renormalise K so that
      // a high-order basis with a large ||A|| cannot overflow it to inf (and the SVD to NaN).
      K = A * K;
      K /= std::max(K.norm(), std::numeric_limits<double>::min());
    }
    Nc = Eigen::JacobiSVD<Matrix>(M, Eigen::ComputeFullU).matrixU().leftCols(rw).transpose();
  }
  C = Nc * C;
  Dn = Nc * Dn;
  Dw = Nc * Dw;
  Df = Nc * Df;
  return true;
}

// The rows of Rw after the first `skip` (the noise-free rows of step 2b).
StateSpace attenuating_rows(const StateSpace& Rw, Index skip) {
  if (skip <= 0) return Rw;
  std::vector<Index> rows;
  for (Index i = skip; i < Rw.num_outputs(); ++i) rows.push_back(i);
  std::vector<Index> cols(static_cast<std::size_t>(Rw.num_inputs()));
  for (Index j = 0; j < Rw.num_inputs(); ++j) cols[static_cast<std::size_t>(j)] = j;
  return Rw.subsystem(rows, cols);
}

// rdim < rows of N with a noise-free part (step 2b): `rows` noise-free rows that see every fault of
// `seen` (the fault columns Q1 detects). First the least-order exact synthesis with w treated as
// disturbances (exact_detection.h: those rows are exactly the residuals that decouple u, d and w),
// kept when its order is below that of the combinations of Q1's rows; else the best of kDraws seeded
// combinations h1 Q1 (orthonormal rows) by the weakest gain over `seen`. Out: the rows (inputs as
// Q1's) and their gain per fault column.
StateSpace least_order_noise_free_rows(const FaultPlant& fp, const ApproximateOptions& opt, const NoiseFreePart& free,
                                       Index rows, const std::vector<std::string>& seen_names,
                                       const std::vector<Index>& fdet, std::vector<double>& gain) {
  StaircaseOptions so;
  so.tol = opt.tol;
  const Index q1 = free.Q.num_outputs();
  StateSpace best;
  double best_beta = -1.0;
  if (rows >= q1) {
    best = free.Q;
    gain = free.fault_gain;
  } else {
    std::mt19937_64 rng(opt.seed);
    std::normal_distribution<double> nd;
    for (int d = 0; d < kDraws; ++d) {
      Matrix g(q1, rows);
      for (Index a = 0; a < q1; ++a)
        for (Index b = 0; b < rows; ++b) g(a, b) = nd(rng);
      const Matrix hc = (Eigen::HouseholderQR<Matrix>(g).householderQ() * Matrix::Identity(q1, rows)).transpose();
      const StateSpace& F = free.Gf;
      const std::vector<double> cn = column_norms(row_system(F.A(), F.B(), hc * F.C(), hc * F.D(), F.ts()));
      double beta = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < cn.size(); ++j)
        if (free.detects[j]) beta = std::min(beta, cn[j]);
      if (beta > best_beta) {
        best_beta = beta;
        best = minimal_realization(row_system(free.Q.A(), free.Q.B(), hc * free.Q.C(), hc * free.Q.D(), free.Q.ts()), so).system;
        gain = cn;
      }
    }
  }
  DetectionOptions eo;
  eo.detect = seen_names;
  eo.decouple = opt.decouple;
  eo.rdim = rows;
  eo.poles = opt.poles;
  eo.strong = false;
  eo.tol = opt.tol;
  eo.seed = opt.seed;
  const DetectionResult ex = exact_fault_detection(noise_as_disturbance(fp), eo);
  if (usable(ex.status) && ex.generator.Q.num_outputs() == rows && ex.generator.Q.order() < best.order()) {
    const StateSpace q = generator_on_reads(fp, ex.generator.Q);
    const std::vector<Index> fall = fp.plant.input_indices("f");
    gain.assign(fdet.size(), 0.0);
    for (std::size_t k = 0; k < fdet.size(); ++k) {
      const std::size_t pos = static_cast<std::size_t>(std::find(fall.begin(), fall.end(), fdet[k]) - fall.begin());
      gain[k] = ex.generator.fault_gain[pos];
    }
    return q;
  }
  return best;
}

// The generator and its measures, with the certificates common to every kind.
void finish(const FaultPlant& fp, const ApproximateOptions& opt, const StateSpace& G1, ApproximateResult& res) {
  ResidualGenerator& rg = res.generator;
  internal_form(fp, rg, opt.tol);
  const std::vector<Index> fall = fp.plant.input_indices("f");
  const FaultStructure fs = fault_structure(rg.Rf, rg.Q, plant_to_reads(fp, fall));
  rg.signature = fs.weak;
  rg.strong_signature = fs.strong;
  PerformanceOptions po;
  po.freqs = opt.freqs;
  po.tol = opt.tol;
  res.performance = generator_performance(fp, rg.Q, rg.signature, po);
  rg.fault_gain = res.performance.fault_gain;
  rg.fault_dc_gain.assign(rg.fault_gain.size(), 0.0);
  if (const auto g0 = dc_gain(rg.Rf))
    for (Index j = 0; j < g0->cols(); ++j) rg.fault_dc_gain[static_cast<std::size_t>(j)] = g0->col(j).norm();
  rg.decoupling_residual = decoupling_residual(rg.Q, G1);
  res.rdim = rg.Q.num_outputs();
}

}  // namespace

ApproximateResult approximate_fault_detection(const FaultPlant& fp, const ApproximateOptions& opt) {
  ApproximateResult res;
  const StateSpace& P = fp.plant;
  if (fp.nw == 0) throw std::invalid_argument("approximate_fault_detection: the plant has no noise inputs (group w)");
  if (!(opt.gamma_level >= 0.0) || !std::isfinite(opt.gamma_level))
    throw std::invalid_argument("approximate_fault_detection: gamma_level must be finite and >= 0");
  const std::vector<std::string> detect = detected_faults(fp, opt.detect, opt.decouple);
  const std::vector<Index> fdet = fault_columns(fp, detect);
  const std::vector<Index> dec = decoupled_columns(fp, opt.decouple);
  const StateSpace G1 = plant_to_reads(fp, dec);
  const bool disc = P.is_discrete();

  // Step 0: w decoupled exactly, every fault of `detect` still seen.
  if (opt.noise_free_first) {
    DetectionOptions eo;
    eo.detect = detect;
    eo.decouple = opt.decouple;
    eo.rdim = opt.rdim > 0 ? opt.rdim : 1;
    eo.poles = opt.poles;
    eo.strong = false;
    eo.tol = opt.tol;
    eo.seed = opt.seed;
    const FaultPlant fpn = noise_as_disturbance(fp);
    const DetectionResult ex = exact_fault_detection(fpn, eo);
    if (usable(ex.status)) {
      res.kind = "noise_free";
      res.generator.name = ex.generator.name;
      res.generator.Q = ex.generator.Q;
      res.basis_rows = static_cast<Index>(ex.basis_degrees.size());
      finish(fp, opt, G1, res);
      res.gap_bound = std::numeric_limits<double>::infinity();
      res.status = ex.status;
      res.message = ex.message;
      if (usable(res.status) && !res.performance.stable) {
        res.status = Status::failed;
        res.message = "the noise-free generator is not stable";
      }
      return res;
    }
  }

  // Step 1: the nullspace and one realization of [N, Gw~, Gf~] from the pencil reduction itself
  // (nullspace_products.h: the three share its state matrix).
  const std::vector<Index> wcols = P.input_indices("w");
  const NullspaceProducts np = detail::decoupled_products(fp, dec, wcols, fdet, opt.tol);
  Index p = np.rows;
  res.basis_rows = p;
  if (p == 0) {
    res.status = Status::no_solution;
    res.message = "no residual decouples u and d";
    for (std::size_t k = 0; k < opt.decouple.size(); ++k) res.message += (k ? ", " : " and the faults ") + opt.decouple[k];
    res.message += " and detects ";
    for (std::size_t k = 0; k < detect.size(); ++k) res.message += (k ? ", " : "") + detect[k];
    res.message += " (the left nullspace of [Gu Gd Gf,dec; I 0 0] is empty)";
    return res;
  }
  StaircaseOptions so;
  so.tol = opt.tol;
  StateSpace S = np.stacked;
  if (S.is_descriptor()) {
    const Standardized st = standardize(S, opt.tol);
    if (!usable(st.status)) {
      res.status = Status::failed;
      res.message = "the nullspace realization could not be standardized: " + st.message;
      return res;
    }
    S = st.system;
  }
  Index n = S.order(), nr = G1.num_outputs(), mw = static_cast<Index>(wcols.size()),
              mf = static_cast<Index>(fdet.size());
  Matrix A = S.A(), C = S.C();
  Matrix Bn = S.B().leftCols(nr), Bw = S.B().middleCols(nr, mw), Bf = S.B().rightCols(mf);
  Matrix Dn = S.D().leftCols(nr), Dw = S.D().middleCols(nr, mw), Df = S.D().rightCols(mf);
  // Faults the nullspace does not see cannot be detected by any Q = Q1 N.
  {
    const std::vector<double> g = column_norms(row_system(A, Bf, C, Df, P.ts()));
    const double scale = tol::rank(p, mf, std::max(1.0, tol::scale_of(A, Bf, C, Df)));
    for (Index j = 0; j < mf; ++j)
      if (!(g[static_cast<std::size_t>(j)] > scale)) res.undetectable.push_back(detect[static_cast<std::size_t>(j)]);
    if (!res.undetectable.empty()) {
      res.status = Status::no_solution;
      res.message = "not detectable with the decoupling asked: ";
      for (std::size_t k = 0; k < res.undetectable.size(); ++k) res.message += (k ? ", " : "") + res.undetectable[k];
      return res;
    }
  }

  // Step 2: stabilization by output injection (a left coprime factor of [N, Gw~, Gf~]).
  if (n > 0 && !is_stable(S)) {
    const double target = opt.poles.sdeg != 0.0 ? opt.poles.sdeg : (disc ? 0.5 : -1.0);
    const PoleAssignment k = detail::stabilize_realization(A, C, {{&Bn, &Dn}, {&Bw, &Dw}, {&Bf, &Df}}, opt.poles, disc,
                                                           disc ? tol::sdeg_discrete : tol::sdeg_continuous, target);
    if (!usable(k.status)) {
      res.status = Status::failed;
      res.message = "stabilization of the nullspace basis: " + k.message;
      return res;
    }
    n = A.rows();
  }

  // Step 2b (rank Gw~ = rw < p rows, all rows kept): the noise-free rows Q1 = Nw N and the
  // complement compressed to rw rows, [A, Bn, Bw, Bf; C, Dn, Dw, Df] <- [A, ..; Nc C, Nc Dn, ..].
  NoiseFreePart free;
  std::string fallback;  // why step 2b was skipped; the design is then the regularized one of before
  const Index p_all = p;
  const bool all_rows = opt.rdim <= 0 || opt.rdim >= p_all;
  if (mw > 0) {  // static bases too (Gw~ = Dw)
    PencilOptions pn;
    pn.tol = opt.tol;
    const Index rw = normal_rank(row_system(A, Bw, C, Dw, P.ts()), pn);
    if (rw > 0 && rw < p) {
      std::string why;
      if (!noise_free_part(A, Bn, Bw, Bf, C, Dn, Dw, Df, rw, opt, disc, P.ts(), free, why)) {
        // noise_free_part changes A .. Df only when it succeeds: go on with all p rows (steps 3-5).
        free = NoiseFreePart{};
        fallback = "no noise-free part (rank Gw~ = " + std::to_string(rw) + " < " + std::to_string(p) + " rows, but " + why +
                   "): all rows attenuate";
      }
    }
    if (fallback.empty() && rw > 0 && rw < p) {
      for (Index j = 0; j < mf; ++j)
        if (free.detects[static_cast<std::size_t>(j)]) res.noise_free_detects.push_back(detect[static_cast<std::size_t>(j)]);
      if (static_cast<Index>(res.noise_free_detects.size()) == mf) {
        // Every fault seen without noise (as step 0, which a combination h of it may have missed);
        // rdim < its rows: the least-order rows of that dimension.
        res.kind = "noise_free";
        std::vector<double> g1;
        res.generator.Q = all_rows ? free.Q : least_order_noise_free_rows(fp, opt, free, opt.rdim, res.noise_free_detects, fdet, g1);
        res.generator.Q.set_inputs(G1.outputs());
        res.generator.Q.set_outputs(numbered_signals("r", res.generator.Q.num_outputs(), "r"));
        res.noise_free_rows = res.generator.Q.num_outputs();
        finish(fp, opt, G1, res);
        res.gap_bound = std::numeric_limits<double>::infinity();
        res.status = res.performance.stable ? Status::solved : Status::failed;
        if (!res.performance.stable) res.message = "the noise-free generator is not stable";
        return res;
      }
      p = rw;
    }
  }
  // The faults the noise-attenuating rows must reach the gap with (all, without a noise-free part).
  std::vector<Index> attenuated;
  for (Index j = 0; j < mf; ++j)
    if (free.detects.empty() || !free.detects[static_cast<std::size_t>(j)]) attenuated.push_back(j);

  // Step 3 (or 5): the co-outer factor of Gw~ (regularized when needed) from the filter Riccati
  // equation; Q = Go^-1 N.
  const double gw_norm = hinf_norm(row_system(A, Bw, C, Dw, P.ts())).value;
  const double rank_tol = tol::rank(p, mw, std::max(gw_norm, std::numeric_limits<double>::min()));
  const Eigen::JacobiSVD<Matrix> svd(Dw);
  const bool full_row_rank_at_infinity =
      Dw.rows() <= Dw.cols() && svd.singularValues().size() == p && svd.singularValues()(p - 1) > rank_tol;
  auto factor = [&](const Matrix& Bw_, const Matrix& Dw_, Matrix& H, Matrix& Linv) {
    RiccatiResult rr;
    const Matrix Qr = Bw_ * Bw_.transpose(), Rr = Dw_ * Dw_.transpose(), Sr = Bw_ * Dw_.transpose();
    if (n == 0) {
      H = Matrix::Zero(0, p);
      rr.status = Status::solved;
    } else {
      rr = disc ? solve_dare(A.transpose(), C.transpose(), Qr, Rr, Sr) : solve_care(A.transpose(), C.transpose(), Qr, Rr, Sr);
      if (!usable(rr.status)) return rr;
      H = rr.K.transpose();
    }
    Matrix R0 = Rr;
    if (disc && n > 0) R0 += C * rr.X * C.transpose();
    const Eigen::LLT<Matrix> llt(0.5 * (R0 + R0.transpose()));
    if (llt.info() != Eigen::Success) {
      rr.status = Status::no_solution;
      rr.message = "R0 is not positive definite";
      return rr;
    }
    Linv = llt.matrixL().solve(Matrix::Identity(p, p));
    return rr;
  };
  Matrix H, Linv;
  RiccatiResult rr;
  bool standard = (disc || full_row_rank_at_infinity);
  if (standard) {
    rr = factor(Bw, Dw, H, Linv);
    standard = usable(rr.status);
  }
  if (!standard) {
    const double eps = (opt.regularization > 0 ? opt.regularization : kDefaultRegularization) * std::max(gw_norm, 1e-300);
    Matrix Bw_r = Matrix::Zero(n, mw + p), Dw_r(p, mw + p);
    Bw_r.leftCols(mw) = Bw;
    Dw_r << Dw, eps * Matrix::Identity(p, p);
    rr = factor(Bw_r, Dw_r, H, Linv);
    if (!usable(rr.status)) {
      res.status = Status::failed;
      res.message = "the regularized co-outer factorization failed: " + rr.message;
      return res;
    }
    res.kind = "regularized";
    res.suboptimal = true;
    // The bound when the rank is lost at infinity: a fault column whose feedthrough has a part
    // outside the range of Dw has an unbounded pointwise bound (header, step 5).
    if (!disc && !full_row_rank_at_infinity && mf > 0) {
      const Index r = static_cast<Index>((svd.singularValues().array() > rank_tol).count());
      const Matrix U2 = Eigen::JacobiSVD<Matrix>(Dw, Eigen::ComputeFullU).matrixU().rightCols(p - r);
      const double ftol = tol::rank(p, mf, std::max(1.0, Df.norm()));
      bool unbounded = true;
      for (Index j : attenuated) unbounded = unbounded && (U2.transpose() * Df.col(j)).norm() > ftol;
      if (unbounded) res.gap_bound = std::numeric_limits<double>::infinity();
    }
  } else {
    res.kind = "standard";
  }
  const Matrix Aq = A - H * C;
  const Matrix Cq = Linv * C;
  const StateSpace Rf_full = row_system(Aq, Bf - H * Df, Cq, Linv * Df, P.ts());
  if (standard) {
    // gap* = min_j ||Go^-1 Gf~_j||_inf (gamma = 1).
    HinfOptions ho;
    ho.allow_unstable = true;
    double g = std::numeric_limits<double>::infinity();
    for (Index j : attenuated) {
      std::vector<Index> rows(static_cast<std::size_t>(p));
      for (Index i = 0; i < p; ++i) rows[static_cast<std::size_t>(i)] = i;
      g = std::min(g, hinf_norm(Rf_full.subsystem(rows, {j}), ho).value);
    }
    res.gap_bound = g;
  }

  // Step 4: rdim rows. Below rw (= p here) attenuating rows the optimum of the rdim-row problem is
  // not computed: gap* of all rows bounds it from above only, so gap_bound is NaN (null).
  Matrix h = Matrix::Identity(p, p);
  std::string bound_note;
  if (opt.rdim > 0 && opt.rdim < p) {
    if (std::isfinite(res.gap_bound))
      bound_note = "gap_bound not computed for rdim " + std::to_string(opt.rdim) + " < rank Gw~ = " + std::to_string(p) +
                   " (gap* of all rows, " + std::to_string(res.gap_bound) + ", bounds the gap from above)";
    else if (!std::isnan(res.gap_bound))
      bound_note = "gap_bound not computed for rdim " + std::to_string(opt.rdim) + " < rank Gw~ = " + std::to_string(p);
    res.gap_bound = res.nan;
    std::mt19937_64 rng(opt.seed);
    std::normal_distribution<double> nd;
    double best = -1.0;
    for (int d = 0; d < kDraws; ++d) {
      Matrix g(p, opt.rdim);
      for (Index a = 0; a < p; ++a)
        for (Index b = 0; b < opt.rdim; ++b) g(a, b) = nd(rng);
      const Matrix qm = Eigen::HouseholderQR<Matrix>(g).householderQ() * Matrix::Identity(p, opt.rdim);
      const Matrix hc = qm.transpose();
      const std::vector<double> cn =
          column_norms(row_system(Aq, Bf - H * Df, hc * Cq, hc * Linv * Df, P.ts()));
      double beta = std::numeric_limits<double>::infinity();
      for (Index j : attenuated) beta = std::min(beta, cn[static_cast<std::size_t>(j)]);
      if (beta > best) {
        best = beta;
        h = hc;
      }
    }
  }
  StateSpace Q = row_system(Aq, Bn - H * Dn, h * Cq, h * Linv * Dn, P.ts());
  if (free.Q.num_outputs() > 0) {
    // The noise-free rows and the attenuating rows h Q2 (header, step 2b): all rows or rdim > rw:
    // [k Q1; h Q2] stacked, Q1 of rdim - rw rows; rdim <= rw: one noise-free row k q1 added to the
    // first row of h Q2. k: every fault the noise-free rows detect then has ||Rf_j||_inf >= min over
    // the attenuated faults of ||h Q2 Gf~_j||_inf (so the gap is that of the h Q2 problem).
    const std::vector<double> c2 = column_norms(row_system(Aq, Bf - H * Df, h * Cq, h * Linv * Df, P.ts()));
    double beta2 = std::numeric_limits<double>::infinity(), beta1 = beta2, seen2 = 0.0;
    for (Index j : attenuated) beta2 = std::min(beta2, c2[static_cast<std::size_t>(j)]);
    const bool stacked = all_rows || opt.rdim > p;
    std::vector<double> g1 = free.fault_gain;
    const StateSpace F = all_rows ? free.Q
                                  : least_order_noise_free_rows(fp, opt, free, stacked ? opt.rdim - p : 1,
                                                                res.noise_free_detects, fdet, g1);
    for (Index j = 0; j < mf; ++j)
      if (free.detects[static_cast<std::size_t>(j)]) {
        beta1 = std::min(beta1, g1[static_cast<std::size_t>(j)]);
        seen2 = std::max(seen2, c2[static_cast<std::size_t>(j)]);
      }
    // Summed into one row: ||k q1 Gf~_j + (h Q2 Gf~_j)_1|| >= k ||q1 Gf~_j|| - ||h Q2 Gf~_j||.
    const double need = stacked ? beta2 : beta2 + seen2;
    const double k = beta1 > 0 && need > beta1 ? need / beta1 : 1.0;
    const Index n1 = F.order(), n2 = Q.order(), q1 = F.num_outputs(), q2 = Q.num_outputs();
    const Index rows = stacked ? q1 + q2 : q2;
    Matrix As = Matrix::Zero(n1 + n2, n1 + n2), Bs(n1 + n2, nr), Cs = Matrix::Zero(rows, n1 + n2), Ds = Matrix::Zero(rows, nr);
    As.topLeftCorner(n1, n1) = F.A();
    As.bottomRightCorner(n2, n2) = Q.A();
    Bs << F.B(), Q.B();
    Cs.topLeftCorner(q1, n1) = k * F.C();
    Cs.bottomRightCorner(q2, n2) += Q.C();
    Ds.topRows(q1) = k * F.D();
    Ds.bottomRows(q2) += Q.D();
    Q = row_system(As, Bs, Cs, Ds, P.ts());
    res.noise_free_rows = stacked ? q1 : 0;
  }
  Q = minimal_realization(Q, so).system;
  Q.set_inputs(G1.outputs());
  Q.set_outputs(numbered_signals("r", Q.num_outputs(), "r"));
  res.generator.Q = Q;
  finish(fp, opt, G1, res);
  res.coinner_error = res.suboptimal ? res.nan : coinner_error(attenuating_rows(res.performance.forms.Rw, res.noise_free_rows));
  // Step 6: the admissible noise level (afdsyn's gamma): ||Rw||_inf = gamma_level, gap unchanged.
  const double gw = res.performance.gamma_w;
  if (opt.gamma_level > 0.0 && gw > 0.0 && std::isfinite(gw)) {
    const double k = opt.gamma_level / gw;
    // The measures of the scaled generator form sums of squares of its gains and output-map
    // entries (the H-inf Hamiltonians: g^2 I - D'D, C'C, ...; Gramians), at most N = order + inputs
    // + outputs terms each: a largest gain or entry m with N m^2 > DBL_MAX overflows them (inf and
    // NaN reached the eigenvalue problems, faults read as undetected). Such a level is refused
    // before scaling; after it, a scaled result that lost a fault of the signature or a finite gain
    // (scaling by k > 0 changes neither) is the same overflow.
    const auto largest = [](const Matrix& M) { return M.size() ? M.cwiseAbs().maxCoeff() : 0.0; };
    double peak = std::max({gw, largest(Q.C()), largest(Q.D())});
    for (double g : res.performance.fault_gain)
      if (std::isfinite(g)) peak = std::max(peak, g);
    const auto overflow = [&](const std::string& why) {
      char head[96];
      std::snprintf(head, sizeof head, "gamma_level %.6g: the scaled generator overflows: ", opt.gamma_level);
      res.status = Status::failed;
      res.message = head + why;
      return res;
    };
    const Index terms = Q.order() + Q.num_inputs() + Q.num_outputs();
    const double square_limit = std::sqrt(std::numeric_limits<double>::max() / static_cast<double>(terms));
    if (!(k * peak <= square_limit)) {
      char why[200];
      std::snprintf(why, sizeof why,
                    "its largest gain or entry, %.6g, exceeds sqrt(DBL_MAX / %ld) = %.6g (its norms sum %ld squares: "
                    "order + inputs + outputs)",
                    k * peak, static_cast<long>(terms), square_limit, static_cast<long>(terms));
      return overflow(why);
    }
    const std::vector<int> signature = res.generator.signature;
    StateSpace Qs(Q.A(), Q.B(), k * Q.C(), k * Q.D(), Q.ts());
    Qs.set_states(Q.states());
    Qs.set_inputs(Q.inputs());
    Qs.set_outputs(Q.outputs());
    res.generator.Q = std::move(Qs);
    try {
      finish(fp, opt, G1, res);
    } catch (const NumericalError& e) {
      return overflow(e.what());
    }
    bool finite = std::isfinite(res.performance.gamma_w);
    for (double g : res.performance.fault_gain) finite = finite && std::isfinite(g);
    if (!finite || res.generator.signature != signature)
      return overflow("its measures lost a finite gain or a fault of the signature");
  }

  res.status = Status::solved;
  if (!res.performance.stable) {
    res.status = Status::failed;
    res.message = "the generator is not stable";
  } else if (res.suboptimal) {
    res.status = Status::solved_inaccurate;
    res.message = "non-standard case (Gw~ loses rank at infinity or on the boundary): regularized factorization, suboptimal";
  } else if (!(res.coinner_error <= kCoinnerBound)) {
    res.status = Status::solved_inaccurate;
    res.message = "Rw is co-inner only to " + std::to_string(res.coinner_error);
  } else if (rr.status != Status::solved) {
    res.status = Status::solved_inaccurate;
    res.message = "Riccati equation: " + rr.message;
  }
  // Every fault of `detect` in the weak structure of Rf.
  const std::vector<Index> fall = P.input_indices("f");
  for (std::size_t k = 0; k < fdet.size(); ++k) {
    const std::size_t pos = static_cast<std::size_t>(std::find(fall.begin(), fall.end(), fdet[k]) - fall.begin());
    if (!res.generator.signature[pos]) res.undetectable.push_back(detect[k]);
  }
  if (!res.undetectable.empty() && usable(res.status)) {
    res.status = Status::no_solution;
    res.message = "below FDtol in the optimal generator: ";
    for (std::size_t k = 0; k < res.undetectable.size(); ++k) res.message += (k ? ", " : "") + res.undetectable[k];
  }
  if (!fallback.empty()) res.message += (res.message.empty() ? "" : "; ") + fallback;
  if (!bound_note.empty()) res.message += (res.message.empty() ? "" : "; ") + bound_note;
  return res;
}

}  // namespace fdi

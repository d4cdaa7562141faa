#include "fdi/analysis/hinf_norm.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <vector>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/minimal_descriptor_realization.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/lapack.h"
#include "fdi/core/tolerance.h"

namespace fdi {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// Crossing frequencies (rad/s, >= 0, ascending) of the level gamma.
class LevelSet {
 public:
  LevelSet(const StateSpace& s, double imag_tol) : s_(s), imag_tol_(imag_tol) {
    const Index n = s.order();
    const double scale = tol::scale_of(s.A(), s.E());
    boundary_scale_ = std::max(scale, 1.0 / std::max(n, Index{1}));
  }

  std::vector<double> crossings(double gamma) const {
    std::vector<Complex> ev = eigenvalues(gamma);
    std::vector<double> w;
    for (const Complex& z : ev) {
      if (s_.is_discrete()) {
        const double r = std::abs(z);
        if (std::abs(r - 1.0) <= imag_tol_ * std::max(r, 1.0)) {
          const double th = std::abs(std::arg(z));
          w.push_back(th / s_.ts());
        }
      } else {
        const double size = std::max(std::abs(z), boundary_scale_ * tol::eps);
        if (std::abs(z.real()) <= imag_tol_ * size && z.imag() >= 0) w.push_back(z.imag());
      }
    }
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
    return w;
  }

 private:
  std::vector<Complex> eigenvalues(double g) const {
    const Index n = s_.order(), m = s_.num_inputs(), p = s_.num_outputs();
    std::vector<Complex> out;
    const Matrix& A = s_.A();
    const Matrix& B = s_.B();
    const Matrix& C = s_.C();
    const Matrix& D = s_.D();
    if (!s_.is_discrete() && !s_.is_descriptor()) {
      // Hamiltonian matrix when R = g^2 I - D'D is safely positive definite.
      const Matrix R = g * g * Matrix::Identity(m, m) - D.transpose() * D;
      Eigen::LLT<Matrix> llt(R);
      const double dmax = D.size() ? D.norm() : 0.0;
      if (llt.info() == Eigen::Success && g > (1.0 + 1e-3) * dmax) {
        const Matrix RiDtC = llt.solve(D.transpose() * C), RiBt = llt.solve(B.transpose());
        const Matrix Ar = A + B * RiDtC;
        Matrix H(2 * n, 2 * n);
        H << Ar, B * RiBt, -C.transpose() * (C + D * RiDtC), -Ar.transpose();
        CVector lam;
        lapack::eigenvalues(H, lam);
        out.assign(lam.data(), lam.data() + lam.size());
        return out;
      }
    }
    const Index N = 2 * n + m + p;
    Matrix M = Matrix::Zero(N, N), Nn = Matrix::Zero(N, N);
    const Matrix& E = s_.E();
    if (!s_.is_discrete()) {
      // columns [lambda, x, u, y]
      M.block(0, n, n, n) = A;
      M.block(0, 2 * n, n, m) = B;
      M.block(n, 0, n, n) = A.transpose();
      M.block(n, 2 * n + m, n, p) = C.transpose();
      M.block(2 * n, 0, m, n) = B.transpose();
      M.block(2 * n, 2 * n, m, m) = -g * Matrix::Identity(m, m);
      M.block(2 * n, 2 * n + m, m, p) = D.transpose();
      M.block(2 * n + m, n, p, n) = C;
      M.block(2 * n + m, 2 * n, p, m) = D;
      M.block(2 * n + m, 2 * n + m, p, p) = -g * Matrix::Identity(p, p);
      Nn.block(0, n, n, n) = E;
      Nn.block(n, 0, n, n) = -E.transpose();
    } else {
      // columns [x, lambda, u, y]
      M.block(0, 0, n, n) = A;
      M.block(0, 2 * n, n, m) = B;
      M.block(n, n, n, n) = E.transpose();
      M.block(2 * n, n, m, n) = B.transpose();
      M.block(2 * n, 2 * n, m, m) = -g * Matrix::Identity(m, m);
      M.block(2 * n, 2 * n + m, m, p) = D.transpose();
      M.block(2 * n + m, 0, p, n) = C;
      M.block(2 * n + m, 2 * n, p, m) = D;
      M.block(2 * n + m, 2 * n + m, p, p) = -g * Matrix::Identity(p, p);
      Nn.block(0, 0, n, n) = E;
      Nn.block(n, n, n, n) = A.transpose();
      Nn.block(n, 2 * n + m, n, p) = C.transpose();
    }
    CVector alpha;
    Vector beta;
    lapack::generalized_eigenvalues(M, Nn, alpha, beta);
    const double tinf = tol::infinite_eigenvalue(N);
    for (Index i = 0; i < N; ++i)
      if (beta(i) != 0.0 && std::abs(beta(i)) > tinf * std::abs(alpha(i)))
        out.push_back(alpha(i) / beta(i));
    return out;
  }

  const StateSpace& s_;
  double imag_tol_;
  double boundary_scale_ = 1.0;
};

}  // namespace

HinfResult hinf_norm(const StateSpace& sys, const HinfOptions& opt) {
  HinfResult r;
  const double rel = opt.rel_tol > 0 ? opt.rel_tol : tol::hinf_relative;
  const double itol = opt.imag_tol > 0 ? opt.imag_tol : 1e-6;
  const bool disc = sys.is_discrete();
  const Poles P = poles(sys);
  r.stable = is_stable(P, disc);
  if (P.infinite > 0 && !is_proper(sys)) {  // a polynomial part: unbounded at high frequency
    r.value = r.upper_bound = r.peak_frequency = kInf;
    r.stable = false;
    r.status = Status::solved;
    r.message = "improper: a pole at infinity";
    return r;
  }
  // The realization's finite poles decide stability on both paths (E = I and singular E), so a
  // hidden unstable mode gives an infinite norm whichever form the system is written in.
  if (!r.stable && !opt.allow_unstable) {
    r.value = r.upper_bound = kInf;
    r.status = Status::solved;  // the norm exists and is infinite
    r.message = "unstable: the H-infinity norm is infinite";
    return r;
  }
  if (P.infinite > 0) {  // proper with a singular E: on the minimal realization (E = I there)
    // The pencil's infinite eigenvalues would be sampled at high frequency, where the polynomial
    // parts that cancel in exact arithmetic (a decoupled improper plant) leave rounding errors
    // of the size of their coefficients times w^k.
    const StateSpace m = minimal_realization(sys).system;
    if (!m.is_descriptor()) return hinf_norm(m, opt);
  }
  // Poles on the boundary make the L-infinity norm infinite too.
  for (Index i = 0; i < P.finite.size(); ++i) {
    const Complex z = P.finite(i);
    const bool on = disc ? std::abs(std::abs(z) - 1.0) <= tol::stability_margin(1.0)
                         : std::abs(z.real()) <= tol::stability_margin(std::abs(z));
    if (on) {
      r.value = r.upper_bound = kInf;
      r.peak_frequency = disc ? std::abs(std::arg(z)) / sys.ts() : std::abs(z.imag());
      r.status = Status::solved;
      r.message = "a pole on the stability boundary";
      return r;
    }
  }
  if (sys.num_inputs() == 0 || sys.num_outputs() == 0) {
    r.value = r.upper_bound = 0.0;
    r.status = Status::solved;
    return r;
  }
  if (sys.order() == 0) {  // a static gain: sigma_max(D) at every frequency
    r.value = r.upper_bound = Eigen::JacobiSVD<Matrix>(sys.D()).singularValues()(0);
    r.peak_frequency = 0.0;
    r.status = Status::solved;
    return r;
  }
  const FrequencyResponse fr(sys);
  // Initial lower bound.
  double wmax_pole = 0.0;
  std::vector<double> cand;
  cand.push_back(0.0);
  for (Index i = 0; i < P.finite.size(); ++i) {
    const Complex z = P.finite(i);
    const double w = disc ? std::abs(std::arg(z)) / sys.ts() : std::abs(z);
    cand.push_back(w);
    if (!disc) cand.push_back(std::abs(z.imag()));
    wmax_pole = std::max(wmax_pole, w);
  }
  double g_lb = -1.0, w_lb = 0.0;
  auto consider = [&](double w) {
    const double s = fr.sigma_max(w);
    if (std::isfinite(s) && s > g_lb) {
      g_lb = s;
      w_lb = w;
    }
  };
  for (double w : cand) consider(w);
  if (disc) {
    consider(kPi / sys.ts());
  } else if (!sys.is_descriptor()) {
    const double sd = sigma_max(CMatrix(sys.D().cast<Complex>()));
    if (sd > g_lb) {
      g_lb = sd;
      w_lb = kInf;
    }
  } else {
    consider(1e6 * std::max(1.0, wmax_pole));
  }
  if (g_lb <= 0.0) {  // G is zero on the samples; test a tiny level
    g_lb = 0.0;
  }
  const LevelSet ls(sys, itol);
  int it = 0;
  bool certified = false;
  for (; it < opt.max_iterations; ++it) {
    const double level = g_lb > 0 ? (1.0 + 2.0 * rel) * g_lb : tol::eps * (1.0 + tol::scale_of(sys.B(), sys.C(), sys.D()));
    const std::vector<double> w = ls.crossings(level);
    if (w.empty()) {
      certified = true;
      r.upper_bound = level;
      break;
    }
    double best = g_lb, wbest = w_lb;
    std::vector<double> probe;
    for (std::size_t k = 0; k + 1 < w.size(); ++k) probe.push_back(0.5 * (w[k] + w[k + 1]));
    // Beyond the outermost crossing (a level set can be open to 0 or to infinity numerically).
    probe.push_back(w.front() * 0.5);
    probe.push_back(w.back() * 2.0 + 1.0);
    for (double pw : probe) {
      const double s = fr.sigma_max(pw);
      if (std::isfinite(s) && s > best) {
        best = s;
        wbest = pw;
      }
    }
    if (!(best > g_lb * (1.0 + rel))) {
      // No midpoint rises above the level: the crossings are numerical artefacts of a
      // (nearly) double eigenvalue at the peak.
      certified = true;
      r.upper_bound = level;
      break;
    }
    g_lb = best;
    w_lb = wbest;
  }
  r.iterations = it + 1;
  r.value = g_lb;
  r.peak_frequency = w_lb;
  r.status = Status::solved;
  if (!certified) {
    r.status = Status::solved_inaccurate;
    r.upper_bound = kInf;
    r.message = "iteration limit reached";
  }
  return r;
}

}  // namespace fdi

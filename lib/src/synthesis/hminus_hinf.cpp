#include "fdi/synthesis/hminus_hinf.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/pole_assignment.h"
#include "fdi/core/tolerance.h"
#include "sdp_status.h"

namespace fdi {
namespace {

using solvers::LinearForm;
using solvers::LmiProblem;
using solvers::SdpStatus;
using solvers::Strictness;
using solvers::Var;

constexpr double kHhInf = std::numeric_limits<double>::infinity();

// The plant data of the design: nominal matrices, the (u, d, w) columns at every vertex.
struct HhPlant {
  Index n = 0, ny = 0, nf = 0, nv = 0, q = 0;
  bool state = false;  // the plant state x is in the H-inf LMI (A or C uncertain)
  Matrix A0, C0, Bf0, Df0, Bu0v, Du0v;  // Bu0v, Du0v: the nominal u columns within (u, d, w), zeros elsewhere
  std::vector<Matrix> A, C, Bv, Dv;     // per vertex, (u, d, w) columns
  double w1 = 0.0, w2 = 0.0, gamma = 1.0;
};

// All decision matrices; a step makes some of them unknowns.
struct HhVars {
  Matrix P1, P2, Pr, Pi, Qr, Qi, L, V;
  double b = 0.0;  // beta^2
};

enum class HhKind { symmetric, skew, full };
struct HhUnknowns {
  std::vector<std::pair<Matrix HhVars::*, HhKind>> mats;
  Index size(const HhVars& v) const {
    Index m = 1;  // beta^2, last
    for (const auto& [p, k] : mats) {
      const Index r = (v.*p).rows(), c = (v.*p).cols();
      m += k == HhKind::symmetric ? r * (r + 1) / 2 : k == HhKind::skew ? r * (r - 1) / 2 : r * c;
    }
    return m;
  }
};

// x <-> the free matrices (symmetric: upper triangle by columns; skew: strict upper; full: column-major).
template <typename F>
void hh_walk(HhVars& v, const HhUnknowns& u, F&& f) {
  Index i = 0;
  for (const auto& [p, k] : u.mats) {
    Matrix& M = v.*p;
    for (Index c = 0; c < M.cols(); ++c)
      for (Index r = 0; r < M.rows(); ++r) {
        if ((k == HhKind::symmetric && r > c) || (k == HhKind::skew && r >= c)) continue;
        f(i++, M, r, c, k);
      }
  }
  f(i, v.L, -1, -1, HhKind::full);  // beta^2 (r = -1)
}
void hh_set(HhVars& v, const HhUnknowns& u, const Vector& x) {
  hh_walk(v, u, [&](Index i, Matrix& M, Index r, Index c, HhKind k) {
    if (r < 0) {
      v.b = x(i);
      return;
    }
    M(r, c) = x(i);
    if (k == HhKind::symmetric) M(c, r) = x(i);
    if (k == HhKind::skew) M(c, r) = -x(i);
  });
}
Vector hh_get(HhVars v, const HhUnknowns& u) {
  Vector x(u.size(v));
  hh_walk(v, u, [&](Index i, Matrix& M, Index r, Index c, HhKind) { x(i) = r < 0 ? v.b : M(r, c); });
  return x;
}

Matrix hh_embed(const CMatrix& H) {
  const Index N = H.rows();
  const CMatrix S = (H + H.adjoint()) / 2.0;
  Matrix R(2 * N, 2 * N);
  R << S.real(), -S.imag(), S.imag(), S.real();
  return R;
}

// Every LMI "F < 0" of the design at vars s, with the concave terms linearised at (Lk, Vk).
// Order: the vertex BRLs, P2 > 0, P1 > 0 (when the state is in), the H- LMI, Q >= 0 (nonstrict).
std::vector<Matrix> hh_assemble(const HhPlant& p, const HhVars& s, const Matrix& Lk, const Matrix& Vk) {
  std::vector<Matrix> F;
  const Index n = p.n, n1 = p.state ? n : 0, ns = n1 + n, nv = p.nv, q = p.q;
  Matrix Pm = Matrix::Zero(ns, ns);
  if (p.state) Pm.topLeftCorner(n, n) = s.P1;
  Pm.bottomRightCorner(n, n) = s.P2;
  const Matrix Ae = p.A0 - s.L * p.C0;
  for (std::size_t k = 0; k < p.A.size(); ++k) {
    Matrix Acl = Matrix::Zero(ns, ns), Bcl(ns, nv), Ccl(q, ns);
    const Matrix Bt = p.Bv[k] - p.Bu0v, Dt = p.Dv[k] - p.Du0v;
    if (p.state) {
      Acl.topLeftCorner(n, n) = p.A[k];
      Acl.bottomLeftCorner(n, n) = (p.A[k] - p.A0) - s.L * (p.C[k] - p.C0);
      Bcl.topRows(n) = p.Bv[k];
      Ccl.leftCols(n) = s.V * (p.C[k] - p.C0);
    }
    Acl.bottomRightCorner(n, n) = Ae;
    Bcl.bottomRows(n) = Bt - s.L * Dt;
    Ccl.rightCols(n) = s.V * p.C0;
    const Matrix PA = Pm * Acl, PB = Pm * Bcl, Dcl = s.V * Dt;
    Matrix G(ns + nv + q, ns + nv + q);
    G << PA + PA.transpose(), PB, Ccl.transpose(), PB.transpose(), -p.gamma * Matrix::Identity(nv, nv),
        Dcl.transpose(), Ccl, Dcl, -p.gamma * Matrix::Identity(q, q);
    F.push_back(G);
  }
  F.push_back(-s.P2);
  if (p.state) F.push_back(-s.P1);
  // H- (GKYP, middle frequency), linearised at (Nk, Kk).
  const Index nf = p.nf, m = n + nf;
  const auto stack = [&](const Matrix& L) {
    Matrix N(n, m);
    N << p.A0 - L * p.C0, p.Bf0 - L * p.Df0;
    return N;
  };
  Matrix CD(p.ny, m);
  CD << p.C0, p.Df0;
  const CMatrix N = stack(s.L).cast<Complex>(), Nk = stack(Lk).cast<Complex>();
  const CMatrix K = (s.V * CD).cast<Complex>(), Kk = (Vk * CD).cast<Complex>();
  CMatrix E = CMatrix::Zero(n, m);
  E.leftCols(n).setIdentity();
  const Complex j(0.0, 1.0);
  const CMatrix P = s.Pr.cast<Complex>() + j * s.Pi.cast<Complex>(), Q = s.Qr.cast<Complex>() + j * s.Qi.cast<Complex>();
  const double wc = 0.5 * (p.w1 + p.w2);
  CMatrix T = N.adjoint() * P * E + E.adjoint() * P * N - (Nk.adjoint() * Q * N + N.adjoint() * Q * Nk - Nk.adjoint() * Q * Nk) +
              j * wc * (N.adjoint() * Q * E - E.adjoint() * Q * N) - p.w1 * p.w2 * (E.adjoint() * Q * E) -
              (Kk.adjoint() * K + K.adjoint() * Kk - Kk.adjoint() * Kk);
  T.bottomRightCorner(nf, nf) += Complex(s.b, 0.0) * CMatrix::Identity(nf, nf);
  F.push_back(hh_embed(T));
  F.push_back(-hh_embed(Q));
  return F;
}

// -F - tau I has a Cholesky factor, tau = 100 eps max|F| N (rounding of the assembly).
bool hh_negative(const Matrix& F) {
  const Index N = F.rows();
  const double tau = 100.0 * tol::eps * std::max(F.cwiseAbs().maxCoeff(), tol::eps) * static_cast<double>(N);
  const Eigen::LLT<Matrix> llt(-F - tau * Matrix::Identity(N, N));
  return llt.info() == Eigen::Success;
}
bool hh_feasible(const HhPlant& p, const HhVars& s, const Matrix& Lk, const Matrix& Vk) {
  const std::vector<Matrix> F = hh_assemble(p, s, Lk, Vk);
  for (std::size_t b = 0; b + 1 < F.size(); ++b)  // Q >= 0 (the last) is nonstrict
    if (!F[b].allFinite() || !hh_negative(F[b])) return false;
  return F.back().allFinite();
}

HhPlant hh_plant(const ParameterPolytope& poly, const HminusHinfOptions& o) {
  const StateSpace& P0 = poly.nominal;
  if (P0.is_discrete()) throw std::invalid_argument("hminus_hinf_observer: the H- band condition is built for continuous-time plants");
  if (!(std::isfinite(o.w1) && std::isfinite(o.w2) && o.w1 >= 0.0 && o.w1 < o.w2))
    throw std::invalid_argument("hminus_hinf_observer: band: need 0 <= w1 < w2 < inf");
  if (o.max_iterations < 1) throw std::invalid_argument("hminus_hinf_observer: max_iterations must be >= 1");
  HhPlant p;
  p.n = P0.order();
  p.ny = P0.num_outputs();
  p.q = p.ny;
  p.state = poly.dynamic_uncertainty;
  p.w1 = o.w1;
  p.w2 = o.w2;
  p.gamma = o.gamma > 0 ? o.gamma : 1.0;
  const std::vector<Index> iu = P0.input_indices("u"), iff = P0.input_indices("f");
  std::vector<Index> iv = iu;
  for (const char* g : {"d", "w"})
    for (Index c : P0.input_indices(g)) iv.push_back(c);
  p.nf = static_cast<Index>(iff.size());
  p.nv = static_cast<Index>(iv.size());
  if (p.n == 0) throw std::invalid_argument("hminus_hinf_observer: the plant has no states");
  if (p.nf == 0 || p.nf > p.ny)
    throw std::invalid_argument("hminus_hinf_observer: faults: need 1 <= faults <= outputs (the H- index of a wider map is 0); " +
                                std::to_string(p.nf) + " faults, " + std::to_string(p.ny) + " outputs");
  if (p.nv == 0) throw std::invalid_argument("hminus_hinf_observer: inputs: no u, d or w input: nothing bounds the residual's scale");
  p.A0 = P0.A();
  p.C0 = P0.C();
  p.Bf0.resize(p.n, p.nf);
  p.Df0.resize(p.ny, p.nf);
  for (Index k = 0; k < p.nf; ++k) p.Bf0.col(k) = P0.B().col(iff[static_cast<std::size_t>(k)]), p.Df0.col(k) = P0.D().col(iff[static_cast<std::size_t>(k)]);
  p.Bu0v = Matrix::Zero(p.n, p.nv);
  p.Du0v = Matrix::Zero(p.ny, p.nv);
  for (std::size_t k = 0; k < iu.size(); ++k) p.Bu0v.col(static_cast<Index>(k)) = P0.B().col(iu[k]), p.Du0v.col(static_cast<Index>(k)) = P0.D().col(iu[k]);
  bool reaches = false;
  for (Index k = 0; k < poly.vertices(); ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    Matrix Bv(p.n, p.nv), Dv(p.ny, p.nv);
    for (Index c = 0; c < p.nv; ++c) Bv.col(c) = poly.B[s].col(iv[static_cast<std::size_t>(c)]), Dv.col(c) = poly.D[s].col(iv[static_cast<std::size_t>(c)]);
    reaches = reaches || (Bv - p.Bu0v).cwiseAbs().maxCoeff() > 0 || (Dv - p.Du0v).cwiseAbs().maxCoeff() > 0;
    p.A.push_back(poly.A[s]);
    p.C.push_back(poly.C[s]);
    p.Bv.push_back(std::move(Bv));
    p.Dv.push_back(std::move(Dv));
  }
  if (!reaches && !p.state)
    throw std::invalid_argument("hminus_hinf_observer: inputs: no u, d or w input reaches the residual at any vertex: the H-inf "
                                "bound does not bound the residual's scale");
  return p;
}

// The (u, d, w) -> r error system at vertex k (the H-inf channel), for the certificate by hinf_norm.
StateSpace hh_vertex_system(const HhPlant& p, std::size_t k, const Matrix& L, const Matrix& V) {
  const Index n = p.n, ns = (p.state ? n : 0) + n;
  Matrix A = Matrix::Zero(ns, ns), B(ns, p.nv), C(p.q, ns);
  const Matrix Bt = p.Bv[k] - p.Bu0v, Dt = p.Dv[k] - p.Du0v;
  if (p.state) {
    A.topLeftCorner(n, n) = p.A[k];
    A.bottomLeftCorner(n, n) = (p.A[k] - p.A0) - L * (p.C[k] - p.C0);
    B.topRows(n) = p.Bv[k];
    C.leftCols(n) = V * (p.C[k] - p.C0);
  }
  A.bottomRightCorner(n, n) = p.A0 - L * p.C0;
  B.bottomRows(n) = Bt - L * Dt;
  C.rightCols(n) = V * p.C0;
  return StateSpace(A, B, C, V * Dt);
}

StateSpace hh_fault_system(const HhPlant& p, const Matrix& L, const Matrix& V) {
  return StateSpace(p.A0 - L * p.C0, p.Bf0 - L * p.Df0, V * p.C0, V * p.Df0);
}

// One SDP of the scheme: the free unknowns `u` at the linearisation point (Lk, Vk) = (s.L, s.V).
struct HhSdp {
  LmiProblem problem;
  Var x;
  std::vector<bool> strict;
};
HhSdp hh_sdp(const HhPlant& p, const HhVars& s, const HhUnknowns& u, double box) {
  HhSdp h;
  const Matrix Lk = s.L, Vk = s.V;
  const Index m = u.size(s);
  HhVars v = s;
  hh_set(v, u, Vector::Zero(m));
  const std::vector<Matrix> F0 = hh_assemble(p, v, Lk, Vk);
  std::vector<std::vector<std::pair<Index, Eigen::SparseMatrix<double>>>> terms(F0.size());
  h.x = h.problem.add_matrix(m, 1, "x");
  for (Index i = 0; i < m; ++i) {
    hh_set(v, u, Vector::Unit(m, i));
    const std::vector<Matrix> Fi = hh_assemble(p, v, Lk, Vk);
    for (std::size_t b = 0; b < F0.size(); ++b) {
      const Matrix M = Fi[b] - F0[b];
      if (M.cwiseAbs().maxCoeff() == 0.0) continue;
      terms[b].emplace_back(h.x.offset + i, M.sparseView(0.0, 0.0));
    }
  }
  for (std::size_t b = 0; b < F0.size(); ++b) {
    if (terms[b].empty()) continue;  // constant here (fixed in this step): checked by hh_feasible
    const bool strict = b + 1 < F0.size();
    h.problem.add_lmi(F0[b].rows(), F0[b], std::move(terms[b]), strict ? Strictness::strict : Strictness::nonstrict, 0.0,
                      b + 2 < F0.size() ? "" : strict ? "H-" : "Q>=0");
    h.strict.push_back(strict);
  }
  for (Index i = 0; i + 1 < m; ++i) h.problem.set_bounds(h.x.offset + i, -box, box);
  Matrix c = Matrix::Zero(m, 1);
  c(m - 1, 0) = 1.0;
  h.problem.maximize(LinearForm().add(h.x, c));
  return h;
}

struct HhStart {
  HhPlant plant;
  HhVars vars;
  double box = 1e6;
};
HhStart hh_start(const ParameterPolytope& poly, const HminusHinfOptions& o) {
  HhStart st;
  st.plant = hh_plant(poly, o);
  const HhPlant& p = st.plant;
  const Index n = p.n;
  HhVars& v = st.vars;
  if (o.L0.size()) {
    if (o.L0.rows() != n || o.L0.cols() != p.ny || !o.L0.allFinite())
      throw std::invalid_argument("hminus_hinf_observer: L0 must be a finite n x ny matrix");
    v.L = o.L0;
  } else {
    const PoleAssignment pa = stabilize_by_injection(p.A0, p.C0, 0.0, -1.0);
    if (!usable(pa.status)) throw std::invalid_argument("hminus_hinf_observer: (A0, C0) is not detectable: " + pa.message);
    v.L = pa.K;
  }
  // V0 = c I with the largest vertex ||(u, d, w) -> r|| at V = I equal to gamma / 2: the
  // linearisation point of -K*K (the first step's V may be anything below it).
  // A vertex where the error system is unstable (the plant, when A or C is uncertain) is left out
  // of the scale; the first SDP then has no strictly feasible point and says so.
  double g = 0.0;
  const Matrix I = Matrix::Identity(p.q, p.ny);
  for (std::size_t k = 0; k < p.A.size(); ++k) {
    const HinfResult h = hinf_norm(hh_vertex_system(p, k, v.L, I));
    if (std::isfinite(h.value)) g = std::max(g, h.value);
  }
  v.V = (g > 0 ? 0.5 * p.gamma / g : 1.0) * I;
  v.P1 = Matrix::Zero(p.state ? n : 0, p.state ? n : 0);
  v.P2 = v.Pr = v.Pi = v.Qr = v.Qi = Matrix::Zero(n, n);
  v.b = 0.0;
  st.box = o.unknowns_box > 0 ? o.unknowns_box : 1e6;
  return st;
}

HhUnknowns hh_step_a(const HhPlant& p) {
  HhUnknowns u;
  if (p.state) u.mats.push_back({&HhVars::P1, HhKind::symmetric});
  u.mats.push_back({&HhVars::P2, HhKind::symmetric});
  u.mats.push_back({&HhVars::Pr, HhKind::symmetric});
  u.mats.push_back({&HhVars::Pi, HhKind::skew});
  u.mats.push_back({&HhVars::Qr, HhKind::symmetric});
  u.mats.push_back({&HhVars::Qi, HhKind::skew});
  u.mats.push_back({&HhVars::V, HhKind::full});
  return u;
}
HhUnknowns hh_step_b() {
  HhUnknowns u;
  u.mats.push_back({&HhVars::L, HhKind::full});
  u.mats.push_back({&HhVars::V, HhKind::full});
  return u;
}

double hh_sigma_min(const StateSpace& G, double w) {
  const CMatrix R = frequency_response(G, Complex(0.0, w));
  return Eigen::JacobiSVD<CMatrix>(R).singularValues().minCoeff();
}

}  // namespace

double hminus_index_grid(const StateSpace& G, double w1, double w2, int grid_points, double* at) {
  const int K = std::max(grid_points, 2);
  double best = kHhInf, where = w1;
  for (int k = 0; k < K; ++k) {
    const double w = k + 1 == K ? w2 : w1 + (w2 - w1) * k / (K - 1);
    const double s = hh_sigma_min(G, w);
    if (s < best) best = s, where = w;
  }
  if (at) *at = where;
  return best;
}

bool hminus_band_certified(const StateSpace& G, double w1, double w2, double level) {
  if (!(level > 0) || hh_sigma_min(G, w1) <= level || hh_sigma_min(G, w2) <= level) return false;
  const Matrix &A = G.A(), &B = G.B(), &C = G.C(), &D = G.D();
  const Index n = A.rows(), m = B.cols();
  const Matrix R = D.transpose() * D - level * level * Matrix::Identity(m, m);
  const Eigen::FullPivLU<Matrix> lu(R);
  if (!lu.isInvertible()) return false;
  Matrix H(2 * n, 2 * n), Bh(2 * n, m), Ch(m, 2 * n);
  H << A, Matrix::Zero(n, n), -C.transpose() * C, -A.transpose();
  Bh << B, -C.transpose() * D;
  Ch << D.transpose() * C, B.transpose();
  H -= Bh * lu.solve(Ch);
  const Eigen::EigenSolver<Matrix> es(H, false);
  if (es.info() != Eigen::Success) return false;
  constexpr double imag_tol = 1e-6;  // as hinf_norm's default
  for (Index i = 0; i < es.eigenvalues().size(); ++i) {
    const Complex l = es.eigenvalues()(i);
    const double w = std::abs(l.imag());
    if (std::abs(l.real()) <= imag_tol * std::max(1.0, std::abs(l)) && w >= w1 * (1 - imag_tol) && w <= w2 * (1 + imag_tol))
      return false;
  }
  return true;
}

solvers::LmiProblem hminus_hinf_first_problem(const ParameterPolytope& poly, const HminusHinfOptions& options) {
  const HhStart st = hh_start(poly, options);
  return hh_sdp(st.plant, st.vars, hh_step_a(st.plant), st.box).problem;
}

HminusHinfResult hminus_hinf_observer(const ParameterPolytope& poly, const HminusHinfOptions& options) {
  HminusHinfResult r;
  r.gamma_guaranteed = kHhInf;
  r.vertices = poly.vertices();
  r.w1 = options.w1;
  r.w2 = options.w2;
  HhStart st = hh_start(poly, options);
  const HhPlant& p = st.plant;
  {
    const solvers::LmiProblem first = hh_sdp(p, st.vars, hh_step_a(p), st.box).problem;
    double n2 = 0.0;
    for (const auto& l : first.lmis()) n2 += static_cast<double>(l.size) * static_cast<double>(l.size);
    const double m = static_cast<double>(first.num_scalars());
    check_robust_lmi_work(poly, m * m * n2, options.max_work, "robust-lmi --band");
  }
  r.gamma = p.gamma;
  r.state_in_lmi = p.state;
  // The same necessary condition as the robust filter's (robust_lmi.h): with the plant state in the
  // LMI, one Lyapunov matrix of the plant for all vertices; certified absent: no observer at any gamma.
  if (r.state_in_lmi) {
    PlantLyapunov pl = plant_common_lyapunov(poly);
    if (pl.status == Status::infeasible) {
      r.status = Status::infeasible;
      r.sdp_status = pl.sdp.status;
      r.message = pl.message;
      return r;
    }
  }
  HhVars cur = st.vars;
  bool have = false;  // cur is a strictly feasible point of the design's LMIs
  const double stall = tol::resolve(options.stall_tolerance, 1e-3);
  solvers::SdpOptions so = options.sdp;
  if (!(so.gap_tolerance > 0)) so.gap_tolerance = 1e-7;
  if (!(so.objective_scale > 0)) so.objective_scale = p.gamma * p.gamma;
  const HhUnknowns ua = hh_step_a(p), ub = hh_step_b();
  std::string last_message;
  double beta_prev = -kHhInf;
  for (int it = 0; it < options.max_iterations; ++it) {
    for (const HhUnknowns* u : {&ua, &ub}) {
      HminusHinfStep rec;
      rec.step = u == &ua ? 'A' : 'B';
      const double box = std::max(st.box, 2.0 * hh_get(cur, *u).head(u->size(cur) - 1).cwiseAbs().maxCoeff());
      HhSdp h = hh_sdp(p, cur, *u, box);
      solvers::SdpOptions s = so;
      s.x0 = have ? hh_get(cur, *u) : Vector();
      const solvers::SdpResult res = solvers::solve_sdp(h.problem, s);
      rec.status = res.status;
      rec.newton = res.ipopt_iterations;
      last_message = res.message;
      if (usable(detail::to_status(res.status)) && res.x.size() == h.problem.num_scalars()) {
        std::vector<const Vector*> cands{&res.x};
        for (auto c = res.path_x.rbegin(); c != res.path_x.rend(); ++c) cands.push_back(&*c);
        for (const Vector* x : cands) {
          if (x->size() != h.problem.num_scalars()) continue;
          HhVars v = cur;
          hh_set(v, *u, *x);
          if ((have && v.b < cur.b) || !hh_feasible(p, v, cur.L, cur.V)) continue;
          cur = v;
          have = true;
          rec.accepted = true;
          r.sdp_status = res.status;
          break;
        }
      }
      rec.beta = have ? std::sqrt(std::max(cur.b, 0.0)) : 0.0;
      r.steps.push_back(rec);
      if (!have) {
        r.status = res.status == SdpStatus::infeasible ? Status::infeasible : Status::failed;
        r.sdp_status = res.status;
        r.message = std::string("the first H-/H-inf SDP (step A, L fixed) has no usable strictly feasible point (") +
                    solvers::to_string(res.status) + "): " + res.message;
        return r;
      }
    }
    r.iterations = it + 1;
    const double beta = std::sqrt(std::max(cur.b, 0.0));
    if (it == 0) r.beta_initial = r.steps.front().beta;
    if (it > 0 && beta - beta_prev <= stall * std::max(beta_prev, tol::eps)) break;
    beta_prev = beta;
  }
  r.L = cur.L;
  r.V = cur.V;
  r.P1 = cur.P1;
  r.P2 = cur.P2;
  r.beta_lmi = std::sqrt(std::max(cur.b, 0.0));

  // Certificates of the gains as written.
  std::vector<Matrix> F = hh_assemble(p, cur, cur.L, cur.V);
  bool brl = true;
  for (std::size_t b = 0; b < p.A.size() + (p.state ? 2 : 1); ++b) brl = brl && hh_negative(F[b]);
  r.gamma_vertex_max = 0.0;
  for (std::size_t k = 0; k < p.A.size(); ++k)
    r.gamma_vertex_max = std::max(r.gamma_vertex_max, hinf_norm(hh_vertex_system(p, k, cur.L, cur.V)).value);
  const StateSpace Grf = hh_fault_system(p, cur.L, cur.V);
  const int K = options.grid_points > 0 ? options.grid_points : 2000;
  r.beta_grid = hminus_index_grid(Grf, p.w1, p.w2, K, &r.beta_frequency);
  r.sigma_w1 = hh_sigma_min(Grf, p.w1);
  r.sigma_w2 = hh_sigma_min(Grf, p.w2);
  for (double level : {r.beta_grid * (1.0 - 1e-6), r.beta_lmi}) {
    if (level > 0 && hminus_band_certified(Grf, p.w1, p.w2, level)) {
      r.beta = level;
      r.hamiltonian_certified = true;
      break;
    }
  }

  // The generator [y; u] -> r:  xh' = (A0 - L C0) xh + [L, Bu0 - L Du0] [y; u],  r = -V C0 xh + [V, -V Du0] [y; u].
  const StateSpace& P0 = poly.nominal;
  const std::vector<Index> iu = P0.input_indices("u");
  const Index n = p.n, ny = p.ny, nu = static_cast<Index>(iu.size());
  Matrix Bq(n, ny + nu), Dq(p.q, ny + nu);
  Bq << r.L, p.Bu0v.leftCols(nu) - r.L * p.Du0v.leftCols(nu);
  Dq << r.V, -r.V * p.Du0v.leftCols(nu);
  StateSpace Qs(p.A0 - r.L * p.C0, Bq, -r.V * p.C0, Dq);
  Signals in = P0.outputs();
  for (Index c : iu) in.push_back(P0.inputs()[static_cast<std::size_t>(c)]);
  Qs.set_inputs(std::move(in));
  Qs.set_outputs(numbered_signals("r", p.q, "r"));
  r.generator.name = "hminus_hinf";
  r.generator.Q = std::move(Qs);
  certify_generator(fault_plant(P0), r.generator, iu);

  std::ostringstream m;
  m << "beta " << r.beta << " (LMI " << r.beta_lmi << ", grid " << r.beta_grid << " at w = " << r.beta_frequency
    << ") with gamma " << p.gamma << " over " << r.vertices << " vertices after " << r.iterations << " iterations";
  if (brl && r.gamma_vertex_max <= p.gamma) {
    r.gamma_guaranteed = p.gamma;
    r.status = detail::to_status(r.sdp_status);
  } else {
    r.status = Status::failed;
    m << "; the vertex LMIs do not certify gamma at the final gains (vertex norm max " << r.gamma_vertex_max << ")";
  }
  if (usable(r.status) && !r.hamiltonian_certified) {
    r.status = Status::solved_inaccurate;
    r.beta = 0.0;
    m << "; the H- index is not certified on the band (Hamiltonian test failed at the grid minimum and at the LMI's beta)";
  }
  m << "; last solver message: " << last_message;
  r.message = m.str();
  return r;
}

}  // namespace fdi

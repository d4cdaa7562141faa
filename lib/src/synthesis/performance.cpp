#include "fdi/synthesis/performance.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/lapack.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/interconnect.h"

namespace fdi {

StateSpace generator_on_reads(const FaultPlant& fp, const StateSpace& Q) {
  const Index nr = static_cast<Index>(fp.reads.size());
  Matrix S = Matrix::Zero(Q.num_inputs(), nr);  // Q's inputs = S [y; u]
  for (Index k = 0; k < Q.num_inputs(); ++k) {
    const std::string& name = Q.inputs()[static_cast<std::size_t>(k)].name;
    const auto it = std::find(fp.reads.begin(), fp.reads.end(), name);
    if (it == fp.reads.end())
      throw std::invalid_argument("generator input '" + name + "' is not an output or control input of the plant");
    S(k, it - fp.reads.begin()) = 1.0;
  }
  StateSpace g = Q.is_descriptor() ? StateSpace(Q.A(), Q.E(), Q.B() * S, Q.C(), Q.D() * S, Q.ts())
                        : StateSpace(Q.A(), Q.B() * S, Q.C(), Q.D() * S, Q.ts());
  g.set_states(Q.states());
  g.set_outputs(Q.outputs());
  // The inputs as the plant names them (outputs y, then controls u).
  const StateSpace reads = plant_to_reads(fp, {});
  g.set_inputs(reads.outputs());
  return g;
}

// The cancellation certificate (header). Ordered real Schur form of the plant, unstable modes
// first: A = [U1 U2] [T11 T12; 0 T22] [U1 U2]', and X1 (nq x k) solving A_Q X1 - X1 T11 + B_Q C U1 = 0
// (Bartels-Stewart on the Schur forms of A_Q and T11; their spectra are disjoint, Q being stable).
// In the states (z1, z2, xQ - X1 z1), z = [U1 U2]' x, the series connection Q G reads
//     A_R = [T11 T12 0; 0 T22 0; 0 B_Q C U2 - X1 T12 A_Q],  B_R = [U1' B; U2' B; B_Q D - X1 U1' B],
//     C_R = [H1, D_Q C U2, C_Q],  D_R = D_Q D,  H1 = C_Q X1 + D_Q C U1,
// so z1 (the unstable modes) is unobservable exactly when H1 = 0, and then R is the rest.
CancellationCertificate cancellation_certificate(const StateSpace& G, const StateSpace& Q) {
  CancellationCertificate c;
  if (G.is_descriptor() || Q.is_descriptor()) {
    c.why = "a descriptor plant or generator";
    return c;
  }
  if (G.order() == 0 || Q.order() == 0) {
    c.why = "no plant or generator states";
    return c;
  }
  if (!is_stable(Q)) {
    c.why = "Q is not stable";
    return c;
  }
  Matrix T, U, Tq, Uq;
  if (!lapack::real_schur(G.A(), T, U) || !lapack::real_schur(Q.A(), Tq, Uq)) {
    c.why = "no Schur form";
    return c;
  }
  const Index n = T.rows(), nq = Q.order();
  const bool disc = G.is_discrete();
  std::vector<int> sel(static_cast<std::size_t>(n), 0);
  Index k = 0;
  for (Index i = 0; i < n; ++i) {
    const bool pair = i + 1 < n && T(i + 1, i) != 0.0;
    const double re = T(i, i), im = pair ? std::sqrt(std::abs(T(i, i + 1) * T(i + 1, i))) : 0.0;
    const double mag = std::hypot(re, im);
    const bool unstable = disc ? !(mag < 1.0 - tol::stability_margin(1.0)) : !(re < -tol::stability_margin(mag));
    for (Index j = i; j <= i + (pair ? 1 : 0); ++j) sel[static_cast<std::size_t>(j)] = unstable ? 1 : 0;
    if (unstable) k += pair ? 2 : 1;
    if (pair) ++i;
  }
  c.unstable_modes = k;
  if (k == 0) {
    c.why = "the plant has no unstable mode";
    return c;
  }
  if (!lapack::reorder_schur(T, U, sel)) {
    c.why = "the Schur form could not be reordered";
    return c;
  }
  const Matrix T11 = T.topLeftCorner(k, k), T12 = T.topRightCorner(k, n - k), T22 = T.bottomRightCorner(n - k, n - k);
  const Matrix U1 = U.leftCols(k), U2 = U.rightCols(n - k);
  const Matrix C1 = G.C() * U1, C2 = G.C() * U2, B1 = U1.transpose() * G.B(), B2 = U2.transpose() * G.B();
  const Matrix BC1 = Q.B() * C1, DC1 = Q.D() * C1;
  Matrix Y = -(Uq.transpose() * BC1);  // Tq Y - Y T11 = -Uq' B_Q C1, X1 = Uq Y
  double scale = 1.0;
  if (!lapack::sylvester_quasi_triangular('N', 'N', -1, Tq, T11, Y, scale) || !(scale > 0)) {
    c.why = "the Sylvester equation is singular";
    return c;
  }
  const Matrix X1 = Uq * (Y / scale);
  if (!X1.allFinite()) {
    c.why = "the Sylvester solution is not finite";
    return c;
  }
  const double level = tol::cancellation * static_cast<double>(n + nq) * tol::eps;
  const double nx = X1.norm();
  c.sylvester = (Q.A() * X1 - X1 * T11 + BC1).norm() /
                (level * (Q.A().norm() * nx + nx * T11.norm() + BC1.norm()) + std::numeric_limits<double>::min());
  const Matrix H1 = Q.C() * X1 + DC1;
  const double ncq = Q.C().norm();
  c.worst_mode = 0.0;
  for (Index i = 0; i < k; ++i) {
    const double bound = level * (ncq * X1.col(i).norm() + DC1.col(i).norm()) + std::numeric_limits<double>::min();
    c.worst_mode = std::max(c.worst_mode, H1.col(i).norm() / bound);
  }
  {
    Matrix Z(nq + C1.rows(), k);
    Z << X1, C1;
    const Eigen::JacobiSVD<Matrix> zs(Z, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Vector& sv = zs.singularValues();
    const double ncd = std::sqrt(ncq * ncq + Q.D().squaredNorm());
    // k > nq + rows(C U1): the thin SVD has fewer than k singular values, Z a right nullspace.
    if (sv.size() == k && sv(k - 1) > tol::rank(Z.rows(), Z.cols(), sv(0)))
      c.joint = (H1 * zs.matrixV() * sv.cwiseInverse().asDiagonal() * zs.matrixU().transpose()).norm() /
                (level * ncd + std::numeric_limits<double>::min());
    else
      c.joint = std::numeric_limits<double>::infinity();
  }
  if (!(c.sylvester <= 1.0)) {
    c.why = "Sylvester residual " + std::to_string(c.sylvester) + " times its rounding level";
    return c;
  }
  if (!(c.worst_mode <= 1.0)) {
    c.why = "an unstable mode reaches r at " + std::to_string(c.worst_mode) + " times its rounding level";
    return c;
  }
  const Index ns = n - k, m = G.num_inputs();
  Matrix Ar = Matrix::Zero(ns + nq, ns + nq), Br(ns + nq, m), Cr(Q.num_outputs(), ns + nq);
  Ar.topLeftCorner(ns, ns) = T22;
  Ar.bottomLeftCorner(nq, ns) = Q.B() * C2 - X1 * T12;
  Ar.bottomRightCorner(nq, nq) = Q.A();
  Br << B2, Q.B() * G.D() - X1 * B1;
  Cr << Q.D() * C2, Q.C();
  StateSpace R(Ar, Br, Cr, Q.D() * G.D(), Q.ts());
  if (ns == 0) R.set_states(Q.states());
  R.set_inputs(G.inputs());
  R.set_outputs(Q.outputs());
  c.accepted = true;
  c.form = std::move(R);
  return c;
}

namespace {

// The minimal realization of a block, certified against the product of frequency responses: at a
// few points off the stability boundary, ||R(l) - Q(l) G(l)||_F <= kInternalFormCheck ||Q(l)||_F
// ||G(l)||_F (header). A realization that fails (the staircase cut a mode that carries part of the
// map: a stiff Q whose system matrix is 1e11 while the block is 1e-2) is replaced by `full`, the
// unreduced realization of the same map.
StateSpace certified_minimal_form(const StateSpace& full, const StateSpace& G, const StateSpace& Q,
                                  const StaircaseOptions& so) {
  StateSpace R = minimal_realization(full, so).system;
  if (R.order() == full.order()) return R;
  const double base = Q.is_discrete() ? 0.5 : 1.0;
  const Complex pts[] = {Complex(0.37 * base, 1.3 * base), Complex(-0.21 * base, 2.9 * base),
                         Complex(1.7 * base, 0.45 * base), Complex(0.05, 7.1)};
  const FrequencyResponse fq(Q), fg(G), fr(R);
  for (const Complex& s0 : pts) {
    const Complex l = Q.is_discrete() ? std::exp(s0 * 0.3) : s0;
    const CMatrix q = fq.at(l), g = fg.at(l);
    if (!q.allFinite() || !g.allFinite()) continue;  // l at a pole: no information there
    const CMatrix r = fr.at(l);
    if (!r.allFinite() || !((r - q * g).norm() <= kInternalFormCheck * q.norm() * g.norm())) return full;
  }
  return R;
}

}  // namespace

InternalForms internal_forms(const FaultPlant& fp, const StateSpace& Q, double tol) {
  if (Q.num_inputs() != static_cast<Index>(fp.reads.size()))
    throw std::invalid_argument("internal_forms: Q must read the " + std::to_string(fp.reads.size()) +
                                " outputs and controls of the plant (generator_on_reads)");
  StaircaseOptions so;
  so.tol = tol;
  InternalForms f;
  StateSpace* blocks[] = {&f.Ru, &f.Rd, &f.Rw, &f.Rf};
  const char* groups[] = {"u", "d", "w", "f"};
  const bool q_stable = Q.order() == 0 || is_stable(Q);
  for (int b = 0; b < 4; ++b) {
    const std::vector<Index> cols = fp.plant.input_indices(groups[b]);
    if (cols.empty()) {
      *blocks[b] = StateSpace::gain(Matrix::Zero(Q.num_outputs(), 0), Q.ts());
      continue;
    }
    const StateSpace G = plant_to_reads(fp, cols);
    *blocks[b] = certified_minimal_form(series(G, Q), G, Q, so);
    // Cancelled plant modes the staircase kept (header): the form on Q's own states, when its
    // certificate holds and it is stable.
    if (q_stable && blocks[b]->order() > 0 && !is_stable(*blocks[b])) {
      const CancellationCertificate c = cancellation_certificate(G, Q);
      if (c.accepted && (c.form.order() == 0 || is_stable(c.form))) *blocks[b] = certified_minimal_form(c.form, G, Q, so);
    }
  }
  return f;
}

StateSpace plant_in_domain_of(const StateSpace& plant, const StateSpace& Q, const DiscretizeOptions& d) {
  if (plant.is_discrete() == Q.is_discrete()) {
    if (plant.is_discrete() && !tol::same_sample_time(plant.ts(), Q.ts()))
      throw std::invalid_argument("the generator's sample time " + std::to_string(Q.ts()) + " s differs from the plant's " +
                                  std::to_string(plant.ts()) + " s");
    return plant;
  }
  if (plant.is_discrete())
    throw std::invalid_argument("a continuous-time generator of a discrete-time plant");
  return c2d(plant, Q.ts(), d);
}

namespace {

struct Norm {
  double value = 0.0;
  bool stable = true;
  Status status = Status::solved;
};

// H-inf norm, or the L-inf norm of an unstable system (stable = false); 0 for an empty map.
Norm norm_of(const StateSpace& G, const HinfOptions& base) {
  Norm n;
  if (G.num_inputs() == 0 || G.num_outputs() == 0) return n;
  HinfOptions o = base;
  o.allow_unstable = true;
  const HinfResult h = hinf_norm(G, o);
  n.value = h.value;
  n.stable = h.stable;
  n.status = h.status;
  return n;
}

std::vector<Index> all_rows(const StateSpace& G) {
  std::vector<Index> r(static_cast<std::size_t>(G.num_outputs()));
  std::iota(r.begin(), r.end(), Index{0});
  return r;
}

}  // namespace

ModelMatchingError model_matching_error(const InternalForms& forms, const StateSpace& Mr, const HinfOptions& opt) {
  const StateSpace& Rf = forms.Rf;
  if (Mr.num_outputs() != Rf.num_outputs() || Mr.num_inputs() != Rf.num_inputs())
    throw std::invalid_argument("model_matching_error: the reference is " + std::to_string(Mr.num_outputs()) + " x " +
                                std::to_string(Mr.num_inputs()) + ", Rf is " + std::to_string(Rf.num_outputs()) + " x " +
                                std::to_string(Rf.num_inputs()));
  if (!same_domain(Rf, Mr)) throw std::invalid_argument("model_matching_error: the reference and the forms are in different domains");
  ModelMatchingError r;
  const StateSpace neg = Mr.with_matrices(Mr.A(), Mr.E(), -Mr.B(), Mr.C(), -Mr.D());
  const StateSpace Ef = parallel(Rf, neg);
  const Norm nf = norm_of(Ef, opt);
  r.error_f = nf.value;
  r.stable = nf.stable;
  r.status = nf.status;
  if (forms.Rw.num_inputs() > 0) {
    const Norm n = norm_of(hconcat(Ef, forms.Rw), opt);
    r.error = n.value;
    r.stable = r.stable && n.stable;
    if (n.status != Status::solved) r.status = n.status;
  } else {
    r.error = r.error_f;
  }
  return r;
}

PerformanceResult generator_performance(const FaultPlant& fp, const StateSpace& Q0, const std::vector<int>& signature,
                                        const PerformanceOptions& opt) {
  if (signature.size() != fp.faults.size())
    throw std::invalid_argument("generator_performance: signature has " + std::to_string(signature.size()) +
                                " entries for " + std::to_string(fp.faults.size()) + " faults");
  if (!same_domain(fp.plant, Q0))
    throw std::invalid_argument("generator_performance: the plant and the generator are in different domains (plant_in_domain_of)");
  for (double w : opt.freqs)
    if (!std::isfinite(w) || w < 0) throw std::invalid_argument("generator_performance: frequencies must be finite and >= 0");
  PerformanceResult r;
  const StateSpace Q = generator_on_reads(fp, Q0);
  r.forms = internal_forms(fp, Q, opt.tol);
  bool inaccurate = false;
  std::string unstable = is_stable(Q) ? "" : "Q";
  auto take = [&](const Norm& n, const char* what) {
    if (!n.stable && unstable.find(what) == std::string::npos) unstable += (unstable.empty() ? "" : ", ") + std::string(what);
    inaccurate = inaccurate || n.status != Status::solved;
    return n.value;
  };
  r.q_norm = take(norm_of(Q, opt.hinf), "Q");
  r.exact_u = take(norm_of(r.forms.Ru, opt.hinf), "Ru");
  r.exact_d = take(norm_of(r.forms.Rd, opt.hinf), "Rd");
  r.gamma_w = take(norm_of(r.forms.Rw, opt.hinf), "Rw");
  const StateSpace& Rf = r.forms.Rf;
  const std::vector<Index> rows = all_rows(Rf);
  for (Index j = 0; j < Rf.num_inputs(); ++j) r.fault_gain.push_back(take(norm_of(Rf.subsystem(rows, {j}), opt.hinf), "Rf"));
  if (!opt.freqs.empty()) {
    const FrequencyResponse fr(Rf);
    r.fault_gain_freq.assign(static_cast<std::size_t>(Rf.num_inputs()), 0.0);
    for (double w : opt.freqs) {
      const CMatrix G = fr.at_frequency(w);
      for (Index j = 0; j < Rf.num_inputs(); ++j) {
        const double g = G.col(j).allFinite() ? G.col(j).norm() : std::numeric_limits<double>::infinity();
        double& x = r.fault_gain_freq[static_cast<std::size_t>(j)];
        x = std::max(x, g);
      }
    }
  }
  const std::vector<double>& gains = opt.freqs.empty() ? r.fault_gain : r.fault_gain_freq;
  for (std::size_t j = 0; j < signature.size(); ++j) {
    if (signature[j]) {
      r.beta = std::isnan(r.beta) ? gains[j] : std::min(r.beta, gains[j]);
      r.hinf_max = std::isnan(r.hinf_max) ? gains[j] : std::max(r.hinf_max, gains[j]);
    } else {
      r.hinf_max_off = std::max(r.hinf_max_off, r.fault_gain[j]);
    }
  }
  if (!std::isnan(r.beta)) {
    r.gap = r.gamma_w > 0 ? r.beta / r.gamma_w : std::numeric_limits<double>::infinity();
    r.fscond = r.beta > 0 ? r.hinf_max / r.beta : std::numeric_limits<double>::infinity();
  }
  r.stable = unstable.empty();
  if (!r.stable) {
    r.status = Status::solved_inaccurate;
    r.message = "unstable (" + unstable + "): the norms are L-infinity norms (the H-infinity norms are infinite)";
  } else if (inaccurate) {
    r.status = Status::solved_inaccurate;
    r.message = "an H-infinity norm did not reach its certified accuracy";
  } else {
    r.status = Status::solved;
  }
  return r;
}

}  // namespace fdi

#include "fdi/synthesis/performance.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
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

namespace {

// R = Q G on Q's own states (header): with X solving A_Q X - X A + B_Q C = 0 (Bartels-Stewart on
// the real Schur forms), the series connection in the states (x, xQ - X x) is
//     A_R = [A 0; 0 A_Q], B_R = [B; B_Q D - X B], C_R = [C_Q X + D_Q C, C_Q], D_R = D_Q D,
// so the plant's states are unobservable exactly when C_Q X + D_Q C = 0, and R = (A_Q, B_Q D - X B,
// C_Q, D_Q D). Accepted when both equation residuals are at the rank tolerance of their terms:
//     ||A_Q X - X A + B_Q C|| <= tol::rank(nq, n, ||A_Q|| ||X|| + ||X|| ||A|| + ||B_Q C||),
//     ||C_Q X + D_Q C||       <= tol::rank(p, n, ||C_Q|| ||X|| + ||D_Q C||)        (Frobenius norms).
// Empty for a descriptor plant or generator, a plant without states, or a residual above the bound.
std::optional<StateSpace> form_on_generator_states(const StateSpace& G, const StateSpace& Q) {
  if (G.is_descriptor() || Q.is_descriptor() || G.order() == 0 || Q.order() == 0) return std::nullopt;
  Matrix T, U, Tq, Uq;
  if (!lapack::real_schur(G.A(), T, U) || !lapack::real_schur(Q.A(), Tq, Uq)) return std::nullopt;
  const Matrix BC = Q.B() * G.C(), DC = Q.D() * G.C();
  Matrix Y = -(Uq.transpose() * BC) * U;  // Tq Y - Y T = -Uq' B_Q C U, X = Uq Y U'
  double scale = 1.0;
  if (!lapack::sylvester_quasi_triangular('N', 'N', -1, Tq, T, Y, scale) || !(scale > 0)) return std::nullopt;
  const Matrix X = Uq * (Y / scale) * U.transpose();
  if (!X.allFinite()) return std::nullopt;
  const double nx = X.norm();
  const double sylvester = (Q.A() * X - X * G.A() + BC).norm();
  const double hidden = (Q.C() * X + DC).norm();
  if (!(sylvester <= tol::rank(Q.order(), G.order(), Q.A().norm() * nx + nx * G.A().norm() + BC.norm())) ||
      !(hidden <= tol::rank(Q.num_outputs(), G.order(), Q.C().norm() * nx + DC.norm())))
    return std::nullopt;
  StateSpace R(Q.A(), Q.B() * G.D() - X * G.B(), Q.C(), Q.D() * G.D(), Q.ts());
  R.set_states(Q.states());
  R.set_inputs(G.inputs());
  R.set_outputs(Q.outputs());
  return R;
}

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
      const std::optional<StateSpace> r = form_on_generator_states(G, Q);
      if (r && (r->order() == 0 || is_stable(*r))) *blocks[b] = certified_minimal_form(*r, G, Q, so);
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

#include "fdi/synthesis/performance.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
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

InternalForms internal_forms(const FaultPlant& fp, const StateSpace& Q, double tol) {
  if (Q.num_inputs() != static_cast<Index>(fp.reads.size()))
    throw std::invalid_argument("internal_forms: Q must read the " + std::to_string(fp.reads.size()) +
                                " outputs and controls of the plant (generator_on_reads)");
  StaircaseOptions so;
  so.tol = tol;
  InternalForms f;
  StateSpace* blocks[] = {&f.Ru, &f.Rd, &f.Rw, &f.Rf};
  const char* groups[] = {"u", "d", "w", "f"};
  for (int b = 0; b < 4; ++b) {
    const std::vector<Index> cols = fp.plant.input_indices(groups[b]);
    *blocks[b] = cols.empty() ? StateSpace::gain(Matrix::Zero(Q.num_outputs(), 0), Q.ts())
                              : minimal_realization(series(plant_to_reads(fp, cols), Q), so).system;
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

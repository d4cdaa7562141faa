// Internal: the generator of the model-matching designs of this layer (model_matching.cpp,
// approximate_model_matching.cpp) and its certificates: the internal form by series connection
// with the plant, the weak/strong structure of Rf, the performance measures (performance.h) for
// the signature `used`, the fault gains, the decoupling residual against G1 = [Gu Gd; I 0], and
// the updated reference M Mr (Mr with the generator's output names; Mr itself when M = I).
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/poles.h"
#include "fdi/analysis/standardize.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/interconnect.h"
#include "fdi/synthesis/performance.h"
#include "fdi/synthesis/residual_generator.h"
#include "fdi/synthesis/structure_matrix.h"

namespace fdi::detail {

// A standard realization of a proper system (an invertible or index-one E eliminated); false with
// the reason when E cannot be eliminated.
inline bool matching_to_standard(StateSpace& s, double tol, std::string& why) {
  if (!s.is_descriptor()) return true;
  const Standardized st = standardize(s, tol);
  if (!usable(st.status)) {
    why = st.message;
    return false;
  }
  s = st.system;
  return true;
}

// The reference of a model-matching design, checked (one input per plant fault, at least one
// output, the plant's domain, proper, stable: std::invalid_argument prefixed by `who` otherwise)
// and standardized, with the faults it references (its columns above the rank tolerance of its
// largest column; none: invalid_argument): the designs' signature.
struct MatchingReference {
  StateSpace Mr;
  std::vector<int> used;
};
inline MatchingReference matching_reference(const StateSpace& P, const StateSpace& Mr0, Index mf, const std::string& who) {
  if (mf == 0) throw std::invalid_argument(who + ": the plant has no faults");
  if (Mr0.num_inputs() != mf || Mr0.num_outputs() == 0)
    throw std::invalid_argument(who + ": Mr must have one input per plant fault (" + std::to_string(mf) +
                                ") and at least one output; it is " + std::to_string(Mr0.num_outputs()) + " x " +
                                std::to_string(Mr0.num_inputs()));
  if (!same_domain(P, Mr0)) throw std::invalid_argument(who + ": Mr and the plant are in different domains");
  MatchingReference ref{Mr0, {}};
  std::string why;
  if (!matching_to_standard(ref.Mr, 0.0, why)) throw std::invalid_argument(who + ": Mr is not proper: " + why);
  if (ref.Mr.order() > 0 && !is_stable(ref.Mr)) throw std::invalid_argument(who + ": Mr is not stable");
  const Index q = ref.Mr.num_outputs();
  const std::vector<double> cols = column_norms(ref.Mr);
  const double scale = *std::max_element(cols.begin(), cols.end());
  ref.used.assign(static_cast<std::size_t>(mf), 0);
  for (Index j = 0; j < mf; ++j)
    ref.used[static_cast<std::size_t>(j)] = cols[static_cast<std::size_t>(j)] > tol::rank(q, mf, std::max(scale, 1.0)) ? 1 : 0;
  if (std::find(ref.used.begin(), ref.used.end(), 1) == ref.used.end())
    throw std::invalid_argument(who + ": Mr is zero (no fault to match)");
  return ref;
}

struct MatchingForms {
  PerformanceResult performance;
  StateSpace Mr_sig, MMr;  // Mr and M Mr with the residual names of rg.Rf
};

// rg.Q set; fills rg's internal form, signature (= used), strong signature, fault gains and
// decoupling residual.
inline MatchingForms matching_generator(const FaultPlant& fp, ResidualGenerator& rg, const std::vector<int>& used,
                                        const StateSpace& G1, const StateSpace& Mr, const StateSpace& M, bool identity_factor,
                                        double tol) {
  MatchingForms out;
  internal_form(fp, rg, tol);
  out.performance = generator_performance(fp, rg.Q, used);
  // A block that kept cancelled plant modes: the form the measures certified on Q's states
  // (performance.h).
  const InternalForms& fm = out.performance.forms;
  if (rg.Rf.order() > 0 && !is_stable(rg.Rf) && (fm.Rf.order() == 0 || is_stable(fm.Rf))) rg.Rf = fm.Rf;
  if (rg.Rw.order() > 0 && !is_stable(rg.Rw) && (fm.Rw.order() == 0 || is_stable(fm.Rw))) rg.Rw = fm.Rw;
  rg.signature = used;
  const FaultStructure fs = fault_structure(rg.Rf, rg.Q, plant_to_reads(fp, fp.plant.input_indices("f")));
  rg.strong_signature = fs.strong;
  rg.fault_gain = out.performance.fault_gain;
  rg.fault_dc_gain.assign(rg.fault_gain.size(), 0.0);
  if (const auto g0 = dc_gain(rg.Rf))
    for (Index j = 0; j < g0->cols(); ++j) rg.fault_dc_gain[static_cast<std::size_t>(j)] = g0->col(j).norm();
  rg.decoupling_residual = decoupling_residual(rg.Q, G1);
  out.Mr_sig = Mr;
  out.Mr_sig.set_outputs(rg.Rf.outputs());
  out.MMr = identity_factor ? out.Mr_sig : series(out.Mr_sig, M);
  return out;
}

}  // namespace fdi::detail

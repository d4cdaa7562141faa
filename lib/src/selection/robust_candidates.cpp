#include "fdi/selection/robust_candidates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "fdi/analysis/dc_gain.h"

namespace fdi {

RobustCandidatePlan plan_robust_candidates(const Model& model, const RobustCandidateOptions& options) {
  RobustCandidatePlan plan;
  plan.poly = parameter_polytope(model);
  const std::size_t nf = plan.poly.nominal.input_indices("f").size();
  plan.subsets.push_back(std::vector<int>(nf, 1));
  if (nf >= 2)
    for (std::size_t j = 0; j < nf; ++j) {
      std::vector<int> one(nf, 0);
      one[j] = 1;
      plan.subsets.push_back(std::move(one));
    }
  plan.work_per_filter = robust_lmi_work(plan.poly, plan.poly.nominal.num_outputs(), 0, false);
  plan.work = plan.work_per_filter * static_cast<double>(plan.subsets.size());
  plan.max_work = options.max_work > 0 ? options.max_work : kMaxRobustLmiWork;
  check_robust_lmi_work(plan.poly, plan.work, plan.max_work,
                        "select --include robust-lmi (" + std::to_string(plan.subsets.size()) + " SDPs of work " +
                            std::to_string(plan.work_per_filter) + " each)");
  return plan;
}

namespace {

// The generator as the selection sees it: certified on the selection plant (normalised faults),
// the DC gains of its fault map, scaled so that its smallest gain over the faults it was designed
// to detect (`mask`, as exact_detection's min_gain_one scales over `detect`; the others were
// disturbances to it) is 1. Returns the scale (0: no designed fault reaches r).
double selection_generator(const FaultPlant& fp, ResidualGenerator& g, const std::vector<int>& mask) {
  certify_generator(fp, g, fp.plant.input_indices("u"));
  g.fault_dc_gain.assign(g.fault_gain.size(), 0.0);
  if (const auto g0 = dc_gain(g.Rf))
    for (Index j = 0; j < g0->cols(); ++j) g.fault_dc_gain[static_cast<std::size_t>(j)] = g0->col(j).norm();
  double gmin = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < g.signature.size() && j < g.fault_gain.size(); ++j)
    if (g.signature[j] && j < mask.size() && mask[j]) gmin = std::min(gmin, g.fault_gain[j]);
  if (!(gmin > 0) || !std::isfinite(gmin)) return 0.0;
  const double s = 1.0 / gmin;
  g.Q = g.Q.with_matrices(g.Q.A(), g.Q.E(), g.Q.B(), s * g.Q.C(), s * g.Q.D());
  g.Rf = g.Rf.with_matrices(g.Rf.A(), g.Rf.E(), g.Rf.B(), s * g.Rf.C(), s * g.Rf.D());
  if (g.Rw.num_outputs() > 0) g.Rw = g.Rw.with_matrices(g.Rw.A(), g.Rw.E(), g.Rw.B(), s * g.Rw.C(), s * g.Rw.D());
  for (double& x : g.fault_gain) x *= s;
  for (double& x : g.fault_dc_gain) x *= s;
  return s;
}

std::string subset_text(const std::vector<int>& mask, const std::vector<std::string>& faults) {
  std::string s;
  for (std::size_t j = 0; j < mask.size() && j < faults.size(); ++j)
    if (mask[j]) s += (s.empty() ? "" : ",") + faults[j];
  return "{" + s + "}";
}

}  // namespace

RobustCandidates robust_lmi_candidates(const Model& model, const FaultPlant& fp, const RobustCandidatePlan& plan,
                                       Index first_index, const BatchOptions& opt, const RobustCandidateOptions& options) {
  RobustCandidates out;
  const ParameterPolytope& poly = plan.poly;
  const Matrix M0 = default_reference(poly);  // empty: a pole at DC (robust_lmi_filter reports it)
  std::size_t done = 0;
  std::vector<int> all_signature;  // of the all-faults filter (plan.subsets[0])
  for (const std::vector<int>& mask : plan.subsets) {
    const bool all_faults = std::all_of(mask.begin(), mask.end(), [](int v) { return v != 0; });
    if (opt.cancel && opt.cancel->load()) {
      out.cancelled = true;
      return out;
    }
    RobustCandidateAttempt at;
    at.faults = mask;
    RobustLmiOptions o;
    o.sdp = options.sdp;
    o.max_work = plan.max_work;  // the plan checked the sum; one SDP is below it
    o.coupled = false;
    if (M0.size()) {
      o.Mr = M0;
      for (std::size_t j = 0; j < mask.size(); ++j)
        if (!mask[j]) o.Mr.col(static_cast<Index>(j)).setZero();
    }
    RobustLmiResult r = robust_lmi_filter(poly, o);
    at.sdp_status = solvers::to_string(r.sdp.status);
    at.status = r.status;
    at.message = r.message;
    if (usable(r.status)) {
      CandidateResult c;
      c.index = first_index + static_cast<Index>(out.candidates.size());
      c.computed = true;
      ResidualGenerator g = std::move(r.generator);
      const double s = selection_generator(fp, g, mask);
      if (all_faults) all_signature = g.signature;
      if (!(s > 0)) {
        at.status = Status::failed;
        at.message = "the filter for " + subset_text(mask, fp.faults) + " responds to no fault at the nominal point";
      } else if (!all_faults && !all_signature.empty() && g.signature == all_signature) {
        // Its partial firing adds nothing the all-faults filter does not give: not a candidate.
        at.status = Status::no_solution;
        at.message = "the filter for " + subset_text(mask, fp.faults) +
                     " has the all-faults filter's signature: dropped, not a candidate";
      } else {
        g.name = "c" + std::to_string(c.index + 1);
        c.signature = g.signature;
        c.order = g.order();
        RobustnessOptions ro = opt.robustness;
        ro.cancel = opt.cancel;
        c.robustness = robustness_gamma(model, g.Q, ro);
        c.status = c.robustness.status;
        c.message = "robust LMI filter for " + subset_text(mask, fp.faults) + " (" + r.message + ")";
        if (!c.robustness.message.empty()) c.message += "; " + c.robustness.message;
        RobustLmiFigures f;
        f.gamma_guaranteed = s * r.gamma_guaranteed;
        f.scale = s;
        f.detected = mask;
        f.vertices = r.vertices;
        f.sdp_status = at.sdp_status;
        c.robust_lmi = f;
        c.generator = std::move(g);
        if (opt.cancel && opt.cancel->load()) {
          out.cancelled = true;
          return out;
        }
        // gamma (u, d -> r over the box) is a part of the error system the LMI bounds, and both
        // figures carry the scale s alike: above the guarantee only by a failed certificate.
        const double bound = f.gamma_guaranteed * (1.0 + 1e-6);
        if (usable(c.status) && !(c.robustness.gamma <= bound)) {
          at.status = Status::failed;
          at.message = "gamma over the box " + std::to_string(c.robustness.gamma) + " above gamma_guaranteed " +
                       std::to_string(f.gamma_guaranteed) + ": the LMI certificate does not hold, not a candidate";
        } else if (usable(c.status)) {  // an unbounded gamma (unstable map) is refused
          at.candidate = c.index;
          out.candidates.push_back(std::move(c));
        } else {
          at.status = c.status;
          at.message = "gamma over the box: " + c.robustness.message;
        }
      }
    }
    out.attempts.push_back(std::move(at));
    ++done;
    if (opt.progress) opt.progress(done, plan.subsets.size());
  }
  return out;
}

}  // namespace fdi

// fdi design --method robust-lmi: the polytope of the model's parameter box
// (parameter_polytope: multi-affine entries kept, the others over-bounded by intervals), the
// robust filter by one SDP (robust_lmi_filter; --reference exact|MR.toml: a dynamic reference and
// the two channels bounded separately), and, as the a-posteriori check, the worst H-inf norm of
// the guaranteed map (u, d, w, f) -> r - Mr f at the nominal point, the corners and 200 seeded
// points of the box (robust_lmi_sample: gamma_sampled_max; it cannot exceed gamma_guaranteed), then
// the search of fdi select's robustness margin (robustness_gamma: grid, DIRECT-L, BOBYQA) on the same
// map, started from the worst sampled point (gamma_worst_found, never below gamma_sampled_max). An SDP without a usable solution
// (infeasible, failed) writes nothing and exits 1 with one line (with --json after printing the
// summary with its sdp_status). --faults F1,F2: the filter detects those faults; every other fault
// is a disturbance (its column of the reference is zero, fault_subset_reference below), so the
// guarantee bounds its effect on r as it bounds d's.
#include "design_robust_lmi.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>
#include <vector>

#include "cli.h"
#include "design_common.h"
#include "design_model_matching.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/input_error.h"
#include "fdi/core/tolerance.h"
#include "fdi/export/from_synthesis.h"
#include "fdi/model/model_file.h"
#include "fdi/selection/robustness.h"
#include "fdi/solvers/sdp_barrier.h"
#include "fdi/solvers/sdpa_format.h"
#include "fdi/synthesis/robust_lmi.h"

namespace fdi::cli {

bool is_robust_lmi_method(const std::string& method) {
  for (const auto& item : split_list(method))
    if (item == "robust-lmi") return true;
  return false;
}

namespace {

// The dynamic reference of --reference: "exact" (the nominal exact generator's Rf, normalised), or
// a reference model file (the reader of fdi performance --reference: inputs = faults by name, the
// others zero columns), checked against the plant (InputError naming the file and the key).
StateSpace dynamic_reference(const RobustLmiDesignArgs& a, const ParameterPolytope& poly) {
  if (a.reference == "exact") {
    const ExactReference e = exact_reference(poly);
    if (!usable(e.status)) throw NumericalFailure("robust-lmi: --reference exact: " + e.message);
    return e.system;
  }
  const StateSpace& P = poly.nominal;
  const StateSpace m = reference_over_faults(a.reference, a.model, fault_plant(P).faults);
  if (m.num_outputs() < 1) throw InputError(a.reference, "outputs", "the reference has no outputs (residuals)");
  if (m.is_descriptor()) throw InputError(a.reference, "matrices.E", "robust-lmi: the reference must be a standard system (E = I)");
  if (m.is_discrete() != P.is_discrete())
    throw InputError(a.reference, "domain", std::string("the reference is ") + (m.is_discrete() ? "discrete" : "continuous") +
                                                ", the model is " + (P.is_discrete() ? "discrete" : "continuous"));
  if (P.is_discrete() && !tol::same_sample_time(m.ts(), P.ts()))
    throw InputError(a.reference, "ts", "the reference's sample time differs from the model's");
  if (m.order() > 0 && !is_stable(m)) throw InputError(a.reference, "matrices.A", "robust-lmi: the reference is not stable");
  return m;
}

// --faults: the listed faults' 0/1 mask over the plant's faults (fault_choice: an unknown name is
// "--faults: unknown fault 'x'", exit 2); empty: every fault is detected.
std::vector<int> fault_subset(const RobustLmiDesignArgs& a, const std::vector<std::string>& faults) {
  if (a.faults.empty()) return {};
  const FaultChoice c = fault_choice(faults, a.faults, "", false);
  if (c.detect.empty()) throw UsageError("--faults: no fault named");
  std::vector<int> mask(faults.size(), 0);
  for (std::size_t j = 0; j < faults.size(); ++j)
    mask[j] = std::find(c.detect.begin(), c.detect.end(), faults[j]) != c.detect.end();
  return mask;
}

// The reference with the columns of the faults outside the mask zero (a dynamic one: those columns
// of B and D), so that those faults enter ||(u, d, w, f) -> r - Mr f|| as disturbances.
Matrix zero_other_columns(Matrix M, const std::vector<int>& mask) {
  for (std::size_t j = 0; j < mask.size(); ++j)
    if (!mask[j]) M.col(static_cast<Index>(j)).setZero();
  return M;
}
StateSpace zero_other_columns(const StateSpace& m, const std::vector<int>& mask) {
  StateSpace z(m.A(), zero_other_columns(m.B(), mask), m.C(), zero_other_columns(m.D(), mask), m.ts());
  z.set_states(m.states());
  z.set_inputs(m.inputs());
  z.set_outputs(m.outputs());
  return z;
}

}  // namespace

void run_robust_lmi_design(const RobustLmiDesignArgs& a) {
  if (a.other_options)
    throw UsageError("--method robust-lmi: --decouple, --exclusive, --spec, --all, --poles, --sdeg, --strong, "
                     "--freq, --rdim and --noise-from do not apply (one filter; --faults names the faults it detects)");
  if (a.gamma_max < 0) throw UsageError("--gamma-max: must be > 0");
  const Model model = Model::load(a.model);
  const ParameterPolytope poly = parameter_polytope(model);
  const std::vector<int> mask = fault_subset(a, fault_plant(poly.nominal).faults);
  RobustLmiOptions o;
  o.gamma_max = a.gamma_max;
  o.max_work = a.max_work;
  // --reference identity: the static reference Mr = I (one residual per fault, r ~ f: estimation).
  const bool identity = a.reference == "identity";
  if (identity) o.Mr = Matrix::Identity(static_cast<Index>(poly.nominal.input_indices("f").size()),
                                        static_cast<Index>(poly.nominal.input_indices("f").size()));
  if (identity && o.Mr.size() == 0)
    throw InputError(a.model, "faults", "robust-lmi --reference identity: the model has no faults");
  if (!a.reference.empty() && !identity) o.reference = dynamic_reference(a, poly);
  if (!mask.empty()) {
    if (identity) {  // one residual per listed fault: the rows of I of the listed faults
      Matrix rows(static_cast<Index>(std::count(mask.begin(), mask.end(), 1)), o.Mr.cols());
      Index k = 0;
      for (std::size_t j = 0; j < mask.size(); ++j)
        if (mask[j]) rows.row(k++) = o.Mr.row(static_cast<Index>(j));
      o.Mr = rows;
    } else if (o.reference) {
      o.reference = zero_other_columns(*o.reference, mask);
    } else {
      o.Mr = default_reference(poly);  // empty (pole at DC): robust_lmi_filter reports it
      if (o.Mr.size()) o.Mr = zero_other_columns(o.Mr, mask);
    }
  }
  const RobustLmiResult r = robust_lmi_filter(poly, o);
  const FaultPlant fp = fault_plant(poly.nominal);
  const bool dynamic = r.dynamic_reference;
  json g;
  g["name"] = "robust_lmi";
  g["vertices"] = r.vertices;
  g["sdp_status"] = std::string(solvers::to_string(r.sdp.status));
  g["beta"] = nullptr;  // the H-/H-inf design (an H- index) is not built: no beta
  g["gamma_guaranteed"] = number(r.gamma_guaranteed);
  g["reference_norm"] = number(r.reference_norm);
  g["reference"] = a.reference.empty() ? std::string("static") : a.reference;
  json detected = json::array();
  for (std::size_t j = 0; j < mask.size(); ++j)
    if (mask[j]) detected.push_back(fp.faults[j]);
  if (!mask.empty()) g["detected_faults"] = detected;
  g["gamma_ud"] = number(r.gamma_ud);
  g["gamma_f"] = number(r.gamma_f);
  g["sdp_iterations"] = r.sdp.ipopt_iterations;
  g["state_in_lmi"] = r.state_in_lmi;
  // With the plant state in the LMI: whether one Lyapunov matrix of the plant exists over the
  // vertices (plant_common_lyapunov; "infeasible": no filter at any gamma, nothing solved after it).
  if (r.state_in_lmi) g["plant_lyapunov"] = std::string(to_string(r.plant_lyapunov));
  if (dynamic) {
    g["lyapunov"] = r.coupled ? "coupled" : "block-diagonal";
    g["gamma_ud_block_diagonal"] = number(r.gamma_ud_block);
    g["gamma_f_block_diagonal"] = number(r.gamma_f_block);
    g["coupled_stage"] = r.coupled_message;
  }
  const json summary = lmi_summary(a.out, poly, fp.faults);
  if (!usable(r.status))
    fail_lmi_design(a.as_json, summary, g,
                    "robust-lmi: no filter (sdp_status " + std::string(solvers::to_string(r.sdp.status)) + "): " + r.message);
  // The a-posteriori check on the maps the guarantee bounds (robust_lmi_sample): the full map
  // (u, d, w, f) -> r - Mr f and its two channels at the nominal point, the corners and seeded points.
  const RobustLmiSample smp = robust_lmi_sample(model, r);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool sampled_ok = usable(smp.status);
  const double sampled = sampled_ok ? smp.full : nan;
  g.update(generator_summary(r.generator, fp.faults));
  g["gamma_sampled_max"] = number(sampled);
  g["gamma_ud_sampled_max"] = number(sampled_ok ? smp.ud : nan);
  g["gamma_f_sampled_max"] = number(sampled_ok ? smp.f : nan);
  g["gamma_nominal"] = number(sampled_ok ? smp.nominal : nan);
  g["sample_points"] = smp.evaluated;
  // The worst case by fdi select's box search (NLopt DIRECT-L + BOBYQA, default options) on the same
  // map, from the worst sampled point: a lower bound of the true maximum, so <= gamma_guaranteed.
  RobustnessResult worst;
  if (sampled_ok) {
    const ParameterMap error_map = [&model, &r](const Vector& d) { return robust_lmi_error_system(model, r, d); };
    worst = robustness_gamma(model, error_map, RobustnessOptions{}, {smp.worst});
  }
  const bool worst_ok = worst.status == Status::solved || worst.status == Status::unbounded;
  const double worst_found = worst_ok ? worst.gamma : nan;
  g["gamma_worst_found"] = number(worst_found);
  g["gamma_worst_evaluations"] = worst.evaluations;
  json worst_at = json::object();
  if (worst_ok)
    for (std::size_t i = 0; i < model.parameters().uncertain_names().size(); ++i)
      worst_at[model.parameters().uncertain_names()[i]] = worst.maximiser(static_cast<Index>(i));
  g["gamma_worst_parameters"] = worst_at;
  g["vertices"] = r.vertices;  // generator_summary has no such key; keep ours
  // --sdpa: the SDP the filter written was taken from (unbounded, as built), only when there is one.
  // Rendered here, written by write_lmi_design only after the design file was.
  std::ostringstream sdpa;
  if (!a.sdpa.empty()) {
    if (r.coupled) {
      RobustLmiCoupledProblem h = robust_lmi_coupled_problem(poly, r.reference, r.L0);
      if (a.gamma_max > 0)
        h.problem.add_inequality(h.vertex_lmis.empty() ? solvers::LinearForm().add(h.gamma_f, 1.0)
                                                       : solvers::LinearForm().add(h.gamma, 1.0).add(h.gamma_f, 1.0),
                                 a.gamma_max);
      solvers::write_sdpa(h.problem, sdpa,
                          "fdi design --method robust-lmi --reference, coupled Lyapunov matrix: " + a.model +
                              " (X, Z, Ah, Bh, Ch, Dh, then gamma_ud, gamma_f last)");
    } else if (dynamic) {
      RobustLmiProblem h = robust_lmi_problem(poly, r.reference);
      if (a.gamma_max > 0)
        h.problem.add_inequality(h.vertex_lmis.empty() ? solvers::LinearForm().add(h.gamma_f, 1.0)
                                                       : solvers::LinearForm().add(h.gamma, 1.0).add(h.gamma_f, 1.0),
                                 a.gamma_max);
      solvers::write_sdpa(h.problem, sdpa,
                          "fdi design --method robust-lmi --reference: " + a.model + " (gamma_ud, then P3, gamma_f last)");
    } else {
      RobustLmiProblem h = robust_lmi_problem(poly, r.Mr);
      if (a.gamma_max > 0) h.problem.set_bounds(h.gamma, -solvers::LmiProblem::inf, a.gamma_max);
      solvers::write_sdpa(h.problem, sdpa, "fdi design --method robust-lmi: " + a.model + " (gamma is the last unknown)");
    }
  }

  DesignSpec spec = design_from_generators(model, poly.nominal, {r.generator}, saved_command_line());
  json prov = {{"method", "robust-lmi"},
               {"robust_lmi",
                {{"gamma_guaranteed", number(r.gamma_guaranteed)},
                 {"gamma_sampled_max", number(sampled)},
                 {"gamma_worst_found", number(worst_found)},
                 {"vertices", r.vertices},
                 {"vertex_parameters", poly.parameters},
                 {"theta", summary["theta"]},
                 {"reference", dynamic ? json{{"source", a.reference},
                                                          {"A", matrix(r.reference.A())},
                                                          {"B", matrix(r.reference.B())},
                                                          {"C", matrix(r.reference.C())},
                                                          {"D", matrix(r.reference.D())}}
                                                    : matrix(r.Mr)},
                 {"gamma_ud", number(r.gamma_ud)},
                 {"gamma_f", number(r.gamma_f)},
                 {"lyapunov", r.coupled ? "coupled" : dynamic ? "block-diagonal" : "block-diagonal (static reference)"},
                 {"sdp_status", std::string(solvers::to_string(r.sdp.status))}}}};
  if (!mask.empty()) prov["robust_lmi"]["faults"] = detected;
  if (!write_lmi_design(spec, prov,
                        "robust observer-based filter: ||(u, d, w, f) -> r - Mr f||_inf < gamma_guaranteed at "
                        "every point of the parameter box (common Lyapunov matrix over the vertices)",
                        a.out, export_options(a.ts, a.discretization, a.prewarp), a.as_json, summary, g,
                        a.sdpa, sdpa.str()))
    return;
  const std::string sig = signature_text(r.generator.signature);
  char line[400];
  std::snprintf(line, sizeof line,
                "wrote %s: robust LMI filter (order %ld) over %ld vertices\n"
                "  signature %s, gamma_guaranteed %.6g, gamma_sampled_max %.6g (||Mr|| %.6g)\n",
                a.out.c_str(), static_cast<long>(r.generator.order()), static_cast<long>(r.vertices), sig.c_str(),
                r.gamma_guaranteed, sampled, r.reference_norm);
  std::cout << line;
  if (r.dynamic_reference) {
    std::snprintf(line, sizeof line, "  reference %s (order %ld): gamma_ud %.6g (sampled %.6g), gamma_f %.6g (sampled %.6g)\n",
                  a.reference.c_str(), static_cast<long>(r.reference.order()), r.gamma_ud, sampled_ok ? smp.ud : nan,
                  r.gamma_f, sampled_ok ? smp.f : nan);
    std::cout << line;
    std::snprintf(line, sizeof line, "  %s Lyapunov matrix (block-diagonal stage: gamma_ud %.6g, gamma_f %.6g)\n",
                  r.coupled ? "coupled" : "block-diagonal", r.gamma_ud_block, r.gamma_f_block);
    std::cout << line;
  }
}

}  // namespace fdi::cli

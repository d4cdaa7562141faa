// fdi design --method robust-lmi: the polytope of the model's parameter box
// (parameter_polytope: multi-affine entries kept, the others over-bounded by intervals), the
// robust filter by one SDP (robust_lmi_filter), and, as the a-posteriori check, the worst
// ||(u, d) -> r||_inf found over the box by the NLopt search of fdi/selection/robustness.h
// (gamma_sampled_max; it cannot exceed gamma_guaranteed). An SDP without a usable solution
// (infeasible, failed) writes nothing and exits 1 with one line (with --json after printing the
// summary with its sdp_status).
#include "design_robust_lmi.h"

#include <cstdio>
#include <iostream>
#include <limits>

#include "cli.h"
#include "design_common.h"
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

void run_robust_lmi_design(const RobustLmiDesignArgs& a) {
  if (a.other_options)
    throw UsageError("--method robust-lmi: --faults, --decouple, --exclusive, --spec, --all, --poles, --sdeg, --strong, "
                     "--freq, --rdim and --noise-from do not apply (one filter detecting every fault it sees)");
  if (a.gamma_max < 0) throw UsageError("--gamma-max: must be > 0");
  const Model model = Model::load(a.model);
  const ParameterPolytope poly = parameter_polytope(model);
  RobustLmiOptions o;
  o.gamma_max = a.gamma_max;
  if (!a.sdpa.empty()) {
    const Matrix Mr = default_reference(poly);
    if (Mr.size() || poly.nominal.input_indices("f").empty()) {
      RobustLmiProblem h = robust_lmi_problem(poly, Mr);
      if (a.gamma_max > 0) h.problem.set_bounds(h.gamma, -solvers::LmiProblem::inf, a.gamma_max);
      solvers::write_sdpa(h.problem, a.sdpa, "fdi design --method robust-lmi: " + a.model + " (gamma is the last unknown)");
    }
  }
  const RobustLmiResult r = robust_lmi_filter(poly, o);
  const FaultPlant fp = fault_plant(poly.nominal);
  json g;
  g["name"] = "robust_lmi";
  g["vertices"] = r.vertices;
  g["sdp_status"] = std::string(solvers::to_string(r.sdp.status));
  g["beta"] = nullptr;  // the H-/H-inf design (an H- index) is not built: no beta
  g["gamma_guaranteed"] = number(r.gamma_guaranteed);
  g["reference_norm"] = number(r.reference_norm);
  g["sdp_iterations"] = r.sdp.ipopt_iterations;
  g["state_in_lmi"] = r.state_in_lmi;
  json theta = json::array();
  for (const auto& t : poly.theta) theta.push_back({{"key", t.key}, {"lower", number(t.lower)}, {"upper", number(t.upper)}});
  json summary = {{"design", a.out},
                  {"method", "robust-lmi"},
                  {"faults", fp.faults},
                  {"vertex_parameters", poly.parameters},
                  {"theta", theta}};
  if (!usable(r.status)) {
    if (a.as_json) {
      g["gamma_sampled_max"] = nullptr;
      summary["generators"] = json::array({g});
      std::cout << summary.dump(2) << "\n";
    }
    throw NumericalFailure("robust-lmi: no filter (sdp_status " + std::string(solvers::to_string(r.sdp.status)) +
                           "): " + r.message);
  }
  const RobustnessResult rob = robustness_gamma(model, r.generator.Q);
  const double sampled = usable(rob.status) ? rob.gamma : std::numeric_limits<double>::quiet_NaN();
  g.update(generator_summary(r.generator, fp.faults));
  g["gamma_sampled_max"] = number(sampled);
  g["gamma_nominal"] = number(usable(rob.status) ? rob.nominal : std::numeric_limits<double>::quiet_NaN());
  g["vertices"] = r.vertices;  // generator_summary has no such key; keep ours

  DesignSpec spec = design_from_generators(model, poly.nominal, {r.generator}, saved_command_line());
  json prov = {{"method", "robust-lmi"},
               {"robust_lmi",
                {{"gamma_guaranteed", number(r.gamma_guaranteed)},
                 {"gamma_sampled_max", number(sampled)},
                 {"vertices", r.vertices},
                 {"vertex_parameters", poly.parameters},
                 {"theta", theta},
                 {"reference", matrix(r.Mr)},
                 {"sdp_status", std::string(solvers::to_string(r.sdp.status))}}}};
  spec.provenance.extra_json = prov.dump();
  spec.provenance.notes.push_back("robust observer-based filter: ||(u, d, w, f) -> r - Mr f||_inf < gamma_guaranteed at "
                                  "every point of the parameter box (common Lyapunov matrix over the vertices)");
  write_design(spec, a.out, export_options(a.ts, a.discretization, a.prewarp));
  if (a.as_json) {
    summary["generators"] = json::array({g});
    std::cout << summary.dump(2) << "\n";
    return;
  }
  std::string sig;
  for (int b : r.generator.signature) sig += b ? '1' : '.';
  char line[300];
  std::snprintf(line, sizeof line,
                "wrote %s: robust LMI filter (order %ld) over %ld vertices\n"
                "  signature %s, gamma_guaranteed %.6g, gamma_sampled_max %.6g (||Mr|| %.6g)\n",
                a.out.c_str(), static_cast<long>(r.generator.order()), static_cast<long>(r.vertices), sig.c_str(),
                r.gamma_guaranteed, sampled, r.reference_norm);
  std::cout << line;
}

}  // namespace fdi::cli

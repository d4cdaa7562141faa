// fdi design MODEL --method approximate [--faults F,.. [--exclusive] | --decouple D,..] [--rdim k]
//            [--freq w,..] [--poles ..|--sdeg s] [--ts h [--method ...,zoh|tustin]] -o D.json [--json]
//
// One approximate fault detection filter (fdi/synthesis/approximate_detection.h): u, d and the
// --decouple faults decoupled exactly, the noise w attenuated with the best fault-to-noise gap
// (Rw co-inner, gamma_w = 1, gap = beta = gap* in the standard case; Rw = 0 and gap = inf when w
// can be decoupled too; a regularized, suboptimal factorization otherwise: status solved_suboptimal).
// --rdim k < rows of the nullspace: k residuals (gap <= gap*). The generator is an ordinary residual
// generator of the file (CONTRACTS.md section 3); its "norms" hold beta, gamma_w, gap, gap_bound
// (not finite: null) and "approximate" holds status, kind, rdim, basis_rows; the provenance has
// "method": "approximate". --json: CONTRACTS.md section 10 (generators: name, order, rdim,
// signature, beta, gamma_w, gap, gap_bound, status, and more). A model without w: exit 2 naming
// inputs.w; no generator detects the faults: exit 1 naming them.
#include "design_approximate.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "design_common.h"
#include "fdi/core/input_error.h"
#include "fdi/synthesis/approximate_detection.h"

namespace fdi::cli {
namespace {

std::string fmt(double x) {
  if (std::isnan(x)) return "-";
  if (std::isinf(x)) return "inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

std::string contract_status(const ApproximateResult& r) {
  if (!usable(r.status)) return "no_solution";
  return r.suboptimal ? "solved_suboptimal" : "solved";
}

}  // namespace

void run_approximate_design(const ApproximateDesignArgs& a) {
  const Model model = Model::load(a.model);
  const StateSpace plant = model.evaluate();
  const FaultPlant fp = fault_plant(plant);
  if (fp.nw == 0)
    throw InputError(a.model, "inputs.w",
                     "the model has no noise inputs; --method approximate attenuates the group w (without it, use the exact design)");
  if (fp.nf == 0) throw UsageError(a.model + ": inputs.f: the model has no faults to design for");
  if (a.rdim < 0) throw UsageError("--rdim: must be >= 1 (0 or absent: every row of the nullspace)");
  ApproximateOptions o;
  const FaultChoice fc = fault_choice(fp.faults, a.faults, a.decouple, a.exclusive);
  o.detect = fc.detect;
  o.decouple = fc.decouple;
  o.rdim = a.rdim;
  o.poles = pole_options(a.poles, a.sdeg, plant.is_discrete());
  if (!a.freq.empty()) o.freqs = parse_numbers(a.freq, "--freq");
  for (double w : o.freqs)
    if (w < 0) throw UsageError("--freq: frequencies must be >= 0 rad/s");
  const ExportOptions xo = export_options(a.ts, a.discretization, a.prewarp);  // validate before work

  ApproximateResult r = approximate_fault_detection(fp, o);
  if (!usable(r.status)) throw NumericalFailure("no approximate detection filter: " + r.message);
  r.generator.name = "r1";
  DesignSpec spec = design_from_generators(model, plant, {r.generator}, saved_command_line());
  const PerformanceResult& p = r.performance;
  ResidualGeneratorSpec& g = spec.generators[0];
  g.norms["beta"] = p.beta;
  g.norms["gamma_w"] = p.gamma_w;
  g.norms["gap"] = p.gap;
  g.norms["gap_bound"] = r.gap_bound;
  g.extra_json = json{{"approximate",
                       {{"status", contract_status(r)}, {"kind", r.kind}, {"rdim", r.rdim}, {"basis_rows", r.basis_rows}}}}
                     .dump();
  spec.provenance.extra_json = json{{"method", "approximate"}}.dump();
  if (!r.message.empty()) spec.provenance.notes.push_back(r.generator.name + ": " + r.message);
  write_design(spec, a.out, xo);

  if (a.as_json) {
    json j;
    j["design"] = a.out;
    j["faults"] = fp.faults;
    j["method"] = "approximate";
    json gj = generator_summary(r.generator, fp.faults);
    gj["rdim"] = r.rdim;
    gj["basis_rows"] = r.basis_rows;
    gj["beta"] = number(p.beta);
    gj["gamma_w"] = number(p.gamma_w);
    gj["gap"] = number(p.gap);
    gj["gap_infinite"] = std::isinf(p.gap);
    gj["gap_bound"] = number(r.gap_bound);
    gj["status"] = contract_status(r);
    gj["numerical_status"] = std::string(to_string(r.status));
    if (!r.message.empty()) gj["message"] = r.message;
    gj["kind"] = r.kind;
    gj["coinner_error"] = number(r.coinner_error);
    gj["fscond"] = number(p.fscond);
    gj["hinf_max"] = number(p.hinf_max);
    gj["exact_u"] = number(p.exact_u);
    gj["exact_d"] = number(p.exact_d);
    gj["q_norm"] = number(p.q_norm);
    j["generators"] = json::array({gj});
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "wrote " << a.out << ": 1 generator, approximate (" << r.kind << ")";
  if (xo.ts > 0) std::cout << ", discretized at ts = " << xo.ts << " s (" << a.discretization << ")";
  std::cout << "\n  name  order  rdim  beta        gamma_w     gap         gap_bound   status\n";
  char line[200];
  std::snprintf(line, sizeof line, "  %-5s %-6ld %-5ld %-11s %-11s %-11s %-11s %s\n", r.generator.name.c_str(),
                static_cast<long>(r.generator.order()), static_cast<long>(r.rdim), fmt(p.beta).c_str(), fmt(p.gamma_w).c_str(),
                fmt(p.gap).c_str(), fmt(r.gap_bound).c_str(), contract_status(r).c_str());
  std::cout << line;
  if (!r.message.empty()) std::cout << "  note: " << r.message << "\n";
}

}  // namespace fdi::cli

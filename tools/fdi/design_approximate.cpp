// fdi design MODEL --method approximate [--faults F,.. [--exclusive] | --decouple D,..] [--rdim k]
//            [--freq w,..] [--poles ..|--sdeg s] [--gamma-level g] [--ts h [--method ...,zoh|tustin]] -o D.json [--json]
//
// One approximate fault detection filter (fdi/synthesis/approximate_detection.h): u, d and the
// --decouple faults decoupled exactly, the noise w attenuated with the best fault-to-noise gap
// (Rw co-inner, gamma_w = 1, gap = beta = gap* in the standard case; Rw = 0 and gap = inf when w
// can be decoupled too; a regularized, suboptimal factorization otherwise: status solved_suboptimal).
// --rdim k < rows of the nullspace: k residuals (gap <= gap*). --gamma-level g (Varga's admissible
// noise attenuation level, afdsyn's gamma): each filter scaled so that gamma_w = ||Rw||_inf = g, beta =
// g gap, the gap unchanged (recorded as "gamma_level" in the --json head and the provenance; no effect
// on a noise-free filter; an attenuated --spec row has ||[Rw Rf_other]||_inf = g, its noise being both). The generator is an ordinary residual
// generator of the file (CONTRACTS.md section 3); its "norms" hold beta, gamma_w, gap, gap_bound
// (not finite: null) and "approximate" holds status, kind, rdim, basis_rows; the provenance has
// "method": "approximate". --json: CONTRACTS.md section 10 (generators: name, order, rdim,
// signature, beta, gamma_w, gap, gap_bound, status, and more). A model without w: exit 2 naming
// inputs.w; no generator detects the faults: exit 1 naming them.
//
// --spec S.json [--attenuate-other] (AFDI, fdi/synthesis/approximate_isolation.h): one filter per
// row of the structure matrix (the exact bank's spec file), the faults outside the row decoupled
// exactly, or, where that has no solution (or with --attenuate-other), attenuated together with w
// (status solved_suboptimal, "others": "attenuated"). Rows without any solution are listed under
// not_designed (all rows: exit 1). --json per generator adds others, gamma_other (||Rf_off||_inf),
// gap_combined (beta / ||[Rw Rf_off]||_inf) and hinf_max_off.
#include "design_approximate.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "design_common.h"
#include "fdi/core/input_error.h"
#include "fdi/synthesis/approximate_detection.h"
#include "fdi/synthesis/approximate_isolation.h"

namespace fdi::cli {
namespace {

std::string contract_status(const ApproximateResult& r) {
  if (!usable(r.status)) return "no_solution";
  return r.suboptimal ? "solved_suboptimal" : "solved";
}

// The generator's norms and "approximate" object in the design file.
void annotate(ResidualGeneratorSpec& g, const ApproximateResult& r, const std::string& others) {
  const PerformanceResult& p = r.performance;
  g.norms["beta"] = p.beta;
  g.norms["gamma_w"] = p.gamma_w;
  g.norms["gap"] = p.gap;
  g.norms["gap_bound"] = r.gap_bound;
  json ap{{"status", contract_status(r)}, {"kind", r.kind}, {"rdim", r.rdim}, {"basis_rows", r.basis_rows}};
  if (!others.empty()) ap["others"] = others;
  if (r.noise_free_rows > 0) {
    ap["noise_free_rows"] = r.noise_free_rows;
    ap["noise_free_faults"] = r.noise_free_detects;
  }
  g.extra_json = json{{"approximate", ap}}.dump();
}

// The top of the --json object.
json json_head(const std::string& out, const FaultPlant& fp, double gamma_level) {
  json j{{"design", out}, {"faults", fp.faults}, {"method", "approximate"}};
  if (gamma_level > 0.0) j["gamma_level"] = gamma_level;
  return j;
}

// The provenance's method object.
json provenance_method(double gamma_level) {
  json j{{"method", "approximate"}};
  if (gamma_level > 0.0) j["gamma_level"] = gamma_level;
  return j;
}

// The --json entry of one generator (CONTRACTS.md section 10).
json summary(const ApproximateResult& r, const std::vector<std::string>& faults) {
  const PerformanceResult& p = r.performance;
  json gj = generator_summary(r.generator, faults);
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
  if (r.noise_free_rows > 0) {
    gj["noise_free_rows"] = r.noise_free_rows;
    gj["noise_free_faults"] = r.noise_free_detects;
  }
  return gj;
}

void table_line(const ApproximateResult& r, const std::string& others) {
  const PerformanceResult& p = r.performance;
  char line[240];
  std::snprintf(line, sizeof line, "  %-5s %-6ld %-5ld %-11s %-11s %-11s %-11s %s%s\n", r.generator.name.c_str(),
                static_cast<long>(r.generator.order()), static_cast<long>(r.rdim), table_number(p.beta).c_str(), table_number(p.gamma_w).c_str(),
                table_number(p.gap).c_str(), table_number(r.gap_bound).c_str(), contract_status(r).c_str(),
                others.empty() ? "" : ("  (others " + others + ")").c_str());
  std::cout << line;
}

void run_bank(const ApproximateDesignArgs& a, const Model& model, const StateSpace& plant, const FaultPlant& fp,
              const ApproximateOptions& o, const ExportOptions& xo) {
  const std::vector<std::vector<int>> rows = a.read_spec(fp.faults);
  ApproximateIsolationOptions io;
  io.base = o;
  io.attenuate_other = a.attenuate_other;
  const ApproximateIsolationBank bank = approximate_isolation_bank(fp, rows, io);
  // As for one detector (below): --rdim above the rows of a row's nullspace is refused, row by row
  // (each row decouples its own faults, so each has its own nullspace).
  for (std::size_t i = 0; i < bank.rows.size(); ++i) {
    const Index n = bank.rows[i].result.basis_rows;
    if (a.rdim > 0 && n > 0 && a.rdim > static_cast<long>(n))
      throw UsageError(a.model + ": --rdim: " + std::to_string(a.rdim) + " exceeds the " + std::to_string(n) +
                       " rows of the nullspace of row " + std::to_string(i + 1) + " (at most " + std::to_string(n) +
                       " residual outputs)");
  }
  std::vector<const ApproximateIsolationRow*> done;
  std::vector<std::string> failures;
  for (std::size_t i = 0; i < bank.rows.size(); ++i) {
    if (usable(bank.rows[i].result.status))
      done.push_back(&bank.rows[i]);
    else
      failures.push_back("row " + std::to_string(i + 1) + ": " + bank.rows[i].result.message);
  }
  if (done.empty()) {
    std::string m = "no approximate detection filter for any row: ";
    for (const auto& f : failures) m += f + "; ";
    throw NumericalFailure(m);
  }
  std::vector<ResidualGenerator> gens;
  for (const auto* r : done) gens.push_back(r->result.generator);
  DesignSpec spec = design_from_generators(model, plant, gens, saved_command_line());
  for (std::size_t k = 0; k < done.size(); ++k) {
    annotate(spec.generators[k], done[k]->result, done[k]->others);
    if (!done[k]->result.message.empty()) spec.provenance.notes.push_back(gens[k].name + ": " + done[k]->result.message);
  }
  for (const auto& f : failures) spec.provenance.notes.push_back("not designed: " + f);
  json pm = provenance_method(a.gamma_level);
  pm["spec"] = rows;
  spec.provenance.extra_json = pm.dump();
  write_design(spec, a.out, xo);
  if (a.as_json) {
    json j = json_head(a.out, fp, a.gamma_level);
    j["spec"] = rows;
    json g = json::array();
    for (const auto* r : done) {
      json gj = summary(r->result, fp.faults);
      gj["others"] = r->others;
      gj["gamma_other"] = number(r->gamma_other);
      gj["gap_combined"] = number(r->gap_combined);
      gj["hinf_max_off"] = number(r->result.performance.hinf_max_off);
      if (!r->decoupling_failure.empty()) gj["decoupling_failure"] = r->decoupling_failure;
      g.push_back(gj);
    }
    j["generators"] = g;
    j["not_designed"] = failures;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "wrote " << a.out << ": " << done.size() << " generator(s), approximate isolation bank";
  if (xo.ts > 0) std::cout << ", discretized at ts = " << xo.ts << " s (" << a.discretization << ")";
  std::cout << "\n  name  order  rdim  beta        gamma_w     gap         gap_bound   status\n";
  for (const auto* r : done) table_line(r->result, r->others);
  for (const auto& f : failures) std::cout << "  not designed: " << f << "\n";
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
  if (a.rdim < 0) throw UsageError("--rdim: must be >= 1 (absent: every row of the nullspace)");
  if (!(a.gamma_level >= 0.0) || !std::isfinite(a.gamma_level))
    throw UsageError("--gamma-level: must be a finite noise level > 0 (the admissible ||Rw||_inf)");
  ApproximateOptions o;
  const FaultChoice fc = fault_choice(fp.faults, a.faults, a.decouple, a.exclusive);
  o.detect = fc.detect;
  o.decouple = fc.decouple;
  o.rdim = a.rdim;
  o.gamma_level = a.gamma_level;
  o.poles = pole_options(a.poles, a.sdeg, plant.is_discrete());
  if (!a.freq.empty()) o.freqs = parse_numbers(a.freq, "--freq");
  for (double w : o.freqs)
    if (w < 0) throw UsageError("--freq: frequencies must be >= 0 rad/s");
  const ExportOptions xo = export_options(a.ts, a.discretization, a.prewarp);  // validate before work
  if (a.read_spec) {
    run_bank(a, model, plant, fp, o, xo);
    return;
  }

  ApproximateResult r = approximate_fault_detection(fp, o);
  // As the nullspace method (check_rdim in design.cpp): --rdim above the rows it combines is refused.
  if (a.rdim > 0 && r.basis_rows > 0 && a.rdim > static_cast<long>(r.basis_rows))
    throw UsageError(a.model + ": --rdim: " + std::to_string(a.rdim) + " exceeds the " + std::to_string(r.basis_rows) +
                     " rows of the nullspace (at most " + std::to_string(r.basis_rows) + " residual outputs)");
  if (!usable(r.status)) throw NumericalFailure("no approximate detection filter: " + r.message);
  r.generator.name = "r1";
  DesignSpec spec = design_from_generators(model, plant, {r.generator}, saved_command_line());
  annotate(spec.generators[0], r, "");
  spec.provenance.extra_json = provenance_method(a.gamma_level).dump();
  if (!r.message.empty()) spec.provenance.notes.push_back(r.generator.name + ": " + r.message);
  write_design(spec, a.out, xo);

  if (a.as_json) {
    json j = json_head(a.out, fp, a.gamma_level);
    const json gj = summary(r, fp.faults);
    j["generators"] = json::array({gj});
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "wrote " << a.out << ": 1 generator, approximate (" << r.kind << ")";
  if (xo.ts > 0) std::cout << ", discretized at ts = " << xo.ts << " s (" << a.discretization << ")";
  std::cout << "\n  name  order  rdim  beta        gamma_w     gap         gap_bound   status\n";
  table_line(r, "");
  if (!r.message.empty()) std::cout << "  note: " << r.message << "\n";
}

}  // namespace fdi::cli

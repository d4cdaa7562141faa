// fdi design MODEL.toml [--faults f1,f2 [--exclusive] | --decouple f3 | --spec S.json | --all]
//            [--poles p1,p2,... | --sdeg x] [--strong] [--freq w,...] [--fdtol x] [--fdgaintol x]
//            [--ts h [--method zoh|tustin] [--prewarp w]] [--method nullspace|parity] [--rdim k]
//            [--atol a] [--rtol r] [--hdesign H.json] -o DESIGN.json [--json]
//
// Exact residual generators of least order (fdi/synthesis/exact_detection.h), written as a
// design file fdi-design/1 (CONTRACTS.md section 3):
//   (default)       one generator detecting every fault;
//   --faults        one generator detecting these faults (--decouple: and decoupling those;
//                   --exclusive: decoupling every other fault: a structured residual);
//   --spec FILE     one generator per row of a structure matrix (a JSON file with "faults" and
//                   "signatures" or "structure", e.g. the output of `fdi signatures --json`);
//   --all           one generator for every achievable signature.
// The generators are continuous or discrete as the model; --ts discretizes them at export.
// --rdim k (efdsyn's rdim): k residual outputs per generator, k random combinations of the basis
// rows of least degree (at most the nullspace dimension). --json adds per generator the
// fdichkspec information (rdim, nullspace_dim, basis_order, least_order, degrees) and, parallel to
// generators, the arrays rdims, orders, least_orders, degrees of `fdi signatures --json`.
// --atol / --rtol: one rank tolerance max(atol, rtol ||plant||) for every rank decision of the
// nullspace method (tol::user_rank_tolerance). Synthesis errors name the model file and the faults
// of the request ("MODEL.toml: faults f1,f2: ...", CONTRACTS.md section 9). --hdesign H.json
// (efdsyn's HDesign): Q = H * the simple nullspace basis, one H per row with --spec / --all;
// --json reports each generator's H ("hdesign"), which --hdesign takes back.
//
// --method takes a comma-separated list of a synthesis method and a discretization:
//   nullspace (default)  the minimal rational nullspace bases above;
//   parity               Chow-Willsky parity relations (fdi/arr/parity_space.h): per request the
//                        least-order relation w (Y_s - T_u U_s), written as an FIR generator of
//                        order s (poles at 0; --poles, --sdeg, --strong do not apply). A
//                        continuous model is discretized first at --ts (ZOH or Tustin);
//   zoh (default), tustin  how continuous-time units (or, with parity, the plant) are discretized.
// With parity the file's provenance has "method": "parity" and each generator "parity_order": s.
//   approximate          the approximate fault detection filter of Varga 2017 (Procedure AFD;
//                        design_approximate.cpp): noise w attenuated with the best fault-to-noise gap,
//                        --rdim k residuals; with --spec one filter per row (AFDI, the other faults
//                        decoupled, or attenuated with w: --attenuate-other); not with --all/--strong.
//   kalman               the whitened steady-state Kalman innovation (design_kalman.cpp, CONTRACTS
//                        section 11): --noise-from SCEN.toml gives the covariances and the ts.
//   model-matching       exact model matching Q [Gu Gd Gf; I 0 0] = [0 0 M Mr] (design_model_matching.cpp,
//                        CONTRACTS section 10): --reference MR.toml or identity (fault estimation).
//   robust-lmi           the robust observer-based filter over the parameter box by LMIs
//                        (design_robust_lmi.cpp, CONTRACTS section 15): --gamma-max bounds gamma,
//                        --sdpa F writes the LMI problem for an independent SDP solver, --reference
//                        exact|MR.toml a dynamic reference (two channels bounded separately),
//                        --faults F,.. the faults it detects (the others disturbances: zero reference columns).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "cli.h"
#include "design_approximate.h"
#include "design_bank.h"
#include "design_common.h"
#include "design_hminus_hinf.h"
#include "design_kalman.h"
#include "design_model_matching.h"
#include "design_robust_lmi.h"
#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/discretize.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/arr/parity_space.h"
#include "fdi/core/input_error.h"
#include "fdi/core/status.h"
#include "fdi/core/tolerance.h"
#include "fdi/selection/select_study.h"
#include "fdi/synthesis/achievable_signatures.h"
#include "fdi/synthesis/isolation_bank.h"
#include "fdi/synthesis/structure_matrix.h"

namespace fdi::cli {
namespace {

struct Args {
  std::string model, out, faults, decouple, spec, poles, freq, method;
  std::string noise_from;  // --noise-from, --method kalman only
  bool all = false, exclusive = false, strong = false, as_json = false;
  double sdeg = 0.0, ts = 0.0, prewarp = 0.0, fdtol = 0.0, fdgaintol = 0.0;
  double atol = 0.0, rtol = 0.0;  // rank tolerances of the nullspace method (tol::user_rank_tolerance)
  std::string hdesign;            // --hdesign H.json (efdsyn's HDesign), nullspace method
  long rdim = 0;  // --rdim: approximate, or the exact nullspace design (efdsyn's rdim)
  double gamma_level = 0.0;  // --gamma-level, --method approximate only (0: not given)
  bool attenuate_other = false;  // --attenuate-other, --method approximate --spec only
  double gamma_max = 0.0;  // --gamma-max, --method robust-lmi only
  std::string sdpa;        // --sdpa, --method robust-lmi only
  double max_work = 0.0;   // --max-work, --method robust-lmi only (the cap of robust_lmi_work)
  bool max_work_given = false;  // --max-work on the command line (0 above is also the default)
  std::string band;        // --band w1,w2, --method robust-lmi only (the H-/H-inf observer)
  std::string reference;   // --reference, --method model-matching or robust-lmi only
  std::string norm;        // --norm hinf|h2, --method model-matching only (approximate model matching)
  bool minimal_bank = false;  // --minimal-bank (design_bank.h)
};

std::vector<std::vector<int>> read_spec(const std::string& path, const std::vector<std::string>& faults) {
  const json j = read_json_file(path);
  const char* key = j.contains("structure") ? "structure" : "signatures";
  if (!j.contains(key) || !j[key].is_array()) throw InputError(path, "signatures", "missing (an array of 0/1 rows)");
  std::vector<std::size_t> perm(faults.size());
  if (j.contains("faults")) {
    const auto names = j["faults"];
    if (!names.is_array() || names.size() != faults.size())
      throw InputError(path, "faults", "must list the " + std::to_string(faults.size()) + " faults of the model");
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (!names[k].is_string()) throw InputError(path, "faults[" + std::to_string(k) + "]", "not a string");
      const auto it = std::find(faults.begin(), faults.end(), names[k].get<std::string>());
      if (it == faults.end()) throw InputError(path, "faults[" + std::to_string(k) + "]", "unknown fault '" + names[k].get<std::string>() + "'");
      perm[k] = static_cast<std::size_t>(it - faults.begin());
    }
  } else {
    for (std::size_t k = 0; k < perm.size(); ++k) perm[k] = k;
  }
  std::vector<std::vector<int>> S;
  for (std::size_t i = 0; i < j[key].size(); ++i) {
    const auto& row = j[key][i];
    const std::string rk = std::string(key) + "[" + std::to_string(i) + "]";
    if (!row.is_array() || row.size() != faults.size())
      throw InputError(path, rk, "must have " + std::to_string(faults.size()) + " entries (one per fault)");
    std::vector<int> r(faults.size(), 0);
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (!row[k].is_number_integer() || (row[k] != 0 && row[k] != 1))
        throw InputError(path, rk + "[" + std::to_string(k) + "]", "must be 0 or 1");
      r[perm[k]] = row[k].get<int>();
    }
    if (std::find(r.begin(), r.end(), 1) == r.end()) throw InputError(path, rk, "detects no fault");
    S.push_back(r);
  }
  if (S.empty()) throw InputError(path, key, "is empty");
  return S;
}

// The fdichkspec / efdsyn information of one exact nullspace design (CONTRACTS.md section 9): the
// dimension of the left nullspace of [Gu Gd Gf,dec; I 0 0], its left minimal indices (ascending)
// and their sum (the order of the full minimal basis), and the least order of a scalar generator.
struct BasisInfo {
  Index nullspace_dim = 0, basis_order = 0, least_order = -1;
  std::vector<Index> degrees;
  Matrix hdesign;  // the H of the combination (what --hdesign takes)
};
BasisInfo basis_info(const DetectionResult& r) {
  BasisInfo b;
  b.degrees = r.basis_degrees;
  std::sort(b.degrees.begin(), b.degrees.end());
  b.nullspace_dim = static_cast<Index>(b.degrees.size());
  for (Index g : b.degrees) b.basis_order += g;
  b.least_order = r.least_order;
  b.hdesign = r.hdesign;
  return b;
}

// --rdim k of an exact design against the nullspace it combines: k <= its dimension (efdsyn
// combines k of the basis rows), else bad input naming --rdim and the dimension. An empty
// nullspace is the synthesis' own "no exact residual" outcome.
void check_rdim(long rdim, const DetectionResult& r, const std::string& model, const std::string& what) {
  const auto dim = static_cast<long>(r.basis_degrees.size());
  if (rdim > 0 && dim > 0 && rdim > dim)
    throw UsageError(model + ": --rdim: " + std::to_string(rdim) + " exceeds the dimension " + std::to_string(dim) +
                     " of the left nullspace" + (what.empty() ? "" : " of " + what) + " (at most " +
                     std::to_string(dim) + " residual outputs)");
}

// The 0/1 mask of the faults a request detects (--faults, or all but --decouple).
std::vector<int> detect_mask(const std::vector<std::string>& faults, const std::vector<std::string>& detect,
                             const std::vector<std::string>& decouple) {
  std::vector<int> m(faults.size(), 0);
  for (std::size_t j = 0; j < faults.size(); ++j) {
    const auto has = [&](const std::vector<std::string>& v) { return std::find(v.begin(), v.end(), faults[j]) != v.end(); };
    m[j] = detect.empty() ? !has(decouple) : has(detect);
  }
  return m;
}
// A design with --hdesign: the column count of H against the nullspace (the library's
// std::invalid_argument "hdesign: ...") is bad input naming the H file and the key.
template <typename F>
auto with_hdesign(const HDesignFile* h, std::size_t i, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    if (h == nullptr || m.rfind("hdesign: ", 0) != 0) throw;
    throw InputError(h->path, h->key(i), m.substr(9));
  }
}

// Runs a synthesis step; a NumericalError it throws (a staircase, a QZ that failed) becomes a
// failure naming the model file and the group: "MODEL.toml: faults f1,f2: ...".
template <typename F>
auto named(const std::string& model, const std::string& key, F&& f) {
  try {
    return f();
  } catch (const NumericalError& e) {
    throw NumericalFailure(model + ": " + key + ": " + e.what());
  }
}

// The numerical failure of another method's synthesis (approximate, kalman, robust-lmi), named
// with the model file and the method when its message does not name the file already.
template <typename F>
void naming_model(const std::string& model, const char* method, F&& f) {
  try {
    f();
  } catch (const NumericalFailure& e) {
    const std::string m = e.what();
    if (m.rfind(model + ": ", 0) == 0) throw;
    throw NumericalFailure(model + ": --method " + method + ": " + m);
  }
}

// --method: "nullspace" | "parity" | "approximate" and "zoh" | "tustin", comma-separated, each at most once.
struct Methods {
  bool parity = false;
  bool approximate = false;
  std::string discretization = "zoh";
};
Methods parse_methods(const std::string& text) {
  Methods m;
  bool synthesis = false, discretization = false;
  for (const auto& item : split_list(text)) {
    bool& seen = item == "nullspace" || item == "parity" || item == "approximate" ? synthesis : discretization;
    if (item != "nullspace" && item != "parity" && item != "approximate" && item != "zoh" && item != "tustin")
      throw UsageError("--method: expected nullspace or parity (or approximate), and/or zoh or tustin; found '" + item + "'");
    if (seen) throw UsageError("--method: '" + item + "' repeats a choice already made");
    seen = true;
    if (item == "parity") m.parity = true;
    if (item == "approximate") m.approximate = true;
    if (item == "zoh" || item == "tustin") m.discretization = item;
  }
  return m;
}

// The least-order parity relation of a request as a ResidualGenerator of the discrete plant:
// internal form, certificate, fault gains scaled as the nullspace designs (the smallest H-inf
// gain over the detected faults is 1). The signature is the parity test's (||w T_fj|| relative to
// ||T_fj||, ParityOptions::zero_tolerance): the rule under which the parity signatures are the
// achievable signatures of the nullspace method (tests/unit/arr/parity_space_test.cpp). A detected
// fault whose internal-form gain is below FDtol by the nullspace designs' pointwise rule (structure_matrix.h; a
// fault seen only through weak couplings; the FIR has no low-pass denominator to lift it) is
// named in a note.
struct ParityDesign {
  ResidualGenerator generator;
  Index order = -1;
  std::string failure;        // empty when designed
  std::vector<std::string> weak;  // detected faults whose internal-form gain is below FDtol
};
ParityDesign parity_design(const FaultPlant& fp, const std::vector<std::string>& detect,
                           const std::vector<std::string>& decouple, const StructureOptions& structure) {
  ParityDesign out;
  const arr::ParityRelation rel = arr::least_order_parity_relation(fp.plant, detect, decouple);
  if (!usable(rel.status)) {
    out.failure = rel.message;
    return out;
  }
  ResidualGenerator& rg = out.generator;
  rg.Q = rel.generator;
  rg.signature = rel.signature;
  internal_form(fp, rg);
  std::vector<double> hn = column_norms(rg.Rf);
  double gmin = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < fp.faults.size(); ++j)
    if (rel.signature[j]) gmin = std::min(gmin, hn[j]);
  if (std::isfinite(gmin) && gmin > 0) {
    const double s = 1.0 / gmin;
    rg.Q = rg.Q.with_matrices(rg.Q.A(), rg.Q.E(), rg.Q.B(), s * rg.Q.C(), s * rg.Q.D());
    internal_form(fp, rg);
    for (auto& x : hn) x *= s;
  }
  rg.fault_gain = hn;
  rg.fault_dc_gain.assign(hn.size(), 0.0);
  if (const auto g0 = dc_gain(rg.Rf))
    for (Index j = 0; j < g0->cols(); ++j) rg.fault_dc_gain[static_cast<std::size_t>(j)] = g0->col(j).norm();
  // The strong signature and the weak one of the internal form, on the scales of the nullspace
  // designs (the pointwise rule of structure_matrix.h).
  const FaultStructure fs = fault_structure(rg.Rf, rg.Q, plant_to_reads(fp, fp.plant.input_indices("f")), structure);
  rg.strong_signature = fs.strong;
  for (std::size_t j = 0; j < fp.faults.size(); ++j)
    if (rel.signature[j] && !fs.weak[j]) {
      char b[200];
      std::snprintf(b, sizeof b, "%s relative gain %.3g (below FDtol by the nullspace designs' pointwise rule)",
                    fp.faults[j].c_str(), fs.gain[j]);
      out.weak.push_back(b);
    }
  std::vector<Index> cols = fp.plant.input_indices("u");
  for (Index j : fp.plant.input_indices("d")) cols.push_back(j);
  for (Index j : fault_columns(fp, decouple)) cols.push_back(j);
  rg.decoupling_residual = decoupling_residual(rg.Q, plant_to_reads(fp, cols));
  out.order = rel.order;
  return out;
}

void run(const Args& a) {
  if (a.gamma_level != 0.0) {
    bool approximate = false;
    for (const auto& item : split_list(a.method)) approximate = approximate || item == "approximate";
    if (!approximate) throw UsageError("--gamma-level: only with --method approximate");
  }
  if (a.minimal_bank) check_minimal_bank_options(a.method, !a.spec.empty() || a.all);
  if (!a.norm.empty() && !is_model_matching_method(a.method))
    throw UsageError("--norm: only with --method model-matching (approximate model matching)");
  if ((a.atol != 0.0 || a.rtol != 0.0 || !a.hdesign.empty()) && (is_robust_lmi_method(a.method) || is_kalman_method(a.method)))
    throw UsageError(std::string(a.hdesign.empty() ? "--atol/--rtol" : "--hdesign") + ": only with the nullspace method");
  if (is_robust_lmi_method(a.method)) {
    if (a.max_work_given && !(std::isfinite(a.max_work) && a.max_work > 0.0))
      throw UsageError("--max-work: must be a finite number > 0");
    const bool other = (!a.faults.empty() && !a.band.empty()) || !a.decouple.empty() || a.exclusive || !a.spec.empty() || a.all ||
                       !a.poles.empty() || a.sdeg != 0.0 || a.strong || !a.freq.empty() || a.rdim != 0 ||
                       !a.noise_from.empty();
    std::string disc = "zoh";
    for (const auto& item : split_list(a.method))
      if (item == "tustin") disc = "tustin";
    if (!a.band.empty()) {
      if (!a.reference.empty())
        throw UsageError("--reference: not with --band (the H-/H-inf observer of --band has no reference model)");
      naming_model(a.model, "robust-lmi", [&] {
        run_hminus_hinf_design(
            {a.model, a.out, a.band, a.sdpa, a.gamma_max, a.ts, disc, a.prewarp, a.as_json, other, a.max_work});
      });
      return;
    }
    naming_model(a.model, "robust-lmi", [&] {
      run_robust_lmi_design(
          {a.model, a.out, a.sdpa, a.gamma_max, a.ts, disc, a.prewarp, a.as_json, other, a.reference, a.max_work, a.faults});
    });
    return;
  }
  if (a.gamma_max != 0.0 || !a.sdpa.empty()) throw UsageError("--gamma-max/--sdpa: only with --method robust-lmi");
  if (a.max_work_given) throw UsageError("--max-work: only with --method robust-lmi");
  if (!a.band.empty()) throw UsageError("--band: only with --method robust-lmi");
  if (is_kalman_method(a.method)) {
    const bool other = !a.faults.empty() || !a.decouple.empty() || a.exclusive || !a.spec.empty() || a.all ||
                       !a.poles.empty() || a.sdeg != 0.0 || a.strong || !a.freq.empty() || a.prewarp != 0.0;
    naming_model(a.model, "kalman", [&] { run_kalman_design({a.model, a.out, a.noise_from, a.ts, a.as_json, other}); });
    return;
  }
  if (!a.noise_from.empty()) throw UsageError("--noise-from: only with --method kalman");
  if (is_model_matching_method(a.method)) {
    const bool other = !a.decouple.empty() || a.exclusive || !a.spec.empty() || a.all || a.strong || !a.freq.empty() ||
                       a.fdtol != 0.0 || a.fdgaintol != 0.0 || a.rdim != 0 || a.atol != 0.0 || a.rtol != 0.0 ||
                       !a.hdesign.empty() || a.attenuate_other || a.minimal_bank;
    const ModelMatchingDesignArgs ma{a.model, a.out, a.reference, a.faults, a.poles, model_matching_discretization(a.method),
                                     a.sdeg, a.ts, a.prewarp, a.as_json, a.norm};
    naming_model(a.model, "model-matching", [&] { run_model_matching_design(ma, other); });
    return;
  }
  if (!a.reference.empty()) throw UsageError("--reference: only with --method model-matching");
  const Model model = Model::load(a.model);
  const Methods methods = parse_methods(a.method);
  if (methods.approximate) {
    if (a.all) throw UsageError("--all: not with --method approximate (give the rows with --spec)");
    if (!a.spec.empty() && (!a.faults.empty() || !a.decouple.empty() || a.exclusive))
      throw UsageError("--spec: not with --faults/--decouple/--exclusive (each row names its faults)");
    if (a.attenuate_other && a.spec.empty()) throw UsageError("--attenuate-other: only with --spec");
    if (a.atol != 0.0 || a.rtol != 0.0) throw UsageError("--atol/--rtol: only with the nullspace method");
    if (!a.hdesign.empty()) throw UsageError("--hdesign: only with the nullspace method");
    if (a.strong || a.fdtol != 0.0 || a.fdgaintol != 0.0)
      throw UsageError("--strong/--fdtol/--fdgaintol: not with --method approximate (the faults are detected weakly, with the best gap)");
    ApproximateDesignArgs aa{a.model, a.out, a.faults, a.decouple, a.poles, a.freq, methods.discretization, a.sdeg, a.ts,
                             a.prewarp, a.rdim, a.exclusive, a.as_json, {}, a.attenuate_other};
    aa.gamma_level = a.gamma_level;
    if (!a.spec.empty()) aa.read_spec = [path = a.spec](const std::vector<std::string>& faults) { return read_spec(path, faults); };
    naming_model(a.model, "approximate", [&] { run_approximate_design(aa); });
    return;
  }
  if (a.rdim != 0 && methods.parity) throw UsageError("--rdim: not with --method parity (one parity relation per request)");
  check_rank_tolerances(a.atol, a.rtol);
  if ((a.atol != 0.0 || a.rtol != 0.0) && methods.parity) throw UsageError("--atol/--rtol: only with the nullspace method");
  if (!a.hdesign.empty() && methods.parity) throw UsageError("--hdesign: only with the nullspace method");
  if (a.rdim < 0) throw UsageError("--rdim: must be at least 1 (the number of residual outputs)");
  if (a.attenuate_other) throw UsageError("--attenuate-other: only with --method approximate --spec");
  StateSpace plant = design_plant(model);
  const bool model_is_discrete = plant.is_discrete();
  std::string plant_note;
  if (methods.parity) {
    if (!a.poles.empty() || a.sdeg != 0.0) throw UsageError("--poles/--sdeg: a parity relation has its poles at 0 (not with --method parity)");
    if (a.strong) throw UsageError("--strong: not with --method parity (weak detection only)");
    if (!plant.is_discrete()) {
      if (!(a.ts > 0))
        throw UsageError("--method parity: " + a.model + " is continuous-time; give --ts <seconds> to discretize it for the parity design");
      DiscretizeOptions d;
      d.method = methods.discretization == "tustin" ? Discretization::tustin : Discretization::zoh;
      d.prewarp = a.prewarp;
      plant = c2d(plant, a.ts, d);
      char b[160];
      std::snprintf(b, sizeof b, "method=parity on the plant discretized at ts = %.17g s (%s)", a.ts, methods.discretization.c_str());
      plant_note = b;
    } else if (a.ts > 0 && std::abs(a.ts - plant.ts()) > 1e-9 * plant.ts()) {
      throw UsageError("--ts: " + a.model + " is discrete-time at ts = " + std::to_string(plant.ts()) + " s; a parity design runs at that sample time");
    }
  }
  const FaultPlant fp = fault_plant(plant);
  if (fp.nf == 0) throw UsageError(a.model + ": inputs.f: the model has no faults to design for");
  const int modes = (a.all ? 1 : 0) + (!a.spec.empty() ? 1 : 0) + (!a.faults.empty() ? 1 : 0);
  if (modes > 1) throw UsageError("--faults, --spec and --all exclude each other");
  DetectionOptions base;
  base.strong = a.strong;
  base.structure.fd_tol = a.fdtol;
  base.structure.fd_gain_tol = a.fdgaintol;
  if (!a.freq.empty()) base.structure.freqs = parse_numbers(a.freq, "--freq");
  base.poles = pole_options(a.poles, a.sdeg, plant.is_discrete());
  if (a.rdim > 0) base.rdim = static_cast<Index>(a.rdim);
  base.tol = a.atol;
  base.rtol = a.rtol;
  const ExportOptions xo = export_options(a.ts, methods.discretization, a.prewarp);  // validate before work

  std::vector<std::vector<int>> rows;
  if (a.all) {
    SignatureOptions so;
    so.strong = a.strong;
    so.structure = base.structure;
    so.tol = a.atol;
    so.rtol = a.rtol;
    if (methods.parity) {
      rows = arr::parity_signatures(fp.plant, fp.plant.order()).signatures;
    } else {
      rows = named(a.model, "signatures", [&] { return achievable_signatures(fp, so).signatures; });
    }
  } else if (!a.spec.empty()) {
    rows = read_spec(a.spec, fp.faults);
  }
  std::optional<HDesignFile> hfile;
  if (!a.hdesign.empty()) {
    hfile = read_hdesign(a.hdesign, !rows.empty(), rows.size());
    for (std::size_t i = 0; i < hfile->H.size(); ++i)
      if (a.rdim > 0 && hfile->H[i].rows() != a.rdim)
        throw UsageError("--rdim: " + std::to_string(a.rdim) + " differs from the " + std::to_string(hfile->H[i].rows()) +
                         " rows of " + a.hdesign + " " + hfile->key(i) + " (H sets the residual outputs)");
  }
  std::vector<ResidualGenerator> gens;
  std::vector<Index> parity_orders;  // per generator, with --method parity
  std::vector<BasisInfo> basis;      // per generator, with the nullspace method
  std::vector<std::string> weak_notes;
  std::vector<std::string> failures;
  std::vector<std::string> failed_rows;  // the same, each naming the row's faults (the error when none is designed)
  // Per generator of the nullspace method (parallel to basis): the synthesis status and message, and
  // what it was asked to do -- the label of the request and the mask of the faults to decouple.
  std::vector<std::pair<std::string, std::string>> gen_status;
  std::vector<std::string> gen_label;
  std::vector<std::vector<int>> gen_decouple;
  if (methods.parity && !rows.empty()) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      std::vector<std::string> detect, decouple;
      for (std::size_t j = 0; j < fp.faults.size(); ++j) (rows[i][j] ? detect : decouple).push_back(fp.faults[j]);
      const std::string key = faults_key(fp.faults, rows[i]);
      ParityDesign pd = named(a.model, key, [&] { return parity_design(fp, detect, decouple, base.structure); });
      if (!pd.failure.empty()) {
        failures.push_back("row " + std::to_string(i + 1) + ": " + pd.failure);
        failed_rows.push_back("row " + std::to_string(i + 1) + ", " + key + ": " + pd.failure);
        continue;
      }
      pd.generator.name = "r" + std::to_string(i + 1);
      for (const auto& w : pd.weak) weak_notes.push_back(pd.generator.name + ": " + w);
      gens.push_back(std::move(pd.generator));
      parity_orders.push_back(pd.order);
    }
  } else if (!rows.empty()) {
    IsolationBank bank;
    if (!hfile) {
      bank = named(a.model, a.all ? "--all rows" : "--spec rows", [&] { return isolation_bank(fp, rows, base); });
    } else {  // one H per row: each row its own one-row bank
      for (std::size_t i = 0; i < rows.size(); ++i) {
        DetectionOptions oi = base;
        oi.hdesign = hfile->H[i];
        IsolationBank one = with_hdesign(&*hfile, i, [&] {
          return named(a.model, faults_key(fp.faults, rows[i]), [&] { return isolation_bank(fp, {rows[i]}, oi); });
        });
        one.generators[0].generator.name = "r" + std::to_string(i + 1);
        bank.generators.push_back(std::move(one.generators[0]));
      }
    }
    for (std::size_t i = 0; i < bank.generators.size(); ++i) {
      check_rdim(a.rdim, bank.generators[i], a.model, "row " + std::to_string(i + 1));
      if (usable(bank.generators[i].status)) {
        gens.push_back(bank.generators[i].generator);
        basis.push_back(basis_info(bank.generators[i]));
        gen_status.emplace_back(std::string(to_string(bank.generators[i].status)), bank.generators[i].message);
        gen_label.push_back("row " + std::to_string(i + 1));
        std::vector<int> dec(rows[i].size());
        for (std::size_t j = 0; j < dec.size(); ++j) dec[j] = rows[i][j] ? 0 : 1;
        gen_decouple.push_back(std::move(dec));
      } else {
        failures.push_back("row " + std::to_string(i + 1) + ": " + bank.generators[i].message);
        failed_rows.push_back("row " + std::to_string(i + 1) + ", " + faults_key(fp.faults, rows[i]) + ": " +
                              bank.generators[i].message);
      }
    }
  } else {
    DetectionOptions o = base;
    const FaultChoice fc = fault_choice(fp.faults, a.faults, a.decouple, a.exclusive);
    o.detect = fc.detect;
    o.decouple = fc.decouple;
    const std::string key = faults_key(fp.faults, detect_mask(fp.faults, o.detect, o.decouple));
    if (hfile) o.hdesign = hfile->H[0];
    if (methods.parity) {
      ParityDesign pd = named(a.model, key, [&] { return parity_design(fp, o.detect, o.decouple, base.structure); });
      if (!pd.failure.empty()) throw NumericalFailure(a.model + ": " + key + ": " + pd.failure);
      pd.generator.name = "r1";
      for (const auto& w : pd.weak) weak_notes.push_back(pd.generator.name + ": " + w);
      gens.push_back(std::move(pd.generator));
      parity_orders.push_back(pd.order);
    } else {
      DetectionResult r = with_hdesign(hfile ? &*hfile : nullptr, 0, [&] {
        return named(a.model, key, [&] { return exact_fault_detection(fp, o); });
      });
      check_rdim(a.rdim, r, a.model, "");
      if (!usable(r.status)) throw NumericalFailure(a.model + ": " + key + ": " + r.message);
      r.generator.name = "r1";
      basis.push_back(basis_info(r));
      gen_status.emplace_back(std::string(to_string(r.status)), r.message);
      gen_label.push_back(key);
      std::vector<int> dec(fp.faults.size(), 0);
      for (std::size_t j = 0; j < dec.size(); ++j)
        dec[j] = std::find(o.decouple.begin(), o.decouple.end(), fp.faults[j]) != o.decouple.end();
      gen_decouple.push_back(std::move(dec));
      gens.push_back(std::move(r.generator));
    }
  }
  if (!failures.empty() && gens.empty()) {
    std::string m = a.model + ": no generator could be designed: ";
    for (std::size_t i = 0; i < failed_rows.size(); ++i) m += (i ? "; " : "") + failed_rows[i];
    throw NumericalFailure(m);
  }
  for (std::size_t i = 0; i < gens.size(); ++i)
    if (gens[i].name.empty()) gens[i].name = "r" + std::to_string(i + 1);
  // The decoupling certificate (exact_detection.cpp's kDecouplingBound): a solved_inaccurate generator
  // whose achieved signature still has every fault to decouple at zero and whose decoupling residual is
  // within the bound (e.g. an order above the least order) is written, with a warning on standard
  // error; one where such a fault leaks, or u and d leak, is not the requested generator: exit 1, no file.
  {
    // The synthesis' bound (lib/src/synthesis/exact_detection.cpp), loosened to the user's relative
    // rank tolerance: with --rtol r the couplings below r are neglected by request, and the residual
    // they leave is of that size (tests/cli/data/tolerance: r = 1e-6 leaves 2.1e-8).
    const double kDecouplingBound = std::max(1e-8, a.rtol);
    std::vector<std::string> leaks;
    for (std::size_t i = 0; i < gen_status.size() && i < gens.size(); ++i) {
      if (gen_status[i].first == "solved") continue;
      std::string names;
      for (std::size_t j = 0; j < gen_decouple[i].size() && j < gens[i].signature.size(); ++j)
        if (gen_decouple[i][j] && gens[i].signature[j]) names += (names.empty() ? "" : ", ") + fp.faults[j];
      char res[64];
      std::snprintf(res, sizeof res, "%.1e", gens[i].decoupling_residual);
      char bound[32];
      std::snprintf(bound, sizeof bound, "%.0e", kDecouplingBound);
      if (!names.empty()) {
        leaks.push_back(gen_label[i] + ": " + names + " should be decoupled but leak (decoupling residual " + res + ")");
      } else if (!(gens[i].decoupling_residual <= kDecouplingBound)) {
        // Not a decoupling generator at all: the controls and disturbances reach the residual.
        leaks.push_back(gen_label[i] + ": the controls and disturbances are not decoupled (decoupling residual " +
                        res + " > " + bound + ")");
      } else {
        std::cerr << "fdi: warning: " << a.model << ": " << gens[i].name << " (" << gen_label[i]
                  << "): " << gen_status[i].first << ": " << gen_status[i].second;
        if (gen_status[i].second.find("decoupling residual") == std::string::npos)
          std::cerr << " (decoupling residual " << res << ")";
        std::cerr << "\n";
      }
    }
    if (!leaks.empty()) {
      std::string m = a.model + ": ";
      for (std::size_t i = 0; i < leaks.size(); ++i) m += (i ? "; " : "") + leaks[i];
      throw NumericalFailure(m);
    }
  }
  const std::optional<BankRealization> bank = a.minimal_bank ? std::optional(minimal_bank(gens)) : std::nullopt;
  DesignSpec spec = design_from_generators(model, plant, gens, saved_command_line());
  if (bank) attach_minimal_bank(spec, *bank);
  for (const auto& f : failures) spec.provenance.notes.push_back("not designed: " + f);
  if (methods.parity) {
    json orders = json::object();
    for (std::size_t i = 0; i < gens.size(); ++i) {
      orders[gens[i].name] = parity_orders[i];
      spec.generators[i].extra_json = json{{"parity_order", parity_orders[i]}}.dump();
    }
    spec.provenance.extra_json = json{{"method", "parity"}, {"parity_orders", orders}}.dump();
    if (!plant_note.empty()) spec.provenance.notes.push_back(plant_note);
    for (const auto& w : weak_notes) spec.provenance.notes.push_back(w);
  }
  write_design(spec, a.out, xo);
  if (a.as_json) {
    json j;
    j["design"] = a.out;
    j["faults"] = fp.faults;
    json g = json::array();
    for (std::size_t i = 0; i < gens.size(); ++i) {
      json s = generator_summary(gens[i], fp.faults);
      if (i < basis.size()) {  // the nullspace method: fdichkspec's information per generator
        s["rdim"] = gens[i].Q.num_outputs();
        s["nullspace_dim"] = basis[i].nullspace_dim;
        s["basis_order"] = basis[i].basis_order;
        s["least_order"] = basis[i].least_order;
        s["degrees"] = basis[i].degrees;
        s["hdesign"] = matrix(basis[i].hdesign);
      }
      if (i < gen_status.size()) {  // the synthesis status of the generator (core/status.h) and its message
        s["status"] = gen_status[i].first;
        s["message"] = gen_status[i].second;
      }
      g.push_back(s);
    }
    j["generators"] = g;
    if (!methods.parity) {  // parallel to generators, the keys of `fdi signatures --json`
      json rdims = json::array(), orders = json::array(), least = json::array(), degrees = json::array();
      for (const BasisInfo& b : basis) {
        rdims.push_back(b.nullspace_dim);
        orders.push_back(b.basis_order);
        least.push_back(b.least_order);
        degrees.push_back(b.degrees);
      }
      j["rdims"] = rdims;
      j["orders"] = orders;
      j["least_orders"] = least;
      j["degrees"] = degrees;
    }
    j["not_designed"] = failures;
    j["method"] = methods.parity ? "parity" : "nullspace";
    if (methods.parity) {
      j["parity_orders"] = parity_orders;
      if (!plant_note.empty()) j["plant"] = plant_note;
      j["weakly_detected"] = weak_notes;
    }
    if (bank) minimal_bank_json(j, *bank);
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "wrote " << a.out << ": " << gens.size() << " generator(s)";
  if (methods.parity) std::cout << ", parity relations";
  if (xo.ts > 0) std::cout << (methods.parity && !model_is_discrete ? ", plant" : "") << ", discretized at ts = " << xo.ts << " s (" << methods.discretization << ")";
  std::cout << "\n  name  order  signature  decoupling residual\n";
  for (const auto& x : gens) {
    std::string s;
    for (int b : x.signature) s += b ? '1' : '.';
    char line[160];
    std::snprintf(line, sizeof line, "  %-5s %-6ld %s  %.2e\n", x.name.c_str(), static_cast<long>(x.order()), s.c_str(), x.decoupling_residual);
    std::cout << line;
  }
  for (const auto& f : failures) std::cout << "  not designed: " << f << "\n";
  for (const auto& w : weak_notes) std::cout << "  weakly detected: " << w << "\n";
  if (bank) print_minimal_bank(std::cout, *bank);
}

void add(CLI::App& app) {
  auto* cmd = app.add_subcommand("design", "Exact least-order residual generators, written as a design file");
  auto a = std::make_shared<Args>();
  cmd->add_option("MODEL", a->model, "model file (fdi-model/1)")->required();
  cmd->add_option("-o,--output", a->out, "design file to write (fdi-design/1)")->required();
  cmd->add_option("--faults", a->faults, "faults to detect (comma separated; default: all)");
  cmd->add_option("--decouple", a->decouple, "faults to decouple exactly (comma separated)");
  cmd->add_flag("--exclusive", a->exclusive, "decouple every fault not in --faults");
  cmd->add_option("--spec", a->spec, "structure matrix: JSON with \"faults\" and \"signatures\"");
  cmd->add_flag("--all", a->all, "one generator for every achievable signature");
  cmd->add_option("--poles", a->poles, "residual poles, e.g. -1,-2,-1+2j (default: all at --sdeg)");
  // --sdeg and every other numeric option: ranges in strict_numeric_options (cli.cpp)
  cmd->add_option("--sdeg", a->sdeg, "pole for the slots --poles leaves (default -1; discrete 0.5)");
  cmd->add_flag("--strong", a->strong, "require strong detectability (DC, or --freq)");
  cmd->add_option("--freq", a->freq, "frequencies of the strong test [rad/s]");
  cmd->add_option("--fdtol", a->fdtol, "relative zero test (default 1e-4)");
  cmd->add_option("--fdgaintol", a->fdgaintol, "relative strong-gain threshold (default 0.01)");
  cmd->add_option("--atol", a->atol, "nullspace method: absolute rank tolerance of every rank decision (default 0: the scaled rule)");
  cmd->add_option("--rtol", a->rtol, "nullspace method: relative rank tolerance, tol = max(atol, rtol * ||plant||) (default 0)");
  cmd->add_option("--hdesign", a->hdesign,
                  "nullspace method: JSON with \"H\" (or \"rows\": one per --spec row), Q = H * the nullspace basis");
  cmd->add_option("--ts", a->ts, "discretize at export with this sample time [s]");
  cmd->add_option("--method", a->method,
                  "nullspace (default), parity or approximate, and/or zoh (default) or tustin (discretization); comma-separated");
  cmd->add_option("--prewarp", a->prewarp, "Tustin prewarp frequency [rad/s]");
  cmd->add_flag("--attenuate-other", a->attenuate_other,
                "--method approximate --spec: attenuate the faults outside each row with w instead of decoupling them");
  cmd->add_option("--rdim", a->rdim,
                  "residual outputs: nullspace (default 1, at most the nullspace dimension) or approximate (default: all "
                  "nullspace rows, the optimal gap)");
  cmd->add_option("--gamma-level", a->gamma_level,
                  "--method approximate: the admissible noise level, Q scaled so that ||Rw||_inf = this (the gap unchanged; "
                  "Varga 2017, Procedure AFD; default: unscaled, 1 in the standard case)");
  cmd->add_option("--noise-from", a->noise_from,
                  "--method kalman: scenario whose [noise] gives the covariances (outputs, w inputs) and the ts");
  cmd->add_option("--gamma-max", a->gamma_max, "--method robust-lmi: require gamma_guaranteed <= this bound");
  cmd->add_option("--sdpa", a->sdpa, "--method robust-lmi: also write the LMI problem as an SDPA sparse file");
  cmd->add_option("--max-work", a->max_work,
                  "--method robust-lmi: the cap of the SDP work (vertices x unknowns^2 x LMI order^2; default 1e9) "
                  "above which the design is refused before any solve");
  cmd->add_option("--band", a->band,
                  "--method robust-lmi: w1,w2 [rad/s]: the H-/H-inf observer maximising the H- index of f -> r on this band "
                  "subject to ||(u, d, w) -> r||_inf < --gamma-max (default 1) over the box");
  cmd->add_option("--reference", a->reference,
                  "--method model-matching: the reference Mr (MR.toml: faults -> residuals) or identity (fault estimation); "
                  "--method robust-lmi: identity (the static Mr = I), exact (the nominal exact generator's Rf, normalised) "
                  "or MR.toml, a dynamic reference");
  cmd->add_option("--norm", a->norm, "--method model-matching: hinf or h2, approximate model matching (min ||[Q Gf~ - M Mr, Q Gw~]||)");
  cmd->add_flag("--minimal-bank", a->minimal_bank,
                "--spec/--all: report the global minimal realization of the bank (its order; design_bank.h)");
  cmd->add_flag("--json", a->as_json, "print a JSON summary");
  cmd->callback([a, cmd] {
    a->max_work_given = cmd->count("--max-work") > 0;
    run(*a);
  });
}
const bool registered = register_command(30, add);

}  // namespace
}  // namespace fdi::cli

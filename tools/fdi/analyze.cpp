// fdi analyze MODEL.toml [--json]: dimensions, names, groups, parameters, poles and stability,
// and for each input group's map to the outputs: invariant zeros, normal rank, H-infinity norm
// with its peak frequency, H2 norm and DC gain. A transfer-function model ([transfer]) is
// analyzed on the minimal realization of its exact realization; both forms are printed (the
// entries, the realization's matrices).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "fdi/analysis/dc_gain.h"
#include "fdi/analysis/h2_norm.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/minimal_descriptor_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/analysis/system_pencil.h"
#include "fdi/model/model_file.h"

namespace fdi::cli {
namespace {

const char* const kGroups[] = {"u", "d", "w", "f"};

struct GroupReport {
  std::string group;
  HinfResult hinf;
  H2Result h2;
  std::optional<Matrix> dc;
  CVector zeros;
  Index rank = 0;
};

std::string fmt(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (std::isnan(x)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

std::string fmt(Complex z) {
  if (z.imag() == 0) return fmt(z.real());
  return fmt(z.real()) + (z.imag() < 0 ? " - " : " + ") + fmt(std::abs(z.imag())) + "j";
}

// An entry of [transfer] as written (a constant from [[faults]] as its value).
std::string entry_text(const Expression& e) {
  return e.text().empty() ? fmt(e.evaluate({})) : e.text();
}

// The entries of one group: rows = outputs, columns = the group's inputs.
std::vector<std::vector<std::string>> transfer_rows(const Model& m, const StateSpace& sys,
                                                    const char* g) {
  std::vector<std::vector<std::string>> rows;
  for (Index i = 0; i < sys.num_outputs(); ++i) {
    rows.emplace_back();
    for (Index k : sys.input_indices(g)) rows.back().push_back(entry_text(m.transfer_entry(i, k)));
  }
  return rows;
}

std::string matrix_text(const Matrix& M) {
  std::string t = "[";
  for (Index i = 0; i < M.rows(); ++i) {
    for (Index j = 0; j < M.cols(); ++j) t += (j ? ", " : "") + fmt(M(i, j));
    if (i + 1 < M.rows()) t += "; ";
  }
  return t + "]";
}

int run(const std::string& path, bool as_json) {
  const Model model = Model::load(path);
  const StateSpace exact = model.evaluate();
  const StateSpace sys =
      model.is_transfer() ? minimal_descriptor_realization(exact).system : exact;
  const std::vector<std::string> states = model.is_transfer() ? sys.state_names() : model.states();
  const Poles P = poles(sys);
  if (!usable(P.status)) throw NumericalFailure("the eigenvalue computation did not converge");
  const bool stable = is_stable(P, sys.is_discrete());
  std::vector<GroupReport> groups;
  for (const char* g : kGroups) {
    if (sys.input_indices(g).empty()) continue;
    GroupReport r;
    r.group = g;
    const StateSpace gs = sys.input_group(g);
    r.hinf = hinf_norm(gs);
    r.h2 = h2_norm(gs);
    r.dc = dc_gain(gs);
    r.zeros = invariant_zeros(gs);
    r.rank = normal_rank(gs);
    groups.push_back(std::move(r));
  }
  const ParameterSet& ps = model.parameters();
  const Vector& values = ps.nominal_values();

  if (as_json) {
    json j;
    j["model"] = model.name();
    j["file"] = path;
    j["sha256"] = model.sha256();
    j["domain"] = sys.is_discrete() ? "discrete" : "continuous";
    j["ts"] = sys.is_discrete() ? json(sys.ts()) : json(nullptr);
    j["order"] = sys.order();
    j["descriptor"] = sys.is_descriptor();
    j["states"] = states;
    j["outputs"] = model.outputs();
    json in = json::object();
    for (const char* g : kGroups)
      if (!model.inputs(g).empty()) in[g] = model.inputs(g);
    j["inputs"] = in;
    json par = json::array();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const ParameterSpec& s = ps.spec(i);
      json e = {{"name", s.name}, {"value", number(values(static_cast<Index>(i)))}};
      e["kind"] = s.kind == ParameterSpec::Kind::known       ? "known"
                  : s.kind == ParameterSpec::Kind::uncertain ? "uncertain"
                                                             : "derived";
      if (s.kind == ParameterSpec::Kind::uncertain) {
        e["min"] = s.min;
        e["max"] = s.max;
      }
      if (!s.unit.empty()) e["unit"] = s.unit;
      par.push_back(e);
    }
    j["parameters"] = par;
    j["poles"] = complex_list(P.finite);
    j["infinite_poles"] = P.infinite;
    j["stable"] = stable;
    json hinf = json::object(), peak = json::object(), h2 = json::object(), dc = json::object(),
         zeros = json::object(), rank = json::object();
    for (const auto& r : groups) {
      hinf[r.group] = r.hinf.stable ? number(r.hinf.value) : json(nullptr);
      peak[r.group] = r.hinf.stable && std::isfinite(r.hinf.value)
                          ? (std::isinf(r.hinf.peak_frequency) ? json("inf") : json(r.hinf.peak_frequency))
                          : json(nullptr);
      h2[r.group] = number(r.h2.value);
      dc[r.group] = r.dc ? matrix(*r.dc) : json(nullptr);
      zeros[r.group] = complex_list(r.zeros);
      rank[r.group] = r.rank;
    }
    j["hinf"] = hinf;
    j["hinf_peak"] = peak;
    j["h2"] = h2;
    j["dcgain"] = dc;
    j["zeros"] = zeros;
    j["normal_rank"] = rank;
    json reason = json::object();
    for (const auto& r : groups)
      if (r.hinf.message.rfind("improper", 0) == 0) reason[r.group] = r.hinf.message;
    if (!reason.empty()) j["hinf_reason"] = reason;
    if (model.is_transfer()) {
      json t = json::object();
      t["variable"] = std::string(model.transfer_variable());
      for (const char* g : kGroups)
        if (!model.inputs(g).empty()) t[g] = transfer_rows(model, sys, g);
      j["transfer"] = t;
      j["realization"] = {{"exact_order", exact.order()}, {"order", sys.order()},
                          {"descriptor", sys.is_descriptor()}, {"A", matrix(sys.A())},
                          {"E", matrix(sys.E())}, {"B", matrix(sys.B())}, {"C", matrix(sys.C())},
                          {"D", matrix(sys.D())}};
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }

  std::ostringstream o;
  o << "model      " << model.name() << "  (" << path << ")\n";
  o << "domain     " << (sys.is_discrete() ? "discrete, ts = " + fmt(sys.ts()) + " s" : std::string("continuous"))
    << (sys.is_descriptor() ? ", descriptor" : "") << "\n";
  o << "order      " << sys.order() << "   outputs " << sys.num_outputs() << "\n";
  o << "states     ";
  for (const auto& s : states) o << s << " ";
  o << "\noutputs    ";
  for (const auto& s : model.outputs()) o << s << " ";
  o << "\n";
  for (const char* g : kGroups) {
    if (model.inputs(g).empty()) continue;
    o << "inputs " << g << "   ";
    for (const auto& s : model.inputs(g)) o << s << " ";
    o << "\n";
  }
  if (model.is_transfer()) {
    o << "transfer   in " << model.transfer_variable() << "; realized exactly with " << exact.order()
      << " states, minimal realization of order " << sys.order() << " (below)\n";
    for (const char* g : kGroups) {
      if (model.inputs(g).empty()) continue;
      const auto rows = transfer_rows(model, sys, g);
      for (std::size_t i = 0; i < rows.size(); ++i) {
        o << "  " << (i == 0 ? g : " ") << "  " << model.outputs()[i] << ":";
        for (std::size_t k = 0; k < rows[i].size(); ++k) o << (k ? ", " : " ") << rows[i][k];
        o << "\n";
      }
    }
  }
  if (ps.size() > 0) {
    o << "parameters\n";
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const ParameterSpec& s = ps.spec(i);
      o << "  " << s.name << " = " << fmt(values(static_cast<Index>(i)));
      if (s.kind == ParameterSpec::Kind::uncertain) o << "  in [" << fmt(s.min) << ", " << fmt(s.max) << "]";
      if (s.kind == ParameterSpec::Kind::derived) o << "  = " << s.expression;
      if (!s.unit.empty()) o << "  " << s.unit;
      o << "\n";
    }
  }
  o << "poles      ";
  for (Index i = 0; i < P.finite.size(); ++i) o << fmt(P.finite(i)) << (i + 1 < P.finite.size() ? ", " : "");
  if (P.infinite > 0) o << "  (+" << P.infinite << " infinite)";
  o << "\nstable     " << (stable ? "yes" : "no") << "\n\n";
  o << "group  rank  H-inf        peak [rad/s]  H2           zeros\n";
  for (const auto& r : groups) {
    char line[160];
    const std::string pk = !r.hinf.stable ? "-" : std::isinf(r.hinf.peak_frequency) ? "inf" : fmt(r.hinf.peak_frequency);
    std::snprintf(line, sizeof line, "%-5s  %-4ld  %-11s  %-12s  %-11s  ", r.group.c_str(),
                  static_cast<long>(r.rank), fmt(r.hinf.value).c_str(), pk.c_str(), fmt(r.h2.value).c_str());
    o << line;
    if (r.zeros.size() == 0) o << "none";
    for (Index i = 0; i < r.zeros.size(); ++i) o << fmt(r.zeros(i)) << (i + 1 < r.zeros.size() ? ", " : "");
    o << "\n";
  }
  for (const auto& r : groups)
    if (r.hinf.message.rfind("improper", 0) == 0)
      o << "H-inf " << r.group << ": inf (" << r.hinf.message << ")\n";
  for (const auto& r : groups) {
    o << "\nDC gain " << r.group << " -> y";
    if (!r.dc) {
      o << ": not defined (a pole at " << (sys.is_discrete() ? "z = 1" : "s = 0") << ")\n";
      continue;
    }
    o << "\n";
    for (Index i = 0; i < r.dc->rows(); ++i) {
      o << "  " << model.outputs()[static_cast<std::size_t>(i)] << ":";
      for (Index k = 0; k < r.dc->cols(); ++k) o << "  " << fmt((*r.dc)(i, k));
      o << "\n";
    }
  }
  if (model.is_transfer()) {
    o << "\nrealization (minimal" << (sys.is_descriptor() ? ", descriptor" : "") << ")\n";
    o << "  A = " << matrix_text(sys.A()) << "\n";
    if (sys.is_descriptor()) o << "  E = " << matrix_text(sys.E()) << "\n";
    o << "  B = " << matrix_text(sys.B()) << "\n  C = " << matrix_text(sys.C()) << "\n  D = "
      << matrix_text(sys.D()) << "\n";
  }
  std::cout << o.str();
  return 0;
}

}  // namespace

namespace {
void add_analyze(CLI::App& app) {
  auto* cmd = app.add_subcommand("analyze", "Poles, zeros, norms and DC gains of a model, per input group");
  auto path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("MODEL", *path, "model file (fdi-model/1, TOML)")->required();
  cmd->add_flag("--json", *as_json, "print one JSON object instead of the table");
  cmd->callback([path, as_json] { run(*path, *as_json); });
}
const bool registered = register_command(10, add_analyze);
}  // namespace

}  // namespace fdi::cli

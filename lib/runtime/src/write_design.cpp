#include "fdi/runtime/write_design.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "json.h"

namespace fdi::runtime {
namespace {

using detail::Json;

// ---- building the document tree ------------------------------------------------------------

Json null() { return Json{}; }
Json text(std::string s) {
  Json j;
  j.type = Json::Type::string;
  j.text = std::move(s);
  return j;
}
Json boolean(bool b) {
  Json j;
  j.type = Json::Type::boolean;
  j.boolean = b;
  return j;
}
Json literal(std::string t) {
  Json j;
  j.type = Json::Type::number;
  j.text = std::move(t);
  return j;
}
Json real(double x) { return std::isfinite(x) ? literal(detail::design_number(x)) : null(); }
Json real(const std::optional<double>& x) { return x ? real(*x) : null(); }
Json integer(long long n) { return literal(std::to_string(n)); }
Json array() {
  Json j;
  j.type = Json::Type::array;
  return j;
}
Json object() {
  Json j;
  j.type = Json::Type::object;
  return j;
}
void put(Json& o, std::string key, Json v) { o.members.emplace_back(std::move(key), std::move(v)); }

Json strings(const std::vector<std::string>& v) {
  Json a = array();
  for (const auto& s : v) a.items.push_back(text(s));
  return a;
}
Json bits(const std::vector<std::uint8_t>& v) {
  Json a = array();
  for (auto b : v) a.items.push_back(integer(b));
  return a;
}
Json reals(const double* v, std::size_t n) {
  Json a = array();
  for (std::size_t i = 0; i < n; ++i) a.items.push_back(real(v[i]));
  return a;
}
Json rows(const Matrix& m) {
  Json a = array();
  for (std::size_t i = 0; i < m.rows; ++i) a.items.push_back(reals(m.data.data() + i * m.cols, m.cols));
  return a;
}
Json norms(const Norms& n) {
  Json o = object();
  for (const auto& [k, v] : n) put(o, k, real(v));
  return o;
}
Json evaluation(const Evaluation& e) {
  Json o = object();
  switch (e.kind) {
    case EvaluationKind::abs: put(o, "kind", text("abs")); break;
    case EvaluationKind::rms:
    case EvaluationKind::chi2:
    case EvaluationKind::glr:
      put(o, "kind", text(e.kind == EvaluationKind::rms ? "rms" : e.kind == EvaluationKind::chi2 ? "chi2" : "glr"));
      put(o, "window", integer(static_cast<long long>(e.window)));
      if (e.kind == EvaluationKind::glr && e.profile.rows) {
        put(o, "fault", text(e.fault));
        put(o, "shape", text(e.shape));
        put(o, "profile", rows(e.profile));
      }
      break;
    case EvaluationKind::filter:
      put(o, "kind", text("filter"));
      put(o, "alpha", real(e.alpha));
      put(o, "beta", real(e.beta));
      put(o, "gamma", real(e.gamma));
      break;
    case EvaluationKind::cusum:
      put(o, "kind", text("cusum"));
      put(o, "nu", real(e.nu));
      break;
  }
  return o;
}
Json signals(const std::vector<Signal>& v) {
  Json a = array();
  for (const auto& s : v) {
    Json o = object();
    put(o, "name", text(s.name));
    put(o, "unit", text(s.unit));
    a.items.push_back(std::move(o));
  }
  return a;
}

// Appends the keys of `extra` (an object's JSON text) that `o` does not have yet. Their numbers
// keep the literal text the parser read (a 24-digit integer, 1e999, -0 and 1.50 stay as written).
void merge_extra(Json& o, const std::string& extra, const std::string& key) {
  if (extra.empty()) return;
  Json x = detail::parse_json(extra, key.empty() ? "extra_json" : key + ".extra_json");
  if (!x.is(Json::Type::object)) throw DesignError("", key, "extra_json: not a JSON object");
  for (auto& [k, v] : x.members)
    if (!o.find(k)) put(o, k, std::move(v));
}

Json provenance(const Provenance& p) {
  Json o = object();
  auto str = [&](const char* k, const std::string& v) {
    if (!v.empty()) put(o, k, text(v));
  };
  for (const auto& [key, member] : kProvenanceTextKeys) str(key, p.*member);
  if (p.solver) {
    Json s = object();
    if (!p.solver->name.empty()) put(s, "name", text(p.solver->name));
    put(s, "status", text(p.solver->status));
    if (!p.solver->message.empty()) put(s, "message", text(p.solver->message));
    if (p.solver->gamma) put(s, "gamma", real(*p.solver->gamma));
    if (p.solver->iterations) put(s, "iterations", integer(*p.solver->iterations));
    merge_extra(s, p.solver->extra_json, "provenance.solver");
    put(o, "solver", std::move(s));
  }
  if (!p.norms.empty()) put(o, "norms", norms(p.norms));
  if (!p.notes.empty()) put(o, "notes", strings(p.notes));
  merge_extra(o, p.extra_json, "provenance");
  return o;
}

// The keys a generator, an observer and a shared realization share, "domain" to "D".
template <class Unit>
void put_matrices(Json& o, const Unit& u) {
  put(o, "domain", text(u.domain));
  put(o, "ts", real(u.ts));
  put(o, "A", rows(u.A));
  put(o, "B", rows(u.B));
  put(o, "C", rows(u.C));
  put(o, "D", rows(u.D));
}
// The keys a generator and an observer share, "domain" to "evaluation", in the order written.
template <class Unit>
void put_dynamics(Json& o, const Unit& u) {
  put_matrices(o, u);
  put(o, "evaluation", evaluation(u.evaluation));
}

// A section's text, placed as is by the layout (a number node's text is written verbatim).
Json verbatim(std::string t) { return literal(std::move(t)); }

// A generator's or an observer's object: "name", the keys of `head` in order, then the keys of
// put_dynamics.
template <class Unit>
Json unit_object(const Unit& u, std::vector<std::pair<std::string, Json>> head) {
  Json o = object();
  put(o, "name", text(u.name));
  for (auto& [k, v] : head) put(o, std::move(k), std::move(v));
  put_dynamics(o, u);
  return o;
}

void put_sections(Json& j, const Design& d) {
  if (d.estimation) put(j, "estimation", verbatim(estimation_to_json(*d.estimation)));
  if (d.arr) put(j, "arr", verbatim(arr_to_json(*d.arr)));
}

Json document(const Design& d) {
  Json j = object();
  put(j, "format", text(d.format));
  if (!d.provenance_raw_json.empty()) put(j, "provenance", verbatim(d.provenance_raw_json));
  else if (d.provenance) put(j, "provenance", provenance(*d.provenance));

  Json model = object();
  put(model, "name", text(d.model_name));
  put(model, "domain", text(d.model_domain));
  put(model, "ts", real(d.model_ts));
  if (!d.model_file.empty()) put(model, "file", text(d.model_file));
  if (!d.model_sha256.empty()) put(model, "sha256", text(d.model_sha256));
  put(j, "model", std::move(model));

  Json sig = object();
  put(sig, "outputs", signals(d.outputs));
  put(sig, "controls", signals(d.controls));
  put(j, "signals", std::move(sig));
  put(j, "faults", strings(d.faults));
  put(j, "sample_time", real(d.sample_time));
  Json disc = object();
  put(disc, "method", text(d.discretization.method));
  put(disc, "prewarp", real(d.discretization.prewarp));
  put(disc, "from_ts", real(d.discretization.from_ts));
  put(j, "discretization", std::move(disc));

  if (!d.shared_realizations.empty()) {
    Json sh = array();
    for (std::size_t i = 0; i < d.shared_realizations.size(); ++i) {
      const auto& r = d.shared_realizations[i];
      Json o = object();
      put(o, "name", text(r.name));
      put(o, "order", integer(static_cast<long long>(r.order)));
      put(o, "inputs", strings(r.inputs));
      put(o, "outputs", integer(static_cast<long long>(r.outputs())));
      put_matrices(o, r);
      merge_extra(o, r.extra_json, "shared_realizations[" + std::to_string(i) + "]");
      sh.items.push_back(std::move(o));
    }
    put(j, "shared_realizations", std::move(sh));
  }

  Json gens = array();
  for (std::size_t i = 0; i < d.generators.size(); ++i) {
    const auto& g = d.generators[i];
    if (g.realization) {  // rows of a shared realization: nothing of its own (design.h)
      Json o = object();
      put(o, "name", text(g.name));
      put(o, "signature", bits(g.signature));
      put(o, "realization", integer(static_cast<long long>(*g.realization)));
      Json rw = array();
      rw.items.push_back(integer(static_cast<long long>(g.row_first)));
      rw.items.push_back(integer(static_cast<long long>(g.row_count)));
      put(o, "rows", std::move(rw));
      put(o, "domain", text(g.domain));
      put(o, "ts", real(g.ts));
      put(o, "evaluation", evaluation(g.evaluation));
      put(o, "threshold", real(g.threshold));
      if (g.gamma_robustness) put(o, "gamma_robustness", real(*g.gamma_robustness));
      if (!g.norms.empty()) put(o, "norms", norms(g.norms));
      merge_extra(o, g.extra_json, "residual_generators[" + std::to_string(i) + "]");
      gens.items.push_back(std::move(o));
      continue;
    }
    Json o = unit_object(g, {{"signature", bits(g.signature)},
                             {"order", integer(static_cast<long long>(g.order))},
                             {"inputs", strings(g.inputs)},
                             {"outputs", integer(static_cast<long long>(g.outputs()))}});
    put(o, "threshold", real(g.threshold));
    if (g.gamma_robustness) put(o, "gamma_robustness", real(*g.gamma_robustness));
    if (!g.norms.empty()) put(o, "norms", norms(g.norms));
    merge_extra(o, g.extra_json, "residual_generators[" + std::to_string(i) + "]");
    gens.items.push_back(std::move(o));
  }
  put(j, "residual_generators", std::move(gens));

  if (!d.observers.empty()) {
    Json obs = array();
    for (std::size_t i = 0; i < d.observers.size(); ++i) {
      const auto& ob = d.observers[i];
      Json o = unit_object(ob, {{"kind", text(ob.kind)}, {"inputs", strings(ob.inputs)}, {"outputs", strings(ob.outputs)}});
      if (ob.thresholds.empty())
        put(o, "threshold", null());
      else if (ob.one_threshold || ob.thresholds.size() == 1)
        put(o, "threshold", real(ob.thresholds[0]));
      else
        put(o, "threshold", reals(ob.thresholds.data(), ob.thresholds.size()));
      if (ob.gamma) put(o, "gamma", real(*ob.gamma));
      if (!ob.norms.empty()) put(o, "norms", norms(ob.norms));
      merge_extra(o, ob.extra_json, "observers[" + std::to_string(i) + "]");
      obs.items.push_back(std::move(o));
    }
    put(j, "observers", std::move(obs));
  }

  Json dec = object();
  Json structure = array();
  for (const auto& g : d.generators) structure.items.push_back(bits(g.signature));
  put(dec, "structure", std::move(structure));
  put(dec, "method", text(d.decision.method == DecisionMethod::exact ? "exact" : "hamming"));
  put(dec, "hold_time", real(d.decision.hold_time));
  put(dec, "latch", boolean(d.decision.latch));
  put(dec, "isolation_delay", real(d.decision.isolation_delay));
  if (!d.decision.isolation_matrix.empty()) {
    Json m = array();
    for (const auto& r : d.decision.isolation_matrix) m.items.push_back(bits(r));
    put(dec, "isolation_matrix", std::move(m));
  }
  if (!d.decision.isolability_classes.empty()) {
    Json c = array();
    for (const auto& r : d.decision.isolability_classes) c.items.push_back(strings(r));
    put(dec, "isolability_classes", std::move(c));
  }
  put(j, "decision", std::move(dec));
  put_sections(j, d);
  merge_extra(j, d.extra_json, "");
  return j;
}

// One line: ", " between items, ": " after keys.
std::string one_line(const Json& j) {
  if (j.is(Json::Type::array)) {
    std::string o = "[";
    for (std::size_t i = 0; i < j.items.size(); ++i) o += (i ? ", " : "") + one_line(j.items[i]);
    return o + "]";
  }
  if (j.is(Json::Type::object)) {
    std::string o = "{";
    for (std::size_t i = 0; i < j.members.size(); ++i)
      o += (i ? ", " : "") + detail::quote(j.members[i].key) + ": " + one_line(j.members[i].value);
    return o + "}";
  }
  return detail::dump(j);
}

std::string names(const std::vector<std::string>& v) { return one_line(strings(v)); }
std::string names(const std::vector<Signal>& v) {
  Json a = array();
  for (const auto& s : v) {
    if (s.unit.empty()) {
      a.items.push_back(text(s.name));
      continue;
    }
    Json o = object();
    put(o, "name", text(s.name));
    put(o, "unit", text(s.unit));
    a.items.push_back(std::move(o));
  }
  return one_line(a);
}
std::string number_or_null(const std::optional<double>& x) { return x ? detail::number(*x) : std::string("null"); }

void pretty(const Json& j, std::string& out, int indent);

// The short form of a document of sections only (write_design.h).
std::string section_document(const Design& d) {
  Json top = object();
  put_sections(top, d);
  merge_extra(top, d.extra_json, "");
  std::string o = "{\n  \"format\": " + detail::quote(d.format);
  if (!d.provenance_raw_json.empty()) o += ",\n  \"provenance\": " + d.provenance_raw_json;
  else if (d.provenance) o += ",\n  \"provenance\": " + one_line(provenance(*d.provenance));
  if (!d.model_name.empty())
    o += ",\n  \"model\": {\"name\": " + detail::quote(d.model_name) + ", \"domain\": " + detail::quote(d.model_domain) +
         ", \"ts\": " + number_or_null(d.model_ts) + "}";
  o += ",\n  \"faults\": " + names(d.faults);
  o += ",\n  \"signals\": {\"outputs\": " + names(d.outputs) + ", \"controls\": " + names(d.controls) + "}";
  o += ",\n  \"sample_time\": " + number_or_null(d.sample_time);
  o += ",\n  \"residual_generators\": []";
  for (const auto& [k, v] : top.members) {
    if (k == "format" || k == "provenance" || k == "model" || k == "faults" || k == "signals" || k == "sample_time" ||
        k == "residual_generators")
      continue;
    o += ",\n  " + detail::quote(k) + ": ";
    pretty(v, o, 2);
  }
  return o + "\n}\n";
}

// ---- layout --------------------------------------------------------------------------------

bool scalar(const Json& j) { return !j.is(Json::Type::array) && !j.is(Json::Type::object); }
bool empty_array(const Json& j) { return j.is(Json::Type::array) && j.items.empty(); }

// Arrays of scalars (and matrix rows with no column) on one line, other arrays one element per
// line; objects of scalars inline when short (90 characters), else one key per line.
void pretty(const Json& j, std::string& out, int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string pad2(static_cast<std::size_t>(indent + 2), ' ');
  if (scalar(j)) {
    out += detail::dump(j);
    return;
  }
  if (j.is(Json::Type::array)) {
    if (j.items.empty()) {
      out += "[]";
      return;
    }
    const bool flat = std::all_of(j.items.begin(), j.items.end(), [](const Json& e) { return scalar(e) || empty_array(e); });
    if (flat) {
      out += "[";
      for (std::size_t i = 0; i < j.items.size(); ++i) out += (i ? ", " : "") + detail::dump(j.items[i]);
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.items.size(); ++i) {
      out += pad2;
      pretty(j.items[i], out, indent + 2);
      out += i + 1 < j.items.size() ? ",\n" : "\n";
    }
    out += pad + "]";
    return;
  }
  if (j.members.empty()) {
    out += "{}";
    return;
  }
  bool small = true;
  std::size_t len = 0;
  for (const auto& [k, v] : j.members) {
    if (!scalar(v) && !empty_array(v)) small = false;
    len += k.size() + detail::dump(v).size() + 6;
  }
  if (small && len <= 90) {
    out += "{";
    for (std::size_t i = 0; i < j.members.size(); ++i)
      out += (i ? ", " : "") + detail::quote(j.members[i].key) + ": " + detail::dump(j.members[i].value);
    out += "}";
    return;
  }
  out += "{\n";
  for (std::size_t i = 0; i < j.members.size(); ++i) {
    out += pad2 + detail::quote(j.members[i].key) + ": ";
    pretty(j.members[i].value, out, indent + 2);
    out += i + 1 < j.members.size() ? ",\n" : "\n";
  }
  out += pad + "}";
}

}  // namespace

std::string to_json(const Design& d) {
  if (d.generators.empty() && d.observers.empty() && (d.estimation || d.arr)) return section_document(d);
  std::string out;
  pretty(document(d), out, 0);
  out += "\n";
  return out;
}

}  // namespace fdi::runtime

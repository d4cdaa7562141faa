#include "fdi/runtime/load_design.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <fstream>
#include <limits>
#include <sstream>

#include "json.h"

namespace fdi::runtime {
namespace {

using detail::Json;

// Reads typed values out of the document, naming the key path of anything wrong.
class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw DesignError(file_, path, problem);
  }

  static std::string at(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string at(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

  const Json& object(const Json& j, const std::string& path) const {
    if (!j.is(Json::Type::object)) fail(path, std::string("expected an object, found ") + type_name(j.type));
    return j;
  }
  const Json& array(const Json& j, const std::string& path) const {
    if (!j.is(Json::Type::array)) fail(path, std::string("expected an array, found ") + type_name(j.type));
    return j;
  }
  const Json& required(const Json& obj, const std::string& path, const char* key) const {
    const Json* v = obj.find(key);
    if (!v) fail(at(path, key), "missing");
    return *v;
  }
  // nullptr when absent or null.
  static const Json* optional(const Json& obj, const char* key) {
    const Json* v = obj.find(key);
    return (v && !v->is(Json::Type::null)) ? v : nullptr;
  }

  std::string string(const Json& j, const std::string& path) const {
    if (!j.is(Json::Type::string)) fail(path, std::string("expected a string, found ") + type_name(j.type));
    return j.text;
  }
  double number(const Json& j, const std::string& path) const {
    if (!j.is(Json::Type::number)) fail(path, std::string("expected a number, found ") + type_name(j.type));
    if (!j.finite) fail(path, "not a finite number: " + j.text);
    return j.number;
  }
  std::optional<double> number_or_null(const Json& obj, const std::string& path, const char* key) const {
    const Json* v = optional(obj, key);
    if (!v) return std::nullopt;
    return number(*v, at(path, key));
  }
  std::size_t count(const Json& j, const std::string& path) const {
    const double x = number(j, path);
    if (x < 0 || x != std::floor(x) || x > 1e9)
      fail(path, "expected a non-negative integer, found " + j.text);
    return static_cast<std::size_t>(x);
  }
  bool boolean(const Json& j, const std::string& path) const {
    if (!j.is(Json::Type::boolean)) fail(path, std::string("expected true or false, found ") + type_name(j.type));
    return j.boolean;
  }
  std::vector<std::string> strings(const Json& j, const std::string& path) const {
    array(j, path);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < j.items.size(); ++i) out.push_back(string(j.items[i], at(path, i)));
    return out;
  }
  std::vector<std::uint8_t> bits(const Json& j, const std::string& path) const {
    array(j, path);
    std::vector<std::uint8_t> out;
    for (std::size_t i = 0; i < j.items.size(); ++i) {
      const auto& b = j.items[i];
      if (!b.is(Json::Type::number) || !b.finite || (b.number != 0.0 && b.number != 1.0))
        fail(at(path, i), "a signature bit must be 0 or 1, found " +
                              (b.is(Json::Type::number) ? b.text : std::string(type_name(b.type))));
      out.push_back(b.number == 1.0 ? 1 : 0);
    }
    return out;
  }
  // An array of rows, each an array of the same number of finite numbers. [] is 0 x 0. When the
  // rows differ in length, the first one that is not `cols` long (the columns the unit's sizes
  // give) is named.
  Matrix matrix(const Json& j, const std::string& path, std::size_t cols, const char* what) const {
    array(j, path);
    Matrix m;
    m.rows = j.items.size();
    for (std::size_t i = 0; i < j.items.size(); ++i) array(j.items[i], at(path, i));
    if (!j.items.empty()) m.cols = j.items[0].items.size();
    for (std::size_t i = 0; i < j.items.size(); ++i)
      if (j.items[i].items.size() != m.cols) {
        for (std::size_t r = 0; r < j.items.size(); ++r)
          if (j.items[r].items.size() != cols)
            fail(at(path, r), "row has " + std::to_string(j.items[r].items.size()) + " entries, expected " +
                                  std::to_string(cols) + " (" + what + "; matrices are arrays of rows of equal length)");
      }
    for (std::size_t i = 0; i < j.items.size(); ++i) {
      const std::string rp = at(path, i);
      const Json& row = j.items[i];
      for (std::size_t c = 0; c < row.items.size(); ++c) m.data.push_back(number(row.items[c], at(rp, c)));
    }
    return m;
  }
  Evaluation evaluation(const Json* j, const std::string& path) const {
    Evaluation e;
    if (!j) return e;
    object(*j, path);
    const std::string kind = string(required(*j, path, "kind"), at(path, "kind"));
    if (kind == "abs") {
      e.kind = EvaluationKind::abs;
    } else if (kind == "filter") {
      e.kind = EvaluationKind::filter;
      e.alpha = number(required(*j, path, "alpha"), at(path, "alpha"));
      e.beta = number(required(*j, path, "beta"), at(path, "beta"));
      e.gamma = number(required(*j, path, "gamma"), at(path, "gamma"));
    } else if (kind == "rms" || kind == "chi2") {
      e.kind = kind == "rms" ? EvaluationKind::rms : EvaluationKind::chi2;
      e.window = count(required(*j, path, "window"), at(path, "window"));
    } else if (kind == "cusum") {
      e.kind = EvaluationKind::cusum;
      e.nu = number(required(*j, path, "nu"), at(path, "nu"));
    } else if (kind == "glr") {
      e.kind = EvaluationKind::glr;
      e.window = count(required(*j, path, "window"), at(path, "window"));
      // The GLR of a fault signature (design.h): "profile" (window x outputs), "fault", "shape".
      if (const Json* g = optional(*j, "profile")) {
        const std::string pp = at(path, "profile");
        array(*g, pp);
        const std::size_t cols = g->items.empty() || !g->items[0].is(Json::Type::array) ? 0 : g->items[0].items.size();
        e.profile = matrix(*g, pp, cols, "window x outputs: one row per sample after the onset");
        e.fault = string(required(*j, path, "fault"), at(path, "fault"));
        e.shape = string(required(*j, path, "shape"), at(path, "shape"));
      } else {
        for (const char* k : {"fault", "shape"})
          if (optional(*j, k)) fail(at(path, k), "only with \"profile\" (the GLR of a fault signature)");
      }
    } else {
      fail(at(path, "kind"), "unknown evaluation \"" + kind +
                                 "\" (expected \"abs\", \"filter\", \"rms\", \"chi2\", \"cusum\" or \"glr\")");
    }
    return e;
  }
  // A "norms" object: numbers or null (NaN), in file order.
  Norms norms(const Json& j, const std::string& path) const {
    object(j, path);
    Norms out;
    for (const auto& [k, v] : j.members)
      out.emplace_back(k, v.is(Json::Type::null) ? std::numeric_limits<double>::quiet_NaN() : number(v, at(path, k)));
    return out;
  }
  // The members of `obj` whose keys are not in `known`, as a compact JSON object ("" if none).
  static std::string extra(const Json& obj, std::initializer_list<const char*> known) {
    Json x;
    x.type = Json::Type::object;
    for (const auto& m : obj.members)
      if (std::none_of(known.begin(), known.end(), [&](const char* k) { return m.key == k; })) x.members.push_back(m);
    return x.members.empty() ? std::string() : detail::dump(x);
  }

  std::string domain(const Json& obj, const std::string& path) const {
    const Json* d = optional(obj, "domain");
    if (!d) return "discrete";
    const std::string s = string(*d, at(path, "domain"));
    if (s != "continuous" && s != "discrete")
      fail(at(path, "domain"), "expected \"continuous\" or \"discrete\", found \"" + s + "\"");
    return s;
  }

 private:
  const std::string& file_;
};

std::vector<Signal> read_signals(const Reader& rd, const Json& j, const std::string& path) {
  rd.array(j, path);
  std::vector<Signal> out;
  for (std::size_t i = 0; i < j.items.size(); ++i) {
    const std::string p = Reader::at(path, i);
    const Json& s = j.items[i];
    Signal sig;
    if (s.is(Json::Type::string)) {
      sig.name = s.text;
    } else {
      rd.object(s, p);
      sig.name = rd.string(rd.required(s, p, "name"), Reader::at(p, "name"));
      if (const Json* u = Reader::optional(s, "unit")) sig.unit = rd.string(*u, Reader::at(p, "unit"));
    }
    out.push_back(std::move(sig));
  }
  return out;
}

// order, inputs, domain, ts, A, B, C, D and the optional outputs of a generator or a shared
// realization (the same keys, the same checks).
template <class Unit>
void read_state_space(const Reader& rd, const Json& g, const std::string& p, Unit& r) {
  r.order = rd.count(rd.required(g, p, "order"), Reader::at(p, "order"));
  r.inputs = rd.strings(rd.required(g, p, "inputs"), Reader::at(p, "inputs"));
  r.domain = rd.domain(g, p);
  r.ts = rd.number_or_null(g, p, "ts");
  r.A = rd.matrix(rd.required(g, p, "A"), Reader::at(p, "A"), r.order, "order x order");
  r.B = rd.matrix(rd.required(g, p, "B"), Reader::at(p, "B"), r.inputs.size(), "order x inputs");
  r.C = rd.matrix(rd.required(g, p, "C"), Reader::at(p, "C"), r.order, "outputs x order");
  r.D = rd.matrix(rd.required(g, p, "D"), Reader::at(p, "D"), r.inputs.size(), "outputs x inputs");
  // An empty matrix (no rows) has as many columns as its dimensions say.
  if (r.A.rows == 0) r.A.cols = r.order;
  if (r.B.rows == 0) r.B.cols = r.inputs.size();
  if (const Json* o = Reader::optional(g, "outputs")) {
    const std::size_t p_out = rd.count(*o, Reader::at(p, "outputs"));
    if (p_out != r.C.rows)
      rd.fail(Reader::at(p, "outputs"), std::to_string(p_out) + " outputs but C has " + std::to_string(r.C.rows) + " rows");
  }
}

Design read(const Json& root, const std::string& file) {
  Reader rd(file);
  rd.object(root, "(document)");
  Design d;
  d.format = rd.string(rd.required(root, "", "format"), "format");
  if (d.format != "fdi-design/1")
    rd.fail("format", "unsupported format \"" + d.format + "\" (this runtime reads \"fdi-design/1\")");

  if (const Json* p = Reader::optional(root, "provenance")) {
    rd.object(*p, "provenance");
    Provenance pv;
    auto str = [&](const char* k, std::string& out) {
      if (const Json* v = Reader::optional(*p, k)) out = rd.string(*v, Reader::at("provenance", k));
    };
    for (const auto& [key, member] : kProvenanceTextKeys) str(key, pv.*member);
    if (const Json* s = Reader::optional(*p, "solver")) {
      const std::string k = "provenance.solver";
      rd.object(*s, k);
      SolverRecord si;
      if (const Json* v = Reader::optional(*s, "name")) si.name = rd.string(*v, Reader::at(k, "name"));
      if (const Json* v = Reader::optional(*s, "status")) si.status = rd.string(*v, Reader::at(k, "status"));
      if (const Json* v = Reader::optional(*s, "message")) si.message = rd.string(*v, Reader::at(k, "message"));
      si.gamma = rd.number_or_null(*s, k, "gamma");
      if (const Json* v = Reader::optional(*s, "iterations")) si.iterations = static_cast<long>(rd.count(*v, Reader::at(k, "iterations")));
      si.extra_json = Reader::extra(*s, {"name", "status", "message", "gamma", "iterations"});
      pv.solver = si;
    }
    if (const Json* v = Reader::optional(*p, "norms")) pv.norms = rd.norms(*v, "provenance.norms");
    if (const Json* v = Reader::optional(*p, "notes")) pv.notes = rd.strings(*v, "provenance.notes");
    pv.extra_json = Reader::extra(*p, {"tool", "version", "created", "command", "model_file", "model_sha256",
                                       "solver", "norms", "notes"});
    d.provenance = std::move(pv);
  }
  if (const Json* m = Reader::optional(root, "model")) {
    rd.object(*m, "model");
    if (const Json* n = Reader::optional(*m, "name")) d.model_name = rd.string(*n, "model.name");
    d.model_domain = rd.domain(*m, "model");
    d.model_ts = rd.number_or_null(*m, "model", "ts");
    if (const Json* v = Reader::optional(*m, "file")) d.model_file = rd.string(*v, "model.file");
    if (const Json* v = Reader::optional(*m, "sha256")) d.model_sha256 = rd.string(*v, "model.sha256");
  }
  d.faults = rd.strings(rd.required(root, "", "faults"), "faults");
  d.sample_time = rd.number_or_null(root, "", "sample_time");
  if (const Json* z = Reader::optional(root, "discretization")) {
    rd.object(*z, "discretization");
    d.discretization.method = rd.string(rd.required(*z, "discretization", "method"), "discretization.method");
    if (d.discretization.method != "zoh" && d.discretization.method != "tustin" &&
        d.discretization.method != "none")
      rd.fail("discretization.method", "expected \"zoh\", \"tustin\" or \"none\", found \"" +
                                           d.discretization.method + "\"");
    d.discretization.prewarp = rd.number_or_null(*z, "discretization", "prewarp");
    d.discretization.from_ts = rd.number_or_null(*z, "discretization", "from_ts");
  }

  if (const Json* sh = Reader::optional(root, "shared_realizations")) {
    rd.array(*sh, "shared_realizations");
    for (std::size_t i = 0; i < sh->items.size(); ++i) {
      const std::string p = Reader::at("shared_realizations", i);
      const Json& g = rd.object(sh->items[i], p);
      SharedRealization r;
      r.name = rd.string(rd.required(g, p, "name"), Reader::at(p, "name"));
      read_state_space(rd, g, p, r);
      r.extra_json = Reader::extra(g, {"name", "order", "inputs", "outputs", "domain", "ts", "A", "B", "C", "D"});
      d.shared_realizations.push_back(std::move(r));
    }
  }

  const Json& gens = rd.array(rd.required(root, "", "residual_generators"), "residual_generators");
  for (std::size_t i = 0; i < gens.items.size(); ++i) {
    const std::string p = Reader::at("residual_generators", i);
    const Json& g = rd.object(gens.items[i], p);
    ResidualGenerator r;
    r.name = rd.string(rd.required(g, p, "name"), Reader::at(p, "name"));
    r.signature = rd.bits(rd.required(g, p, "signature"), Reader::at(p, "signature"));
    if (r.signature.size() != d.faults.size())  // before decision.structure is compared with it
      rd.fail(Reader::at(p, "signature"), std::to_string(r.signature.size()) + " bits for " +
                                              std::to_string(d.faults.size()) + " faults");
    if (const Json* k = Reader::optional(g, "realization")) {
      // A generator of a shared realization: its rows, nothing of its own (design.h).
      r.realization = rd.count(*k, Reader::at(p, "realization"));
      const std::string rp = Reader::at(p, "rows");
      const Json& rows = rd.array(rd.required(g, p, "rows"), rp);
      if (rows.items.size() != 2) rd.fail(rp, "expected [first, count]");
      r.row_first = rd.count(rows.items[0], Reader::at(rp, 0));
      r.row_count = rd.count(rows.items[1], Reader::at(rp, 1));
      for (const char* own : {"order", "inputs", "A", "B", "C", "D"})
        if (Reader::optional(g, own))
          rd.fail(Reader::at(p, own), "a generator of a shared realization has none of its own");
      r.domain = rd.domain(g, p);
      r.ts = rd.number_or_null(g, p, "ts");
      r.evaluation = rd.evaluation(Reader::optional(g, "evaluation"), Reader::at(p, "evaluation"));
      r.threshold = rd.number_or_null(g, p, "threshold");
      r.gamma_robustness = rd.number_or_null(g, p, "gamma_robustness");
      if (const Json* n = Reader::optional(g, "norms")) r.norms = rd.norms(*n, Reader::at(p, "norms"));
      r.extra_json = Reader::extra(g, {"name", "signature", "realization", "rows", "domain", "ts", "evaluation",
                                       "threshold", "gamma_robustness", "norms"});
      d.generators.push_back(std::move(r));
      continue;
    }
    read_state_space(rd, g, p, r);
    r.evaluation = rd.evaluation(Reader::optional(g, "evaluation"), Reader::at(p, "evaluation"));
    r.threshold = rd.number_or_null(g, p, "threshold");
    r.gamma_robustness = rd.number_or_null(g, p, "gamma_robustness");
    if (const Json* n = Reader::optional(g, "norms")) r.norms = rd.norms(*n, Reader::at(p, "norms"));
    r.extra_json = Reader::extra(g, {"name", "signature", "order", "inputs", "outputs", "domain", "ts", "A", "B", "C",
                                     "D", "evaluation", "threshold", "gamma_robustness", "norms"});
    d.generators.push_back(std::move(r));
  }

  if (const Json* obs = Reader::optional(root, "observers")) {
    rd.array(*obs, "observers");
    for (std::size_t i = 0; i < obs->items.size(); ++i) {
      const std::string p = Reader::at("observers", i);
      const Json& g = rd.object(obs->items[i], p);
      Observer o;
      o.name = rd.string(rd.required(g, p, "name"), Reader::at(p, "name"));
      if (const Json* k = Reader::optional(g, "kind")) o.kind = rd.string(*k, Reader::at(p, "kind"));
      o.inputs = rd.strings(rd.required(g, p, "inputs"), Reader::at(p, "inputs"));
      o.outputs = rd.strings(rd.required(g, p, "outputs"), Reader::at(p, "outputs"));
      o.domain = rd.domain(g, p);
      o.ts = rd.number_or_null(g, p, "ts");
      const Json& a_rows = rd.array(rd.required(g, p, "A"), Reader::at(p, "A"));
      o.A = rd.matrix(a_rows, Reader::at(p, "A"), a_rows.items.size(), "square");
      o.B = rd.matrix(rd.required(g, p, "B"), Reader::at(p, "B"), o.inputs.size(), "states x inputs");
      o.C = rd.matrix(rd.required(g, p, "C"), Reader::at(p, "C"), o.A.rows, "outputs x states");
      o.D = rd.matrix(rd.required(g, p, "D"), Reader::at(p, "D"), o.inputs.size(), "outputs x inputs");
      if (o.B.rows == 0) o.B.cols = o.inputs.size();
      o.evaluation = rd.evaluation(Reader::optional(g, "evaluation"), Reader::at(p, "evaluation"));
      if (const Json* t = Reader::optional(g, "threshold")) {
        const std::string tp = Reader::at(p, "threshold");
        if (t->is(Json::Type::array)) {
          for (std::size_t k = 0; k < t->items.size(); ++k) o.thresholds.push_back(rd.number(t->items[k], Reader::at(tp, k)));
        } else {
          o.thresholds.assign(o.outputs.size(), rd.number(*t, tp));
          o.one_threshold = true;
        }
      }
      o.gamma = rd.number_or_null(g, p, "gamma");
      if (const Json* n = Reader::optional(g, "norms")) o.norms = rd.norms(*n, Reader::at(p, "norms"));
      o.extra_json = Reader::extra(g, {"name", "kind", "inputs", "outputs", "domain", "ts", "A", "B", "C", "D",
                                       "evaluation", "threshold", "gamma", "norms"});
      d.observers.push_back(std::move(o));
    }
  }

  if (const Json* s = Reader::optional(root, "signals")) {
    rd.object(*s, "signals");
    if (const Json* y = Reader::optional(*s, "outputs")) d.outputs = read_signals(rd, *y, "signals.outputs");
    if (const Json* u = Reader::optional(*s, "controls")) d.controls = read_signals(rd, *u, "signals.controls");
  } else {
    // The minimal design of CONTRACTS.md section 3 has no signal list: the signals are the inputs
    // of the generators and observers, in the order they first appear.
    auto add = [&](const std::vector<std::string>& names) {
      for (const auto& n : names) {
        bool seen = false;
        for (const auto& sig : d.outputs) seen = seen || sig.name == n;
        if (!seen) d.outputs.push_back({n, ""});
      }
    };
    for (const auto& g : d.generators) add(g.inputs);
    for (const auto& r : d.shared_realizations) add(r.inputs);
    for (const auto& o : d.observers) add(o.inputs);
  }

  if (const Json* dec = Reader::optional(root, "decision")) {
    rd.object(*dec, "decision");
    if (const Json* m = Reader::optional(*dec, "method")) {
      const std::string s = rd.string(*m, "decision.method");
      if (s == "exact") d.decision.method = DecisionMethod::exact;
      else if (s == "hamming") d.decision.method = DecisionMethod::hamming;
      else rd.fail("decision.method", "expected \"exact\" or \"hamming\", found \"" + s + "\"");
    }
    if (auto h = rd.number_or_null(*dec, "decision", "hold_time")) d.decision.hold_time = *h;
    if (const Json* l = Reader::optional(*dec, "latch")) d.decision.latch = rd.boolean(*l, "decision.latch");
    if (auto h = rd.number_or_null(*dec, "decision", "isolation_delay")) d.decision.isolation_delay = *h;
    if (const Json* st = Reader::optional(*dec, "structure")) {
      rd.array(*st, "decision.structure");
      if (st->items.size() != d.generators.size())
        rd.fail("decision.structure", std::to_string(st->items.size()) + " rows but " +
                                          std::to_string(d.generators.size()) + " residual generators");
      for (std::size_t i = 0; i < st->items.size(); ++i) {
        const std::string p = Reader::at("decision.structure", i);
        const auto row = rd.bits(st->items[i], p);
        if (row != d.generators[i].signature)
          rd.fail(p, "differs from residual_generators[" + std::to_string(i) +
                         "].signature (the structure is the generators' signatures)");
      }
    }
    if (const Json* im = Reader::optional(*dec, "isolation_matrix")) {
      rd.array(*im, "decision.isolation_matrix");
      for (std::size_t i = 0; i < im->items.size(); ++i)
        d.decision.isolation_matrix.push_back(rd.bits(im->items[i], Reader::at("decision.isolation_matrix", i)));
    }
    if (const Json* ic = Reader::optional(*dec, "isolability_classes")) {
      rd.array(*ic, "decision.isolability_classes");
      for (std::size_t i = 0; i < ic->items.size(); ++i)
        d.decision.isolability_classes.push_back(
            rd.strings(ic->items[i], Reader::at("decision.isolability_classes", i)));
    }
  }
  // The runtime's own sections, typed and checked by their readers (estimator.cpp, arr_unit.cpp).
  if (root.find("estimation")) d.estimation = detail::read_estimation_root(root, file);
  if (root.find("arr")) d.arr = detail::read_arr_root(root, file);
  d.extra_json = Reader::extra(root, {"format", "provenance", "model", "signals", "faults", "sample_time",
                                      "discretization", "residual_generators", "shared_realizations", "observers",
                                      "decision", "estimation", "arr"});
  return d;
}

}  // namespace

Design detail::read_design_root(const Json& root, const std::string& file) { return read(root, file); }

namespace {

Design read_text(std::string_view json_text, const std::string& file) {
  if (json_text.empty()) throw DesignError(file, "(document)", "empty file");
  return read(detail::parse_json(json_text, file), file);
}

}  // namespace

Design parse_design_document(std::string_view json_text, const std::string& file) {
  Design d = read_text(json_text, file);
  check_document(d, file);
  return d;
}

Design parse_design(std::string_view json_text, const std::string& file) {
  Design d = read_text(json_text, file);
  validate(d, file);
  return d;
}

namespace {

std::string design_file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DesignError(path, "", "cannot open the design file");
  std::string text = detail::read_at_most(in, JsonLimits::max_bytes + 1);
  if (in.bad()) throw DesignError(path, "", "cannot read the design file");
  return text;
}

}  // namespace

Design load_design_document(const std::string& path) { return parse_design_document(design_file_text(path), path); }

Design load_design(const std::string& path) { return parse_design(design_file_text(path), path); }

}  // namespace fdi::runtime

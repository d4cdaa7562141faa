#include "fdi/runtime/c_source.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/runner.h"
#include "section_io.h"

namespace fdi::runtime {
namespace {

// A C string literal of `s`. In a comment (`comment`), '*' is written as an octal escape too, so
// no name can close the comment ("*/") or open a nested one: a model name "x */ int f; /*" stays
// comment text instead of becoming code.
std::string c_string(const char* s, bool comment = false) {
  std::string out = "\"";
  for (const char* p = s; *p; ++p) {
    const unsigned char c = static_cast<unsigned char>(*p);
    if (comment && c == '*') {
      out += "\\052";
    } else if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c >= 0x7f || c == '?') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\%03o", c);  // octal: never swallows the next character
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string c_double(double x) {
  if (x == 0) return std::signbit(x) ? "-0.0" : "0.0";
  char buf[40];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
  (void)ec;
  std::string s(buf, p);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string doubles(const std::string& name, const double* v, std::size_t n) {
  if (n == 0) return {};
  std::string s = "static const double " + name + "[" + std::to_string(n) + "] = {";
  for (std::size_t i = 0; i < n; ++i) s += (i ? (i % 4 ? ", " : ",\n    ") : "") + c_double(v[i]);
  return s + "};\n";
}

std::string sizes(const std::string& name, const std::size_t* v, std::size_t n) {
  if (n == 0) return {};
  std::string s = "static const size_t " + name + "[" + std::to_string(n) + "] = {";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "};\n";
}

std::string ref(const std::string& name, std::size_t n) { return n ? name : "NULL"; }

// The arrays a generator and an observer share: input indices, then A, B, C, D (prefix q).
template <class Unit>
std::string unit_arrays(const std::string& q, const Unit& x) {
  const std::size_t n = x.order, m = x.n_inputs, r = x.n_outputs;
  return sizes(q + "inputs", x.input_index, m) + doubles(q + "A", x.A, n * n) + doubles(q + "B", x.B, n * m) +
         doubles(q + "C", x.C, r * n) + doubles(q + "D", x.D, r * m);
}

// The initializer fields a generator and an observer share: name, sizes, then the arrays of
// unit_arrays, each followed by ", ".
template <class Unit>
std::string unit_fields(const std::string& q, const Unit& x) {
  const std::size_t n = x.order, m = x.n_inputs, r = x.n_outputs;
  return c_string(x.name) + ", " + std::to_string(n) + ", " + std::to_string(m) + ", " + std::to_string(r) +
         ", " + ref(q + "inputs", m) + ",\n   " + ref(q + "A", n * n) + ", " + ref(q + "B", n * m) + ", " +
         ref(q + "C", r * n) + ", " + ref(q + "D", r * m) + ", ";
}

// profile: the name of the unit's profile array (a fault-signature GLR), else empty.
std::string eval(const fdi_evaluation_desc& e, const std::string& profile = {}) {
  static const char* kinds[] = {"FDI_EVAL_ABS", "FDI_EVAL_FILTER", "FDI_EVAL_RMS", "FDI_EVAL_CHI2", "FDI_EVAL_CUSUM",
                                "FDI_EVAL_GLR"};
  std::string s = "{" + std::string(kinds[e.kind]) + ", " + c_double(e.alpha) + ", " + c_double(e.beta) + ", " +
                  c_double(e.gamma) + ", " + std::to_string(e.window);
  // Every field, so that a -Wextra build of the source sees no missing initializer.
  s += ", " + (e.profile ? profile : std::string("NULL")) + ", " + std::to_string(e.profile_fault) + ", " +
       (e.profile_shape == FDI_PROFILE_RAMP ? "FDI_PROFILE_RAMP" : "FDI_PROFILE_STEP");
  return s + "}";
}

// A C identifier that is not a keyword, not main, not reserved by C99 7.1.3 (_X..., __...) and does
// not begin with fdi_ (fdi_runtime.h's names:
// the symbol fdi_design, once the default, is its handle type and fdi_design_desc, the name of
// its static descriptor, its struct, so the output did not compile).
void check_symbol(const std::string& symbol) {
  if (symbol.size() > 200) throw std::invalid_argument("symbol: longer than 200 characters");
  bool ok = !symbol.empty() && !(symbol[0] >= '0' && symbol[0] <= '9');
  for (char c : symbol) ok = ok && (c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'));
  if (!ok) throw std::invalid_argument("symbol: \"" + symbol + "\" is not a C identifier");
  static constexpr std::string_view kKeywords[] = {
      "auto",   "break",    "case",     "char",   "const",    "continue", "default",    "do",
      "double", "else",     "enum",     "extern", "float",    "for",      "goto",       "if",
      "inline", "int",      "long",     "register", "restrict", "return", "short",      "signed",
      "sizeof", "static",   "struct",   "switch", "typedef",  "union",    "unsigned",   "void",
      "volatile", "while",  "_Bool",    "_Complex", "_Imaginary", "size_t", "NULL"};
  for (std::string_view k : kKeywords)
    if (symbol == k) throw std::invalid_argument("symbol: \"" + symbol + "\" is a C keyword or a name of <stddef.h>");
  if (symbol == "main") throw std::invalid_argument("symbol: \"main\" is the program's entry point (C99 5.1.2.2.1)");
  if (symbol.size() >= 2 && symbol[0] == '_' && (symbol[1] == '_' || (symbol[1] >= 'A' && symbol[1] <= 'Z')))
    throw std::invalid_argument("symbol: \"" + symbol +
                                "\" begins with an underscore and an uppercase letter or another underscore, which C99 "
                                "7.1.3 reserves for the implementation");
  if (symbol.rfind("fdi_", 0) == 0 || symbol.rfind("FDI_", 0) == 0)
    throw std::invalid_argument("symbol: \"" + symbol + "\" begins with fdi_, which fdi_runtime.h reserves for its own names");
}

std::string file_header(const std::string& model_name) {
  return "/* Generated by fdi::runtime::generate_c_source (fdi_runtime_cgen) from design " + c_string(model_name.c_str(), true) +
         ".\n * Do not edit: regenerate from the design file. */\n#include <stddef.h>\n#include \"fdi_runtime.h\"\n\n";
}

std::string names(const std::string& name, const char* const* v, std::size_t n) {
  std::string s = "static const char* const " + name + "[] = {";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + c_string(v[i]);
  return s + (n ? "};\n" : "NULL};\n");
}

std::string bytes(const std::string& name, const unsigned char* v, std::size_t n) {
  if (n == 0) return {};
  std::string s = "static const unsigned char " + name + "[" + std::to_string(n) + "] = {";
  for (std::size_t j = 0; j < n; ++j) s += (j ? ", " : "") + std::to_string(int(v[j]));
  return s + "};\n";
}

// The generators' and observers' arrays and `const fdi_design_desc* symbol(void)`.
std::string units_body(const Design& design, const std::string& symbol) {
  const CompiledDesign cd(design);
  const fdi_design_desc& d = cd.desc();
  const std::string p = symbol + "_";

  std::string s;
  s += "const fdi_design_desc* " + symbol + "(void);\n\n";
  s += names(p + "signals", d.signal_names, d.n_signals) + names(p + "faults", d.fault_names, d.n_faults) + "\n";

  std::string gens, obs, shared;
  for (std::size_t k = 0; k < d.n_shared; ++k) {
    const fdi_shared_desc& r = d.shared[k];
    const std::string q = p + "s" + std::to_string(k) + "_";
    s += "/* shared realization " + c_string(r.name, true) + " */\n";
    s += unit_arrays(q, r) + "\n";
    std::string f = unit_fields(q, r);
    f.resize(f.size() - 2);  // no trailing ", ": the arrays end the struct
    shared += std::string(k ? ",\n" : "") + "  {" + f + "}";
  }
  for (std::size_t i = 0; i < d.n_generators; ++i) {
    const fdi_generator_desc& g = d.generators[i];
    const std::string q = p + "g" + std::to_string(i) + "_";
    s += "/* residual generator " + c_string(g.name, true) + " */\n";
    s += unit_arrays(q, g);
    s += bytes(q + "signature", g.signature, d.n_faults);
    if (g.evaluation.profile) s += doubles(q + "profile", g.evaluation.profile, g.evaluation.window * g.n_outputs);
    s += "\n";
    gens += std::string(i ? ",\n" : "") + "  {" + unit_fields(q, g) + ref(q + "signature", d.n_faults) +
            ",\n   " + eval(g.evaluation, q + "profile") + ", " + std::to_string(g.has_threshold) + ", " +
            c_double(g.threshold) + ", " + std::to_string(g.realization) + ", " + std::to_string(g.row_first) + "}";
  }
  for (std::size_t i = 0; i < d.n_observers; ++i) {
    const fdi_observer_desc& o = d.observers[i];
    const std::string q = p + "o" + std::to_string(i) + "_";
    const std::size_t r = o.n_outputs;
    s += "/* observer " + c_string(o.name, true) + " */\n";
    s += unit_arrays(q, o);
    s += sizes(q + "faults", o.output_fault, r);
    if (o.has_threshold) s += doubles(q + "thresholds", o.thresholds, r);
    s += "\n";
    obs += std::string(i ? ",\n" : "") + "  {" + unit_fields(q, o) + ref(q + "faults", r) +
           ",\n   " + eval(o.evaluation) + ", " + std::to_string(o.has_threshold) + ", " +
           (o.has_threshold ? q + "thresholds" : std::string("NULL")) + "}";
  }
  if (d.n_shared) s += "static const fdi_shared_desc " + p + "shared[] = {\n" + shared + "};\n\n";
  if (d.n_generators) s += "static const fdi_generator_desc " + p + "generators[] = {\n" + gens + "};\n\n";
  if (d.n_observers) s += "static const fdi_observer_desc " + p + "observers[] = {\n" + obs + "};\n\n";
  s += "static const fdi_design_desc " + p + "desc = {\n";
  s += "  " + c_string(d.format) + ", " + c_string(d.model_name) + ", " + c_double(d.sample_time) + ",\n";
  s += "  " + std::to_string(d.n_signals) + ", " + p + "signals, " + std::to_string(d.n_faults) + ", " + p + "faults,\n";
  s += "  " + std::to_string(d.n_generators) + ", " + (d.n_generators ? p + "generators" : std::string("NULL")) + ", " +
       std::to_string(d.n_observers) + ", " + (d.n_observers ? p + "observers" : std::string("NULL")) + ",\n";
  s += "  " + std::string(d.decision_method == FDI_DECISION_HAMMING ? "FDI_DECISION_HAMMING" : "FDI_DECISION_EXACT") +
       ", " + c_double(d.hold_time) + ", " + std::to_string(d.latch) + ", " + c_double(d.isolation_delay) +
       ",\n  " + std::to_string(d.n_shared) + ", " + (d.n_shared ? p + "shared" : std::string("NULL")) + "\n};\n\n";
  s += "const fdi_design_desc* " + symbol + "(void) { return &" + p + "desc; }\n";
  return s;
}

// The "arr" section's arrays and `const fdi_arr_desc* symbol_arr(void)` (designated initializers:
// a field added to fdi_arr_desc later reads as zero in an older generated file).
std::string arr_body(const ArrDesign& design, const std::string& symbol) {
  const CompiledArr ca(design);
  const fdi_arr_desc& d = ca.desc();
  const std::string fn = symbol + "_arr", p = fn + "_";
  const std::size_t T = static_cast<std::size_t>(d.order + 1) * d.n_signals, R = d.n_rows;
  const std::size_t n = static_cast<std::size_t>(d.svf.order);

  std::string s = "const fdi_arr_desc* " + fn + "(void);\n\n/* analytical redundancy relations " + c_string(d.name, true) + " */\n";
  s += names(p + "signals", d.signal_names, d.n_signals) + names(p + "layout", d.layout_names, d.n_layout) +
       names(p + "rows", d.row_names, R) + bytes(p + "parametric", d.parametric, R);
  s += doubles(p + "svf_Phi", d.svf.Phi, n * n) + doubles(p + "svf_G1", d.svf.G1, n) + doubles(p + "svf_G2", d.svf.G2, n) +
       doubles(p + "svf_top", d.svf.top, n) + "\n";
  std::string rels;
  for (std::size_t j = 0; j < d.n_relations; ++j) {
    const fdi_arr_relation_desc& r = d.relations[j];
    const std::string q = p + "r" + std::to_string(j) + "_";
    s += "/* relation " + c_string(r.name, true) + " */\n";
    static const char* bounds[] = {"FDI_ARR_BOUND_VERTEX", "FDI_ARR_BOUND_INTERVAL", "FDI_ARR_BOUND_UNAVAILABLE"};
    const std::size_t nd = r.bound == FDI_ARR_BOUND_VERTEX ? d.n_vertices * T : 0, nb = r.n_boxes * T;
    s += doubles(q + "nominal", r.nominal, T) + doubles(q + "delta", r.delta, nd) + doubles(q + "delta_lower", r.delta_lower, nb) +
         doubles(q + "delta_upper", r.delta_upper, nb) + bytes(q + "signature", r.signature, R) +
         doubles(q + "fault_gain", r.fault_gain, R) + "\n";
    rels += std::string(j ? ",\n" : "") + "  {.name = " + c_string(r.name) + ", .text = " + c_string(r.text ? r.text : "") +
            ", .certified = " + std::to_string(r.certified) + ",\n   .nominal = " + ref(q + "nominal", T) +
            ", .bound = " + bounds[r.bound] + ", .delta = " + ref(q + "delta", nd) + ",\n   .n_boxes = " +
            std::to_string(r.n_boxes) + ", .delta_lower = " + ref(q + "delta_lower", nb) + ", .delta_upper = " +
            ref(q + "delta_upper", nb) + ",\n   .measurement_bound = " + c_double(r.measurement_bound) +
            ", .signature = " + ref(q + "signature", R) + ", .fault_gain = " + ref(q + "fault_gain", R) + "}";
  }
  s += "static const fdi_arr_relation_desc " + p + "relations[] = {\n" + rels + "};\n\n";
  s += "static const fdi_arr_desc " + p + "desc = {\n";
  s += "  .format = " + c_string(d.format) + ", .name = " + c_string(d.name) + ", .discrete = " + std::to_string(d.discrete) +
       ",\n  .sample_time = " + c_double(d.sample_time) + ", .order = " + std::to_string(d.order) + ",\n";
  s += "  .n_signals = " + std::to_string(d.n_signals) + ", .signal_names = " + p + "signals, .n_layout = " +
       std::to_string(d.n_layout) + ", .layout_names = " + p + "layout,\n";
  s += "  .n_rows = " + std::to_string(R) + ", .row_names = " + p + "rows, .parametric = " + ref(p + "parametric", R) + ",\n";
  s += "  .n_vertices = " + std::to_string(d.n_vertices) + ", .skip_samples = " + std::to_string(d.skip_samples) +
       ", .rounding = " + c_double(d.rounding) + ",\n";
  s += "  .svf = {.order = " + std::to_string(d.svf.order) + ", .bandwidth = " + c_double(d.svf.bandwidth) +
       ", .settle_samples = " + std::to_string(d.svf.settle_samples) + ",\n          .Phi = " + ref(p + "svf_Phi", n) +
       ", .G1 = " + ref(p + "svf_G1", n) + ", .G2 = " + ref(p + "svf_G2", n) + ", .top = " + ref(p + "svf_top", n) +
       ", .gain = " + c_double(d.svf.gain) + "},\n";
  s += "  .n_relations = " + std::to_string(d.n_relations) + ", .relations = " + p + "relations\n};\n\n";
  s += "const fdi_arr_desc* " + fn + "(void) { return &" + p + "desc; }\n";
  return s;
}

}  // namespace

std::string generate_c_source(const Design& design, const std::string& symbol) {
  check_symbol(symbol);
  return file_header(design.model_name) + units_body(design, symbol);
}

std::string generate_c_source(const ArrDesign& design, const std::string& symbol) {
  check_symbol(symbol);
  return file_header(design.name) + arr_body(design, symbol);
}

std::string generate_document_c_source(std::string_view json_text, const std::string& symbol, const std::string& file) {
  check_symbol(symbol);
  const DocumentParts p = parse_document(json_text, file);
  std::string s;
  if (p.units) s = file_header(p.units->design().model_name) + units_body(p.units->design(), symbol);
  if (p.arr) s += (p.units ? "\n" : file_header(p.arr->name)) + arr_body(*p.arr, symbol);
  return s;
}

std::string load_c_source(const std::string& path, const std::string& symbol) {
  return generate_document_c_source(detail::read_file(path), symbol, path);
}

}  // namespace fdi::runtime

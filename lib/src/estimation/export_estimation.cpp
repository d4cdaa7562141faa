#include "fdi/estimation/export_estimation.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "fdi/estimation/defaults.h"
#include "fdi/estimation/state_variable_filter.h"

namespace fdi::estimation {
namespace {

std::string num(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("export: a number is not finite");
  if (x == std::floor(x) && std::abs(x) < 1e15) {
    char b[32];
    std::snprintf(b, sizeof b, "%.0f", x);
    return b;
  }
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string strs(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quote(v[i]);
  return s + "]";
}

// An expression's postfix program over the runtime channels; `slot_channel[s]` is the channel of a
// channel slot (or -1), constants are folded.
std::string program(const Expression& e, const SignalExpressions& ex, const std::vector<long>& slot_channel,
                    const std::string& what) {
  using Op = Expression::Op;
  std::string s = "[";
  bool first = true;
  auto emit = [&](const std::string& ins) {
    s += (first ? "" : ", ") + ins;
    first = false;
  };
  for (const auto& ins : e.program()) {
    switch (ins.op) {
      case Op::constant: emit("[\"c\", " + num(ins.value) + "]"); break;
      case Op::variable: {
        const auto& sl = ex.slots().at(ins.slot);
        if (sl.kind == SignalExpressions::Slot::Kind::constant) emit("[\"c\", " + num(sl.value) + "]");
        else if (sl.kind == SignalExpressions::Slot::Kind::channel) emit("[\"x\", " + std::to_string(slot_channel.at(ins.slot)) + "]");
        else throw std::invalid_argument(what + ": the runtime has no value for " + sl.name);
        break;
      }
      case Op::neg: emit("[\"neg\"]"); break;
      case Op::add: emit("[\"+\"]"); break;
      case Op::sub: emit("[\"-\"]"); break;
      case Op::mul: emit("[\"*\"]"); break;
      case Op::div: emit("[\"/\"]"); break;
      case Op::pow: emit("[\"^\"]"); break;
      case Op::lt: emit("[\"<\"]"); break;
      case Op::le: emit("[\"<=\"]"); break;
      case Op::gt: emit("[\">\"]"); break;
      case Op::ge: emit("[\">=\"]"); break;
      case Op::eq: emit("[\"==\"]"); break;
      case Op::ne: emit("[\"!=\"]"); break;
      case Op::sqrt: emit("[\"sqrt\"]"); break;
      case Op::exp: emit("[\"exp\"]"); break;
      case Op::log: emit("[\"log\"]"); break;
      case Op::sin: emit("[\"sin\"]"); break;
      case Op::cos: emit("[\"cos\"]"); break;
      case Op::tan: emit("[\"tan\"]"); break;
      case Op::tanh: emit("[\"tanh\"]"); break;
      case Op::abs: emit("[\"abs\"]"); break;
      case Op::sign: emit("[\"sign\"]"); break;
      default:
        throw std::invalid_argument(what + ": \"" + e.text() +
                                    "\" uses a function the runtime does not evaluate (it has + - * / ^, "
                                    "comparisons, neg abs sign sqrt exp log sin cos tan tanh)");
    }
  }
  return s + "]";
}

}  // namespace

std::string estimation_section_json(const EstimationSpec& spec, const std::vector<std::string>& layout_in) {
  const std::vector<std::string> layout = layout_in.empty() ? spec.signals() : layout_in;
  for (const auto& s : spec.signals())
    if (std::find(layout.begin(), layout.end(), s) == layout.end())
      throw std::invalid_argument("export: the sample layout lacks signal " + s);
  const DiagnosisOptions& o = spec.options();
  const double ts = spec.ts();
  std::vector<std::string> faults;
  for (const auto& f : spec.faults()) faults.push_back(f.name);
  std::string j = "{";
  j += "\n    \"name\": " + quote(spec.name());
  j += ",\n    \"faults\": " + strs(faults);
  j += ",\n    \"signals\": " + strs(layout);
  j += ",\n    \"sample_time\": " + num(ts);
  j += ",\n    \"long_forgetting\": " + num(o.long_forgetting);
  j += ",\n    \"short_forgetting\": " + num(o.short_forgetting);
  j += ",\n    \"threshold_factor\": " + num(o.threshold_factor > 0 ? o.threshold_factor : defaults::threshold_factor);
  j += ",\n    \"large_factor\": " + num(o.large_factor > 0 ? o.large_factor : defaults::large_factor);
  j += ",\n    \"relative_threshold\": " + num(o.relative_threshold);
  j += ",\n    \"warmup_samples\": " + std::to_string(static_cast<long>(std::ceil(o.warmup / ts - 1e-9)));
  j += ",\n    \"long_until_samples\": " +
       (o.long_until ? std::to_string(static_cast<long>(std::floor(*o.long_until / ts + 1e-9))) : std::string("null"));
  j += ",\n    \"indicator\": " + quote(o.decide_by_multiple ? "multiple" : "single");
  j += ",\n    \"isolation_samples\": " + std::to_string(static_cast<long>(std::llround(o.isolation_delay / ts)));
  j += ",\n    \"anti_windup\": " + quote(o.rls.anti_windup == AntiWindup::none ? "none"
                                          : o.rls.anti_windup == AntiWindup::information_floor ? "floor" : "directional");
  j += ",\n    \"floor_ratio\": " + num(o.rls.floor_ratio > 0 ? o.rls.floor_ratio : defaults::rls_floor_ratio);
  j += ",\n    \"prior_ratio\": " + num(defaults::rls_prior_ratio);
  j += ",\n    \"prior_information\": " + num(o.rls.prior_information);
  j += ",\n    \"sigma_floor_ratio\": " + num(defaults::sigma_floor_ratio);
  j += ",\n    \"tie\": " + num(defaults::indicator_tie);
  // The filter (one for every regression set, as in the Diagnosis).
  int need = 0;
  bool any_regression = false;
  for (const auto& s : spec.sets())
    if (s.kind == SetKind::regression) {
      any_regression = true;
      need = std::max(need, RegressionModel(s.regression, spec.constants()).max_derivative());
    }
  if (any_regression) {
    const int order = spec.svf().order > 0 ? spec.svf().order : need + 1;
    const double bw = spec.svf().bandwidth > 0 ? spec.svf().bandwidth : defaults::svf_bandwidth(ts);
    const StateVariableFilter f(order, bw, ts);
    j += ",\n    \"svf\": {\"order\": " + std::to_string(order) + ", \"bandwidth\": " + num(bw) +
         ", \"settle_samples\": " + std::to_string(f.settle_samples()) + ",\n      \"Phi\": [";
    for (Index r = 0; r < order; ++r) {
      j += r ? ", [" : "[";
      for (Index c = 0; c < order; ++c) j += (c ? ", " : "") + num(f.Phi()(r, c));
      j += "]";
    }
    auto vec = [&](const Vector& v) {
      std::string s = "[";
      for (Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i));
      return s + "]";
    };
    j += "],\n      \"G1\": " + vec(f.G1()) + ", \"G2\": " + vec(f.G2()) + ", \"top\": " + vec(f.top_row()) +
         ", \"gain\": " + num(f.gain()) + "}";
  } else {
    j += ",\n    \"svf\": null";
  }
  const SignatureTable table = spec.signature_table();
  j += ",\n    \"sets\": [";
  for (std::size_t h = 0; h < spec.sets().size(); ++h) {
    const SetSpec& s = spec.sets()[h];
    const std::vector<std::string> params = s.parameter_names(o.method);
    j += h ? ",\n      {" : "\n      {";
    j += "\"name\": " + quote(s.name);
    if (s.kind == SetKind::armax) {
      const int nc = o.method == Method::els ? s.armax.nc : 0;
      j += ", \"kind\": \"armax\", \"output\": " + quote(s.armax.output) + ", \"na\": " + std::to_string(s.armax.na) +
           ", \"nc\": " + std::to_string(nc) + ", \"inputs\": [";
      for (std::size_t i = 0; i < s.armax.inputs.size(); ++i)
        j += (i ? ", " : "") + std::string("{\"signal\": ") + quote(s.armax.inputs[i].signal) +
             ", \"nb\": " + std::to_string(s.armax.inputs[i].nb) + ", \"delay\": " + std::to_string(s.armax.inputs[i].delay) + "}";
      j += "]";
    } else {
      const RegressionModel m(s.regression, spec.constants());
      const auto& slots = m.expressions().slots();
      std::vector<long> slot_channel(slots.size(), -1);
      std::string ch = "[";
      long nch = 0;
      for (std::size_t i = 0; i < slots.size(); ++i)
        if (slots[i].kind == SignalExpressions::Slot::Kind::channel) {
          ch += (nch ? ", " : "") + std::string("{\"signal\": ") + quote(slots[i].channel.signal) +
                ", \"derivative\": " + std::to_string(slots[i].channel.derivative) + "}";
          slot_channel[i] = nch++;
        }
      j += ", \"kind\": \"regression\", \"channels\": " + ch + "]";
      j += ",\n       \"output\": " + program(m.output_expression(), m.expressions(), slot_channel, "set " + s.name + " output");
      j += ",\n       \"regressors\": [";
      for (std::size_t i = 0; i < s.regression.regressors.size(); ++i)
        j += (i ? ", " : "") + program(m.regressor_expression(i), m.expressions(), slot_channel,
                                       "set " + s.name + " regressor " + std::to_string(i + 1));
      j += "]";
    }
    j += ",\n       \"parameters\": " + strs(params) + ", \"symptom_parameters\": [";
    bool first = true;
    for (const auto& sp : s.symptom_parameters) {
      const auto it = std::find(params.begin(), params.end(), sp);
      if (it == params.end()) continue;
      j += (first ? "" : ", ") + std::to_string(it - params.begin());
      first = false;
    }
    j += "], \"signature\": [";
    for (std::size_t n = 0; n < table.faults.size(); ++n) j += (n ? ", " : "") + std::to_string(table.D[n][h]);
    j += "]}";
  }
  j += "\n    ]\n  }";
  return j;
}

std::string estimation_design_json(const EstimationSpec& spec, const std::vector<std::string>& layout_in) {
  const std::vector<std::string> layout = layout_in.empty() ? spec.signals() : layout_in;
  std::vector<std::string> faults;
  for (const auto& f : spec.faults()) faults.push_back(f.name);
  std::string j = "{\n  \"format\": \"fdi-design/1\",\n";
  j += "  \"provenance\": {\"tool\": \"fdi\", \"notes\": [" + quote("estimation section exported from " + spec.source()) + "]},\n";
  j += "  \"faults\": " + strs(faults) + ",\n";
  j += "  \"signals\": {\"outputs\": " + strs(layout) + ", \"controls\": []},\n";
  j += "  \"sample_time\": " + num(spec.ts()) + ",\n";
  j += "  \"residual_generators\": [],\n";
  j += "  \"estimation\": " + estimation_section_json(spec, layout) + "\n}\n";
  return j;
}

}  // namespace fdi::estimation

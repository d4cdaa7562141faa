#include "fdi/runtime/write_design.h"

#include "json.h"

namespace fdi::runtime {
namespace {

using detail::number;
using detail::quote;

std::string opt(const std::optional<double>& x) { return x ? number(*x) : "null"; }

std::string strings(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quote(v[i]);
  return s + "]";
}

std::string bits(const std::vector<std::uint8_t>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(int(v[i]));
  return s + "]";
}

std::string matrix(const Matrix& m, const std::string& indent) {
  if (m.rows == 0) return "[]";
  std::string s = "[";
  for (std::size_t i = 0; i < m.rows; ++i) {
    s += i ? ",\n" + indent + " [" : "[";
    for (std::size_t j = 0; j < m.cols; ++j) s += (j ? ", " : "") + number(m(i, j));
    s += "]";
  }
  return s + "]";
}

std::string evaluation(const Evaluation& e) {
  switch (e.kind) {
    case EvaluationKind::abs: return "{\"kind\": \"abs\"}";
    case EvaluationKind::filter:
      return "{\"kind\": \"filter\", \"alpha\": " + number(e.alpha) + ", \"beta\": " + number(e.beta) +
             ", \"gamma\": " + number(e.gamma) + "}";
    case EvaluationKind::rms: return "{\"kind\": \"rms\", \"window\": " + std::to_string(e.window) + "}";
  }
  return "{}";
}

std::string signals(const std::vector<Signal>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + std::string("{\"name\": ") + quote(v[i].name) + ", \"unit\": " + quote(v[i].unit) + "}";
  return s + "]";
}

}  // namespace

std::string to_json(const Design& d) {
  std::string s = "{\n";
  s += "  \"format\": " + quote(d.format) + ",\n";
  if (!d.provenance_json.empty()) s += "  \"provenance\": " + d.provenance_json + ",\n";
  s += "  \"model\": {\"name\": " + quote(d.model_name) + ", \"domain\": " + quote(d.model_domain) +
       ", \"ts\": " + opt(d.model_ts) + "},\n";
  s += "  \"signals\": {\"outputs\": " + signals(d.outputs) + ",\n              \"controls\": " +
       signals(d.controls) + "},\n";
  s += "  \"faults\": " + strings(d.faults) + ",\n";
  s += "  \"sample_time\": " + opt(d.sample_time) + ",\n";
  s += "  \"discretization\": {\"method\": " + quote(d.discretization.method) +
       ", \"prewarp\": " + opt(d.discretization.prewarp) + ", \"from_ts\": " + opt(d.discretization.from_ts) + "},\n";
  s += "  \"residual_generators\": [";
  for (std::size_t i = 0; i < d.generators.size(); ++i) {
    const auto& g = d.generators[i];
    const std::string in = "      ";
    s += i ? ",\n    {" : "\n    {";
    s += "\"name\": " + quote(g.name) + ",\n";
    s += in + "\"signature\": " + bits(g.signature) + ",\n";
    s += in + "\"order\": " + std::to_string(g.order) + ",\n";
    s += in + "\"inputs\": " + strings(g.inputs) + ",\n";
    s += in + "\"outputs\": " + std::to_string(g.outputs()) + ",\n";
    s += in + "\"domain\": " + quote(g.domain) + ", \"ts\": " + opt(g.ts) + ",\n";
    s += in + "\"A\": " + matrix(g.A, in + "      ") + ",\n";
    s += in + "\"B\": " + matrix(g.B, in + "      ") + ",\n";
    s += in + "\"C\": " + matrix(g.C, in + "      ") + ",\n";
    s += in + "\"D\": " + matrix(g.D, in + "      ") + ",\n";
    s += in + "\"evaluation\": " + evaluation(g.evaluation) + ",\n";
    s += in + "\"threshold\": " + opt(g.threshold);
    if (g.gamma_robustness) s += ",\n" + in + "\"gamma_robustness\": " + number(*g.gamma_robustness);
    if (!g.norms_json.empty()) s += ",\n" + in + "\"norms\": " + g.norms_json;
    s += "}";
  }
  s += "\n  ],\n";
  s += "  \"observers\": [";
  for (std::size_t i = 0; i < d.observers.size(); ++i) {
    const auto& o = d.observers[i];
    const std::string in = "      ";
    s += i ? ",\n    {" : "\n    {";
    s += "\"name\": " + quote(o.name) + ", \"kind\": " + quote(o.kind) + ",\n";
    s += in + "\"inputs\": " + strings(o.inputs) + ",\n";
    s += in + "\"outputs\": " + strings(o.outputs) + ",\n";
    s += in + "\"domain\": " + quote(o.domain) + ", \"ts\": " + opt(o.ts) + ",\n";
    s += in + "\"A\": " + matrix(o.A, in + "      ") + ",\n";
    s += in + "\"B\": " + matrix(o.B, in + "      ") + ",\n";
    s += in + "\"C\": " + matrix(o.C, in + "      ") + ",\n";
    s += in + "\"D\": " + matrix(o.D, in + "      ") + ",\n";
    s += in + "\"evaluation\": " + evaluation(o.evaluation) + ",\n";
    s += in + "\"threshold\": ";
    if (o.thresholds.empty()) {
      s += "null";
    } else {
      s += "[";
      for (std::size_t j = 0; j < o.thresholds.size(); ++j) s += (j ? ", " : "") + number(o.thresholds[j]);
      s += "]";
    }
    s += "}";
  }
  s += d.observers.empty() ? "],\n" : "\n  ],\n";
  s += "  \"decision\": {\"method\": " +
       std::string(d.decision.method == DecisionMethod::exact ? "\"exact\"" : "\"hamming\"") +
       ", \"hold_time\": " + number(d.decision.hold_time) +
       ", \"latch\": " + (d.decision.latch ? "true" : "false") +
       ", \"isolation_delay\": " + number(d.decision.isolation_delay) + ",\n";
  s += "               \"structure\": [";
  for (std::size_t i = 0; i < d.generators.size(); ++i) s += (i ? ", " : "") + bits(d.generators[i].signature);
  s += "]";
  if (!d.decision.isolation_matrix_json.empty())
    s += ",\n               \"isolation_matrix\": " + d.decision.isolation_matrix_json;
  s += ",\n               \"isolability_classes\": [";
  for (std::size_t i = 0; i < d.decision.isolability_classes.size(); ++i)
    s += (i ? ", " : "") + strings(d.decision.isolability_classes[i]);
  s += "]}\n}\n";
  return s;
}

}  // namespace fdi::runtime

#include "fdi/runtime/design.h"

#include <cmath>
#include <set>

#include "fdi/runtime/arr_unit.h"
#include "fdi/runtime/estimator.h"
#include "fdi/runtime/name_rule.h"
#include "sample_time.h"

namespace fdi::runtime {

std::vector<std::string> Design::signal_names() const {
  std::vector<std::string> out;
  for (const auto& s : outputs) out.push_back(s.name);
  for (const auto& s : controls) out.push_back(s.name);
  return out;
}

namespace {

std::string at(const std::string& p, const std::string& k) { return p.empty() ? k : p + "." + k; }
std::string at(const std::string& p, std::size_t i) { return p + "[" + std::to_string(i) + "]"; }
std::string dims(std::size_t r, std::size_t c) { return std::to_string(r) + " x " + std::to_string(c); }

struct Checker {
  const std::string& file;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw DesignError(file, key, problem);
  }
  void finite(double x, const std::string& key) const {
    if (!std::isfinite(x)) fail(key, "not a finite number");
  }
  void nonneg(double x, const std::string& key) const {
    finite(x, key);
    if (x < 0) fail(key, "must be >= 0");
  }
  void name(const std::string& n, const std::string& key) const {
    if (const std::string p = name_problem(n); !p.empty()) fail(key, p);
  }
  void matrix(const Matrix& m, std::size_t r, std::size_t c, const std::string& key,
              const std::string& why) const {
    if (m.data.size() != m.rows * m.cols) fail(key, "storage does not match " + dims(m.rows, m.cols));
    if (m.rows != r || (m.cols != c && !(r == 0 && m.cols == 0)))
      fail(key, "is " + dims(m.rows, m.cols) + ", expected " + dims(r, c) + " (" + why + ")");
    for (std::size_t i = 0; i < m.rows; ++i)
      for (std::size_t j = 0; j < m.cols; ++j) finite(m(i, j), at(at(key, i), j));
  }
  // outputs: the generator's residual entries (0 for an observer, which has no profile).
  void evaluation(const Evaluation& e, const std::string& key, std::size_t outputs,
                  const std::set<std::string>& faults) const {
    if (e.kind == EvaluationKind::filter) {
      nonneg(e.alpha, at(key, "alpha"));
      nonneg(e.beta, at(key, "beta"));
      nonneg(e.gamma, at(key, "gamma"));
    } else if (e.kind == EvaluationKind::rms || e.kind == EvaluationKind::chi2 || e.kind == EvaluationKind::glr) {
      if (e.window < 1) fail(at(key, "window"), "must be >= 1 sample");
      if (e.window > kMaxEvaluationWindow)
        fail(at(key, "window"), "is " + std::to_string(e.window) + " samples, more than the limit of " +
                                    std::to_string(kMaxEvaluationWindow));
    } else if (e.kind == EvaluationKind::cusum) {
      if (!(std::isfinite(e.nu) && e.nu > 0)) fail(at(key, "nu"), "must be finite and > 0 (the mean change in standard deviations)");
    }
    const bool profiled = e.profile.rows || e.profile.cols || !e.profile.data.empty();
    if (profiled && e.kind != EvaluationKind::glr) fail(at(key, "profile"), "only with the kind \"glr\"");
    if (profiled) {
      if (outputs == 0) fail(at(key, "profile"), "only a residual generator's GLR has a fault-signature profile");
      matrix(e.profile, e.window, outputs, at(key, "profile"), "window x outputs: one row per sample after the onset");
      double sum = 0;
      for (double v : e.profile.data) sum += v * v;
      if (!(sum > 0)) fail(at(key, "profile"), "all zero: the residual does not respond to fault \"" + e.fault + "\"");
      if (!faults.count(e.fault)) fail(at(key, "fault"), "\"" + e.fault + "\" is not among faults");
      if (e.shape != "step" && e.shape != "ramp") fail(at(key, "shape"), "expected \"step\" or \"ramp\", found \"" + e.shape + "\"");
    } else if (!e.fault.empty() || !e.shape.empty()) {
      fail(at(key, e.fault.empty() ? "shape" : "fault"), "only with \"profile\" (the GLR of a fault signature)");
    }
  }
  void timing(const std::string& domain, const std::optional<double>& ts, double design_ts,
              const std::string& key) const {
    if (domain == "continuous")
      fail(at(key, "domain"),
           "continuous-time; the runtime evaluates discrete-time designs only: export the design "
           "with a sample time (fdi design ... --ts <seconds>)");
    if (domain != "discrete") fail(at(key, "domain"), "expected \"discrete\"");
    if (!ts) fail(at(key, "ts"), "missing: a discrete-time unit carries its sample time");
    finite(*ts, at(key, "ts"));
    if (std::fabs(*ts - design_ts) > detail::kSampleTimeRelTol * design_ts)
      fail(at(key, "ts"), "sample time differs from the design's sample_time");
  }
  void inputs(const std::vector<std::string>& in, const std::set<std::string>& signals,
              const std::string& key) const {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (!signals.count(in[i]))
        fail(at(key, i), "unknown signal \"" + in[i] + "\" (not among signals.outputs or signals.controls)");
      if (!seen.insert(in[i]).second) fail(at(key, i), "signal \"" + in[i] + "\" read twice");
    }
  }
};

}  // namespace

namespace {

// The checks every reader of the format makes (check_document): everything but the runtime's
// own requirements. `ts` is the design's sample time (0: none known).
void check_parts(const Checker& ck, const Design& d, double ts) {
  if (d.format != "fdi-design/1")
    ck.fail("format", "unsupported format \"" + d.format + "\" (this runtime reads \"fdi-design/1\")");

  std::set<std::string> signals;
  for (std::size_t i = 0; i < d.outputs.size(); ++i) {
    const std::string k = at("signals.outputs", i);
    ck.name(d.outputs[i].name, at(k, "name"));
    if (!signals.insert(d.outputs[i].name).second) ck.fail(at(k, "name"), "duplicate signal \"" + d.outputs[i].name + "\"");
  }
  for (std::size_t i = 0; i < d.controls.size(); ++i) {
    const std::string k = at("signals.controls", i);
    ck.name(d.controls[i].name, at(k, "name"));
    if (!signals.insert(d.controls[i].name).second) ck.fail(at(k, "name"), "duplicate signal \"" + d.controls[i].name + "\"");
  }
  std::set<std::string> faults;
  for (std::size_t i = 0; i < d.faults.size(); ++i) {
    ck.name(d.faults[i], at("faults", i));
    if (!faults.insert(d.faults[i]).second) ck.fail(at("faults", i), "duplicate fault \"" + d.faults[i] + "\"");
  }
  if (d.sample_time) {
    ck.finite(*d.sample_time, "sample_time");
    if (*d.sample_time <= 0) ck.fail("sample_time", "must be > 0 seconds");
  }
  if (d.model_domain != "continuous" && d.model_domain != "discrete")
    ck.fail("model.domain", "expected \"continuous\" or \"discrete\", found \"" + d.model_domain + "\"");
  const auto& z = d.discretization;
  if (z.method != "zoh" && z.method != "tustin" && z.method != "none")
    ck.fail("discretization.method", "expected \"zoh\", \"tustin\" or \"none\", found \"" + z.method + "\"");

  // A unit's domain and sample time: discrete at the design's sample time, or continuous (ts null).
  auto timing = [&](const std::string& domain, const std::optional<double>& uts, const std::string& key) {
    if (domain == "continuous") {
      if (uts) ck.fail(at(key, "ts"), "a continuous-time unit has ts null");
      return;
    }
    if (domain != "discrete")
      ck.fail(at(key, "domain"), "expected \"continuous\" or \"discrete\", found \"" + domain + "\"");
    if (!uts) {
      if (!(ts > 0)) ck.fail(at(key, "ts"), "missing: a discrete-time unit carries its sample time");
      return;
    }
    ck.finite(*uts, at(key, "ts"));
    if (!(*uts > 0)) ck.fail(at(key, "ts"), "must be > 0 seconds");
    if (ts > 0 && std::fabs(*uts - ts) > detail::kSampleTimeRelTol * std::fmax(ts, *uts))
      ck.fail(at(key, "ts"), "sample time differs from the design's sample_time");
  };

  std::set<std::string> shared_names;
  for (std::size_t i = 0; i < d.shared_realizations.size(); ++i) {
    const auto& r = d.shared_realizations[i];
    const std::string k = at("shared_realizations", i);
    ck.name(r.name, at(k, "name"));
    if (!shared_names.insert(r.name).second) ck.fail(at(k, "name"), "duplicate name \"" + r.name + "\"");
    timing(r.domain, r.ts, k);
    ck.inputs(r.inputs, signals, at(k, "inputs"));
    const std::size_t n = r.order, m = r.inputs.size(), p = r.C.rows;
    if (p == 0) ck.fail(at(k, "C"), "no rows: a shared realization has the rows of its generators");
    ck.matrix(r.A, n, n, at(k, "A"), "order x order");
    ck.matrix(r.B, n, m, at(k, "B"), "order x inputs");
    ck.matrix(r.C, p, n, at(k, "C"), "outputs x order");
    ck.matrix(r.D, p, m, at(k, "D"), "outputs x inputs");
  }
  // The generators of shared realization k: adjacent in the list, their rows one after another
  // from row 0 to the last (so the realization's outputs are their residuals in order).
  std::vector<std::size_t> next_row(d.shared_realizations.size(), 0);
  std::vector<bool> closed(d.shared_realizations.size(), false);
  constexpr std::size_t kNone = ~std::size_t{0};
  std::size_t open_realization = kNone;  // the realization of the generator before, if any

  std::set<std::string> units;
  for (std::size_t i = 0; i < d.generators.size(); ++i) {
    const auto& g = d.generators[i];
    const std::string k = at("residual_generators", i);
    ck.name(g.name, at(k, "name"));
    if (!units.insert(g.name).second) ck.fail(at(k, "name"), "duplicate name \"" + g.name + "\" (names of generators and observers are unique)");
    if (g.signature.size() != d.faults.size())
      ck.fail(at(k, "signature"), std::to_string(g.signature.size()) + " bits for " +
                                      std::to_string(d.faults.size()) + " faults");
    for (std::size_t j = 0; j < g.signature.size(); ++j)
      if (g.signature[j] > 1) ck.fail(at(at(k, "signature"), j), "a signature bit must be 0 or 1");
    timing(g.domain, g.ts, k);
    if (open_realization != kNone && g.realization.value_or(kNone) != open_realization) {
      if (next_row[open_realization] != d.shared_realizations[open_realization].outputs())
        ck.fail(at(k, "realization"), "the generators before this one use " +
                                          std::to_string(next_row[open_realization]) + " rows of shared_realizations[" +
                                          std::to_string(open_realization) + "], which has " +
                                          std::to_string(d.shared_realizations[open_realization].outputs()));
      closed[open_realization] = true;
      open_realization = kNone;
    }
    if (g.realization) {
      const std::size_t r = *g.realization;
      if (r >= d.shared_realizations.size())
        ck.fail(at(k, "realization"), "no shared_realizations[" + std::to_string(r) + "] (the document has " +
                                          std::to_string(d.shared_realizations.size()) + ")");
      if (closed[r])
        ck.fail(at(k, "realization"), "the generators of shared_realizations[" + std::to_string(r) +
                                          "] must follow one another");
      const auto& sr = d.shared_realizations[r];
      if (g.domain != sr.domain || g.ts != sr.ts)
        ck.fail(at(k, "domain"), "differs from shared_realizations[" + std::to_string(r) + "] (domain and ts)");
      if (g.row_count == 0) ck.fail(at(k, "rows"), "no rows: a residual generator has at least one output");
      if (g.row_first != next_row[r])
        ck.fail(at(k, "rows"), "starts at row " + std::to_string(g.row_first) + ", expected " +
                                   std::to_string(next_row[r]) + " (the rows follow one another)");
      if (g.row_first + g.row_count > sr.outputs())
        ck.fail(at(k, "rows"), "rows " + std::to_string(g.row_first) + " .. " + std::to_string(g.row_first + g.row_count - 1) +
                                   " beyond the " + std::to_string(sr.outputs()) + " of shared_realizations[" +
                                   std::to_string(r) + "]");
      if (g.order != 0 || !g.inputs.empty() || !g.A.data.empty() || !g.B.data.empty() || !g.C.data.empty() ||
          !g.D.data.empty())
        ck.fail(at(k, "realization"), "a generator of a shared realization has no order, inputs, A, B, C, D of its own");
      next_row[r] += g.row_count;
      open_realization = r;
      ck.evaluation(g.evaluation, at(k, "evaluation"), g.row_count, faults);
      if (g.threshold) ck.nonneg(*g.threshold, at(k, "threshold"));
      if (g.gamma_robustness) ck.finite(*g.gamma_robustness, at(k, "gamma_robustness"));
      continue;
    }
    ck.inputs(g.inputs, signals, at(k, "inputs"));
    const std::size_t n = g.order, m = g.inputs.size(), p = g.C.rows;
    if (p == 0) ck.fail(at(k, "C"), "no rows: a residual generator has at least one output");
    ck.matrix(g.A, n, n, at(k, "A"), "order x order");
    ck.matrix(g.B, n, m, at(k, "B"), "order x inputs");
    ck.matrix(g.C, p, n, at(k, "C"), "outputs x order");
    ck.matrix(g.D, p, m, at(k, "D"), "outputs x inputs");
    ck.evaluation(g.evaluation, at(k, "evaluation"), p, faults);
    if (g.threshold) ck.nonneg(*g.threshold, at(k, "threshold"));
    if (g.gamma_robustness) ck.finite(*g.gamma_robustness, at(k, "gamma_robustness"));
  }
  for (std::size_t r = 0; r < d.shared_realizations.size(); ++r)
    if (next_row[r] != d.shared_realizations[r].outputs())
      ck.fail(at("shared_realizations", r), std::to_string(d.shared_realizations[r].outputs()) + " rows, " +
                                                std::to_string(next_row[r]) + " of them used by residual generators");
  for (std::size_t i = 0; i < d.observers.size(); ++i) {
    const auto& o = d.observers[i];
    const std::string k = at("observers", i);
    ck.name(o.name, at(k, "name"));
    if (!units.insert(o.name).second) ck.fail(at(k, "name"), "duplicate name \"" + o.name + "\" (names of generators and observers are unique)");
    if (o.kind != "reconstruction") ck.fail(at(k, "kind"), "expected \"reconstruction\"");
    timing(o.domain, o.ts, k);
    ck.inputs(o.inputs, signals, at(k, "inputs"));
    if (o.outputs.empty()) ck.fail(at(k, "outputs"), "no output");
    std::set<std::string> seen;
    for (std::size_t j = 0; j < o.outputs.size(); ++j) {
      if (!faults.count(o.outputs[j]))
        ck.fail(at(at(k, "outputs"), j), "\"" + o.outputs[j] + "\" is not among faults");
      if (!seen.insert(o.outputs[j]).second) ck.fail(at(at(k, "outputs"), j), "\"" + o.outputs[j] + "\" estimated twice");
    }
    const std::size_t n = o.A.rows, m = o.inputs.size(), p = o.outputs.size();
    ck.matrix(o.A, n, n, at(k, "A"), "square");
    ck.matrix(o.B, n, m, at(k, "B"), "states x inputs");
    ck.matrix(o.C, p, n, at(k, "C"), "outputs x states");
    ck.matrix(o.D, p, m, at(k, "D"), "outputs x inputs");
    ck.evaluation(o.evaluation, at(k, "evaluation"), 0, faults);
    if (!o.thresholds.empty() && o.thresholds.size() != p)
      ck.fail(at(k, "threshold"), std::to_string(o.thresholds.size()) + " thresholds for " +
                                      std::to_string(p) + " outputs");
    for (std::size_t j = 0; j < o.thresholds.size(); ++j)
      ck.nonneg(o.thresholds[j], o.thresholds.size() == 1 || o.one_threshold ? at(k, "threshold") : at(at(k, "threshold"), j));
  }
  ck.nonneg(d.decision.hold_time, "decision.hold_time");
  ck.nonneg(d.decision.isolation_delay, "decision.isolation_delay");
  const auto& im = d.decision.isolation_matrix;
  if (!im.empty() && im.size() != d.faults.size())
    ck.fail("decision.isolation_matrix", std::to_string(im.size()) + " rows for " + std::to_string(d.faults.size()) + " faults");
  for (std::size_t i = 0; i < im.size(); ++i) {
    if (im[i].size() != d.faults.size())
      ck.fail(at("decision.isolation_matrix", i), std::to_string(im[i].size()) + " bits for " + std::to_string(d.faults.size()) + " faults");
    for (std::size_t j = 0; j < im[i].size(); ++j)
      if (im[i][j] > 1) ck.fail(at(at("decision.isolation_matrix", i), j), "a bit must be 0 or 1");
  }
  for (std::size_t i = 0; i < d.decision.isolability_classes.size(); ++i)
    for (std::size_t j = 0; j < d.decision.isolability_classes[i].size(); ++j)
      if (!faults.count(d.decision.isolability_classes[i][j]))
        ck.fail(at(at("decision.isolability_classes", i), j), "\"" + d.decision.isolability_classes[i][j] + "\" is not among faults");
}

// The typed sections, by their own checks (estimator.h, arr_unit.h).
void check_sections(const Design& d, const std::string& file) {
  if (d.estimation) validate(*d.estimation, file);
  if (d.arr) validate(*d.arr, file);
}

}  // namespace

void check_document(const Design& d, const std::string& file) {
  const Checker ck{file};
  check_parts(ck, d, d.sample_time && std::isfinite(*d.sample_time) ? *d.sample_time : 0.0);
  check_sections(d, file);
}

void validate(const Design& d, const std::string& file) {
  const Checker ck{file};
  if (d.format != "fdi-design/1")
    ck.fail("format", "unsupported format \"" + d.format + "\" (this runtime reads \"fdi-design/1\")");
  // A continuous-time unit is the likely reason for a missing sample time: say so first.
  for (std::size_t i = 0; i < d.generators.size(); ++i)
    if (d.generators[i].domain == "continuous") ck.timing("continuous", {}, 1.0, at("residual_generators", i));
  for (std::size_t i = 0; i < d.shared_realizations.size(); ++i)
    if (d.shared_realizations[i].domain == "continuous") ck.timing("continuous", {}, 1.0, at("shared_realizations", i));
  for (std::size_t i = 0; i < d.observers.size(); ++i)
    if (d.observers[i].domain == "continuous") ck.timing("continuous", {}, 1.0, at("observers", i));

  // The sample time: the design's, or else the common one of its units.
  double ts = 0;
  if (d.sample_time) {
    ck.finite(*d.sample_time, "sample_time");
    if (*d.sample_time <= 0) ck.fail("sample_time", "must be > 0 seconds");
    ts = *d.sample_time;
  } else {
    for (const auto& g : d.generators)
      if (g.ts && std::isfinite(*g.ts) && *g.ts > 0) { ts = *g.ts; break; }
    if (ts == 0)
      for (const auto& o : d.observers)
        if (o.ts && std::isfinite(*o.ts) && *o.ts > 0) { ts = *o.ts; break; }
    if (ts == 0)
      ck.fail("sample_time",
              "missing: the runtime evaluates discrete-time designs only: export the design with a "
              "sample time (fdi design ... --ts <seconds>)");
  }
  if (d.generators.empty() && d.observers.empty())
    ck.fail("residual_generators", "no residual generator and no observer");
  check_parts(ck, d, ts);
  // The runtime's own: every unit carries its sample time.
  for (std::size_t i = 0; i < d.generators.size(); ++i) ck.timing(d.generators[i].domain, d.generators[i].ts, ts, at("residual_generators", i));
  for (std::size_t i = 0; i < d.shared_realizations.size(); ++i)
    ck.timing(d.shared_realizations[i].domain, d.shared_realizations[i].ts, ts, at("shared_realizations", i));
  for (std::size_t i = 0; i < d.observers.size(); ++i) ck.timing(d.observers[i].domain, d.observers[i].ts, ts, at("observers", i));
  check_sections(d, file);
}

}  // namespace fdi::runtime

// fdi._fdi: the compiled part of the Python module fdi (python/fdi/__init__.py re-exports it).
//
// A consumer of the library, as tools/fdi is: every function here calls the library functions the
// CLI calls, with the CLI's defaults, and converts between NumPy and Eigen at the boundary:
//   Model.load / Model.parse          fdi::Model (fdi/model/model_file.h)
//   Model.state_space(point)          Model::evaluate: the plant at the nominal point or at a point
//                                     of the uncertainty box, as a StateSpace with NumPy matrices
//   signatures(model, ...)            fdi::achievable_signatures of fault_plant(model.evaluate())
//                                     (Ho & Ossmann 2014: recursive decoupling), as `fdi signatures`
//   design(model, ...)                fdi::exact_fault_detection (one generator) or
//                                     fdi::isolation_bank (one per structure row), then
//                                     design_from_generators: the DesignSpec `fdi design` writes
//   select(model, ...)                fdi::run_batch (every achievable signature designed at the
//                                     nominal point, gamma over the box) -> fdi::select_study
//                                     (ranking, redundancy removal, isolation matrix, tuning) ->
//                                     design_from_selection: the generators `fdi select` writes
//   Design.write / Design.json        fdi::write_design / fdi::design_json (the runtime's writer)
//   Runtime(path | Design)            fdi::runtime::parse_document (the runtime's one parser)
//   Runtime.run(samples, time)        fdi::replay_samples: the runtime's evaluator over the samples
//   Runtime.step(sample, t)           runtime::HostedEvaluator::step, one sample as a target runs it
//   Runtime.replay(log)               fdi::replay of fdi::read_log: exactly `fdi replay`
// The GIL is released while the library computes (the arguments are converted first, the results
// after). C++ exceptions become Python ones: fdi::InputError -> fdi.InputError(file, key,
// problem), fdi::NumericalError -> fdi.NumericalError (fdi/_errors.py), std::invalid_argument ->
// ValueError (pybind11's translation).
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fdi/core/input_error.h"
#include "fdi/core/status.h"
#include "fdi/evaluation/log_file.h"
#include "fdi/evaluation/replay.h"
#include "fdi/export/design_file.h"
#include "fdi/export/from_selection.h"
#include "fdi/export/from_synthesis.h"
#include "fdi/model/model_file.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/events.h"
#include "fdi/runtime/load_design.h"
#include "fdi/runtime/runner.h"
#include "fdi/selection/candidate_batch.h"
#include "fdi/selection/select_study.h"
#include "fdi/synthesis/achievable_signatures.h"
#include "fdi/synthesis/exact_detection.h"
#include "fdi/synthesis/isolation_bank.h"

namespace py = pybind11;

namespace fdi::python {
namespace {

using Rows = std::vector<std::vector<int>>;

// ---- errors --------------------------------------------------------------------------------------

// Raises fdi._errors.<name>(args...) (the classes live in Python, fdi/_errors.py).
template <class... Args>
void raise(const char* name, Args&&... args) {
  const py::object cls = py::module_::import("fdi._errors").attr(name);
  const py::object value = cls(std::forward<Args>(args)...);
  PyErr_SetObject(cls.ptr(), value.ptr());
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const InputError& e) {
    raise("InputError", e.file(), e.key(), e.problem());
  } catch (const NumericalError& e) {
    raise("NumericalError", e.what());
  }
}

// ---- models and systems ----------------------------------------------------------------------

py::dict groups_of(const Signals& signals) {
  py::dict out;
  for (const Signal& s : signals) {
    const py::str g(s.group);
    if (!out.contains(g)) out[g] = py::list();
    out[g].cast<py::list>().append(s.name);
  }
  return out;
}

std::vector<std::string> names_of(const Signals& signals) {
  std::vector<std::string> out;
  for (const Signal& s : signals) out.push_back(s.name);
  return out;
}

// The uncertain values of a point: None (nominal), a dict {name: value} (the others nominal) or a
// sequence of num_uncertain() values in parameters().uncertain_names() order.
Vector point_of(const Model& m, const py::object& point) {
  const ParameterSet& ps = m.parameters();
  Vector v = ps.nominal();
  if (point.is_none()) return v;
  if (py::isinstance<py::dict>(point)) {
    const auto& names = ps.uncertain_names();
    for (const auto& [key, value] : point.cast<py::dict>()) {
      const std::string name = key.cast<std::string>();
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end())
        throw std::invalid_argument("params: '" + name + "' is not an uncertain parameter of " + m.name());
      v(it - names.begin()) = value.cast<double>();
    }
    return v;
  }
  v = point.cast<Vector>();
  if (v.size() != static_cast<Index>(ps.num_uncertain()))
    throw std::invalid_argument("params: " + std::to_string(v.size()) + " values for the " +
                                std::to_string(ps.num_uncertain()) + " uncertain parameters");
  return v;
}

StateSpace plant_at(const Model& m, const py::object& point) {
  const Vector v = point_of(m, point);
  py::gil_scoped_release release;
  return m.evaluate(v);
}

FaultPlant faulty_plant(const Model& m) {
  FaultPlant fp = fault_plant(m.evaluate());
  if (fp.nf == 0) throw InputError(m.source(), "inputs.f", "the model has no faults");
  return fp;
}

StructureOptions structure_options(const std::vector<double>& freqs, double fdtol, double fdgaintol) {
  StructureOptions o;
  o.fd_tol = fdtol;
  o.fd_gain_tol = fdgaintol;
  o.freqs = freqs;
  return o;
}

// ---- signatures -------------------------------------------------------------------------------

AchievableSignatures signatures(const Model& m, bool strong, const std::vector<double>& freqs, double fdtol,
                                double fdgaintol) {
  py::gil_scoped_release release;
  const FaultPlant fp = faulty_plant(m);
  SignatureOptions o;
  o.strong = strong;
  o.structure = structure_options(freqs, fdtol, fdgaintol);
  return achievable_signatures(fp, o);
}

// ---- designs ---------------------------------------------------------------------------------

// A design of exact residual generators: what `fdi design` writes, before writing.
struct DesignResult {
  DesignSpec spec;
  ExportOptions options;
  std::vector<ResidualGenerator> generators;
  std::vector<std::string> not_designed;  // "row i: reason" of the structure rows not designed

  std::string json() const { return design_json(spec, options); }
};

void check_faults(const std::vector<std::string>& names, const FaultPlant& fp, const char* arg) {
  for (const auto& f : names)
    if (std::find(fp.faults.begin(), fp.faults.end(), f) == fp.faults.end())
      throw std::invalid_argument(std::string(arg) + ": unknown fault '" + f + "'");
}

// The residual poles asked for: stable, sdeg < 0 (continuous) or in [0, 1) (discrete).
void check_poles(const std::vector<Complex>& poles, double sdeg, bool discrete) {
  for (const Complex& p : poles)
    if (discrete ? !(std::abs(p) < 1.0) : !(p.real() < 0.0))
      throw std::invalid_argument("poles: " + std::to_string(p.real()) + (p.imag() != 0.0 ? (p.imag() > 0 ? "+" : "") + std::to_string(p.imag()) + "j" : "") + " is not stable");
  if (sdeg != 0.0 && (discrete ? !(sdeg >= 0 && sdeg < 1) : !(sdeg < 0)))
    throw std::invalid_argument("sdeg: must be < 0 (continuous) or in [0, 1) (discrete)");
}

std::shared_ptr<DesignResult> design(const Model& m, std::vector<std::string> faults, std::vector<std::string> decouple,
                                     bool exclusive, const Rows& structure, const std::vector<Complex>& poles,
                                     double sdeg, bool strong, const std::vector<double>& freqs, double fdtol,
                                     double fdgaintol, double ts, const std::string& discretization, double prewarp,
                                     const std::string& command) {
  auto out = std::make_shared<DesignResult>();
  out->options.ts = ts;
  if (discretization == "zoh")
    out->options.discretization.method = Discretization::zoh;
  else if (discretization == "tustin")
    out->options.discretization.method = Discretization::tustin;
  else
    throw std::invalid_argument("discretization: expected 'zoh' or 'tustin', found '" + discretization + "'");
  out->options.discretization.prewarp = prewarp;
  if (!structure.empty() && (!faults.empty() || !decouple.empty() || exclusive))
    throw std::invalid_argument("structure: not with faults, decouple or exclusive (one generator per row)");
  {
    py::gil_scoped_release release;
    const StateSpace plant = m.evaluate();
    const FaultPlant fp = faulty_plant(m);
    DetectionOptions base;
    base.strong = strong;
    base.structure = structure_options(freqs, fdtol, fdgaintol);
    base.poles.poles = poles;
    base.poles.sdeg = sdeg;
    check_poles(poles, sdeg, plant.is_discrete());
    if (!structure.empty()) {
      for (std::size_t i = 0; i < structure.size(); ++i)
        if (structure[i].size() != fp.faults.size())
          throw std::invalid_argument("structure[" + std::to_string(i) + "]: " + std::to_string(structure[i].size()) +
                                      " entries for " + std::to_string(fp.faults.size()) + " faults");
      const IsolationBank bank = isolation_bank(fp, structure, base);
      for (std::size_t i = 0; i < bank.generators.size(); ++i) {
        if (usable(bank.generators[i].status))
          out->generators.push_back(bank.generators[i].generator);
        else
          out->not_designed.push_back("row " + std::to_string(i + 1) + ": " + bank.generators[i].message);
      }
      if (out->generators.empty()) {
        std::string msg = "no generator could be designed: ";
        for (const auto& f : out->not_designed) msg += f + "; ";
        throw NumericalError(msg);
      }
    } else {
      check_faults(faults, fp, "faults");
      check_faults(decouple, fp, "decouple");
      if (exclusive) {
        if (faults.empty()) throw std::invalid_argument("exclusive: needs faults");
        decouple.clear();
        for (const auto& f : fp.faults)
          if (std::find(faults.begin(), faults.end(), f) == faults.end()) decouple.push_back(f);
      }
      DetectionOptions o = base;
      o.detect = std::move(faults);
      o.decouple = std::move(decouple);
      DetectionResult r = exact_fault_detection(fp, o);
      if (!usable(r.status)) throw NumericalError(r.message);
      out->generators.push_back(std::move(r.generator));
    }
    for (std::size_t i = 0; i < out->generators.size(); ++i)
      if (out->generators[i].name.empty()) out->generators[i].name = "r" + std::to_string(i + 1);
    out->spec = design_from_generators(m, plant, out->generators, command);
    for (const auto& f : out->not_designed) out->spec.provenance.notes.push_back("not designed: " + f);
  }
  return out;
}

// ---- selection --------------------------------------------------------------------------------

// What `fdi select` computes: the candidates (one per achievable signature), the ranking, the
// selected set with its isolation matrix, and the design of the selected (tuned) generators.
struct SelectionResult {
  std::shared_ptr<DesignResult> design;
  std::vector<std::string> faults;
  Rows signatures;                           // candidate k's signature
  std::vector<double> gamma;                 // candidate k's robustness (NaN: not designed)
  std::vector<std::string> status;           // candidate k's status ("solved", ..., with the message)
  std::vector<double> margin;                // the ranking's margin (NaN: none)
  std::vector<Index> ranking, selected, removed;
  Rows isolation;                            // fault isolation matrix of the selected set
  std::vector<std::vector<std::string>> classes;
};

std::shared_ptr<SelectionResult> select_residuals(const Model& m, const std::vector<double>& output_scale,
                                        const std::vector<Complex>& poles, double sdeg, const std::string& rank,
                                        int threads, unsigned seed, int budget, int polish, int grid,
                                        int tune_budget, double ts, const std::string& command) {
  const std::optional<SelectRank> r = select_rank_from_string(rank);
  if (!r) throw std::invalid_argument("rank: expected 'gamma' or 'margin', found '" + rank + "'");
  if (*r == SelectRank::noise_margin)
    throw std::invalid_argument("rank: 'noise-margin' (with a scenario) is not bound yet: use `fdi select --rank noise-margin`");
  if (threads < 1) throw std::invalid_argument("threads: must be >= 1");
  if (budget < 1 || polish < 0 || grid < 2 || tune_budget < 0)
    throw std::invalid_argument("budget >= 1, polish >= 0, grid >= 2, tune_budget >= 0");
  auto out = std::make_shared<SelectionResult>();
  py::gil_scoped_release release;
  const FaultPlant fp = selection_plant(m, output_scale);
  check_poles(poles, sdeg, fp.plant.is_discrete());
  if (fp.nf == 0) throw InputError(m.source(), "inputs.f", "the model has no faults to select residuals for");
  SelectOptions so;
  so.batch.threads = threads;
  so.batch.seed = seed;
  so.batch.robustness.budget = budget;
  so.batch.robustness.polish_budget = polish;
  so.batch.robustness.grid = grid;
  so.batch.detection.poles.poles = poles;
  so.batch.detection.poles.sdeg = sdeg;
  so.tune_budget = tune_budget;
  so.output_scale = output_scale;
  so.rank = *r;
  const Rows S = achievable_signatures(fp).signatures;
  const BatchResult batch = run_batch(m, fp, S, so.batch);
  const SelectStudy st = select_study(m, fp, batch, so);
  if (st.status != Status::solved) throw NumericalError(st.message);
  out->faults = fp.faults;
  out->signatures = S;
  for (const CandidateResult& c : batch.candidates) {
    out->gamma.push_back(c.order >= 0 && usable(c.robustness.status) ? c.robustness.gamma : std::nan(""));
    out->status.push_back(std::string(to_string(c.status)) + (c.message.empty() ? "" : ": " + c.message));
  }
  out->margin = st.margin;
  out->ranking = st.ranking;
  out->selected = st.selected;
  out->removed = st.removed;
  out->isolation = st.isolation;
  out->classes.clear();
  for (const auto& cls : st.classes) {
    std::vector<std::string> names;
    for (Index f : cls) names.push_back(fp.faults[static_cast<std::size_t>(f)]);
    out->classes.push_back(names);
  }
  auto d = std::make_shared<DesignResult>();
  d->options.ts = ts;
  d->generators = st.generators;
  d->spec = design_from_selection(m, fp, batch, st, command);
  out->design = d;
  return out;
}

// ---- runtime ---------------------------------------------------------------------------------

// A path argument: str or os.PathLike (os.fspath).
std::string path_of(const py::object& p) { return py::module_::import("os").attr("fspath")(p).cast<std::string>(); }

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot read the file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The outputs of one step (fdi_step_output, copied out of the evaluator's workspace).
struct StepOutput {
  double time = 0.0;
  unsigned flags = 0;
  Vector residual, fhat, value, indicator;
  std::vector<int> bit, isolated_set;
  bool detected = false, isolated = false;
  std::vector<runtime::Event> events;  // of this step
};

// A design document loaded into the runtime: its residual generators and observers, run by the
// runtime's evaluator (an "arr" section is read and checked, but not run here).
class Runtime {
 public:
  explicit Runtime(const py::object& source) {
    if (py::isinstance<DesignResult>(source)) {
      const auto& d = source.cast<const DesignResult&>();
      const std::string text = d.json();
      parts_ = runtime::parse_document(text, "design");
      label_ = "design";
    } else {
      label_ = path_of(source);
      const std::string text = read_text(label_);
      parts_ = runtime::parse_document(text, label_);
    }
    if (!parts_.units)
      throw InputError(label_, "residual_generators",
                       "the document has no residual generators or observers (an ARR-only design: use `fdi replay`)");
    const fdi_design_desc& d = parts_.units->desc();
    for (std::size_t i = 0; i < d.n_signals; ++i) signals_.emplace_back(d.signal_names[i]);
    for (std::size_t i = 0; i < d.n_faults; ++i) faults_.emplace_back(d.fault_names[i]);
    evaluator_ = std::make_unique<runtime::HostedEvaluator>(parts_.units);
  }

  const std::vector<std::string>& signals() const { return signals_; }
  const std::vector<std::string>& faults() const { return faults_; }
  double sample_time() const { return parts_.units->desc().sample_time; }
  bool has_arr() const { return static_cast<bool>(parts_.arr); }
  const std::string& label() const { return label_; }

  // The evaluator over samples (k x signals, NaN missing) at `time` (default k * ts).
  ReplayResult run(const Matrix& samples, const std::optional<Vector>& time, bool trace) const {
    const auto n = static_cast<Index>(signals_.size());
    if (samples.cols() != n)
      throw std::invalid_argument("samples: " + std::to_string(samples.cols()) + " columns for the " +
                                  std::to_string(n) + " signals of the design (Runtime.signals)");
    Vector t;
    if (time) {
      t = *time;
      if (t.size() != samples.rows())
        throw std::invalid_argument("time: " + std::to_string(t.size()) + " values for " +
                                    std::to_string(samples.rows()) + " samples");
    } else {
      t = Vector::LinSpaced(samples.rows(), 0.0, static_cast<double>(samples.rows() - 1)) * sample_time();
    }
    py::gil_scoped_release release;
    ReplayScratch scratch;
    return replay_samples(*parts_.units, t, samples, trace, scratch);
  }

  // One sample through the runtime's evaluator as a target steps it (its state kept between calls,
  // apart from run() and replay(), which start from a fresh evaluator): time t (default: the next
  // k * ts), sample[i] the value of signals[i] (NaN missing).
  StepOutput step(const Vector& sample, std::optional<double> t) {
    if (sample.size() != static_cast<Index>(signals_.size()))
      throw std::invalid_argument("sample: " + std::to_string(sample.size()) + " values for the " +
                                  std::to_string(signals_.size()) + " signals of the design (Runtime.signals)");
    const double time = t ? *t : static_cast<double>(steps_) * sample_time();
    const fdi_step_output& o = (*evaluator_)->step(time, sample.data());
    ++steps_;
    StepOutput out;
    out.time = o.t;
    out.flags = o.flags;
    out.residual = Eigen::Map<const Vector>(o.residual, static_cast<Index>(o.n_residual_values));
    out.fhat = Eigen::Map<const Vector>(o.fhat, static_cast<Index>(o.n_fhat));
    out.value = Eigen::Map<const Vector>(o.value, static_cast<Index>(o.n_rows));
    out.bit.assign(o.bit, o.bit + o.n_rows);
    out.isolated_set.assign(o.isolated_set, o.isolated_set + o.n_faults);
    out.indicator = Eigen::Map<const Vector>(o.indicator, static_cast<Index>(o.n_faults));
    out.detected = o.detected != 0;
    out.isolated = o.isolated != 0;
    runtime::EventLog log(parts_.units->desc());
    log.add(o);
    out.events = log.events();
    return out;
  }
  void reset() {
    (*evaluator_)->reset();
    steps_ = 0;
  }

  // A log file through the evaluator: `fdi replay DESIGN LOG` (columns by name, sample-time checks,
  // optional resampling onto the design's grid).
  ReplayResult replay(const py::object& log_path, bool resample, bool trace) const {
    const std::string path = path_of(log_path);
    py::gil_scoped_release release;
    const Log log = read_log(path);
    ReplayOptions o;
    o.resample = resample;
    o.trace = trace;
    return fdi::replay(*parts_.units, log, o);
  }

 private:
  runtime::DocumentParts parts_;
  std::string label_;
  std::vector<std::string> signals_, faults_;
  std::unique_ptr<runtime::HostedEvaluator> evaluator_;  // of step()
  long steps_ = 0;
};

// ---- module ------------------------------------------------------------------------------------

template <class T>
auto copy(T (StateSpace::*get)() const) {
  return [get](const StateSpace& s) { return Matrix((s.*get)()); };
}

}  // namespace
}  // namespace fdi::python

PYBIND11_MODULE(_fdi, m) {
  using namespace fdi;
  using namespace fdi::python;
  m.doc() = "The compiled part of fdi: model-based fault detection and isolation (design engine and runtime).";
  py::register_exception_translator(translate);

  py::class_<StateSpace>(m, "StateSpace",
                         "A linear time-invariant system E x' = A x + B u, y = C x + D u (x[k+1] in discrete "
                         "time) with named, grouped signals (fdi/model/state_space.h). Matrices are NumPy copies.")
      .def_property_readonly("A", copy<const Matrix&>(&StateSpace::A))
      .def_property_readonly("E", copy<const Matrix&>(&StateSpace::E), "the identity for a standard system")
      .def_property_readonly("B", copy<const Matrix&>(&StateSpace::B))
      .def_property_readonly("C", copy<const Matrix&>(&StateSpace::C))
      .def_property_readonly("D", copy<const Matrix&>(&StateSpace::D))
      .def_property_readonly("ts", &StateSpace::ts, "sample time [s]; 0 in continuous time")
      .def_property_readonly("is_discrete", &StateSpace::is_discrete)
      .def_property_readonly("is_descriptor", &StateSpace::is_descriptor)
      .def_property_readonly("order", &StateSpace::order)
      .def_property_readonly("states", [](const StateSpace& s) { return names_of(s.states()); })
      .def_property_readonly("inputs", [](const StateSpace& s) { return names_of(s.inputs()); })
      .def_property_readonly("outputs", [](const StateSpace& s) { return names_of(s.outputs()); })
      .def_property_readonly("input_groups", [](const StateSpace& s) { return groups_of(s.inputs()); },
                             "{group: [input names]}: 'u' controls, 'd' disturbances, 'w' noise, 'f' faults")
      .def_property_readonly("output_groups", [](const StateSpace& s) { return groups_of(s.outputs()); })
      .def("input_indices", &StateSpace::input_indices, py::arg("group"),
           "positions of the inputs of a group (columns of B and D)")
      .def("__repr__", [](const StateSpace& s) {
        return "<fdi.StateSpace order " + std::to_string(s.order()) + ", " + std::to_string(s.num_inputs()) +
               " inputs, " + std::to_string(s.num_outputs()) + " outputs, " +
               (s.is_discrete() ? "ts = " + std::to_string(s.ts()) + " s" : std::string("continuous")) + ">";
      });

  py::class_<Model, std::shared_ptr<Model>>(
      m, "Model",
      "A parametric plant model (fdi-model/1, fdi/model/model_file.h): E x' = A x + Bu u + Bd d + Bw w + Bf f, "
      "y = C x + Du u + Dd d + Dw w + Df f with entries that are expressions of the parameters.")
      .def_static("load", [](const py::object& path) {
        const std::string p = path_of(path);
        py::gil_scoped_release release;
        return Model::load(p);
      }, py::arg("path"),
                  "Reads and checks a model file; fdi.InputError naming file and key otherwise.")
      .def_static("parse", &Model::parse, py::arg("text"), py::arg("label"), py::call_guard<py::gil_scoped_release>(),
                  "Parses model text (TOML); `label` names it in messages.")
      .def_property_readonly("name", &Model::name)
      .def_property_readonly("source", &Model::source, "the path given to load()")
      .def_property_readonly("sha256", &Model::sha256)
      .def_property_readonly("ts", &Model::ts, "sample time [s]; 0 in continuous time")
      .def_property_readonly("states", &Model::states)
      .def_property_readonly("outputs", &Model::outputs)
      .def("inputs", &Model::inputs, py::arg("group"), "the inputs of group 'u', 'd', 'w' or 'f'")
      .def_property_readonly("faults", [](const Model& mo) { return mo.inputs("f"); })
      .def_property_readonly("parameters", [](const Model& mo) {
        py::dict d;
        const ParameterSet& ps = mo.parameters();
        for (std::size_t i = 0; i < ps.size(); ++i) d[py::str(ps.names()[i])] = ps.nominal_values()(static_cast<Index>(i));
        return d;
      }, "{name: value at the nominal point}, every parameter (known, uncertain, derived)")
      .def_property_readonly("uncertain", [](const Model& mo) { return mo.parameters().uncertain_names(); },
                             "the uncertain parameters: the coordinates of a point of the box")
      .def_property_readonly("nominal", [](const Model& mo) { return Vector(mo.parameters().nominal()); })
      .def_property_readonly("lower", [](const Model& mo) { return Vector(mo.parameters().lower()); })
      .def_property_readonly("upper", [](const Model& mo) { return Vector(mo.parameters().upper()); })
      .def("state_space", &plant_at, py::arg("params") = py::none(),
           "The plant at a point of the uncertainty box: None (nominal), {name: value} (the others nominal) or "
           "the values of Model.uncertain in order. Inputs u, d, w, f; fdi.NumericalError where an entry is not "
           "finite.")
      .def("at", &plant_at, py::arg("params"), "state_space(params)")
      .def("__repr__", [](const Model& mo) { return "<fdi.Model '" + mo.name() + "' from " + mo.source() + ">"; });

  py::class_<AchievableSignatures>(m, "AchievableSignatures")
      .def_readonly("faults", &AchievableSignatures::faults)
      .def_readonly("signatures", &AchievableSignatures::signatures)
      .def_readonly("nullspace_dim", &AchievableSignatures::nullspace_dim)
      .def_readonly("nodes_visited", &AchievableSignatures::nodes_visited);
  m.def("signatures", &signatures, py::arg("model"), py::arg("strong") = false,
        py::arg("freqs") = std::vector<double>{}, py::arg("fdtol") = 0.0, py::arg("fdgaintol") = 0.0,
        "Every fault signature achievable by exact decoupling of u and d (fdi/synthesis/achievable_signatures.h).");

  py::class_<ResidualGenerator>(m, "ResidualGenerator",
                                "r = Q [y; u]: an exact residual generator with its internal form and certificates "
                                "(fdi/synthesis/residual_generator.h)")
      .def_readonly("name", &ResidualGenerator::name)
      .def_readonly("Q", &ResidualGenerator::Q, "inputs y then u, outputs the residual")
      .def_readonly("Rf", &ResidualGenerator::Rf, "faults -> r")
      .def_readonly("Rw", &ResidualGenerator::Rw, "noise -> r (empty without w)")
      .def_readonly("signature", &ResidualGenerator::signature)
      .def_readonly("strong_signature", &ResidualGenerator::strong_signature)
      .def_readonly("fault_gain", &ResidualGenerator::fault_gain, "||R_fj||_inf per fault")
      .def_readonly("fault_dc_gain", &ResidualGenerator::fault_dc_gain)
      .def_readonly("decoupling_residual", &ResidualGenerator::decoupling_residual,
                    "certificate: max ||Q G1|| / (||Q|| ||G1||) at test points")
      .def_property_readonly("order", &ResidualGenerator::order);

  py::class_<DesignResult, std::shared_ptr<DesignResult>>(m, "Design", "A design of exact residual generators (fdi-design/1 once written)")
      .def_property_readonly("faults", [](const DesignResult& d) { return d.spec.faults; })
      .def_readonly("generators", &DesignResult::generators)
      .def_readonly("not_designed", &DesignResult::not_designed)
      .def_property_readonly("sample_time", [](const DesignResult& d) { return d.options.ts; },
                             "the export sample time [s] (0: the model's own)")
      .def("json", &DesignResult::json, py::call_guard<py::gil_scoped_release>(),
           "the design file's text (fdi-design/1, the runtime's writer)")
      .def("write", [](const DesignResult& d, const py::object& path) {
        const std::string p = path_of(path);
        py::gil_scoped_release release;
        write_design(d.spec, p, d.options);
      }, py::arg("path"), "writes the design file atomically (fdi::write_design)");
  m.def("design", &design, py::arg("model"), py::arg("faults") = std::vector<std::string>{},
        py::arg("decouple") = std::vector<std::string>{}, py::arg("exclusive") = false,
        py::arg("structure") = Rows{}, py::arg("poles") = std::vector<Complex>{}, py::arg("sdeg") = 0.0,
        py::arg("strong") = false, py::arg("freqs") = std::vector<double>{}, py::arg("fdtol") = 0.0,
        py::arg("fdgaintol") = 0.0, py::arg("ts") = 0.0, py::arg("discretization") = "zoh",
        py::arg("prewarp") = 0.0, py::arg("command") = "");

  py::class_<SelectionResult, std::shared_ptr<SelectionResult>>(
      m, "Selection", "What fdi select computes: candidates, ranking, the selected set and its design")
      .def_readonly("design", &SelectionResult::design, "the selected (tuned) generators as an fdi.Design")
      .def_readonly("faults", &SelectionResult::faults)
      .def_readonly("signatures", &SelectionResult::signatures, "candidate k's signature (0/1 per fault)")
      .def_readonly("gamma", &SelectionResult::gamma, "candidate k's robustness over the box (NaN: not designed)")
      .def_readonly("status", &SelectionResult::status, "candidate k's design status")
      .def_readonly("margin", &SelectionResult::margin, "the ranking's margin per candidate (NaN: none)")
      .def_readonly("ranking", &SelectionResult::ranking, "candidate indices, best first")
      .def_readonly("selected", &SelectionResult::selected, "candidate indices of the selected set (r1, r2, ...)")
      .def_readonly("removed", &SelectionResult::removed, "candidates removed as redundant")
      .def_readonly("isolation", &SelectionResult::isolation, "fault isolation matrix of the selected set")
      .def_readonly("isolability_classes", &SelectionResult::classes, "faults not told apart by the selected set");
  m.def("select", &select_residuals, py::arg("model"), py::arg("output_scale") = std::vector<double>{},
        py::arg("poles") = std::vector<Complex>{}, py::arg("sdeg") = 0.0, py::arg("rank") = "gamma",
        py::arg("threads") = 1, py::arg("seed") = 1u, py::arg("budget") = 300, py::arg("polish") = 60,
        py::arg("grid") = 3, py::arg("tune_budget") = 200, py::arg("ts") = 0.0, py::arg("command") = "");

  py::class_<runtime::Event>(m, "Event", "An event of a run: kind 'detected', 'isolated' or 'cleared', at time [s]")
      .def_readonly("time", &runtime::Event::time)
      .def_readonly("kind", &runtime::Event::kind)
      .def_readonly("faults", &runtime::Event::faults, "'isolated': the fault, or the faults not told apart")
      .def("__eq__", [](const runtime::Event& a, const runtime::Event& b) { return a == b; })
      .def("__repr__", [](const runtime::Event& e) {
        std::string s = "<fdi.Event " + e.kind + " at " + std::to_string(e.time);
        for (const auto& f : e.faults) s += " " + f;
        return s + ">";
      });

  py::class_<ReplayResult>(m, "RunOutput", "The outputs of a run of the runtime over samples (fdi/evaluation/replay.h)")
      .def_readonly("events", &ReplayResult::events)
      .def_readonly("faults", &ReplayResult::faults)
      .def_readonly("rows", &ReplayResult::rows)
      .def_readonly("residual_names", &ReplayResult::residual_names)
      .def_readonly("fhat_names", &ReplayResult::fhat_names)
      .def_readonly("thresholds", &ReplayResult::thresholds)
      .def_readonly("ts", &ReplayResult::ts)
      .def_readonly("log_ts", &ReplayResult::log_ts)
      .def_readonly("resampled", &ReplayResult::resampled)
      .def_readonly("samples", &ReplayResult::samples)
      .def_readonly("missing_samples", &ReplayResult::missing_samples)
      .def_readonly("invalid_samples", &ReplayResult::invalid_samples)
      .def_property_readonly("time", [](const ReplayResult& r) { return r.trace.time; })
      .def_property_readonly("residual", [](const ReplayResult& r) { return r.trace.residual; })
      .def_property_readonly("fhat", [](const ReplayResult& r) { return r.trace.fhat; })
      .def_property_readonly("value", [](const ReplayResult& r) { return r.trace.value; }, "J per decision row")
      .def_property_readonly("bit", [](const ReplayResult& r) { return r.trace.bit; })
      .def_property_readonly("detected", [](const ReplayResult& r) { return r.trace.detected; })
      .def_property_readonly("isolated", [](const ReplayResult& r) { return r.trace.isolated; })
      .def_property_readonly("isolated_set", [](const ReplayResult& r) { return r.trace.isolated_set; })
      .def_property_readonly("indicator", [](const ReplayResult& r) { return r.trace.indicator; })
      .def_property_readonly("flags", [](const ReplayResult& r) { return r.trace.flags; });

  py::class_<StepOutput>(m, "StepOutput", "The outputs of one step of the evaluator")
      .def_readonly("time", &StepOutput::time)
      .def_readonly("flags", &StepOutput::flags, "FDI_FLAG_* bits (fdi_runtime.h)")
      .def_readonly("residual", &StepOutput::residual, "every generator's r, concatenated")
      .def_readonly("fhat", &StepOutput::fhat)
      .def_readonly("value", &StepOutput::value, "J per decision row")
      .def_readonly("bit", &StepOutput::bit, "held bits per row")
      .def_readonly("indicator", &StepOutput::indicator)
      .def_readonly("isolated_set", &StepOutput::isolated_set)
      .def_readonly("detected", &StepOutput::detected)
      .def_readonly("isolated", &StepOutput::isolated)
      .def_readonly("events", &StepOutput::events, "the events of this step");

  py::class_<Runtime>(m, "Runtime",
                      "A design loaded into the runtime (its one parser): the residual generators, observers and "
                      "decision that a target runs.")
      .def(py::init<const py::object&>(), py::arg("design"), "a design file's path, or an fdi.Design")
      .def_property_readonly("signals", &Runtime::signals, "the sample layout: one column per signal, in this order")
      .def_property_readonly("faults", &Runtime::faults)
      .def_property_readonly("sample_time", &Runtime::sample_time)
      .def_property_readonly("has_arr", &Runtime::has_arr)
      .def_property_readonly("source", &Runtime::label)
      .def("run", &Runtime::run, py::arg("samples"), py::arg("time") = py::none(), py::arg("trace") = true,
           "The evaluator over samples (k x len(signals), NaN = missing) at `time` (default k * sample_time).")
      .def("step", &Runtime::step, py::arg("sample"), py::arg("t") = py::none(),
           "One sample (len(signals) values, NaN = missing) at time t (default: the next k * sample_time) through "
           "the evaluator, its state kept between calls (reset() restarts it; run and replay do not touch it).")
      .def("reset", &Runtime::reset)
      .def("replay", &Runtime::replay, py::arg("log"), py::arg("resample") = false, py::arg("trace") = true,
           "A log file (CSV: time, then signals by name) through the evaluator, as `fdi replay`.");
}

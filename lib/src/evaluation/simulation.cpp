#include "fdi/evaluation/simulation.h"

#include <cmath>
#include <cstdio>
#include <functional>

#include "fdi/analysis/discretize.h"
#include "fdi/analysis/simulate.h"
#include "fdi/analysis/standardize.h"
#include "fdi/core/input_error.h"
#include "fdi/core/tolerance.h"
#include "fdi/core/status.h"
#include "fdi/model/model_file.h"
#include "random.h"

namespace fdi {

std::uint64_t run_seed(std::uint64_t seed, std::uint64_t run) { return detail::run_seed(seed, run); }

namespace {

// The measurement noise, drawn sample by sample in the order of the outputs (after the parameter
// draws); 0 where the scenario gives none.
Matrix output_noise(const StateSpace& sys, const Scenario& s, Index n_samples, detail::Random& rng) {
  const Index p_out = sys.num_outputs();
  std::vector<double> sd(static_cast<std::size_t>(p_out), 0.0);
  for (Index i = 0; i < p_out; ++i) {
    const auto it = s.noise.find(sys.outputs()[static_cast<std::size_t>(i)].name);
    if (it != s.noise.end()) sd[static_cast<std::size_t>(i)] = it->second;
  }
  Matrix noise = Matrix::Zero(n_samples, p_out);
  for (Index k = 0; k < n_samples; ++k)
    for (Index i = 0; i < p_out; ++i)
      if (sd[static_cast<std::size_t>(i)] > 0) noise(k, i) = sd[static_cast<std::size_t>(i)] * rng.normal();
  return noise;
}

// The positions of `names` among the system's signals (`all` when names is empty).
std::vector<Index> positions(const std::vector<std::string>& names, std::vector<Index> all,
                             const std::function<Index(std::string_view)>& index_of) {
  if (names.empty()) return all;
  std::vector<Index> v;
  for (const auto& n : names) v.push_back(index_of(n));
  return v;
}

std::string format_time(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", t);
  return b;
}

// The loop closed by the scenario's controller: the plant's ZOH discretization at ts (a
// discrete model as it is; a descriptor one made standard first), stepped sample by sample with
// the controller. In: U with the references in the controlled columns, the noise of every
// output. Out: Y the measured outputs (noise included), U with the controls as applied.
// u_c solves (I + Dc D_mc) u_c = r - Cc xc - Dc (y0 - D_mc r), y0 = C_m x + D_m v + n_m, the
// plant's feedthrough D_mc from the controls to the measured outputs included (an algebraic loop
// when it is not zero; refused when the matrix is singular).
void closed_loop(const StateSpace& sys, const Scenario& s, bool allow_unstable, Matrix& U, const Matrix& noise,
                 const Vector& t, Matrix& Y) {
  const ScenarioController& c = *s.controller;
  const std::string gain_key = c.order() == 0 ? "controller.K" : "controller.Dc";
  StateSpace plant = sys;
  if (sys.is_descriptor()) {
    const Standardized st = standardize(sys);
    if (st.status != Status::solved)
      throw NumericalError("closed loop: the descriptor model cannot be made standard: " + st.message);
    plant = st.system;
  }
  const StateSpace d = plant.is_discrete() ? plant : c2d(plant, s.ts);
  std::vector<Index> all_outputs(static_cast<std::size_t>(d.num_outputs()));
  for (Index i = 0; i < d.num_outputs(); ++i) all_outputs[static_cast<std::size_t>(i)] = i;
  const std::vector<Index> meas =
      positions(c.measured, all_outputs, [&](std::string_view n) { return d.output_index(n); });
  const std::vector<Index> ctrl =
      positions(c.controls, d.input_indices("u"), [&](std::string_view n) { return d.input_index(n); });
  const Index n = d.order(), nk = c.order(), nc = static_cast<Index>(ctrl.size());
  const Matrix Cm = d.C()(meas, Eigen::all), Dm = d.D()(meas, Eigen::all);
  const Matrix Bu = d.B()(Eigen::all, ctrl), Dmc = Dm(Eigen::all, ctrl);

  const Matrix M = Matrix::Identity(nc, nc) + c.Dc * Dmc;
  const Eigen::PartialPivLU<Matrix> lu(M);
  // Singular: a reciprocal condition number below the rank rule of tolerance.h (scale 1: rcond is
  // relative already).
  if (nc > 0 && !(lu.rcond() > tol::rank(nc, nc, 1.0)))
    throw InputError(s.file, gain_key,
                     "the loop is not well posed: I + Dc D (D the plant's feedthrough from the controls to the measured "
                     "outputs) is singular");

  // Closed-loop state matrix of [x; xc] (inputs 0), for the stability check.
  Matrix Aol = Matrix::Zero(n + nk, n + nk), Bol(n + nk, nc), Gol(nc, n + nk);
  Aol.topLeftCorner(n, n) = d.A();
  Aol.bottomLeftCorner(nk, n) = c.Bc * Cm;
  Aol.bottomRightCorner(nk, nk) = c.Ac;
  Bol << Bu, c.Bc * Dmc;
  Gol << c.Dc * Cm, c.Cc;
  const Matrix Acl = Aol - Bol * lu.solve(Gol);
  const double rho = Acl.size() ? Acl.eigenvalues().cwiseAbs().maxCoeff() : 0.0;
  if (!(rho < 1.0) && !c.allow_unstable && !allow_unstable)
    throw InputError(s.file, "controller",
                     "the closed loop is unstable (spectral radius " + format_time(rho) + " >= 1 at ts = " +
                         format_time(s.ts) + "); allow_unstable = true (or --allow-unstable) simulates it anyway");

  Vector x = Vector::Zero(n), xc = Vector::Zero(nk);
  Y.resize(U.rows(), d.num_outputs());
  for (Index k = 0; k < U.rows(); ++k) {
    Vector v = U.row(k).transpose();
    const Vector r = v(ctrl);
    const Vector y0 = Cm * x + Dm * v + noise.row(k)(meas).transpose();
    const Vector uc = lu.solve(r - c.Cc * xc - c.Dc * (y0 - Dmc * r));
    v(ctrl) = uc;
    const Vector y = d.C() * x + d.D() * v + noise.row(k).transpose();
    if (!y.allFinite() || !uc.allFinite())
      throw NumericalError("closed loop: the simulation overflowed at t = " + format_time(t(k)) +
                           " (an unstable closed loop, allow_unstable = true)");
    Y.row(k) = y.transpose();
    U.row(k) = v.transpose();
    xc = c.Ac * xc + c.Bc * y(meas);
    x = d.A() * x + d.B() * v;
  }
}

}  // namespace

ScenarioRun simulate_scenario(const Model& model, const Scenario& s, const ScenarioRunOptions& opt) {
  check_scenario(s, model);
  ScenarioRun run;
  run.seed = opt.seed.value_or(s.seed);
  detail::Random rng(run.seed);

  const ParameterSet& ps = model.parameters();
  const Index nu = static_cast<Index>(ps.num_uncertain());
  Vector p = ps.nominal();
  switch (opt.parameters.value_or(s.parameters)) {
    case ParameterChoice::nominal: break;
    case ParameterChoice::random:
      for (Index i = 0; i < nu; ++i) p(i) = rng.uniform(ps.lower()(i), ps.upper()(i));
      break;
    case ParameterChoice::table:
      for (Index i = 0; i < nu; ++i) {
        const auto it = s.parameter_values.find(ps.uncertain_names()[static_cast<std::size_t>(i)]);
        if (it != s.parameter_values.end()) p(i) = it->second;
      }
      break;
  }
  run.parameters = p;
  const StateSpace sys = model.evaluate(p);

  const std::size_t N = s.samples();
  const Index n_samples = static_cast<Index>(N);
  Vector t(n_samples);
  for (Index k = 0; k < n_samples; ++k) t(k) = s.time(static_cast<std::size_t>(k));

  // The input samples, column by column of the model's inputs (u, d, w, f).
  const Index m = sys.num_inputs();
  Matrix U = Matrix::Zero(n_samples, m);
  for (Index j = 0; j < m; ++j) {
    const Signal& in = sys.inputs()[static_cast<std::size_t>(j)];
    if (in.group == "f") {
      if (!opt.faults) continue;
      for (const auto& f : s.faults)
        if (f.name == in.name)
          for (Index k = 0; k < n_samples; ++k) U(k, j) += f.at(t(k));
    } else if (const ScenarioSignal* sig = s.input(in.name)) {
      for (Index k = 0; k < n_samples; ++k) U(k, j) = sig->at(t(k));
    }
  }
  // Process noise on the w inputs named in [noise]: white Gaussian, held over each sample (ZOH),
  // drawn after the parameters and before the output noise, sample by sample in the order of the
  // w inputs (nothing is drawn when no w input has noise: such logs are as before).
  if (opt.noise) {
    std::vector<std::pair<Index, double>> wsd;
    for (Index j : sys.input_indices("w")) {
      const auto it = s.noise.find(sys.inputs()[static_cast<std::size_t>(j)].name);
      if (it != s.noise.end() && it->second > 0) wsd.emplace_back(j, it->second);
    }
    for (Index k = 0; k < n_samples && !wsd.empty(); ++k)
      for (const auto& [j, sd] : wsd) U(k, j) += sd * rng.normal();
  }
  for (Index j = 0; j < m; ++j)
    for (Index k = 0; k < n_samples; ++k)
      if (!std::isfinite(U(k, j)))
        throw NumericalError("simulate: input \"" + sys.inputs()[static_cast<std::size_t>(j)].name +
                             "\" is not finite at t = " + std::to_string(t(k)));

  const Index p_out = sys.num_outputs();
  const Matrix noise = opt.noise ? output_noise(sys, s, n_samples, rng) : Matrix::Zero(n_samples, p_out);
  Matrix Y;
  if (s.controller) {
    closed_loop(sys, s, opt.allow_unstable, U, noise, t, Y);
  } else {
    Y = simulate(sys, U, t).y;
    for (Index k = 0; k < n_samples; ++k)  // noise on the measured outputs
      for (Index i = 0; i < p_out; ++i)
        if (noise(k, i) != 0) Y(k, i) += noise(k, i);
  }

  const std::vector<Index> u_idx = sys.input_indices("u");
  Log& log = run.log;
  log.file = s.file;
  log.names = sys.output_names();
  for (Index j : u_idx) log.names.push_back(sys.inputs()[static_cast<std::size_t>(j)].name);
  log.time = t;
  log.values.resize(n_samples, p_out + static_cast<Index>(u_idx.size()));
  log.values.leftCols(p_out) = Y;
  for (std::size_t c = 0; c < u_idx.size(); ++c) log.values.col(p_out + static_cast<Index>(c)) = U.col(u_idx[c]);
  return run;
}

}  // namespace fdi

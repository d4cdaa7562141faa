#include "fdi/synthesis/residual_generator.h"

#include <algorithm>
#include <stdexcept>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/synthesis/structure_matrix.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/standardize.h"
#include "fdi/core/lapack.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/interconnect.h"

namespace fdi {

FaultPlant fault_plant(const StateSpace& plant0) {
  if (plant0.num_outputs() == 0) throw std::invalid_argument("fault_plant: the plant has no outputs");
  FaultPlant fp;
  // Proper descriptor plants are standardized (the reductions downstream need an invertible E).
  const Standardized st = standardize(plant0);
  fp.plant = usable(st.status) ? st.system : plant0;
  fp.nu = static_cast<Index>(fp.plant.input_indices("u").size());
  fp.nd = static_cast<Index>(fp.plant.input_indices("d").size());
  fp.nw = static_cast<Index>(fp.plant.input_indices("w").size());
  fp.nf = static_cast<Index>(fp.plant.input_indices("f").size());
  fp.ny = fp.plant.num_outputs();
  for (Index j : fp.plant.input_indices("f")) fp.faults.push_back(fp.plant.inputs()[static_cast<std::size_t>(j)].name);
  for (const auto& s : fp.plant.outputs()) fp.reads.push_back(s.name);
  for (Index j : fp.plant.input_indices("u")) fp.reads.push_back(fp.plant.inputs()[static_cast<std::size_t>(j)].name);
  return fp;
}

StateSpace plant_to_reads(const FaultPlant& fp, const std::vector<Index>& cols) {
  const StateSpace& P = fp.plant;
  const std::vector<Index> ucols = P.input_indices("u");
  const Index n = P.order(), m = static_cast<Index>(cols.size()), ny = fp.ny, nu = fp.nu;
  Matrix B(n, m), C = Matrix::Zero(ny + nu, n), D = Matrix::Zero(ny + nu, m);
  C.topRows(ny) = P.C();
  Signals in;
  for (Index k = 0; k < m; ++k) {
    const Index j = cols[static_cast<std::size_t>(k)];
    B.col(k) = P.B().col(j);
    D.block(0, k, ny, 1) = P.D().col(j);
    for (Index a = 0; a < nu; ++a)
      if (ucols[static_cast<std::size_t>(a)] == j) D(ny + a, k) = 1.0;
    in.push_back(P.inputs()[static_cast<std::size_t>(j)]);
  }
  StateSpace g = P.is_descriptor() ? StateSpace(P.A(), P.E(), B, C, D, P.ts()) : StateSpace(P.A(), B, C, D, P.ts());
  g.set_states(P.states());
  g.set_inputs(std::move(in));
  Signals out = P.outputs();
  for (Index j : ucols) {
    Signal s = P.inputs()[static_cast<std::size_t>(j)];
    out.push_back(s);
  }
  g.set_outputs(std::move(out));
  return g;
}

std::vector<Index> fault_columns(const FaultPlant& fp, const std::vector<std::string>& names) {
  std::vector<Index> c;
  for (const auto& n : names) {
    const Index j = fp.plant.input_index(n);
    if (j < 0 || fp.plant.inputs()[static_cast<std::size_t>(j)].group != "f")
      throw std::invalid_argument("unknown fault '" + n + "'");
    c.push_back(j);
  }
  return c;
}

std::vector<std::string> detected_faults(const FaultPlant& fp, const std::vector<std::string>& detect,
                                         const std::vector<std::string>& decouple) {
  auto decoupled = [&](const std::string& f) { return std::find(decouple.begin(), decouple.end(), f) != decouple.end(); };
  std::vector<std::string> d = detect;
  if (d.empty())
    for (const auto& f : fp.faults)
      if (!decoupled(f)) d.push_back(f);
  for (const auto& f : d)
    if (decoupled(f)) throw std::invalid_argument("fault '" + f + "' is both detected and decoupled");
  return d;
}

std::vector<Index> decoupled_columns(const FaultPlant& fp, const std::vector<std::string>& decouple) {
  std::vector<Index> dec = fp.plant.input_indices("u");
  for (Index j : fp.plant.input_indices("d")) dec.push_back(j);
  for (Index j : fault_columns(fp, decouple)) dec.push_back(j);
  return dec;
}

void internal_form(const FaultPlant& fp, ResidualGenerator& rg, double tol) {
  StaircaseOptions so;
  so.tol = tol;
  const std::vector<Index> f = fp.plant.input_indices("f"), w = fp.plant.input_indices("w");
  if (!f.empty()) rg.Rf = minimal_realization(series(plant_to_reads(fp, f), rg.Q), so).system;
  if (!w.empty()) rg.Rw = minimal_realization(series(plant_to_reads(fp, w), rg.Q), so).system;
}

namespace {

// The test points of decoupling_residual (off the imaginary axis / unit circle).
std::vector<Complex> test_points(bool discrete) {
  const double base = discrete ? 0.5 : 1.0;
  const Complex pts[] = {Complex(0.37 * base, 1.3 * base), Complex(-0.21 * base, 2.9 * base),
                         Complex(1.7 * base, 0.45 * base), Complex(0.05, 7.1)};
  std::vector<Complex> out;
  for (const Complex& s0 : pts) out.push_back(discrete ? std::exp(s0 * 0.3) : s0);
  return out;
}

}  // namespace

ExactInternalForm::ExactInternalForm(const FaultPlant& fp, const std::vector<Index>& cols)
    : G_(plant_to_reads(fp, cols)) {
  if (G_.is_descriptor() || G_.order() == 0) return;
  ok_ = lapack::real_schur(G_.A(), T_, U_);
  if (!ok_) return;
  points_ = test_points(G_.is_discrete());
  const FrequencyResponse fg(G_);
  for (const Complex& s : points_) G_at_.push_back(fg.at(s));
}

std::optional<StateSpace> ExactInternalForm::of(const StateSpace& Q) const {
  if (!ok_ || Q.is_descriptor() || Q.num_inputs() != G_.num_outputs()) return std::nullopt;
  const Index k = Q.order();
  const Matrix Dn = Q.D() * G_.D();
  Matrix Bn = Matrix::Zero(k, G_.num_inputs());
  if (k > 0) {
    Matrix Tq, Uq;
    if (!lapack::real_schur(Q.A(), Tq, Uq)) return std::nullopt;
    // Tq Y - Y T = -Uq' B_Q C_r U, X = Uq Y U'.
    Matrix Y = -(Uq.transpose() * Q.B()) * (G_.C() * U_);
    double scale = 1.0;
    if (!lapack::sylvester_quasi_triangular('N', 'N', -1, Tq, T_, Y, scale) || !(scale > 0)) return std::nullopt;
    const Matrix X = Uq * (Y / scale) * U_.transpose();
    Bn = Q.B() * G_.D() - X * G_.B();
  }
  StateSpace R(Q.A(), Bn, Q.C(), Dn, Q.ts());
  // The certificate: R = Q G at the test points, relative.
  const FrequencyResponse fq(Q), fr(R);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const CMatrix q = fq.at(points_[i]), r = fr.at(points_[i]);
    if (!q.allFinite() || !r.allFinite() || !G_at_[i].allFinite()) return std::nullopt;
    // Relative to R itself (a small R hides a large relative error behind ||Q|| ||G||), with a
    // floor at the rounding level of the product Q G.
    const CMatrix qg = q * G_at_[i];
    const double floor = 1e3 * tol::eps * q.norm() * G_at_[i].norm();
    if ((r - qg).norm() > std::max(kCheck * qg.norm(), floor)) return std::nullopt;
  }
  R.set_inputs(G_.inputs());
  R.set_outputs(Q.outputs());
  return R;
}

StateSpace unit_rows(const StateSpace& s) {
  HinfOptions ho;
  ho.allow_unstable = true;
  Vector w(s.num_outputs());
  std::vector<Index> in(static_cast<std::size_t>(s.num_inputs()));
  for (Index j = 0; j < s.num_inputs(); ++j) in[static_cast<std::size_t>(j)] = j;
  for (Index i = 0; i < s.num_outputs(); ++i) {
    const double h = hinf_norm(s.subsystem({i}, in), ho).value;
    w(i) = h > 0 && std::isfinite(h) ? 1.0 / h : 1.0;
  }
  return s.with_matrices(s.A(), s.E(), s.B(), w.asDiagonal() * s.C(), w.asDiagonal() * s.D());
}

double decoupling_residual(const StateSpace& Q, const StateSpace& G) {
  const FrequencyResponse fq(Q), fg(G);
  const double base = Q.is_discrete() ? 0.5 : 1.0;
  const Complex pts[] = {Complex(0.37 * base, 1.3 * base), Complex(-0.21 * base, 2.9 * base),
                         Complex(1.7 * base, 0.45 * base), Complex(0.05, 7.1)};
  double worst = 0;
  for (const Complex& s0 : pts) {
    const Complex s = Q.is_discrete() ? std::exp(s0 * 0.3) : s0;  // off the unit circle too
    const CMatrix q = fq.at(s), g = fg.at(s);
    const double d = q.norm() * g.norm();
    if (d > 0 && q.allFinite() && g.allFinite()) worst = std::max(worst, (q * g).norm() / d);
  }
  return worst;
}

void certify_generator(const FaultPlant& fp, ResidualGenerator& rg, const std::vector<Index>& known) {
  internal_form(fp, rg);
  if (fp.nf > 0) {
    const FaultStructure fs = fault_structure(rg.Rf, rg.Q, plant_to_reads(fp, fp.plant.input_indices("f")));
    rg.signature = fs.weak;
    rg.strong_signature = fs.strong;
    rg.fault_gain = column_norms(rg.Rf);
  }
  rg.decoupling_residual = decoupling_residual(rg.Q, plant_to_reads(fp, known));
}

}  // namespace fdi

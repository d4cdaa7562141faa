#include "fdi/synthesis/structure_matrix.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/hinf_norm.h"
#include "fdi/core/tolerance.h"

namespace fdi {

std::vector<double> column_norms(const StateSpace& G) {
  std::vector<double> out;
  HinfOptions ho;
  ho.allow_unstable = true;
  ho.rel_tol = 1e-8;  // a structure test needs a few digits, not twelve
  std::vector<Index> all(static_cast<std::size_t>(G.num_outputs()));
  for (Index i = 0; i < G.num_outputs(); ++i) all[static_cast<std::size_t>(i)] = i;
  for (Index j = 0; j < G.num_inputs(); ++j) out.push_back(hinf_norm(G.subsystem(all, {j}), ho).value);
  return out;
}

namespace {

// The weak and strong structure from the relative size rel_j of each column (weak: rel_j >
// FDtol) and the column's own shape (strong: gain at the test frequencies over its peak).
FaultStructure structure_from(const StateSpace& R, const std::vector<double>& rel, const StructureOptions& opt) {
  const Index m = R.num_inputs();
  const double ft = opt.fd_tol > 0 ? opt.fd_tol : tol::fd_weak;
  const double gt = opt.fd_gain_tol > 0 ? opt.fd_gain_tol : tol::fd_gain;
  const std::vector<double> freqs = opt.freqs.empty() ? std::vector<double>{0.0} : opt.freqs;
  FaultStructure s;
  const std::vector<double> g = column_norms(R);
  const FrequencyResponse fr(R);
  std::vector<CMatrix> at;
  for (double w : freqs) at.push_back(fr.at_frequency(w));
  for (Index j = 0; j < m; ++j) {
    // Strong: relative to the column's own peak gain (dimensionless, independent of the units
    // of the outputs and faults; the weak test decides whether the column is zero).
    const double peak = g[static_cast<std::size_t>(j)];
    double sg = std::numeric_limits<double>::infinity();
    for (const CMatrix& G : at) sg = std::min(sg, peak > 0 ? G.col(j).norm() / peak : 0.0);
    if (!std::isfinite(sg)) sg = 1.0;  // a pole at a test frequency: the gain is unbounded there
    const double r = rel[static_cast<std::size_t>(j)];
    s.gain.push_back(r);
    s.strong_gain.push_back(sg);
    const int w = r > ft ? 1 : 0;
    s.weak.push_back(w);
    s.strong.push_back(w && sg >= gt ? 1 : 0);
  }
  s.peak = g;
  return s;
}

// The frequency grid of the pointwise test: DC, 161 points log-spaced over eight decades around
// the systems' largest eigenvalue modulus (continuous), or 161 points over [0, pi/ts] (discrete).
std::vector<double> test_grid(const StateSpace& a, const StateSpace& b) {
  std::vector<double> w{0.0};
  if (a.is_discrete()) {
    const double top = 3.141592653589793 / a.ts();
    for (int k = 1; k <= 160; ++k) w.push_back(top * k / 160.0);
    return w;
  }
  double rho = 1.0;
  for (const StateSpace* s : {&a, &b})
    if (s->order() > 0) rho = std::max(rho, s->A().cwiseAbs().rowwise().sum().maxCoeff() /
                                                 std::max(1.0, s->E().cwiseAbs().rowwise().sum().maxCoeff()));
  for (int k = 0; k <= 160; ++k) w.push_back(rho * std::pow(10.0, -4.0 + 8.0 * k / 160.0));
  return w;
}

}  // namespace

FaultStructure fault_structure(const StateSpace& R, const std::vector<double>& scale,
                               const StructureOptions& opt) {
  const Index m = R.num_inputs();
  if (static_cast<Index>(scale.size()) != m)
    throw std::invalid_argument("fault_structure: one scale per column of R");
  const std::vector<double> g = column_norms(R);
  std::vector<double> rel;
  for (Index j = 0; j < m; ++j) {
    const double sc = scale[static_cast<std::size_t>(j)] > 0 ? scale[static_cast<std::size_t>(j)] : 1.0;
    rel.push_back(g[static_cast<std::size_t>(j)] / sc);
  }
  return structure_from(R, rel, opt);
}

std::vector<double> pointwise_fault_gains(const StateSpace& R, const StateSpace& Q, const StateSpace& Gf) {
  return pointwise_fault_gains(R, Q, FrequencyResponse(Gf));
}

std::vector<double> pointwise_fault_gains(const StateSpace& R, const StateSpace& Q, const FrequencyResponse& fg) {
  const Index m = R.num_inputs();
  const StateSpace& Gf = fg.system();
  if (Gf.num_inputs() != m || Q.num_inputs() != Gf.num_outputs() || R.num_outputs() != Q.num_outputs())
    throw std::invalid_argument("pointwise_fault_gains: R must be Q Gf");
  const FrequencyResponse fr(R), fq(Q);
  std::vector<double> rel(static_cast<std::size_t>(m), 0.0);
  for (double w : test_grid(R, Q)) {
    const CMatrix Rw = fr.at_frequency(w), Gw = fg.at_frequency(w);
    const double qn = sigma_max(fq.at_frequency(w));
    if (!(qn > 0) || !std::isfinite(qn)) continue;
    for (Index j = 0; j < m; ++j) {
      const double gn = Gw.col(j).norm(), rn = Rw.col(j).norm();
      if (!(gn > 0) || !std::isfinite(gn) || !std::isfinite(rn)) continue;
      rel[static_cast<std::size_t>(j)] = std::max(rel[static_cast<std::size_t>(j)], rn / (qn * gn));
    }
  }
  return rel;
}

FaultStructure fault_structure(const StateSpace& R, const StateSpace& Q, const StateSpace& Gf,
                               const StructureOptions& opt) {
  return structure_from(R, pointwise_fault_gains(R, Q, Gf), opt);
}

FaultStructure fault_structure(const StateSpace& R, const StateSpace& Q, const FrequencyResponse& Gf,
                               const StructureOptions& opt) {
  return structure_from(R, pointwise_fault_gains(R, Q, Gf), opt);
}

}  // namespace fdi

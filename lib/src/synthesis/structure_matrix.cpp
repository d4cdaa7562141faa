#include "fdi/synthesis/structure_matrix.h"

#include <algorithm>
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

FaultStructure fault_structure(const StateSpace& R, const std::vector<double>& scale,
                               const StructureOptions& opt) {
  const Index m = R.num_inputs();
  if (static_cast<Index>(scale.size()) != m)
    throw std::invalid_argument("fault_structure: one scale per column of R");
  const double ft = opt.fd_tol > 0 ? opt.fd_tol : tol::fd_weak;
  const double gt = opt.fd_gain_tol > 0 ? opt.fd_gain_tol : tol::fd_gain;
  const std::vector<double> freqs = opt.freqs.empty() ? std::vector<double>{0.0} : opt.freqs;
  FaultStructure s;
  const std::vector<double> g = column_norms(R);
  const FrequencyResponse fr(R);
  std::vector<CMatrix> at;
  for (double w : freqs) at.push_back(fr.at_frequency(w));
  for (Index j = 0; j < m; ++j) {
    const double sc = scale[static_cast<std::size_t>(j)] > 0 ? scale[static_cast<std::size_t>(j)] : 1.0;
    const double rel = g[static_cast<std::size_t>(j)] / sc;
    // Strong: relative to the column's own peak gain (dimensionless, independent of the units
    // of the outputs and faults; the weak test above decides whether the column is zero).
    const double peak = g[static_cast<std::size_t>(j)];
    double sg = std::numeric_limits<double>::infinity();
    for (const CMatrix& G : at) sg = std::min(sg, peak > 0 ? G.col(j).norm() / peak : 0.0);
    if (!std::isfinite(sg)) sg = 1.0;  // a pole at a test frequency: the gain is unbounded there
    s.gain.push_back(rel);
    s.strong_gain.push_back(sg);
    const int w = rel > ft ? 1 : 0;
    s.weak.push_back(w);
    s.strong.push_back(w && sg >= gt ? 1 : 0);
  }
  return s;
}

}  // namespace fdi

#include "fdi/synthesis/fault_normalisation.h"

#include <cmath>
#include <stdexcept>

#include "fdi/analysis/hinf_norm.h"

namespace fdi {

FaultNormalisation normalise_faults(const StateSpace& plant, const std::vector<double>& ny,
                                    NormalisationNorm norm) {
  const Index p = plant.num_outputs();
  if (static_cast<Index>(ny.size()) != p)
    throw std::invalid_argument("normalise_faults: one output scale per output");
  for (double v : ny)
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument("normalise_faults: output scales must be positive");
  FaultNormalisation r;
  Matrix B = plant.B(), D = plant.D();
  const Vector inv = Eigen::Map<const Vector>(ny.data(), p).cwiseInverse();
  HinfOptions ho;
  ho.allow_unstable = true;
  for (Index j : plant.input_indices("f")) {
    StateSpace g = plant.subsystem([&] {
      std::vector<Index> all(static_cast<std::size_t>(p));
      for (Index i = 0; i < p; ++i) all[static_cast<std::size_t>(i)] = i;
      return all;
    }(), {j});
    g = g.with_matrices(g.A(), g.E(), g.B(), inv.asDiagonal() * g.C(), inv.asDiagonal() * g.D());
    double size = 0;
    if (norm == NormalisationNorm::euclidean) {
      size = hinf_norm(g, ho).value;
    } else {
      for (Index k = 0; k < p; ++k) size = std::max(size, hinf_norm(g.subsystem({k}, {0}), ho).value);
    }
    const double fmin = size > 0 && std::isfinite(size) ? 1.0 / size : 1.0;
    r.f_min.push_back(fmin);
    B.col(j) *= fmin;
    D.col(j) *= fmin;
  }
  r.scaled = plant.with_matrices(plant.A(), plant.E(), B, plant.C(), D);
  return r;
}

}  // namespace fdi

#include "fdi/selection/dc_blindness.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fdi/core/tolerance.h"

namespace fdi {

std::vector<Index> dc_blind_faults(const std::vector<int>& signature, const std::vector<double>& fault_dc_gain,
                                   const std::vector<double>& fault_hinf_gain, double tol) {
  if (fault_dc_gain.size() != signature.size() || fault_hinf_gain.size() != signature.size())
    throw std::invalid_argument("dc_blind_faults: " + std::to_string(fault_dc_gain.size()) + " DC and " +
                                std::to_string(fault_hinf_gain.size()) + " H-inf gains for " +
                                std::to_string(signature.size()) + " signature entries");
  const double t = tol::resolve(tol, tol::dc_blind);
  std::vector<Index> r;
  for (std::size_t j = 0; j < signature.size(); ++j) {
    const double dc = std::abs(fault_dc_gain[j]), peak = std::abs(fault_hinf_gain[j]);
    if (signature[j] != 0 && !std::isnan(dc) && std::isfinite(peak) && dc <= t * peak) r.push_back(static_cast<Index>(j));
  }
  return r;
}

}  // namespace fdi

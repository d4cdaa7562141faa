#include "fdi/selection/detection_margin.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fdi {

DetectionMargin detection_margin(const std::vector<double>& fault_dc_gain, const std::vector<int>& signature,
                                 double gamma, bool exact) {
  if (fault_dc_gain.size() != signature.size())
    throw std::invalid_argument("detection_margin: " + std::to_string(fault_dc_gain.size()) + " fault gains for " +
                                std::to_string(signature.size()) + " signature entries");
  if (!(gamma >= 0.0)) throw std::invalid_argument("detection_margin: gamma must be >= 0");
  const double inf = std::numeric_limits<double>::infinity();
  DetectionMargin m;
  m.per_fault.assign(signature.size(), 0.0);
  m.weakest = inf;
  for (std::size_t j = 0; j < signature.size(); ++j) {
    if (!signature[j]) continue;
    const double g = std::abs(fault_dc_gain[j]);
    const double mu = exact || gamma == 0.0 ? (g > 0.0 ? inf : 0.0) : g / gamma;
    m.per_fault[j] = mu;
    if (m.weakest_fault < 0 || mu < m.weakest) {
      m.weakest = mu;
      m.weakest_fault = static_cast<Index>(j);
    }
  }
  if (m.weakest_fault < 0) m.weakest = 0.0;
  return m;
}

}  // namespace fdi

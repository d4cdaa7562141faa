// One step of the runtime's state-variable filter (estimator.h, StateVariableFilterDesc): the
// filter w^n/(s+w)^n discretised for a triangle hold, x[k+1] = Phi x[k] + G1 u[k] + G2 (u[k+1] - u[k]),
// in the same operation order as the engine's fdi::estimation::StateVariableFilter. Internal,
// shared by the estimator (estimator.cpp) and the ARR unit (arr_unit.cpp).
#pragma once

#include <cstddef>

#include "fdi/runtime/estimator.h"

namespace fdi::runtime::detail {

// x, tmp: n = f.order values each. The first step after a reset (started == false) starts the
// filter at u as if u had been constant forever.
inline void svf_step(const StateVariableFilterDesc& f, double* x, double* tmp, double& u_prev, bool& started,
                     double u) noexcept {
  const std::size_t n = static_cast<std::size_t>(f.order > 0 ? f.order : 0);
  if (!started) {
    for (std::size_t i = 0; i < n; ++i) x[i] = 0.0;
    if (n > 0) x[0] = u;
    started = true;
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < n; ++j) sum += f.Phi[i * n + j] * x[j];
      tmp[i] = sum;
    }
    for (std::size_t i = 0; i < n; ++i) x[i] = tmp[i] + f.G1[i] * u_prev + f.G2[i] * (u - u_prev);
  }
  u_prev = u;
}

// The n-th derivative channel: top . x + gain u.
inline double svf_top(const StateVariableFilterDesc& f, const double* x, double u) noexcept {
  const std::size_t n = static_cast<std::size_t>(f.order > 0 ? f.order : 0);
  double top = 0.0;
  for (std::size_t i = 0; i < n; ++i) top += f.top[i] * x[i];
  return top + f.gain * u;
}

}  // namespace fdi::runtime::detail

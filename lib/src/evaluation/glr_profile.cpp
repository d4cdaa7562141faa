#include "fdi/evaluation/glr_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fdi/analysis/discretize.h"
#include "fdi/analysis/simulate.h"
#include "fdi/analysis/standardize.h"
#include "fdi/core/status.h"
#include "fdi/core/tolerance.h"
#include "fdi/runtime/design.h"

namespace fdi {

const char* to_string(FaultShape shape) { return shape == FaultShape::ramp ? "ramp" : "step"; }

namespace {

// The sample times of two discrete systems agree: the runtime's rule for a unit's ts against the
// design's (validate(), lib/runtime/src/sample_time.h).
constexpr double kSampleTimeRelTol = 1e-9;
bool same_ts(double a, double b) { return std::fabs(a - b) <= kSampleTimeRelTol * std::max(std::fabs(a), std::fabs(b)); }

// The generator's inputs under the fault: the plant's outputs by name, the controls (and anything
// else) 0; window x generator inputs.
Matrix glr_generator_inputs(const StateSpace& generator, const StateSpace& plant, std::string_view fault,
                            FaultShape shape, std::size_t window, double ts) {
  if (window < 1 || window > runtime::kMaxEvaluationWindow)
    throw std::invalid_argument("glr_fault_profile: window must be 1 .. " + std::to_string(runtime::kMaxEvaluationWindow) +
                                " samples");
  if (!(ts > 0) || !std::isfinite(ts)) throw std::invalid_argument("glr_fault_profile: ts must be > 0");
  if (!generator.is_discrete() || !same_ts(generator.ts(), ts))
    throw std::invalid_argument("glr_fault_profile: generator must be discrete at ts");
  Index column = -1;
  for (Index j : plant.input_indices("f"))
    if (plant.inputs()[static_cast<std::size_t>(j)].name == fault) column = j;
  if (column < 0) throw std::invalid_argument("glr_fault_profile: fault \"" + std::string(fault) + "\" is not an input of group f of the plant");
  if (plant.is_discrete() && !same_ts(plant.ts(), ts))
    throw std::invalid_argument("glr_fault_profile: plant is discrete at another sample time than ts");
  StateSpace p = plant;
  if (p.is_descriptor()) {
    const Standardized st = standardize(p);
    if (st.status != Status::solved) throw NumericalError("glr_fault_profile: the descriptor plant cannot be made standard: " + st.message);
    p = st.system;
  }
  const StateSpace d = p.is_discrete() ? p : c2d(p, ts);
  const auto N = static_cast<Index>(window);
  // The fault's samples, held over each sample; the other inputs 0.
  Matrix U = Matrix::Zero(N, d.num_inputs());
  for (Index k = 0; k < N; ++k) U(k, column) = shape == FaultShape::ramp ? static_cast<double>(k) * ts : 1.0;
  const Matrix Y = simulate(d, U).y;
  Matrix V = Matrix::Zero(N, generator.num_inputs());
  for (Index j = 0; j < generator.num_inputs(); ++j) {
    const std::string& name = generator.inputs()[static_cast<std::size_t>(j)].name;
    for (Index i = 0; i < d.num_outputs(); ++i)
      if (d.outputs()[static_cast<std::size_t>(i)].name == name) V.col(j) = Y.col(i);
  }
  return V;
}

}  // namespace

Matrix glr_fault_profile(const StateSpace& generator, const StateSpace& plant, std::string_view fault,
                         FaultShape shape, std::size_t window, double ts) {
  return simulate(generator, glr_generator_inputs(generator, plant, fault, shape, window, ts)).y;
}

double glr_fault_profile_scale(const StateSpace& generator, const StateSpace& plant, std::string_view fault,
                               FaultShape shape, std::size_t window, double ts) {
  const Matrix V = glr_generator_inputs(generator, plant, fault, shape, window, ts);
  Matrix sum = Matrix::Zero(V.rows(), generator.num_outputs());
  for (Index j = 0; j < V.cols(); ++j) {
    if (V.col(j).isZero(0)) continue;
    Matrix Vj = Matrix::Zero(V.rows(), V.cols());
    Vj.col(j) = V.col(j);
    sum += simulate(generator, Vj).y.cwiseAbs();
  }
  return sum.size() == 0 ? 0.0 : sum.maxCoeff();
}

bool fault_profile_is_zero(const Matrix& profile, double scale) {
  return profile.size() == 0 || profile.cwiseAbs().maxCoeff() <= tol::fd_weak * scale;
}

}  // namespace fdi

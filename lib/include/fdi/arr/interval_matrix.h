// The matrices of a model file enclosed over a box of its uncertain parameters: every parameter
// (known: a point; uncertain: its interval; derived: the interval evaluation of its expression,
// in evaluation order) and every matrix entry by Expression::evaluate_interval (expression.h:
// outward rounding, so the enclosure holds for the exact values at every point of the box).
// Used by the sound bounds of ARRs whose coefficients are not multi-affine (interval_bound.h).
#pragma once

#include <vector>

#include "fdi/core/types.h"
#include "fdi/model/expression.h"
#include "fdi/model/model_file.h"

namespace fdi::arr {

// A dense row-major matrix of intervals (the few operations the ARR stack needs).
class IntervalMatrix {
 public:
  Index rows() const { return rows_; }
  Index cols() const { return cols_; }
  void setZero(Index rows, Index cols);  // every entry [0, 0]
  Interval& operator()(Index i, Index j) { return v_[static_cast<std::size_t>(i * cols_ + j)]; }
  const Interval& operator()(Index i, Index j) const { return v_[static_cast<std::size_t>(i * cols_ + j)]; }

 private:
  Index rows_ = 0, cols_ = 0;
  std::vector<Interval> v_;
};

// As ModelMatrices: B = [Bu Bd Bw Bf], D = [Du Dd Dw Df], E the identity when not given.
struct IntervalModelMatrices {
  std::vector<Interval> parameters;  // all parameters (ParameterSet order)
  IntervalMatrix A, E, B, C, D;
};

// box[k]: the interval of the k-th uncertain parameter (uncertain_names() order). An entry
// that is not enclosed (a point of the box outside its domain) is an invalid Interval, one that
// is unbounded has infinite ends: the caller checks. Throws std::invalid_argument for a box of
// the wrong size.
void evaluate_interval(const Model& model, const std::vector<Interval>& box, IntervalModelMatrices& out);

}  // namespace fdi::arr

#include "fdi/arr/interval_matrix.h"

#include <stdexcept>

namespace fdi::arr {

void IntervalMatrix::setZero(Index rows, Index cols) {
  rows_ = rows;
  cols_ = cols;
  v_.assign(static_cast<std::size_t>(rows * cols), Interval(0.0));
}

namespace {

// Blocks side by side (rows of the first; the model gives them equal row counts).
void concat(const Model& m, std::initializer_list<const char*> names, const std::vector<Interval>& p, IntervalMatrix& out) {
  Index rows = m.matrix(*names.begin()).rows(), cols = 0;
  for (const char* n : names) cols += m.matrix(n).cols();
  out.setZero(rows, cols);
  Index c0 = 0;
  for (const char* n : names) {
    const ExpressionMatrix& x = m.matrix(n);
    for (Index i = 0; i < x.rows(); ++i)
      for (Index j = 0; j < x.cols(); ++j) out(i, c0 + j) = x(i, j).evaluate_interval(p);
    c0 += x.cols();
  }
}

}  // namespace

void evaluate_interval(const Model& model, const std::vector<Interval>& box, IntervalModelMatrices& out) {
  const ParameterSet& ps = model.parameters();
  if (box.size() != ps.num_uncertain())
    throw std::invalid_argument("evaluate_interval: " + std::to_string(box.size()) + " intervals for " +
                                std::to_string(ps.num_uncertain()) + " uncertain parameters");
  out.parameters.resize(ps.size());
  const Vector& nominal = ps.nominal_values();
  for (std::size_t i = 0; i < ps.size(); ++i) out.parameters[i] = nominal(static_cast<Index>(i));
  for (std::size_t k = 0; k < box.size(); ++k) out.parameters[ps.uncertain_indices()[k]] = box[k];
  for (std::size_t i : ps.evaluation_order()) out.parameters[i] = ps.expression(i).evaluate_interval(out.parameters);
  concat(model, {"A"}, out.parameters, out.A);
  concat(model, {"E"}, out.parameters, out.E);
  concat(model, {"Bu", "Bd", "Bw", "Bf"}, out.parameters, out.B);
  concat(model, {"C"}, out.parameters, out.C);
  concat(model, {"Du", "Dd", "Dw", "Df"}, out.parameters, out.D);
}

}  // namespace fdi::arr

// A matrix of compiled expressions (expression.h): the parametric form of a model matrix,
// evaluated at a vector of parameter values. Entries are stored column-major.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "fdi/core/types.h"
#include "fdi/model/expression.h"

namespace fdi {

class ExpressionMatrix {
 public:
  ExpressionMatrix() = default;
  // rows x cols zeros.
  ExpressionMatrix(Index rows, Index cols);
  static ExpressionMatrix identity(Index n);

  Index rows() const { return rows_; }
  Index cols() const { return cols_; }
  // Throws std::out_of_range outside the matrix.
  const Expression& operator()(Index i, Index j) const;
  Expression& operator()(Index i, Index j);

  // True if no entry depends on a variable.
  bool is_constant() const;
  // The variable slots used by some entry, sorted, without repetition.
  std::vector<std::size_t> variables() const;
  // The entries at `values` (no check for NaN/Inf; the model does that, knowing the names).
  Matrix evaluate(std::span<const double> values) const;

 private:
  std::size_t at(Index i, Index j) const;
  Index rows_ = 0, cols_ = 0;
  std::vector<Expression> entries_;
};

}  // namespace fdi

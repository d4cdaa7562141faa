#include "fdi/model/expression_matrix.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fdi {

namespace {
std::size_t checked_size(Index rows, Index cols) {
  if (rows < 0 || cols < 0)
    throw std::invalid_argument("ExpressionMatrix: negative size " + std::to_string(rows) + "x" +
                                std::to_string(cols));
  return static_cast<std::size_t>(rows * cols);
}
}  // namespace

ExpressionMatrix::ExpressionMatrix(Index rows, Index cols)
    : rows_(rows), cols_(cols), entries_(checked_size(rows, cols)) {}

ExpressionMatrix ExpressionMatrix::identity(Index n) {
  ExpressionMatrix m(n, n);
  for (Index i = 0; i < n; ++i) m(i, i) = Expression::constant(1.0);
  return m;
}

std::size_t ExpressionMatrix::at(Index i, Index j) const {
  if (i < 0 || i >= rows_ || j < 0 || j >= cols_)
    throw std::out_of_range("ExpressionMatrix: entry (" + std::to_string(i) + ", " +
                            std::to_string(j) + ") outside " + std::to_string(rows_) + "x" +
                            std::to_string(cols_));
  return static_cast<std::size_t>(j * rows_ + i);
}

const Expression& ExpressionMatrix::operator()(Index i, Index j) const {
  return entries_[at(i, j)];
}
Expression& ExpressionMatrix::operator()(Index i, Index j) { return entries_[at(i, j)]; }

bool ExpressionMatrix::is_constant() const {
  return std::all_of(entries_.begin(), entries_.end(),
                     [](const Expression& e) { return e.is_constant(); });
}

std::vector<std::size_t> ExpressionMatrix::variables() const {
  std::vector<std::size_t> v;
  for (const auto& e : entries_) v.insert(v.end(), e.variables().begin(), e.variables().end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

Matrix ExpressionMatrix::evaluate(std::span<const double> values) const {
  Matrix m(rows_, cols_);
  for (Index j = 0; j < cols_; ++j)
    for (Index i = 0; i < rows_; ++i)
      m(i, j) = entries_[static_cast<std::size_t>(j * rows_ + i)].evaluate(values);
  return m;
}

}  // namespace fdi

#include "fdi/model/expression_matrix.h"

#include <gtest/gtest.h>

#include <vector>

namespace fdi {
namespace {

std::optional<std::size_t> ab(std::string_view n) {
  if (n == "a") return 0;
  if (n == "b") return 1;
  return std::nullopt;
}

TEST(ExpressionMatrix, ZerosIdentityAndEntries) {
  ExpressionMatrix m(2, 3);
  EXPECT_EQ(m.evaluate({}), Matrix::Zero(2, 3));
  EXPECT_TRUE(m.is_constant());
  m(1, 2) = Expression::compile("a*b", ab);
  m(0, 0) = Expression::compile("b + 1", ab);
  EXPECT_FALSE(m.is_constant());
  EXPECT_EQ(m.variables(), (std::vector<std::size_t>{0, 1}));
  const std::vector<double> v{2.0, 3.0};
  const Matrix x = m.evaluate(v);
  EXPECT_EQ(x(1, 2), 6.0);
  EXPECT_EQ(x(0, 0), 4.0);
  EXPECT_EQ(x(0, 1), 0.0);
  EXPECT_EQ(ExpressionMatrix::identity(3).evaluate({}), Matrix::Identity(3, 3));
}

TEST(ExpressionMatrix, OutOfRangeAndNegativeSizes) {
  ExpressionMatrix m(2, 2);
  EXPECT_THROW(m(2, 0), std::out_of_range);
  EXPECT_THROW(m(0, -1), std::out_of_range);
  EXPECT_THROW(ExpressionMatrix(-1, 2), std::invalid_argument);
  const ExpressionMatrix empty(4, 0);
  EXPECT_EQ(empty.evaluate({}).rows(), 4);
}

}  // namespace
}  // namespace fdi

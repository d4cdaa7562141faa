// The LAPACK wrappers (fdi/core/lapack.h) refuse a matrix with an entry that is not finite as a
// numerical outcome (fdi::NumericalError naming the routine) before calling LAPACK: a NaN used to
// reach DGEEV, whose DGEBAL printed XERBLA's "illegal value" lines and returned INFO < 0, which the
// wrapper turned into an internal error (fdi design --method approximate --gamma-level 1e170).
#include "fdi/core/lapack.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "fdi/core/status.h"

namespace fdi {
namespace {

// The message of the NumericalError `f` throws ("" when it throws none or another type).
template <class F>
std::string lapack_numerical_error_of(F&& f) {
  try {
    f();
  } catch (const NumericalError& e) {
    return e.what();
  } catch (...) {
    return "another exception";
  }
  return "";
}

TEST(LapackWrappers, NonFiniteEntriesAreNumericalErrorsBeforeLapack) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Matrix A(3, 3);
  A << -1, 2, 0, 0, -3, 1, 4, 0, -2;
  const Matrix I = Matrix::Identity(3, 3);
  // The finite matrix is solved (the eigenvalues sum to the trace).
  CVector lambda;
  ASSERT_TRUE(lapack::eigenvalues(A, lambda));
  EXPECT_NEAR(lambda.sum().real(), A.trace(), 1e-12);
  for (double bad : {nan, inf, -inf}) {
    Matrix B = A;
    B(1, 2) = bad;
    Matrix T, U, S, Q, Z, C = I;
    CVector alpha;
    Vector beta;
    double scale = 0;
    EXPECT_NE(lapack_numerical_error_of([&] { lapack::eigenvalues(B, lambda); }).find("dgeev: a matrix entry is not finite"),
              std::string::npos);
    EXPECT_NE(lapack_numerical_error_of([&] { lapack::generalized_eigenvalues(A, B, alpha, beta); }).find("dggev"),
              std::string::npos);
    EXPECT_NE(lapack_numerical_error_of([&] { lapack::real_schur(B, T, U); }).find("dgees"), std::string::npos);
    EXPECT_NE(lapack_numerical_error_of([&] { lapack::qz(B, I, S, T, Q, Z); }).find("dgges"), std::string::npos);
    Matrix Tb = B, Ub = I;
    EXPECT_NE(lapack_numerical_error_of([&] { lapack::reorder_schur(Tb, Ub, {1, 0, 0}); }).find("dtrsen"),
              std::string::npos);
    Matrix Sb = B, Tq = I, Qq = I, Zq = I;
    EXPECT_NE(lapack_numerical_error_of([&] { lapack::reorder_qz(Sb, Tq, Qq, Zq, {1, 0, 0}); }).find("dtgsen"),
              std::string::npos);
    EXPECT_NE(lapack_numerical_error_of([&] { lapack::sylvester_quasi_triangular('N', 'N', 1, I, I, B, scale); })
                  .find("dtrsyl"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace fdi

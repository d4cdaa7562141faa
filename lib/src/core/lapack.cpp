#include "fdi/core/lapack.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "fdi/core/status.h"

extern "C" {
// NOLINTBEGIN: Fortran LAPACK prototypes.
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info);
void dggev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* b, const int* ldb, double* alphar, double* alphai, double* beta, double* vl,
            const int* ldvl, double* vr, const int* ldvr, double* work, const int* lwork,
            int* info);
void dgees_(const char* jobvs, const char* sort, int (*select)(const double*, const double*),
            const int* n, double* a, const int* lda, int* sdim, double* wr, double* wi,
            double* vs, const int* ldvs, double* work, const int* lwork, int* bwork, int* info);
void dtrsen_(const char* job, const char* compq, const int* select, const int* n, double* t,
             const int* ldt, double* q, const int* ldq, double* wr, double* wi, int* m,
             double* s, double* sep, double* work, const int* lwork, int* iwork,
             const int* liwork, int* info);
void dgges_(const char* jobvsl, const char* jobvsr, const char* sort,
            int (*selctg)(const double*, const double*, const double*), const int* n, double* a,
            const int* lda, double* b, const int* ldb, int* sdim, double* alphar, double* alphai,
            double* beta, double* vsl, const int* ldvsl, double* vsr, const int* ldvsr,
            double* work, const int* lwork, int* bwork, int* info);
void dtgsen_(const int* ijob, const int* wantq, const int* wantz, const int* select,
             const int* n, double* a, const int* lda, double* b, const int* ldb,
             double* alphar, double* alphai, double* beta, double* q, const int* ldq, double* z,
             const int* ldz, int* m, double* pl, double* pr, double* dif, double* work,
             const int* lwork, int* iwork, const int* liwork, int* info);
void dtrsyl_(const char* trana, const char* tranb, const int* isgn, const int* m, const int* n,
             const double* a, const int* lda, const double* b, const int* ldb, double* c,
             const int* ldc, double* scale, int* info);
// NOLINTEND
}

namespace fdi::lapack {
namespace {

int to_int(Index n) { return static_cast<int>(n); }
int ld(Index n) { return std::max(1, to_int(n)); }

void check_square(const Matrix& A, const char* who) {
  if (A.rows() != A.cols()) throw std::invalid_argument(std::string(who) + ": matrix not square");
}

// A NaN fails LAPACK's own argument checks (LAPACK 3.12's DGEBAL: "parameter number 3 had an
// illegal value", printed by XERBLA before it returns): an entry that is not finite is an overflow
// of the caller, a numerical outcome, refused here before any LAPACK call so no XERBLA text is printed.
void require_finite(const Matrix& M, const char* who) {
  if (!M.allFinite())
    throw NumericalError(std::string(who) + ": a matrix entry is not finite (inf or NaN: an overflow before the call)");
}

void illegal(int info, const char* who) {
  if (info < 0)
    throw std::logic_error(std::string(who) + ": illegal argument " + std::to_string(-info));
}

}  // namespace

bool eigenvalues(const Matrix& A, CVector& lambda) {
  check_square(A, "eigenvalues");
  const int n = to_int(A.rows());
  lambda.resize(n);
  if (n == 0) return true;
  require_finite(A, "dgeev");
  Matrix a = A;
  Vector wr(n), wi(n);
  int lwork = -1, info = 0, one = 1;
  double q = 0, dummy = 0;
  const int lda = ld(n);
  dgeev_("N", "N", &n, a.data(), &lda, wr.data(), wi.data(), &dummy, &one, &dummy, &one, &q,
         &lwork, &info);
  lwork = static_cast<int>(q);
  std::vector<double> work(static_cast<std::size_t>(std::max(lwork, 4 * n)));
  lwork = static_cast<int>(work.size());
  dgeev_("N", "N", &n, a.data(), &lda, wr.data(), wi.data(), &dummy, &one, &dummy, &one,
         work.data(), &lwork, &info);
  illegal(info, "dgeev");
  for (int i = 0; i < n; ++i) lambda(i) = Complex(wr(i), wi(i));
  return info == 0;
}

bool generalized_eigenvalues(const Matrix& A, const Matrix& E, CVector& alpha, Vector& beta) {
  check_square(A, "generalized_eigenvalues");
  if (E.rows() != A.rows() || E.cols() != A.cols())
    throw std::invalid_argument("generalized_eigenvalues: A and E differ in size");
  const int n = to_int(A.rows());
  alpha.resize(n);
  beta.resize(n);
  if (n == 0) return true;
  require_finite(A, "dggev");
  require_finite(E, "dggev");
  Matrix a = A, b = E;
  Vector ar(n), ai(n);
  int lwork = -1, info = 0, one = 1;
  double q = 0, dummy = 0;
  const int lda = ld(n);
  dggev_("N", "N", &n, a.data(), &lda, b.data(), &lda, ar.data(), ai.data(), beta.data(), &dummy,
         &one, &dummy, &one, &q, &lwork, &info);
  lwork = std::max(static_cast<int>(q), 8 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dggev_("N", "N", &n, a.data(), &lda, b.data(), &lda, ar.data(), ai.data(), beta.data(), &dummy,
         &one, &dummy, &one, work.data(), &lwork, &info);
  illegal(info, "dggev");
  for (int i = 0; i < n; ++i) alpha(i) = Complex(ar(i), ai(i));
  return info == 0;
}

bool real_schur(const Matrix& A, Matrix& T, Matrix& U) {
  check_square(A, "real_schur");
  const int n = to_int(A.rows());
  T = A;
  U = Matrix::Identity(n, n);
  if (n == 0) return true;
  require_finite(A, "dgees");
  Vector wr(n), wi(n);
  int sdim = 0, info = 0, lwork = -1;
  double q = 0;
  const int lda = ld(n);
  dgees_("V", "N", nullptr, &n, T.data(), &lda, &sdim, wr.data(), wi.data(), U.data(), &lda, &q,
         &lwork, nullptr, &info);
  lwork = std::max(static_cast<int>(q), 3 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgees_("V", "N", nullptr, &n, T.data(), &lda, &sdim, wr.data(), wi.data(), U.data(), &lda,
         work.data(), &lwork, nullptr, &info);
  illegal(info, "dgees");
  return info == 0;
}

bool reorder_schur(Matrix& T, Matrix& U, const std::vector<int>& select) {
  const int n = to_int(T.rows());
  if (static_cast<int>(select.size()) != n)
    throw std::invalid_argument("reorder_schur: select has wrong length");
  if (n == 0) return true;
  require_finite(T, "dtrsen");
  require_finite(U, "dtrsen");
  Vector wr(n), wi(n);
  int m = 0, info = 0;
  double s = 0, sep = 0;
  int lwork = std::max(1, n * n), liwork = std::max(1, n * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  std::vector<int> iwork(static_cast<std::size_t>(liwork));
  const int ldt = ld(n);
  dtrsen_("N", "V", select.data(), &n, T.data(), &ldt, U.data(), &ldt, wr.data(), wi.data(), &m,
          &s, &sep, work.data(), &lwork, iwork.data(), &liwork, &info);
  illegal(info, "dtrsen");
  return info == 0;
}

bool qz(const Matrix& A, const Matrix& E, Matrix& S, Matrix& T, Matrix& Q, Matrix& Z) {
  check_square(A, "qz");
  const int n = to_int(A.rows());
  S = A;
  T = E;
  Q = Matrix::Identity(n, n);
  Z = Matrix::Identity(n, n);
  if (n == 0) return true;
  require_finite(A, "dgges");
  require_finite(E, "dgges");
  Vector ar(n), ai(n), be(n);
  int sdim = 0, info = 0, lwork = -1;
  double q = 0;
  const int lda = ld(n);
  dgges_("V", "V", "N", nullptr, &n, S.data(), &lda, T.data(), &lda, &sdim, ar.data(), ai.data(),
         be.data(), Q.data(), &lda, Z.data(), &lda, &q, &lwork, nullptr, &info);
  lwork = std::max(static_cast<int>(q), 8 * n + 16);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgges_("V", "V", "N", nullptr, &n, S.data(), &lda, T.data(), &lda, &sdim, ar.data(), ai.data(),
         be.data(), Q.data(), &lda, Z.data(), &lda, work.data(), &lwork, nullptr, &info);
  illegal(info, "dgges");
  return info == 0;
}

bool reorder_qz(Matrix& S, Matrix& T, Matrix& Q, Matrix& Z, const std::vector<int>& select) {
  const int n = to_int(S.rows());
  if (static_cast<int>(select.size()) != n)
    throw std::invalid_argument("reorder_qz: select has wrong length");
  if (n == 0) return true;
  require_finite(S, "dtgsen");
  require_finite(T, "dtgsen");
  require_finite(Q, "dtgsen");
  require_finite(Z, "dtgsen");
  Vector ar(n), ai(n), be(n);
  int ijob = 0, wantq = 1, wantz = 1, m = 0, info = 0;
  double pl = 0, pr = 0, dif[2] = {0, 0};
  int lwork = std::max(4 * n + 16, n * n), liwork = std::max(n + 6, n * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  std::vector<int> iwork(static_cast<std::size_t>(liwork));
  const int lda = ld(n);
  dtgsen_(&ijob, &wantq, &wantz, select.data(), &n, S.data(), &lda, T.data(), &lda, ar.data(),
          ai.data(), be.data(), Q.data(), &lda, Z.data(), &lda, &m, &pl, &pr, dif, work.data(),
          &lwork, iwork.data(), &liwork, &info);
  illegal(info, "dtgsen");
  return info == 0;
}

void qz_eigenvalues(const Matrix& S, const Matrix& T, CVector& alpha, Vector& beta) {
  // Standardise each 1x1 / 2x2 diagonal block: a 2x2 block of S with a complex pair gives
  // lambda = eigenvalues of S_kk T_kk^-1; computed from the block (T_kk is triangular and
  // nonsingular for a complex pair, as DGGES guarantees).
  const Index n = S.rows();
  alpha.resize(n);
  beta.resize(n);
  Index i = 0;
  while (i < n) {
    if (i + 1 < n && S(i + 1, i) != 0.0) {
      Eigen::Matrix2d s = S.block<2, 2>(i, i), t = T.block<2, 2>(i, i);
      CVector a;
      Vector b;
      generalized_eigenvalues(s, t, a, b);
      alpha.segment(i, 2) = a;
      beta.segment(i, 2) = b;
      i += 2;
    } else {
      alpha(i) = S(i, i);
      beta(i) = T(i, i);
      i += 1;
    }
  }
}

bool sylvester_quasi_triangular(char transa, char transb, int sign, const Matrix& A,
                                const Matrix& B, Matrix& C, double& scale) {
  const int m = to_int(A.rows()), n = to_int(B.rows());
  if (C.rows() != m || C.cols() != n)
    throw std::invalid_argument("sylvester_quasi_triangular: C has wrong size");
  scale = 1.0;
  if (m == 0 || n == 0) return true;
  require_finite(A, "dtrsyl");
  require_finite(B, "dtrsyl");
  require_finite(C, "dtrsyl");
  int info = 0;
  const int lda = ld(m), ldb = ld(n);
  const char ta[2] = {transa, 0}, tb[2] = {transb, 0};
  dtrsyl_(ta, tb, &sign, &m, &n, A.data(), &lda, B.data(), &ldb, C.data(), &lda, &scale, &info);
  illegal(info, "dtrsyl");
  return info == 0;
}

}  // namespace fdi::lapack

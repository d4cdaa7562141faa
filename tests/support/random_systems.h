// Seeded random systems with a structure the test knows: a known minimal order, known zeros,
// known eigenvalues; hidden by random orthogonal transformations so that the algorithms under
// test see generic dense data.
#pragma once

#include <Eigen/Dense>
#include <Eigen/QR>
#include <algorithm>
#include <random>
#include <vector>

#include "fdi/model/state_space.h"

namespace fdi::test {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double normal() { return n_(g_); }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g_); }
  Matrix normal(Index r, Index c) {
    Matrix m(r, c);
    for (Index j = 0; j < c; ++j)
      for (Index i = 0; i < r; ++i) m(i, j) = normal();
    return m;
  }
  // A random orthogonal matrix (Haar-distributed: QR of a Gaussian matrix, signs fixed).
  Matrix orthogonal(Index n) {
    if (n == 0) return Matrix(0, 0);
    Eigen::HouseholderQR<Matrix> qr(normal(n, n));
    Matrix Q = qr.householderQ();
    const Matrix R = qr.matrixQR().triangularView<Eigen::Upper>();
    for (Index j = 0; j < n; ++j)
      if (R(j, j) < 0) Q.col(j) = -Q.col(j);
    return Q;
  }
  std::mt19937_64& engine() { return g_; }

 private:
  std::mt19937_64 g_;
  std::normal_distribution<double> n_{0.0, 1.0};
};

// A real block-diagonal matrix with the given eigenvalues (complex ones in conjugate pairs:
// pass only the one with positive imaginary part), hidden by a random orthogonal similarity
// and a random upper-triangular coupling.
inline Matrix matrix_with_eigenvalues(Rng& rng, const std::vector<Complex>& eig, double coupling = 0.3) {
  Index n = 0;
  for (const auto& z : eig) n += z.imag() != 0.0 ? 2 : 1;
  Matrix T = Matrix::Zero(n, n);
  Index k = 0;
  for (const auto& z : eig) {
    if (z.imag() != 0.0) {
      T(k, k) = T(k + 1, k + 1) = z.real();
      T(k, k + 1) = z.imag();
      T(k + 1, k) = -z.imag();
      k += 2;
    } else {
      T(k, k) = z.real();
      k += 1;
    }
  }
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 2; j < n; ++j) T(i, j) = coupling * rng.normal();
  const Matrix U = rng.orthogonal(n);
  return U * T * U.transpose();
}

// Random stable eigenvalues: real parts in [-2, -0.1] (continuous) or moduli in [0.2, 0.9].
inline std::vector<Complex> stable_eigenvalues(Rng& rng, Index n, bool discrete) {
  std::vector<Complex> e;
  Index k = 0;
  while (k < n) {
    const bool pair = (n - k >= 2) && rng.uniform(0, 1) < 0.5;
    if (discrete) {
      const double r = rng.uniform(0.2, 0.9), th = rng.uniform(0.1, 3.0);
      e.push_back(pair ? std::polar(r, th) : Complex(rng.uniform(-0.9, 0.9), 0.0));
    } else {
      const double re = -rng.uniform(0.1, 2.0);
      e.push_back(pair ? Complex(re, rng.uniform(0.2, 5.0)) : Complex(re, 0.0));
    }
    k += pair ? 2 : 1;
  }
  return e;
}

inline StateSpace random_stable(Rng& rng, Index n, Index m, Index p, bool with_d, double ts = 0.0) {
  const Matrix A = matrix_with_eigenvalues(rng, stable_eigenvalues(rng, n, ts > 0));
  const Matrix D = with_d ? rng.normal(p, m) : Matrix::Zero(p, m);
  return StateSpace(A, rng.normal(n, m), rng.normal(p, n), D, ts);
}

// A well-conditioned "chain" block of order k: lower shift (x_{i+1}' = x_i + ...) plus a random
// upper-triangular part. Driven at its first state and observed at its last, its
// controllability and observability staircases have O(1) singular values, so the test's rank
// decisions are unambiguous (a generic random system with many states and few inputs is
// numerically almost uncontrollable: its Krylov singular values decay geometrically).
// The diagonal is spread evenly over [lo, hi] (in random order): the Kalman test systems give
// each part its own band, so that the invariant subspaces being split are well separated (the
// rounding noise a staircase leaves in an exact-zero block grows like eps / sep(A_11, A_22),
// and an unspread chain is a near-Jordan block with a tiny sep).
// Block width b: x_{i+b}' = x_i + ..., so a chain of k states has about k/b staircase steps.
inline Matrix chain_block(Rng& rng, Index k, double lo, double hi, Index b = 1) {
  Matrix A = Matrix::Zero(k, k);
  for (Index i = 0; i + b < k; ++i) A(i + b, i) = 1.0;
  const double up = 0.1 / std::sqrt(static_cast<double>(std::max<Index>(k, 1)));
  std::vector<double> d;
  for (Index i = 0; i < k; ++i) d.push_back(k == 1 ? rng.uniform(std::min(lo, hi), std::max(lo, hi)) : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(k - 1));
  std::shuffle(d.begin(), d.end(), rng.engine());
  for (Index i = 0; i < k; ++i) {
    A(i, i) = d[static_cast<std::size_t>(i)];
    for (Index j = i + 1; j < k; ++j) A(i, j) = up * rng.normal();
  }
  return A;
}

// A system in Kalman canonical form with n_co controllable-observable, n_cno controllable-
// unobservable, n_nco uncontrollable-observable and n_ncno uncontrollable-unobservable states,
// hidden by a random orthogonal similarity. Its minimal order is n_co; `minimal` receives the
// minimal realization (A11, B1, C1, D) for comparing frequency responses.
struct KalmanSystem {
  StateSpace system, minimal;
};
inline KalmanSystem kalman_system(Rng& rng, Index nco, Index ncno, Index nnco, Index nncno, Index m,
                                  Index p, double ts = 0.0) {
  const Index n = nco + ncno + nnco + nncno;
  const Index o1 = nco, o2 = nco + ncno, o3 = nco + ncno + nnco;
  Matrix A = Matrix::Zero(n, n);
  // The subdiagonal couplings (1) dominate ||A||: the sensitivity of the k-th staircase block
  // to rounding grows like prod (||A|| / sigma_i) over the earlier blocks, so a test system
  // whose uncontrollable part hides behind many staircase steps must have staircase values of
  // the size of ||A|| to stay numerically well posed (with eigenvalues of size 10 and unit
  // couplings, a 1e-14 perturbation moved the 26th block of a 70-state system to 6e-3).
  // Disjoint bands for the four parts: co [-0.6, -0.3], cno [-0.25, -0.15],
  // nco [0.15, 0.25], ncno [-0.05, 0.05]. Discrete examples are scaled down.
  const Index bw = std::max<Index>(1, std::min(m, p));
  auto width = [&](Index k) { return std::min(bw, std::max<Index>(k, 1)); };
  A.block(0, 0, nco, nco) = chain_block(rng, nco, -0.6, -0.3, width(nco));
  A.block(o1, o1, ncno, ncno) = chain_block(rng, ncno, -0.25, -0.15, width(ncno));
  A.block(o2, o2, nnco, nnco) = chain_block(rng, nnco, 0.15, 0.25, width(nnco));
  A.block(o3, o3, nncno, nncno) = chain_block(rng, nncno, -0.05, 0.05, width(nncno));
  if (ts > 0) A *= 0.5;
  const double cpl = 0.1;
  A.block(o1, 0, ncno, nco) = cpl * rng.normal(ncno, nco);       // A21
  A.block(0, o2, nco, nnco) = cpl * rng.normal(nco, nnco);       // A13
  A.block(o1, o2, ncno, nnco) = cpl * rng.normal(ncno, nnco);    // A23
  A.block(o1, o3, ncno, nncno) = cpl * rng.normal(ncno, nncno);  // A24
  A.block(o3, o2, nncno, nnco) = cpl * rng.normal(nncno, nnco);  // A43
  // B drives the first state of each controllable chain; C sees the last state of each
  // observable chain (extra generic entries would add weakly coupled staircase directions).
  Matrix B = Matrix::Zero(n, m);
  if (nco > 0) B.topRows(width(nco)) = rng.normal(width(nco), m);
  if (ncno > 0) B.middleRows(o1, width(ncno)) = rng.normal(width(ncno), m);
  Matrix C = Matrix::Zero(p, n);
  if (nco > 0) C.middleCols(nco - width(nco), width(nco)) = rng.normal(p, width(nco));
  if (nnco > 0) C.middleCols(o3 - width(nnco), width(nnco)) = rng.normal(p, width(nnco));
  const Matrix D = rng.normal(p, m);
  KalmanSystem k;
  k.minimal = StateSpace(A.topLeftCorner(nco, nco), B.topRows(nco), C.leftCols(nco), D, ts);
  const Matrix U = rng.orthogonal(n);
  k.system = StateSpace(U * A * U.transpose(), U * B, C * U.transpose(), D, ts);
  return k;
}

// A square system with invertible D and the given zeros: A = Z + B D^-1 C with eig(Z) = zeros.
inline StateSpace system_with_zeros(Rng& rng, const std::vector<Complex>& zeros, Index m, double ts = 0.0) {
  const Matrix Z = matrix_with_eigenvalues(rng, zeros);
  const Index n = Z.rows();
  const Matrix B = rng.normal(n, m), C = rng.normal(m, n);
  Matrix D = rng.normal(m, m) + 3.0 * Matrix::Identity(m, m);
  return StateSpace(Z + B * D.lu().solve(C), B, C, D, ts);
}

// Random complex test points away from the real axis.
inline std::vector<Complex> test_points(Rng& rng, int k) {
  std::vector<Complex> s;
  for (int i = 0; i < k; ++i) s.emplace_back(rng.uniform(-2, 2), rng.uniform(0.1, 5));
  return s;
}

}  // namespace fdi::test

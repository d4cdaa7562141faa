#include "fdi/solvers/dense_ma27.h"

#include <coin/HSLLoader.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>

namespace fdi::solvers {
namespace {

// IW layout after MA27BD: [kind, n, offset of the factor in A (= NZ), pivot order (n)].
constexpr int kHeader = 3;
constexpr int kLdlt = 2;
// MA27AD marks IKEEP with this so that MA27BD can refuse an IKEEP it did not prepare.
constexpr int kAnalysed = 0x4d413237;  // "MA27"

thread_local DenseMa27Counters counters;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void clear_info(int* info) { std::fill(info, info + 20, 0); }

// Lower triangle of K (column-major, ld n) from the triplets: duplicates summed, (i, j) and
// (j, i) the same entry; out-of-range entries were refused by MA27AD.
void assemble(int n, int nz, const int* irn, const int* icn, const double* values, Eigen::Map<Eigen::MatrixXd>& K) {
  for (int j = 0; j < n; ++j) K.col(j).tail(n - j).setZero();
  for (int k = 0; k < nz; ++k) {
    const int i = irn[k] - 1, j = icn[k] - 1;
    K(std::max(i, j), std::min(i, j)) += values[k];
  }
}

}  // namespace

extern "C" {

void fdi_dense_ma27id(int* icntl, double* cntl) {
  // MA27's defaults (printing streams, pivot tolerance 0.1): accepted, not used.
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
  icntl[0] = 6;
  icntl[1] = 6;
  cntl[0] = 0.1;
}

void fdi_dense_ma27ad(int* n, int* nz, const int* irn, const int* icn, int* /*iw*/, int* /*liw*/, int* ikeep,
                      int* /*iw1*/, int* nsteps, int* iflag, int* /*icntl*/, double* /*cntl*/, int* info,
                      double* ops) {
  clear_info(info);
  const int N = *n, NZ = *nz;
  if (N < 1) {
    info[0] = *iflag = -1;
    info[1] = N;
    return;
  }
  const std::int64_t need = static_cast<std::int64_t>(NZ) + static_cast<std::int64_t>(N) * N;
  if (NZ < 0 || need > INT_MAX) {
    info[0] = *iflag = -2;
    info[1] = NZ;
    return;
  }
  int out_of_range = 0;
  for (int k = 0; k < NZ; ++k)
    if (irn[k] < 1 || irn[k] > N || icn[k] < 1 || icn[k] > N) ++out_of_range;
  if (out_of_range > 0) {  // MA27 ignores such entries with a warning; Ipopt treats any as fatal
    info[0] = *iflag = 1;
    info[1] = out_of_range;
    return;
  }
  *iflag = 0;
  ikeep[0] = kAnalysed;
  ikeep[1] = N;
  ikeep[2] = NZ;
  *nsteps = 1;
  info[4] = static_cast<int>(need);  // NRLNEC: LA for MA27BD
  info[5] = kHeader + N;             // NIRNEC: LIW for MA27BD
  *ops = static_cast<double>(N) * N * N / 3.0;
}

void fdi_dense_ma27bd(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw,
                      int* ikeep, int* /*nsteps*/, int* maxfrt, int* /*iw1*/, int* /*icntl*/, double* /*cntl*/,
                      int* info) {
  const auto t0 = Clock::now();
  clear_info(info);
  const int N = *n, NZ = *nz;
  if (ikeep[0] != kAnalysed || ikeep[1] != N || ikeep[2] != NZ) {  // not analysed by MA27AD with this N, NZ
    info[0] = -1;
    info[1] = N;
    return;
  }
  const std::int64_t need = static_cast<std::int64_t>(NZ) + static_cast<std::int64_t>(N) * N;
  if (*liw < kHeader + N) {
    info[0] = -3;
    info[1] = kHeader + N;
    return;
  }
  if (*la < need) {  // before touching A: Ipopt keeps the values when it enlarges LA
    info[0] = -4;
    info[1] = static_cast<int>(need);
    return;
  }
  Eigen::Map<Eigen::MatrixXd> K(a + NZ, N, N);
  assemble(N, NZ, irn, icn, a, K);
  ++counters.factorizations;
  // K = P' L D L' P, diagonal pivoting (the largest remaining diagonal first), in place: unit L
  // below the diagonal, D on it, the pivot order in IW.
  Eigen::LDLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> ldlt(K);
  const auto& P = ldlt.transpositionsP();
  for (int k = 0; k < N; ++k) iw[kHeader + k] = static_cast<int>(P.coeff(k));
  const Eigen::VectorXd d = K.diagonal();
  const double small = N * std::numeric_limits<double>::epsilon() * d.cwiseAbs().maxCoeff();
  int negative = 0, rank = N;
  for (int k = 0; k < N; ++k) {
    if (!(std::abs(d(k)) > small)) {
      --rank;
      K(k, k) = 0.0;  // a zero pivot: MA27CD gives the component 0
    } else if (d(k) < 0) {
      ++negative;
    }
  }
  iw[0] = kLdlt;
  iw[1] = N;
  iw[2] = NZ;
  *maxfrt = N;
  info[0] = rank < N ? 3 : 0;
  info[1] = rank < N ? rank : 0;
  info[8] = static_cast<int>(static_cast<std::int64_t>(N) * N);  // doubles holding the factor
  info[9] = kHeader + N;
  info[14] = negative;
  counters.factor_seconds += since(t0);
}

void fdi_dense_ma27cd(int* n, double* a, int* /*la*/, int* iw, int* /*liw*/, double* /*w*/, int* /*maxfrt*/,
                      double* rhs, int* /*iw1*/, int* /*nsteps*/, int* /*icntl*/, int* /*info*/) {
  const auto t0 = Clock::now();
  const int N = *n;
  if (iw[1] != N || iw[0] != kLdlt) return;  // no factor of this order: rhs unchanged
  ++counters.solves;
  const Eigen::Map<const Eigen::MatrixXd> F(a + iw[2], N, N);
  Eigen::Map<Eigen::VectorXd> x(rhs, N);
  // x = P' L^-T D^+ L^-1 P b (Eigen's transpositions, applied in order; D^+: zero pivots give 0).
  for (int k = 0; k < N; ++k) std::swap(x(k), x(iw[kHeader + k]));
  F.triangularView<Eigen::UnitLower>().solveInPlace(x);
  for (int k = 0; k < N; ++k) x(k) = F(k, k) != 0.0 ? x(k) / F(k, k) : 0.0;
  F.triangularView<Eigen::UnitLower>().adjoint().solveInPlace(x);
  for (int k = N - 1; k >= 0; --k) std::swap(x(k), x(iw[kHeader + k]));
  counters.solve_seconds += since(t0);
}

}  // extern "C"

void install_dense_ma27() {
  static std::once_flag once;
  std::call_once(once, [] {
    // HSLLoader's typedefs declare MA27CD's last argument as double* (CNTL); Ipopt 3.11 passes
    // INFO (int*) there, and so does this routine's signature: only the pointer is passed.
    LSL_setMA27(&fdi_dense_ma27ad, &fdi_dense_ma27bd, reinterpret_cast<ma27cd_t>(&fdi_dense_ma27cd),
                &fdi_dense_ma27id);
  });
}

DenseMa27Counters dense_ma27_counters() { return counters; }

}  // namespace fdi::solvers

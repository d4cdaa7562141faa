#include "fdi/estimation/square_root_rls.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fdi/estimation/defaults.h"
#include "fdi/estimation/least_squares.h"

namespace fdi::estimation {

SquareRootRls::SquareRootRls(Index p, const RlsOptions& opt) : p_(p), opt_(opt) {
  if (p < 1) throw std::invalid_argument("SquareRootRls: the number of parameters must be >= 1");
  set_forgetting(opt.forgetting);
  if (std::isnan(opt.prior_information) || std::isnan(opt.floor_ratio))
    throw std::invalid_argument("SquareRootRls: prior_information and floor_ratio must be numbers");
  floor_ratio_ = opt.floor_ratio > 0 ? opt.floor_ratio : defaults::rls_floor_ratio;
  reset();
}

void SquareRootRls::set_forgetting(double lambda) {
  if (!(lambda > 0.0 && lambda <= 1.0))
    throw std::invalid_argument("SquareRootRls: the forgetting factor must be in (0, 1]");
  lambda_ = lambda;
}

void SquareRootRls::reset() {
  const std::size_t p = static_cast<std::size_t>(p_);
  m_.assign(p * (p + 1), 0.0);
  work_.assign(p, 0.0);
  g_.assign(p + 1, 0.0);
  s_.assign(p, 0.0);
  peak_.assign(p, 0.0);
  theta_ = Vector::Zero(p_);
  rss_ = n1_ = n2_ = 0.0;
  samples_ = 0;
  next_axis_ = 0;
  started_ = false;
}

// Rotates the row [w(first:p) t] into [R z] (w is destroyed); returns what is left of t.
double SquareRootRls::rotate_in(double* w, double t, Index first) {
  const Index p = p_;
  for (Index i = first; i < p; ++i) {
    const double b = w[i];
    if (b == 0.0) continue;
    double* row = &m_[static_cast<std::size_t>(i * (p + 1))];
    const double a = row[i];
    const double r = std::sqrt(a * a + b * b);
    const double c = a / r, s = b / r;
    row[i] = r;
    for (Index j = i + 1; j < p; ++j) {
      const double rij = row[j], wj = w[j];
      row[j] = c * rij + s * wj;
      w[j] = c * wj - s * rij;
    }
    const double zi = row[p];
    row[p] = c * zi + s * t;
    t = c * t - s * zi;
  }
  return t;
}

void SquareRootRls::solve() {
  const Index p = p_;
  for (Index i = p - 1; i >= 0; --i) {
    const double* row = &m_[static_cast<std::size_t>(i * (p + 1))];
    double s = row[p];
    for (Index j = i + 1; j < p; ++j) s -= row[j] * theta_(j);
    theta_(i) = row[i] != 0.0 ? s / row[i] : 0.0;
  }
}

double SquareRootRls::update(const Eigen::Ref<const Vector>& phi, double y) {
  const Index p = p_;
  if (phi.size() != p) throw std::invalid_argument("SquareRootRls::update: phi has the wrong size");
  const double e_prior = y - phi.dot(theta_);
  if (!started_) {
    const double nn = phi.squaredNorm();
    if (nn == 0.0) {  // nothing to learn yet; the sample still counts for the noise level
      rss_ = lambda_ * rss_ + y * y;
      n1_ = lambda_ * n1_ + 1.0;
      n2_ = lambda_ * lambda_ * n2_ + 1.0;
      ++samples_;
      return e_prior;
    }
    const double d0 = opt_.prior_information > 0 ? opt_.prior_information
                                                 : defaults::rls_prior_ratio * nn / static_cast<double>(p);
    for (Index i = 0; i < p; ++i) M(i, i) = std::sqrt(d0);
    started_ = true;
  }
  const bool forget = lambda_ < 1.0;
  if (forget && opt_.anti_windup == AntiWindup::directional) {
    forget_along(phi);
  } else if (forget) {
    const double sl = std::sqrt(lambda_);
    for (Index i = 0; i < p; ++i) {
      double* row = &m_[static_cast<std::size_t>(i * (p + 1))];
      for (Index j = i; j <= p; ++j) row[j] *= sl;
    }
    if (opt_.anti_windup == AntiWindup::information_floor) {
      for (Index i = 0; i < p; ++i) {
        const std::size_t u = static_cast<std::size_t>(i);
        s_[u] = lambda_ * s_[u] + phi(i) * phi(i);
        peak_[u] = std::max(peak_[u], s_[u]);
      }
      const Index j = next_axis_;
      next_axis_ = (next_axis_ + 1) % p;
      const double fl = floor_ratio_ * peak_[static_cast<std::size_t>(j)];
      if (fl > 0.0) {
        const double w = std::sqrt(static_cast<double>(p) * (1.0 - lambda_) * fl);
        std::fill(work_.begin(), work_.end(), 0.0);
        work_[static_cast<std::size_t>(j)] = w;
        // Consistent with the current solution: what is left is rounding only.
        rotate_in(work_.data(), w * theta_(j), j);
      }
    }
  }
  for (Index i = 0; i < p; ++i) work_[static_cast<std::size_t>(i)] = phi(i);
  const double e = rotate_in(work_.data(), y, 0);
  rss_ = lambda_ * rss_ + e * e;
  n1_ = lambda_ * n1_ + 1.0;
  n2_ = lambda_ * lambda_ * n2_ + 1.0;
  ++samples_;
  solve();
  return e_prior;
}

// Directional forgetting (Kulhavy 1987): I <- I - (1 - lambda) I phi phi' I / (phi' I phi), i.e.
// [R z] <- (I - c w w') [R z] with w = R phi / ||R phi||, c = 1 - sqrt(lambda), then re-triangularised
// (Golub & Van Loan 12.5.1: rotate w to e_1 bottom-up, which leaves an upper Hessenberg matrix,
// add the rank-one term to row 0, rotate back to triangular). About 13 p^2 flops.
void SquareRootRls::forget_along(const Eigen::Ref<const Vector>& phi) {
  const Index p = p_, q = p + 1;
  std::vector<double>& w = work_;
  double nn = 0.0;
  for (Index i = 0; i < p; ++i) {
    double s = 0.0;
    for (Index j = i; j < p; ++j) s += M(i, j) * phi(j);
    w[static_cast<std::size_t>(i)] = s;
    nn += s * s;
  }
  if (!(nn > 0.0)) return;  // nothing excited: nothing forgotten
  const double inv = 1.0 / std::sqrt(nn);
  for (Index i = 0; i < p; ++i) w[static_cast<std::size_t>(i)] *= inv;
  // g = w' [R z]
  std::vector<double>& g = g_;
  std::fill(g.begin(), g.end(), 0.0);
  for (Index i = 0; i < p; ++i) {
    const double wi = w[static_cast<std::size_t>(i)];
    for (Index j = i; j < q; ++j) g[static_cast<std::size_t>(j)] += wi * M(i, j);
  }
  // [R z] - c w g': u = -c w. Rotate u to its first entry from the bottom; the same rotations on
  // the rows of [R z] make it upper Hessenberg.
  const double c = 1.0 - std::sqrt(lambda_);
  for (Index i = p - 1; i > 0; --i) {
    double& a = w[static_cast<std::size_t>(i - 1)];
    double& b = w[static_cast<std::size_t>(i)];
    if (b == 0.0) continue;
    const double r = std::sqrt(a * a + b * b), cs = a / r, sn = b / r;
    a = r;
    b = 0.0;
    for (Index j = i - 1; j < q; ++j) {
      const double x = M(i - 1, j), y = M(i, j);
      M(i - 1, j) = cs * x + sn * y;
      M(i, j) = cs * y - sn * x;
    }
  }
  const double u0 = -c * w[0];
  for (Index j = 0; j < q; ++j) M(0, j) += u0 * g[static_cast<std::size_t>(j)];
  // Back to upper triangular: zero the subdiagonal top-down.
  for (Index i = 0; i + 1 < p; ++i) {
    const double a = M(i, i), b = M(i + 1, i);
    if (b == 0.0) continue;
    const double r = std::sqrt(a * a + b * b), cs = a / r, sn = b / r;
    for (Index j = i; j < q; ++j) {
      const double x = M(i, j), y = M(i + 1, j);
      M(i, j) = cs * x + sn * y;
      M(i + 1, j) = cs * y - sn * x;
    }
    M(i + 1, i) = 0.0;
  }
  // Keep a non-negative diagonal (the sign of a row of [R z] is free).
  for (Index i = 0; i < p; ++i)
    if (M(i, i) < 0.0)
      for (Index j = i; j < q; ++j) M(i, j) = -M(i, j);
}

double SquareRootRls::sigma2() const {
  const double dof = n1_ - static_cast<double>(p_);
  return dof > 0 ? rss_ / dof : std::numeric_limits<double>::quiet_NaN();
}

Matrix SquareRootRls::factor() const {
  Matrix R = Matrix::Zero(p_, p_);
  for (Index i = 0; i < p_; ++i)
    for (Index j = i; j < p_; ++j) R(i, j) = M(i, j);
  return R;
}

Vector SquareRootRls::covariance_diagonal() const {
  if (!started_) return Vector::Constant(p_, std::numeric_limits<double>::infinity());
  return inverse_gram_diagonal(factor());
}

Vector SquareRootRls::variance() const {
  const double ratio = n1_ > 0 ? n2_ / n1_ : 1.0;
  return covariance_diagonal() * (sigma2() * ratio);
}

Matrix SquareRootRls::covariance() const {
  if (!started_) return Matrix::Constant(p_, p_, std::numeric_limits<double>::infinity());
  const Matrix R = factor();
  const Matrix Ri = R.triangularView<Eigen::Upper>().solve(Matrix::Identity(p_, p_));
  return Ri * Ri.transpose();
}

double SquareRootRls::update_flops(Index p, AntiWindup a) {
  const double q = static_cast<double>(p);
  const double data = 3 * q * (q + 1) + 5 * q;  // p rotations of [phi' y]: 6 flops per pair, 5 per r, c, s
  const double solve = q * q;                    // back substitution
  const double misc = 2 * q;                     // a-priori error
  double forget = 0;
  if (a == AntiWindup::directional) {
    forget = q * (q + 1)            // w = R phi (triangular)
             + 3 * q + 3 * q * (q + 1) / 2.0 * 2 / 2  // normalise, g = w'[R z]
             + 6 * (q - 1) * (q + 2) / 2.0 * 2       // the two sweeps of rotations (rows of up to p+1)
             + 2 * (q + 1);                          // rank-one term
  } else {
    forget = q * (q + 3) / 2;  // [R z] times sqrt(lambda)
    if (a == AntiWindup::information_floor) {
      double floor_row = 0;    // average over the axis in turn
      for (Index j = 0; j < p; ++j) {
        const double m = static_cast<double>(p - j);
        floor_row += 3 * m * (m + 1) + 5 * m;
      }
      forget += floor_row / q + 3 * q;
    }
  }
  return forget + data + solve + misc;
}

}  // namespace fdi::estimation

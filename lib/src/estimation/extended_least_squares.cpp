#include "fdi/estimation/extended_least_squares.h"

#include <algorithm>
#include <stdexcept>

namespace fdi::estimation {

ExtendedLeastSquares::ExtendedLeastSquares(const ArmaxStructure& s, int nc_used, const RlsOptions& opt) {
  s.validate();
  if (nc_used < 0 || nc_used > s.nc) throw std::invalid_argument("ExtendedLeastSquares: nc_used outside [0, nc]");
  nab_ = s.size_ab();
  nc_ = nc_used;
  rls_ = SquareRootRls(nab_ + nc_, opt);
  eps_.assign(static_cast<std::size_t>(nc_), 0.0);
  phi_ = Vector::Zero(nab_ + nc_);
}

void ExtendedLeastSquares::reset() {
  rls_.reset();
  std::fill(eps_.begin(), eps_.end(), 0.0);
}

void ExtendedLeastSquares::push_noise(double e) {
  if (nc_ == 0) return;
  for (std::size_t j = eps_.size() - 1; j > 0; --j) eps_[j] = eps_[j - 1];
  eps_[0] = e;
}

double ExtendedLeastSquares::update(const double* phi_ab, double y) {
  for (Index i = 0; i < nab_; ++i) phi_(i) = phi_ab[i];
  for (int j = 0; j < nc_; ++j) phi_(nab_ + j) = eps_[static_cast<std::size_t>(j)];
  rls_.update(phi_, y);
  const double e = y - phi_.dot(rls_.theta());
  push_noise(e);
  return e;
}

void ExtendedLeastSquares::skip() { push_noise(0.0); }

}  // namespace fdi::estimation

#include "fdi/estimation/nlms.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "fdi/estimation/defaults.h"

namespace fdi::estimation {

Nlms::Nlms(Index p, const NlmsOptions& opt) {
  if (p < 1) throw std::invalid_argument("Nlms: the number of parameters must be >= 1");
  mu_ = opt.step > 0 ? opt.step : defaults::nlms_step;
  if (!(mu_ < 2.0)) throw std::invalid_argument("Nlms: the step must be in (0, 2)");
  eps_user_ = opt.regularization;
  theta_ = Vector::Zero(p);
}

void Nlms::reset() {
  theta_.setZero();
  mean_nn_ = 0.0;
  samples_ = 0;
}

double Nlms::update(const Eigen::Ref<const Vector>& phi, double y) {
  if (phi.size() != theta_.size()) throw std::invalid_argument("Nlms::update: phi has the wrong size");
  const double e = y - phi.dot(theta_);
  const double nn = phi.squaredNorm();
  ++samples_;
  mean_nn_ += (nn - mean_nn_) / static_cast<double>(samples_);
  const double eps = eps_user_ > 0 ? eps_user_
                                   : std::max(defaults::nlms_regularization_ratio * mean_nn_,
                                              std::numeric_limits<double>::min());
  theta_ += (mu_ * e / (eps + nn)) * phi;
  return e;
}

}  // namespace fdi::estimation

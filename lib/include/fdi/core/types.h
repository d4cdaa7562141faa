// Dense linear-algebra types used throughout the design engine (Eigen, column-major).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "fdi/core/eigen_instances.h"  // build time: the decompositions compiled once, in core

namespace fdi {

using Index = Eigen::Index;
using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using Complex = std::complex<double>;
using CMatrix = Eigen::MatrixXcd;
using CVector = Eigen::VectorXcd;

}  // namespace fdi

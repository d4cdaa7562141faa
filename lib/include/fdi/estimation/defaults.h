// The default rules of the estimation layer's options, in one place (the estimation layer's part
// of fdi/core/tolerance.h, kept here because that header belongs to the core layer).
//
// Every option below is "<= 0 means the default rule"; each rule is relative to a scale of the
// data, so results do not change when the signals are rescaled.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "fdi/core/tolerance.h"

namespace fdi::estimation::defaults {

// Batch least squares: a column of the pivoted R whose diagonal is below
//     tol::rank(N, p, max column norm of X)
// (SLICOT's N*p*eps rule with the toolbox floor 1e-10 relative) makes the parameter unidentifiable.
inline double ls_rank(long rows, long cols, double scale) { return tol::rank(rows, cols, scale); }

// Square-root RLS, prior information delta0 = 1e-6 * ||phi_1||^2 / p added on every axis with the
// first non-zero regressor phi_1 (a weak prior around theta = 0: the covariance starts at 1e6 times
// the inverse of the first sample's information).
inline constexpr double rls_prior_ratio = 1e-6;

// Square-root RLS information floor (forgetting factor < 1): the information of parameter i is kept
// above floor_i = floor_ratio * max over time of s_i, s_i <- lambda s_i + phi_i^2 (the diagonal
// information the data gave that axis), i.e. at least 1 % of the largest: P stays bounded
// (trace P <= sum_i 1/floor_i).
inline constexpr double rls_floor_ratio = 1e-2;

// NLMS: theta += mu e phi / (eps + phi'phi), eps = 1e-6 times the running mean of phi'phi
// (never below the smallest normal number), mu = 0.5.
inline constexpr double nlms_regularization_ratio = 1e-6;
inline constexpr double nlms_step = 0.5;

// Diagnosis: symptom when |theta_long - theta_short| > k sqrt(var_long + var_short), k = 3;
// "large" (++ / --) beyond large_factor = 3 times that threshold.
inline constexpr double threshold_factor = 3.0;
// The noise variance behind the thresholds is the long-horizon estimate, never below
// (sigma_floor_ratio * RMS of the set's target)^2 (noise-free data: rounding is not a symptom).
inline constexpr double sigma_floor_ratio = 1e-6;
inline constexpr double large_factor = 3.0;

// State-variable filter: bandwidth pi / (10 ts) rad/s (a tenth of the Nyquist frequency) and order
// (highest derivative used) + 1; the filter settles for 5 (order) / bandwidth seconds before the
// regression sets start estimating.
inline double svf_bandwidth(double ts) { return 3.14159265358979323846 / (10.0 * ts); }
inline constexpr double svf_settle_time_constants = 5.0;

// Indicators: two indicator values closer than this are a tie (their faults are candidates together).
inline constexpr double indicator_tie = 1e-9;

}  // namespace fdi::estimation::defaults

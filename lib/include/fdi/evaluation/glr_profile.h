// The fault signature of the GLR test for a fault of unknown size (runtime kind "glr" with a
// "profile", fdi/runtime/design.h; issue 19; Willsky & Jones, "A generalized likelihood ratio
// approach to the detection and estimation of jumps in linear systems", 1976): g_k, k = 0 .. W-1,
// the output of a discrete residual generator Q (inputs named y and u signals) for a unit step
// (f = 1) or a unit ramp (f = t - t0, seconds) of one fault of the plant from sample 0, zero
// initial states and u = 0:
//     y = Gf f   (the plant's column of the fault, ZOH at ts: f held over each sample, the rule of
//                 the scenario simulation, so a step is exact and a ramp is the staircase of its
//                 samples),
//     g_k = r_k, r = Q [y; 0]   (x[k+1] = A x + B v, r = C x + D v: the runtime's recursion).
// The controls are 0: for a generator that decouples u (Q [Gu; I] = 0) the response to the fault
// is the same in closed loop. For a whitened generator (fdi whiten, fdi design --method kalman) r
// is N(0, I) and white without faults, so under a fault nu f from sample k0, r_k = nu g_{k-k0} +
// N(0, I): each onset's GLR statistic is chi-square with 1 degree of freedom without a fault, and
// the least-squares size nu^ = sum g' r / sum |g|^2 has the standard error 1 / sqrt(sum |g|^2).
// Method: fdi::simulate of the plant's fault column (standardized first if a descriptor; c2d ZOH
// when continuous) and of Q. Cost O(W (n_plant^2 + n_Q^2)).
// Errors (API misuse, std::invalid_argument naming the argument): window 0 or above the runtime's
// kMaxEvaluationWindow, ts <= 0, a continuous generator or one of another ts, a plant without that
// fault input (group "f"), a discrete plant of another ts. A descriptor plant that cannot be made
// standard throws fdi::NumericalError.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "fdi/model/state_space.h"

namespace fdi {

enum class FaultShape { step, ramp };
const char* to_string(FaultShape shape);  // "step", "ramp"

// window x outputs: row k is g_k.
Matrix glr_fault_profile(const StateSpace& generator, const StateSpace& plant, std::string_view fault,
                         FaultShape shape, std::size_t window, double ts);

// The profile's scale without cancellation: max over k, i of sum_j |(Q_j y_j)_k(i)|, y_j the
// plant's output j under the same fault (step or ramp, window, ts) and Q_j the generator's
// response to that output alone. It has the profile's units (linear in the fault's units and
// independent of the outputs'), so profile / scale is a pure number; it is 0 when the generator
// reads no output that the fault moves. Same errors as glr_fault_profile; cost O(p_y) of its.
double glr_fault_profile_scale(const StateSpace& generator, const StateSpace& plant, std::string_view fault,
                               FaultShape shape, std::size_t window, double ts);

// True when the residual does not see the fault: max |g_k(i)| <= tol::fd_weak * scale (FDtol
// relative to glr_fault_profile_scale: the generator's output channels cancel the fault's, or
// the generator reads no output the fault moves, scale 0). Independent of the fault's units.
bool fault_profile_is_zero(const Matrix& profile, double scale);

}  // namespace fdi

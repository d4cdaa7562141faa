// Robustness of an exact residual generator to parameter uncertainty (Ho & Ossmann 2014, eqs. 8-9):
//
//     r = Q [Gu(D) Gd(D); I 0] [u; d] =: G_rD(D) [u; d],     gamma(Q) = max over the box of ||G_rD(D)||_inf
//
// for a generator Q designed at the nominal point D0 (where G_rD(D0) = 0), with the box of the
// uncertain parameters of the model file. gamma is the size of the fault-free residual that model
// uncertainty causes per unit of control/disturbance input, so smaller is more robust.
//
// Method: a lower bound first, then global optimisation over the box in coordinates scaled to
// [0, 1]^p, all by evaluating G_rD (one Model::evaluate, one series connection of order
// n_plant + n_Q, one hinf_norm, cf. AB13DD) per point. A series connection that is not stable (an
// unstable plant whose modes Q cancels) is first reduced by minimal_realization and the reduction
// certified (uncertainty_map); a norm whose status is not usable fails the search, one that is
// solved_inaccurate at the maximiser makes the result solved_inaccurate:
//  1. every vertex and the points of a coarse grid (`grid` points per parameter, ends included,
//     so the vertices are part of it when grid >= 2; at most `max_grid_points` points, else the
//     vertices and the centre only, and of more than `max_grid_points` vertices (2^p, p uncertain
//     parameters) a fixed sample of `max_grid_points`, said in `message`);
//  2. NLopt GN_DIRECT_L (Gablonsky-Kelley locally biased DIRECT), `budget` evaluations at most;
//  3. NLopt LN_BOBYQA from the best point found so far, `polish_budget` evaluations at most.
// The result is the largest value evaluated anywhere (so it never falls below the lower bound
// of step 1), with its point. DIRECT-L and BOBYQA are deterministic, so the result is a
// function of (model, Q, options) only: repeatable run to run and thread to thread. It is a
// lower bound of the true maximum that is tight when the optimisation converges; the gap is
// not certified (the box maximum of an H-inf norm is not concave).
// Also reported at the maximiser: the H-inf norm of each u/d input column of G_rD, i.e. which
// control or disturbance input carries the uncertainty into the residual.
//
// Cost: (vertices + grid + budget + polish_budget) evaluations, each O((n_plant + n_Q)^3).
// Errors: std::invalid_argument for a Q whose inputs are not the plant's reads [y; u] (by
// size), or non-positive budgets; a point where the model cannot be evaluated (NaN/Inf
// entry) gives status failed with the point in the message.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "fdi/core/status.h"
#include "fdi/model/model_file.h"
#include "fdi/synthesis/residual_generator.h"

namespace fdi {

struct RobustnessOptions {
  int budget = 300;            // evaluations of the DIRECT-L search (>= 1)
  int polish_budget = 60;      // evaluations of the BOBYQA polish (>= 0; 0: none)
  int grid = 3;                // grid points per parameter, ends included (>= 2)
  long max_grid_points = 4096; // larger grids are replaced by the vertices (at most this many) and the centre
  double x_rel_tol = 1e-6;     // stop when the step in the scaled box coordinates is below this
  // gamma <= zero_tol * scale (scale = ||Q||_inf ||[Gu Gd; I 0](D0)||_inf) is rounding level:
  // the residual reads parameter-free relations only (RobustnessResult::exact; never for an
  // infinite scale, i.e. an unstable plant). <= 0: 1e-10.
  double zero_tol = 0.0;
  // Checked between evaluations when non-null: true stops the search (status failed, "cancelled").
  const std::atomic<bool>* cancel = nullptr;
};

struct RobustnessResult {
  Status status = Status::not_run;
  std::string message;
  double gamma = 0.0;             // max over the box of ||G_rD(D)||_inf found
  Vector maximiser;               // the uncertain parameter values where gamma is attained
  double peak_frequency = 0.0;    // rad/s, of the H-inf norm at the maximiser
  double lower_bound = 0.0;       // max over the vertices and grid (step 1)
  double nominal = 0.0;           // ||G_rD(D0)||_inf: the exactness of the decoupling (about 0)
  double scale = 0.0;             // ||Q||_inf ||[Gu Gd; I 0](D0)||_inf, the size without cancellation
  bool exact = false;             // gamma at rounding level: no uncertainty reaches the residual
  long evaluations = 0;           // all points evaluated, steps 1-3
  // At the maximiser: ||column||_inf of G_rD per u/d input, their names and groups ("u"/"d").
  std::vector<std::string> inputs, input_groups;
  std::vector<double> input_gain;
  Index dominant_input = -1;      // the column with the largest gain (-1: no u/d inputs)
};

// G_rD at the uncertain parameter values `delta` (Model::parameters().uncertain_names() order):
// the map from the plant's u and d inputs to the residual of Q. A stable series connection is
// returned as built; an unstable one reduced to its minimal realization, whose frequency response
// at w = 0.1, 1, 10 rad/s (z = e^{0.25 j w}) must equal the unreduced one to 1e-8 relative, else
// NumericalError.
StateSpace uncertainty_map(const Model& model, const StateSpace& Q, const Vector& delta);

// gamma(Q) over the model's box.
RobustnessResult robustness_gamma(const Model& model, const StateSpace& Q, const RobustnessOptions& opt = {});

// The same search (steps 1-3) of max over the box of ||map(D)||_inf for any map of the uncertain
// parameters (e.g. a robust filter's error system, fdi/synthesis/robust_lmi.h), after evaluating
// `starts` (points of the box, uncertain_names() order; clamped into it), which then count towards
// lower_bound and evaluations. Fills status, message, gamma, maximiser, lower_bound, nominal and
// evaluations; scale, exact and the per-input gains are those of G_rD and stay unset.
using ParameterMap = std::function<StateSpace(const Vector& delta)>;
RobustnessResult robustness_gamma(const Model& model, const ParameterMap& map, const RobustnessOptions& opt,
                                  const std::vector<Vector>& starts = {});

}  // namespace fdi

// The structure of a linear model (fdi-model/1, CONTRACTS.md section 1):
//
//     E x' = A x + Bu u + Bd d + Bw w + Bf f        one equation per row:   dyn(x_i)
//        y = C x + Du u + Dd d + Dw w + Df f        one equation per output: out(y_k)
//     x'_j = d/dt x_j                               one differential constraint per state:
//                                                   der(x_j)
//
// Unknowns: the states x, their derivatives dot(x) (x[k+1] = next(x) in discrete time, with
// the constraint shift(x)), the disturbances d (and the noise inputs w if asked for). Known:
// the control inputs u and the outputs y. Faults: f. A variable enters an equation when its
// matrix entry is structurally nonzero: for a Model, nonzero at the nominal point or at any of
// `box_samples` seeded random points of the uncertainty box (an entry that vanishes only at
// special parameter values is kept; one that is zero for all parameters, like bT/rw - bT/rw,
// is not). Equation names: dyn(<state>) for a standard system (E = I), dyn<k> (1-based row)
// for a descriptor one; out(<output>); der(<state>) / shift(<state>).
//
// Faults in several equations (e.g. an actuator fault, which enters every equation its input
// enters) get an equation of their own, fault(f): sig(f) = f, with the unknown sig(f) in their
// equations (structural_model.h); decoupling such a fault is then leaving fault(f) out.
//
// Cost: one evaluation per sample point and O(entries) to build; sparse throughout.
#pragma once

#include <cstdint>
#include <vector>

#include "fdi/model/model_file.h"
#include "fdi/model/state_space.h"
#include "fdi/structure/structural_model.h"

namespace fdi {

// Default of ModelStructureOptions::zero_tolerance: an entry counts as zero when
// |a| <= 100 eps max|[E A B; C D]| (rounding noise of parameter expressions that cancel).
// [A rule for lib/include/fdi/core/tolerance.h; kept here while that header is not ours.]
double structural_zero_tolerance(double scale);

struct ModelStructureOptions {
  // Relative threshold for a structurally zero entry; <= 0: structural_zero_tolerance().
  double zero_tolerance = 0.0;
  // Random points of the uncertainty box (uniform, seeded) evaluated besides the nominal one
  // (Model overload only). Default 3; < 0 means the default, 0 only the nominal point.
  int box_samples = -1;
  std::uint64_t seed = 1;
  // Noise inputs w: ignored (the nominal structure, default) or unknowns like d.
  bool noise_as_unknown = false;
  // Faults in several equations: split (default) or left in each equation.
  bool split_faults = true;
};

// The structural model with its links to the state-space model. Ids are equation or variable
// ids of `model`; -1 where there is none.
struct ModelStructure {
  StructuralModel model;
  bool discrete = false;
  bool descriptor = false;
  std::vector<Index> state_equation;       // per row of A: dyn(.)
  std::vector<Index> output_equation;      // per output: out(.)
  std::vector<Index> derivative_equation;  // per state: der(.) / shift(.)
  std::vector<Index> state_variable;       // per state
  std::vector<Index> derivative_variable;  // per state: dot(.) / next(.)
  std::vector<Index> input_variable;       // per input of the state-space model (-1: w ignored)
  std::vector<Index> output_variable;      // per output (known)
  std::vector<Index> fault_input;          // per fault (f group order): its input index
  std::vector<Index> fault_equation;       // per fault: fault(f) if split, else its one equation
  std::vector<Index> fault_signal;         // per fault: sig(f), or -1 when not split
};

// The structure of a state-space model with grouped inputs (groups u, d, w, f; other groups
// are treated as u, known) from the nonzero pattern of its matrices.
ModelStructure model_structure(const StateSpace& sys, const ModelStructureOptions& options = {});
// The structure of a model file: the union of the patterns at the nominal point and at
// `box_samples` random points of the uncertainty box. Its name is the model's name.
ModelStructure model_structure(const Model& model, const ModelStructureOptions& options = {});

}  // namespace fdi

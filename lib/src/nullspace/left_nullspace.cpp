#include "fdi/nullspace/left_nullspace.h"

#include <algorithm>
#include <stdexcept>

#include "fdi/analysis/minimal_descriptor_realization.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/staircase.h"
#include "fdi/analysis/system_pencil.h"
#include "fdi/core/tolerance.h"

namespace fdi {

LeftNullspace left_nullspace(const StateSpace& g, const NullspaceOptions& opt) {
  LeftNullspace r;
  const Index p = g.num_outputs();
  const double scale = tol::scale_of(g.A(), g.E(), g.B(), g.C(), g.D());
  r.tol = opt.tol > 0 ? opt.tol : tol::rank(g.order() + p, g.order() + g.num_inputs(), scale);
  // The part the inputs do not reach would enlarge the left structure (an uncontrollable but
  // observable mode is a left index of S): remove it. A singular E: the finite and the infinite
  // uncontrollable parts (a nilpotent chain no input drives adds its length to a left index),
  // by the descriptor staircases; an invertible E (or E = I): the controllability staircase.
  StateSpace gc = g;
  if (g.order() > 0 && g.num_inputs() > 0) {
    bool e_ok = true;
    if (g.is_descriptor()) {
      Eigen::ColPivHouseholderQR<Matrix> qr(g.E());
      e_ok = qr.rank() == g.order();
    }
    StaircaseOptions so;
    so.tol = r.tol;
    if (e_ok) {
      const Staircase c = controllability_staircase(g, so);
      r.removed_uncontrollable = g.order() - c.reduced_order;
      gc = trailing_part(c.system, c.reduced_order);
    } else {
      const ControllablePart c = controllable_part(g, so);
      r.removed_uncontrollable = c.uncontrollable_finite + c.uncontrollable_infinite;
      r.removed_uncontrollable_infinite = c.uncontrollable_infinite;
      gc = c.system;
    }
  }
  PencilOptions po;
  po.tol = r.tol;
  const LeftStructure ls = left_structure(gc, po);
  r.normal_rank = ls.normal_rank;
  r.degrees = ls.left_indices;
  r.margin = ls.margin;
  const Index n = gc.order(), nl = ls.Al.rows(), q = ls.Cl.rows();
  // Columns of Q that belong to the output rows of the pencil (the last p).
  const Matrix Bl = ls.Ql.rightCols(p), Dl = ls.Qc.rightCols(p);
  (void)n;
  StateSpace basis(ls.Al, ls.El, Bl, ls.Cl, Dl, g.ts());
  basis.set_inputs(g.outputs());
  basis.set_outputs(numbered_signals("n", q, "r"));
  basis.set_states(numbered_signals("z", nl, "x"));
  r.basis = std::move(basis);
  return r;
}

}  // namespace fdi

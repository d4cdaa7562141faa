#include "fdi/analysis/minimal_plant.h"

#include "fdi/analysis/minimal_realization.h"

namespace fdi {

StateSpace minimal_plant(const Model& model, const StaircaseOptions& opt) {
  StateSpace plant = model.evaluate();
  if (!model.is_transfer()) return plant;
  StateSpace m = minimal_realization(plant, opt).system;
  m.set_states(numbered_signals("z", m.order(), "x"));
  return m;
}

}  // namespace fdi

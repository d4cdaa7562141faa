// Design per MSO set, end to end: each MSO set of the vehicle (designs/vehicle/model.toml) gives
// a linear sub-model (equation_submodel), handed to the exact fault detection synthesis
// (fdi/synthesis/exact_detection.h, the nullspace method) with every fault of the MSO set to
// detect. For 47 of the 52 sets a residual generator with exactly the structural signature
// exists; for the five whose residual is numerically the kinematic one (vehicle_test.cpp) the
// synthesis answers "no solution" and names as undetectable exactly the faults that structure
// promised and the numbers do not give.
#include <gtest/gtest.h>

#include <set>

#include "fdi/structure/diagnosability.h"
#include "fdi/structure/mso.h"
#include "fdi/structure/mso_submodel.h"
#include "fdi/structure/structure_file.h"
#include "fdi/synthesis/exact_detection.h"

namespace fdi {
namespace {

TEST(DesignPerMso, VehicleMsoSetsThroughTheNullspaceSynthesis) {
  const std::string file = FDI_SOURCE_DIR "/designs/vehicle/model.toml";
  const AnyStructure any = load_any_structure(file);
  const StateSpace sys = Model::load(file).evaluate();
  const MsoResult mso = find_mso(any.model);
  ASSERT_EQ(mso.sets.size(), 52u);
  int designed = 0, refused = 0;
  for (std::size_t t = 0; t < mso.sets.size(); ++t) {
    SCOPED_TRACE("MSO " + std::to_string(t));
    const StateSpace sub = equation_submodel(sys, any.linear, mso.sets[t]);
    const GenericSignature g = generic_signature(sub);
    std::set<std::string> numerical;
    const auto fi = sub.input_indices("f");
    for (std::size_t k = 0; k < fi.size(); ++k)
      if (g.detectable[k]) numerical.insert(sub.inputs()[static_cast<std::size_t>(fi[k])].name);
    DetectionOptions o;
    o.strong = false;
    const DetectionResult r = exact_fault_detection(fault_plant(sub), o);
    if (numerical.size() == fi.size()) {
      ASSERT_EQ(r.status, Status::solved) << r.message;
      for (int s : r.generator.signature) EXPECT_EQ(s, 1);
      EXPECT_LE(r.generator.order(), sub.order());
      EXPECT_LT(r.generator.decoupling_residual, 1e-8);
      ++designed;
    } else {
      EXPECT_EQ(r.status, Status::no_solution);
      std::set<std::string> promised;
      for (Index k : fi)
        if (!numerical.count(sub.inputs()[static_cast<std::size_t>(k)].name))
          promised.insert(sub.inputs()[static_cast<std::size_t>(k)].name);
      EXPECT_EQ(std::set<std::string>(r.undetectable.begin(), r.undetectable.end()), promised);
      ++refused;
    }
  }
  EXPECT_EQ(designed, 47);
  EXPECT_EQ(refused, 5);
}

}  // namespace
}  // namespace fdi

// The vehicle of Ho & Ossmann (vehicle dynamics FDI, 2014; ROboMObil): structural signatures next to the
// 67 numerical ones of the paper (the paper's count, and the signatures of its reconstructed
// model, cross-checked by an independent script, scripts/check_design_models.py).
//
//   1. The generic rank of the transfer matrices (generic_signatures) gives exactly the 67.
//   2. The structure of designs/vehicle/structure.toml (the physical equations) gives exactly
//      the 67 as structural signatures.
//   3. The structure read from the matrices of designs/vehicle/model.toml gives 71: it misses
//      000001110 and adds five. Every difference has one cause, the kinematic identity
//      a_y = v (beta' + r): in model.toml the a_y row and the beta' row carry the steering
//      columns in the same ratio 1 : v for every parameter value, so a combination of them
//      cancels both steering faults at once; structure takes the entries as independent and
//      cannot see that cancellation. Hence (a) the kinematic residual {f_beta, f_r, f_ay} is
//      numerical only, and (b) the five MSO sets whose residual numerically IS that kinematic
//      residual promise more faults structurally than the numbers give.
//   4. Design per MSO: every MSO set of model.toml gives a sub-model with exactly one
//      residual (numerical redundancy 1), whose numerical signature is the structural one or,
//      for exactly those five sets, the kinematic residual.
//   5. Structural isolability: only f_DB and f_axbar cannot be told apart (both only in the
//      axbar equation; parallel columns numerically too).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "fdi/structure/diagnosability.h"
#include "fdi/structure/mso.h"
#include "fdi/structure/mso_submodel.h"
#include "fdi/structure/structural_signatures.h"
#include "fdi/structure/structure_file.h"

namespace fdi {
namespace {

// The 67 signatures (column order f_deltaF f_deltaR f_TML f_TMR f_DB f_beta f_r f_ay f_axbar).
const char* const kPaper67 =
    "111111111 111111101 111111011 111111001 111110111 111110101 111110011 111101110 "
    "111101100 111101010 111101000 111100110 111100100 111100010 111011111 111011101 "
    "111011011 111011001 111010111 111010101 111010011 110111111 110111101 110111011 "
    "110111001 110110111 110110101 110110011 110001110 110001100 110001010 110000110 "
    "101111111 101111101 101111011 101110111 101101110 101101100 101101010 101100110 "
    "101011111 101011101 101011011 101010111 100111111 100111101 100111011 100110111 "
    "011111111 011111101 011111011 011110111 011101110 011101100 011101010 011100110 "
    "011011111 011011101 011011011 011010111 010111111 010111101 010111011 010110111 "
    "001111111 001110001 000001110";

std::set<std::string> paper() {
  std::istringstream s(kPaper67);
  std::set<std::string> out;
  for (std::string w; s >> w;) out.insert(w);
  return out;
}

std::set<std::string> as_bits(const std::vector<std::vector<std::uint8_t>>& rows) {
  std::set<std::string> out;
  for (const auto& r : rows) {
    std::string b;
    for (auto x : r) b += x ? '1' : '0';
    out.insert(b);
  }
  return out;
}

const std::string kVehicleDir = FDI_SOURCE_DIR "/designs/vehicle/";

TEST(Vehicle, GenericRankGivesThePapers67) {
  ASSERT_EQ(paper().size(), 67u);
  const StateSpace sys = Model::load(kVehicleDir + "model.toml").evaluate();
  const auto num = generic_signatures(sys);
  EXPECT_EQ(num.size(), 67u);
  EXPECT_EQ(as_bits(num), paper());
}

TEST(Vehicle, PhysicalStructureGivesThe67) {
  const StructuralModel m = load_structure(kVehicleDir + "structure.toml");
  const MsoResult mso = find_mso(m);
  ASSERT_EQ(mso.status, Status::solved);
  EXPECT_EQ(mso.redundancy, 4);
  EXPECT_EQ(as_bits(structural_signatures(m, mso.sets)), paper());
}

TEST(Vehicle, MatrixStructureDiffersOnlyByTheKinematicIdentity) {
  const AnyStructure any = load_any_structure(kVehicleDir + "model.toml");
  const StructuralModel& m = any.model;
  const MsoResult mso = find_mso(m);
  ASSERT_EQ(mso.status, Status::solved);
  EXPECT_EQ(mso.redundancy, 4);
  EXPECT_EQ(mso.sets.size(), 52u);
  const auto s = as_bits(structural_signatures(m, mso.sets));
  const auto p = paper();
  std::set<std::string> only_s, only_p;
  std::set_difference(s.begin(), s.end(), p.begin(), p.end(), std::inserter(only_s, only_s.end()));
  std::set_difference(p.begin(), p.end(), s.begin(), s.end(), std::inserter(only_p, only_p.end()));
  EXPECT_EQ(only_p, std::set<std::string>{"000001110"});
  EXPECT_EQ(only_s, (std::set<std::string>{"100001110", "010001110", "001101110", "001011111", "000111111"}));

  // Design per MSO: the sub-model of each MSO set, its numerical signature by generic rank.
  const StateSpace sys = Model::load(kVehicleDir + "model.toml").evaluate();
  const auto fsm = fault_signature_matrix(m, mso.sets);
  const Index ay = *m.find_equation("out(ay_m)"), dyn_beta = *m.find_equation("dyn(beta)");
  int differ = 0;
  for (std::size_t t = 0; t < mso.sets.size(); ++t) {
    const StateSpace sub = equation_submodel(sys, any.linear, mso.sets[t]);
    const GenericSignature g = generic_signature(sub);
    ASSERT_EQ(g.status, Status::solved);
    EXPECT_EQ(g.redundancy, 1) << "MSO " << t;
    std::set<std::string> structural, numerical;
    for (std::size_t k = 0; k < m.faults().size(); ++k)
      if (fsm[t][k]) structural.insert(m.variable_name(m.faults()[k]));
    const auto fi = sub.input_indices("f");
    for (std::size_t k = 0; k < fi.size(); ++k)
      if (g.detectable[k]) numerical.insert(sub.inputs()[static_cast<std::size_t>(fi[k])].name);
    // The sub-model's fault inputs are exactly the structural faults of the set.
    EXPECT_EQ(fi.size(), structural.size());
    EXPECT_TRUE(std::includes(structural.begin(), structural.end(), numerical.begin(), numerical.end()));
    if (numerical != structural) {
      ++differ;
      EXPECT_EQ(numerical, (std::set<std::string>{"f_beta", "f_r", "f_ay"})) << "MSO " << t;
      const auto& e = mso.sets[t];
      EXPECT_TRUE(std::binary_search(e.begin(), e.end(), ay) && std::binary_search(e.begin(), e.end(), dyn_beta));
    }
  }
  EXPECT_EQ(differ, 5);
}

TEST(Vehicle, IsolabilityOnlyBrakeAndAxbarTogether) {
  for (const char* file : {"model.toml", "structure.toml"}) {
    SCOPED_TRACE(file);
    const StructuralModel m = load_any_structure(kVehicleDir + file).model;
    const Diagnosability d = structural_diagnosability(m);
    const Index db = m.rank(*m.find_variable("f_DB")), ax = m.rank(*m.find_variable("f_axbar"));
    for (std::size_t i = 0; i < d.isolability.size(); ++i) {
      EXPECT_TRUE(d.detectable[i]);
      for (std::size_t j = 0; j < d.isolability.size(); ++j) {
        const bool pair = (static_cast<Index>(i) == db && static_cast<Index>(j) == ax) ||
                          (static_cast<Index>(i) == ax && static_cast<Index>(j) == db);
        EXPECT_EQ(d.isolability[i][j], i == j || pair ? 1 : 0) << i << "," << j;
      }
    }
    // The same from the MSO sets (CONTRACTS.md 8 definition).
    const Diagnosability t = diagnosability_of_tests(m, find_mso(m).sets);
    EXPECT_EQ(t.isolability, d.isolability);
    EXPECT_EQ(t.detectable, d.detectable);
  }
}

}  // namespace
}  // namespace fdi

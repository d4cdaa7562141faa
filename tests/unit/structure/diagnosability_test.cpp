// Structural detectability and isolability.
//
// Textbook examples, written here from the physics, with the expected results derived by hand
// in the comments (the definitions of CONTRACTS.md 8: a fault is isolable from another when
// some MSO set contains its equation but not the other's):
//   - a three-tank system in the form of the Linkoping toolbox example (Frisk, Krysander, Jung,
//     "A toolbox for analysis and design of model based diagnosis systems for large scale
//     models", IFAC World Congress 2017);
//   - a single tank with pump, outlet valve, level and outflow sensors, as in Blanke,
//     Kinnaert, Lunze, Staroswiecki, "Diagnosis and Fault-Tolerant Control", Springer, ch. 5.
// Random structures: the DM-based isolability equals the MSO-based definition, and the
// structural signatures (from the MSO sets) equal the DM-based ones for every decoupled set.
// Causality: MSO sets realisable only by integration, only by differentiation, or both.
#include <gtest/gtest.h>

#include <random>

#include "brute_force.h"
#include "fdi/structure/diagnosability.h"
#include "fdi/structure/dulmage_mendelsohn.h"
#include "fdi/structure/mso.h"
#include "fdi/structure/structural_signatures.h"
#include "fdi/structure/structure_file.h"

namespace fdi {
namespace {

// Three tanks in a row: flows q1 (tank 1 -> 2), q2 (2 -> 3), q3 (3 -> out), pressures p1..p3,
// inflow q0; sensors y1 = p1, y2 = q2, y3 = q0; faults in the three valves and three tanks.
const char* const kThreeTank = R"(
format = "fdi-structure/1"
name = "three tanks"
unknowns = ["p1", "p2", "p3", "q0", "q1", "q2", "q3"]
known = ["y1", "y2", "y3"]
faults = ["fV1", "fV2", "fV3", "fT1", "fT2", "fT3"]
[equations]
e1 = ["q1", "p1", "p2", "fV1"]     # q1 = (p1 - p2) / Rv1
e2 = ["q2", "p2", "p3", "fV2"]     # q2 = (p2 - p3) / Rv2
e3 = ["q3", "p3", "fV3"]           # q3 = p3 / Rv3
e4 = ["dp1", "q0", "q1", "fT1"]    # p1' = (q0 - q1) / C1
e5 = ["dp2", "q1", "q2", "fT2"]    # p2' = (q1 - q2) / C2
e6 = ["dp3", "q2", "q3", "fT3"]    # p3' = (q2 - q3) / C3
e7 = ["y1", "p1"]
e8 = ["y2", "q2"]
e9 = ["y3", "q0"]
[differential]
e10 = ["dp1", "p1"]
e11 = ["dp2", "p2"]
e12 = ["dp3", "p3"]
)";

TEST(Diagnosability, ThreeTanks) {
  const StructuralModel m = parse_structure(kThreeTank, "three_tank.toml");
  // 12 equations, 10 unknowns (p, q, dp), all over-determined: redundancy 2.
  const DmDecomposition dm = dulmage_mendelsohn(m);
  EXPECT_EQ(dm.redundancy, 2);
  EXPECT_EQ(dm.over_equations.size(), 12u);
  // By hand, with the DM criterion (f_i isolable from f_j iff eq(f_i) is in (M \ eq(f_j))+):
  //   M \ e1 is over-determined as a whole (p2 from e11 by integration): every fault isolable
  //     from fV1.
  //   M \ e2: p3, q3, dp3 only in e3, e6, e12, a square loop, so (M \ e2)+ =
  //     {e1 e4 e5 e7 e8 e9 e10 e11}: fV1, fT1, fT2 isolable from fV2; fV3, fT3 not.
  //   M \ e3 and M \ e6: the same over-determined part (q3 resp. q3, dp3, p3 lose their
  //     second equation): fV2 and fV3 / fT3 are not isolable from them.
  //   M \ e4 (q0 and dp1 left with one equation each: e9, e10 drop) and M \ e5 (dp2: e11
  //     drops) keep every other fault equation over-determined.
  // So {fV2, fV3, fT3} are pairwise not isolable and everything else is.
  const Diagnosability d = structural_diagnosability(m);
  const std::vector<std::vector<std::uint8_t>> want = {
      {1, 0, 0, 0, 0, 0},  // fV1
      {0, 1, 1, 0, 0, 1},  // fV2
      {0, 1, 1, 0, 0, 1},  // fV3
      {0, 0, 0, 1, 0, 0},  // fT1
      {0, 0, 0, 0, 1, 0},  // fT2
      {0, 1, 1, 0, 0, 1},  // fT3
  };
  EXPECT_EQ(d.isolability, want);
  EXPECT_EQ(d.detectable, std::vector<bool>(6, true));
  ASSERT_EQ(d.classes.size(), 4u);
  EXPECT_EQ(d.classes[1], (std::vector<Index>{1, 2, 5}));
  // The definition by MSO sets gives the same.
  const MsoResult mso = find_mso(m);
  EXPECT_EQ(diagnosability_of_tests(m, mso.sets).isolability, want);
}

// Single tank: h' = qi - qo, pump qi = u, valve qo = g(h), level y1 = h, outflow y2 = qo.
const char* const kTank = R"(
format = "fdi-structure/1"
name = "single tank"
unknowns = ["h", "qi", "qo"]
known = ["u", "y1", "y2"]
faults = ["f_pump", "f_valve", "f_level", "f_flow"]
[equations]
c1 = ["dh", "qi", "qo"]
c2 = ["qi", "u", "f_pump"]
c3 = ["qo", "h", "f_valve"]
m1 = ["y1", "h", "f_level"]
m2 = ["y2", "qo", "f_flow"]
[differential]
d1 = ["dh", "h"]
)";

TEST(Diagnosability, SingleTank) {
  const StructuralModel m = parse_structure(kTank, "tank.toml");
  // Redundancy 6 - 4 = 2. {c1, c2, d1} form one class (qi and dh have no other equation), so
  // the MSO sets are M minus one of the classes {c1 c2 d1}, {c3}, {m1}, {m2}:
  //   {c3 m1 m2}          valve level flow
  //   {c1 c2 d1 m1 m2}    pump level flow
  //   {c1 c2 c3 d1 m2}    pump valve flow
  //   {c1 c2 c3 d1 m1}    pump valve level
  // Every pair of faults is separated by one of them: full isolability.
  const MsoResult mso = find_mso(m);
  ASSERT_EQ(mso.sets.size(), 4u);
  const auto fsm = fault_signature_matrix(m, mso.sets);
  std::set<std::vector<std::uint8_t>> rows(fsm.begin(), fsm.end());
  EXPECT_EQ(rows, (std::set<std::vector<std::uint8_t>>{{0, 1, 1, 1}, {1, 0, 1, 1}, {1, 1, 0, 1}, {1, 1, 1, 0}}));
  const Diagnosability d = structural_diagnosability(m);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) EXPECT_EQ(d.isolability[i][j], i == j ? 1 : 0);
  // Without the outflow sensor: one MSO {c1 c2 c3 d1 m1}, the three faults in it not isolable
  // from each other, f_flow not detectable (its row all ones; the others are isolable from it).
  std::string text = kTank;
  const std::string m2 = "m2 = [\"y2\", \"qo\", \"f_flow\"]";
  text.replace(text.find(m2), m2.size(), "");
  const StructuralModel m1 = parse_structure(text, "tank1.toml");
  const Diagnosability d1 = structural_diagnosability(m1);
  EXPECT_EQ(d1.detectable, (std::vector<bool>{true, true, true, false}));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(d1.isolability[i], (std::vector<std::uint8_t>{1, 1, 1, 0}));
  EXPECT_EQ(d1.isolability[3], (std::vector<std::uint8_t>{1, 1, 1, 1}));
}

TEST(Diagnosability, Causality) {
  // {y = x, x' = u, der}: a residual by differentiating y, or by integrating u: both.
  StructuralModel a("a");
  const Index x = a.add_variable("x", VariableKind::unknown), dx = a.add_variable("dx", VariableKind::unknown);
  const Index y = a.add_variable("y", VariableKind::known), u = a.add_variable("u", VariableKind::known);
  a.add_equation("out", {y, x});
  a.add_equation("dyn", {dx, u});
  a.add_differential("der", dx, x);
  const std::vector<Index> all_a = {0, 1, 2};
  EXPECT_TRUE(mso_causality(a, all_a).integral);
  EXPECT_TRUE(mso_causality(a, all_a).derivative);
  // {y = x1 + x2, x1' = u, x2' = u}: x1 and x2 cannot be computed from y without integration
  // (y gives their sum only), so no derivative causality; integrating u gives both (up to
  // initial values, which structure does not see) and y checks them: integral causality.
  StructuralModel b("b");
  const Index x1 = b.add_variable("x1", VariableKind::unknown), x2 = b.add_variable("x2", VariableKind::unknown);
  const Index d1 = b.add_variable("d1", VariableKind::unknown), d2 = b.add_variable("d2", VariableKind::unknown);
  const Index yb = b.add_variable("y", VariableKind::known), ub = b.add_variable("u", VariableKind::known);
  b.add_equation("out", {yb, x1, x2});
  b.add_equation("dyn1", {d1, ub});
  b.add_equation("dyn2", {d2, ub});
  b.add_differential("der1", d1, x1);
  b.add_differential("der2", d2, x2);
  const std::vector<Index> all_b = {0, 1, 2, 3, 4};
  EXPECT_TRUE(mso_causality(b, all_b).integral);
  EXPECT_FALSE(mso_causality(b, all_b).derivative);
  // {dy = u, dy = d/dt y} with y measured: only by differentiating y (y is known, so the
  // constraint cannot integrate anything).
  StructuralModel c("c");
  const Index dy = c.add_variable("dy", VariableKind::unknown), yc = c.add_variable("y", VariableKind::known);
  const Index uc = c.add_variable("u", VariableKind::known);
  c.add_equation("dyn", {dy, uc});
  c.add_differential("der", dy, yc);
  const std::vector<Index> all_c = {0, 1};
  EXPECT_FALSE(mso_causality(c, all_c).integral);
  EXPECT_TRUE(mso_causality(c, all_c).derivative);
  // Tank with an inflow sensor and a level sensor: {c1, c3, d1, m3, m1} both ways (h from y1
  // and dh by differentiation, or h from the ODE h' = qi - g(h) and y1 checks it).
  StructuralModel t = parse_structure(kTank, "tank.toml");
  const Index qi = *t.find_variable("qi");
  const Index yq = t.add_variable("y3", VariableKind::known);
  const Index m3 = t.add_equation("m3", {qi, yq});
  std::vector<Index> ode = {*t.find_equation("c1"), *t.find_equation("c3"), *t.find_equation("d1"), m3,
                            *t.find_equation("m1")};
  std::sort(ode.begin(), ode.end());
  EXPECT_EQ(structural_redundancy(t, ode), 1);
  EXPECT_TRUE(mso_causality(t, ode).integral);
  EXPECT_TRUE(mso_causality(t, ode).derivative);
  // Restricting to integral / derivative causality can only lose isolability.
  for (Causality cs : {Causality::integral, Causality::derivative}) {
    DiagnosabilityOptions o;
    o.causality = cs;
    const Diagnosability dc = structural_diagnosability(t, o), dm = structural_diagnosability(t);
    for (std::size_t i = 0; i < dc.isolability.size(); ++i)
      for (std::size_t j = 0; j < dc.isolability.size(); ++j) EXPECT_GE(dc.isolability[i][j], dm.isolability[i][j]);
  }
  EXPECT_THROW(mso_causality(t, std::vector<Index>{*t.find_equation("c1")}), std::invalid_argument);
}

TEST(Diagnosability, DmEqualsMsoDefinitionOnRandomStructures) {
  std::mt19937_64 g(31);
  for (int trial = 0; trial < 100; ++trial) {
    std::uniform_int_distribution<int> ne(3, 12), nf(1, 5);
    const int e = ne(g);
    std::uniform_int_distribution<int> nx(1, e - 1);
    const StructuralModel m = test::random_structure(g, e, nx(g), 3, nf(g));
    const Diagnosability a = structural_diagnosability(m);
    const Diagnosability b = diagnosability_of_tests(m, find_mso(m).sets);
    EXPECT_EQ(a.detectable, b.detectable) << trial;
    EXPECT_EQ(a.isolability, b.isolability) << trial;
  }
}

TEST(Diagnosability, StructuralSignaturesEqualDecouplingByDm) {
  // For every set D of faults: the signature of (M \ eq(D))+ ; collected without duplicates.
  std::mt19937_64 g(77);
  for (int trial = 0; trial < 100; ++trial) {
    const StructuralModel m = test::random_structure(g, 12, 7, 3, 5);
    const auto feq = m.fault_equations();
    const std::size_t nf = feq.size();
    std::set<std::vector<std::uint8_t>> want;
    for (std::uint32_t D = 0; D < (1u << nf); ++D) {
      std::vector<char> out(static_cast<std::size_t>(m.num_equations()), 0);
      for (std::size_t k = 0; k < nf; ++k)
        if (D & (1u << k))
          for (Index e : feq[k]) out[static_cast<std::size_t>(e)] = 1;
      std::vector<Index> rest;
      for (Index e = 0; e < m.num_equations(); ++e)
        if (!out[static_cast<std::size_t>(e)]) rest.push_back(e);
      const auto plus = overdetermined_part(m, rest);
      std::vector<std::uint8_t> s(nf, 0);
      bool any = false;
      for (std::size_t k = 0; k < nf; ++k)
        for (Index e : feq[k])
          if (std::binary_search(plus.equations.begin(), plus.equations.end(), e)) s[k] = 1, any = true;
      if (any) want.insert(s);
    }
    const auto got = structural_signatures(m, find_mso(m).sets);
    EXPECT_EQ(std::set<std::vector<std::uint8_t>>(got.begin(), got.end()), want) << trial;
    EXPECT_EQ(got.size(), want.size());
  }
}

}  // namespace
}  // namespace fdi

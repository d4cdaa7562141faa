// Sensor placement: minimal sensor sets for detectability and isolability.
//   - The single tank with only a level sensor (hand-derived: {qo} or {h, qi}).
//   - Seeded random structures against brute force: every subset of the candidates is checked
//     by adding its sensors and recomputing diagnosability (with_sensors + DM), and the minimal
//     successful subsets must be exactly the returned sets. Both methods (hitting sets when the
//     bases are not under-determined, the exhaustive search otherwise) are exercised.
//   - minimal_hitting_sets against brute force.
#include <gtest/gtest.h>

#include <random>

#include "brute_force.h"
#include "fdi/structure/diagnosability.h"
#include "fdi/structure/sensor_placement.h"
#include "fdi/structure/structure_file.h"

namespace fdi {
namespace {

TEST(SensorPlacement, SingleTankWithOnlyALevelSensor) {
  const StructuralModel m = parse_structure(R"(
format = "fdi-structure/1"
unknowns = ["h", "qi", "qo"]
known = ["u", "y1"]
faults = ["f_pump", "f_valve", "f_level"]
[equations]
c1 = ["dh", "qi", "qo"]
c2 = ["qi", "u", "f_pump"]
c3 = ["qo", "h", "f_valve"]
m1 = ["y1", "h", "f_level"]
[differential]
d1 = ["dh", "h"]
)",
                                            "tank.toml");
  SensorPlacementOptions o;
  o.goal = SensorGoal::detectability;
  const auto det = sensor_placement(m, o);
  EXPECT_EQ(det.sets, std::vector<std::vector<Index>>{{}});  // all detectable already
  // Isolability, by hand: measuring qo gives back the outflow sensor (full isolability);
  // measuring h separates the level fault, qi the pump, and only both together also separate
  // pump from valve; h or qi alone do not.
  o.goal = SensorGoal::isolability;
  const auto iso = sensor_placement(m, o);
  ASSERT_EQ(iso.status, Status::solved);
  const Index h = *m.find_variable("h"), qi = *m.find_variable("qi"), qo = *m.find_variable("qo");
  EXPECT_EQ(iso.sets, (std::vector<std::vector<Index>>{{qo}, {h, qi}}));
  EXPECT_TRUE(iso.never_isolable.empty());
  const auto full = structural_diagnosability(with_sensors(m, std::vector<Index>{qo}));
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(full.isolability[i][j], i == j ? 1 : 0);
}

// Which requirements a sensor set meets, by recomputing diagnosability of the augmented model.
bool meets_all(const StructuralModel& m, const std::vector<Index>& sensors, SensorGoal goal,
               const Diagnosability& best) {
  const Diagnosability d = structural_diagnosability(with_sensors(m, sensors));
  const std::size_t nf = m.faults().size();
  for (std::size_t i = 0; i < nf; ++i) {
    if (best.detectable[i] && !d.detectable[i]) return false;
    if (goal == SensorGoal::isolability)
      for (std::size_t j = 0; j < nf; ++j)
        if (i != j && !best.isolability[i][j] && d.isolability[i][j]) return false;
  }
  return true;
}

TEST(SensorPlacement, RandomStructuresAgainstBruteForce) {
  std::mt19937_64 g(4242);
  int hitting = 0, search = 0;
  for (int trial = 0; trial < 80; ++trial) {
    std::uniform_int_distribution<int> ne(3, 9), nf(1, 4);
    const int e = ne(g);
    std::uniform_int_distribution<int> nx(e / 2, e + 2);
    const StructuralModel m = test::random_structure(g, e, nx(g), 3, nf(g));
    const auto C = m.sensor_candidates();
    if (C.size() > 8) continue;
    for (SensorGoal goal : {SensorGoal::detectability, SensorGoal::isolability}) {
      SensorPlacementOptions o;
      o.goal = goal;
      const auto r = sensor_placement(m, o);
      ASSERT_EQ(r.status, Status::solved);
      (r.hitting_sets ? hitting : search)++;
      // The best achievable: all candidates measured.
      const Diagnosability best = structural_diagnosability(with_sensors(m, C));
      std::vector<std::vector<Index>> want;
      for (std::uint32_t mask = 0; mask < (1u << C.size()); ++mask) {
        std::vector<Index> S;
        for (std::size_t k = 0; k < C.size(); ++k)
          if (mask & (1u << k)) S.push_back(C[k]);
        if (!meets_all(m, S, goal, best)) continue;
        bool minimal = true;
        for (std::size_t k = 0; k < S.size() && minimal; ++k) {
          std::vector<Index> T = S;
          T.erase(T.begin() + static_cast<std::ptrdiff_t>(k));
          minimal = !meets_all(m, T, goal, best);
        }
        if (minimal) want.push_back(S);
      }
      std::sort(want.begin(), want.end(), [](const auto& a, const auto& b) {
        return a.size() != b.size() ? a.size() < b.size() : a < b;
      });
      EXPECT_EQ(r.sets, want) << "trial " << trial << (goal == SensorGoal::isolability ? " isolability" : " detectability")
                              << (r.hitting_sets ? " (hitting sets)" : " (search)");
    }
  }
  EXPECT_GT(hitting, 15);
  EXPECT_GT(search, 15);
}

TEST(SensorPlacement, MinimalHittingSetsAgainstBruteForce) {
  std::mt19937_64 g(8);
  for (int trial = 0; trial < 200; ++trial) {
    std::uniform_int_distribution<int> nsets(0, 5), size(1, 4), elem(0, 7);
    std::vector<std::vector<Index>> F(static_cast<std::size_t>(nsets(g)));
    for (auto& s : F) {
      const int k = size(g);
      for (int t = 0; t < k; ++t) s.push_back(elem(g));
    }
    std::vector<std::vector<Index>> want;
    for (std::uint32_t mask = 0; mask < 256; ++mask) {
      auto hits = [&](std::uint32_t msk) {
        for (const auto& s : F) {
          bool h = false;
          for (Index x : s) h = h || (msk & (1u << x));
          if (!h) return false;
        }
        return true;
      };
      if (!hits(mask)) continue;
      bool minimal = true;
      for (int b = 0; b < 8; ++b)
        if ((mask & (1u << b)) && hits(mask & ~(1u << b))) minimal = false;
      if (!minimal) continue;
      std::vector<Index> S;
      for (int b = 0; b < 8; ++b)
        if (mask & (1u << b)) S.push_back(b);
      want.push_back(S);
    }
    std::sort(want.begin(), want.end(), [](const auto& a, const auto& b) {
      return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
    EXPECT_EQ(minimal_hitting_sets(F), want) << trial;
  }
  EXPECT_EQ(minimal_hitting_sets({{1, 2}, {}}), std::vector<std::vector<Index>>{});
}

}  // namespace
}  // namespace fdi

// The Dulmage-Mendelsohn decomposition (cs_dmperm) against definitions checked by brute force
// on seeded random sparse structures:
//   structural rank       = size of a maximum matching found by exhaustive search;
//   M+ (over-determined)  = the equations some maximum matching leaves out
//                           (removing one does not lower the matching size);
//   X- (under-determined) = the unknowns some maximum matching leaves out;
//   M- = the equations that contain an unknown of X-;  X+ = the unknowns of M+;
//   Hall components: square, block upper triangular in the returned order, each one strongly
//   connected in its matched graph (transitive closure by Warshall's algorithm).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "brute_force.h"
#include "fdi/structure/dulmage_mendelsohn.h"

namespace fdi {
namespace {

using test::Pattern;

std::set<Index> as_set(const std::vector<Index>& v) { return {v.begin(), v.end()}; }

void check_against_brute_force(const StructuralModel& m, const DmDecomposition& d) {
  std::vector<Index> all;
  for (Index e = 0; e < m.num_equations(); ++e) all.push_back(e);
  // Columns: every unknown of the model (also those in no equation).
  const auto& X = m.unknowns();
  const int nx = static_cast<int>(X.size());
  Pattern P;
  for (Index e : all) {
    std::vector<int> r;
    for (Index v : m.unknowns_of(e)) r.push_back(static_cast<int>(m.rank(v)));
    P.push_back(r);
  }
  const int nu = test::brute_matching(P, nx);
  ASSERT_EQ(d.structural_rank, nu);
  ASSERT_EQ(d.redundancy, m.num_equations() - nu);

  std::set<Index> over, under_x;
  for (Index e : all) {
    Pattern Q = P;
    Q.erase(Q.begin() + e);
    if (test::brute_matching(Q, nx) == nu) over.insert(e);
  }
  for (int c = 0; c < nx; ++c) {
    Pattern Q = P;
    for (auto& r : Q) r.erase(std::remove(r.begin(), r.end(), c), r.end());
    if (test::brute_matching(Q, nx) == nu) under_x.insert(X[static_cast<std::size_t>(c)]);
  }
  EXPECT_EQ(as_set(d.over_equations), over);
  EXPECT_EQ(as_set(d.under_unknowns), under_x);
  std::set<Index> under_e, over_x;
  for (Index e : all)
    for (Index v : m.unknowns_of(e)) {
      if (under_x.count(v)) under_e.insert(e);
      if (over.count(e)) over_x.insert(v);
    }
  EXPECT_EQ(as_set(d.under_equations), under_e);
  EXPECT_EQ(as_set(d.over_unknowns), over_x);
  EXPECT_EQ(d.just_equations.size(), d.just_unknowns.size());
  EXPECT_EQ(d.under_equations.size() + d.just_equations.size() + d.over_equations.size(),
            static_cast<std::size_t>(m.num_equations()));
  EXPECT_EQ(d.under_unknowns.size() + d.just_unknowns.size() + d.over_unknowns.size(), X.size());

  // The matching: one unknown per matched equation, each used once, |matched| = rank.
  std::set<Index> used;
  Index matched = 0;
  for (std::size_t k = 0; k < d.row_order.size(); ++k) {
    const Index x = d.matched_unknown[k];
    if (x < 0) continue;
    ++matched;
    const auto u = m.unknowns_of(d.row_order[k]);
    EXPECT_TRUE(std::find(u.begin(), u.end(), x) != u.end());
    EXPECT_TRUE(used.insert(x).second);
  }
  EXPECT_EQ(matched, nu);

  // Hall components.
  std::set<Index> hall_e, hall_x;
  std::vector<int> block_of(static_cast<std::size_t>(m.num_variables()), -1);
  for (std::size_t b = 0; b < d.hall.size(); ++b) {
    ASSERT_EQ(d.hall[b].equations.size(), d.hall[b].unknowns.size());
    for (Index e : d.hall[b].equations) hall_e.insert(e);
    for (Index x : d.hall[b].unknowns) {
      hall_x.insert(x);
      block_of[static_cast<std::size_t>(x)] = static_cast<int>(b);
    }
  }
  EXPECT_EQ(hall_e, as_set(d.just_equations));
  EXPECT_EQ(hall_x, as_set(d.just_unknowns));
  for (std::size_t b = 0; b < d.hall.size(); ++b) {
    const auto& H = d.hall[b];
    for (Index e : H.equations)
      for (Index v : m.unknowns_of(e)) {
        // Block upper triangular: only unknowns of this or later components, or of X+.
        const int bv = block_of[static_cast<std::size_t>(v)];
        EXPECT_TRUE(over_x.count(v) || bv >= static_cast<int>(b))
            << "component " << b << " uses " << m.variable_name(v);
      }
    // Irreducible: the matched graph of the component is strongly connected. Pair k is
    // (equations[k], unknowns[k]); edge k -> l when equation k uses unknown l.
    const std::size_t n = H.equations.size();
    std::vector<std::vector<char>> R(n, std::vector<char>(n, 0));
    for (std::size_t k = 0; k < n; ++k) {
      const auto u = m.unknowns_of(H.equations[k]);
      EXPECT_TRUE(std::find(u.begin(), u.end(), H.unknowns[k]) != u.end()) << "not a matching";
      for (std::size_t l = 0; l < n; ++l)
        R[k][l] = k == l || std::find(u.begin(), u.end(), H.unknowns[l]) != u.end();
    }
    for (std::size_t t = 0; t < n; ++t)
      for (std::size_t k = 0; k < n; ++k)
        for (std::size_t l = 0; l < n; ++l) R[k][l] = R[k][l] || (R[k][t] && R[t][l]);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t l = 0; l < n; ++l) EXPECT_TRUE(R[k][l]) << "component " << b << " reducible";
  }
}

TEST(DulmageMendelsohn, RandomSparseStructuresAgainstBruteForce) {
  std::mt19937_64 g(20240901);
  for (int trial = 0; trial < 300; ++trial) {
    std::uniform_int_distribution<int> ne(1, 11), nx(1, 10), nv(1, 3);
    const int e = ne(g), x = nx(g);
    const StructuralModel m = test::random_structure(g, e, x, nv(g));
    SCOPED_TRACE("trial " + std::to_string(trial));
    check_against_brute_force(m, dulmage_mendelsohn(m));
    if (HasFatalFailure()) return;
  }
}

TEST(DulmageMendelsohn, SeedDoesNotChangeTheDecomposition) {
  std::mt19937_64 g(7);
  for (int trial = 0; trial < 50; ++trial) {
    const StructuralModel m = test::random_structure(g, 30, 25, 3);
    const DmDecomposition a = dulmage_mendelsohn(m), b = dulmage_mendelsohn(m, DmOptions{-1}),
                          c = dulmage_mendelsohn(m, DmOptions{trial + 1});
    for (const DmDecomposition* d : {&b, &c}) {
      EXPECT_EQ(as_set(a.over_equations), as_set(d->over_equations));
      EXPECT_EQ(as_set(a.under_unknowns), as_set(d->under_unknowns));
      EXPECT_EQ(a.hall.size(), d->hall.size());
      std::set<std::set<Index>> ha, hd;
      for (const auto& h : a.hall) ha.insert(as_set(h.equations));
      for (const auto& h : d->hall) hd.insert(as_set(h.equations));
      EXPECT_EQ(ha, hd);
    }
  }
}

TEST(DulmageMendelsohn, SubsetAndDegenerateCases) {
  StructuralModel m("small");
  const Index x1 = m.add_variable("x1", VariableKind::unknown);
  const Index x2 = m.add_variable("x2", VariableKind::unknown);
  const Index y = m.add_variable("y", VariableKind::known);
  m.add_equation("e1", {x1, y});
  m.add_equation("e2", {x1, x2});
  m.add_equation("e3", {x2, y});
  m.add_equation("e4", {y});
  const DmDecomposition d = dulmage_mendelsohn(m);
  EXPECT_EQ(d.redundancy, 2);
  EXPECT_EQ(d.over_equations.size(), 4u);
  // A subset: {e2} alone is under-determined (two unknowns, one equation).
  const std::vector<Index> sub = {1};
  const DmDecomposition s = dulmage_mendelsohn(m, sub);
  EXPECT_EQ(s.under_equations, sub);
  EXPECT_EQ(s.under_unknowns.size(), 2u);
  EXPECT_EQ(s.redundancy, 0);
  // Only e4: no unknowns, redundancy 1.
  const std::vector<Index> known_only = {3};
  EXPECT_EQ(dulmage_mendelsohn(m, known_only).redundancy, 1);
  EXPECT_EQ(structural_redundancy(m, std::vector<Index>{}), 0);
  EXPECT_THROW(dulmage_mendelsohn(m, std::vector<Index>{0, 0}), std::invalid_argument);
  EXPECT_THROW(dulmage_mendelsohn(m, std::vector<Index>{9}), std::invalid_argument);
}

}  // namespace
}  // namespace fdi

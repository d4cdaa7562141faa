// Independent references for the structure tests: maximum matching by exhaustive search over
// rows (memoised on the set of used columns) and by a plain Kuhn augmenting-path search,
// redundancy, and MSO sets straight from their definition by enumerating every subset.
// Exponential, for small structures only.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <vector>

#include "fdi/structure/structural_model.h"

namespace fdi::test {

// rows[k] = the columns (0..n-1) of row k.
using Pattern = std::vector<std::vector<int>>;

// Size of a maximum matching: best(k, used) = max over leaving row k out or matching it to a
// free column; memoised on (k, used) with used a bit mask (n <= 30).
inline int brute_matching(const Pattern& rows, int n) {
  std::map<std::pair<int, std::uint32_t>, int> memo;
  auto best = [&](auto&& self, int k, std::uint32_t used) -> int {
    if (k == static_cast<int>(rows.size())) return 0;
    const auto key = std::make_pair(k, used);
    if (auto it = memo.find(key); it != memo.end()) return it->second;
    int b = self(self, k + 1, used);
    for (int c : rows[static_cast<std::size_t>(k)])
      if (!(used & (1u << c))) b = std::max(b, 1 + self(self, k + 1, used | (1u << c)));
    memo[key] = b;
    return b;
  };
  (void)n;
  return best(best, 0, 0u);
}

// Size of a maximum matching by Kuhn's augmenting paths (a second, simple implementation,
// independent of the library's; used where brute force would be too slow).
inline int kuhn_matching(const Pattern& rows, int n) {
  std::vector<int> match(static_cast<std::size_t>(n), -1);
  int size = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    auto dfs = [&](auto&& self, int row) -> bool {
      for (int c : rows[static_cast<std::size_t>(row)]) {
        if (seen[static_cast<std::size_t>(c)]) continue;
        seen[static_cast<std::size_t>(c)] = 1;
        if (match[static_cast<std::size_t>(c)] < 0 || self(self, match[static_cast<std::size_t>(c)])) {
          match[static_cast<std::size_t>(c)] = row;
          return true;
        }
      }
      return false;
    };
    if (dfs(dfs, static_cast<int>(r))) ++size;
  }
  return size;
}

// The pattern of a set of equations of a model over the unknowns that appear in them.
inline Pattern pattern_of(const StructuralModel& m, const std::vector<Index>& eqs, std::vector<Index>* cols = nullptr) {
  std::vector<Index> ids;
  for (Index e : eqs)
    for (Index v : m.unknowns_of(e)) ids.push_back(v);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  Pattern p;
  for (Index e : eqs) {
    std::vector<int> r;
    for (Index v : m.unknowns_of(e))
      r.push_back(static_cast<int>(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin()));
    p.push_back(r);
  }
  if (cols) *cols = ids;
  return p;
}

// Redundancy |E| - (maximum matching) of a set of equations (Kuhn's matching).
inline int brute_redundancy(const StructuralModel& m, const std::vector<Index>& eqs) {
  std::vector<Index> cols;
  const Pattern p = pattern_of(m, eqs, &cols);
  return static_cast<int>(eqs.size()) - kuhn_matching(p, static_cast<int>(cols.size()));
}

// Every MSO set by definition: redundancy 1, and 0 after removing any one equation.
// Enumerates all subsets of the (<= 20) equations.
inline std::vector<std::vector<Index>> brute_mso(const StructuralModel& m) {
  const int ne = static_cast<int>(m.num_equations());
  std::vector<std::vector<Index>> out;
  for (std::uint32_t mask = 1; mask < (1u << ne); ++mask) {
    std::vector<Index> E;
    for (int k = 0; k < ne; ++k)
      if (mask & (1u << k)) E.push_back(k);
    if (brute_redundancy(m, E) != 1) continue;
    bool minimal = true;
    for (std::size_t k = 0; k < E.size() && minimal; ++k) {
      std::vector<Index> F = E;
      F.erase(F.begin() + static_cast<std::ptrdiff_t>(k));
      minimal = brute_redundancy(m, F) == 0;
    }
    if (minimal) out.push_back(E);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A seeded random structure: `ne` equations over `nx` unknowns, each equation with 1..max_vars
// unknowns, plus `nf` faults in random single equations and a known signal in some.
inline StructuralModel random_structure(std::mt19937_64& g, int ne, int nx, int max_vars, int nf = 0) {
  StructuralModel m("random");
  std::vector<Index> x, f;
  for (int k = 0; k < nx; ++k) x.push_back(m.add_variable("x" + std::to_string(k + 1), VariableKind::unknown));
  const Index y = m.add_variable("y", VariableKind::known);
  for (int k = 0; k < nf; ++k) f.push_back(m.add_variable("f" + std::to_string(k + 1), VariableKind::fault));
  std::uniform_int_distribution<int> nv(1, max_vars), pick(0, nx - 1), coin(0, 2);
  std::vector<std::vector<Index>> rows(static_cast<std::size_t>(ne));
  for (int e = 0; e < ne; ++e) {
    const int k = nv(g);
    for (int t = 0; t < k; ++t) rows[static_cast<std::size_t>(e)].push_back(x[static_cast<std::size_t>(pick(g))]);
    if (coin(g) == 0) rows[static_cast<std::size_t>(e)].push_back(y);
  }
  std::uniform_int_distribution<int> pe(0, ne - 1);
  for (int k = 0; k < nf; ++k) rows[static_cast<std::size_t>(pe(g))].push_back(f[static_cast<std::size_t>(k)]);
  for (int e = 0; e < ne; ++e) m.add_equation("e" + std::to_string(e + 1), rows[static_cast<std::size_t>(e)]);
  return m;
}

}  // namespace fdi::test

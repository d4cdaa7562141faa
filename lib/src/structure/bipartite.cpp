#include "bipartite.h"

#include <algorithm>

namespace fdi::detail {

void Graph::finish() {
  cptr.assign(static_cast<std::size_t>(cols) + 1, 0);
  for (int c : radj) ++cptr[static_cast<std::size_t>(c) + 1];
  for (int c = 0; c < cols; ++c) cptr[static_cast<std::size_t>(c) + 1] += cptr[static_cast<std::size_t>(c)];
  cadj.assign(radj.size(), 0);
  std::vector<int> next(cptr.begin(), cptr.end() - 1);
  for (int r = 0; r < rows; ++r)
    for (int c : row(r)) cadj[static_cast<std::size_t>(next[static_cast<std::size_t>(c)]++)] = r;
}

Graph make_graph(const StructuralModel& m, std::span<const Index> equations, std::vector<Index>* unknown_ids) {
  std::vector<int> col_of(static_cast<std::size_t>(m.num_variables()), -1);
  std::vector<Index> ids;
  for (Index e : equations)
    for (Index v : m.unknowns_of(e))
      if (col_of[static_cast<std::size_t>(v)] < 0) {
        col_of[static_cast<std::size_t>(v)] = 0;
        ids.push_back(v);
      }
  std::sort(ids.begin(), ids.end());
  for (std::size_t j = 0; j < ids.size(); ++j) col_of[static_cast<std::size_t>(ids[j])] = static_cast<int>(j);
  Graph g;
  g.rows = static_cast<int>(equations.size());
  g.cols = static_cast<int>(ids.size());
  for (Index e : equations) {
    for (Index v : m.unknowns_of(e)) g.radj.push_back(col_of[static_cast<std::size_t>(v)]);
    g.rptr.push_back(static_cast<int>(g.radj.size()));
  }
  g.finish();
  if (unknown_ids) *unknown_ids = std::move(ids);
  return g;
}

namespace {
bool enabled(std::span<const char> disabled, int r) {
  return disabled.empty() || !disabled[static_cast<std::size_t>(r)];
}
}  // namespace

bool augment_from_column(const Graph& g, Matching& mt, int c0, std::span<const char> disabled) {
  // Breadth-first search over columns. A column c2 is reached through the row r matched to it;
  // reached_by[c2] = r, and scanned_from[r] = the column whose list contained r.
  std::vector<int> reached_by(static_cast<std::size_t>(g.cols), -2);
  std::vector<int> scanned_from(static_cast<std::size_t>(g.rows), -1);
  std::vector<int> queue{c0};
  reached_by[static_cast<std::size_t>(c0)] = -1;
  for (std::size_t h = 0; h < queue.size(); ++h) {
    const int c = queue[h];
    for (int r : g.col(c)) {
      if (!enabled(disabled, r) || scanned_from[static_cast<std::size_t>(r)] >= 0) continue;
      const int c2 = mt.row_match[static_cast<std::size_t>(r)];
      if (c2 == c) continue;
      scanned_from[static_cast<std::size_t>(r)] = c;
      if (c2 < 0) {
        // Augment along the path back to c0: each row takes the column it was scanned from.
        int row = r;
        while (row >= 0) {
          const int col = scanned_from[static_cast<std::size_t>(row)];
          const int up = reached_by[static_cast<std::size_t>(col)];
          mt.row_match[static_cast<std::size_t>(row)] = col;
          mt.col_match[static_cast<std::size_t>(col)] = row;
          row = up;
        }
        ++mt.size;
        return true;
      }
      if (reached_by[static_cast<std::size_t>(c2)] == -2) {
        reached_by[static_cast<std::size_t>(c2)] = r;
        queue.push_back(c2);
      }
    }
  }
  return false;
}

Matching maximum_matching(const Graph& g, std::span<const char> disabled) {
  Matching mt;
  mt.row_match.assign(static_cast<std::size_t>(g.rows), -1);
  mt.col_match.assign(static_cast<std::size_t>(g.cols), -1);
  // Greedy start.
  for (int r = 0; r < g.rows; ++r) {
    if (!enabled(disabled, r)) continue;
    for (int c : g.row(r))
      if (mt.col_match[static_cast<std::size_t>(c)] < 0) {
        mt.col_match[static_cast<std::size_t>(c)] = r;
        mt.row_match[static_cast<std::size_t>(r)] = c;
        ++mt.size;
        break;
      }
  }
  // Augment from every free column (a column that cannot be augmented now never can: the
  // matched set of columns only grows).
  for (int c = 0; c < g.cols; ++c)
    if (mt.col_match[static_cast<std::size_t>(c)] < 0) augment_from_column(g, mt, c, disabled);
  return mt;
}

void overdetermined_rows(const Graph& g, const Matching& mt, std::span<const char> disabled,
                         std::vector<char>& over) {
  over.assign(static_cast<std::size_t>(g.rows), 0);
  std::vector<int> queue;
  for (int r = 0; r < g.rows; ++r)
    if (enabled(disabled, r) && mt.row_match[static_cast<std::size_t>(r)] < 0) {
      over[static_cast<std::size_t>(r)] = 1;
      queue.push_back(r);
    }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    for (int c : g.row(queue[h])) {
      const int r2 = mt.col_match[static_cast<std::size_t>(c)];
      if (r2 >= 0 && !over[static_cast<std::size_t>(r2)]) {
        over[static_cast<std::size_t>(r2)] = 1;
        queue.push_back(r2);
      }
    }
  }
}

}  // namespace fdi::detail

// Small bipartite-graph kernels for the structure layer (internal): a compact graph of some
// equations over their unknowns, maximum matching by augmenting paths, the over-determined
// rows by alternating search. Used where many small subproblems are solved (MSO recursion,
// causality checks, sensor search); single large decompositions go through cs_dmperm.
#pragma once

#include <span>
#include <vector>

#include "fdi/structure/structural_model.h"

namespace fdi::detail {

struct Graph {
  int rows = 0, cols = 0;
  std::vector<int> rptr{0}, radj;  // row -> columns
  std::vector<int> cptr{0}, cadj;  // column -> rows
  // Builds the column lists from the row lists.
  void finish();
  std::span<const int> row(int r) const {
    return {radj.data() + rptr[static_cast<std::size_t>(r)],
            static_cast<std::size_t>(rptr[static_cast<std::size_t>(r) + 1] - rptr[static_cast<std::size_t>(r)])};
  }
  std::span<const int> col(int c) const {
    return {cadj.data() + cptr[static_cast<std::size_t>(c)],
            static_cast<std::size_t>(cptr[static_cast<std::size_t>(c) + 1] - cptr[static_cast<std::size_t>(c)])};
  }
};

// The graph of `equations` over the unknowns that appear in them; `unknown_ids` receives the
// variable id of each column (sorted by id).
Graph make_graph(const StructuralModel& m, std::span<const Index> equations, std::vector<Index>* unknown_ids);

struct Matching {
  std::vector<int> row_match, col_match;  // -1 = unmatched
  int size = 0;
};

// A maximum matching (greedy start, then an augmenting-path search from every free row).
// Rows with disabled[r] != 0 are left out (disabled may be empty).
Matching maximum_matching(const Graph& g, std::span<const char> disabled = {});

// Tries to re-match column c (just freed) through an alternating path to a free row;
// returns true and updates the matching if one exists. Disabled rows are not used.
bool augment_from_column(const Graph& g, Matching& mt, int c, std::span<const char> disabled);

// Rows of the over-determined part: reachable from an unmatched (enabled) row by alternating
// paths. Writes 1 into over[r] for those rows (over sized to g.rows, zeroed by the call).
void overdetermined_rows(const Graph& g, const Matching& mt, std::span<const char> disabled,
                         std::vector<char>& over);

}  // namespace fdi::detail

// Dulmage-Mendelsohn decomposition of a structural model (equations x unknowns).
//
// A maximum matching of the bipartite graph splits the equations M and their unknowns X into
//     M- / X-  the under-determined part:  |X-| > |M-| (unless both empty); these unknowns
//              cannot be computed (structurally unobservable),
//     M0 / X0  the just-determined part: square, with a perfect matching; its Hall components
//              (irreducible square blocks, the strongly connected components of the matched
//              graph) are solved one after the other,
//     M+ / X+  the over-determined part: more equations than unknowns; every equation of M+
//              can be left out of some maximum matching, so M+ holds all the redundancy.
// The permuted incidence matrix is block upper triangular:
//     [ A(M-,X-)  *         *        ]
//     [ 0         A(M0,X0)  *        ]     A(M0,X0) itself block upper triangular,
//     [ 0         0         A(M+,X+) ]     Hall component k using only components k, k+1, ...
// The structural redundancy is phi(M) = |M+| - |X+| = |M| - (size of a maximum matching).
// The decomposition is unique (independent of the matching found).
//
// Method: CSparse's cs_dmperm (T. A. Davis, Direct Methods for Sparse Linear Systems, SIAM
// 2006, ch. 7.4: maximum transversal by depth-first augmenting paths, coarse decomposition by
// breadth-first alternating searches from the unmatched rows and columns, fine decomposition by
// Tarjan's strongly connected components). Reference for the diagnosis use: Krysander,
// Aslund, Nyberg, IEEE SMC-A 38(1), 2008; Blanke, Kinnaert, Lunze, Staroswiecki, Diagnosis and
// Fault-Tolerant Control, Springer (ch. 5). MATLAB's dmperm is the same code.
//
// Cost: O(|M| |E|) worst case for the matching (|E| incidences), usually near-linear; the
// decompositions are O(|M| + |X| + |E|). 10^5 equations take milliseconds (bench/structure).
// Purely combinatorial: no tolerance, no failure (memory exhaustion throws std::bad_alloc).
#pragma once

#include <span>
#include <vector>

#include "fdi/structure/structural_model.h"

namespace fdi {

struct DmOptions {
  // cs_dmperm's seed: 0 (default) scans columns in their natural order, -1 in reverse order,
  // > 0 in a random order with that seed. The decomposition does not depend on it; the
  // matching and the order of Hall components of equal rank may.
  int seed = 0;
};

struct HallComponent {
  std::vector<Index> equations;  // model equation ids
  std::vector<Index> unknowns;   // variable ids, unknowns[k] matched to equations[k]
};

struct DmDecomposition {
  // The analysed equations and unknowns in the order of the permuted matrix: rows M-, the
  // Hall components in block upper triangular order, M+; columns X-, the Hall components, X+.
  std::vector<Index> row_order;
  std::vector<Index> column_order;
  std::vector<Index> under_equations, under_unknowns;  // M-, X-
  std::vector<Index> just_equations, just_unknowns;    // M0, X0
  std::vector<Index> over_equations, over_unknowns;    // M+, X+
  // Hall components of M0. Component k uses unknowns of components k, k+1, ... and X+ only,
  // so they are computed from the last to the first.
  std::vector<HallComponent> hall;
  // A maximum matching: matched_unknown[k] for the equation row_order[k], -1 if unmatched
  // (the |M+| - |X+| unmatched equations are in M+, placed last).
  std::vector<Index> matched_unknown;
  Index structural_rank = 0;  // size of the matching
  Index redundancy = 0;       // |M+| - |X+|
};

// The whole model: every equation and every unknown (an unknown that is in no equation is
// under-determined).
DmDecomposition dulmage_mendelsohn(const StructuralModel& model, const DmOptions& options = {});
// A subset of the equations (ids, any order, no repetition) with the unknowns that appear in
// them. Throws std::invalid_argument for an id out of range or repeated.
DmDecomposition dulmage_mendelsohn(const StructuralModel& model, std::span<const Index> equations,
                                   const DmOptions& options = {});

// Only the over-determined part M+ of a subset (sorted equation ids) and its redundancy;
// the same cs_dmperm call.
struct OverdeterminedPart {
  std::vector<Index> equations;
  Index redundancy = 0;
};
OverdeterminedPart overdetermined_part(const StructuralModel& model, std::span<const Index> equations);
OverdeterminedPart overdetermined_part(const StructuralModel& model);

// Structural redundancy phi of a subset of equations (|M| minus a maximum matching).
Index structural_redundancy(const StructuralModel& model, std::span<const Index> equations);

}  // namespace fdi

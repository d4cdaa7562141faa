// All fault signatures achievable by exact decoupling (the S matrix of Ho & Ossmann 2014: 67 for the
// vehicle), weak or strong.
//
// Method (Varga's GENSPEC, 2017 sec. 5.4): the internal form R = Nl [Gf; 0] of a minimal
// nullspace basis of [Gu Gd; I 0] is the root. At a node with fault system R (q residuals),
// the generic combination of the rows has the signature "nonzero columns of R"; for each fault j
// with a nonzero column, decoupling it gives the child N2 R with N2 a left nullspace basis of
// the column R_j -- computed on the already reduced system, not from scratch. Nodes are keyed by
// their signature (each reduced system is visited once); the depth is at most q. Zero tests are
// relative (structure_matrix.h) with scale ||N2|| ||R_j|| for the child's columns. The strong
// variant keeps the signatures whose ones are all strong (gain >= FDGainTol at the frequencies).
// Cost: one small nullspace and minimal realization per visited node (at most 2^nf nodes).
#pragma once

#include <string>
#include <vector>

#include "fdi/synthesis/residual_generator.h"
#include "fdi/synthesis/structure_matrix.h"

namespace fdi {

struct SignatureOptions {
  bool strong = false;
  StructureOptions structure;
  double tol = 0.0;   // absolute rank tolerance of the reductions (atol); <= 0: the tol::rank rule
  double rtol = 0.0;  // relative: tol::user_rank_tolerance(tol, rtol, ||plant||), as DetectionOptions
};

struct AchievableSignatures {
  std::vector<std::string> faults;
  std::vector<std::vector<int>> signatures;  // unique, nonzero; sorted (more ones first, then lexicographic descending)
  std::vector<Index> nullspace_dim;          // dimension of the node that produced each signature
  Index nodes_visited = 0;
};

AchievableSignatures achievable_signatures(const FaultPlant& fp, const SignatureOptions& opt = {});

}  // namespace fdi

// A left nullspace basis N of G1 together with the products N G2, on one state matrix:
// for G = [G1 G2] given by one realization (A - lambda E, [B1 B2], C, [D1 D2]),
//
//     [N, N G2] = (Ar - lambda Er, [Bl, B2~], Cr, [Dl, D2~]),      N G1 = 0,
//
// without the series connection N G2 (order nl + n) and its minimal realization.
//
// Method (Varga, "Solving Fault Diagnosis Problems", 2017, sec. 10.3.2; glnull of
// DescriptorSystems.jl with m2 extra columns): as left_nullspace.h, the part of the realization
// that [B1] does not reach is split off by the controllability staircase (orthogonal Q, Z):
//     Q A Z = [Auu 0; Acu Acc],  Q E Z = [Euu 0; Ecu Ecc],  Q B1 = [0; B1c],  C Z = [Cu Cc],
// and the left reduction of the pencil [Acc - lambda Ecc, B1c; Cc, D1] (system_pencil.h) gives
// (Al, El, Cl) and the rows Ql, Qc of its row transformation. Its left nullspace vector
// M(lambda) = Cl (lambda El - Al)^-1 Ql + Qc annihilates [Acc - lambda Ecc; Cc] and [B1c; D1],
// so for any input v entering the controllable part as (lambda Ecc - Acc) x_c = Bv v,
// y = Cc x_c + Dv v, one has N y = M [Bv; Dv] v with N = M(:, outputs). The columns of G2 enter
// the x_c rows as (lambda Ecc - Acc) x_c = (Acu - lambda Ecu) x_u + B2c w, with the uncontrolled
// states lambda Euu x_u = Auu x_u + B2u w; eliminating lambda x_u with K = Ecu Euu^-1 gives
//     Bv = [Acu - K Auu,  B2c - K B2u],   Dv = [Cu, D2]          (v = [x_u; w])
// and the realization of order nl + nu (nu = uncontrolled states), block upper triangular:
//     Ar = [Al  Ql [Acu - K Auu; Cu]; 0 Auu],  Er = [El 0; 0 Euu],
//     B2~ = [Ql [B2c - K B2u; D2]; B2u],  Bl = [Ql(:, out); 0],
//     Cr = [Cl  Qc [Acu - K Auu; Cu]],  D2~ = Qc [B2c - K B2u; D2],  Dl = Qc(:, out).
// N is the basis left_nullspace() returns (same tolerance rule, same reductions); the uncontrolled
// states are unobservable in N but may drive N G2 (they are its own modes then). With nu > 0 the
// trailing part is not minimal in general: `minimal_if_uncontrolled` reduces the whole realization
// (a minimal realization of order nl + nu, not nl + n). Cost: the reductions of left_nullspace
// plus O((nl + nu)^2 (n + m2)) products. A singular E: no staircase (as left_nullspace), nu = 0.
#pragma once

#include "fdi/model/state_space.h"
#include "fdi/nullspace/left_nullspace.h"

namespace fdi {

struct NullspaceProducts {
  // [N, N G2]: inputs the outputs of G (N's inputs), then the columns of G2 (their signals);
  // outputs "n1", "n2", ... (group "r"). Shares one state matrix.
  StateSpace stacked;
  Index rows = 0;                  // rows of N (size of the nullspace)
  Index basis_order = 0;           // sum of the left minimal indices (order of N)
  Index uncontrolled = 0;          // nu: states G1's inputs do not reach (trailing block of stacked)
  std::vector<Index> degrees;      // left minimal indices, ascending
  double tol = 0.0;                // rank tolerance used
};

struct NullspaceProductsOptions {
  double tol = 0.0;                     // rank tolerance; <= 0: the rule of left_nullspace.h
  bool minimal_if_uncontrolled = true;  // minimal realization of `stacked` when nu > 0
};

// Nullspace of the first m1 columns of g, products with the others. std::invalid_argument when m1
// is outside [0, inputs].
NullspaceProducts left_nullspace_products(const StateSpace& g, Index m1, const NullspaceProductsOptions& opt = {});

}  // namespace fdi

// Sound enclosures of the normalised coefficients of an ARR over the parameter box, for the
// relations whose coefficients are not multi-affine (Relation::certified = false), where the
// vertex rule of evaluation.h is not guaranteed.
//
// Coefficients as a square linear system. A relation on the equation set S (n = |S|) has
// coefficients c(p) = lambda(p)^T [M_known | M_f](p)[S], lambda the left null vector of the
// unknown block X(p) = M_x(p)[S] scaled so that the pivot coefficient is 1. At the nominal point
// X has rank n-1; n-1 independent columns J are chosen there (Householder QR with column pivoting
// of the row-normalised block), and lambda solves
//     G(p) lambda = e_n,   G = [X_J ; k_pivot]^T   (n x n; k_pivot: the pivot's column of M_known[S]).
// Interval solve (Krawczyk, cf. Rump, "Verification methods", Acta Numerica 2010, sec. 10): over a
// sub-box B the model's matrices are enclosed (interval_matrix.h), so [G] contains G(p) for every p
// in B. With R = mid([G])^-1 and x~ = R e_n (one refinement step), C = I - R[G] and
// q = R(e_n - [G] x~) (outward rounded): if beta = ||C||_v < 1 in the weighted max-norm
// ||x||_v = max_i |x_i| / v_i (v > 0 from power steps on |C|, so that beta approaches the spectral
// radius of |C|: the plain inf-norm fails when the uncertainty sits in one badly scaled equation,
// e.g. the wheel drive's L_e di/dt with L_e in mH), every G in [G] is regular and its solution lies
// in x~ + rho [-v, v], rho = ||q||_v / (1 - beta); Krawczyk steps X <- X cap (x~ + q + C (X - x~))
// then tighten it componentwise (each keeps every solution).
// Then [c] = [lambda]^T [M_known | M_f][S], the pivot entry exactly 1. beta < 1 also proves that
// the pivot coefficient of the unnormalised relation does not vanish on B (else G(p) is singular).
//
// The dropped columns. The n-1 equations only annihilate the columns J; a column of X outside J
// is annihilated when rank X(p) = n-1 at every p of B. A column that is structurally zero (its
// enclosure over the whole box is [0, 0]) needs nothing. For any other (flag `rank_sampled`):
// 0 must lie in [lambda]^T [x_k] on every sub-box (a sound refutation when it does not: the
// relation is then "unavailable"), and the nullity of X is checked to be 1 at every sub-box's
// midpoint (RelationSet::coefficients' SVD rank rule). That is no proof (the points are fixed, the
// rank rule has a tolerance, and max/abs/floor make coefficients non-analytic: a column with a
// factor max(0, a - a1) keeps the rank at the midpoints and changes it elsewhere), so
// ArrEvaluator gives such a relation no bound ("unavailable"); the enclosure itself (used by the
// tests) still reports `rank_sampled`.
//
// Subdivision. The box is cut, one bisection at a time, along the widest (relative to the box)
// parameter that enters the relation (a parameter whose change along its axis does not change the
// coefficients at the nominal point is never cut); the sub-box bisected next is one whose solve
// failed, else the one with the largest sum_m width([c_m]) / s_m (s_m = max(|c_m(p0)|,
// term_tolerance max|c(p0)|)), until `boxes` sub-boxes; then only failed sub-boxes are cut, up to
// `max_boxes`. If a sub-box still fails at the end, or is cut below 2^-max_depth of the box, the
// relation is "unavailable" (never a silent unsound bound).
// Sub-boxes share faces; a point on a face is in both enclosures.
//
// Width. Naive interval evaluation overestimates by a factor that does not shrink with the
// sub-box (the dependency problem: first order in the width), so the excess of the bound over the
// true max_p |(c(p0) - c(p)) z| falls like 1/(boxes per parameter). Worst is a correlation ACROSS
// terms: the interval vector [c](B_k) treats the coefficients as independent, so terms whose
// parameter parts cancel on the signals (the wheel drive's eliminated relation, coefficients
// K/K_e and -N K/K_e on omega_e and omega_s with omega_e ~ N omega_s) lose the cancellation.
// Measured (tests/unit/arr/interval_bound_test.cpp, ratio of the mean parameter parts along a
// log): the non-affine test plant 1.02x the sampled true maximum (16 sub-boxes); on the wheel
// drive's multi-affine relations, against their exact vertex bound, 1.2-2.6x (16-32 sub-boxes)
// and 89x for the eliminated relation (116 sub-boxes) -- which is why multi-affine relations keep
// the vertex rule.
// Cost: per sub-box one enclosure of the model's expressions, an n x n interval product
// (O(n^3)), and the coefficient products; `boxes` ~ 2 enclosures each.
#pragma once

#include <string>
#include <vector>

#include "fdi/arr/relations.h"
#include "fdi/model/expression.h"

namespace fdi::arr {

struct IntervalBoundOptions {
  int boxes = 0;            // sub-boxes per relation; <= 0: 4 * 2^q (q: parameters entering the relation), at most 1024
  int max_boxes = 1024;     // sub-boxes whose solve fails are cut beyond `boxes`, up to this many in all
  int max_depth = 30;       // bisections of one parameter at most
  int krawczyk_steps = 4;   // Krawczyk iterations after the norm bound
  double term_tolerance = 1e-12;  // relative: the scales s_m of the subdivision score
};

// The coefficient enclosures on one sub-box.
struct SubBoxEnclosure {
  std::vector<Interval> box;     // per uncertain parameter
  std::vector<Interval> known;   // RelationSet::terms() coefficients
  std::vector<Interval> faults;  // RelationSet::fault_terms() coefficients
};

struct RelationEnclosure {
  bool available = false;            // false: no sound enclosure (see message)
  std::string message;               // why not, or "" when available
  std::vector<SubBoxEnclosure> boxes;  // a cover of the parameter box (when available)
  std::vector<int> parameters;       // the uncertain parameters that enter the relation (cut)
  bool rank_sampled = false;         // a dropped unknown column is not structurally zero (above)
  int solves = 0;                    // interval solves done
};

// Encloses the normalised coefficients of relation j of `set` over the parameter box.
RelationEnclosure enclose_relation(const RelationSet& set, Index j, const IntervalBoundOptions& options = {});

}  // namespace fdi::arr

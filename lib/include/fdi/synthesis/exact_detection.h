// Exact fault detection (and structured residual) synthesis: a stable proper residual generator
// r = Q [y; u] of least order that decouples u, d and the faults in `decouple` exactly and
// detects every fault in `detect` (weakly, or strongly at DC / the given frequencies).
//
// Method (Ho & Ossmann 2014, sec. III; Varga 2017, Procedure EFD):
//  1. a minimal proper left nullspace basis Nl of G1 = [Gu Gd Gf,dec; I 0 0] (left_nullspace.h);
//  2. a simple basis with the residual poles nested over its rows (simple_basis.h: the chains
//     method, or the deflation method when that is ill-conditioned or leaves the generator
//     above the least order; the better generator of the two is kept);
//  3. the internal form of a row, Rf,i = row_i [Gf; 0], and its structure (structure_matrix.h),
//     with the row's unit H-inf scaling, computed for the rows by ascending degree as step 4
//     needs them (and for the rows rdim or an H asks for): the longest rows of a high-order
//     plant are never scaled or tested when shorter ones detect every fault;
//  4. the least order nu* = the smallest row degree such that the rows of degree <= nu* detect
//     every fault of `detect` (for a minimal polynomial basis, the residuals of degree <= nu are
//     exactly the combinations of those rows, so no residual of lower order exists);
//  5. Q = h Nl_rows with a seeded random combination h, whose minimal realization has order
//     nu* thanks to the nested poles (rows all of the least level of a deflation basis: the
//     combination realized directly, least_degree_combination); the best of 16 draws (3 when
//     nu* > 10) by the weakest relative fault gain;
//  6. scaling: the smallest fault-to-residual gain over `detect` (DC gain for strong detection,
//     H-inf norm for weak) becomes 1.
// Certificates in the result: the decoupling residual ||Q G1|| / (||Q|| ||G1||) at test points
// (above 1e-8: solved_inaccurate), the order (above nu*: solved_inaccurate), the stability of Q. "No solution" (status no_solution) with the reason when a
// fault of `detect` cannot be detected (its column of R is zero), or only weakly when strong
// detection is asked, or when the nullspace is empty.
#pragma once

#include <string>
#include <vector>

#include "fdi/core/status.h"
#include "fdi/nullspace/simple_basis.h"
#include "fdi/synthesis/residual_generator.h"
#include "fdi/synthesis/structure_matrix.h"

namespace fdi {

enum class ResidualScaling { min_gain_one, none };

struct DetectionOptions {
  std::vector<std::string> detect;    // faults to detect; empty: all faults not decoupled
  std::vector<std::string> decouple;  // faults to decouple exactly (treated as disturbances)
  Index rdim = 1;                     // residual outputs (efdsyn's rdim): rdim seeded random combinations
                                      // of the rows of degree <= nu*, joined by the next rows by degree
                                      // when fewer (at most the nullspace dimension: capped); 0: the
                                      // rows of degree <= nu* themselves
  PoleSpec poles;                     // residual poles (default: all at -1 / 0.5)
  bool strong = true;                 // require strong detectability (at `structure.freqs`)
  StructureOptions structure;         // FDtol, FDGainTol, frequencies
  ResidualScaling scaling = ResidualScaling::min_gain_one;
  double tol = 0.0;                   // absolute rank tolerance (atol); <= 0: tol::rank rule
  Matrix hdesign;                     // efdsyn's HDesign: Q = hdesign * the simple basis (one column per
                                      // basis row, rows by ascending degree as `basis_degrees` sorted, each
                                      // of unit H-inf norm; the automatic basis, no deflation retry), of
                                      // full row rank, rows = residual outputs; empty: the least-order
                                      // combination. Columns != the nullspace dimension:
                                      // std::invalid_argument "hdesign: ..."
  double rtol = 0.0;                  // relative one: every rank decision uses
                                      // tol::user_rank_tolerance(tol, rtol, ||plant||); both <= 0: the
                                      // tol::rank rule of each decision
  unsigned seed = 1;                  // for the combination h (deterministic)
};

// Diagnostics: wall time per stage of exact_fault_detection (a cost model; bench/nullspace
// prints it as ratios to one SVD of the system matrix). Stages, in first-use order: nullspace,
// simple_basis, plant_schur (ExactInternalForm), unit_rows, row_internal_form, row_structure,
// combination, internal_form, fault_tests, normalisation, certificates; calls counts how often
// a stage ran (one per row, per draw). The decisions (row structure, the score of each draw)
// use the internal form on the generator's own states (ExactInternalForm, residual_generator.h)
// and, for weak detection, the pointwise test alone; H-inf norms and the series internal form
// are computed for the chosen generator only.
struct SynthesisStage {
  std::string name;
  double seconds = 0.0;
  Index calls = 0;
};

struct DetectionResult {
  Status status = Status::not_run;
  std::string message;
  ResidualGenerator generator;
  Index least_order = -1;
  std::vector<Index> basis_degrees;      // of the nullspace basis
  Matrix hdesign;                        // the H used (rdim x nullspace dimension, columns as
                                         // DetectionOptions::hdesign), before the gain scaling
  SimpleBasisMethod basis_method = SimpleBasisMethod::automatic;  // the simple basis H refers to
  std::vector<std::string> undetectable; // faults of `detect` that no exact generator detects
  std::vector<SynthesisStage> stages;    // cost per stage (diagnostics, not part of the result)
};

DetectionResult exact_fault_detection(const FaultPlant& fp, const DetectionOptions& opt = {});

}  // namespace fdi

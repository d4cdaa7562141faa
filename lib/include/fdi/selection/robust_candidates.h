// Robust LMI filters as candidates of the residual selection (`fdi select --include robust-lmi`):
// the observer-based filters of robust_lmi.h (Zhong, Ding, Lam & Wang, "An LMI approach to design
// robust fault detection filter for uncertain LTI systems", Automatica 39, 2003), one common
// Lyapunov matrix over the vertices of the parameter box, designed for fault subsets and ranked
// beside the nullspace candidates of candidate_batch.h by the same criteria.
//
// The filters: first the one of every fault, then (two or more faults) one per fault F, the others
// treated as disturbances (`fdi design --method robust-lmi --faults F`: the columns of the static
// reference Mr = nominal DC gain of y <- f outside F are zero, so the guarantee bounds their effect
// on r as it bounds d's). Each is one SDP (robust_lmi_filter); one whose SDP has no usable solution
// (infeasible, failed: e.g. the wheel drive's, whose phase I ends without a strictly feasible point)
// is an attempt with its status and message, never a candidate.
//
// A solved filter becomes a candidate as a nullspace one is: its signature is the generator's weak
// structural signature at the nominal point (R_fj nonzero; certify_generator on the selection plant,
// so normalised faults are honoured), NOT the subset it was designed for: a fault the filter only
// attenuates still reaches r, and the isolation matrix's partial firing (isolation_matrix.h) may turn
// a 1 into a 0 but never the reverse. It is scaled as exact_detection.h scales the nullspace
// candidates (ResidualScaling::min_gain_one with weak detection: the smallest ||R_fj||_inf over the
// faults it was designed to detect, the subset, is 1: not over faults it treats as disturbances),
// and its robustness gamma is robustness_gamma(model, Q, BatchOptions::robustness):
// the same NLopt search of the same map ||Q [Gu Gd; I 0]||_inf as every other candidate, so the
// ranking compares like with like. The LMI's bound, scaled with the filter, is kept beside it
// (RobustLmiFigures::gamma_guaranteed bounds ||(u, d, w) -> r||_inf at EVERY point of the box, so
// gamma <= gamma_guaranteed). Such a candidate is not tuned by the study (select_study.h): its gains
// are the LMI's, and another combination would void the bound. Not candidates (attempts with a
// message): an unbounded gamma; gamma > gamma_guaranteed (1 + 1e-6) (the certificate failed); a
// one-fault filter whose signature equals the all-faults filter's (status no_solution, dropped).
//
// Cost: the polytope once (parameter_polytope), then per filter one SDP of work
// robust_lmi_work(poly, ny, 0, false) (vertices x unknowns^2 x LMI order^2) and one robustness search.
// The total work of the nf + 1 SDPs (1 with one fault) is checked against the cap before any solve
// (check_robust_lmi_work: InputError naming the model file and `parameters`).
#pragma once

#include <string>
#include <vector>

#include "fdi/selection/candidate_batch.h"
#include "fdi/synthesis/robust_lmi.h"

namespace fdi {

struct RobustCandidateOptions {
  // Cap on the summed work of the filters' SDPs (robust_lmi_work); <= 0: kMaxRobustLmiWork.
  double max_work = 0.0;
  solvers::SdpOptions sdp;  // as RobustLmiOptions::sdp
};

// The filters planned for a model: the polytope, the fault subsets (0/1 masks over the plant's
// faults, all faults first) and the work of one SDP and of all of them.
struct RobustCandidatePlan {
  ParameterPolytope poly;
  std::vector<std::vector<int>> subsets;
  double work_per_filter = 0.0, work = 0.0, max_work = 0.0;
};
// Throws InputError (model file, key, problem) for a model the robust LMI design does not take
// (transfer-function, descriptor, too many vertices: parameter_polytope) and when the total work is
// above the cap (check_robust_lmi_work, "select --include robust-lmi (N SDPs)").
RobustCandidatePlan plan_robust_candidates(const Model& model, const RobustCandidateOptions& options = {});

// One filter attempted: its subset, the SDP's outcome, and the candidate it became (-1: none).
struct RobustCandidateAttempt {
  std::vector<int> faults;  // the subset it was designed for (0/1 over the faults)
  Status status = Status::not_run;  // of the filter (robust_lmi_filter), then of its gamma search
  std::string message;
  std::string sdp_status;   // solvers::to_string of the SDP's status
  Index candidate = -1;     // the candidate's index in the batch, or -1 (not a candidate)
};

struct RobustCandidates {
  std::vector<CandidateResult> candidates;     // indices first_index, first_index + 1, ...
  std::vector<RobustCandidateAttempt> attempts;  // one per subset of the plan, in its order
  bool cancelled = false;
};

// The filters of `plan` on the selection plant `fp` of `model` (selection_plant()), as candidates
// numbered from first_index (the batch's size), with opt.robustness, opt.cancel and opt.progress as
// the batch uses them. A filter whose SDP fails, or whose gamma search is not usable, is an attempt
// only. Each candidate carries its generator (named "c<index + 1>") and its RobustLmiFigures.
RobustCandidates robust_lmi_candidates(const Model& model, const FaultPlant& fp, const RobustCandidatePlan& plan,
                                       Index first_index, const BatchOptions& opt,
                                       const RobustCandidateOptions& options = {});

}  // namespace fdi

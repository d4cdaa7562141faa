// Global minimal realization of a bank of residual generators.
//
// The generators r_i = Q_i(lambda) [y; u] of a bank, stacked as one system
//
//     r = [Q_1; ...; Q_N] [y; u]      (inputs: every signal some Q_i reads, in order of first
//                                      appearance; outputs: every residual row, generator by generator)
//
// have the realization blockdiag(A_i), [B_i], blockdiag(C_i), [D_i] of order sum n_i; its
// minimal realization (minimal_realization.h: orthogonal controllability then observability
// staircase, cf. SLICOT TB01PD) has the McMillan degree of the stacked transfer matrix, the order
// a runtime needs to evaluate the whole bank. Generators with poles in common share modes: Yuan
// et al.'s 8-fault plant (Int. J. Control, 1997), 18 weak specifications with every pole at -5,
// has generators of orders summing to 32 and a global minimal realization of order 6 (Varga's
// FaultDetectionTools.jl, test/test_efdisyn.jl). Row i of the stacked system is row
// row_first[g] + k of generator g's output k, so each generator is the rows [row_first, row_count]
// of the one realization.
//
// Certificate (not trusted, recomputed): the minimal system's transfer matrix equals the stacked
// one at sample points (off the poles: s = j w, w = {0, 0.5, 1, 2, 5} rho, rho = max(1, ||A||_1) of
// the stacked A (a bound on its spectral radius) in continuous time, z = e^{j theta}, theta = {0, 0.5, 1, 2, 3} in
// discrete time; points where the stacked system is not finite are skipped), each generator's rows
// relative to that generator's own response (so a generator small beside the others is held to the
// same relative accuracy), to `check` (default kCheck); minimality by rank tests: the
// controllability and the observability staircase of the minimal system remove nothing
// (reduced_order = order; a consistency check of the reduction at its own tolerance, which the
// decision gap `margin` qualifies: a gap near 1 means the order is a tolerance choice).
// Cost: O(N^3) for the staircases of the stacked order N = sum n_i.
#pragma once

#include <string>
#include <vector>

#include "fdi/core/status.h"
#include "fdi/core/types.h"
#include "fdi/model/state_space.h"

namespace fdi {

struct BankRealizationOptions {
  // Rank tolerance of the staircases (minimal_realization); <= 0: the default rule tol::rank
  // (staircase.h).
  double tol = 0.0;
  // Accepted relative mismatch of the transfer matrices at the sample points; <= 0: kCheck.
  double check = 0.0;
  static constexpr double kCheck = 1e-10;
};

struct BankRealization {
  Status status = Status::not_run;
  std::string message;
  StateSpace system;              // the minimal realization (states z1..; outputs: every row)
  Index stacked_order = 0;        // sum of the generators' orders
  std::vector<Index> row_first;   // per generator: its first row of system
  std::vector<Index> row_count;   // per generator: its rows (residual dimension)
  double mismatch = 0.0;          // max over points and generators k of ||G_min,k - G_stack,k||_F / ||G_stack,k||_F
  Index points = 0;               // sample points used (finite ones)
  Index controllable_order = 0;   // controllable part of the minimal system (= order when minimal)
  Index observable_order = 0;     // observable part of the minimal system (= order when minimal)
  double tol = 0.0;               // rank tolerance the reduction used
  double margin = 0.0;            // decision gap of the reduction (smallest kept / largest discarded)
  Index order() const { return system.order(); }
};

// The stacked system alone (inputs: the union of the generators' inputs by name; outputs: their
// rows). std::invalid_argument for an empty bank, generators in different domains or sample
// times, or two generators naming an input alike with different groups.
StateSpace stack_generators(const std::vector<StateSpace>& generators);

// The global minimal realization of the stacked generators, with its certificate. Misuse as
// stack_generators (a singular E goes to the descriptor reduction of minimal_realization.h). status:
// solved (certificate met), solved_inaccurate (mismatch above `check`, or a rank test of the
// minimal system removes states: message says which), failed (fewer than 3 finite sample points).
BankRealization bank_realization(const std::vector<StateSpace>& generators, const BankRealizationOptions& opt = {});

}  // namespace fdi

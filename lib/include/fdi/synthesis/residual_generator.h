// Residual generators r = Q(lambda) [y; u] of a plant with inputs split into u, d, w, f, and
// the fault-diagnosis view of the plant they are designed on.
//
// A generator is exact when Q [Gu Gd; I 0] = 0 (condition (i) of Ho & Ossmann 2014): r does not react to
// the controls and the disturbances. Its internal form
//     r = Rf(lambda) f + Rw(lambda) w,   Rf = Q [Gf; 0],  Rw = Q [Gw; 0]
// is computed by a series connection with the plant and a minimal realization, so it is the
// map a user sees, independent of how Q was found.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fdi/core/types.h"
#include "fdi/model/state_space.h"

namespace fdi {

// The plant arranged for residual design: its inputs by group, and the system G with
// outputs [y; u] that a generator reads.
struct FaultPlant {
  StateSpace plant;                    // inputs u, d, w, f (groups), outputs y
  std::vector<std::string> faults;     // names of the f inputs, in plant order
  std::vector<std::string> reads;      // names of the generator inputs: outputs y, then controls u
  Index nu = 0, nd = 0, nw = 0, nf = 0, ny = 0;
};
// Throws std::invalid_argument if the plant has no outputs.
FaultPlant fault_plant(const StateSpace& plant);

// The map from the given plant input columns to [y; u] (u rows: identity on the controls).
StateSpace plant_to_reads(const FaultPlant& fp, const std::vector<Index>& input_columns);
// Columns of the plant inputs for faults by name (std::invalid_argument for an unknown name).
std::vector<Index> fault_columns(const FaultPlant& fp, const std::vector<std::string>& names);
// The faults a generator detects: `detect`, or when it is empty every fault not in `decouple`;
// std::invalid_argument when a fault is named in both.
std::vector<std::string> detected_faults(const FaultPlant& fp, const std::vector<std::string>& detect,
                                         const std::vector<std::string>& decouple);
// The plant input columns a generator decouples exactly: u, d, then the faults in `decouple`.
std::vector<Index> decoupled_columns(const FaultPlant& fp, const std::vector<std::string>& decouple);

struct ResidualGenerator {
  std::string name;
  StateSpace Q;               // inputs: `reads` (y then u), outputs: residuals (group "r")
  StateSpace Rf;              // faults -> r (all plant faults, in plant order)
  StateSpace Rw;              // w -> r (empty if the plant has no w)
  std::vector<int> signature;         // weak structure over the faults (1: R_j nonzero)
  std::vector<int> strong_signature;  // gain above FDGainTol at the chosen frequencies
  std::vector<double> fault_gain;     // ||R_j||_inf per fault (0 for decoupled ones)
  std::vector<double> fault_dc_gain;  // |R_j(0)| (continuous) or |R_j(1)| (discrete), max over rows
  double decoupling_residual = 0.0;   // certificate: max ||Q G1|| / (||Q|| ||G1||) at test points
  Index order() const { return Q.order(); }
};

// The internal form of a generator (Rf, Rw), by series connection and minimal realization.
void internal_form(const FaultPlant& fp, ResidualGenerator& rg, double tol = 0.0);

// Everything a generator carries, from rg.Q alone: its internal form (internal_form), the weak and
// strong signatures and ||R_fj||_inf per fault (fault_structure, column_norms) when the plant has
// faults, and the decoupling certificate against the plant's input columns `known` (the inputs
// Q must not see: decoupling_residual). For generators built by other means than the nullspace
// (Kalman innovation, robust LMI filters).
void certify_generator(const FaultPlant& fp, ResidualGenerator& rg, const std::vector<Index>& known);

// The internal form R = Q [G_cols; 0] of an exact generator Q (Q [Gu Gd; I 0] = 0) on Q's own
// states, without the plant's: with X solving the Sylvester equation
//     A_Q X - X A + B_Q C_r = 0        (C_r = [C; 0], the plant's reads; Bartels-Stewart)
// and the plant's modes unobservable through Q (C_Q X + D_Q C_r = 0, so for an exact Q when the
// plant is controllable from u and d), R = (A_Q, B_Q D_r - X B_cols, C_Q, D_Q D_r). The order of
// R is that of Q, where the series connection has order(Q) + n and its minimal realization
// decides on cancellations of n plant modes by a rank tolerance (for n ~ 100 it keeps them all:
// bench/nullspace). The real Schur form of A and the plant's frequency response are computed once
// per plant and reused for every Q. The result is certified, not trusted: R(l) is compared with
// Q(l) G_cols(l) at the test points of decoupling_residual; above `kCheck` (relative to
// ||Q(l) G_cols(l)||, floored at 1e3 eps ||Q(l)|| ||G_cols(l)||), or when A_Q and A have (nearly) common eigenvalues, or for descriptor
// systems, `of` returns an empty optional and the caller falls back on internal_form.
// Cost: O(n^3) once, then O(k^2 n + k n^2) per Q of order k.
class ExactInternalForm {
 public:
  static constexpr double kCheck = 1e-9;  // pointwise relative mismatch accepted (rounding of X)
  ExactInternalForm(const FaultPlant& fp, const std::vector<Index>& input_columns);
  std::optional<StateSpace> of(const StateSpace& Q) const;

 private:
  StateSpace G_;   // the plant's columns at the reads [y; u]
  Matrix T_, U_;   // real Schur form A = U T U'
  bool ok_ = false;
  std::vector<Complex> points_;
  std::vector<CMatrix> G_at_;  // G_ at points_
};

// Each output row scaled to unit H-infinity norm (L-infinity if unstable): a constant diagonal
// left factor, so a nullspace basis stays a basis. Relative zero tests and random combinations
// of rows then treat every row on its own size (rows of one basis can differ by 1e4).
StateSpace unit_rows(const StateSpace& s);

// max over a few fixed test points (off the imaginary axis / unit circle) of
// ||Q(l) G(l)||_F / (||Q(l)||_F ||G(l)||_F): 0 in exact arithmetic for an exact decoupling.
double decoupling_residual(const StateSpace& Q, const StateSpace& G);

}  // namespace fdi

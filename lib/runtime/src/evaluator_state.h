// The evaluator's workspace (internal): what Evaluator (fdi/runtime/evaluator.h) points to.
// Evaluator::create() places the Evaluator, then this state, then every array below in the
// caller's memory (evaluator.cpp, Layout); nothing here owns or frees anything. The arrays'
// meaning follows the steps of evaluator.h; the hot paths read the members into locals once
// (the byte arrays they write may alias anything).
#pragma once

#include <cstddef>
#include <cstdint>

#include "fdi_runtime.h"
#include "unit_step.h"

namespace fdi::runtime::detail {

struct EvaluatorState {
  struct Unit : UnitCore {  // a generator or an observer
    const std::size_t* idx = nullptr;
    double* y = nullptr;  // scratch of the generic kernel
    bool valid = true;    // this sample: finite product, no missing input
  };
  struct Row {  // a decision row
    const double* r = nullptr;  // the residual entry (or vector) this row evaluates
    std::uint32_t p_norm = 1;   // 1: |*r|; more: the Euclidean norm of r[0 .. p_norm)
    std::uint32_t unit = 0;
    std::uint8_t kind = FDI_EVAL_ABS;
    bool has_th = false;
    // RMS and CHI2: the ring of |r|^2 (window entries); CUSUM: g+ and g- of each entry of r
    // (2 p_norm), then the time each last left 0 (2 p_norm); GLR: the last `window` residual vectors, then p_norm of scratch ((window + 1) p_norm);
    // GLR of a fault signature: per onset in the window its correlation sum g' r, then its time
    // (2 window, zeroed by reset), then the profile's energies sum_{j<=m} |g_j|^2 (window, kept).
    double* ring = nullptr;
    const double* profile = nullptr;  // GLR of a fault signature: g (window x p_norm, the desc's)
    std::size_t ring_len = 0;  // doubles at ring, zeroed by reset
    std::size_t window = 0, pos = 0, count = 0;
    double sum = 0;
    double drift = 0;  // CUSUM: nu / 2
  };

  // Steps 1-5 of evaluator.h (Evaluator::step calls it).
  const fdi_step_output& step(double t, const double* sample) noexcept;
  void reset() noexcept;
  // Step 3, into raw_new_: every row ABS / filter of residual_[h], every unit valid.
  void rows_fast() noexcept;
  // Step 3, any row; AllValid: no unit is invalid this sample.
  template <bool AllValid>
  void rows_checked() noexcept;
  // Step 4 from raw_new_; true when the held bits differ from those the decision was made for.
  bool hold_and_latch() noexcept;
  void decide(bool changed) noexcept;
  void redecide() noexcept;  // indicators and candidates of a new observed signature

  const fdi_design_desc* desc_ = nullptr;
  std::size_t n_signals_ = 0, n_units_ = 0, n_rows_ = 0, n_faults_ = 0, n_words_ = 0, n_groups_ = 0;
  Unit* units_ = nullptr;
  UnitGroup* groups_ = nullptr;  // [n_groups] one kernel call each: its tasks (units or pairs)
  Row* rows_ = nullptr;
  double* held_ = nullptr;            // [n_signals] last valid value
  unsigned char* missing_ = nullptr;  // [n_signals]
  double* residual_ = nullptr;        // generator outputs, concatenated (then fhat_)
  double* fhat_ = nullptr;            // observer outputs, concatenated
  double* norm_ = nullptr;
  double* value_ = nullptr;
  unsigned char* valid_ = nullptr;
  unsigned char* raw_bit_ = nullptr;
  unsigned char* bit_ = nullptr;
  // Per row, one array each (the fast row pass takes two rows per vector): filter memory and
  // constants (an ABS row is the filter alpha 1, phi 0, psi 0: J = 0 + 1 |r|, exactly), the
  // threshold (+inf without one), the hold counter.
  double *xi_ = nullptr, *alpha_ = nullptr, *phi_ = nullptr, *psi_ = nullptr, *th_ = nullptr;
  std::int32_t* hold_ = nullptr;
  double* change_ = nullptr;  // [n_rows] CUSUM: change-time estimate of the last alarm (NaN: none);
                              // GLR of a fault signature: the onset estimate
  double* size_ = nullptr;    // [n_rows] GLR of a fault signature: the size estimate (NaN: none)
  double* indicator_ = nullptr;
  double* multi_indicator_ = nullptr;
  unsigned char* candidate_ = nullptr;
  unsigned char* isolated_set_ = nullptr;
  std::uint64_t* active_ = nullptr;   // [n_words] rows with a threshold
  std::uint64_t* columns_ = nullptr;  // [n_faults * n_words] signature column of each fault
  std::uint64_t* observed_ = nullptr; // [n_words] held bits
  std::uint64_t* last_observed_ = nullptr;  // [n_words] the signature the decision was made for
  std::uint64_t* raw_word_ = nullptr;  // [n_words] raw bits (raw_bit_ as words)
  std::uint64_t* raw_new_ = nullptr;   // [n_words] this sample's raw bits
  std::uint64_t* hold_mask_ = nullptr; // [n_words] rows whose hold counter is > 0
  unsigned* weight_ = nullptr;        // [n_faults] ones of each active column
  unsigned* dist_ = nullptr;          // [n_faults] Hamming distance of the observed signature
  unsigned n_active_ = 0;
  long hold_samples_ = 0, confirm_samples_ = 0, stable_count_ = 0;
  bool latch_ = false, hamming_ = false, prev_detected_ = false, have_t_ = false;
  bool decided_ = false, detected_ = false, isolated_current_ = false;
  bool fast_rows_ = false;    // every row ABS or filter of one entry, row h reads residual_[h]
  bool valid_all_ = true;     // valid_[h] == 1 for every row
  bool missing_none_ = true;  // missing_[s] == 0 for every signal
  double ts_ = 0.0, t_prev_ = 0.0;
  double t_now_ = 0.0;  // the time of the sample being stepped
  fdi_step_output out_{};
};

}  // namespace fdi::runtime::detail

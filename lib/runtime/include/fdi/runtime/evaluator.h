// The online evaluator: one sample in, residuals, evaluated values, signature bits, decision and
// events out. Runs on caller-provided memory; step() is noexcept, allocates nothing, does no I/O.
//
// Per sample k (docs/design_file.md, "Evaluation semantics"):
//   1. each signal s: a finite value is stored as the last valid one; a NaN/inf is "missing" and
//      the last valid value (0 before the first) stands in for it;
//   2. each generator / observer: z = [x; v], [x_next; r] = [A B; C D] z (one product with the
//      stacked matrix); a unit that read a missing signal is "invalid" this sample;
//   3. each decision row h (a generator, or an observer output): the norm |r| (||r||_2), the
//      value J (abs / rms / filter), raw bit J > threshold. An invalid row keeps its J, its filter
//      and RMS memory and its raw bit (it is not fed a residual computed from held inputs);
//   4. held bit = raw bit, or set during hold_time after the last raw bit (latch: until reset);
//   5. decision: indicators F_n, F_m,n, candidates (exact or Hamming), isolation after
//      isolation_delay, events detected / isolated / cleared.
// Cost per sample: sum over units of (n+p)(n+m) multiply-adds, plus O(rows); the indicators and
// candidates, O(faults * rows/64), only on a sample whose held bits changed. Units of the same
// shape reading the same signals run in pairs (two vector lanes), every kernel in the order of the
// single-unit product, so the results do not depend on the pairing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "fdi_runtime.h"

namespace fdi::runtime {

class CompiledDesign;
namespace detail {
struct UnitGroup;
}

class Evaluator {
 public:
  // Bytes of memory create() needs for this description (any alignment of mem is fine).
  static std::size_t workspace_size(const fdi_design_desc& d) noexcept;
  // Builds the evaluator at the start of mem. Returns nullptr when the description is invalid
  // (fdi_desc_check; message in err) or the memory too small; *status (if given) says which.
  // The description must outlive the evaluator. Nothing to destroy: mem is the caller's.
  static Evaluator* create(const fdi_design_desc& d, void* mem, std::size_t size,
                           int* status = nullptr, char* err = nullptr,
                           std::size_t errlen = 0) noexcept;

  // One sample: sample[i] is the i-th signal of desc().signal_names (nullptr: all missing).
  const fdi_step_output& step(double t, const double* sample) noexcept;
  void reset() noexcept;

  const fdi_step_output& output() const noexcept { return out_; }
  const fdi_design_desc& desc() const noexcept { return *desc_; }
  std::size_t rows() const noexcept { return n_rows_; }
  // Residual vector of generator g, f-hat of observer o, after the last step.
  std::span<const double> residual(std::size_t g) const noexcept;
  std::span<const double> fhat(std::size_t o) const noexcept;

  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

 private:
  struct Unit;  // a generator or an observer
  struct Row;   // a decision row
  Evaluator() = default;
  ~Evaluator() = default;
  friend struct Layout;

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
  detail::UnitGroup* groups_ = nullptr;  // [n_groups] one kernel call each: its tasks (units or pairs)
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
  fdi_step_output out_{};
};

// An evaluator with its own (heap) workspace, allocated once here: for hosts (replay, tests).
class HostedEvaluator {
 public:
  explicit HostedEvaluator(const fdi_design_desc& d);       // std::invalid_argument if invalid
  explicit HostedEvaluator(std::shared_ptr<const CompiledDesign> d);
  Evaluator& operator*() noexcept { return *ev_; }
  Evaluator* operator->() noexcept { return ev_; }
  const Evaluator& get() const noexcept { return *ev_; }

 private:
  std::shared_ptr<const CompiledDesign> design_;
  std::vector<std::max_align_t> mem_;
  Evaluator* ev_ = nullptr;
};

}  // namespace fdi::runtime

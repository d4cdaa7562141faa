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

#include "fdi_runtime.h"

namespace fdi::runtime {

class CompiledDesign;
namespace detail {
struct EvaluatorState;  // the workspace (lib/runtime/src/evaluator_state.h)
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

  const fdi_step_output& output() const noexcept;  // of the last step (zeros after create/reset)
  const fdi_design_desc& desc() const noexcept;
  std::size_t rows() const noexcept;  // decision rows: one per generator, one per observer output
  // Residual vector of generator g, f-hat of observer o, after the last step.
  std::span<const double> residual(std::size_t g) const noexcept;
  std::span<const double> fhat(std::size_t o) const noexcept;
  // Per decision row, after the last step: a CUSUM row's estimated change time of its last alarm
  // (the time of the first sample of the positive run of the one-sided sum that crossed the
  // threshold), a fault-signature GLR row's estimated onset at its last alarm sample (the time of
  // the maximizing onset sample); NaN for other kinds and before a row's first alarm (and after
  // reset).
  std::span<const double> change_time() const noexcept;
  // Per decision row: a fault-signature GLR row's estimated fault size at its last alarm sample
  // (sum g' r / sum |g|^2 at the maximizing onset; a ramp's: the slope per second); NaN otherwise.
  std::span<const double> fault_size() const noexcept;

  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

 private:
  explicit Evaluator(detail::EvaluatorState* s) noexcept : state_(s) {}
  ~Evaluator() = default;

  detail::EvaluatorState* state_;  // in the same workspace, right after this object
};

// An evaluator with its own (heap) workspace, allocated once here: for hosts (replay, tests).
// Movable (the evaluator stays where it is; the moved-from host holds none), not copyable.
class HostedEvaluator {
 public:
  explicit HostedEvaluator(const fdi_design_desc& d);       // std::invalid_argument if invalid
  explicit HostedEvaluator(std::shared_ptr<const CompiledDesign> d);  // also if d is null
  HostedEvaluator(HostedEvaluator&&) noexcept;
  HostedEvaluator& operator=(HostedEvaluator&&) noexcept;
  ~HostedEvaluator();
  Evaluator& operator*() noexcept { return *ev_; }
  Evaluator* operator->() noexcept { return ev_; }
  const Evaluator& get() const noexcept { return *ev_; }

 private:
  struct Storage;  // the design kept alive and the workspace
  std::unique_ptr<Storage> storage_;
  Evaluator* ev_ = nullptr;
};

}  // namespace fdi::runtime

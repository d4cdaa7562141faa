// Replay of a log through the runtime evaluator (`fdi replay`): the residuals, their evaluated
// values, the signature bits, the decision and the events (detected / isolated / cleared) a
// deployed design would have produced on the recorded samples.
//
// The design is compiled for the runtime through its own reader (fdi::runtime::parse_design of
// design_json(spec)), so replay runs exactly what a target runs. Log columns are matched to the
// design's signals by name; other columns are ignored; a signal the design reads that the log
// lacks is an error. NaN cells are missing samples: the runtime flags them, holds the last
// valid value and keeps the affected rows frozen (docs/design_file.md, "Evaluation semantics").
//
// Sample time: the log's sample time (the median of its time steps) must equal the design's
// within `ts_tolerance` (relative, default kLogSampleTimeTolerance), and every time step must be
// within 1 % of it (the runtime's FDI_FLAG_TIME_IRREGULAR rule), otherwise the log is rejected
// (InputError naming the line). With `resample`, the log is interpolated linearly onto the
// design's grid t0 + k ts instead; a grid point inside a gap of more than two log steps, or next
// to a missing value, is missing.
// Cost: O(samples x the runtime's step), plus the trace when asked for.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fdi/core/tolerance.h"
#include "fdi/evaluation/log_file.h"
#include "fdi/export/design_file.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/events.h"

namespace fdi {

// Default relative tolerance between a log's sample time and the design's.
inline constexpr double kLogSampleTimeTolerance = tol::log_sample_time_relative;
// A time step that differs from the sample time by more than this (relative) is irregular.
inline constexpr double kIrregularStep = 1e-2;

// The runtime's form of a design (validated by the runtime's loader: DesignError becomes
// InputError(label, key, problem)).
std::shared_ptr<const runtime::CompiledDesign> compile_design(const DesignSpec& spec, const std::string& label = "design");

struct ReplayOptions {
  bool resample = false;      // interpolate a log at another sample time onto the design's grid
  double ts_tolerance = 0.0;  // relative; <= 0: kLogSampleTimeTolerance
  bool trace = false;         // keep every sample's outputs (ReplayResult::trace)
};

// Per-sample outputs of a replay (samples x ...).
struct ReplayTrace {
  Vector time;
  Matrix residual;  // every generator's r, concatenated (ReplayResult::residual_names)
  Matrix fhat;      // every observer's f-hat (ReplayResult::fhat_names)
  Matrix value;     // J per decision row
  Matrix bit;       // held bits per row, 0/1
  std::vector<std::uint8_t> detected;
  std::vector<std::uint8_t> isolated;  // 1 while a confirmed fault set is isolated
  Matrix isolated_set;                 // samples x faults, 0/1
  Matrix indicator;                    // samples x faults, F_n
  Matrix change_time;                  // samples x rows: a CUSUM row's change-time estimate of its
                                       // last alarm (Evaluator::change_time), a fault-signature GLR
                                       // row's onset estimate, NaN otherwise
  Matrix fault_size;                   // samples x rows: a fault-signature GLR row's size estimate
                                       // of its last alarm sample (Evaluator::fault_size), else NaN
  std::vector<unsigned> flags;         // FDI_FLAG_*
};

struct ReplayResult {
  std::vector<runtime::Event> events;
  std::vector<std::string> faults, rows, residual_names, fhat_names;
  std::vector<double> thresholds;  // per row; NaN for a row without a threshold
  std::vector<std::uint8_t> cusum_rows;  // per row: 1 for a CUSUM row or a fault-signature GLR row
                                         // (its change time / onset is traced)
  std::vector<std::uint8_t> signature_rows;  // per row: 1 for a fault-signature GLR row (its size too)
  double ts = 0.0;                 // the design's sample time
  double log_ts = 0.0;             // the log's (median step)
  bool resampled = false;
  Index samples = 0;
  Index missing_samples = 0;       // samples with a missing signal
  Index invalid_samples = 0;       // samples with a row computed from a held value
  ReplayTrace trace;               // when ReplayOptions::trace

  // The trace as a log for `fdi replay -o`: time, the residuals, the f-hats, then for each row
  // J_<row>, threshold_<row> and bit_<row>, then detected, isolated, iso_<fault> per fault and
  // flags, then change_<row> for each CUSUM row (its change-time estimate of its last alarm;
  // empty before the first).
  Log trace_log() const;
};

ReplayResult replay(const runtime::CompiledDesign& design, const Log& log, const ReplayOptions& options = {});

// The same on samples already in the design's signal order (samples x design signals, NaN
// missing) at times `time` (no sample-time check): the engine of replay and of the Monte Carlo
// thresholds. `scratch` may be reused between calls on the same design (it holds the
// evaluator's workspace).
struct ReplayScratch {
  std::vector<std::max_align_t> memory;
};
ReplayResult replay_samples(const runtime::CompiledDesign& design, const Vector& time, const Matrix& samples,
                            bool trace, ReplayScratch& scratch);

// The log's columns for the design's signals (samples x signals, in the design's order), or
// InputError naming the first signal the log lacks.
Matrix design_samples(const runtime::CompiledDesign& design, const Log& log);

}  // namespace fdi

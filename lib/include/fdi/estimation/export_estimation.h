// The runtime form of an estimation spec: the "estimation" section of a design file
// (docs/design_file.md, "estimation"), read by fdi::runtime::parse_estimation and run sample by
// sample by fdi::runtime::Estimator without allocation. The engine writes the format; the runtime
// owns it (the estimation layer does not link the runtime).
//
// What is converted: the sets (ARMAX with the noise order of the method: nc for ELS, 0 for RLS;
// regression sets as postfix programs over the filter channels, named constants folded in), the
// state-variable filter matrices, the options (times in samples: warmup = ceil(warmup/ts),
// long_until = floor(long_until/ts)), the signature table (overrides included). Not converted: the
// parity residuals (engine only). Functions the runtime does not evaluate (log10, asin, acos, atan,
// sinh, cosh, floor, ceil, atan2, min, max) make export throw std::invalid_argument naming them.
#pragma once

#include <string>
#include <vector>

#include "fdi/estimation/estimation_spec.h"

namespace fdi::estimation {

// The section as a JSON object. `layout`: the sample layout (signal names) to write as the
// section's own "signals"; empty: spec.signals().
std::string estimation_section_json(const EstimationSpec& spec, const std::vector<std::string>& layout = {});

// A whole fdi-design/1 document holding only this section: "faults", "signals" (every signal as
// an output, in `layout` order), "sample_time", "residual_generators": [] and "estimation".
// (A document without generators is read by the runtime's estimation loader; its residual-generator
// loader needs at least one generator or observer.)
std::string estimation_design_json(const EstimationSpec& spec, const std::vector<std::string>& layout = {});

}  // namespace fdi::estimation

// A whole design document run on one sample: its residual generators and observers (evaluator.h)
// and its "arr" section (arr_unit.h), side by side, for a host or a test (fdi replay of a document
// that has both does the same over a log). The two parts are independent: each computes exactly
// what it computes alone (their own state, decision and events), and the runner only hands both
// the same sample.
//
// Sample layout (layout()): the generators' signals (Design::signal_names(): the document's
// signals.outputs then signals.controls, or the generators' inputs in order of first appearance),
// then the signals of the "arr" section that are not among them. When the document has
// "signals", both parts read that same list and nothing is copied per sample; otherwise the ARR
// part's sample is gathered from the runner's into a buffer allocated at construction.
// step() and reset() are noexcept and allocate nothing; construction allocates.
//
// In C: fdi_design_parse and fdi_arr_parse of the same document text (or the accessors S and
// S_arr of its generated C source) give the two parts; with "signals" in the document both read
// the same sample array (fdi_signal_name(desc, i) == fdi_arr_signal_name(arr, i)), so
// fdi_step(ev, t, sample, ...) and fdi_arr_step(unit, t, sample, ...) run them side by side.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fdi/runtime/arr_unit.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"

namespace fdi::runtime {

// The parts of a document; a part the document does not have is null. At least one is set.
struct DocumentParts {
  std::shared_ptr<const CompiledDesign> units;  // residual generators and observers
  std::shared_ptr<const ArrDesign> arr;          // the "arr" section
};

// True when the document (JSON text) has residual generators or observers (a non-empty
// "residual_generators" or "observers" array); false also for text that is not a JSON object.
bool has_units(std::string_view json_text) noexcept;

// Reads the parts a document has (parse_design when it has generators or observers, parse_arr
// when it has an "arr" section); DesignError naming the key, or "(document)" when it has neither.
DocumentParts parse_document(std::string_view json_text, const std::string& file = {});
DocumentParts load_document(const std::string& path);

struct RunnerOutput {
  const fdi_step_output* units = nullptr;  // null without generators/observers
  const ArrOutput* arr = nullptr;          // null without an "arr" section
};

class HostedRunner {
 public:
  explicit HostedRunner(DocumentParts parts);  // std::invalid_argument when it has no part
  // sample[i] is the value of layout()[i] (nullptr: all missing).
  RunnerOutput step(double t, const double* sample) noexcept;
  void reset() noexcept;
  const std::vector<std::string>& layout() const noexcept { return layout_; }
  const DocumentParts& parts() const noexcept { return parts_; }

 private:
  DocumentParts parts_;
  std::unique_ptr<HostedEvaluator> ev_;
  std::unique_ptr<HostedArrUnit> arr_;
  std::vector<std::string> layout_;
  std::vector<std::size_t> arr_index_;  // per ARR layout entry: its position in layout_
  bool arr_gather_ = false;             // false: the ARR layout is a prefix of layout_
  std::vector<double> arr_sample_;
};

}  // namespace fdi::runtime

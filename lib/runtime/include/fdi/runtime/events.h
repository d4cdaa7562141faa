// The events of a run, as `fdi replay` prints them (CONTRACTS.md section 2):
//   {"time": t, "kind": "detected"}, {"time": t, "kind": "isolated", "faults": [...]},
//   {"time": t, "kind": "cleared"}.
// The evaluator marks them per step (fdi_step_output.events); EventLog collects them with the
// fault names (host side: it allocates).
#pragma once

#include <string>
#include <vector>

#include "fdi_runtime.h"

namespace fdi::runtime {

struct Event {
  double time = 0.0;
  std::string kind;                 // "detected", "isolated", "cleared"
  std::vector<std::string> faults;  // "isolated": the fault, or the faults not told apart
  bool operator==(const Event&) const = default;
};

class EventLog {
 public:
  explicit EventLog(const fdi_design_desc& d) : desc_(&d) {}
  // Appends the events of this step; returns how many.
  std::size_t add(const fdi_step_output& out);
  const std::vector<Event>& events() const noexcept { return events_; }
  // {"events": [...]} as CONTRACTS.md section 2 (times with 17 significant digits).
  std::string to_json() const;

 private:
  const fdi_design_desc* desc_;
  std::vector<Event> events_;
};

}  // namespace fdi::runtime

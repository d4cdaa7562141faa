#include "fdi/runtime/events.h"

#include "json.h"

namespace fdi::runtime {

std::size_t EventLog::add(const fdi_step_output& out) {
  std::size_t n = 0;
  if (out.events & FDI_EVENT_DETECTED) {
    events_.push_back({out.t, "detected", {}});
    ++n;
  }
  if (out.events & FDI_EVENT_ISOLATED) {
    Event e{out.t, "isolated", {}};
    for (std::size_t f = 0; f < out.n_faults; ++f)
      if (out.isolated_set[f]) e.faults.emplace_back(desc_->fault_names[f]);
    events_.push_back(std::move(e));
    ++n;
  }
  if (out.events & FDI_EVENT_CLEARED) {
    events_.push_back({out.t, "cleared", {}});
    ++n;
  }
  return n;
}

std::string EventLog::to_json() const {
  std::string s = "{\"events\": [";
  for (std::size_t i = 0; i < events_.size(); ++i) {
    const Event& e = events_[i];
    s += (i ? ", " : "") + std::string("{\"time\": ") + detail::number(e.time) + ", \"kind\": " + detail::quote(e.kind);
    if (e.kind == "isolated") {
      s += ", \"faults\": [";
      for (std::size_t j = 0; j < e.faults.size(); ++j) s += (j ? ", " : "") + detail::quote(e.faults[j]);
      s += "]";
    }
    s += "}";
  }
  return s + "]}";
}

}  // namespace fdi::runtime

// fdi replay of a design that holds only an "arr" section (fdi arr --export): the runtime's ARR
// unit (fdi/runtime/arr_unit.h) over the log, with the events of CONTRACTS.md section 2.
#pragma once

#include <string>

namespace fdi::cli {

// Runs and prints the replay when `design` has an "arr" section and no residual generator or
// observer; returns false (doing nothing) otherwise.
bool replay_arr(const std::string& design, const std::string& log, const std::string& out, bool as_json, bool resample);

}  // namespace fdi::cli

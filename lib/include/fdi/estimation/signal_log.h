// A log file (CSV, CONTRACTS.md section 4) in memory: a header row of signal names, `time` first,
// then one row per sample; an empty cell or "nan" is a missing sample (NaN).
// Errors throw fdi::InputError "<file>: line N: <problem>" (a missing `time` column, a repeated
// name, a row with the wrong number of fields, a cell that is not a number, times not increasing).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "fdi/core/types.h"

namespace fdi::estimation {

struct SignalLog {
  std::vector<std::string> names;  // the signal columns (without time)
  Vector time;                     // N
  Matrix values;                   // N x names.size(), NaN = missing
  // Column of a signal, or -1.
  Index column(std::string_view name) const;
};

SignalLog read_signal_log(const std::string& path);
SignalLog parse_signal_log(std::string_view text, const std::string& file_label);

}  // namespace fdi::estimation

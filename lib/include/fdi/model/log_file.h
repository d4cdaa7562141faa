// The log file (CSV, CONTRACTS.md section 4): a header row of signal names, `time` first, then
// one row per sample. Empty cells and `nan` are missing samples (NaN here).
//
// Reading checks what replay and thresholds rely on, each problem an fdi::InputError naming the
// file, the line (and the column) and the problem:
//   - a header of unique, non-empty names whose first is `time`;
//   - every row with as many fields as the header (a short last row: "the file is truncated");
//   - every cell a decimal number as a whole, empty or nan (anything else, 0x10 included: "not a
//     number"); a quote closed on its line; no control byte (NUL included) but tab; header names
//     without a comma or a quote, at most 255 bytes (the trace and C outputs use those separators);
//   - time finite and strictly increasing.
// Writing prints values as the shortest decimal that reads back exactly, times with 15
// significant digits, and is atomic (fdi/core/atomic_file.h).
//
// The one log type and CSV reader of the project: simulation, replay, thresholds, ARR and the
// parameter-estimation diagnosis (fdi::estimation::SignalLog is this type) all read logs here.
// Limits (documented constants, CsvLimits in lib/src/model/csv.h): file size (2 GiB), fields per
// row (100,000), bytes of a name (255).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "fdi/core/types.h"

namespace fdi {

struct Log {
  std::vector<std::string> names;  // the columns after `time`
  Vector time;                     // samples
  Matrix values;                   // samples x names; NaN = missing
  std::string file;                // where it was read from (for messages)

  Index samples() const { return time.size(); }
  // Position of a column among `names`, or -1.
  Index column(std::string_view name) const;
};

Log parse_log(std::string_view csv_text, const std::string& file_label);
Log read_log(const std::string& path);

std::string log_csv(const Log& log);
void write_log(const Log& log, const std::string& path);

// Shortest decimal text that reads back to the same double ("nan" for NaN, "inf"/"-inf").
std::string format_double(double x);

}  // namespace fdi

// Internal: the CSV reader of logs (and of scenario input tables, which are logs). One header row of names, then
// rows of numbers; empty cells and "nan" (any case) are NaN; fields may be quoted ("..."); lines
// end in \n or \r\n. Strict: a cell is a decimal number as a whole (no hex: 0x10 is not a
// number), a quote must close on its line, no control byte (NUL included) other than tab, names
// without a comma or a quote. Every problem is an InputError naming the line (and column name).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace fdi::detail {

// Limits of a CSV input: beyond one, an InputError naming the limit.
struct CsvLimits {
  static constexpr std::size_t max_bytes = std::size_t{1} << 31;  // 2 GiB of text
  static constexpr std::size_t max_columns = 100'000;             // fields of the header
  static constexpr std::size_t max_name_bytes = 255;               // one name of the header
};

struct CsvTable {
  std::vector<std::string> names;           // the header
  std::vector<std::vector<double>> columns;  // one per name, all of the same length
  std::vector<std::size_t> lines;            // file line of each data row (1-based)
};

// Parses CSV text; `file` names it in messages.
CsvTable parse_csv(std::string_view text, const std::string& file);
CsvTable read_csv(const std::string& path);


}  // namespace fdi::detail

// Internal: the CSV reader shared by logs and scenario tables. One header row of names, then
// rows of numbers; empty cells and "nan" (any case) are NaN; fields may be quoted ("..."); lines
// end in \n or \r\n. Every problem is an InputError naming the line (and column name).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace fdi::detail {

struct CsvTable {
  std::vector<std::string> names;           // the header
  std::vector<std::vector<double>> columns;  // one per name, all of the same length
  std::vector<std::size_t> lines;            // file line of each data row (1-based)
};

// Parses CSV text; `file` names it in messages.
CsvTable parse_csv(std::string_view text, const std::string& file);
CsvTable read_csv(const std::string& path);

// Shortest decimal text that reads back to the same double ("nan" for NaN, "inf"/"-inf").
std::string format_double(double x);

}  // namespace fdi::detail

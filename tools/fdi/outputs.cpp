// The output rules of every command (fdi/core/atomic_file.h), applied once for the whole tool:
// before a command runs, every file named on its command line that is not an output is registered
// as an input, and every output path is validated (directory, regular file, not an input, not
// named twice); main() runs the command inside one OutputSet and commits it when the command
// succeeded, so a command with several outputs writes all of them or none.
#include <string>
#include <vector>

#include "cli.h"

namespace fdi::cli {
namespace {

// The options that name files a command writes (their values are outputs, the rest inputs).
bool is_output_option(const CLI::Option& o) {
  for (const std::string& n : o.get_lnames())
    if (n == "output" || n == "out" || n == "plot" || n == "export" || n == "svg" || n == "png") return true;
  return false;
}

}  // namespace

void check_command_files(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    std::vector<std::string> outputs;
    for (const CLI::Option* o : sub->get_options()) {
      const bool output = is_output_option(*o);
      for (const std::string& v : o->results()) {
        if (output) {
          outputs.push_back(v);
          continue;
        }
        register_input(v);                                      // a file, or not a path at all
        for (const std::string& piece : split_list(v)) register_input(piece);  // --logs a.csv,b.csv
      }
    }
    validate_output_paths(outputs);
  }
}

}  // namespace fdi::cli

// fdi: the command-line front end of the design engine. One file per subcommand.
#include <iostream>
#include <new>
#include <stdexcept>

#include "cli.h"
#include "design_common.h"
#include "fdi/core/input_error.h"
#include "fdi/version.h"

int main(int argc, char** argv) {
  CLI::App app{"fdi: model-based fault detection and isolation -- residual design and evaluation"};
  app.set_version_flag("--version", std::string("fdi ") + FDI_VERSION);
  app.require_subcommand(1);
  fdi::cli::add_registered_commands(app);
  fdi::cli::saved_command_line() = fdi::cli::command_line(argc, argv);
  app.parse_complete_callback([&app] { fdi::cli::check_command_files(app); });
  fdi::OutputSet outputs;  // every output of the command, committed together when it succeeded
  const fdi::ScopedOutputSet active(outputs);
  try {
    app.parse(argc, argv);
    outputs.commit();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "fdi: " << e.what() << "\n";
    return 2;
  } catch (const fdi::InputError& e) {
    std::cerr << "fdi: " << e.what() << "\n";
    return 2;
  } catch (const fdi::cli::UsageError& e) {
    std::cerr << "fdi: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "fdi: " << e.what() << "\n";
    return 2;
  } catch (const std::length_error& e) {  // a size or search limit reached
    std::cerr << "fdi: numerical failure: " << e.what() << "\n";
    return 1;
  } catch (const std::logic_error& e) {  // not the input, not the numbers: a bug of fdi
    std::cerr << "fdi: internal error (please report it with the command line): " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "fdi: out of memory\n";
    return 1;
  } catch (const std::exception& e) {  // fdi::NumericalError and what a library reports so
    std::cerr << "fdi: numerical failure: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

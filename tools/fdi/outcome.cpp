// outcome_of (process_group.h): the exit status and message of every exception a command may
// throw, as main() prints them (CONTRACTS.md section 2).
#include <new>
#include <stdexcept>

#include "cli.h"
#include "fdi/core/input_error.h"
#include "process_group.h"

namespace fdi::cli {

Outcome outcome_of(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const SettledFailure& e) {
    return e.outcome;
  } catch (const CLI::ParseError& e) {
    return {2, std::string("fdi: ") + e.what()};
  } catch (const fdi::InputError& e) {
    return {2, std::string("fdi: ") + e.what()};
  } catch (const UsageError& e) {
    return {2, std::string("fdi: ") + e.what()};
  } catch (const std::invalid_argument& e) {
    return {2, std::string("fdi: ") + e.what()};
  } catch (const std::length_error& e) {  // a size or search limit reached
    return {1, std::string("fdi: numerical failure: ") + e.what()};
  } catch (const std::logic_error& e) {  // not the input, not the numbers: a bug of fdi
    return {1, std::string("fdi: internal error (please report it with the command line): ") + e.what()};
  } catch (const std::bad_alloc&) {
    return {1, "fdi: out of memory"};
  } catch (const std::exception& e) {  // fdi::NumericalError and what a library reports so
    return {1, std::string("fdi: numerical failure: ") + e.what()};
  } catch (...) {
    return {1, "fdi: internal error (please report it with the command line): unknown exception"};
  }
}

}  // namespace fdi::cli

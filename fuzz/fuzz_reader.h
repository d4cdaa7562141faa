// The one rule of every harness in fuzz/: a reader handed arbitrary bytes either returns or
// throws the project's bad-input type (fdi::InputError; the expression compiler's ExpressionError;
// a NumericalError of a value the file defines); anything else -- a crash, a sanitizer report, an
// uncaught exception, a hang, running out of memory -- is a finding (libFuzzer stops on it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fdi/core/input_error.h"
#include "fdi/core/status.h"

namespace fdi::fuzz {

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

template <class Read>
int read_or_reject(const std::uint8_t* data, std::size_t size, Read read) {
  try {
    read(text(data, size));
  } catch (const InputError&) {
  } catch (const NumericalError&) {
  }
  return 0;
}

}  // namespace fdi::fuzz

// libFuzzer harness: the runtime's design reader (fdi-design/1: strict JSON, then the format
// checks and validate()), the one a target runs through the C API.
#include "fdi/runtime/load_design.h"
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fdi::fuzz::read_or_reject(data, size, [](std::string_view t) { (void)fdi::runtime::parse_design(t, "fuzz.json"); });
}

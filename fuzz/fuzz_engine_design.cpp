// libFuzzer harness: the engine's design reader (runtime document -> DesignSpec).
#include "fdi/export/design_file.h"
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fdi::fuzz::read_or_reject(data, size, [](std::string_view t) { (void)fdi::parse_design_json(t, "fuzz.json"); });
}

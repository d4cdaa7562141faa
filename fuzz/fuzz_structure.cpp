// libFuzzer harness: the structure-file reader (fdi-structure/1).
#include "fdi/structure/structure_file.h"
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fdi::fuzz::read_or_reject(data, size, [](std::string_view t) { (void)fdi::parse_structure(t, "fuzz.toml"); });
}

// libFuzzer harness: the scenario reader (fdi-scenario/1). CSV files a scenario names are looked
// up in a directory that does not exist, so the harness reads nothing but its input.
#include "fdi/evaluation/scenario.h"
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fdi::fuzz::read_or_reject(data, size, [](std::string_view t) {
    (void)fdi::parse_scenario(t, "fuzz.toml", "/nonexistent-fdi-fuzz");
  });
}

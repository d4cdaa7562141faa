// libFuzzer harness: the estimation-spec reader (fdi-estimation/1).
#include "fdi/estimation/estimation_spec.h"
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fdi::fuzz::read_or_reject(data, size, [](std::string_view t) {
    (void)fdi::estimation::EstimationSpec::parse(t, "fuzz.toml", "/nonexistent-fdi-fuzz");
  });
}

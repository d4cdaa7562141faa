// libFuzzer harness: the model reader (fdi-model/1, TOML through the one I/O layer, expressions).
#include "fdi/model/model_file.h"
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fdi::fuzz::read_or_reject(data, size, [](std::string_view t) { (void)fdi::Model::parse(t, "fuzz.toml"); });
}

// libFuzzer harness: the CSV log reader (the one log type, fdi/model/log_file.h).
#include "fdi/model/log_file.h"
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fdi::fuzz::read_or_reject(data, size, [](std::string_view t) { (void)fdi::parse_log(t, "fuzz.csv"); });
}

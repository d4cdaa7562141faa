// SHA-256 (FIPS 180-4) of a byte string, for the provenance of model files: a design records
// the digest of the model it was computed from. Plain, unoptimised; ~10 ns per byte.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace fdi {

// The 32-byte digest.
std::array<std::uint8_t, 32> sha256(std::string_view bytes);
// The digest as 64 lower-case hexadecimal digits.
std::string sha256_hex(std::string_view bytes);

}  // namespace fdi

// The runtime's copy of the name rule of the engine's readers (it links nothing of lib/):
// the names of the document fdi-design/1 (signals, faults, generators, observers, ARR units)
// follow the rule of fdi/core/name_rule.h: both call the one text in fdi/error/name_rule.h
// (tests/unit/export/name_rule_test.cpp runs both on the same strings).
//
// A name is 1 to kMaxNameBytes (255) bytes of well-formed UTF-8 without control characters
// (U+0000-U+001F, U+007F, U+0080-U+009F), without ',' and '"' (the separator and the quote of
// the CSV headers and the C string literals the outputs write), and without a leading or
// trailing space. name_problem() returns "" for a valid name, else the problem, e.g.
// `the name "a,b" contains ','` (the name shown with non-printable bytes as \xNN).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "fdi/error/name_rule.h"  // the rule itself, one text for engine and runtime

namespace fdi::runtime {

inline constexpr std::size_t kMaxNameBytes = names::kMaxNameBytes;

std::string name_problem(std::string_view name);

}  // namespace fdi::runtime

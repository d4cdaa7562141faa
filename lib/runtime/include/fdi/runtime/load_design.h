// Reading a design file "fdi-design/1" (docs/design_file.md) into a Design.
//
// A small strict JSON reader of the runtime's own (RFC 8259: no comments, no trailing commas,
// no NaN/Infinity literals, no duplicate keys, UTF-8 strings), then the checks of validate().
// Every rejection is a DesignError naming the key path and the problem, e.g.
// "residual_generators[2].A[1][3]: not a finite number"; a syntax error names the key being
// read and the line and column. Loading allocates; evaluation (evaluator.h) does not.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "fdi/runtime/design.h"

namespace fdi::runtime {

// Limits of the runtime's JSON reader, for every document it reads (design files, sections, the
// C API's fdi_design_parse / fdi_arr_parse text): the parser recurses once per nested array or
// object, so the depth bounds its stack use whatever the input. Beyond a limit: a DesignError
// naming it (the key path reached, line and column).
struct JsonLimits {
  static constexpr int max_depth = 64;                               // nested arrays and objects
  static constexpr std::size_t max_bytes = std::size_t{256} << 20;  // 256 MiB of text
};

// Parses and validates JSON text. `file` only prefixes error messages. The document's
// "estimation" and "arr" sections, when present, are read and checked into Design::estimation and
// Design::arr (parse_estimation, parse_arr); validate() does not need them.
Design parse_design(std::string_view json_text, const std::string& file = {});

// Reads the file whole, then parse_design(). A file that cannot be read is a DesignError.
Design load_design(const std::string& path);

// The document as written, with the checks of the format only (check_document(), not the
// runtime's validate()): for tools that read a design to change it (the engine's read_design,
// which also reads continuous-time units). Unknown keys are kept (extra_json) and written back
// by to_json().
Design parse_design_document(std::string_view json_text, const std::string& file = {});
Design load_design_document(const std::string& path);

}  // namespace fdi::runtime

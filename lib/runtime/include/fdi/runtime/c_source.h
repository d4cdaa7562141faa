// A loaded design as C99 source for targets without a file system: static const arrays and an
// accessor `const fdi_design_desc* <symbol>(void)`, to compile with fdi_runtime.h and link with
// the runtime. Numbers are written with 17 significant digits, so the evaluator gives bit-for-bit
// the results of the JSON-loaded design. The tool fdi_runtime_cgen does this from a file.
#pragma once

#include <string>

#include "fdi/runtime/design.h"

namespace fdi::runtime {

// `symbol` must be a C identifier (std::invalid_argument otherwise). Validates the design.
std::string generate_c_source(const Design& d, const std::string& symbol);

}  // namespace fdi::runtime

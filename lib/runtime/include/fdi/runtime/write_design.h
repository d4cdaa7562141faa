// Writing a Design as "fdi-design/1" JSON text: the canonical form of docs/design_file.md,
// numbers with 17 significant digits (they read back bit for bit). Used for round trips and by
// tools that edit a design (e.g. set its thresholds); the design engine writes the same format.
#pragma once

#include <string>

#include "fdi/runtime/design.h"

namespace fdi::runtime {

std::string to_json(const Design& d);

}  // namespace fdi::runtime

// A loaded design as C99 source for targets without a file system: static const arrays and
// accessors, to compile with fdi_runtime.h and link with the runtime. Numbers are written with 17
// significant digits, so the evaluator and the ARR unit give bit-for-bit the results of the
// JSON-loaded design. The tools fdi_runtime_cgen and fdi export-c do this from a file.
//
// Accessors of a generated file, for a symbol S:
//   const fdi_design_desc* S(void)      the residual generators and observers (fdi_init)
//   const fdi_arr_desc*    S_arr(void)  the "arr" section (fdi_arr_from_desc, then fdi_arr_init)
#pragma once

#include <string>
#include <string_view>

#include "fdi/runtime/arr_unit.h"
#include "fdi/runtime/design.h"

namespace fdi::runtime {

// `symbol` must be a C identifier of at most 200 characters, not a C99 keyword, not beginning
// with fdi_ or FDI_ (fdi_runtime.h's names) (std::invalid_argument otherwise). Names of the design
// are written as escaped string literals, and in comments with '*' escaped too, so no name can
// end a comment or become code. Validates the design (DesignError).
std::string generate_c_source(const Design& d, const std::string& symbol);
// The "arr" section alone: `const fdi_arr_desc* <symbol>_arr(void)`.
std::string generate_c_source(const ArrDesign& d, const std::string& symbol);
// A whole design file (JSON text): S(void) when the document has residual generators or
// observers, S_arr(void) when it has an "arr" section, both in one file when it has both.
// DesignError (naming `file` and the key) for a document the loaders reject.
std::string generate_document_c_source(std::string_view json_text, const std::string& symbol, const std::string& file = {});
// generate_document_c_source of the file at `path` (DesignError when it cannot be read).
std::string load_c_source(const std::string& path, const std::string& symbol);

}  // namespace fdi::runtime

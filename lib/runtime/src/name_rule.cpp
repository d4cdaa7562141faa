#include "fdi/runtime/name_rule.h"

#include "fdi/error/name_rule.h"

namespace fdi::runtime {

std::string name_problem(std::string_view name) { return names::name_problem(name); }

}  // namespace fdi::runtime

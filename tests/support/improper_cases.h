// Improper (polynomial) transfer matrices realized exactly by the model layer's transfer
// realization (E singular), shared by the nullspace and synthesis tests.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fdi/model/expression.h"
#include "fdi/model/state_space.h"
#include "fdi/model/transfer_function.h"

namespace fdi::test {

// The exact realization of the rows x cols matrix of entries in s (column-major, as
// realize_transfer), without parameters.
inline StateSpace from_transfer(const std::vector<std::string>& texts, Index rows, Index cols) {
  std::vector<RationalFunction> g;
  for (const auto& t : texts) {
    const Expression e =
        Expression::compile(t, [](std::string_view) -> std::optional<std::size_t> { return 0; });
    g.push_back(evaluate_rational(e, {}, 0));
  }
  const ExactRealization r = realize_transfer(g, rows, cols);
  return r.proper ? StateSpace(r.A, r.B, r.C, r.D) : StateSpace(r.A, r.E, r.B, r.C, r.D);
}

// Zuniga & Henrion (2009), Example 3: G = [1 2; -2 s; 2 2s; -2s^2 s^3; -2+s^3 s+s^3], normal
// rank 2, left minimal indices 1, 2, 3, no finite pole; 19 states in the exact realization.
inline StateSpace zuniga_henrion() {
  return from_transfer({"1", "-2", "2", "-2*s^2", "-2+s^3", "2", "s", "2*s", "s^3", "s+s^3"}, 5, 2);
}

}  // namespace fdi::test

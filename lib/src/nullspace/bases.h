// The two simple-basis methods of simple_basis.h (internal to the nullspace layer); `basis` is
// standardized (E = I) by simple_basis().
#pragma once

#include "fdi/nullspace/simple_basis.h"

namespace fdi::detail {

// The basis system with the signals of `b` (inputs) and the simple basis' row and state names.
inline StateSpace named_basis(Matrix A, Matrix B, Matrix C, Matrix D, const StateSpace& b) {
  const Index n = A.rows(), p = C.rows();
  StateSpace s(std::move(A), std::move(B), std::move(C), std::move(D), b.ts());
  s.set_inputs(b.inputs());
  s.set_outputs(numbered_signals("n", p, "r"));
  s.set_states(numbered_signals("z", n, "x"));
  return s;
}

SimpleBasis simple_basis_chains(const StateSpace& basis, const PoleSpec& poles, double tol);
SimpleBasis simple_basis_deflation(const StateSpace& basis, const PoleSpec& poles, double tol);

}  // namespace fdi::detail

#include "fdi/structure/observability.h"

#include <algorithm>
#include <stdexcept>

#include "bipartite.h"
#include "fdi/structure/dulmage_mendelsohn.h"
#include "fdi/structure/model_structure.h"

namespace fdi {

StructuralObservability structural_observability(const StructuralModel& model) {
  const DmDecomposition d = dulmage_mendelsohn(model);
  StructuralObservability o;
  o.undetermined = d.under_unknowns;
  for (const auto& h : d.hall) {
    bool integrates = false;
    for (std::size_t k = 0; k < h.equations.size() && !integrates; ++k) {
      const Index e = h.equations[k];
      if (model.equation_kind(e) != EquationKind::differential) continue;
      integrates = h.equations.size() > 1 || h.unknowns[k] == model.integral_of(e);
    }
    if (integrates) o.integration.insert(o.integration.end(), h.unknowns.begin(), h.unknowns.end());
  }
  std::sort(o.undetermined.begin(), o.undetermined.end());
  std::sort(o.integration.begin(), o.integration.end());
  o.observable = o.undetermined.empty() && o.integration.empty();
  return o;
}

LinObservability lin_observability(const StateSpace& sys, double zero_tolerance) {
  if (sys.is_descriptor()) throw std::invalid_argument("lin_observability: descriptor systems are not supported");
  const Index n = sys.order(), p = sys.num_outputs();
  const Matrix& A = sys.A();
  const Matrix& C = sys.C();
  double scale = 0;
  if (A.size()) scale = std::max(scale, A.cwiseAbs().maxCoeff());
  if (C.size()) scale = std::max(scale, C.cwiseAbs().maxCoeff());
  const double t = zero_tolerance > 0 ? zero_tolerance * scale : structural_zero_tolerance(scale);
  LinObservability r;
  // Output connectivity: backwards from the states seen by an output, along x_j -> x_i when
  // A(i, j) != 0.
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  std::vector<Index> queue;
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < p; ++i)
      if (std::abs(C(i, j)) > t) {
        seen[static_cast<std::size_t>(j)] = 1;
        queue.push_back(j);
        break;
      }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    const Index i = queue[h];
    for (Index j = 0; j < n; ++j)
      if (!seen[static_cast<std::size_t>(j)] && std::abs(A(i, j)) > t) {
        seen[static_cast<std::size_t>(j)] = 1;
        queue.push_back(j);
      }
  }
  for (Index j = 0; j < n; ++j)
    if (!seen[static_cast<std::size_t>(j)]) r.not_output_connected.push_back(j);
  // Term rank of [A; C]: a maximum matching of rows to state columns.
  detail::Graph g;
  g.rows = static_cast<int>(n + p);
  g.cols = static_cast<int>(n);
  for (Index i = 0; i < n + p; ++i) {
    for (Index j = 0; j < n; ++j)
      if (std::abs(i < n ? A(i, j) : C(i - n, j)) > t) g.radj.push_back(static_cast<int>(j));
    g.rptr.push_back(static_cast<int>(g.radj.size()));
  }
  g.finish();
  r.term_rank = detail::maximum_matching(g).size;
  r.observable = r.not_output_connected.empty() && r.term_rank == n;
  return r;
}

}  // namespace fdi

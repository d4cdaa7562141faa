#include "fdi/synthesis/achievable_signatures.h"

#include <algorithm>
#include <map>
#include <set>

#include "fdi/analysis/hinf_norm.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/core/status.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/interconnect.h"
#include "fdi/nullspace/left_nullspace.h"
#include "fdi/nullspace/simple_basis.h"

#include <cmath>
#include <stdexcept>

namespace fdi {
namespace {

// A stable basis (poles at the default locations) so that H-infinity norms are finite, with
// every row scaled to unit H-infinity norm: the relative zero test then judges each row on its
// own size (a row with large gains must not make the others' entries look like zeros: in the
// wheel drive the omega_s row is 1e4 times the U row).
StateSpace stable_basis(const StateSpace& basis, double tol) {
  const SimpleBasis sb = simple_basis(basis, PoleSpec{}, tol);
  if (!usable(sb.status)) throw NumericalError("achievable_signatures: " + sb.message);
  return unit_rows(sb.basis);
}

struct Search {
  const SignatureOptions& opt;
  std::set<std::vector<int>> visited;
  std::map<std::vector<int>, Index> found;  // signature -> node dimension
  Index nodes = 0;

  StateSpace Gf;  // the fault columns at the measurements [y; u]

  // R: residuals x faults; Ntot: the composed basis with R = Ntot Gf. The weak test is
  // pointwise_fault_gains(R, Ntot, Gf) > FDtol, as exact_fault_detection judges a generator, so
  // that every signature listed here can be designed there with the same FDtol.
  // mask: the parent's signature; a column zero there stays zero (N2 R_j = 0 if R_j = 0; its
  // computed value is rounding noise divided by a rounding-size scale).
  void visit(const StateSpace& R, const StateSpace& Ntot, const std::vector<int>& mask) {
    ++nodes;
    FaultStructure fs = fault_structure(R, Ntot, Gf, opt.structure);
    for (std::size_t j = 0; j < mask.size(); ++j)
      if (!mask[j]) fs.weak[j] = fs.strong[j] = 0;
    const std::vector<int>& sig = fs.weak;
    if (!visited.insert(sig).second) return;
    const bool nonzero = std::find(sig.begin(), sig.end(), 1) != sig.end();
    if (!nonzero) return;
    bool strong_ok = true;
    for (std::size_t j = 0; j < sig.size(); ++j) strong_ok = strong_ok && (!sig[j] || fs.strong[j]);
    if (!opt.strong || strong_ok) found.emplace(sig, R.num_outputs());
    if (R.num_outputs() <= 1) return;  // decoupling one more fault leaves nothing
    std::vector<Index> all(static_cast<std::size_t>(R.num_outputs()));
    for (Index i = 0; i < R.num_outputs(); ++i) all[static_cast<std::size_t>(i)] = i;
    StaircaseOptions so;
    so.tol = opt.tol;
    NullspaceOptions no;
    no.tol = opt.tol;
    for (std::size_t j = 0; j < sig.size(); ++j) {
      if (!sig[j]) continue;
      const LeftNullspace ln = left_nullspace(R.subsystem(all, {static_cast<Index>(j)}), no);
      if (ln.basis.num_outputs() == 0) continue;
      const StateSpace N2 = stable_basis(ln.basis, opt.tol);
      const StateSpace child = minimal_realization(series(R, N2), so).system;
      const StateSpace Nchild = minimal_realization(series(Ntot, N2), so).system;
      visit(child, Nchild, sig);
    }
  }
};

}  // namespace

AchievableSignatures achievable_signatures(const FaultPlant& fp, const SignatureOptions& options) {
  AchievableSignatures out;
  out.faults = fp.faults;
  const StateSpace& P = fp.plant;
  SignatureOptions opt = options;  // one absolute rank tolerance when the caller gave atol / rtol
  opt.tol = tol::user_rank_tolerance(options.tol, options.rtol, tol::scale_of(P.A(), P.E(), P.B(), P.C(), P.D()));
  std::vector<Index> dec = P.input_indices("u");
  for (Index j : P.input_indices("d")) dec.push_back(j);
  const StateSpace G1 = plant_to_reads(fp, dec);
  NullspaceOptions no;
  no.tol = opt.tol;
  const LeftNullspace ln = left_nullspace(G1, no);
  if (ln.basis.num_outputs() == 0 || fp.nf == 0) return out;
  const StateSpace Gf = plant_to_reads(fp, P.input_indices("f"));
  StaircaseOptions so;
  so.tol = opt.tol;
  const StateSpace N = stable_basis(ln.basis, opt.tol);
  const StateSpace R = minimal_realization(series(Gf, N), so).system;
  Search s{opt, {}, {}, 0, Gf};
  s.visit(R, N, std::vector<int>(static_cast<std::size_t>(fp.nf), 1));
  out.nodes_visited = s.nodes;
  std::vector<std::pair<std::vector<int>, Index>> v(s.found.begin(), s.found.end());
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    const int ca = static_cast<int>(std::count(a.first.begin(), a.first.end(), 1));
    const int cb = static_cast<int>(std::count(b.first.begin(), b.first.end(), 1));
    if (ca != cb) return ca > cb;
    return a.first > b.first;
  });
  for (auto& [sig, dim] : v) {
    out.signatures.push_back(sig);
    out.nullspace_dim.push_back(dim);
  }
  return out;
}

}  // namespace fdi

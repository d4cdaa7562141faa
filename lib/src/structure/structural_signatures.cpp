#include "fdi/structure/structural_signatures.h"

#include <algorithm>
#include <stdexcept>

#include "fdi/structure/diagnosability.h"

namespace fdi {

std::vector<std::vector<std::uint8_t>> structural_signatures(const StructuralModel& model,
                                                             const std::vector<std::vector<Index>>& mso_sets) {
  const std::size_t nf = model.faults().size();
  if (nf > 24) throw std::invalid_argument("structural_signatures: more than 24 faults");
  const auto fsm = fault_signature_matrix(model, mso_sets);
  // Bit (nf-1-k) for fault k, so that sorting masks in decreasing order sorts the rows.
  std::vector<std::uint32_t> sig;
  for (const auto& row : fsm) {
    std::uint32_t m = 0;
    for (std::size_t k = 0; k < nf; ++k)
      if (row[k]) m |= 1u << (nf - 1 - k);
    if (m) sig.push_back(m);
  }
  std::sort(sig.begin(), sig.end());
  sig.erase(std::unique(sig.begin(), sig.end()), sig.end());
  std::vector<std::uint32_t> out;
  const std::uint32_t full = nf == 0 ? 0u : (nf == 32 ? ~0u : (1u << nf) - 1u);
  for (std::uint32_t S = 1; S <= full && S != 0; ++S) {
    std::uint32_t u = 0;
    for (std::uint32_t s : sig)
      if ((s & ~S) == 0) u |= s;
    if (u == S) out.push_back(S);
    if (S == full) break;
  }
  std::sort(out.rbegin(), out.rend());
  std::vector<std::vector<std::uint8_t>> rows;
  for (std::uint32_t m : out) {
    std::vector<std::uint8_t> r(nf, 0);
    for (std::size_t k = 0; k < nf; ++k) r[k] = (m >> (nf - 1 - k)) & 1u;
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace fdi

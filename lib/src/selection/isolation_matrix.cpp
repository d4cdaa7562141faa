#include "fdi/selection/isolation_matrix.h"

#include <stdexcept>
#include <string>

namespace fdi {

BoolMatrix isolation_matrix(const std::vector<Signature>& rows, std::size_t nf) {
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != nf)
      throw std::invalid_argument("isolation_matrix: rows[" + std::to_string(r) + "] has " +
                                  std::to_string(rows[r].size()) + " entries for " + std::to_string(nf) + " faults");
    for (int b : rows[r])
      if (b != 0 && b != 1) throw std::invalid_argument("isolation_matrix: rows[" + std::to_string(r) + "]: entries must be 0 or 1");
  }
  BoolMatrix M(nf, std::vector<int>(nf, 0));
  for (std::size_t i = 0; i < nf; ++i)
    for (std::size_t j = 0; j < nf; ++j) {
      if (i == j) {
        M[i][j] = 1;
        continue;
      }
      bool reachable = true;
      for (const Signature& s : rows) reachable = reachable && !(s[j] == 1 && s[i] == 0);
      M[i][j] = reachable ? 1 : 0;
    }
  return M;
}

BoolMatrix isolation_matrix(const std::vector<Signature>& S, const std::vector<Index>& subset, std::size_t nf) {
  std::vector<Signature> rows;
  rows.reserve(subset.size());
  for (Index k : subset) rows.push_back(S.at(static_cast<std::size_t>(k)));
  return isolation_matrix(rows, nf);
}

long count_ones(const BoolMatrix& M) {
  long n = 0;
  for (const auto& r : M)
    for (int b : r) n += b;
  return n;
}

std::vector<std::vector<Index>> isolability_classes(const BoolMatrix& M) {
  const std::size_t nf = M.size();
  std::vector<int> cls(nf, -1);
  std::vector<std::vector<Index>> out;
  for (std::size_t i = 0; i < nf; ++i) {
    if (cls[i] >= 0) continue;
    cls[i] = static_cast<int>(out.size());
    out.push_back({static_cast<Index>(i)});
    for (std::size_t j = i + 1; j < nf; ++j)
      if (cls[j] < 0 && M[i][j] && M[j][i]) {
        cls[j] = cls[i];
        out.back().push_back(static_cast<Index>(j));
      }
  }
  return out;
}

}  // namespace fdi

#include "fdi/selection/residual_selection.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fdi {
namespace {

std::size_t num_faults(const std::vector<Signature>& S, const std::vector<double>& gamma) {
  if (S.size() != gamma.size())
    throw std::invalid_argument("selection: " + std::to_string(S.size()) + " signatures but " +
                                std::to_string(gamma.size()) + " gamma values");
  const std::size_t nf = S.empty() ? 0 : S.front().size();
  (void)isolation_matrix(S, nf);  // validates every row
  return nf;
}

// Step 3: drop, from the least robust, the candidates the others make redundant.
void remove_redundant(const std::vector<Signature>& S, const std::vector<Index>& rank_pos, std::size_t nf,
                      SelectionResult& r) {
  const BoolMatrix full = isolation_matrix(S, r.selected, nf);
  std::vector<Index> order = r.selected;
  std::sort(order.begin(), order.end(), [&](Index a, Index b) {
    return rank_pos[static_cast<std::size_t>(a)] > rank_pos[static_cast<std::size_t>(b)];
  });
  std::vector<Index> keep = r.selected;
  for (Index c : order) {
    std::vector<Index> without;
    for (Index k : keep)
      if (k != c) without.push_back(k);
    if (isolation_matrix(S, without, nf) == full) {
      keep = without;
      r.removed.push_back(c);
    }
  }
  std::sort(keep.begin(), keep.end(), [&](Index a, Index b) {
    return rank_pos[static_cast<std::size_t>(a)] < rank_pos[static_cast<std::size_t>(b)];
  });
  r.selected = keep;
  r.isolation = isolation_matrix(S, r.selected, nf);
  r.ones = count_ones(r.isolation);
}

// Ones of the isolation matrix of `set` plus candidate c.
long ones_with(const std::vector<Signature>& S, std::vector<Index> set, Index c, std::size_t nf) {
  set.push_back(c);
  return count_ones(isolation_matrix(S, set, nf));
}

std::vector<Index> positions(const std::vector<Index>& ranking) {
  std::vector<Index> pos(ranking.size());
  for (std::size_t k = 0; k < ranking.size(); ++k) pos[static_cast<std::size_t>(ranking[k])] = static_cast<Index>(k);
  return pos;
}

}  // namespace

std::vector<Index> rank_by_gamma(const std::vector<double>& gamma) {
  std::vector<Index> r(gamma.size());
  for (std::size_t k = 0; k < r.size(); ++k) r[k] = static_cast<Index>(k);
  std::stable_sort(r.begin(), r.end(), [&](Index a, Index b) {
    const double ga = gamma[static_cast<std::size_t>(a)], gb = gamma[static_cast<std::size_t>(b)];
    const bool fa = std::isfinite(ga), fb = std::isfinite(gb);
    if (fa != fb) return fa;
    return fa && ga < gb;
  });
  return r;
}

std::vector<Index> rank_by_margin(const std::vector<double>& margin, const std::vector<double>& gamma) {
  if (margin.size() != gamma.size())
    throw std::invalid_argument("rank_by_margin: " + std::to_string(margin.size()) + " margins but " +
                                std::to_string(gamma.size()) + " gamma values");
  const std::vector<Index> by_gamma = rank_by_gamma(gamma);
  std::vector<Index> r = by_gamma;
  std::stable_sort(r.begin(), r.end(), [&](Index a, Index b) {
    const double ma = margin[static_cast<std::size_t>(a)], mb = margin[static_cast<std::size_t>(b)];
    if (std::isnan(ma) != std::isnan(mb)) return std::isnan(mb);
    return ma > mb;  // equal (or both NaN): the gamma order stands
  });
  return r;
}

SelectionResult robust_selection(const std::vector<Signature>& S, const std::vector<double>& gamma) {
  (void)num_faults(S, gamma);
  return ranked_selection(S, rank_by_gamma(gamma));
}

SelectionResult margin_selection(const std::vector<Signature>& S, const std::vector<double>& margin,
                                 const std::vector<double>& gamma) {
  (void)num_faults(S, gamma);
  return ranked_selection(S, rank_by_margin(margin, gamma));
}

SelectionResult ranked_selection(const std::vector<Signature>& S, const std::vector<Index>& ranking) {
  const std::size_t nf = S.empty() ? 0 : S.front().size();
  (void)isolation_matrix(S, nf);
  std::vector<char> seen(S.size(), 0);
  for (Index c : ranking)
    if (c < 0 || static_cast<std::size_t>(c) >= S.size() || seen[static_cast<std::size_t>(c)]++)
      throw std::invalid_argument("ranked_selection: ranking is not a permutation of the candidates");
  if (ranking.size() != S.size()) throw std::invalid_argument("ranked_selection: ranking is not a permutation of the candidates");
  SelectionResult r;
  r.ranking = ranking;
  long ones = static_cast<long>(nf * nf);  // the empty set tells nothing apart
  for (Index c : r.ranking) {
    const long n = ones_with(S, r.selected, c, nf);
    if (n < ones) {
      ones = n;
      r.selected.push_back(c);
      r.scanned.push_back(c);
    }
  }
  remove_redundant(S, positions(r.ranking), nf, r);
  return r;
}

SelectionResult greedy_selection(const std::vector<Signature>& S, const std::vector<double>& gamma) {
  const std::size_t nf = num_faults(S, gamma);
  SelectionResult r;
  r.ranking = rank_by_gamma(gamma);
  long ones = static_cast<long>(nf * nf);
  std::vector<char> used(S.size(), 0);
  for (;;) {
    Index best = -1;
    long best_n = ones;
    for (Index c : r.ranking) {  // ranking order breaks ties towards robustness
      if (used[static_cast<std::size_t>(c)]) continue;
      const long n = ones_with(S, r.selected, c, nf);
      if (n < best_n) {
        best_n = n;
        best = c;
      }
    }
    if (best < 0) break;
    used[static_cast<std::size_t>(best)] = 1;
    r.selected.push_back(best);
    r.scanned.push_back(best);
    ones = best_n;
  }
  remove_redundant(S, positions(r.ranking), nf, r);
  return r;
}

}  // namespace fdi

// "Did you mean ...?" for a misspelt key or name in an input file: the one suggestion rule of
// every reader (model, scenario, estimation and structure files, the command line).
//
// edit_distance() is the Levenshtein distance, case-insensitive (a wrong case counts as a small
// typo), in O(|a| |b|) time and O(|b|) memory. did_you_mean() picks the closest candidate within
// a third of the word's length (at least 2 edits); ties go to a candidate with the same first
// letter (so "B" suggests "Bu", not "A"), then to the first listed.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace fdi {

inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)", or "" when no candidate is that close.
template <typename Range>
std::string did_you_mean(std::string_view word, const Range& candidates) {
  auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
  std::string best;
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  std::size_t best_score = 2 * limit + 2;
  for (const auto& c : candidates) {
    const std::string_view cv(c);
    // The distance is at least the difference of the lengths: skip without the O(|a| |b|) work
    // (a name of 10^5 characters against 10^5 parameters).
    if (std::max(word.size(), cv.size()) - std::min(word.size(), cv.size()) > limit) continue;
    const std::size_t d = edit_distance(word, cv);
    if (d > limit) continue;
    const bool same_start = !word.empty() && !cv.empty() && lower(word[0]) == lower(cv[0]);
    const std::size_t score = 2 * d + (same_start ? 0 : 1);
    if (score < best_score) {
      best_score = score;
      best = std::string(cv);
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

}  // namespace fdi

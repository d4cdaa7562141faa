// Internal text helpers of the model-file layer: valid identifiers, "did you mean ...?"
// suggestions, numbers in messages.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace fdi::detail {

// A number for a message: 12 significant digits; NaN and Inf without sign noise ("nan", "inf",
// "-inf").
inline std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// A name usable in expressions and logs: a letter or '_', then letters, digits or '_'.
inline bool is_identifier(std::string_view s) {
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (s.empty() || !alpha(s[0])) return false;
  return std::all_of(s.begin(), s.end(),
                     [&](char c) { return alpha(c) || (c >= '0' && c <= '9'); });
}

// Levenshtein distance, case-insensitive (a wrong case counts as a small typo).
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

// " (did you mean 'x'?)" for the closest candidate within a third of the word's length (at
// least 2 edits), "" if none is that close. Ties go to a candidate with the same first letter
// (so "B" suggests "Bu", not "A").
template <typename Range>
std::string did_you_mean(std::string_view word, const Range& candidates) {
  auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
  std::string best;
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  std::size_t best_score = 2 * limit + 2;
  for (const auto& c : candidates) {
    const std::string_view cv(c);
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

}  // namespace fdi::detail

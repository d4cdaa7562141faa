#include "fdi/estimation/signature_table.h"

#include <algorithm>
#include <stdexcept>

namespace fdi::estimation {

int SignatureTable::weight(std::size_t n) const {
  int w = 0;
  for (int v : D.at(n)) w += v;
  return w;
}

void SignatureTable::validate() const {
  if (D.size() != faults.size()) throw std::invalid_argument("signature table: one row per fault");
  for (std::size_t n = 0; n < D.size(); ++n) {
    if (D[n].size() != sets.size())
      throw std::invalid_argument("signature table: row " + faults[n] + " has " + std::to_string(D[n].size()) +
                                  " entries for " + std::to_string(sets.size()) + " sets");
    for (int v : D[n])
      if (v != 0 && v != 1) throw std::invalid_argument("signature table: entries must be 0 or 1");
  }
}

SignatureTable SignatureTable::columns(const std::vector<std::size_t>& cols) const {
  SignatureTable t;
  t.faults = faults;
  for (std::size_t h : cols) t.sets.push_back(sets.at(h));
  for (const auto& row : D) {
    std::vector<int> r;
    for (std::size_t h : cols) r.push_back(row.at(h));
    t.D.push_back(std::move(r));
  }
  return t;
}

SignatureTable signature_table(const std::vector<FaultSignals>& faults, const std::vector<SetSignals>& sets) {
  SignatureTable t;
  for (const auto& f : faults) t.faults.push_back(f.name);
  for (const auto& s : sets) t.sets.push_back(s.name);
  for (const auto& f : faults) {
    std::vector<int> row;
    for (const auto& s : sets) {
      bool uses = false;
      for (const auto& sig : f.signals)
        uses = uses || std::find(s.signals.begin(), s.signals.end(), sig) != s.signals.end();
      row.push_back(uses ? 1 : 0);
    }
    t.D.push_back(std::move(row));
  }
  return t;
}

Isolability isolability(const SignatureTable& t) {
  t.validate();
  const std::size_t F = t.faults.size();
  Isolability r;
  r.confusable_single.assign(F, std::vector<int>(F, 0));
  r.confusable_multiple.assign(F, std::vector<int>(F, 0));
  std::vector<int> cls(F, -1);
  for (std::size_t n = 0; n < F; ++n) {
    if (t.weight(n) == 0) r.undetectable.push_back(n);
    for (std::size_t m = 0; m < F; ++m) {
      const bool equal = t.D[n] == t.D[m];
      bool contained = t.weight(m) > 0;
      for (std::size_t h = 0; h < t.sets.size(); ++h) contained = contained && (t.D[m][h] <= t.D[n][h]);
      r.confusable_single[n][m] = equal ? 1 : 0;
      r.confusable_multiple[n][m] = contained ? 1 : 0;
      if (n < m && equal) r.identical.emplace_back(n, m);
      if (n != m && !equal && contained) r.covering.emplace_back(n, m);
    }
    if (cls[n] < 0) {
      cls[n] = static_cast<int>(r.classes.size());
      r.classes.push_back({n});
      for (std::size_t m = n + 1; m < F; ++m)
        if (cls[m] < 0 && t.D[m] == t.D[n]) {
          cls[m] = cls[n];
          r.classes.back().push_back(m);
        }
    }
  }
  return r;
}

IsolabilityGain isolability_gain(const SignatureTable& before, const SignatureTable& after) {
  if (before.faults != after.faults) throw std::invalid_argument("isolability_gain: the tables have different faults");
  const Isolability b = isolability(before), a = isolability(after);
  IsolabilityGain g;
  const std::size_t F = before.faults.size();
  for (std::size_t n = 0; n < F; ++n)
    for (std::size_t m = n + 1; m < F; ++m) {
      const bool sb = b.confusable_single[n][m] == 0, sa = a.confusable_single[n][m] == 0;
      if (sa && !sb) g.single.emplace_back(before.faults[n], before.faults[m]);
      const bool mb = b.confusable_multiple[n][m] == 0 && b.confusable_multiple[m][n] == 0;
      const bool ma = a.confusable_multiple[n][m] == 0 && a.confusable_multiple[m][n] == 0;
      if (ma && !mb) g.multiple.emplace_back(before.faults[n], before.faults[m]);
    }
  return g;
}

}  // namespace fdi::estimation

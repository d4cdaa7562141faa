#include "fdi/structure/dulmage_mendelsohn.h"

#include <cs.h>

#include <algorithm>
#include <climits>
#include <memory>
#include <new>
#include <numeric>
#include <stdexcept>

namespace fdi {

namespace {

struct CsFree {
  void operator()(cs_di* a) const { cs_di_spfree(a); }
  void operator()(cs_did* d) const { cs_di_dfree(d); }
};

// The incidence matrix of `rows` (local row k = model equation rows[k]) over `cols` (local
// column = position in cols), compressed by columns for CSparse.
std::unique_ptr<cs_di, CsFree> incidence(const StructuralModel& m, std::span<const Index> rows,
                                         const std::vector<Index>& col_of_var, Index ncols) {
  std::size_t nnz = 0;
  for (Index e : rows) nnz += m.unknowns_of(e).size();
  if (rows.size() >= static_cast<std::size_t>(INT_MAX) || nnz >= static_cast<std::size_t>(INT_MAX) ||
      ncols >= INT_MAX)
    throw std::invalid_argument("dulmage_mendelsohn: the model is too large for 32-bit CSparse indices");
  std::unique_ptr<cs_di, CsFree> A(
      cs_di_spalloc(static_cast<int>(rows.size()), static_cast<int>(ncols), static_cast<int>(std::max<std::size_t>(nnz, 1)), 0, 0));
  if (!A) throw std::bad_alloc();
  int* p = A->p;
  int* ix = A->i;
  std::fill(p, p + ncols + 1, 0);
  for (Index e : rows)
    for (Index v : m.unknowns_of(e)) ++p[col_of_var[static_cast<std::size_t>(v)] + 1];
  for (Index j = 0; j < ncols; ++j) p[j + 1] += p[j];
  std::vector<int> next(p, p + ncols);
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (Index v : m.unknowns_of(rows[k])) ix[next[static_cast<std::size_t>(col_of_var[static_cast<std::size_t>(v)])]++] = static_cast<int>(k);
  return A;
}

void check_subset(const StructuralModel& m, std::span<const Index> eqs, const char* who) {
  std::vector<bool> seen(static_cast<std::size_t>(m.num_equations()), false);
  for (Index e : eqs) {
    if (e < 0 || e >= m.num_equations())
      throw std::invalid_argument(std::string(who) + ": equation id " + std::to_string(e) + " out of range");
    if (seen[static_cast<std::size_t>(e)])
      throw std::invalid_argument(std::string(who) + ": equation '" + m.equation_name(e) + "' listed twice");
    seen[static_cast<std::size_t>(e)] = true;
  }
}

DmDecomposition decompose(const StructuralModel& m, std::span<const Index> rows, std::vector<Index> cols,
                          const DmOptions& opt) {
  std::vector<Index> col_of_var(static_cast<std::size_t>(m.num_variables()), -1);
  for (std::size_t j = 0; j < cols.size(); ++j) col_of_var[static_cast<std::size_t>(cols[j])] = static_cast<Index>(j);
  const Index mr = static_cast<Index>(rows.size()), nc = static_cast<Index>(cols.size());
  DmDecomposition d;
  if (mr == 0 || nc == 0) {
    // No equations: every unknown under-determined. No unknowns: every equation redundant.
    d.row_order.assign(rows.begin(), rows.end());
    d.column_order = cols;
    d.under_unknowns = cols;
    d.over_equations.assign(rows.begin(), rows.end());
    d.matched_unknown.assign(rows.size(), -1);
    d.redundancy = mr;
    return d;
  }
  const auto A = incidence(m, rows, col_of_var, nc);
  const std::unique_ptr<cs_did, CsFree> D(cs_di_dmperm(A.get(), opt.seed));
  if (!D) throw std::bad_alloc();
  const int* p = D->p;
  const int* q = D->q;
  const int* rr = D->rr;
  const int* cc = D->cc;
  auto row = [&](int k) { return rows[static_cast<std::size_t>(p[k])]; };
  auto col = [&](int k) { return cols[static_cast<std::size_t>(q[k])]; };
  d.row_order.reserve(rows.size());
  d.column_order.reserve(cols.size());
  for (int k = 0; k < mr; ++k) d.row_order.push_back(row(k));
  for (int k = 0; k < nc; ++k) d.column_order.push_back(col(k));
  // Coarse blocks (cs_dmperm: rows R1 R2 R3 R0 at rr[0..4], columns C0 C1 C2 C3 at cc[0..4]).
  for (int k = rr[0]; k < rr[1]; ++k) d.under_equations.push_back(row(k));
  for (int k = cc[0]; k < cc[2]; ++k) d.under_unknowns.push_back(col(k));
  for (int k = rr[1]; k < rr[2]; ++k) d.just_equations.push_back(row(k));
  for (int k = cc[2]; k < cc[3]; ++k) d.just_unknowns.push_back(col(k));
  for (int k = rr[2]; k < rr[4]; ++k) d.over_equations.push_back(row(k));
  for (int k = cc[3]; k < cc[4]; ++k) d.over_unknowns.push_back(col(k));
  // Matching: sets 1..3 are stored with matched rows and columns in the same order.
  d.matched_unknown.assign(rows.size(), -1);
  for (int k = rr[0]; k < rr[1]; ++k) d.matched_unknown[static_cast<std::size_t>(k)] = col(cc[1] + (k - rr[0]));
  for (int k = rr[1]; k < rr[2]; ++k) d.matched_unknown[static_cast<std::size_t>(k)] = col(cc[2] + (k - rr[1]));
  for (int k = rr[2]; k < rr[3]; ++k) d.matched_unknown[static_cast<std::size_t>(k)] = col(cc[3] + (k - rr[2]));
  d.structural_rank = rr[3];
  d.redundancy = static_cast<Index>(d.over_equations.size()) - static_cast<Index>(d.over_unknowns.size());
  // Fine blocks inside the square part.
  for (int b = 0; b < D->nb; ++b) {
    const int r0 = D->r[b], r1 = D->r[b + 1], s0 = D->s[b], s1 = D->s[b + 1];
    if (r0 < rr[1] || r1 > rr[2] || r1 <= r0) continue;
    HallComponent h;
    for (int k = r0; k < r1; ++k) h.equations.push_back(row(k));
    for (int k = s0; k < s1; ++k) h.unknowns.push_back(col(k));
    d.hall.push_back(std::move(h));
  }
  return d;
}

std::vector<Index> unknowns_of_rows(const StructuralModel& m, std::span<const Index> rows) {
  std::vector<bool> in(static_cast<std::size_t>(m.num_variables()), false);
  std::vector<Index> cols;
  for (Index e : rows)
    for (Index v : m.unknowns_of(e))
      if (!in[static_cast<std::size_t>(v)]) {
        in[static_cast<std::size_t>(v)] = true;
        cols.push_back(v);
      }
  std::sort(cols.begin(), cols.end());
  return cols;
}

std::vector<Index> all_equations(const StructuralModel& m) {
  std::vector<Index> e(static_cast<std::size_t>(m.num_equations()));
  std::iota(e.begin(), e.end(), Index{0});
  return e;
}

}  // namespace

DmDecomposition dulmage_mendelsohn(const StructuralModel& model, const DmOptions& options) {
  const auto rows = all_equations(model);
  return decompose(model, rows, model.unknowns(), options);
}

DmDecomposition dulmage_mendelsohn(const StructuralModel& model, std::span<const Index> equations,
                                   const DmOptions& options) {
  check_subset(model, equations, "dulmage_mendelsohn");
  return decompose(model, equations, unknowns_of_rows(model, equations), options);
}

OverdeterminedPart overdetermined_part(const StructuralModel& model, std::span<const Index> equations) {
  check_subset(model, equations, "overdetermined_part");
  DmDecomposition d = decompose(model, equations, unknowns_of_rows(model, equations), {});
  OverdeterminedPart o;
  o.equations = std::move(d.over_equations);
  std::sort(o.equations.begin(), o.equations.end());
  o.redundancy = d.redundancy;
  return o;
}

OverdeterminedPart overdetermined_part(const StructuralModel& model) {
  const auto rows = all_equations(model);
  return overdetermined_part(model, rows);
}

Index structural_redundancy(const StructuralModel& model, std::span<const Index> equations) {
  return overdetermined_part(model, equations).redundancy;
}

}  // namespace fdi

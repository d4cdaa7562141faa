// Structural analysis benchmarks (README.md beside this file).
//
//   dm/<m>         dulmage_mendelsohn(model) of a random sparse structure with m equations,
//                  against cs_di_dmperm on the same matrix already in compressed-column form:
//                  the toolbox's cost around CSparse (building the matrix from the sparse
//                  model rows, mapping the permutations back to equation and unknown ids).
//   mso/<phi>      find_mso on a random structure of redundancy phi (2..6), time per MSO set,
//                  against one DM of the same model and the basic algorithm (every equation
//                  removed, duplicates found again and dropped) where it finishes.
//   parse/<m>      parse_structure of an fdi-structure/1 text with m equations.
//
// After the Google Benchmark table (or alone with --benchmark_filter=none) a block of ratio
// lines measured by alternating blocks in thread CPU time (minimum of each), each with a check
// of the result. No timing is asserted.
#include <benchmark/benchmark.h>
#include <cs.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <functional>
#include <random>
#include <set>
#include <sstream>

#include "fdi/structure/dulmage_mendelsohn.h"
#include "fdi/structure/mso.h"
#include "fdi/structure/structure_file.h"

namespace {

using fdi::Index;
using fdi::StructuralModel;
using fdi::VariableKind;

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// m equations over 0.97 m unknowns, 1..4 unknowns each (mean 2.5) and a known signal in every
// third: all three DM parts appear, with many small Hall components.
StructuralModel random_sparse(Index m, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  StructuralModel s("random " + std::to_string(m));
  const Index n = m - m * 3 / 100;
  for (Index k = 0; k < n; ++k) s.add_variable("x" + std::to_string(k), VariableKind::unknown);
  const Index y = s.add_variable("y", VariableKind::known);
  std::uniform_int_distribution<Index> pick(0, n - 1);
  std::uniform_int_distribution<int> deg(1, 4);
  std::vector<Index> v;
  for (Index e = 0; e < m; ++e) {
    v.clear();
    const int d = deg(g);
    for (int t = 0; t < d; ++t) v.push_back(pick(g));
    if (e % 3 == 0) v.push_back(y);
    s.add_equation("e" + std::to_string(e), v);
  }
  return s;
}

// The same matrix for CSparse (rows = equations, columns = unknowns; no duplicates: the model
// keeps each unknown once per equation).
cs_di* to_cs(const StructuralModel& s) {
  const Index m = s.num_equations(), n = static_cast<Index>(s.unknowns().size());
  cs_di* T = cs_di_spalloc(static_cast<int>(m), static_cast<int>(n), static_cast<int>(s.num_unknown_entries()), 0, 1);
  for (Index e = 0; e < m; ++e)
    for (Index v : s.unknowns_of(e)) cs_di_entry(T, static_cast<int>(e), static_cast<int>(s.rank(v)), 1.0);
  cs_di* A = cs_di_compress(T);
  cs_di_spfree(T);
  return A;
}

// Redundancy phi: a square part with a zero-free diagonal (x_k in equation k) and fill, plus
// phi extra equations; each equation 2..3 unknowns.
StructuralModel redundancy_model(int phi, Index n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  StructuralModel s("redundancy " + std::to_string(phi));
  for (Index k = 0; k < n; ++k) s.add_variable("x" + std::to_string(k), VariableKind::unknown);
  const Index y = s.add_variable("y", VariableKind::known);
  std::uniform_int_distribution<Index> pick(0, n - 1);
  std::vector<Index> v;
  for (Index e = 0; e < n + phi; ++e) {
    v.clear();
    if (e < n) v.push_back(e);
    const int extra = e < n ? 1 + static_cast<int>(g() % 2) : 2 + static_cast<int>(g() % 2);
    for (int t = 0; t < extra; ++t) v.push_back(pick(g));
    v.push_back(y);
    s.add_equation("e" + std::to_string(e), v);
  }
  return s;
}

constexpr Index kMsoUnknowns = 24;

// The basic algorithm of Krysander-Aslund-Nyberg (their Algorithm 1): remove every equation in
// turn, recurse on the over-determined part, keep distinct MSO sets.
void basic_mso(const StructuralModel& s, const std::vector<Index>& M, std::set<std::vector<Index>>& out,
               std::size_t& nodes) {
  ++nodes;
  const auto plus = fdi::overdetermined_part(s, M);
  if (plus.redundancy == 1) {
    out.insert(plus.equations);
    return;
  }
  for (std::size_t k = 0; k < plus.equations.size(); ++k) {
    std::vector<Index> R = plus.equations;
    R.erase(R.begin() + static_cast<std::ptrdiff_t>(k));
    basic_mso(s, fdi::overdetermined_part(s, R).equations, out, nodes);
  }
}

std::string structure_text(Index m) {
  std::ostringstream t;
  t << "format = \"fdi-structure/1\"\nunknowns = [";
  const Index n = m - m * 3 / 100;
  for (Index k = 0; k < n; ++k) t << (k ? ", " : "") << "\"x" << k << "\"";
  t << "]\nknown = [\"y\"]\n[equations]\n";
  std::mt19937_64 g(5);
  std::uniform_int_distribution<Index> pick(0, n - 1);
  for (Index e = 0; e < m; ++e) {
    std::set<Index> v;
    const int d = 1 + static_cast<int>(g() % 4);
    for (int k = 0; k < d; ++k) v.insert(pick(g));
    t << "e" << e << " = [";
    bool first = true;
    for (Index x : v) {
      t << (first ? "" : ", ") << "\"x" << x << "\"";
      first = false;
    }
    t << (e % 3 == 0 ? ", \"y\"" : "") << "]\n";
  }
  return t.str();
}

// ---- Google Benchmark cases ------------------------------------------------------------------

void BM_DmToolbox(benchmark::State& st) {
  const StructuralModel s = random_sparse(st.range(0), 1);
  for (auto _ : st) benchmark::DoNotOptimize(fdi::dulmage_mendelsohn(s));
}
void BM_CsDmperm(benchmark::State& st) {
  const StructuralModel s = random_sparse(st.range(0), 1);
  cs_di* A = to_cs(s);
  for (auto _ : st) {
    cs_did* D = cs_di_dmperm(A, 0);
    benchmark::DoNotOptimize(D);
    cs_di_dfree(D);
  }
  cs_di_spfree(A);
}
void BM_Mso(benchmark::State& st) {
  const StructuralModel s = redundancy_model(static_cast<int>(st.range(0)), kMsoUnknowns, 11);
  std::size_t n = 0;
  for (auto _ : st) n = fdi::find_mso(s).sets.size();
  st.counters["mso"] = static_cast<double>(n);
  st.counters["per_mso_us"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                                              benchmark::Counter::kInvert);
}
void BM_Parse(benchmark::State& st) {
  const std::string text = structure_text(st.range(0));
  for (auto _ : st) benchmark::DoNotOptimize(fdi::parse_structure(text, "bench.toml"));
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_DmToolbox)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CsDmperm)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Mso)->DenseRange(2, 6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Parse)->Arg(100000)->Unit(benchmark::kMillisecond);

// ---- ratio lines -----------------------------------------------------------------------------

// Minimum over `blocks` alternating blocks of the time per call of a and b.
std::pair<double, double> alternate(const std::function<void()>& a, const std::function<void()>& b, int reps, int blocks) {
  double ta = 1e300, tb = 1e300;
  for (int k = 0; k < blocks; ++k) {
    double t0 = cpu_seconds();
    for (int r = 0; r < reps; ++r) a();
    ta = std::min(ta, (cpu_seconds() - t0) / reps);
    t0 = cpu_seconds();
    for (int r = 0; r < reps; ++r) b();
    tb = std::min(tb, (cpu_seconds() - t0) / reps);
  }
  return {ta, tb};
}

int ratios() {
  bool ok = true;
  for (Index m : {Index{1000}, Index{10000}, Index{100000}}) {
    const StructuralModel s = random_sparse(m, 1);
    cs_di* A = to_cs(s);
    fdi::DmDecomposition d;
    int cs_over = 0;
    const int reps = m >= 100000 ? 2 : m >= 10000 ? 10 : 100;
    const auto [tt, tc] = alternate([&] { d = fdi::dulmage_mendelsohn(s); },
                                    [&] {
                                      cs_did* D = cs_di_dmperm(A, 0);
                                      cs_over = D->rr[4] - D->rr[2];
                                      cs_di_dfree(D);
                                    },
                                    reps, 7);
    const bool check = static_cast<int>(d.over_equations.size()) == cs_over &&
                       d.redundancy == static_cast<Index>(d.over_equations.size() - d.over_unknowns.size());
    ok = ok && check;
    std::printf("dm m=%ld nnz=%ld ratio_to_cs_dmperm=%.2f toolbox_ms=%.3f cs_dmperm_ms=%.3f under=%zu just=%zu hall=%zu over=%zu redundancy=%ld check=%s\n",
                static_cast<long>(m), static_cast<long>(s.num_unknown_entries()), tt / tc, 1e3 * tt, 1e3 * tc,
                d.under_equations.size(), d.just_equations.size(), d.hall.size(), d.over_equations.size(),
                static_cast<long>(d.redundancy), check ? "ok" : "FAILED");
    cs_di_spfree(A);
  }
  for (int phi = 2; phi <= 6; ++phi) {
    const StructuralModel s = redundancy_model(phi, kMsoUnknowns, 11);
    fdi::MsoResult r;
    double tdm = 1e300, tmso = 1e300;
    for (int k = 0; k < 3; ++k) {
      double t0 = cpu_seconds();
      r = fdi::find_mso(s);
      tmso = std::min(tmso, cpu_seconds() - t0);
      t0 = cpu_seconds();
      for (int q = 0; q < 200; ++q) benchmark::DoNotOptimize(fdi::overdetermined_part(s));
      tdm = std::min(tdm, (cpu_seconds() - t0) / 200);
    }
    // The basic algorithm where it finishes quickly.
    std::set<std::vector<Index>> basic;
    std::size_t basic_nodes = 0;
    double tbasic = -1;
    if (phi <= 4) {
      std::vector<Index> all;
      for (Index e = 0; e < s.num_equations(); ++e) all.push_back(e);
      const double t0 = cpu_seconds();
      basic_mso(s, all, basic, basic_nodes);
      tbasic = cpu_seconds() - t0;
    }
    std::set<std::vector<Index>> found(r.sets.begin(), r.sets.end());
    const bool check = r.status == fdi::Status::solved && r.redundancy == phi && found.size() == r.sets.size() &&
                       (phi > 4 || found == basic);
    ok = ok && check;
    const double per = tmso / static_cast<double>(std::max<std::size_t>(r.sets.size(), 1));
    std::printf("mso phi=%d equations=%ld msos=%zu nodes=%zu ms=%.2f us_per_mso=%.2f per_mso_in_dm=%.2f nodes_per_mso=%.2f",
                phi, static_cast<long>(s.num_equations()), r.sets.size(), r.nodes, 1e3 * tmso, 1e6 * per, per / tdm,
                static_cast<double>(r.nodes) / static_cast<double>(std::max<std::size_t>(r.sets.size(), 1)));
    if (tbasic >= 0)
      std::printf(" basic_ms=%.2f basic_nodes=%zu basic_to_improved=%.1f", 1e3 * tbasic, basic_nodes, tbasic / tmso);
    std::printf(" check=%s\n", check ? "ok" : "FAILED");
  }
  {
    const Index m = 100000;
    const std::string text = structure_text(m);
    StructuralModel s;
    double tp = 1e300, td = 1e300;
    for (int k = 0; k < 3; ++k) {
      double t0 = cpu_seconds();
      s = fdi::parse_structure(text, "bench.toml");
      tp = std::min(tp, cpu_seconds() - t0);
      t0 = cpu_seconds();
      const auto d = fdi::dulmage_mendelsohn(s);
      td = std::min(td, cpu_seconds() - t0);
      benchmark::DoNotOptimize(d);
    }
    const bool check = s.num_equations() == m;
    ok = ok && check;
    std::printf("parse m=%ld bytes=%zu ms=%.1f MB_per_s=%.1f ratio_to_dm=%.1f check=%s\n", static_cast<long>(m), text.size(),
                1e3 * tp, 1e-6 * static_cast<double>(text.size()) / tp, tp / td, check ? "ok" : "FAILED");
  }
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return ratios();
}

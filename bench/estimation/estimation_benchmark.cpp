// Square-root RLS update cost for p = 2..20 as a ratio to a floor of the same flop count, and the
// runtime estimator's cost per sample for the winding's five sets, all measured in the same run.
//
//  - rls: one SquareRootRls::update (forgetting 0.99; the information floor, the default, and
//    directional forgetting) on cycled random regressors. Its flop count is update_flops(p) (scaling,
//    rotations, floor row or forgetting sweep, back substitution; square_root_rls.h). The floor does
//    that many flops as independent multiply-adds y[j] += c x[j] over contiguous arrays (vectorised):
//    what the same arithmetic costs without the dependencies, square roots and divisions of the
//    rotations.
//  - runtime: fdi::runtime::Estimator::step on designs/winding/estimation.toml (5 ARMAX sets,
//    ELS, p = 7, 3, 7, 10, 10; two estimators each, variances, indicators) over a 40 dB winding log
//    with the Omega2 fault, cycled; as ns per sample, as a ratio to the floor of the ten updates'
//    flops, and next to the engine's Diagnosis::step on the same samples.
// Ratios come from alternating blocks and the best block of each (thread CPU time); the Google
// Benchmark table shows the usual statistics. No timing is asserted anywhere.
//   estimation_benchmark [--benchmark_filter=none]   (prints the ratio lines first)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <random>
#include <vector>

#include "fdi/estimation/diagnosis.h"
#include "fdi/estimation/export_estimation.h"
#include "fdi/estimation/square_root_rls.h"
#include "fdi/runtime/estimator.h"
#include "winding_plant.h"

namespace {

using fdi::Index;
using fdi::Vector;
using namespace fdi::estimation;

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct RlsData {
  std::vector<Vector> phi;
  std::vector<double> y;
};

RlsData rls_data(Index p) {
  std::mt19937 g(static_cast<unsigned>(p));
  std::normal_distribution<double> n01;
  RlsData d;
  for (int k = 0; k < 1024; ++k) {
    Vector f(p);
    for (Index i = 0; i < p; ++i) f(i) = n01(g);
    d.y.push_back(f.sum() + 0.1 * n01(g));
    d.phi.push_back(std::move(f));
  }
  return d;
}

// `flops` flops as flops/2 independent multiply-adds y[j] += c x[j] over contiguous arrays (L1-resident
// for these sizes; vectorisable without reassociation): the same arithmetic without the
// dependencies, square roots and divisions of the rotations.
struct Floor {
  std::vector<double> x, y;
  double c = 1.0000001;
  explicit Floor(double flops) : x(static_cast<std::size_t>(flops / 2), 0.5), y(x.size(), 0.25) {}
  void run() {
    double* __restrict yy = y.data();
    const double* __restrict xx = x.data();
    const std::size_t n = x.size();
    for (std::size_t j = 0; j < n; ++j) yy[j] += c * xx[j];
    benchmark::DoNotOptimize(yy);
    benchmark::ClobberMemory();
  }
};

template <typename F>
double best_ns(F&& f, long reps) {
  const double t0 = cpu_seconds();
  for (long r = 0; r < reps; ++r) f();
  return (cpu_seconds() - t0) * 1e9 / static_cast<double>(reps);
}

void rls_ratios() {
  std::printf("# square-root RLS update, forgetting 0.99: ns per update, flops (update_flops), floor ns for the same flops\n");
  std::printf("%-4s %-12s %8s %10s %10s %8s %9s\n", "p", "anti-windup", "flops", "update_ns", "floor_ns", "ratio", "GFlop/s");
  for (Index p = 2; p <= 20; p += 2) {
    const RlsData d = rls_data(p);
    for (AntiWindup aw : {AntiWindup::information_floor, AntiWindup::directional}) {
      RlsOptions o;
      o.forgetting = 0.99;
      o.anti_windup = aw;
      SquareRootRls rls(p, o);
      const double flops = SquareRootRls::update_flops(p, aw);
      Floor fl(flops);
      std::size_t k = 0;
      auto upd = [&] {
        rls.update(d.phi[k], d.y[k]);
        k = (k + 1) & 1023;
      };
      auto flr = [&] { fl.run(); };
      const long reps = std::max<long>(2000, static_cast<long>(4e6 / flops));
      double bu = 1e300, bf = 1e300;
      for (int block = 0; block < 15; ++block) {
        bf = std::min(bf, best_ns(flr, reps));
        bu = std::min(bu, best_ns(upd, reps));
      }
      benchmark::DoNotOptimize(rls.theta().data());
      std::printf("%-4ld %-12s %8.0f %10.1f %10.1f %8.2f %9.2f\n", static_cast<long>(p),
                  aw == AntiWindup::directional ? "directional" : "floor", flops, bu, bf, bu / bf, flops / bu);
    }
  }
}

struct Winding {
  EstimationSpec spec;
  SignalLog log;
  std::shared_ptr<const fdi::runtime::EstimationDesign> design;
  Winding()
      : spec(EstimationSpec::load(FDI_SOURCE_DIR "/designs/winding/estimation.toml")),
        log(fdi::test::winding_log(fdi::test::step_inputs(501), 0.1, {"f_Omega2", 0.0999988, 300}, 5)) {
    design = std::make_shared<const fdi::runtime::EstimationDesign>(
        fdi::runtime::parse_estimation(estimation_design_json(spec, log.names), "winding"));
  }
};

void runtime_ratio() {
  Winding w;
  fdi::runtime::HostedEstimator ev(w.design);
  Diagnosis lib(w.spec, w.log.names);
  const Index N = w.log.time.size();
  std::vector<double> rows(static_cast<std::size_t>(N) * w.log.names.size());
  for (Index k = 0; k < N; ++k)
    for (std::size_t j = 0; j < w.log.names.size(); ++j)
      rows[static_cast<std::size_t>(k) * w.log.names.size() + j] = w.log.values(k, static_cast<Index>(j));
  double flops = 0;
  for (const auto& s : w.design->sets)
    flops += 2 * SquareRootRls::update_flops(static_cast<Index>(s.size()),
                                             w.design->anti_windup == fdi::runtime::AntiWindupKind::directional
                                                 ? AntiWindup::directional
                                                 : AntiWindup::information_floor);
  Floor fl(flops);
  Index k = 0;
  double t = 0;
  auto rt = [&] {
    ev->step(t, &rows[static_cast<std::size_t>(k) * w.log.names.size()]);
    t += 0.1;
    if (++k == N) k = 0;
  };
  Index k2 = 0;
  double t2 = 0;
  auto en = [&] {
    lib.step(t2, std::span<const double>(&rows[static_cast<std::size_t>(k2) * w.log.names.size()], w.log.names.size()));
    t2 += 0.1;
    if (++k2 == N) k2 = 0;
  };
  auto flr = [&] { fl.run(); };
  double br = 1e300, bf = 1e300, be = 1e300;
  for (int block = 0; block < 15; ++block) {
    bf = std::min(bf, best_ns(flr, 5000));
    br = std::min(br, best_ns(rt, 5000));
    be = std::min(be, best_ns(en, 2000));
  }
  std::printf("# runtime estimator, winding Es1-Es5 (ELS, p = 7 3 7 10 10, two estimators each), per sample\n");
  std::printf("runtime_estimator step_ns=%.0f update_flops=%.0f floor_ns=%.0f ratio_to_floor=%.2f samples_per_s=%.0f "
              "engine_diagnosis_ns=%.0f engine_over_runtime=%.2f\n",
              br, flops, bf, br / bf, 1e9 / br, be, be / br);
}

void BM_RlsUpdate(benchmark::State& st) {
  const Index p = st.range(0);
  const RlsData d = rls_data(p);
  RlsOptions o;
  o.forgetting = 0.99;
  o.anti_windup = st.range(1) ? AntiWindup::directional : AntiWindup::information_floor;
  SquareRootRls rls(p, o);
  std::size_t k = 0;
  for (auto _ : st) {
    rls.update(d.phi[k], d.y[k]);
    k = (k + 1) & 1023;
  }
  st.counters["flops"] = SquareRootRls::update_flops(p, o.anti_windup);
}
BENCHMARK(BM_RlsUpdate)->ArgsProduct({{2, 4, 8, 12, 16, 20}, {0, 1}});

void BM_Floor(benchmark::State& st) {
  const Index p = st.range(0);
  Floor fl(SquareRootRls::update_flops(p));
  for (auto _ : st) fl.run();
}
BENCHMARK(BM_Floor)->DenseRange(2, 20, 6);

void BM_RuntimeWinding(benchmark::State& st) {
  static Winding w;
  fdi::runtime::HostedEstimator ev(w.design);
  std::vector<double> row(w.log.names.size());
  Index k = 0;
  for (auto _ : st) {
    for (std::size_t j = 0; j < row.size(); ++j) row[j] = w.log.values(k, static_cast<Index>(j));
    benchmark::DoNotOptimize(ev->step(0.1 * static_cast<double>(k), row.data()).degree);
    if (++k == w.log.time.size()) k = 0;
  }
}
BENCHMARK(BM_RuntimeWinding);

}  // namespace

int main(int argc, char** argv) {
  rls_ratios();
  runtime_ratio();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// One kernel for the statistical evaluations (issue 19): the engine's replay of a design with chi2,
// cusum and glr rows (read by the engine, tests/unit/runtime/data/statistical.json) gives bit for bit
// the values and bits of the runtime stepping the same file loaded by the runtime's own loader, and
// of the engine's written copy of it loaded again (tests/unit/runtime/c_source_test.cpp adds the
// generated C form).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "fdi/evaluation/replay.h"
#include "fdi/export/design_file.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/load_design.h"

namespace fdi {
namespace {

TEST(StatisticalReplay, EngineAndRuntimeLoadedDesignAgreeBitForBit) {
  const std::string path = FDI_SOURCE_DIR "/tests/unit/runtime/data/statistical.json";
  const DesignSpec spec = read_design(path);
  ASSERT_EQ(spec.generators[0].evaluation.kind, EvaluationKind::cusum);
  ASSERT_EQ(spec.generators[0].evaluation.nu, 0.5);
  ASSERT_EQ(spec.generators[1].evaluation.kind, EvaluationKind::glr);
  const std::string copy = FDI_BINARY_DIR "/tests/unit/evaluation/statistical_copy.json";
  write_design(spec, copy);
  const auto engine = compile_design(spec);
  const runtime::CompiledDesign loaded(runtime::load_design(path)), again(runtime::load_design(copy));
  runtime::HostedEvaluator a(loaded.desc()), b(again.desc());
  const Index K = 4000, S = static_cast<Index>(loaded.desc().n_signals);
  Matrix samples(K, S);
  Vector time(K);
  for (Index k = 0; k < K; ++k) {
    const double t = 0.01 * static_cast<double>(k), u = std::sin(t);
    const double f1 = (k >= 1000 && k < 1500) ? 0.5 : 0.0, f3 = (k >= 2000 && k < 2300) ? 0.3 : 0.0;
    const double n = 0.05 * std::sin(1.7 * static_cast<double>(k)) * std::cos(0.37 * static_cast<double>(k));
    time(k) = t;
    samples(k, 0) = u + f3 + f1 + n;
    samples(k, 1) = k % 97 == 0 ? std::numeric_limits<double>::quiet_NaN() : 2 * (u + f3) - n;
    samples(k, 2) = u;
  }
  ReplayScratch scratch;
  const ReplayResult r = replay_samples(*engine, time, samples, true, scratch);
  ASSERT_EQ(r.trace.value.rows(), K);
  long fired = 0;
  for (Index k = 0; k < K; ++k) {
    double s[3] = {samples(k, 0), samples(k, 1), samples(k, 2)};
    const auto& x = a->step(time(k), s);
    const auto& y = b->step(time(k), s);
    for (std::size_t h = 0; h < x.n_rows; ++h) {
      const double e = r.trace.value(k, static_cast<Index>(h));
      ASSERT_EQ(std::memcmp(&e, &x.value[h], sizeof e), 0) << k << " row " << h;
      ASSERT_EQ(std::memcmp(&e, &y.value[h], sizeof e), 0) << k << " row " << h;
      ASSERT_EQ(r.trace.bit(k, static_cast<Index>(h)), x.bit[h]);
      fired += x.bit[h];
    }
  }
  EXPECT_GT(fired, 100);
}

}  // namespace
}  // namespace fdi

// Design -> export -> load -> runtime: the runtime's residuals and reconstructions equal an
// independent simulation of the discretized generators (fdi::c2d, then the recursion
// x[k+1] = Ad x[k] + Bd v[k], r[k] = Cd x[k] + Dd v[k] written here) on the same inputs, to
// 1e-12 relative, for ZOH and for Tustin with prewarping; the file goes through disk and the
// runtime's own loader.
#include <gtest/gtest.h>

#include <filesystem>

#include "fdi/core/input_error.h"
#include "fdi/evaluation/replay.h"
#include "fdi/export/design_file.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

Signals bank_signals() {
  return {{"y1", "y", "m"}, {"y2", "y", "m"}, {"y3", "y", "m"}, {"u1", "u", "V"}, {"u2", "u", "V"}};
}

DesignSpec continuous_bank(std::uint64_t seed) {
  test::Rng rng(seed);
  DesignSpec d;
  d.outputs = {bank_signals()[0], bank_signals()[1], bank_signals()[2]};
  d.controls = {bank_signals()[3], bank_signals()[4]};
  d.faults = {"f1", "f2", "f3"};
  for (int i = 0; i < 4; ++i) {
    ResidualGeneratorSpec g;
    g.name = "r" + std::to_string(i + 1);
    g.signature = {i % 2, 1 - i % 2, 1};
    g.system = test::random_stable(rng, 1 + i, 5, i == 3 ? 2 : 1, true);  // r4: a vector residual
    g.system.set_inputs(bank_signals());
    d.generators.push_back(std::move(g));
  }
  ObserverSpec o;
  o.name = "obs";
  o.system = test::random_stable(rng, 3, 5, 2, true);
  o.system.set_inputs(bank_signals());
  o.faults = {"f1", "f2"};
  d.observers.push_back(o);
  return d;
}

// The independent reference: the recursion on the c2d matrices.
Matrix simulate_discrete(const StateSpace& s, const Matrix& v) {
  Vector x = Vector::Zero(s.order());
  Matrix r(v.rows(), s.num_outputs());
  for (Index k = 0; k < v.rows(); ++k) {
    const Vector vk = v.row(k).transpose();
    r.row(k) = (s.C() * x + s.D() * vk).transpose();
    x = s.A() * x + s.B() * vk;
  }
  return r;
}

void check_round_trip(const ExportOptions& ex, std::uint64_t seed) {
  const DesignSpec spec = continuous_bank(seed);
  const std::string path = (std::filesystem::temp_directory_path() / ("fdi_rt_" + std::to_string(seed) + ".json")).string();
  write_design(spec, path, ex);
  const auto compiled = compile_design(read_design(path), path);
  std::filesystem::remove(path);

  // Inputs: smooth signals plus noise, 800 samples.
  test::Rng rng(seed + 100);
  const Index N = 800;
  Log log;
  log.names = {"y1", "y2", "y3", "u1", "u2"};
  log.time.resize(N);
  log.values.resize(N, 5);
  for (Index k = 0; k < N; ++k) {
    log.time(k) = static_cast<double>(k) * ex.ts;
    for (Index j = 0; j < 5; ++j)
      log.values(k, j) = std::sin(0.3 * static_cast<double>(k) * (1 + static_cast<double>(j))) + 0.1 * rng.normal();
  }
  ReplayOptions ro;
  ro.trace = true;
  const ReplayResult r = replay(*compiled, log, ro);
  ASSERT_EQ(r.samples, N);

  Index col = 0;
  for (const auto& g : spec.generators) {
    const Matrix ref = simulate_discrete(c2d(g.system, ex.ts, ex.discretization), log.values);
    const Matrix got = r.trace.residual.middleCols(col, ref.cols());
    EXPECT_TRUE(test::near(got, ref, 1e-12)) << g.name;
    col += ref.cols();
  }
  EXPECT_EQ(col, r.trace.residual.cols());
  const Matrix oref = simulate_discrete(c2d(spec.observers[0].system, ex.ts, ex.discretization), log.values);
  EXPECT_TRUE(test::near(r.trace.fhat, oref, 1e-12));
  // The evaluated value of the default evaluation (abs) is |r| (the Euclidean norm for r4).
  for (Index k = 0; k < N; k += 97) {
    EXPECT_DOUBLE_EQ(r.trace.value(k, 0), std::abs(r.trace.residual(k, 0)));
    EXPECT_NEAR(r.trace.value(k, 3), r.trace.residual.block(k, 3, 1, 2).norm(), 1e-15 * (1 + r.trace.value(k, 3)));
  }
}

TEST(RoundTrip, ZohExportRunsTheDiscretizedGenerators) {
  ExportOptions ex;
  ex.ts = 0.05;
  check_round_trip(ex, 1);
  check_round_trip(ex, 2);
}

TEST(RoundTrip, TustinWithPrewarpRunsTheDiscretizedGenerators) {
  ExportOptions ex;
  ex.ts = 0.02;
  ex.discretization.method = Discretization::tustin;
  ex.discretization.prewarp = 5.0;
  check_round_trip(ex, 3);
}

TEST(RoundTrip, RuntimeRejectsAContinuousDesignNamingTheKey) {
  const DesignSpec spec = continuous_bank(4);
  try {
    compile_design(spec, "c.json");
    FAIL() << "a continuous design was accepted by the runtime";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "c.json");
    EXPECT_NE(std::string(e.what()).find("--ts"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdi

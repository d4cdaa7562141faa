// 10^6 steps against a long-double reference recursion: no drift (the 10^8-step soak is in
// bench/runtime, behind --soak).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "runtime_test_util.h"

namespace fdi::runtime {
namespace {

using test::empty_design;
using test::mat;

TEST(Soak, MillionStepsWithoutDrift) {
  const double ts = 0.001;
  Design d = empty_design({"y1", "y2"}, {"f1", "f2"}, ts);
  ResidualGenerator g;
  g.name = "g";
  g.order = 2;
  g.inputs = {"y1", "y2"};
  g.ts = ts;
  // Lightly damped poles (|z| = 0.999): long memory, the hard case for drift.
  const double rho = 0.999, w = 0.01;
  g.A = mat(2, 2, {rho * std::cos(w), -rho * std::sin(w), rho * std::sin(w), rho * std::cos(w)});
  g.B = mat(2, 2, {0.01, 0.0, 0.0, 0.01});
  g.C = mat(1, 2, {1.0, -0.5});
  g.D = mat(1, 2, {0.2, -0.1});
  g.signature = {1, 1};
  g.evaluation = {EvaluationKind::filter, 0.5, 1.0, 0.2, 1};
  g.threshold = 1e9;
  d.generators.push_back(g);
  ResidualGenerator h = test::static_generator("s", {"y1"}, {1.0}, {1, 0}, ts);
  h.evaluation.kind = EvaluationKind::rms;
  h.evaluation.window = 16;
  d.generators.push_back(h);
  CompiledDesign cd(d);
  HostedEvaluator ev(cd.desc());

  long double x0 = 0, x1 = 0, xi = 0;
  const long double phi = std::exp(-0.2L * ts), psi = (1 - phi) / 0.2L * 1.0L;
  long double ring[16] = {};
  std::uint64_t lcg = 12345;
  double max_err_r = 0, max_err_J = 0, max_err_rms = 0, scale_r = 0, scale_J = 0;
  double late_err_r = 0;
  constexpr long kSteps = 1000000;
  for (long k = 0; k < kSteps; ++k) {
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    const double noise = static_cast<double>(lcg >> 11) * 0x1.0p-53 - 0.5;
    const double y1 = std::sin(1e-3 * k) + 0.1 * noise, y2 = std::cos(3.1e-4 * k) - 0.05 * noise;
    const double s[2] = {y1, y2};
    const auto& out = ev->step(k * ts, s);
    // Reference: the same recursion in long double, from the same double coefficients.
    const long double r = (long double)g.C(0, 0) * x0 + (long double)g.C(0, 1) * x1 +
                          (long double)g.D(0, 0) * y1 + (long double)g.D(0, 1) * y2;
    const long double n0 = (long double)g.A(0, 0) * x0 + (long double)g.A(0, 1) * x1 + (long double)g.B(0, 0) * y1;
    const long double n1 = (long double)g.A(1, 0) * x0 + (long double)g.A(1, 1) * x1 + (long double)g.B(1, 1) * y2;
    x0 = n0;
    x1 = n1;
    const long double J = xi + 0.5L * std::fabs(r);
    xi = phi * xi + psi * std::fabs(r);
    ring[k % 16] = (long double)y1 * y1;
    long double sum = 0;
    for (long double q : ring) sum += q;
    const long double rms = std::sqrt(sum / (k + 1 < 16 ? k + 1 : 16));

    const double er = std::fabs(out.residual[0] - (double)r);
    max_err_r = std::max(max_err_r, er);
    if (k > kSteps - 100000) late_err_r = std::max(late_err_r, er);
    max_err_J = std::max(max_err_J, std::fabs(out.value[0] - (double)J));
    max_err_rms = std::max(max_err_rms, std::fabs(out.value[1] - (double)rms));
    scale_r = std::max(scale_r, (double)std::fabs(r));
    scale_J = std::max(scale_J, (double)std::fabs(J));
  }
  RecordProperty("max_rel_err_r", std::to_string(max_err_r / scale_r));
  EXPECT_LT(max_err_r, 1e-12 * scale_r);
  EXPECT_LT(late_err_r, 1e-12 * scale_r);  // not growing with time
  EXPECT_LT(max_err_J, 1e-12 * scale_J);
  EXPECT_LT(max_err_rms, 1e-13);
}

}  // namespace
}  // namespace fdi::runtime

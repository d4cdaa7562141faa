// The runtime estimator (lib/runtime, fdi/runtime/estimator.h) runs what the engine's Diagnosis
// runs: a spec exported with estimation_design_json() and read by the runtime's loader gives, on
// the same logs, the same estimates (to rounding: the two implementations sum in different orders),
// the same symptoms and the same detection/isolation events. Logs: the noisy winding scenario with
// the Omega2 bias (ELS and RLS, directional forgetting), and the DC motor with an R increase
// (regression sets through the state-variable filter, information floor, frozen long horizon).
#include <gtest/gtest.h>

#include <cmath>

#include "dc_motor_plant.h"
#include "fdi/estimation/diagnosis.h"
#include "fdi/estimation/export_estimation.h"
#include "fdi/runtime/estimator.h"
#include "winding_plant.h"

namespace fdi::estimation {
namespace {

struct Comparison {
  double worst_theta = 0;       // relative to max(1, |theta|)
  long symptom_mismatch = 0, samples = 0, event_mismatch = 0, events = 0;
};

Comparison compare(const EstimationSpec& spec, const SignalLog& log) {
  const std::string json = estimation_design_json(spec, log.names);
  auto design = std::make_shared<const runtime::EstimationDesign>(runtime::parse_estimation(json, "exported"));
  runtime::HostedEstimator rt(design);
  Diagnosis lib(spec, log.names);
  Comparison c;
  std::vector<double> row(log.names.size());
  std::size_t lib_events = 0;
  for (Index k = 0; k < log.time.size(); ++k) {
    for (std::size_t j = 0; j < row.size(); ++j) row[j] = log.values(k, static_cast<Index>(j));
    lib.step(log.time(k), row);
    const auto& out = rt->step(log.time(k), row.data());
    ++c.samples;
    std::size_t off = 0;
    bool same = true;
    for (const auto& st : lib.sets()) {
      for (Index i = 0; i < st.theta_long.size(); ++i) {
        const double a = st.theta_long(i), b = out.theta_long[off + static_cast<std::size_t>(i)];
        const double a2 = st.theta_short(i), b2 = out.theta_short[off + static_cast<std::size_t>(i)];
        c.worst_theta = std::max({c.worst_theta, std::abs(a - b) / std::max(1.0, std::abs(a)),
                                  std::abs(a2 - b2) / std::max(1.0, std::abs(a2))});
        same = same && st.signed_symptom[static_cast<std::size_t>(i)] == out.symptom[off + static_cast<std::size_t>(i)];
      }
      off += static_cast<std::size_t>(st.theta_long.size());
    }
    c.symptom_mismatch += !same;
    const bool lib_event = lib.events().size() != lib_events;
    lib_events = lib.events().size();
    c.event_mismatch += lib_event != (out.events != 0);
    c.event_mismatch += lib.detected() != (out.detected != 0);
  }
  c.events = static_cast<long>(lib.events().size());
  return c;
}

TEST(RuntimeEquivalence, WindingScenarioElsAndRls) {
  EstimationSpec s = EstimationSpec::load(FDI_SOURCE_DIR "/designs/winding/estimation.toml");
  // 40 dB SNR so that the fault gives symptoms and events to compare.
  const SignalLog log = test::winding_log(test::step_inputs(501), 0.1, {"f_Omega2", 0.0999988, 300}, 7);
  for (Method m : {Method::els, Method::rls}) {
    s.options().method = m;
    s.options().short_forgetting = 0.95;
    const Comparison c = compare(s, log);
    EXPECT_LT(c.worst_theta, 1e-8) << (m == Method::els ? "ELS" : "RLS");
    EXPECT_LE(c.symptom_mismatch, 1) << c.samples;
    EXPECT_EQ(c.event_mismatch, 0);
    EXPECT_GT(c.events, 0) << "the run has events to compare";
  }
}

TEST(RuntimeEquivalence, DcMotorRegressionSetsThroughTheFilter) {
  const EstimationSpec s = EstimationSpec::load(FDI_SOURCE_DIR "/designs/dc_motor/estimation.toml");
  test::DcMotorRun run;
  run.duration = 80.0;
  test::DcMotorFaults f;
  f.R_increase = {60.0, 1e9, 0.3};
  const SignalLog log = test::dc_motor_log(test::DcMotorParams::from_model(), f, run);
  const Comparison c = compare(s, log);
  EXPECT_LT(c.worst_theta, 1e-8);
  EXPECT_LE(c.symptom_mismatch, c.samples / 10000);
  EXPECT_EQ(c.event_mismatch, 0);
  EXPECT_GT(c.events, 0) << "the run has events to compare";
}

TEST(RuntimeEquivalence, UnsupportedFunctionsAreNamed) {
  const std::string text = R"toml(format = "fdi-estimation/1"
ts = 0.01
faults = ["y"]
[[sets]]
name = "s"
kind = "regression"
output = "y"
regressors = ["atan(x)"]
parameters = ["p"]
)toml";
  const EstimationSpec s = EstimationSpec::parse(text, "spec.toml");
  EXPECT_THROW(estimation_design_json(s), std::invalid_argument);
}

}  // namespace
}  // namespace fdi::estimation

// DC motor of Isermann 2005 (designs/dc_motor) with Coulomb friction, through designs/dc_motor/estimation.toml:
// the electrical set recovers R and kE within 1 % with the derivative regressor der(phi_r) (the
// acceptance test), with the scenario's noise; the mechanical set recovers c_f; the parity
// residuals evaluated with the estimates stay near zero without faults; an R increase shows as "+"
// on R and not on kE.
#include <gtest/gtest.h>

#include "dc_motor_plant.h"
#include "fdi/core/input_error.h"
#include "fdi/estimation/diagnosis.h"

namespace fdi::estimation {
namespace {

const std::string kSpec = FDI_SOURCE_DIR "/designs/dc_motor/estimation.toml";

// The spec's ts is compared with the log's step (issue 18: it never was): the log at twice the rate,
// or with its times stretched by 0.2 %, is an InputError naming the log, "time" and both times;
// 0.05 % (the rounding of printed times is far below) is accepted.
TEST(DcMotor, TheLogsSampleTimeMustBeTheSpecs) {
  const auto p = test::DcMotorParams::from_model();
  test::DcMotorRun run;
  run.duration = 2.0;
  const EstimationSpec s = EstimationSpec::load(kSpec);
  const SignalLog log = test::dc_motor_log(p, {}, run);
  ASSERT_NEAR((log.time(1) - log.time(0)) / s.ts(), 1.0, 1e-9);
  for (const double stretch : {0.5, 1.002, 0.998}) {
    SignalLog other = log;
    other.time *= stretch;
    try {
      run_diagnosis(s, other, "other.csv");
      ADD_FAILURE() << "accepted a log at " << stretch << " times the step";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "other.csv");
      EXPECT_EQ(e.key(), "time");
      EXPECT_NE(e.problem().find("differs from " + s.source() + "'s ts = "), std::string::npos) << e.what();
    }
  }
  SignalLog close = log;
  close.time *= 1.0005;
  EXPECT_NO_THROW(run_diagnosis(s, close, "close.csv"));
}

TEST(DcMotor, ElectricalSetRecoversRAndKEWithinOnePercent) {
  const auto p = test::DcMotorParams::from_model();
  test::DcMotorRun run;
  run.duration = 40.0;
  const SignalLog log = test::dc_motor_log(p, {}, run);
  const EstimationSpec s = EstimationSpec::load(kSpec);
  const Diagnosis d = run_diagnosis(s, log);
  const SetState& el = d.sets()[0];
  ASSERT_EQ(el.parameters, (std::vector<std::string>{"R", "kE"}));
  EXPECT_NEAR(el.theta_long(0) / p.R, 1.0, 0.01) << el.theta_long.transpose();
  EXPECT_NEAR(el.theta_long(1) / p.kE, 1.0, 0.01) << el.theta_long.transpose();
  const SetState& me = d.sets()[1];
  EXPECT_NEAR(me.theta_long(0) / p.cf, 1.0, 0.05) << me.theta_long.transpose();
  EXPECT_FALSE(d.detected());
}

TEST(DcMotor, ResistanceIncreaseShowsOnRAlone) {
  const auto p = test::DcMotorParams::from_model();
  test::DcMotorRun run;
  run.duration = 90.0;
  test::DcMotorFaults f;
  f.R_increase = {55.0, 1e9, 0.3};  // +30 % from 55 s; the short horizon needs ~15 s to settle
  const SignalLog log = test::dc_motor_log(p, f, run);
  const EstimationSpec s = EstimationSpec::load(kSpec);
  int r_plus = 0, ke = 0, samples = 0;
  run_diagnosis(s, log, "log", [&](const Diagnosis& d) {
    if (d.time() < 70.0) return;
    ++samples;
    r_plus += d.sets()[0].signed_symptom[0] > 0;
    ke += d.sets()[0].signed_symptom[1] != 0;
  });
  EXPECT_GT(r_plus, samples * 9 / 10);
  EXPECT_LT(ke, samples / 10);
}

}  // namespace
}  // namespace fdi::estimation

#include "fdi/arr/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "arr_sets.h"
#include "detection_check.h"
#include "wheel_drive_support.h"

namespace fdi::arr {
namespace {

using test::Errors;
using test::LogSpec;

// Largest |r|/a after the skip, per relation.
Vector worst_ratio(const ArrTrace& tr) {
  Vector w = Vector::Zero(tr.r.cols());
  for (Index k = tr.skip_samples; k < tr.r.rows(); ++k)
    for (Index j = 0; j < tr.r.cols(); ++j) w(j) = std::max(w(j), std::abs(tr.r(k, j)) / tr.a(k, j));
  return w;
}

Vector random_point(const ParameterSet& ps, std::mt19937_64& gen, bool vertex) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Vector p(ps.num_uncertain());
  for (Index k = 0; k < p.size(); ++k) {
    const double u = vertex ? (uni(gen) < 0.5 ? 0.0 : 1.0) : uni(gen);
    p(k) = ps.lower()(k) + u * (ps.upper()(k) - ps.lower()(k));
  }
  return p;
}

// Soundness: Monte Carlo over the box (vertices with errors at their bounds, interior points
// with uniform errors), fault-free: no alarm, for every relation set of the wheel drive.
TEST(Evaluation, FaultFreeMonteCarloGivesNoAlarm) {
  std::mt19937_64 gen(2024);
  for (const RelationSet* set : {&test::paper_set(false), &test::paper_set(true), &test::design_set()}) {
    for (int run = 0; run < 8; ++run) {
      LogSpec spec;
      spec.duration = 8.0;
      const bool vertex = run % 2 == 0;
      spec.p = random_point(set->model().parameters(), gen, vertex);
      spec.errors = vertex ? Errors::extreme : Errors::uniform;
      spec.seed = static_cast<std::uint64_t>(run) + 11;
      const Matrix z = test::simulate_known(*set, spec);
      ArrEvaluator ev(*set, spec.ts);
      const ArrTrace tr = ev.evaluate(z);
      EXPECT_EQ(tr.alarm.count(), 0) << set->model().name() << " run " << run << " worst |r|/a "
                                     << worst_ratio(tr).transpose();
    }
  }
}

// The bound is not vacuous: at a vertex with extreme errors some residual comes within a factor
// 3 of its bound, and a box twice as wide (parameters outside the intervals) gives alarms.
TEST(Evaluation, BoundIsNotVacuous) {
  const RelationSet& set = test::paper_set(false);
  const auto& ps = set.model().parameters();
  LogSpec spec;
  spec.duration = 8.0;
  spec.p = ps.upper();
  spec.errors = Errors::extreme;
  ArrEvaluator ev(set, spec.ts);
  EXPECT_GT(worst_ratio(ev.evaluate(test::simulate_known(set, spec))).maxCoeff(), 1.0 / 3);
  spec.p = ps.upper() + 1.5 * (ps.upper() - ps.lower());
  spec.errors = Errors::none;
  EXPECT_GT(ev.evaluate(test::simulate_known(set, spec)).alarm.count(), 0);
}

// The samples to skip are compared with 1e9 in double before the integer cast (docs/limits.md):
// skip 1e300 s, or a filter settling over 1e300 samples, was an out-of-range float-to-int cast.
TEST(Evaluation, SkipBeyondOneBillionSamplesIsRefused) {
  const RelationSet& set = test::paper_set(false);
  const double ts = LogSpec{}.ts;
  EvaluationOptions o;
  o.skip = 1e300;
  EXPECT_THROW(ArrEvaluator(set, ts, o), std::invalid_argument);
  o.skip = 1e9 * ts * 1.01;
  EXPECT_THROW(ArrEvaluator(set, ts, o), std::invalid_argument);
  o.skip = 2.0;
  EXPECT_EQ(ArrEvaluator(set, ts, o).skip_samples(), static_cast<Index>(std::ceil(2.0 / ts - 1e-9)));
  o.skip = -1.0;
  o.bandwidth = 1e-300;
  EXPECT_THROW(ArrEvaluator(set, ts, o), std::invalid_argument);
}

// A constant additive fault of 3x the reported minimum detectable size (on the fault-free log)
// crosses at every sample once the filter has settled.
TEST(Evaluation, ThreeTimesTheMinimumDetectableFaultIsDetected) {
  for (bool mh : {false, true}) {
    const RelationSet& set = test::paper_set(mh);
    LogSpec spec;
    spec.duration = 9.0;
    spec.p = set.model().parameters().lower();
    spec.errors = Errors::uniform;
    ArrEvaluator ev(set, spec.ts);
    test::expect_three_times_min_detectable_detected(set, ev, spec, mh ? " (mH)" : "");
  }
}

// The test of Touati et al. (2012): 1 V on U from 6 s. The paper: r1 crosses, r2 and r3 do not (apart from a
// transient). Here: ARR1 (r1) crosses at every sample after the filter settles, the others never.
TEST(Evaluation, PaperActuatorFault) {
  for (bool mh : {false, true}) {
    const RelationSet& set = test::paper_set(mh);
    LogSpec spec;
    spec.fault = "f_U";
    spec.fault_size = 1.0;
    spec.p = set.model().parameters().nominal();
    spec.errors = Errors::uniform;
    ArrEvaluator ev(set, spec.ts);
    const ArrTrace tr = ev.evaluate(test::simulate_known(set, spec));
    const Index onset = static_cast<Index>(6.0 / spec.ts), settled = static_cast<Index>(6.3 / spec.ts);
    EXPECT_EQ(tr.alarm.col(0).topRows(onset).count(), 0);
    EXPECT_EQ(tr.alarm.col(0).bottomRows(tr.alarm.rows() - settled).count(), tr.alarm.rows() - settled)
        << (mh ? "mH" : "H");
    for (Index j = 1; j < tr.alarm.cols(); ++j) EXPECT_EQ(tr.alarm.col(j).count(), 0) << "r" << j + 1;
    // r1 = -f_U: the nominal residual settles at -1 V.
    EXPECT_NEAR(tr.r(tr.r.rows() - 1, 0), -1.0, 0.3);
  }
}

// The paper's "high frequency signal variation at 6 s" in r2 and r3 (ARR2, ARR3; here r2, r4).
// Noise-free, parameters off nominal: with L_e = 2.30 mH the current follows the 1 V step within
// milliseconds and rings the shaft mode, which the parameter error shows in ARR2/ARR3 as a
// transient (far inside the bound); with L_e = 2.30 H (time constant 1.74 s) there is none.
TEST(Evaluation, TransientAtTheFaultOnsetNeedsTheMillihenryInductance) {
  for (bool mh : {false, true}) {
    const RelationSet& set = test::paper_set(mh);
    const auto& ps = set.model().parameters();
    LogSpec spec;
    spec.duration = 6.5;
    spec.fault = "f_U";
    spec.fault_size = 1.0;
    spec.errors = Errors::none;
    spec.p = ps.lower() + 0.3 * (ps.upper() - ps.lower());
    ArrEvaluator ev(set, spec.ts);
    const ArrTrace tr = ev.evaluate(test::simulate_known(set, spec));
    for (Index j : {Index(1), Index(3)}) {
      const Index k0 = 5990;
      double after = 0, before = 0;
      for (Index k = 6000; k < 6300; ++k) after = std::max(after, std::abs(tr.r(k, j) - tr.r(k0, j)));
      for (Index k = 5700; k < 5990; ++k) before = std::max(before, std::abs(tr.r(k, j) - tr.r(k - 300, j)));
      if (mh) EXPECT_GT(after, 5 * before) << "r" << j + 1;
      else EXPECT_LT(after, 2 * before) << "r" << j + 1;
      EXPECT_LT(after, 0.05 * tr.a(6100, j));
    }
  }
}

TEST(Evaluation, StepMatchesEvaluate) {
  const RelationSet& set = test::design_set();
  LogSpec spec;
  spec.duration = 1.0;
  spec.p = set.model().parameters().nominal();
  const Matrix z = test::simulate_known(set, spec);
  ArrEvaluator ev(set, spec.ts);
  const ArrTrace tr = ev.evaluate(z);
  ev.reset();
  Vector r(ev.relations()), a(ev.relations()), zk;
  for (Index k = 0; k < z.rows(); ++k) {
    zk = z.row(k).transpose();
    ev.step(zk.data(), r.data(), a.data());
  }
  EXPECT_EQ(r.transpose(), tr.r.bottomRows(1));
  EXPECT_EQ(a.transpose(), tr.a.bottomRows(1));
}

}  // namespace
}  // namespace fdi::arr

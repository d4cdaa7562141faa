// simulate(): a state or output that leaves the doubles is a NumericalError naming the time and
// the cause (instability, or inputs too large), never rows of inf (issue 18 item 4).
#include "fdi/analysis/simulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "fdi/core/status.h"

namespace fdi {
namespace {

// The time printed after "at t = " in a message.
double time_in(const std::string& message) {
  const auto at = message.find("at t = ");
  EXPECT_NE(at, std::string::npos) << message;
  return at == std::string::npos ? -1.0 : std::strtod(message.c_str() + at + 7, nullptr);
}

Matrix one(double v) { return Matrix::Constant(1, 1, v); }

TEST(Simulate, AnUnstablePlantOverflowsAtTheTimeTheSolutionLeavesTheDoubles) {
  // x' = a x + u, x(0) = 0, u = 1: x(t) = (e^{a t} - 1) / a, which exceeds the largest double
  // when a t = ln(a DBL_MAX), t* = 7.1..., the first sample with x(t_k) = inf is within one step of it.
  const double a = 100.0, h = 0.01;
  const StateSpace sys(one(a), one(1.0), one(1.0), one(0.0));
  const Index N = 1001;
  const Vector t = Vector::LinSpaced(N, 0.0, h * static_cast<double>(N - 1));
  const Matrix u = Matrix::Ones(N, 1);
  const double t_star = (std::log(a) + std::log(std::numeric_limits<double>::max())) / a;
  try {
    simulate(sys, u, t);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the plant is unstable and the simulation overflowed"), std::string::npos) << m;
    EXPECT_NE(m.find("Re = 100"), std::string::npos) << m;
    const double t_fail = time_in(m);
    EXPECT_GE(t_fail, t_star - h) << m;
    EXPECT_LE(t_fail, t_star + 2 * h) << m;
  }
}

TEST(Simulate, AnUnstableDiscretePlantNamesThePoleModulus) {
  const StateSpace sys(one(2.0), one(1.0), one(1.0), one(0.0), 0.5);
  const Index N = 1100;  // 2^k passes DBL_MAX at k = 1024: sample 1024 or 1025, t = k ts
  try {
    simulate(sys, Matrix::Ones(N, 1));
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unstable"), std::string::npos) << m;
    EXPECT_NE(m.find("|z| = 2"), std::string::npos) << m;
    const double k = time_in(m) / 0.5;
    EXPECT_GE(k, 1023.0) << m;
    EXPECT_LE(k, 1026.0) << m;
  }
}

TEST(Simulate, AStablePlantWithAHugeInputOverflowsWithoutBlamingStability) {
  const StateSpace sys(one(-1.0), one(1.0), one(10.0), one(0.0));
  const Index N = 50;
  const Vector t = Vector::LinSpaced(N, 0.0, 0.49);
  Matrix u = Matrix::Constant(N, 1, std::numeric_limits<double>::max());
  try {
    simulate(sys, u, t);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find("unstable"), std::string::npos) << m;
    EXPECT_NE(m.find("too large for double precision"), std::string::npos) << m;
  }
  // the same plant with an ordinary input: finite everywhere
  const SimulationResult r = simulate(sys, Matrix::Ones(N, 1), t);
  EXPECT_TRUE(r.y.allFinite());
}

TEST(Simulate, ANonFiniteMatrixEntryIsNamed) {
  const StateSpace sys(one(-1.0), one(1.0), one(std::numeric_limits<double>::infinity()), one(0.0));
  try {
    simulate(sys, Matrix::Ones(3, 1), Vector::LinSpaced(3, 0.0, 0.2));
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("matrix C(1,1) is inf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdi

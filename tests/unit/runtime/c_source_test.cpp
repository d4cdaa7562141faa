// The design as generated C source (compiled into this test at build time by fdi_runtime_cgen)
// gives exactly the results of the JSON-loaded design.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "fdi/runtime/c_source.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/load_design.h"

extern "C" const fdi_design_desc* three_sensors_design(void);

namespace fdi::runtime {
namespace {

const std::string kDesign = FDI_SOURCE_DIR "/tests/unit/runtime/data/three_sensors.json";

TEST(CSource, GeneratedDesignEvaluatesBitForBitLikeTheJsonDesign) {
  CompiledDesign json(load_design(kDesign));
  const fdi_design_desc* gen = three_sensors_design();
  char err[256];
  ASSERT_EQ(fdi_desc_check(gen, err, sizeof err), 0) << err;
  HostedEvaluator a(json.desc()), b(*gen);
  std::size_t events = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = 0.01 * k, u = std::sin(t), f1 = (k >= 1000 && k < 1500) ? 0.5 : 0.0;
    const double f3 = (k >= 2000 && k < 2300) ? 0.3 : 0.0;
    double s[3] = {u + f3 + f1, 2 * (u + f3), u};
    if (k % 97 == 0) s[1] = std::numeric_limits<double>::quiet_NaN();
    const auto& x = a->step(t, s);
    const auto& y = b->step(t, s);
    ASSERT_EQ(x.n_rows, y.n_rows);
    for (std::size_t i = 0; i < x.n_residual_values; ++i) ASSERT_EQ(x.residual[i], y.residual[i]);
    for (std::size_t i = 0; i < x.n_fhat; ++i) ASSERT_EQ(x.fhat[i], y.fhat[i]);
    for (std::size_t h = 0; h < x.n_rows; ++h) {
      ASSERT_EQ(x.value[h], y.value[h]);
      ASSERT_EQ(x.bit[h], y.bit[h]);
    }
    for (std::size_t f = 0; f < x.n_faults; ++f) ASSERT_EQ(x.indicator[f], y.indicator[f]);
    ASSERT_EQ(x.events, y.events);
    ASSERT_EQ(x.flags, y.flags);
    events += x.events != 0;
  }
  EXPECT_GE(events, 4u);  // f1 and f3 were both detected and isolated
}

TEST(CSource, GeneratedDesignIsTheLoadedDesign) {
  const Design loaded = load_design(kDesign);
  const Design back = from_desc(*three_sensors_design());
  ASSERT_EQ(back.generators.size(), loaded.generators.size());
  for (std::size_t i = 0; i < back.generators.size(); ++i) {
    const auto &g = back.generators[i], &h = loaded.generators[i];
    EXPECT_EQ(g.name, h.name);
    EXPECT_EQ(g.signature, h.signature);
    EXPECT_EQ(g.inputs, h.inputs);
    EXPECT_EQ(g.A.data, h.A.data);
    EXPECT_EQ(g.B.data, h.B.data);
    EXPECT_EQ(g.C.data, h.C.data);
    EXPECT_EQ(g.D.data, h.D.data);
    EXPECT_EQ(g.evaluation, h.evaluation);
    EXPECT_EQ(g.threshold, h.threshold);
  }
  EXPECT_EQ(back.observers.size(), 1u);
  EXPECT_EQ(back.observers[0].outputs, loaded.observers[0].outputs);
  EXPECT_EQ(back.signal_names(), loaded.signal_names());
  EXPECT_EQ(back.faults, loaded.faults);
  EXPECT_EQ(back.decision.hold_time, loaded.decision.hold_time);
  EXPECT_EQ(back.decision.isolation_delay, loaded.decision.isolation_delay);
  EXPECT_EQ(back.decision.method, loaded.decision.method);
}

TEST(CSource, GenerationIsDeterministic) {
  std::ifstream f(FDI_BINARY_DIR "/tests/unit/runtime/three_sensors_design.c");
  ASSERT_TRUE(f.good());
  std::stringstream s;
  s << f.rdbuf();
  EXPECT_EQ(generate_c_source(load_design(kDesign), "three_sensors_design"), s.str());
  EXPECT_THROW(generate_c_source(load_design(kDesign), "3d"), std::invalid_argument);
  EXPECT_THROW(generate_c_source(load_design(kDesign), "a-b"), std::invalid_argument);
}

}  // namespace
}  // namespace fdi::runtime

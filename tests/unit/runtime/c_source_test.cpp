// The design as generated C source (compiled into this test at build time by fdi_runtime_cgen)
// gives exactly the results of the JSON-loaded design.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "fdi/runtime/c_source.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/evaluator.h"
#include "fdi/runtime/load_design.h"

extern "C" const fdi_design_desc* three_sensors_design(void);
extern "C" const fdi_design_desc* statistical_design(void);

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

// chi2, cusum and glr rows (issue 19; vector residuals and an observer row): the generated C
// description is the loaded one, and its evaluator equals the JSON-loaded design's bit for bit.
TEST(CSource, StatisticalEvaluationsInGeneratedCAreBitForBitTheJsonDesign) {
  const Design loaded = load_design(FDI_SOURCE_DIR "/tests/unit/runtime/data/statistical.json");
  const fdi_design_desc* gen = statistical_design();
  char err[256];
  ASSERT_EQ(fdi_desc_check(gen, err, sizeof err), 0) << err;
  const Design back = from_desc(*gen);
  ASSERT_EQ(back.generators.size(), 5u);
  for (std::size_t i = 0; i < back.generators.size(); ++i)
    EXPECT_EQ(back.generators[i].evaluation, loaded.generators[i].evaluation) << i;
  EXPECT_EQ(back.observers[0].evaluation, loaded.observers[0].evaluation);
  EXPECT_EQ(back.observers[0].evaluation.kind, EvaluationKind::cusum);
  CompiledDesign json(loaded);
  HostedEvaluator a(json.desc()), b(*gen);
  std::vector<long> fired(json.desc().n_generators + 1, 0);
  for (int k = 0; k < 4000; ++k) {
    const double t = 0.01 * k, u = std::sin(t), f1 = (k >= 1000 && k < 1500) ? 0.5 : 0.0;
    const double f3 = (k >= 2000 && k < 2300) ? 0.3 : 0.0;
    const double n = 0.05 * std::sin(1.7 * k) * std::cos(0.37 * k);
    double s[3] = {u + f3 + f1 + n, 2 * (u + f3) - n, u};
    if (k % 97 == 0) s[1] = std::numeric_limits<double>::quiet_NaN();
    const auto& x = a->step(t, s);
    const auto& y = b->step(t, s);
    ASSERT_EQ(x.n_rows, y.n_rows);
    for (std::size_t h = 0; h < x.n_rows; ++h) {
      ASSERT_EQ(std::memcmp(&x.value[h], &y.value[h], sizeof(double)), 0) << k << " row " << h;
      ASSERT_EQ(x.raw_bit[h], y.raw_bit[h]);
      ASSERT_EQ(x.bit[h], y.bit[h]);
      fired[h] += x.raw_bit[h];
    }
    ASSERT_EQ(x.events, y.events);
  }
  for (std::size_t h = 0; h < fired.size(); ++h) EXPECT_GT(fired[h], 0) << "row " << h << " never fired";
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
  // fdi_runtime.h's names (the old default fdi_design is its handle type) and C keywords.
  for (const char* reserved : {"fdi_design", "fdi_x", "FDI_X", "int", "static", "size_t"})
    EXPECT_THROW(generate_c_source(load_design(kDesign), reserved), std::invalid_argument) << reserved;
  EXPECT_THROW(generate_c_source(load_design(kDesign), std::string(201, 'a')), std::invalid_argument);
}

// main (the program's entry point) and the identifiers C99 7.1.3 reserves for the implementation
// in all scopes (an underscore followed by an uppercase letter or another underscore) are refused;
// one underscore before a lowercase letter or a digit is still accepted.
TEST(CSource, SymbolMainAndReservedIdentifiersAreRefused) {
  const Design d = load_design(kDesign);
  auto message = [&](const std::string& symbol) {
    try {
      generate_c_source(d, symbol);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message("main"), "symbol: \"main\" is the program's entry point (C99 5.1.2.2.1)");
  for (const char* reserved : {"_Design", "__design", "__", "_Z"})
    EXPECT_EQ(message(reserved), std::string("symbol: \"") + reserved +
                                     "\" begins with an underscore and an uppercase letter or another underscore, "
                                     "which C99 7.1.3 reserves for the implementation")
        << reserved;
  for (const char* fine : {"_design", "_1", "_", "Main", "main2", "design_"})
    EXPECT_EQ(message(fine), "(accepted)") << fine;
}

// Names from the design reach comments and string literals only: a model or generator name holding
// "*/", "/*", a newline, quotes and backslashes cannot end a comment or a literal. Checked on the
// text by a C lexer of comments and literals: outside them, no byte of any name appears (the
// marker `injected` of the names is absent from the code).
TEST(CSource, NamesCannotInjectCode) {
  Design d = load_design(kDesign);
  d.model_name = "m */ int injected_m = 1; /* \n#define injected_x 1\n\"\\ ?\?/";
  d.generators[0].name = "g*/int injected_g;/*";
  const std::string src = generate_c_source(d, "named");
  std::string code;  // the text outside comments and string literals
  for (std::size_t i = 0; i < src.size();) {
    if (src.compare(i, 2, "/*") == 0) {
      const std::size_t end = src.find("*/", i + 2);
      ASSERT_NE(end, std::string::npos) << "an unterminated comment";
      EXPECT_EQ(src.substr(i + 2, end - i - 2).find("/*"), std::string::npos) << "a nested comment opener";
      i = end + 2;
    } else if (src[i] == '"') {
      std::size_t j = i + 1;
      while (j < src.size() && src[j] != '"' && src[j] != '\n') j += src[j] == '\\' ? 2 : 1;
      ASSERT_TRUE(j < src.size() && src[j] == '"') << "a string literal not closed on its line";
      i = j + 1;
    } else {
      code += src[i++];
    }
  }
  EXPECT_EQ(code.find("injected"), std::string::npos) << code;
  EXPECT_NE(src.find("m \\052/ int injected_m"), std::string::npos);  // the name is still readable
}

}  // namespace
}  // namespace fdi::runtime

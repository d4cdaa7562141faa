// The "arr" section as generated C source (fdi_runtime_cgen at build time, compiled as C99 into
// this test): the description is the JSON-loaded section exactly, and a unit built on it
// (fdi_arr_from_desc, the C path of a target) computes r, a, alarms, minimum detectable faults,
// candidates and events bit for bit as the unit of the JSON-loaded section. The designs were
// exported by fdi arr --export (arr_no_alloc_test.cpp says how); wheel_drive_arr_interval.json is
// wheel_drive_arr.json with relation r2 as an "interval" bound.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fdi/runtime/arr_unit.h"
#include "fdi/runtime/c_source.h"
#include "fdi/runtime/compiled_design.h"
#include "fdi_runtime.h"
#include "file_text.h"

extern "C" const fdi_arr_desc* wheel_drive_arr_arr(void);
extern "C" const fdi_arr_desc* winding_arr_arr(void);
extern "C" const fdi_arr_desc* wheel_drive_arr_interval_arr(void);
extern "C" const fdi_arr_desc* nonaffine_arr_arr(void);

namespace fdi::runtime {
namespace {

struct Case {
  const char* json;
  const fdi_arr_desc* (*generated)(void);
  const char* symbol;
};

const Case kCases[] = {
    {FDI_SOURCE_DIR "/tests/unit/runtime/data/wheel_drive_arr.json", wheel_drive_arr_arr, "wheel_drive_arr"},
    {FDI_SOURCE_DIR "/tests/unit/runtime/data/winding_arr.json", winding_arr_arr, "winding_arr"},
    // relation r2 with an "interval" bound (4 sub-boxes), made from wheel_drive_arr.json for the tests
    {FDI_SOURCE_DIR "/tests/unit/runtime/data/wheel_drive_arr_interval.json", wheel_drive_arr_interval_arr,
     "wheel_drive_arr_interval"},
    // exported by the engine (fdi arr tests/unit/arr/data/nonaffine.toml --export ... --ts 0.001):
    // relation r1 with an "interval" bound
    {FDI_SOURCE_DIR "/tests/unit/runtime/data/nonaffine_arr.json", nonaffine_arr_arr, "nonaffine_arr"},
};

using test::file_text;

// Sample k: smooth signals of different frequencies, a step offset on the last signal from
// k = 6000, one missing value every 997 samples (the all-missing sample: every 4001).
void fill(std::vector<double>& s, int k) {
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::sin(0.003 * k * (1.0 + static_cast<double>(i)));
  if (k >= 6000) s.back() += 5.0;
  if (k % 997 == 0) s[0] = std::numeric_limits<double>::quiet_NaN();
}

TEST(ArrCSource, GeneratedDescriptionIsTheLoadedSection) {
  for (const Case& c : kCases) {
    const ArrDesign loaded = load_arr(c.json);
    const ArrDesign back = arr_from_desc(*c.generated());
    EXPECT_TRUE(back == loaded) << c.json;  // every field, every coefficient as the same double
    EXPECT_EQ(back.relations.size(), loaded.relations.size());
  }
}

TEST(ArrCSource, GeneratedSectionEvaluatesBitForBitLikeTheJsonSection) {
  for (const Case& c : kCases) {
    auto json = std::make_shared<const ArrDesign>(load_arr(c.json));
    char err[256];
    fdi_arr_design* gen = fdi_arr_from_desc(c.generated(), err, sizeof err);
    ASSERT_NE(gen, nullptr) << err;
    std::vector<unsigned char> mem(fdi_arr_workspace_size(gen));
    fdi_arr_unit* b = nullptr;
    ASSERT_EQ(fdi_arr_init(&b, gen, mem.data(), mem.size()), FDI_OK);
    HostedArrUnit a(json);
    std::vector<double> s(json->layout.size());
    long alarms = 0, quiet = 0, events = 0;
    for (int k = 0; k < 12000; ++k) {
      fill(s, k);
      const double* sample = k % 4001 == 0 ? nullptr : s.data();
      const ArrOutput& x = a->step(1e-3 * k, sample);
      fdi_arr_output y{};
      ASSERT_EQ(fdi_arr_step(b, 1e-3 * k, sample, &y), FDI_OK);
      ASSERT_EQ(x.relations, y.n_relations);
      ASSERT_EQ(x.rows, y.n_rows);
      for (std::size_t j = 0; j < x.relations; ++j) {
        ASSERT_EQ(x.r[j], y.r[j]) << c.json << " sample " << k << " relation " << j;
        ASSERT_EQ(x.a[j], y.a[j]) << c.json << " sample " << k << " relation " << j;
        ASSERT_EQ(x.alarm[j], y.alarm[j]) << c.json << " sample " << k << " relation " << j;
        alarms += x.alarm[j];
        quiet += !x.alarm[j];
      }
      for (std::size_t i = 0; i < x.rows; ++i) {
        ASSERT_EQ(x.min_detectable[i], y.min_detectable[i]);
        ASSERT_EQ(x.candidate[i], y.candidate[i]);
      }
      ASSERT_EQ(x.valid, y.valid);
      ASSERT_EQ(x.missing, y.missing);
      ASSERT_EQ(x.events, y.events);
      events += x.events != 0;
    }
    EXPECT_GT(alarms, 0) << c.json;  // the comparison saw alarms on and off, and events
    EXPECT_GT(quiet, 0) << c.json;
    EXPECT_GT(events, 0) << c.json;
    fdi_arr_free(gen);
  }
}

TEST(ArrCSource, GenerationIsDeterministic) {
  for (const Case& c : kCases) {
    const std::string built = file_text(std::string(FDI_BINARY_DIR "/tests/unit/runtime/") + c.symbol + "_design.c");
    ASSERT_FALSE(built.empty()) << c.symbol;
    EXPECT_EQ(generate_document_c_source(file_text(c.json), c.symbol), built);
    EXPECT_EQ(generate_c_source(load_arr(c.json), c.symbol), built);  // an ARR-only document: the section alone
    EXPECT_EQ(built.find("const fdi_design_desc*"), std::string::npos);  // no generators: no S(void)
  }
  EXPECT_THROW(generate_c_source(load_arr(kCases[0].json), "1x"), std::invalid_argument);
}

TEST(ArrCSource, DescriptionWithAMissingArrayIsRejectedNamingTheKey) {
  const fdi_arr_desc& g = *wheel_drive_arr_arr();
  std::vector<fdi_arr_relation_desc> rel(g.relations, g.relations + g.n_relations);
  rel[1].delta = nullptr;
  fdi_arr_desc d = g;
  d.relations = rel.data();
  char err[256];
  EXPECT_EQ(fdi_arr_from_desc(&d, err, sizeof err), nullptr);
  EXPECT_STREQ(err, "arr.relations[1].delta: NULL, expected 1536 entries");
  // sub-box rows on a vertex relation: that is the error, not the NULL arrays
  rel[1] = g.relations[1];
  rel[1].n_boxes = 3;
  ASSERT_EQ(rel[1].delta_lower, nullptr);
  EXPECT_EQ(fdi_arr_from_desc(&d, err, sizeof err), nullptr);
  EXPECT_STREQ(err, "arr.relations[1].delta_lower: only an \"interval\" bound has sub-box rows");
  // an interval relation: 1 .. 2^20 sub-boxes, both ends checked before its arrays are read
  const fdi_arr_desc& n = *nonaffine_arr_arr();
  std::vector<fdi_arr_relation_desc> nrel(n.relations, n.relations + n.n_relations);
  ASSERT_EQ(nrel[0].bound, FDI_ARR_BOUND_INTERVAL);
  fdi_arr_desc nd = n;
  nd.relations = nrel.data();
  for (std::size_t boxes : {std::size_t{0}, (std::size_t{1} << 20) + 1}) {
    nrel[0].n_boxes = boxes;
    EXPECT_EQ(fdi_arr_from_desc(&nd, err, sizeof err), nullptr) << boxes;
    EXPECT_STREQ(err, "arr.relations[0].delta_lower: an \"interval\" bound needs 1 .. 2^20 rows (sub-boxes)") << boxes;
  }
  EXPECT_EQ(fdi_arr_from_desc(nullptr, err, sizeof err), nullptr);
  EXPECT_STREQ(err, "desc: NULL");
  d = g;
  d.order = 0;
  EXPECT_THROW(arr_from_desc(d), DesignError);
}

TEST(ArrCSource, IntervalAndUnavailableBoundsSurviveTheDescription) {
  ArrDesign d = load_arr(kCases[2].json);
  ASSERT_EQ(d.relations[1].bound, kArrBoundInterval);
  EXPECT_EQ(d.relations[1].boxes, 4u);
  EXPECT_EQ(wheel_drive_arr_interval_arr()->relations[1].bound, FDI_ARR_BOUND_INTERVAL);
  EXPECT_EQ(wheel_drive_arr_interval_arr()->relations[0].bound, FDI_ARR_BOUND_VERTEX);
  d.relations[0].bound = kArrBoundUnavailable;
  d.relations[0].delta.clear();
  const CompiledArr c(d);
  EXPECT_EQ(c.desc().relations[0].bound, FDI_ARR_BOUND_UNAVAILABLE);
  EXPECT_EQ(c.desc().relations[0].delta, nullptr);
  EXPECT_TRUE(arr_from_desc(c.desc()) == d);
  EXPECT_NE(generate_c_source(d, "u").find(".bound = FDI_ARR_BOUND_UNAVAILABLE, .delta = NULL"), std::string::npos);
  fdi_arr_desc bad = c.desc();
  std::vector<fdi_arr_relation_desc> rel(bad.relations, bad.relations + bad.n_relations);
  rel[0].bound = 7;
  bad.relations = rel.data();
  EXPECT_THROW(arr_from_desc(bad), DesignError);
}

TEST(ArrCSource, LoadedSectionGivesItsDescription) {
  char err[256];
  fdi_arr_design* d = fdi_arr_load(kCases[0].json, err, sizeof err);
  ASSERT_NE(d, nullptr) << err;
  const fdi_arr_desc* desc = fdi_arr_get_desc(d);
  ASSERT_NE(desc, nullptr);
  EXPECT_TRUE(arr_from_desc(*desc) == load_arr(kCases[0].json));
  EXPECT_EQ(desc->n_relations, fdi_arr_relation_count(d));
  fdi_arr_free(d);
}

}  // namespace
}  // namespace fdi::runtime

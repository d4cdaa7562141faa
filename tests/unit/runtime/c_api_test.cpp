// The C ABI (fdi_runtime.h) from C++: load, layout queries, init on caller memory, step, reset.
#include "fdi_runtime.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

const std::string kDesign = FDI_SOURCE_DIR "/tests/unit/runtime/data/three_sensors.json";

TEST(CApi, LoadQueryInitStepReset) {
  char err[256];
  fdi_design* d = fdi_design_load(kDesign.c_str(), err, sizeof err);
  ASSERT_NE(d, nullptr) << err;
  const fdi_design_desc* desc = fdi_design_get_desc(d);
  ASSERT_EQ(fdi_desc_check(desc, err, sizeof err), 0) << err;
  EXPECT_EQ(fdi_signal_count(desc), 3u);
  EXPECT_STREQ(fdi_signal_name(desc, 0), "y1");
  EXPECT_STREQ(fdi_signal_name(desc, 2), "u");
  EXPECT_EQ(fdi_signal_name(desc, 3), nullptr);
  EXPECT_EQ(fdi_signal_index(desc, "y2"), 1u);
  EXPECT_EQ(fdi_signal_index(desc, "nope"), static_cast<size_t>(-1));
  EXPECT_EQ(fdi_fault_count(desc), 3u);
  EXPECT_STREQ(fdi_fault_name(desc, 2), "f3");
  ASSERT_EQ(fdi_row_count(desc), 4u);
  char name[64];
  EXPECT_STREQ(fdi_row_name(desc, 2, name, sizeof name), "r3");
  EXPECT_STREQ(fdi_row_name(desc, 3, name, sizeof name), "obs1.f1");
  EXPECT_EQ(fdi_row_name(desc, 4, name, sizeof name), nullptr);

  const size_t size = fdi_workspace_size(desc);
  ASSERT_GT(size, 0u);
  std::vector<unsigned char> mem(size);
  fdi_evaluator* ev = nullptr;
  EXPECT_EQ(fdi_init(&ev, desc, mem.data(), size - 1), FDI_ERR_MEMORY);
  EXPECT_EQ(fdi_init(&ev, desc, nullptr, size), FDI_ERR_MEMORY);
  EXPECT_EQ(fdi_init(nullptr, desc, mem.data(), size), FDI_ERR_ARGUMENT);
  ASSERT_EQ(fdi_init(&ev, desc, mem.data(), size), FDI_OK);

  fdi_step_output out;
  std::vector<double> first;
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < 200; ++k) {
      const double f1 = k >= 100 ? 0.5 : 0.0, u = std::sin(0.01 * k);
      const double s[3] = {u + f1, 2 * u, u};
      ASSERT_EQ(fdi_step(ev, 0.01 * k, s, &out), FDI_OK);
      if (pass == 0) first.push_back(out.value[0] + out.value[1] + out.value[2]);
      else ASSERT_EQ(first[k], out.value[0] + out.value[1] + out.value[2]);
    }
    EXPECT_TRUE(out.detected);
    EXPECT_TRUE(out.isolated);
    EXPECT_EQ(out.isolated_set[0], 1);
    EXPECT_EQ(fdi_last_output(ev)->t, out.t);
    fdi_reset(ev);
    EXPECT_FALSE(fdi_last_output(ev)->detected);
  }
  EXPECT_EQ(fdi_step(nullptr, 0, nullptr, &out), FDI_ERR_ARGUMENT);
  fdi_design_free(d);
}

TEST(CApi, LoadErrorsComeBackAsMessages) {
  char err[256];
  EXPECT_EQ(fdi_design_load("/nonexistent.json", err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("/nonexistent.json"), std::string::npos);
  const std::string bad = R"({"format": "fdi-design/1", "faults": [], "residual_generators": [1]})";
  EXPECT_EQ(fdi_design_parse(bad.c_str(), bad.size(), err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("residual_generators[0]"), std::string::npos) << err;
  char tiny[8];
  EXPECT_EQ(fdi_design_parse(bad.c_str(), bad.size(), tiny, sizeof tiny), nullptr);
  EXPECT_EQ(std::strlen(tiny), 7u);  // truncated, terminated
}

// The C API parses design text on targets: 10^5 nested arrays, objects or unclosed brackets (a
// stack overflow there would be a security defect) and a text beyond the size limit come back as
// one message naming the limit, for the units and the "arr" section alike.
TEST(CApi, NestedAndOversizedDesignsAreRefusedByTheLimits) {
  char err[512];
  const std::size_t n = 100'000;
  const std::string arrays = "{\"format\": \"fdi-design/1\", \"faults\": " + std::string(n, '[') + std::string(n, ']') + "}";
  std::string objects = "{\"format\": \"fdi-design/1\", \"x\": ";
  for (std::size_t i = 0; i < n; ++i) objects += "{\"a\": ";
  objects += "1" + std::string(n, '}') + "}";
  const std::string unclosed = std::string(n, '[');
  for (const std::string* text : std::initializer_list<const std::string*>{&arrays, &objects, &unclosed}) {
    EXPECT_EQ(fdi_design_parse(text->c_str(), text->size(), err, sizeof err), nullptr);
    EXPECT_NE(std::string(err).find("nesting deeper than 64 levels (JsonLimits::max_depth)"), std::string::npos) << err;
    EXPECT_EQ(fdi_arr_parse(text->c_str(), text->size(), err, sizeof err), nullptr);
    EXPECT_NE(std::string(err).find("JsonLimits::max_depth"), std::string::npos) << err;
  }
  // At the limit the reader goes on to the format checks (the message is not the depth's).
  const std::string at_limit = "{\"format\": \"fdi-design/1\", \"x\": " + std::string(63, '[') + std::string(63, ']') + "}";
  EXPECT_EQ(fdi_design_parse(at_limit.c_str(), at_limit.size(), err, sizeof err), nullptr);
  EXPECT_EQ(std::string(err).find("JsonLimits"), std::string::npos) << err;
  // Oversized: the length is checked before any byte is read (a long run of spaces).
  const std::string big((std::size_t{256} << 20) + 1, ' ');
  EXPECT_EQ(fdi_design_parse(big.c_str(), big.size(), err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("larger than 256 MiB (JsonLimits::max_bytes)"), std::string::npos) << err;
}

// The same limit on a design *file*: fdi_design_load and fdi_arr_load read one byte past
// JsonLimits::max_bytes and stop (a 3 GiB sparse file was read whole first: 6.3 GB, 51 s before
// the size check; /dev/zero never ended).
TEST(CApi, OversizedAndEndlessDesignFilesStopAtTheSizeLimit) {
  const auto path = std::filesystem::temp_directory_path() / ("fdi_c_api_sparse_" + std::to_string(::getpid()) + ".json");
  { std::ofstream out(path, std::ios::binary); }
  std::filesystem::resize_file(path, std::uintmax_t{3} << 30);  // sparse: no disk, no time
  char err[512];
  EXPECT_EQ(fdi_design_load(path.c_str(), err, sizeof err), nullptr);
  EXPECT_EQ(std::string(err), path.string() + ": (document): larger than 256 MiB (JsonLimits::max_bytes)");
  std::filesystem::remove(path);
  if (std::filesystem::exists("/dev/zero")) {  // no size to tell: read as far as the limit
    EXPECT_EQ(fdi_arr_load("/dev/zero", err, sizeof err), nullptr);
    EXPECT_EQ(std::string(err), "/dev/zero: (document): larger than 256 MiB (JsonLimits::max_bytes)");
  }
}

TEST(CApi, DescCheckNamesTheKey) {
  const char* signals[] = {"y"};
  const char* faults[] = {"f"};
  const size_t idx[] = {0};
  const double A[] = {0.5}, B[] = {1}, C[] = {1}, D[] = {NAN};
  const unsigned char sig[] = {1};
  fdi_generator_desc g = {"r", 1, 1, 1, idx, A, B, C, D, sig, {FDI_EVAL_ABS, 0, 0, 0, 1, NULL, 0, FDI_PROFILE_STEP}, 0, 0, 0, 0};
  fdi_design_desc d = {FDI_RUNTIME_FORMAT, "m", 0.1, 1, signals, 1, faults, 1, &g, 0, nullptr,
                       FDI_DECISION_EXACT, 0, 0, 0, 0, nullptr};
  char err[128];
  EXPECT_EQ(fdi_desc_check(&d, err, sizeof err), FDI_ERR_INVALID_DESIGN);
  EXPECT_STREQ(err, "residual_generators[0].D[0][0]: not a finite number");
  EXPECT_EQ(fdi_workspace_size(&d), 0u);
  const double D2[] = {0};
  g.D = D2;
  const size_t bad_idx[] = {3};
  g.input_index = bad_idx;
  EXPECT_EQ(fdi_desc_check(&d, err, sizeof err), FDI_ERR_INVALID_DESIGN);
  EXPECT_NE(std::string(err).find("residual_generators[0].inputs[0]"), std::string::npos) << err;
  g.input_index = idx;
  const unsigned char bad_sig[] = {2};
  g.signature = bad_sig;
  EXPECT_EQ(fdi_desc_check(&d, err, sizeof err), FDI_ERR_INVALID_DESIGN);
  EXPECT_STREQ(err, "residual_generators[0].signature[0]: a signature bit must be 0 or 1");
  g.signature = sig;
  d.sample_time = 0;
  EXPECT_EQ(fdi_desc_check(&d, err, sizeof err), FDI_ERR_INVALID_DESIGN);
  EXPECT_STREQ(err, "sample_time: must be finite and > 0 seconds");
  d.sample_time = 0.1;
  EXPECT_EQ(fdi_desc_check(&d, err, sizeof err), 0) << err;
  fdi_evaluator* ev = nullptr;
  std::vector<unsigned char> mem(fdi_workspace_size(&d));
  EXPECT_EQ(fdi_init(&ev, &d, mem.data(), mem.size()), FDI_OK);
  d.format = "fdi-design/0";
  EXPECT_EQ(fdi_init(&ev, &d, mem.data(), mem.size()), FDI_ERR_INVALID_DESIGN);
}

}  // namespace

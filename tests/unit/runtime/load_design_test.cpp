// The design file loader: what it accepts, and every rejection naming its key.
#include "fdi/runtime/load_design.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>


#include "fdi/runtime/compiled_design.h"
#include "fdi/runtime/write_design.h"

namespace fdi::runtime {
namespace {

const std::string kData = FDI_SOURCE_DIR "/tests/unit/runtime/data/";

// The minimal design of CONTRACTS.md section 3, in discrete time.
const char* kMinimal = R"({
  "format": "fdi-design/1",
  "model": {"name": "m", "domain": "continuous", "ts": null},
  "faults": ["f1", "f2"],
  "residual_generators": [
    {"name": "r1", "signature": [1, 0], "order": 2, "inputs": ["y1", "u1"],
     "domain": "discrete", "ts": 0.1,
     "A": [[0.5, 0.1], [0, 0.25]], "B": [[1, 0], [0, 1]], "C": [[1, 1]], "D": [[0, -1]]}
  ]
})";

// Replaces the first occurrence of `from` in the minimal design.
std::string edit(const std::string& from, const std::string& to, std::string text = kMinimal) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

// The design is rejected, the message names `key` and contains `problem`.
void expect_reject(const std::string& text, const std::string& key, const std::string& problem) {
  try {
    parse_design(text, "x.json");
    ADD_FAILURE() << "accepted; expected a rejection at " << key;
  } catch (const DesignError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("x.json"), std::string::npos) << e.what();
  }
}

TEST(LoadDesign, MinimalContractDesign) {
  const Design d = parse_design(kMinimal);
  ASSERT_EQ(d.generators.size(), 1u);
  const auto& g = d.generators[0];
  EXPECT_EQ(g.order, 2u);
  EXPECT_EQ(g.A(0, 1), 0.1);
  EXPECT_EQ(g.D(0, 1), -1.0);
  EXPECT_EQ(d.signal_names(), (std::vector<std::string>{"y1", "u1"}));  // no "signals": inputs
  EXPECT_FALSE(d.sample_time.has_value());
  CompiledDesign c(d);
  EXPECT_EQ(c.desc().sample_time, 0.1);  // the generators' common sample time
}

TEST(LoadDesign, FullDesignAndRoundTrip) {
  const Design d = load_design(kData + "three_sensors.json");
  EXPECT_EQ(d.faults.size(), 3u);
  EXPECT_EQ(d.outputs[0].unit, "V");
  EXPECT_EQ(d.generators[1].order, 0u);
  EXPECT_EQ(d.generators[1].B.cols, 2u);
  EXPECT_EQ(d.generators[1].C.rows, 1u);
  EXPECT_EQ(d.generators[1].evaluation.kind, EvaluationKind::filter);
  EXPECT_EQ(d.generators[2].evaluation.window, 5u);
  EXPECT_EQ(d.observers.size(), 1u);
  EXPECT_EQ(d.decision.hold_time, 0.05);
  ASSERT_TRUE(d.provenance.has_value());
  EXPECT_EQ(d.provenance->tool, "hand-written");
  EXPECT_EQ(d.generators[2].norms, (Norms{{"hinf_f", 2.0}}));
  // to_json writes what parse_design reads back, exactly.
  const std::string text = to_json(d);
  const Design back = parse_design(text);
  EXPECT_EQ(back, d) << text;
  EXPECT_EQ(to_json(back), text);
}

// Unknown keys (top level, provenance, provenance.solver, a generator) come back as written:
// numbers keep their literal text (a 24-digit integer, 1e999, -0, 1.50), not the writer's form.
TEST(LoadDesign, UnknownKeysRoundTripByteIdentically) {
  Design d = load_design(kData + "three_sensors.json");
  ASSERT_TRUE(d.provenance.has_value());
  d.extra_json = R"({"x_big":123456789012345678901234,"x_huge":1e999,"x_list":[-0,1.50,-1E+2]})";
  d.provenance->extra_json = R"({"x_prov":{"n":-0,"m":12345678901234567890123}})";
  SolverRecord s;
  s.name = "ipopt";
  s.status = "solved";
  s.gamma = 0.5;
  s.extra_json = R"({"x_tol":1.000e-12,"x_seed":98765432109876543210987})";
  d.provenance->solver = s;
  d.generators[0].extra_json = R"({"x_gen":[0.10,-0,1e999]})";
  const std::string text = to_json(d);
  for (const char* lit : {"123456789012345678901234", "1e999", "[-0, 1.50, -1E+2]", "\"n\": -0",
                          "12345678901234567890123", "\"x_tol\": 1.000e-12", "98765432109876543210987",
                          "[0.10, -0, 1e999]"})
    EXPECT_NE(text.find(lit), std::string::npos) << lit << "\n" << text;
  const Design back = parse_design(text, "x.json");
  EXPECT_EQ(back, d) << text;
  ASSERT_TRUE(back.provenance && back.provenance->solver);
  EXPECT_EQ(back.provenance->solver->extra_json, s.extra_json);
  EXPECT_EQ(to_json(back), text);
}

TEST(LoadDesign, NumbersReadBackBitForBit) {
  Design d = parse_design(kMinimal);
  d.generators[0].A(0, 0) = 0.1 + 0.2;  // 0.30000000000000004
  d.generators[0].A(1, 1) = -1.2345678901234567e-300;
  d.generators[0].B(0, 0) = 4.9406564584124654e-324;  // smallest subnormal
  const Design back = parse_design(to_json(d));
  EXPECT_EQ(back.generators[0].A.data, d.generators[0].A.data);
  EXPECT_EQ(back.generators[0].B.data, d.generators[0].B.data);
}

TEST(LoadDesign, RejectsBadFormatVersion) {
  expect_reject(edit("fdi-design/1", "fdi-design/2"), "format", "unsupported format");
  expect_reject(edit("\"format\": \"fdi-design/1\",", ""), "format", "missing");
}

TEST(LoadDesign, RejectsWrongDimensions) {
  expect_reject(edit("\"order\": 2", "\"order\": 3"), "residual_generators[0].A", "expected 3 x 3");
  expect_reject(edit("[[1, 0], [0, 1]]", "[[1, 0, 0], [0, 1, 0]]"), "residual_generators[0].B", "expected 2 x 2");
  expect_reject(edit("\"C\": [[1, 1]]", "\"C\": [[1, 1, 1]]"), "residual_generators[0].C", "expected 1 x 2");
  expect_reject(edit("\"D\": [[0, -1]]", "\"D\": [[0, -1], [1, 1]]"), "residual_generators[0].D", "expected 1 x 2");
  expect_reject(edit("[[0.5, 0.1], [0, 0.25]]", "[[0.5, 0.1], [0]]"), "residual_generators[0].A[1]", "row has 1 entries");
  expect_reject(edit("\"order\": 2", "\"order\": 2, \"outputs\": 2"), "residual_generators[0].outputs", "C has 1 rows");
  expect_reject(edit("\"order\": 2", "\"order\": 1.5"), "residual_generators[0].order", "non-negative integer");
  expect_reject(edit("\"C\": [[1, 1]]", "\"C\": []"), "residual_generators[0].C", "at least one output");
}

TEST(LoadDesign, RejectsUnknownOrDuplicateNames) {
  const std::string with_signals = edit(
      "\"faults\"", "\"signals\": {\"outputs\": [{\"name\": \"y1\"}], \"controls\": [\"u1\"]}, \"faults\"");
  EXPECT_NO_THROW(parse_design(with_signals));
  expect_reject(edit("\"inputs\": [\"y1\", \"u1\"]", "\"inputs\": [\"y1\", \"u9\"]", with_signals),
                "residual_generators[0].inputs[1]", "unknown signal \"u9\"");
  expect_reject(edit("\"inputs\": [\"y1\", \"u1\"]", "\"inputs\": [\"y1\", \"y1\"]", with_signals),
                "residual_generators[0].inputs[1]", "read twice");
  expect_reject(edit("[\"f1\", \"f2\"]", "[\"f1\", \"f1\"]"), "faults[1]", "duplicate fault");
  expect_reject(edit("\"controls\": [\"u1\"]", "\"controls\": [\"y1\"]", with_signals), "signals.controls[0].name",
                "duplicate signal");
}

TEST(LoadDesign, RejectsNonFiniteNumbers) {
  expect_reject(edit("0.25", "1e999"), "residual_generators[0].A[1][1]", "not a finite number");
  expect_reject(edit("0.25", "-1e400"), "residual_generators[0].A[1][1]", "not a finite number");
  expect_reject(edit("0.25", "NaN"), "residual_generators[0].A[1][1]", "NaN, Infinity");
  expect_reject(edit("0.25", "Infinity"), "residual_generators[0].A[1][1]", "NaN, Infinity");
  expect_reject(edit("\"ts\": 0.1", "\"ts\": 1e999"), "residual_generators[0].ts", "not a finite number");
  EXPECT_NO_THROW(parse_design(edit("0.25", "1e-400")));  // underflow is a finite 0
  EXPECT_EQ(parse_design(edit("0.25", "1e-400")).generators[0].A(1, 1), 0.0);
}

TEST(LoadDesign, RejectsTruncatedFile) {
  const std::string full = kMinimal;
  // Cut anywhere: every prefix is rejected, with a line and column.
  for (std::size_t n : {1ul, 10ul, 40ul, 100ul, 200ul, 300ul, full.size() - 3, full.size() - 1}) {
    try {
      parse_design(full.substr(0, n), "cut.json");
      ADD_FAILURE() << "accepted a file cut at " << n;
    } catch (const DesignError& e) {
      EXPECT_NE(std::string(e.what()).find("line"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("cut.json"), std::string::npos) << e.what();
    }
  }
  // The key being read is named.
  const auto pos = full.find("0.25");
  try {
    parse_design(full.substr(0, pos + 2));
    ADD_FAILURE();
  } catch (const DesignError& e) {
    EXPECT_EQ(e.key(), "residual_generators[0].A[1][1]") << e.what();
    EXPECT_NE(e.problem().find("unexpected end of input"), std::string::npos) << e.what();
  }
  expect_reject("", "(document)", "empty");
}

TEST(LoadDesign, RejectsBadSignatureBits) {
  expect_reject(edit("\"signature\": [1, 0]", "\"signature\": [1, 2]"), "residual_generators[0].signature[1]",
                "0 or 1");
  expect_reject(edit("\"signature\": [1, 0]", "\"signature\": [1, 0.5]"), "residual_generators[0].signature[1]",
                "0 or 1");
  expect_reject(edit("\"signature\": [1, 0]", "\"signature\": [1, true]"), "residual_generators[0].signature[1]",
                "0 or 1");
  expect_reject(edit("\"signature\": [1, 0]", "\"signature\": [1, 0, 1]"), "residual_generators[0].signature",
                "3 bits for 2 faults");
}

TEST(LoadDesign, RejectsContinuousGenerator) {
  expect_reject(edit("\"domain\": \"discrete\", \"ts\": 0.1", "\"domain\": \"continuous\", \"ts\": null"),
                "residual_generators[0].domain", "--ts");
  // ... and a design without any sample time.
  expect_reject(edit("\"ts\": 0.1", "\"ts\": null"), "sample_time", "--ts");
}

TEST(LoadDesign, RejectsBadSampleTimes) {
  expect_reject(edit("\"faults\"", "\"sample_time\": 0, \"faults\""), "sample_time", "> 0");
  expect_reject(edit("\"faults\"", "\"sample_time\": -0.1, \"faults\""), "sample_time", "> 0");
  expect_reject(edit("\"faults\"", "\"sample_time\": 0.2, \"faults\""), "residual_generators[0].ts",
                "differs from the design's sample_time");
}

// Objects of more than 16 members check their keys through a hash set (json.cpp): a duplicate
// found there as in the short scan, and no false duplicate.
TEST(LoadDesign, DuplicateKeysOfALongObject) {
  std::string members;
  for (int i = 0; i < 40; ++i) members += "\"k" + std::to_string(i) + "\": " + std::to_string(i) + ", ";
  EXPECT_NO_THROW(parse_design(edit("\"faults\"", "\"provenance\": {" + members + "\"k40\": 40}, \"faults\"")));
  expect_reject(edit("\"faults\"", "\"provenance\": {" + members + "\"k3\": 3}, \"faults\""), "provenance.k3",
                "duplicate key");
  expect_reject(edit("\"faults\"", "\"provenance\": {" + members + "\"k39\": 3}, \"faults\""), "provenance.k39",
                "duplicate key");
}

TEST(LoadDesign, RejectsOtherMistakes) {
  expect_reject(edit("\"D\": [[0, -1]]", "\"D\": [[0, -1]], \"threshold\": -1"), "residual_generators[0].threshold",
                ">= 0");
  expect_reject(edit("\"D\": [[0, -1]]", "\"D\": [[0, -1]], \"evaluation\": {\"kind\": \"max\"}"),
                "residual_generators[0].evaluation.kind", "unknown evaluation");
  expect_reject(edit("\"D\": [[0, -1]]", "\"D\": [[0, -1]], \"evaluation\": {\"kind\": \"filter\", \"alpha\": 1, \"beta\": 1}"),
                "residual_generators[0].evaluation.gamma", "missing");
  expect_reject(edit("\"D\": [[0, -1]]", "\"D\": [[0, -1]], \"evaluation\": {\"kind\": \"filter\", \"alpha\": 1, \"beta\": 1, \"gamma\": -2}"),
                "residual_generators[0].evaluation.gamma", ">= 0");
  expect_reject(edit("\"D\": [[0, -1]]", "\"D\": [[0, -1]], \"evaluation\": {\"kind\": \"rms\", \"window\": 0}"),
                "residual_generators[0].evaluation.window", ">= 1");
  // a window of 10^9 samples would ask the caller for an 8 GB workspace per residual entry
  expect_reject(edit("\"D\": [[0, -1]]", "\"D\": [[0, -1]], \"evaluation\": {\"kind\": \"glr\", \"window\": 1000000000}"),
                "residual_generators[0].evaluation.window", "more than the limit of 1000000");
  expect_reject(edit("\"name\": \"r1\"", "\"name\": \"r1\", \"name\": \"r2\""), "residual_generators[0].name",
                "duplicate key");
  expect_reject(edit("\"C\": [[1, 1]],", "\"C\": [[1, 1]],,"), "residual_generators[0]", "expected a key");
  expect_reject(edit("[[1, 1]]", "[[1, 1],]"), "residual_generators[0].C", "trailing comma");
  expect_reject(edit("\"faults\": [\"f1\", \"f2\"]", "\"faults\": \"f1\""), "faults", "expected an array");
  expect_reject(std::string(kMinimal) + "x", "(document)", "after the end");
  expect_reject(edit("\"faults\"", "\"decision\": {\"structure\": [[0, 1]]}, \"faults\""), "decision.structure[0]",
                "differs from residual_generators[0].signature");
  expect_reject(edit("\"faults\"", "\"decision\": {\"method\": \"nearest\"}, \"faults\""), "decision.method",
                "\"exact\" or \"hamming\"");
  expect_reject(edit("\"faults\"", "\"decision\": {\"hold_time\": -1}, \"faults\""), "decision.hold_time", ">= 0");
  expect_reject(edit("\"faults\"", "\"observers\": [{\"name\": \"o\", \"inputs\": [\"y1\"], \"outputs\": [\"f9\"], "
                                   "\"domain\": \"discrete\", \"ts\": 0.1, \"A\": [], \"B\": [], \"C\": [[]], "
                                   "\"D\": [[1]]}], \"faults\""),
                "observers[0].outputs[0]", "not among faults");
  expect_reject(edit("\"name\": \"m\"", "\"name\": \"\\ud800\""), "model.name", "surrogate");
}

TEST(LoadDesign, MissingFileNamesThePath) {
  try {
    load_design("/nonexistent/design.json");
    FAIL();
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/design.json"), std::string::npos);
  }
}

TEST(LoadDesign, StringsAndEscapes) {
  const Design d = parse_design(edit("\"name\": \"m\"", "\"name\": \"a\\\"b\\\\c\\u00e9\\ud83d\\ude00\\n\""));
  EXPECT_EQ(d.model_name, "a\"b\\c\xc3\xa9\xf0\x9f\x98\x80\n");
  EXPECT_EQ(parse_design(to_json(d)).model_name, d.model_name);
}

TEST(LoadDesign, MutatedFilesAreRejectedCleanly) {
  // Seeded random edits of a valid file: each parse succeeds or throws DesignError with a key
  // path or a position; nothing else (no crash, no other exception; run under the sanitizers too).
  std::ifstream f(kData + "three_sensors.json");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string base = ss.str();
  std::mt19937 rng(11);
  const std::string alphabet = "{}[],:\"0123456789.eE+-nultrfasNI \\\n";
  int rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[pos] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(pos, 1 + rng() % 8); break;
        default: text.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;
      }
    }
    try {
      parse_design(text);
    } catch (const DesignError& e) {
      ++rejected;
      EXPECT_FALSE(std::string(e.what()).empty());
    }
  }
  EXPECT_GT(rejected, 2000);
}

}  // namespace
}  // namespace fdi::runtime

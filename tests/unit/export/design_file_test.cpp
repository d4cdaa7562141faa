// The design file as the engine writes and reads it: discretization at export (the written
// matrices are those of fdi::c2d, bit for bit after the text round trip), atomic writes,
// unused inputs, provenance, unknown keys kept, and every rejection naming its key.
#include "fdi/export/design_file.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>

#include "fdi/analysis/poles.h"
#include "fdi/core/input_error.h"
#include "fdi/version.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

namespace fs = std::filesystem;

Signals ysig(std::initializer_list<const char*> n, const char* group) {
  Signals s;
  for (const char* x : n) s.push_back({x, group, group[0] == 'y' ? "m" : "V"});
  return s;
}

StateSpace named(StateSpace s, const Signals& inputs) {
  s.set_inputs(inputs);
  return s;
}

// A continuous bank of three generators over y1 y2 y3, u1 u2 and an observer.
DesignSpec continuous_bank(std::uint64_t seed) {
  test::Rng rng(seed);
  DesignSpec d;
  d.model = {"random plant", Domain::continuous, 0.0, "plant.toml", std::string(64, 'a')};
  d.outputs = ysig({"y1", "y2", "y3"}, "y");
  d.controls = ysig({"u1", "u2"}, "u");
  d.faults = {"f1", "f2", "f3"};
  const Signals all = {d.outputs[0], d.outputs[1], d.outputs[2], d.controls[0], d.controls[1]};
  for (int i = 0; i < 3; ++i) {
    ResidualGeneratorSpec g;
    g.name = "r" + std::to_string(i + 1);
    g.signature = {i != 0, i != 1, i != 2};
    g.system = named(test::random_stable(rng, 2 + i, 5, 1, true), all);
    g.evaluation = i == 0 ? ResidualEvaluation::absolute()
                   : i == 1 ? ResidualEvaluation::filter(1.0, 0.5, 2.0)
                            : ResidualEvaluation::moving_rms(7);
    g.threshold = i == 2 ? std::optional<double>() : std::optional<double>(0.25 * (i + 1));
    g.gamma_robustness = 0.125;
    g.norms = {{"hinf_f", 1.5}, {"hinf_u", std::nan("")}};
    d.generators.push_back(std::move(g));
  }
  ObserverSpec o;
  o.name = "obs";
  o.system = named(test::random_stable(rng, 3, 5, 2, true), all);
  o.faults = {"f1", "f3"};
  o.thresholds = {0.1, 0.2};
  o.gamma = 0.01;
  d.observers.push_back(std::move(o));
  d.decision.method = DecisionMethod::hamming;
  d.decision.hold_time = 0.05;
  d.decision.isolation_delay = 0.02;
  d.decision.isolation_matrix = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  d.decision.isolability_classes = {{"f1"}, {"f2"}, {"f3"}};
  d.provenance.command = "fdi design plant.toml --ts 0.01";
  d.provenance.created = "2026-01-02T03:04:05Z";
  d.provenance.solver = SolverInfo{"hand", "solved", "ok", 0.5, 12};
  d.provenance.notes = {"a test bank"};
  return d;
}

std::string temp_dir() {
  const fs::path p = fs::temp_directory_path() / ("fdi_export_test_" + std::to_string(::getpid()));
  fs::create_directories(p);
  return p.string();
}

struct RemoveTempDir : testing::Environment {
  void TearDown() override { fs::remove_all(temp_dir()); }
};
const testing::Environment* const kCleanup = testing::AddGlobalTestEnvironment(new RemoveTempDir);

// Bitwise equality of matrices (the text round trip must be exact).
testing::AssertionResult same_bits(const Matrix& a, const Matrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return testing::AssertionFailure() << "sizes " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  for (Index i = 0; i < a.rows(); ++i)
    for (Index j = 0; j < a.cols(); ++j)
      if (a(i, j) != b(i, j)) return testing::AssertionFailure() << "(" << i << "," << j << "): " << a(i, j) << " vs " << b(i, j);
  return testing::AssertionSuccess();
}

TEST(DesignFile, ZohExportWritesTheC2dMatricesExactly) {
  const DesignSpec spec = continuous_bank(11);
  ExportOptions opt;
  opt.ts = 0.01;
  const std::string path = temp_dir() + "/zoh.json";
  write_design(spec, path, opt);
  const DesignSpec back = read_design(path);
  ASSERT_EQ(back.generators.size(), 3u);
  EXPECT_EQ(back.sample_time, 0.01);
  EXPECT_EQ(back.discretization.method, "zoh");
  EXPECT_FALSE(back.discretization.prewarp);
  for (std::size_t i = 0; i < 3; ++i) {
    const StateSpace ref = c2d(spec.generators[i].system, 0.01);
    const StateSpace& g = back.generators[i].system;
    EXPECT_TRUE(g.is_discrete());
    EXPECT_EQ(g.ts(), 0.01);
    EXPECT_TRUE(same_bits(g.A(), ref.A()));
    EXPECT_TRUE(same_bits(g.B(), ref.B()));
    EXPECT_TRUE(same_bits(g.C(), ref.C()));
    EXPECT_TRUE(same_bits(g.D(), ref.D()));
    EXPECT_EQ(g.input_names(), spec.generators[i].system.input_names());
    EXPECT_EQ(back.generators[i].signature, spec.generators[i].signature);
    EXPECT_EQ(back.generators[i].evaluation, spec.generators[i].evaluation);
    EXPECT_EQ(back.generators[i].threshold, spec.generators[i].threshold);
    EXPECT_EQ(back.generators[i].gamma_robustness, spec.generators[i].gamma_robustness);
    EXPECT_EQ(back.generators[i].norms.at("hinf_f"), 1.5);
    EXPECT_TRUE(std::isnan(back.generators[i].norms.at("hinf_u")));
  }
  const StateSpace oref = c2d(spec.observers[0].system, 0.01);
  EXPECT_TRUE(same_bits(back.observers[0].system.A(), oref.A()));
  EXPECT_TRUE(same_bits(back.observers[0].system.D(), oref.D()));
  EXPECT_EQ(back.observers[0].faults, spec.observers[0].faults);
  EXPECT_EQ(back.observers[0].thresholds, spec.observers[0].thresholds);
  EXPECT_EQ(back.observers[0].gamma, 0.01);
  EXPECT_EQ(back.decision, spec.decision);
  EXPECT_EQ(back.model, spec.model);
  EXPECT_EQ(back.outputs, spec.outputs);
  EXPECT_EQ(back.controls, spec.controls);
  EXPECT_EQ(back.provenance.command, spec.provenance.command);
  EXPECT_EQ(back.provenance.created, spec.provenance.created);
  EXPECT_EQ(back.provenance.solver, spec.provenance.solver);
  EXPECT_EQ(back.provenance.version, FDI_VERSION);
  EXPECT_EQ(back.provenance.notes, spec.provenance.notes);
}

TEST(DesignFile, TustinWithPrewarpIsRecorded) {
  const DesignSpec spec = continuous_bank(12);
  ExportOptions opt;
  opt.ts = 0.05;
  opt.discretization.method = Discretization::tustin;
  opt.discretization.prewarp = 3.0;
  const DesignSpec back = parse_design_json(design_json(spec, opt), "t.json");
  EXPECT_EQ(back.discretization.method, "tustin");
  EXPECT_EQ(back.discretization.prewarp, 3.0);
  const StateSpace ref = c2d(spec.generators[1].system, 0.05, opt.discretization);
  EXPECT_TRUE(same_bits(back.generators[1].system.A(), ref.A()));
  EXPECT_TRUE(same_bits(back.generators[1].system.B(), ref.B()));
  EXPECT_TRUE(same_bits(back.generators[1].system.C(), ref.C()));
  EXPECT_TRUE(same_bits(back.generators[1].system.D(), ref.D()));
}

TEST(DesignFile, RewritingADiscreteDesignIsAFixedPoint) {
  ExportOptions opt;
  opt.ts = 0.01;
  const std::string once = design_json(continuous_bank(13), opt);
  const DesignSpec back = parse_design_json(once, "once.json");
  const std::string twice = design_json(back);  // no options: the units are discrete already
  EXPECT_EQ(once, twice);
}

TEST(DesignFile, ContinuousDesignWithoutSampleTimeStaysContinuous) {
  const DesignSpec spec = continuous_bank(14);
  const DesignSpec back = parse_design_json(design_json(spec), "c.json");
  EXPECT_EQ(back.sample_time, 0.0);
  EXPECT_FALSE(back.generators[0].system.is_discrete());
  EXPECT_TRUE(same_bits(back.generators[0].system.A(), spec.generators[0].system.A()));
  EXPECT_EQ(back.discretization.method, "none");
}

TEST(DesignFile, DiscreteUnitsAtAnotherSampleTimeNeedResample) {
  DesignSpec spec = continuous_bank(15);
  for (auto& g : spec.generators) g.system = c2d(g.system, 0.02);
  spec.observers[0].system = c2d(spec.observers[0].system, 0.02);
  ExportOptions opt;
  opt.ts = 0.01;
  EXPECT_THROW(design_json(spec, opt), std::invalid_argument);
  opt.resample = true;
  const DesignSpec back = parse_design_json(design_json(spec, opt), "r.json");
  EXPECT_EQ(back.discretization.from_ts, 0.02);
  // Resampled through d2c/c2d: the same continuous system, so c2d(d2c(G), 0.01) matches c2d of
  // the original continuous generator.
  const StateSpace ref = c2d(continuous_bank(15).generators[0].system, 0.01);
  EXPECT_TRUE(test::near(back.generators[0].system.A(), ref.A(), 1e-10));
  EXPECT_TRUE(test::near(back.generators[0].system.B(), ref.B(), 1e-10));
}

// A sample time below the resolution of the units' poles (|lambda| ts < eps): exp(lambda ts) and the
// Tustin map round to the unit circle, so a stable unit would be written marginally stable (issue 18,
// `fdi design --ts 1e-300` exited 0 with A = 1). Refused naming the unit; a usual ts still exports.
TEST(DesignFile, SampleTimeThatRoundsStablePolesToTheUnitCircleIsRefused) {
  const DesignSpec spec = continuous_bank(17);
  ASSERT_TRUE(is_stable(spec.generators[0].system));
  for (Discretization method : {Discretization::zoh, Discretization::tustin}) {
    ExportOptions opt;
    opt.discretization.method = method;
    opt.ts = 1e-300;
    try {
      (void)design_json(spec, opt);
      ADD_FAILURE() << "ts = 1e-300 was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("generators[0]"), std::string::npos) << what;
      EXPECT_NE(what.find("|z| = "), std::string::npos) << what;
      EXPECT_NE(what.find("1e-300"), std::string::npos) << what;
    }
    opt.ts = 1e-3;
    const DesignSpec back = parse_design_json(design_json(spec, opt), "ok.json");
    EXPECT_TRUE(is_stable(back.generators[0].system));
  }
}

TEST(DesignFile, UnusedInputsAndSignalsAreDropped) {
  DesignSpec spec = continuous_bank(16);
  spec.observers.clear();
  // r1 does not read u2 or y3: zero columns.
  StateSpace& s = spec.generators[0].system;
  Matrix B = s.B(), D = s.D();
  B.col(4).setZero();
  D.col(4).setZero();
  B.col(2).setZero();
  D.col(2).setZero();
  s = s.with_matrices(s.A(), s.E(), B, s.C(), D);
  for (int i = 1; i < 3; ++i) {
    StateSpace& t = spec.generators[static_cast<std::size_t>(i)].system;
    Matrix Bt = t.B(), Dt = t.D();
    Bt.col(4).setZero();
    Dt.col(4).setZero();
    t = t.with_matrices(t.A(), t.E(), Bt, t.C(), Dt);
  }
  ExportOptions opt;
  opt.ts = 0.01;
  const DesignSpec back = parse_design_json(design_json(spec, opt), "u.json");
  EXPECT_EQ(back.generators[0].system.input_names(), (std::vector<std::string>{"y1", "y2", "u1"}));
  EXPECT_EQ(back.generators[1].system.input_names(), (std::vector<std::string>{"y1", "y2", "y3", "u1"}));
  ASSERT_EQ(back.controls.size(), 1u);  // u2 is read by nobody
  EXPECT_EQ(back.controls[0].name, "u1");
  EXPECT_EQ(back.outputs.size(), 3u);
  opt.drop_unused_inputs = false;
  const DesignSpec all = parse_design_json(design_json(spec, opt), "u.json");
  EXPECT_EQ(all.generators[0].system.num_inputs(), 5);
  EXPECT_EQ(all.controls.size(), 2u);
}

TEST(DesignFile, SignalsDefaultToTheUnitsInputs) {
  DesignSpec spec = continuous_bank(17);
  spec.outputs.clear();
  spec.controls.clear();
  ExportOptions opt;
  opt.ts = 0.01;
  const DesignSpec back = parse_design_json(design_json(spec, opt), "s.json");
  ASSERT_EQ(back.outputs.size(), 3u);
  ASSERT_EQ(back.controls.size(), 2u);
  EXPECT_EQ(back.controls[1].name, "u2");
  EXPECT_EQ(back.controls[1].unit, "V");
}

TEST(DesignFile, UnknownKeysAreKeptVerbatim) {
  ExportOptions opt;
  opt.ts = 0.01;
  std::string text = design_json(continuous_bank(18), opt);
  text.insert(text.find("\"format\""), "\"x_top\": {\"a\": [1, 2]},\n  ");
  text.insert(text.find("\"signature\""), "\"x_gen\": \"kept\", ");
  const DesignSpec back = parse_design_json(text, "x.json");
  EXPECT_EQ(back.extra_json, R"({"x_top":{"a":[1,2]}})");
  EXPECT_EQ(back.generators[0].extra_json, R"({"x_gen":"kept"})");
  const std::string again = design_json(back);
  EXPECT_NE(again.find("\"x_top\""), std::string::npos);
  EXPECT_NE(again.find("\"x_gen\": \"kept\""), std::string::npos);
}

TEST(DesignFile, MatricesAreArraysOfRows) {
  DesignSpec spec;
  spec.faults = {"f"};
  ResidualGeneratorSpec g;
  g.name = "static";
  g.signature = {1};
  g.system = StateSpace::gain((Matrix(1, 2) << 1.0, -0.5).finished(), 0.1);
  g.system.set_inputs(ysig({"y", "u"}, "y"));
  spec.generators.push_back(g);
  const std::string text = design_json(spec);
  EXPECT_NE(text.find("\"A\": []"), std::string::npos) << text;
  EXPECT_NE(text.find("\"C\": [[]]"), std::string::npos) << text;
  EXPECT_NE(text.find("\"D\": [\n        [1.0, -0.5]\n      ]"), std::string::npos) << text;
  const DesignSpec back = parse_design_json(text, "g.json");
  EXPECT_EQ(back.generators[0].system.order(), 0);
  EXPECT_TRUE(same_bits(back.generators[0].system.D(), g.system.D()));
}

TEST(DesignFile, AtomicWriteLeavesNothingOnFailure) {
  const DesignSpec spec = continuous_bank(19);
  const std::string dir = temp_dir() + "/no/such/dir";
  EXPECT_THROW(write_design(spec, dir + "/d.json"), InputError);
  EXPECT_FALSE(fs::exists(dir));
  // A failing discretization writes nothing either (Tustin with prewarp above Nyquist).
  ExportOptions opt;
  opt.ts = 1.0;
  opt.discretization.method = Discretization::tustin;
  opt.discretization.prewarp = 10.0;
  const std::string path = temp_dir() + "/never.json";
  fs::remove(path);
  EXPECT_ANY_THROW(write_design(spec, path, opt));
  EXPECT_FALSE(fs::exists(path));
  // No temporary file left behind.
  for (const auto& e : fs::directory_iterator(temp_dir()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(DesignFile, MisuseThrowsInvalidArgumentNamingTheField) {
  auto expect = [](DesignSpec d, const std::string& field) {
    try {
      design_json(d);
      ADD_FAILURE() << "accepted; expected a complaint about " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  DesignSpec d = continuous_bank(20);
  d.generators[1].signature = {1, 0};
  expect(d, "generators[1].signature");
  d = continuous_bank(20);
  d.generators[0].signature[0] = 2;
  expect(d, "generators[0].signature");
  d = continuous_bank(20);
  d.generators[2].name = "r1";
  expect(d, "generators[2].name");
  d = continuous_bank(20);
  d.observers[0].faults = {"f1", "nope"};
  expect(d, "observers[0].faults");
  d = continuous_bank(20);
  d.generators[0].threshold = -1.0;
  expect(d, "generators[0].threshold");
  d = continuous_bank(20);
  d.controls.pop_back();
  expect(d, "generators[0].system.inputs");
  d = continuous_bank(20);
  d.decision.isolation_matrix = {{1}};
  expect(d, "decision.isolation_matrix");
  d = continuous_bank(20);
  d.generators[1].evaluation.gamma = -1;
  expect(d, "generators[1].evaluation");
  d = continuous_bank(20);
  Matrix A = d.generators[0].system.A();
  A(0, 0) = std::nan("");
  d.generators[0].system = d.generators[0].system.with_matrices(A, d.generators[0].system.E(), d.generators[0].system.B(),
                                                                d.generators[0].system.C(), d.generators[0].system.D());
  expect(d, "generators[0].system.A");
}

// ---- the bytes of the files ------------------------------------------------------------------

// The runtime's writer prints a double in the layout the engine's design files always had
// (nlohmann::json's, which wrote them until the runtime took the format over) with the shortest
// digits that read back to the same double: random bit patterns, decimals of every magnitude,
// integers, subnormals, signed zeros. nlohmann::json's Grisu2 digits are not always the shortest
// nor the nearest among them (about 0.2 % of random doubles, measured 3720 of 2e6): there the
// text may differ, never longer, and both read back to the same double.
TEST(DesignFile, NumbersAreWrittenAsTheEngineAlwaysDid) {
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  std::vector<double> v = {0.0, -0.0, 1.0, -1.0, 0.1, 1e-5, 1e15, 1e16, 123456789012345678.0, 4.9406564584124654e-324,
                           1.7976931348623157e308, 0.30000000000000004};
  while (v.size() < 30000) {
    double x;
    const std::size_t k = v.size() % 4;
    if (k == 0) {
      const std::uint64_t b = rng();
      std::memcpy(&x, &b, sizeof x);
      if (!std::isfinite(x)) continue;
    } else if (k == 1) {
      x = unit(rng) * std::pow(10.0, exponent(rng));
    } else if (k == 2) {
      x = std::round(unit(rng) * 1e6) / std::pow(10.0, exponent(rng) % 8 + 8);
    } else {
      x = std::round(unit(rng) * 1e9);
    }
    v.push_back(x);
  }
  DesignSpec spec;
  spec.faults = {"f"};
  ResidualGeneratorSpec g;
  g.name = "r";
  g.signature = {1};
  g.system = StateSpace::gain((Matrix(1, 1) << 1.0).finished(), 0.1);
  g.system.set_inputs(ysig({"y"}, "y"));
  char key[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(key, sizeof key, "n%06zu", i);
    g.norms[key] = v[i];
  }
  spec.generators.push_back(g);
  const std::string text = design_json(spec);
  std::size_t mismatches = 0, other_digits = 0, last = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(key, sizeof key, "n%06zu", i);
    const std::string prefix = std::string("\"") + key + "\": ";
    const std::string old_text = nlohmann::json(v[i]).dump();
    const std::size_t at = last = text.find(prefix, last);  // the norms are written in key order
    ASSERT_NE(at, std::string::npos) << key;
    const std::size_t from = at + prefix.size();
    const std::string ours = text.substr(from, text.find_first_of(",\n", from) - from);
    if (ours == old_text) continue;
    ++other_digits;
    // Another text only where the old one was not the shortest: never longer, the same double,
    // the same layout (a point or an exponent where the old text had one).
    const bool ok = ours.size() <= old_text.size() && std::strtod(ours.c_str(), nullptr) == v[i] &&
                    std::signbit(std::strtod(ours.c_str(), nullptr)) == std::signbit(v[i]) &&
                    (ours.find('e') == std::string::npos) == (old_text.find('e') == std::string::npos);
    if (!ok && ++mismatches <= 5) ADD_FAILURE() << key << ": " << ours << " vs " << old_text;
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_LT(other_digits, v.size() / 100) << "more than 1 % of the numbers changed their digits";
}

// Design files the engine wrote before the runtime's writer took over (data/README.md): read
// back and written again, they come out byte for byte the same.
TEST(DesignFile, FilesOfTheEngineAreRewrittenByteForByte) {
  const fs::path dir = fs::path(__FILE__).parent_path() / "data";
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::ostringstream ss;
    ss << f.rdbuf();
    const std::string before = ss.str();
    const std::string again = design_json(read_design(e.path().string()));
    // Byte for byte but where an old number was not written with the shortest digits
    // (NumbersAreWrittenAsTheEngineAlwaysDid): there the same double in no more characters.
    std::size_t i = 0, j = 0, renumbered = 0;
    const auto number_at = [](const std::string& t, std::size_t k) {
      std::size_t end = k;
      if (end < t.size() && t[end] == '-') ++end;
      if (end >= t.size() || !std::isdigit(static_cast<unsigned char>(t[end]))) return k;
      while (end < t.size() && (std::isdigit(static_cast<unsigned char>(t[end])) || t[end] == '.' || t[end] == 'e' ||
                                t[end] == 'E' || t[end] == '+' || t[end] == '-'))
        ++end;
      return end;
    };
    bool same = true;
    while (same && i < before.size() && j < again.size()) {
      const std::size_t bi = number_at(before, i), aj = number_at(again, j);
      if (bi > i && aj > j) {
        const std::string b = before.substr(i, bi - i), a = again.substr(j, aj - j);
        if (a != b) {
          same = a.size() <= b.size() && std::strtod(a.c_str(), nullptr) == std::strtod(b.c_str(), nullptr);
          ++renumbered;
        }
        i = bi;
        j = aj;
      } else {
        same = before[i++] == again[j++];
      }
    }
    EXPECT_TRUE(same && i == before.size() && j == again.size()) << e.path() << " at byte " << i;
    EXPECT_LT(renumbered, 20u) << e.path();
    ++n;
  }
  EXPECT_GE(n, 4u);
}

// ---- rejections of bad files ---------------------------------------------------------------

class BadDesignFile : public testing::Test {
 protected:
  void SetUp() override {
    ExportOptions opt;
    opt.ts = 0.01;
    good_ = design_json(continuous_bank(21), opt);
  }
  // Replaces the first match of `pattern` (a regex) in the good text and expects a rejection
  // whose message contains `key` and `problem`.
  void expect(const std::string& pattern, const std::string& replacement, const std::string& key,
              const std::string& problem) {
    const std::string bad = std::regex_replace(good_, std::regex(pattern), replacement,
                                               std::regex_constants::format_first_only);
    ASSERT_NE(bad, good_) << "pattern not found: " << pattern;
    try {
      parse_design_json(bad, "bad.json");
      ADD_FAILURE() << "accepted: " << pattern << " -> " << replacement;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.json");
      if (key != "*") {
        EXPECT_EQ(e.key(), key) << e.what();
      }
      EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
    }
  }
  std::string good_;
};

TEST_F(BadDesignFile, GoodFileIsAccepted) { EXPECT_NO_THROW(parse_design_json(good_, "good.json")); }

TEST_F(BadDesignFile, Format) {
  expect("\"fdi-design/1\"", "\"fdi-design/2\"", "format", "unsupported format");
  expect("\"format\": \"fdi-design/1\",", "", "format", "missing");
}

TEST_F(BadDesignFile, Syntax) {
  expect("\"faults\": \\[", "\"faults\": [,", "faults[0]", "unexpected character ',' (line");
  expect("\\}\\s*$", "", "*", "unexpected end of input");
  expect("\"order\": 2", "\"order\": 2, \"order\": 2", "residual_generators[0].order", "duplicate key");
}

TEST_F(BadDesignFile, Dimensions) {
  expect("\"order\": 2", "\"order\": 3", "residual_generators[0].A", "is 2 x 2, expected 3 x 3");
  expect("\"A\": \\[\n        \\[[-0-9.e]+, ", "\"A\": [\n        [", "residual_generators[0].A[0]",
         "row has 1 entries, expected 2");
  expect("\"outputs\": 1", "\"outputs\": 2", "residual_generators[0].outputs", "2 outputs but C has 1 rows");
  expect("\"signature\": \\[0, 1, 1\\]", "\"signature\": [0, 1]", "residual_generators[0].signature",
         "2 bits for 3 faults");
}

TEST_F(BadDesignFile, NumbersAndBits) {
  expect("\"signature\": \\[0, 1, 1\\]", "\"signature\": [0, 2, 1]", "residual_generators[0].signature[1]",
         "0 or 1");
  expect("\"A\": \\[\n        \\[[-0-9.e]+", "\"A\": [\n        [\"x\"", "residual_generators[0].A[0][0]",
         "expected a number, found a string");
  expect("\"A\": \\[\n        \\[[-0-9.e]+", "\"A\": [\n        [1e999", "residual_generators[0].A[0][0]",
         "not a finite number");
  expect("\"threshold\": 0.25", "\"threshold\": -0.25", "residual_generators[0].threshold", "must be >= 0");
  expect("\"window\": 7", "\"window\": 0", "residual_generators[2].evaluation.window", "must be >= 1");
  expect("\"kind\": \"abs\"", "\"kind\": \"max\"", "residual_generators[0].evaluation.kind", "unknown evaluation");
  expect("\"sample_time\": 0.01", "\"sample_time\": -1", "sample_time", "must be > 0");
}

TEST_F(BadDesignFile, Names) {
  expect("\"inputs\": \\[\"y1\"", "\"inputs\": [\"y9\"", "residual_generators[0].inputs[0]", "unknown signal \"y9\"");
  expect("\"inputs\": \\[\"y1\", \"y2\"", "\"inputs\": [\"y1\", \"y1\"", "residual_generators[0].inputs[1]",
         "read twice");
  expect("\"name\": \"r2\"", "\"name\": \"r1\"", "residual_generators[1].name", "duplicate name");
  expect("\"faults\": \\[\"f1\"", "\"faults\": [\"\"", "faults[0]", "empty name");
  expect("\"outputs\": \\[\"f1\", \"f3\"\\]", "\"outputs\": [\"f1\", \"f9\"]", "observers[0].outputs[1]",
         "not among faults");
  expect("\\[\"f1\"\\]", "[\"fx\"]",
         "decision.isolability_classes[0][0]", "not among faults");
}

TEST_F(BadDesignFile, DomainAndSampleTime) {
  expect("\"ts\": 0.01", "\"ts\": 0.02", "residual_generators[0].ts", "differs from the design's sample_time");
  expect("\"domain\": \"discrete\"", "\"domain\": \"hybrid\"", "residual_generators[0].domain", "expected \"continuous\" or \"discrete\"");
  expect("\"domain\": \"discrete\"", "\"domain\": \"continuous\"", "residual_generators[0].ts", "ts null");
}

TEST_F(BadDesignFile, Decision) {
  expect("\"structure\": \\[\n\\s*\\[0, 1, 1\\]", "\"structure\": [\n [1, 1, 1]", "decision.structure[0]",
         "differs from residual_generators[0].signature");
  expect("\"method\": \"hamming\"", "\"method\": \"fuzzy\"", "decision.method", "expected \"exact\" or \"hamming\"");
  expect("\"latch\": false", "\"latch\": 0", "decision.latch", "expected true or false");
}

TEST_F(BadDesignFile, Types) {
  expect("\"faults\": \\[\"f1\", \"f2\", \"f3\"\\]", "\"faults\": {\"f1\": 1}", "faults",
         "expected an array, found an object");
  expect("\"evaluation\": \\{\"kind\": \"abs\"\\}", "\"evaluation\": \"abs\"", "residual_generators[0].evaluation",
         "expected an object");
}

TEST(DesignFileRead, MissingFileIsAnInputError) {
  EXPECT_THROW(read_design("/nonexistent/design.json"), InputError);
}

}  // namespace
}  // namespace fdi

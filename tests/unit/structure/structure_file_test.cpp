// The fdi-structure/1 reader (CONTRACTS.md section 8, docs/structure_file.md): the CONTRACTS
// example, the TOML syntax a user may write, every error naming the file and the key, fault
// splitting, and reading either kind of file.
#include <gtest/gtest.h>

#include <sstream>

#include "fdi/core/input_error.h"
#include "fdi/model/toml_document.h"
#include "fdi/structure/dulmage_mendelsohn.h"
#include "fdi/structure/mso.h"
#include "fdi/structure/structure_file.h"

namespace fdi {
namespace {

const char* const kContracts = R"(format   = "fdi-structure/1"
name     = "small example"
unknowns = ["x1", "x2", "x3"]
known    = ["u", "y1", "y2"]
faults   = ["f1", "f2"]

[equations]                 # equation name = the variables (unknown, known, fault) that appear in it
e1 = ["x1", "u", "f1"]
e2 = ["x1", "x2"]
e3 = ["x2", "y1"]
e4 = ["x1", "x3", "f2"]
e5 = ["x3", "y2"]

[differential]              # optional: dynamic constraints, derivative = integral variable
e6 = ["dx1", "x1"]
)";

std::vector<std::string> names(const StructuralModel& m, const std::vector<Index>& eqs) {
  std::vector<std::string> s;
  for (Index e : eqs) s.push_back(m.equation_name(e));
  return s;
}

TEST(StructureFile, ContractsExample) {
  const StructuralModel m = parse_structure(kContracts, "small.toml");
  EXPECT_EQ(m.name(), "small example");
  ASSERT_EQ(m.num_equations(), 6);
  EXPECT_EQ(m.equation_name(5), "e6");
  EXPECT_EQ(m.equation_kind(5), EquationKind::differential);
  EXPECT_EQ(m.variable_name(m.derivative_of(5)), "dx1");
  EXPECT_EQ(m.variable_name(m.integral_of(5)), "x1");
  EXPECT_EQ(m.unknowns().size(), 4u);  // dx1 declared by its constraint
  EXPECT_EQ(m.known().size(), 3u);
  EXPECT_EQ(m.faults().size(), 2u);
  const DmDecomposition d = dulmage_mendelsohn(m);
  EXPECT_EQ(d.redundancy, 2);
  EXPECT_EQ(names(m, d.just_equations), std::vector<std::string>{"e6"});
  auto mso = find_mso(m).sets;
  std::sort(mso.begin(), mso.end());
  // By hand: {e1,e2,e3} (x1 from e1, x2 from e2, check e3), {e1,e4,e5}, {e2,e3,e4,e5}.
  ASSERT_EQ(mso.size(), 3u);
  EXPECT_EQ(names(m, mso[0]), (std::vector<std::string>{"e1", "e2", "e3"}));
  EXPECT_EQ(names(m, mso[1]), (std::vector<std::string>{"e1", "e4", "e5"}));
  EXPECT_EQ(names(m, mso[2]), (std::vector<std::string>{"e2", "e3", "e4", "e5"}));
  // The default sensor candidates leave out the derivative variable.
  EXPECT_EQ(m.sensor_candidates().size(), 3u);
}

TEST(StructureFile, TomlSyntax) {
  const char* text = R"(# a structure written with more of TOML
format = 'fdi-structure/1'
"name" = "caf\u00e9 \"quoted\""
description = """
two lines \
joined"""
unknowns = [
  "x 1",   # a name with a space
  'x2',
]
known = ["y"]
faults = []
equations = { "first" = ["x 1", "y"], second = ["x 1", "x2"] }
differential.third = ["dx2", "x2"]
)";
  const StructuralModel m = parse_structure(text, "syntax.toml");
  EXPECT_EQ(m.name(), "caf\xC3\xA9 \"quoted\"");
  EXPECT_EQ(m.description(), "two lines joined");
  ASSERT_EQ(m.num_equations(), 3);
  EXPECT_EQ(m.equation_name(0), "first");
  EXPECT_EQ(m.equation_name(1), "second");
  EXPECT_EQ(m.equation_name(2), "third");
  EXPECT_TRUE(m.find_variable("x 1").has_value());
  // Name defaults to the file stem.
  const StructuralModel n = parse_structure("format = \"fdi-structure/1\"\nunknowns=[\"x\"]\n[equations]\ne=[\"x\"]\n",
                                            "dir/plant.structure.toml");
  EXPECT_EQ(n.name(), "plant.structure");
}

testing::AssertionResult fails_with(const std::string& text, const std::string& key, const std::string& part) {
  try {
    parse_structure(text, "bad.toml");
  } catch (const InputError& e) {
    if (e.file() != "bad.toml") return testing::AssertionFailure() << "file: " << e.what();
    if (e.key() != key) return testing::AssertionFailure() << "key '" << e.key() << "' (want '" << key << "'): " << e.what();
    if (e.problem().find(part) == std::string::npos)
      return testing::AssertionFailure() << "problem lacks '" << part << "': " << e.what();
    return testing::AssertionSuccess() << e.what();
  }
  return testing::AssertionFailure() << "no error";
}

std::string edit(const std::string& from, const std::string& to) {
  std::string s = kContracts;
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("edit: " + from);
  return s.substr(0, at) + to + s.substr(at + from.size());
}

TEST(StructureFile, ErrorsNameTheKey) {
  EXPECT_TRUE(fails_with(edit("format   = \"fdi-structure/1\"\n", ""), "format", "missing"));
  EXPECT_TRUE(fails_with(edit("fdi-structure/1", "fdi-model/1"), "format", "expected \"fdi-structure/1\""));
  EXPECT_TRUE(fails_with(edit("[equations] ", "[equation] "), "equation", "did you mean 'equations'"));
  EXPECT_TRUE(fails_with(edit("e3 = [\"x2\", \"y1\"]", "e3 = [\"x2\", \"y3\"]"), "equations.e3[2]",
                         "'y3' is not declared"));
  EXPECT_TRUE(fails_with(edit("e3 = [\"x2\", \"y1\"]", "e3 = [\"x2\", \"y3\"]"), "equations.e3[2]", "did you mean"));
  EXPECT_TRUE(fails_with(edit("known    = [\"u\",", "known    = [\"x2\","), "known[1]", "already declared"));
  EXPECT_TRUE(fails_with(edit("e2 = [\"x1\", \"x2\"]", "e2 = [\"x1\", \"x2\", \"x1\"]"), "equations.e2[3]", "listed twice"));
  EXPECT_TRUE(fails_with(edit("e2 = [\"x1\", \"x2\"]", "e2 = []"), "equations.e2", "at least one variable"));
  EXPECT_TRUE(fails_with(edit("e2 = [\"x1\", \"x2\"]", "e2 = [\"x1\", 2]"), "equations.e2[2]", "found an integer"));
  EXPECT_TRUE(fails_with(edit("e2 = [\"x1\", \"x2\"]", "e2 = \"x1\""), "equations.e2", "expected an array"));
  EXPECT_TRUE(fails_with(edit("e6 = [\"dx1\", \"x1\"]", "e6 = [\"dx1\"]"), "differential.e6", "two names"));
  EXPECT_TRUE(fails_with(edit("e6 = [\"dx1\", \"x1\"]", "e6 = [\"y1\", \"x1\"]"), "differential.e6[1]", "must be an unknown"));
  EXPECT_TRUE(fails_with(edit("e6 = [\"dx1\", \"x1\"]", "e6 = [\"dx1\", \"f1\"]"), "differential.e6[2]", "is a fault"));
  EXPECT_TRUE(fails_with(edit("e6 = [\"dx1\", \"x1\"]", "e5 = [\"dx1\", \"x1\"]"), "differential.e5", "already an equation"));
  // TOML syntax (toml++): the line and column of the error and toml++'s description, no key.
  const std::string redefined = edit("e5 = [\"x3\", \"y2\"]", "e5 = [\"x3\", \"y2\"]\ne5 = [\"x3\"]");
  EXPECT_TRUE(fails_with(redefined, "", "TOML syntax error at line 13, column"));
  EXPECT_TRUE(fails_with(redefined, "", "cannot redefine existing array 'e5'"));
  const std::string bare = edit("e5 = [\"x3\", \"y2\"]", "e5 = [\"x3\", y2]");
  EXPECT_TRUE(fails_with(bare, "", "TOML syntax error at line 12, column"));
  EXPECT_TRUE(fails_with(bare, "", "could not determine value type"));
  const std::string unclosed = edit("e5 = [\"x3\", \"y2\"]", "e5 = [\"x3\", \"y2\"");
  EXPECT_TRUE(fails_with(unclosed, "", "TOML syntax error at line 14, column"));
  EXPECT_TRUE(fails_with(unclosed, "", "expected comma or closing ']'"));
  const std::string table = edit("[differential]", "[equations]");
  EXPECT_TRUE(fails_with(table, "", "TOML syntax error at line 14, column"));
  EXPECT_TRUE(fails_with(table, "", "cannot redefine existing table 'equations'"));
  EXPECT_TRUE(fails_with(edit("name     = \"small example\"", "name = 3"), "name", "expected a string"));
  EXPECT_TRUE(fails_with(std::string(kContracts) + "sensors = [\"y1\"]\n", "differential.sensors", "two names"));
  EXPECT_TRUE(fails_with(edit("faults   = [\"f1\", \"f2\"]", "faults = [\"f1\", \"f2\"]\nsensors = [\"y1\"]"), "sensors[1]",
                         "a sensor measures an unknown"));
  const std::string newline = edit("name     = \"small example\"", "name = \"a\nb\"");
  EXPECT_TRUE(fails_with(newline, "", "TOML syntax error at line 2, column"));
  EXPECT_TRUE(fails_with(newline, "", "unescaped control characters"));
  // Line numbers are given.
  EXPECT_TRUE(fails_with(edit("e3 = [\"x2\", \"y1\"]", "e3 = [\"x2\", \"y3\"]"), "equations.e3[2]", "(line 10)"));
}

TEST(StructureFile, DeepNestingIsAnErrorNotACrash) {
  // 100,000 nested arrays (unclosed) and 10,000 nested inline tables: exit-2 errors, bounded
  // stack and memory: the TOML layer's pre-scan stops at TomlLimits::max_depth before toml++
  // reads the text (it was toml++'s syntax error at 256 brackets), naming the key reached.
  std::string reached = "equations.e", reached_tables = "equations.e";  // where the depth passes the limit
  for (int k = 1; k < TomlLimits::max_depth; ++k) reached += "[1]", reached_tables += ".a";
  const std::string limit = "nested deeper than 32 tables and arrays (TomlLimits::max_depth) (line 3)";
  const std::string arrays = "format = \"fdi-structure/1\"\n[equations]\ne = " + std::string(100000, '[') + "\n";
  EXPECT_TRUE(fails_with(arrays, reached, limit));
  std::string tables = "format = \"fdi-structure/1\"\n[equations]\ne = ";
  for (int k = 0; k < 10000; ++k) tables += "{a=";
  tables += "1" + std::string(10000, '}') + "\n";
  EXPECT_TRUE(fails_with(tables, reached_tables, limit));
  std::string nested = "format = \"fdi-structure/1\"\n[equations]\ne = " + std::string(40, '[') + "\"x\"" +
                       std::string(40, ']') + "\n";
  EXPECT_TRUE(fails_with(nested, reached, "nested deeper than 32 tables and arrays (TomlLimits::max_depth)"));
}

TEST(StructureFile, FaultsInSeveralEquationsAreSplit) {
  const std::string text = edit("e3 = [\"x2\", \"y1\"]", "e3 = [\"x2\", \"y1\", \"f1\"]");
  const StructuralModel m = parse_structure(text, "split.toml");
  ASSERT_TRUE(m.find_equation("fault(f1)").has_value());
  const Index sig = *m.find_variable("sig(f1)");
  EXPECT_EQ(m.variable_kind(sig), VariableKind::unknown);
  const auto fe = m.fault_equations();
  EXPECT_EQ(fe[0].size(), 1u);  // f1 only in fault(f1) now
  EXPECT_EQ(m.equation_name(fe[0][0]), "fault(f1)");
  const auto e1 = m.unknowns_of(*m.find_equation("e1"));
  EXPECT_TRUE(std::find(e1.begin(), e1.end(), sig) != e1.end());
  // Unsplit on request.
  StructureFileOptions o;
  o.split_faults = false;
  const StructuralModel u = parse_structure(text, "split.toml", o);
  EXPECT_EQ(u.fault_equations()[0].size(), 2u);
  // sig(f1) is not a sensor candidate.
  for (Index c : m.sensor_candidates()) EXPECT_NE(c, sig);
}

TEST(StructureFile, LargeStructureIsLinear) {
  // 2 * 10^4 equations: a chain x_k = g(x_{k-1}) with a sensor every 10 equations.
  const int n = 20000;
  std::ostringstream s;
  s << "format = \"fdi-structure/1\"\nunknowns = [";
  for (int k = 0; k < n; ++k) s << "\"x" << k << "\",";
  s << "]\nknown = [";
  for (int k = 0; k < n / 10; ++k) s << "\"y" << k << "\",";
  s << "]\n[equations]\n";
  for (int k = 0; k < n; ++k) s << "e" << k << " = [\"x" << k << "\"" << (k ? ", \"x" + std::to_string(k - 1) + "\"" : "") << "]\n";
  for (int k = 0; k < n / 10; ++k) s << "m" << k << " = [\"x" << 10 * k << "\", \"y" << k << "\"]\n";
  const StructuralModel m = parse_structure(s.str(), "large.toml");
  EXPECT_EQ(m.num_equations(), n + n / 10);
  EXPECT_EQ(dulmage_mendelsohn(m).redundancy, n / 10);
}

TEST(StructureFile, EitherKindOfFile) {
  const AnyStructure v = load_any_structure(FDI_SOURCE_DIR "/designs/vehicle/model.toml");
  EXPECT_TRUE(v.from_model_file);
  EXPECT_EQ(v.model.name(), "ROboMObil extended single-track model at v = 10 m/s (Ho & Ossmann)");
  EXPECT_THROW(load_any_structure(FDI_SOURCE_DIR "/designs/vehicle/no_such_file.toml"), InputError);
  EXPECT_THROW(load_structure(FDI_SOURCE_DIR "/designs/vehicle/model.toml"), InputError);
}

}  // namespace
}  // namespace fdi

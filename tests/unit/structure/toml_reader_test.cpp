// The structure layer's own TOML reader (lib/src/structure/toml_reader.h): the TOML 1.0 syntax
// a structure file may contain, and the errors TOML requires (duplicate keys, redefined
// tables, malformed values), each with its line and column.
#include <gtest/gtest.h>

#include "fdi/core/input_error.h"
#include "toml_reader.h"

namespace fdi::detail {
namespace {

TomlValue parse(const std::string& s) { return parse_toml(s, "t.toml"); }

std::string error_of(const std::string& s) {
  try {
    parse(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TomlReader, Values) {
  const TomlValue d = parse(
      "\xEF\xBB\xBF# BOM, then comments\r\n"
      "a = 1_000\nb = 0x1F\nc = -1.5e-3\nd = inf\ne = +nan\nf = true\n"
      "g = 1979-05-27T07:32:00Z\nh = 1979-05-27 07:32:00\ni = 07:32:00\n"
      "s1 = \"tab\\t e\\u00e9 smile\\U0001F600\"\ns2 = 'C:\\path'\n"
      "s3 = \"\"\"\nline one\nline \\\n   two\"\"\"\ns4 = '''\nit's \"raw\"'''\n"
      "arr = [ 1, \"two\", [3, 4], { x = 5 }, ]  # mixed, trailing comma\n");
  auto at = [&](const char* k) { return d.find(k); };
  EXPECT_EQ(at("a")->type, TomlValue::Type::integer);
  EXPECT_EQ(at("b")->type, TomlValue::Type::integer);
  EXPECT_EQ(at("c")->type, TomlValue::Type::floating);
  EXPECT_EQ(at("d")->type, TomlValue::Type::floating);
  EXPECT_EQ(at("e")->type, TomlValue::Type::floating);
  EXPECT_EQ(at("f")->type, TomlValue::Type::boolean);
  EXPECT_EQ(at("g")->type, TomlValue::Type::datetime);
  EXPECT_EQ(at("h")->type, TomlValue::Type::datetime);
  EXPECT_EQ(at("i")->type, TomlValue::Type::datetime);
  EXPECT_EQ(at("s1")->text, "tab\t e\xC3\xA9 smile\xF0\x9F\x98\x80");
  EXPECT_EQ(at("s2")->text, "C:\\path");
  EXPECT_EQ(at("s3")->text, "line one\nline two");
  EXPECT_EQ(at("s4")->text, "it's \"raw\"");
  ASSERT_EQ(at("arr")->items.size(), 4u);
  EXPECT_EQ(at("arr")->items[2].second.items.size(), 2u);
  EXPECT_EQ(at("arr")->items[3].second.find("x")->text, "5");
}

TEST(TomlReader, TablesAndKeys) {
  const TomlValue d = parse(
      "[a.b]\nx = 1\n[a]\ny = 2\n[[t]]\nn = 1\n[[t]]\nn = 2\n[t.sub]\nq = 3\n"
      "[c]\n\"quoted key\" = 1\n'lit'.dotted = 2\nsite.\"google.com\" = true\n");
  const TomlValue* a = d.find("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->items[0].first, "b");  // file order: b first, then y
  EXPECT_EQ(a->items[1].first, "y");
  const TomlValue* t = d.find("t");
  ASSERT_TRUE(t && t->type == TomlValue::Type::array);
  ASSERT_EQ(t->items.size(), 2u);
  EXPECT_EQ(t->items[1].second.find("sub")->find("q")->text, "3");
  const TomlValue* c = d.find("c");
  EXPECT_TRUE(c->find("quoted key"));
  EXPECT_TRUE(c->find("lit")->find("dotted"));
  EXPECT_TRUE(c->find("site")->find("google.com"));
}

TEST(TomlReader, Errors) {
  struct Case {
    const char* text;
    const char* part;
  };
  const Case cases[] = {
      {"a = 1\na = 2\n", "t.toml: a: duplicate key 'a' (line 2"},
      {"[a]\n[a]\n", "table [a] defined twice"},
      {"a.b = 1\n[a]\n", "defined twice"},
      {"a = {x = 1}\n[a]\n", "an inline table cannot be extended"},
      {"[[t]]\n[t]\n", "array of tables, not a table"},
      {"a = 1\n[a.b]\n", "'a' is already an integer"},
      {"a = 01\n", "'01' is not a TOML value"},
      {"a = bare\n", "a string must be quoted"},
      {"a = \"\\q\"\n", "unknown escape \\q"},
      {"a = \"open\n", "unterminated string"},
      {"a = [1, 2\n", "unterminated array"},
      {"a = [1 2]\n", "expected ',' or ']'"},
      {"a 1\n", "expected '=' after the key 'a'"},
      {"a = 1 b = 2\n", "expected the end of the line"},
      {"a = {x = 1,}\n", "trailing comma in an inline table"},
      {"a = \"\\uD800\"\n", "not a Unicode scalar value"},
      {"# bad \x01 comment\n", "control character in a comment"},
      {"a = \"\"\"never closed\n", "unterminated multi-line string"},
      {"[a\n", "expected ']'"},
      {"a =\n", "expected a value"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_NE(e.find(c.part), std::string::npos) << "text: " << c.text << "\nerror: " << e;
    EXPECT_NE(e.find("(line "), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace fdi::detail

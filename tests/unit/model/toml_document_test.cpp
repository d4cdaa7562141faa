// The one TOML reader (fdi/model/toml_document.h): the TOML 1.0 values and keys an input file may
// contain, file order of the keys, syntax errors with line and column, and the limits (nesting
// depth, key length, size) checked without recursion.
#include "fdi/model/toml_document.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include "fdi/core/did_you_mean.h"
#include "fdi/core/input_error.h"

namespace fdi {
namespace {

TomlValue parse(const std::string& s) { return parse_toml(s, "t.toml"); }

InputError toml_error_of(const std::string& s) {
  try {
    parse(s);
  } catch (const InputError& e) {
    return e;
  }
  return InputError("", "", "no error");
}

TEST(TomlDocument, Values) {
  const TomlValue d = parse(
      "\xEF\xBB\xBF# BOM, then comments\r\n"
      "a = 1_000\nb = 0x1F\nc = -1.5e-3\nd = inf\ne = +nan\nf = true\n"
      "g = 1979-05-27T07:32:00Z\nh = 1979-05-27 07:32:00\ni = 07:32:00\n"
      "s1 = \"tab\\t e\\u00e9 smile\\U0001F600\"\ns2 = 'C:\\path'\n"
      "s3 = \"\"\"\nline one\nline \\\n   two\"\"\"\ns4 = '''\nit's \"raw\"'''\n"
      "arr = [ 1, \"two\", [3, 4], { x = 5 }, ]  # mixed, trailing comma\n");
  EXPECT_EQ(d.get("a")->integer, 1000);
  EXPECT_EQ(d.get("b")->integer, 31);
  EXPECT_DOUBLE_EQ(d.get("c")->floating, -1.5e-3);
  EXPECT_TRUE(std::isinf(d.get("d")->number()));
  EXPECT_TRUE(std::isnan(d.get("e")->number()));
  EXPECT_TRUE(d.get("f")->is_boolean() && d.get("f")->boolean);
  for (const char* k : {"g", "h", "i"}) EXPECT_EQ(d.get(k)->type, TomlValue::Type::datetime) << k;
  EXPECT_EQ(type_name(*d.get("g")), "a date/time");
  EXPECT_EQ(d.get("s1")->text, "tab\t e\xC3\xA9 smile\xF0\x9F\x98\x80");
  EXPECT_EQ(d.get("s2")->text, "C:\\path");
  EXPECT_EQ(d.get("s3")->text, "line one\nline two");
  EXPECT_EQ(d.get("s4")->text, "it's \"raw\"");
  const TomlValue& arr = *d.get("arr");
  ASSERT_EQ(arr.size(), 4u);
  EXPECT_EQ(arr[2].size(), 2u);
  EXPECT_EQ(arr[3].get("x")->integer, 5);
  EXPECT_EQ(d.get("arr")->line, 19);
  EXPECT_EQ(d.get("missing"), nullptr);
}

TEST(TomlDocument, TablesKeepFileOrder) {
  const TomlValue d = parse(
      "[a.b]\nx = 1\n[a]\ny = 2\n[[t]]\nn = 1\n[[t]]\nn = 2\n[t.sub]\nq = 3\n"
      "[c]\n\"quoted key\" = 1\n'lit'.dotted = 2\nsite.\"google.com\" = true\nz = 0\nm = 1\n");
  const TomlValue* a = d.get("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->items[0].first, "b");  // file order: b first, then y
  EXPECT_EQ(a->items[1].first, "y");
  const TomlValue* t = d.get("t");
  ASSERT_TRUE(t && t->is_array());
  ASSERT_EQ(t->size(), 2u);
  EXPECT_EQ((*t)[1].get("sub")->get("q")->integer, 3);
  const TomlValue* c = d.get("c");
  EXPECT_TRUE(c->get("quoted key"));
  EXPECT_TRUE(c->get("lit")->get("dotted"));
  EXPECT_TRUE(c->get("site")->get("google.com"));
  EXPECT_EQ(c->items[3].first, "z");
  EXPECT_EQ(c->items[4].first, "m");
  EXPECT_EQ(d.at_path("c.lit.dotted")->integer, 2);
  EXPECT_EQ(d.at_path("c.nothing.here"), nullptr);
  EXPECT_EQ(toml_key("google.com"), "\"google.com\"");
  EXPECT_EQ(toml_key("e_1-b"), "e_1-b");
}

TEST(TomlDocument, SyntaxErrorsNameLineAndColumn) {
  const char* cases[] = {
      "a = 1\na = 2\n", "[a]\n[a]\n", "a.b = 1\n[a]\n", "a = {x = 1}\n[a]\n", "[[t]]\n[t]\n",
      "a = 1\n[a.b]\n", "a = 01\n", "a = bare\n", "a = \"\\q\"\n", "a = \"open\n", "a = [1, 2\n",
      "a = [1 2]\n", "a 1\n", "a = 1 b = 2\n", "a = {x = 1,}\n", "a = \"\\uD800\"\n",
      "# bad \x01 comment\n", "a = \"\"\"never closed\n", "[a\n", "a =\n",
  };
  for (const char* text : cases) {
    const InputError e = toml_error_of(text);
    EXPECT_EQ(e.file(), "t.toml") << text;
    EXPECT_EQ(e.key(), "") << text;
    EXPECT_EQ(e.problem().rfind("TOML syntax error at line ", 0), 0u) << text << "\n" << e.what();
    EXPECT_NE(e.problem().find(", column "), std::string::npos) << e.what();
  }
  EXPECT_NE(toml_error_of("x = 1\n\na = [1, 2\n").problem().find("at line 3"), std::string::npos);
}

TEST(TomlDocument, NestingBeyondTheLimitIsAnErrorNotACrash) {
  // Dotted keys nest tables without a bracket (toml++ bounds brackets at 256 itself).
  std::string deep = "a";
  for (int k = 0; k < TomlLimits::max_depth + 5; ++k) deep += ".a";
  const InputError e = toml_error_of(deep + " = 1\n");
  EXPECT_NE(e.problem().find("TomlLimits::max_depth"), std::string::npos) << e.what();
  EXPECT_EQ(e.key().rfind("a.a.a", 0), 0u) << e.what();
  // Arrays: the limit applies too, and the key names the path reached.
  const std::string open(static_cast<std::size_t>(TomlLimits::max_depth) + 2, '[');
  const std::string close(static_cast<std::size_t>(TomlLimits::max_depth) + 2, ']');
  const InputError a = toml_error_of("m = " + open + "1" + close + "\n");
  EXPECT_NE(a.problem().find("TomlLimits::max_depth"), std::string::npos) << a.what();
  EXPECT_EQ(a.key().rfind("m[1][1]", 0), 0u) << a.what();
  // 100,000 brackets: the pre-scan's limit, before toml++ (whose own bound is 256) sees them.
  const std::string huge(100000, '[');
  EXPECT_NE(toml_error_of("m = " + huge + "\n").problem().find("TomlLimits::max_depth"), std::string::npos);
  // At the limit: accepted.
  std::string ok = "a";
  for (int k = 1; k < TomlLimits::max_depth; ++k) ok += ".a";
  EXPECT_NO_THROW(parse(ok + " = 1\n"));
}

// The pre-scan counts depth from the text as the tree has it: every construct that nests is
// accepted at TomlLimits::max_depth and refused one level deeper, by the scan (its message gives
// the line; toml++ never sees the text), with the key path reached. Strings and comments holding
// brackets, dots and quotes do not count.
TEST(TomlDocument, PreScanCountsDepthAsTheTreeHasIt) {
  const int n = TomlLimits::max_depth;
  auto dots = [](int k) {
    std::string s = "a";
    for (int i = 1; i < k; ++i) s += ".a";
    return s;
  };
  auto depth_of = [](const TomlValue& root) {  // the deepest value, by an explicit stack
    int deepest = 0;
    std::vector<std::pair<const TomlValue*, int>> st{{&root, 0}};
    while (!st.empty()) {
      const auto [v, d] = st.back();
      st.pop_back();
      deepest = std::max(deepest, d);
      for (const auto& it : v->items) st.push_back({&it.second, d + 1});
    }
    return deepest;
  };
  // Each case: a document of depth k (k >= 6).
  const std::vector<std::function<std::string(int)>> docs = {
      [&](int k) { return dots(k) + " = 1\n"; },
      [&](int k) { return "[" + dots(k - 1) + "]\nx = 1\n"; },
      [&](int k) { return "[ " + dots(k - 2) + " ]\n\"q.[k]\" . 'r' = 1\n"; },
      [&](int k) { return "[[t]]\n[[t.u]]\n[t.u.v]\n" + dots(k - 5) + " = 1\n"; },  // t, [1], u, [1], v
      [&](int k) { return "[[" + dots(k - 2) + "]]\nx = 1\n"; },
      [&](int k) { return "x = " + std::string(static_cast<std::size_t>(k - 1), '[') + "1" +
                          std::string(static_cast<std::size_t>(k - 1), ']') + "\n"; },
      [&](int k) {
        std::string s = "x = [ # a comment with [[[ and \"\n  1, \"]]\", '''\n[[[''', ";
        for (int i = 2; i < k; ++i) s += "{a = ";
        s += "1";
        for (int i = 2; i < k; ++i) s += "}";
        return s + ",\n]\n";
      },
      [&](int k) { return "s = \"\"\"\n[[[\\\"\"\"\" \nx = {" + dots(k - 2) + " = [1], b = 2}\n"; },
  };
  for (std::size_t c = 0; c < docs.size(); ++c) {
    const std::string at_limit = docs[c](n), beyond = docs[c](n + 1);
    try {
      EXPECT_EQ(depth_of(parse(at_limit)), n) << c << ":\n" << at_limit;
    } catch (const InputError& e) {
      ADD_FAILURE() << c << ": " << e.what() << "\n" << at_limit;
    }
    const InputError e = toml_error_of(beyond);
    EXPECT_NE(e.problem().find("nested deeper than 32 tables and arrays (TomlLimits::max_depth) (line "),
              std::string::npos)
        << c << ": " << e.what();
    EXPECT_FALSE(e.key().empty()) << c;
  }
  // 10^6 dotted parts (2 MB; toml++ crashed destroying the tree), 10^5 header parts, 10,000
  // nested inline tables: refused by the scan at the 33rd level, key and line named.
  const InputError d = toml_error_of("ok = 1\n" + dots(1'000'000) + " = 1\n");
  EXPECT_EQ(d.key(), dots(n + 1));
  EXPECT_NE(d.problem().find("(line 2)"), std::string::npos) << d.what();
  EXPECT_NE(toml_error_of("[" + dots(100'000) + "]\n").problem().find("TomlLimits::max_depth"), std::string::npos);
  std::string inl = "x = ";
  for (int i = 0; i < 10'000; ++i) inl += "{a=";
  EXPECT_EQ(toml_error_of(inl + "1" + std::string(10'000, '}') + "\n").key(), "x." + dots(n));
}

TEST(TomlDocument, KeyLengthAndSizeLimits) {
  const std::string key(TomlLimits::max_key_bytes + 1, 'k');
  EXPECT_NE(toml_error_of(key + " = 1\n").problem().find("TomlLimits::max_key_bytes"), std::string::npos);
  const std::string big(TomlLimits::max_bytes + 1, '#');
  EXPECT_NE(toml_error_of(big).problem().find("TomlLimits::max_bytes"), std::string::npos);
}

TEST(TomlDocument, CheckedReader) {
  const TomlReader rd("r.toml");
  const TomlValue d = rd.parse("n = 3\nx = 2.5\ns = \"v\"\nb = true\nl = [\"a\", \"b\"]\n[t]\nname = 1\nnmae = 2\n");
  EXPECT_EQ(rd.integer(d, "n", "n", 0), 3);
  EXPECT_DOUBLE_EQ(rd.number(d, "x", "x", 0), 2.5);
  EXPECT_DOUBLE_EQ(rd.number(d, "n", "n", 0), 3.0);
  EXPECT_EQ(rd.string(d, "s", "s", ""), "v");
  EXPECT_TRUE(rd.boolean(d, "b", "b", false));
  EXPECT_EQ(rd.strings(*d.get("l"), "l"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(rd.integer(d, "absent", "absent", 7), 7);
  try {
    rd.check_keys(*d.get("t"), "t", {"name"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "r.toml: t.nmae: unknown key (did you mean 'name'?) (line 8)");
  }
  try {
    rd.integer(*d.get("x"), "x");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "r.toml: x: expected an integer, found a number (line 2)");
  }
}

TEST(DidYouMean, ClosestWithinAThirdSameStartWinsTies) {
  const std::vector<std::string> c{"A", "Bu", "equations", "short_forgetting"};
  EXPECT_EQ(did_you_mean("B", c), " (did you mean 'Bu'?)");
  EXPECT_EQ(did_you_mean("equation", c), " (did you mean 'equations'?)");
  EXPECT_EQ(did_you_mean("short_forgeting", c), " (did you mean 'short_forgetting'?)");
  EXPECT_EQ(did_you_mean("EQUATIONS", c), " (did you mean 'equations'?)");
  EXPECT_EQ(did_you_mean("zzzzzz", c), "");
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

}  // namespace
}  // namespace fdi

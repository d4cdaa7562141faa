// The name rule of the engine's readers (fdi/core/name_rule.h) and the runtime's copy
// (fdi/runtime/name_rule.h) give the same verdict and the same message on the same strings, and
// the verdict is the documented one: valid names pass, each kind of bad byte is refused.
#include "fdi/core/name_rule.h"
#include "fdi/runtime/name_rule.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using namespace std::string_literals;

// Every string of length <= 2 over a set of interesting bytes, plus hand-picked ones.
std::vector<std::string> corpus() {
  const std::string bytes = "a ,\"\\_.\x01\x1f\x7f\x80\xbf\xc2\xa0\xe2\x82\xac\xed\xa0\xf4\x90\xff\0"s;
  std::vector<std::string> v{""};
  for (char a : bytes) {
    v.push_back(std::string(1, a));
    for (char b : bytes) v.push_back(std::string{a, b});
  }
  for (const char* s : {"y1", "T_out", "a,b", "a\"b", " a", "a ", "a b", "caf\xc3\xa9", "\xe2\x82\xac", "\xc2\x85x",
                        "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xf0\x9f\x98\x80", "x\ny", "\xe2\x82"})
    v.push_back(s);
  v.push_back(std::string(255, 'n'));
  v.push_back(std::string(256, 'n'));
  return v;
}

TEST(NameRule, EngineAndRuntimeCopiesAgree) {
  const auto v = corpus();
  ASSERT_GT(v.size(), 500u);
  for (const auto& s : v) EXPECT_EQ(fdi::name_problem(s), fdi::runtime::name_problem(s)) << "name bytes: " << s;
}

TEST(NameRule, ValidNamesPass) {
  for (const std::string& s : {"y1"s, "T_out"s, "a b"s, "x.y[2]"s, "caf\xc3\xa9"s, "\xe2\x82\xac"s,
                              "\xf0\x9f\x98\x80"s, "\xc2\xa0"s, std::string(255, 'n')})
    EXPECT_EQ(fdi::name_problem(s), "") << s;
}

TEST(NameRule, EachBadKindIsRefusedWithItsReason) {
  struct Case { std::string name, problem; };
  const std::vector<Case> cases{
      {"", "empty name"},
      {"a,b", "the name \"a,b\" contains ','"},
      {"a\"b", "the name \"a\\\"b\" contains '\"'"},
      {" a", "the name \" a\" begins with a space"},
      {"a ", "the name \"a \" ends with a space"},
      {"x\ny", "the name \"x\\x0ay\" contains a control character"},
      {"x\0y"s, "the name \"x\\x00y\" contains a control character"},
      {"x\x7f", "the name \"x\\x7f\" contains a control character"},
      {"\xc2\x85x", "the name \"\\xc2\\x85x\" contains a control character"},
      {"\xc0\xaf", "the name \"\\xc0\\xaf\" is not valid UTF-8"},
      {"\xed\xa0\x80", "the name \"\\xed\\xa0\\x80\" is not valid UTF-8"},
      {"\xf4\x90\x80\x80", "the name \"\\xf4\\x90\\x80\\x80\" is not valid UTF-8"},
      {"\xe2\x82", "the name \"\\xe2\\x82\" is not valid UTF-8"},
  };
  for (const auto& c : cases) EXPECT_EQ(fdi::name_problem(c.name), c.problem);
  const std::string p = fdi::name_problem(std::string(256, 'n'));
  EXPECT_NE(p.find("is 256 bytes, more than the limit of 255"), std::string::npos) << p;
  EXPECT_NE(p.find("...\""), std::string::npos) << p;  // shown shortened, on one line
}

TEST(NameRule, MessagesAreOneLineOfPrintableAscii) {
  for (const auto& s : corpus())
    for (char c : fdi::name_problem(s)) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << "name bytes: " << s;
}

}  // namespace

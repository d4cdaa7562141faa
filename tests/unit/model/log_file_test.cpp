// The one log reader (fdi/model/log_file.h) is strict where a lenient reader misread silently
// (issue 18): hexadecimal cells, quotes left open, NUL and other control bytes, names holding the
// separators of the CSV outputs. Each is an InputError naming the file, the line and the problem.
#include "fdi/model/log_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fdi/core/input_error.h"

namespace fdi {
namespace {

InputError log_error_of(const std::string& text) {
  try {
    parse_log(text, "log.csv");
  } catch (const InputError& e) {
    return e;
  }
  return InputError("", "", "no error");
}

TEST(LogFile, StrictCellsQuotesBytesAndNames) {
  struct Case {
    std::string text, key, problem;
  };
  const Case cases[] = {
      {"time,y\n0,0x10\n", "line 2, column \"y\"", "not a number: \"0x10\""},
      {"time,y\n0,1e\n", "line 2, column \"y\"", "not a number"},
      {"time,y\n0,\"1\n1,2\n", "line 2", "a quote (\") is not closed on its line"},
      {"time,\"y\n0,1\n", "line 1", "not closed"},
      {std::string("time,y\n0,1\0\n", 12), "line 2", "a control character (byte 0x00) at column 4"},
      {std::string("time,y\0a,y\0b\n0,1,2\n", 19), "line 1", "byte 0x00"},
      {"time,y\x01\n0,1\n", "line 1", "byte 0x01"},
      {"time,\"a,b\"\n0,1\n", "line 1", "the name of column 2 holds a comma or a quote"},
      {"time,\"a\"\"b\"\n0,1\n", "line 1", "holds a comma or a quote"},
      {"time," + std::string(256, 'n') + "\n0,1\n", "line 1", "longer than 255 bytes (CsvLimits::max_name_bytes)"},
  };
  for (const Case& c : cases) {
    const InputError e = log_error_of(c.text);
    EXPECT_EQ(e.file(), "log.csv") << c.text;
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(e.problem().find(c.problem), std::string::npos) << e.what();
  }
  // What stays valid: quoted numbers and names, tabs and spaces, nan/inf, CRLF, 255-byte names.
  const Log ok = parse_log("time,\t\"y 1\" ," + std::string(255, 'n') + "\r\n0,\"1.5\",nan\r\n0.1, -inf ,\t2e-3\r\n", "log.csv");
  ASSERT_EQ(ok.samples(), 2);
  EXPECT_EQ(ok.names[0], "y 1");
  EXPECT_EQ(ok.values(0, 0), 1.5);
  EXPECT_TRUE(std::isnan(ok.values(0, 1)));
  EXPECT_EQ(ok.values(1, 0), -INFINITY);
  EXPECT_EQ(ok.values(1, 1), 2e-3);
}

}  // namespace
}  // namespace fdi

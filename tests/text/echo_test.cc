// text/echo.h: what an error message shows of an input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "text/echo.h"

namespace kickbench::text {
namespace {

TEST(Echo, EscapesControlCharactersAndKeepsPrintableText) {
  EXPECT_EQ(Echo("LKneePitch"), "LKneePitch");
  EXPECT_EQ(Echo("a\nb\r\tc"), "a\\nb\\r\\tc");
  EXPECT_EQ(Echo(std::string("\x1b[31m\x07\x7f\0z", 9)), "\\x1b[31m\\x07\\x7f\\x00z");
  EXPECT_EQ(Echo("Kn\xc3\xa4ul"), "Kn\xc3\xa4ul");  // UTF-8 kept
  EXPECT_EQ(Quote("x y"), "'x y'");
  EXPECT_EQ(OneLine(std::string(100, 'a') + "\n"), std::string(100, 'a') + "\\n");  // never cut
}

TEST(Echo, CutsLongInputAndSaysHowLongItWas) {
  const std::string megabyte(1000000, '9');
  EXPECT_EQ(Echo(megabyte), std::string(kEchoMaxBytes, '9') + "... (1000000 bytes)");
  EXPECT_EQ(Echo(std::string(kEchoMaxBytes, 'a')), std::string(kEchoMaxBytes, 'a'));  // at the limit: whole
  // A cut never splits a UTF-8 character: 59 ASCII bytes then a two-byte character.
  const std::string split = std::string(kEchoMaxBytes - 1, 'a') + "\xc3\xa4" + "tail";
  EXPECT_EQ(Echo(split), std::string(kEchoMaxBytes - 1, 'a') + "... (" + std::to_string(split.size()) + " bytes)");
}

TEST(Number, ShortestTextThatReadsBackExactly) {
  EXPECT_EQ(Number(1e300), "1e+300");
  EXPECT_EQ(Number(0.1), "0.1");
  EXPECT_EQ(Number(-2.5), "-2.5");
  EXPECT_EQ(Number(3), "3");
  EXPECT_EQ(Number(std::numeric_limits<double>::max()), "1.7976931348623157e+308");
  EXPECT_EQ(Number(std::nan("")), "nan");
  EXPECT_EQ(Number(-std::numeric_limits<double>::infinity()), "-inf");
  for (const double x : {0.1, 1.0 / 3.0, 6.02214076e23, -1e-300}) EXPECT_EQ(std::stod(Number(x)), x);
}

}  // namespace
}  // namespace kickbench::text

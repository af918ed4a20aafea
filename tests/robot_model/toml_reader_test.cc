// Tests of the checked TOML reader (robot_model/toml_reader.h): the parts the robot sidecar,
// the PT2 tables and the key-frame kick use beyond the suites' (tests/apps and
// tests/kickstack/keyframe_kick_test.cc cover those).
#include "robot_model/toml_reader.h"

#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace kickbench::robot_model {
namespace {

// The message `read` throws on table [t] of `text` ("no error" if none).
template <typename Read>
std::string ErrorOf(const std::string& text, Read read) {
  const toml::table root = ParseTomlText(text, "in.toml");
  try {
    read(TomlTableReader("in.toml", root).Table("t"));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(TomlTableReader, PositiveNumberRejectsZeroNegativeAndNonFinite) {
  const auto positive = [](const TomlTableReader& t) { t.PositiveNumber("x"); };
  EXPECT_EQ(ErrorOf("[t]\nx = 2\n", positive), "no error");
  EXPECT_EQ(ErrorOf("[t]\nx = 0.0\n", positive),
            "in.toml:2: key 't.x': expected a number > 0, got floating-point 0.0");
  EXPECT_EQ(ErrorOf("[t]\nx = -3\n", positive), "in.toml:2: key 't.x': expected a number > 0, got integer -3");
  EXPECT_EQ(ErrorOf("[t]\nx = nan\n", positive),
            "in.toml:2: key 't.x': expected a finite number, got floating-point nan");
}

TEST(TomlTableReader, OpenRangeReadsAsALowerBound) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ErrorOf("[t]\nx = -0.5\n", [&](const TomlTableReader& t) { t.NumberInRange("x", 0, inf); }),
            "in.toml:2: key 't.x': expected a number >= 0, got floating-point -0.5");
  EXPECT_EQ(ErrorOf("[t]\nx = 2.5\n", [](const TomlTableReader& t) { t.NumberInRange("x", 0, 1); }),
            "in.toml:2: key 't.x': expected a number in [0, 1], got floating-point 2.5");
}

TEST(TomlTableReader, IntegersMustBeExactAsDoubles) {
  const auto number = [](const TomlTableReader& t) { t.Number("x"); };
  EXPECT_EQ(ErrorOf("[t]\nx = 9007199254740992\n", number), "no error");  // 2^53
  EXPECT_EQ(ErrorOf("[t]\nx = -9007199254740993\n", number),
            "in.toml:2: key 't.x': expected a number (an integer within +-2^53), got integer -9007199254740993");
  EXPECT_EQ(ErrorOf("[t]\nv = [1, 9223372036854775807]\n", [](const TomlTableReader& t) { t.Numbers("v", 2); }),
            "in.toml:2: key 't.v': expected an array of 2 numbers, got an array [ 1, 9223372036854775807 ]");
}

TEST(TomlTableReader, TablesMustNotBeEmpty) {
  const auto tables = [](const TomlTableReader& t) { t.Tables("a"); };
  EXPECT_EQ(ErrorOf("[t]\na = [{ x = 1 }]\n", tables), "no error");
  EXPECT_EQ(ErrorOf("[t]\na = []\n", tables),
            "in.toml:2: key 't.a': expected an array of tables ([[t.a]]), got an array []");
}

TEST(TomlTableReader, RejectUnknownCountsTheKeysRead) {
  const std::string text = "[t]\na = 1\nb = 2\nc = 3\n";
  EXPECT_EQ(ErrorOf(text,
                    [](const TomlTableReader& t) {
                      t.Number("a");
                      t.Number("b");
                      t.RejectUnknown();
                    }),
            "in.toml:4: unknown key 't.c' (expected one of a, b)");
  EXPECT_EQ(ErrorOf(text,
                    [](const TomlTableReader& t) {
                      t.Has("b");  // not a read
                      t.Number("a");
                      t.RejectUnknown({"c"});
                    }),
            "in.toml:3: unknown key 't.b' (expected one of a, c)");
  EXPECT_EQ(ErrorOf(text,
                    [](const TomlTableReader& t) {
                      t.Number("a");
                      t.Number("b");
                      t.RejectUnknown({"c"});
                    }),
            "no error");
}

TEST(TomlTableReader, FailWithItsOwnGot) {
  EXPECT_EQ(ErrorOf("[t]\nx = 'a'\n", [](const TomlTableReader& t) { t.Fail("x", "b", "a with c"); }),
            "in.toml:2: key 't.x': expected b, got a with c");
}

TEST(TomlTableReader, ArraysAreShownOnOneLine) {
  // toml++ prints this array over several lines.
  EXPECT_EQ(ErrorOf("[t]\nv = [nan, 0.0, 'a b']\n", [](const TomlTableReader& t) { t.Numbers("v", 3); }),
            "in.toml:2: key 't.v': expected an array of 3 numbers, got an array [ nan, 0.0, 'a b' ]");
}

}  // namespace
}  // namespace kickbench::robot_model

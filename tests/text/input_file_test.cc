// text/input_file.h: a regular file (or a link to one) is read whole; a directory, a device or
// a pipe is refused in one line before anything is read (a device such as /dev/zero would
// never end); an absent file gives the reader's own message.
#include "text/input_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace kickbench::text {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ErrorOf(const std::string& path) {
  try {
    ReadInputFile(path, "suite " + path, "suite " + path + ": cannot open file");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(InputFile, ReadsARegularFileAndALinkToOne) {
  const fs::path dir = fs::temp_directory_path() / ("kickbench_input_file_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "a.toml", std::ios::binary) << std::string("x = 1\n\0tail", 11);
  fs::create_symlink(dir / "a.toml", dir / "link.toml");
  EXPECT_EQ(ReadInputFile((dir / "a.toml").string(), "l", "c"), std::string("x = 1\n\0tail", 11));
  EXPECT_EQ(ReadInputFile((dir / "link.toml").string(), "l", "c"), std::string("x = 1\n\0tail", 11));
  EXPECT_EQ(ErrorOf(dir.string()), "suite " + dir.string() + ": expected a regular file, got a directory");
  fs::remove_all(dir);
}

TEST(InputFile, RefusesDevicesAndGivesTheReadersMessageForAnAbsentFile) {
  EXPECT_EQ(ErrorOf("/dev/zero"), "suite /dev/zero: expected a regular file, got a device, socket or pipe");
  const fs::path fifo = fs::temp_directory_path() / ("kickbench_fifo_" + std::to_string(::getpid()));
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(ErrorOf(fifo.string()), HasSubstr("got a device, socket or pipe"));  // never opened: no hang
  fs::remove(fifo);
  EXPECT_EQ(ErrorOf("/nonexistent/x.toml"), "suite /nonexistent/x.toml: cannot open file");
}

}  // namespace
}  // namespace kickbench::text

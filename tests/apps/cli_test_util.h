// Running the built `kickbench` binary from a test: a fixture with a private temporary
// directory, files written into it, and the exit status, stdout and stderr of a run.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace kickbench::apps::testing {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// KICKBENCH_BINARY in the environment overrides the built-in path (e.g. another build).
inline std::string Binary() {
  const char* env = std::getenv("KICKBENCH_BINARY");
  return env != nullptr && *env != '\0' ? env : KICKBENCH_BINARY;
}

inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(Binary())) << "kickbench binary not found at " << Binary();
    dir_ = std::filesystem::temp_directory_path() /
           ("kickbench_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes `text` to a file in the test's directory; returns its path.
  std::string Write(const std::string& name, const std::string& text) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  RunResult Run(const std::string& args) {
    const std::filesystem::path out = dir_ / "stdout.txt";
    const std::filesystem::path err = dir_ / "stderr.txt";
    const std::string command =
        "'" + Binary() + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
    const int status = std::system(command.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadAll(out);
    r.err = ReadAll(err);
    return r;
  }

  // Expects exit status 2 and exactly one line on stderr containing every fragment.
  void ExpectInputError(const std::string& args, const std::vector<std::string>& fragments) {
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out << r.err;
    ASSERT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    for (const auto& f : fragments) EXPECT_THAT(r.err, ::testing::HasSubstr(f)) << args;
  }

  std::filesystem::path dir_;
};

}  // namespace kickbench::apps::testing

// Running the built `kickbench` binary from a test: a fixture with a private temporary
// directory, files written into it, and the exit status, stdout and stderr of a run.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

// Starts the program argv[0] (a path) with `argv`, stdin and stdout on /dev/null and stderr into
// `err` (empty: /dev/null); returns its pid, or 0 if it could not be started.
inline pid_t SpawnProcess(std::vector<std::string> argv, const std::filesystem::path& err = {}) {
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.empty() ? "/dev/null" : err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return spawned == 0 ? pid : 0;
}

inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every regular file under `dir` (none if it does not exist) by path relative to it, with its
// bytes; with `without_context`, each summary.json without its context block (date, host, code
// version): what a rerun or a resumed run reproduces byte for byte.
inline std::map<std::string, std::string> FilesUnder(const std::filesystem::path& dir, bool without_context) {
  std::map<std::string, std::string> files;
  if (!std::filesystem::exists(dir)) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::string bytes = ReadAll(e.path());
    if (without_context && e.path().filename() == "summary.json") {
      nlohmann::json j = nlohmann::json::parse(bytes);
      j.erase("context");
      bytes = j.dump();
    }
    files[std::filesystem::relative(e.path(), dir).string()] = bytes;
  }
  return files;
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

  // Starts the binary with `args` (stderr discarded) and kills it (SIGKILL: no cleanup) once
  // `marker` exists (or after 120 s); true if it was killed, false if it ended by itself.
  bool RunKilledWhen(const std::vector<std::string>& args, const std::filesystem::path& marker) {
    std::vector<std::string> all = {Binary()};
    all.insert(all.end(), args.begin(), args.end());
    const pid_t pid = SpawnProcess(all);
    if (pid == 0) return false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!std::filesystem::exists(marker) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFSIGNALED(status);
  }

  std::filesystem::path dir_;
};

}  // namespace kickbench::apps::testing

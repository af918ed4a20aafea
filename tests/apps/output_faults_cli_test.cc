// Output faults of `kickbench run` (issue 20): an output directory that cannot be made, a full
// disk (a file-size limit, RLIMIT_FSIZE, in the child: its writes fail as on a full disk) and a
// SIGKILL at many points of a run. Each time: a one-line error (or no output at all for the
// kill), the previous complete results in --out untouched byte for byte, and the staged run
// resumable to the files an uninterrupted run writes.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunResult;

// Two suites writing into the same --out: `before` (one condition) is the previous complete
// result, `after` (two conditions, one kick each) the run that fails.
const char* kBefore = R"([suite]
name = "before"
trials = 1
seed = 3
[[conditions]]
name = "old"
kick = "keyframe"
leg = "right"
)";
const char* kAfter = R"([suite]
name = "after"
trials = 1
seed = 4
[[conditions]]
name = "a"
kick = "keyframe"
leg = "left"
[[conditions]]
name = "b"
kick = "keyframe"
leg = "right"
)";

// Every file under `dir` with its bytes, as they are.
std::map<std::string, std::string> Snapshot(const fs::path& dir) { return testing::FilesUnder(dir, false); }
// The same with each summary.json's context block (date, host) left out: what a resumed run
// must reproduce byte for byte.
std::map<std::string, std::string> Reproducible(const fs::path& dir) { return testing::FilesUnder(dir, true); }

// The files of `a` and `b` that differ or exist in one only ("" when equal): names, not bytes
// (the figures are PNGs).
std::string Differences(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  std::string d;
  for (const auto& [name, bytes] : a) {
    if (!b.count(name)) d += " only-left:" + name;
    else if (b.at(name) != bytes) d += " differs:" + name;
  }
  for (const auto& [name, bytes] : b) {
    if (!a.count(name)) d += " only-right:" + name;
  }
  return d;
}

// The error of a run that failed after some conditions: the progress lines of the finished
// conditions, then exactly one line "kickbench: ..." (the last).
void ExpectOneErrorLineLast(const std::string& err) {
  ASSERT_FALSE(err.empty());
  ASSERT_EQ(err.back(), '\n') << err;
  const size_t last = err.rfind('\n', err.size() - 2);
  const std::string line = err.substr(last == std::string::npos ? 0 : last + 1);
  EXPECT_EQ(line.rfind("kickbench: ", 0), 0u) << err;
  EXPECT_EQ(err.find("kickbench: "), last == std::string::npos ? 0 : last + 1) << "more than one error line: " << err;
}

class OutputFaults : public testing::CliTest {
 protected:
  // Starts the binary with `args` under a file-size limit of `bytes` and waits for it.
  RunResult RunWithFileSizeLimit(const std::vector<std::string>& args, rlim_t bytes) {
    std::vector<std::string> all = {testing::Binary()};
    all.insert(all.end(), args.begin(), args.end());
    rlimit saved{};
    ::getrlimit(RLIMIT_FSIZE, &saved);
    rlimit limited = saved;
    limited.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limited);  // inherited by the child; this process writes nothing meanwhile
    const pid_t pid = testing::SpawnProcess(all, dir_ / "limited.err");
    ::setrlimit(RLIMIT_FSIZE, &saved);
    RunResult r;
    int status = 0;
    if (pid != 0 && ::waitpid(pid, &status, 0) == pid) r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = ReadAll(dir_ / "limited.err");
    return r;
  }

  // Runs `suite` into `out` to the end.
  void RunToEnd(const std::string& suite, const fs::path& out) {
    const RunResult r = Run("run '" + suite + "' --threads 2 --out '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
};

TEST_F(OutputFaults, AnOutputDirectoryThatCannotBeMadeIsAOneLineError) {
  const std::string suite = Write("after.toml", kAfter);
  const std::string file = Write("plain_file", "x");
  ExpectInputError("run " + suite + " --out " + file + "/results", {"plain_file"});
  // /proc takes no new directories, not even from root.
  ExpectInputError("run " + suite + " --out /proc/kickbench_results", {"/proc/kickbench_results"});
  ExpectInputError("kick --trials 1 --out " + file + "/kick", {"plain_file"});
  EXPECT_EQ(ReadAll(file), "x");
}

TEST_F(OutputFaults, AFullDiskIsAOneLineErrorAndTheRunResumes) {
  const fs::path out = dir_ / "out";
  RunToEnd(Write("before.toml", kBefore), out);
  const std::map<std::string, std::string> before = Snapshot(out);
  ASSERT_TRUE(before.count("trials.csv"));
  const std::string after = Write("after.toml", kAfter);
  RunToEnd(after, dir_ / "whole");
  const std::map<std::string, std::string> uninterrupted = Reproducible(dir_ / "whole");

  // 1500 bytes: the manifest fits, a condition's summary.json does not.
  const RunResult full = RunWithFileSizeLimit({"run", after, "--threads", "2", "--out", out.string()}, 1500);
  EXPECT_EQ(full.exit_code, 2) << full.err;
  ExpectOneErrorLineLast(full.err);
  EXPECT_THAT(full.err, HasSubstr("cannot write"));
  EXPECT_THAT(full.err, ::testing::AnyOf(HasSubstr("(File too large)"), HasSubstr("is the disk full?")));
  EXPECT_EQ(Differences(Snapshot(out), before), "") << "the previous results changed";
  const fs::path staging = dir_ / ".out.partial";
  ASSERT_TRUE(fs::exists(staging / "manifest.json"));
  for (const auto& e : fs::recursive_directory_iterator(staging)) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "a half-written temporary: " << e.path();
  }

  // With space again the staged run resumes to what an uninterrupted run writes.
  RunToEnd(after, out);
  EXPECT_EQ(Differences(Reproducible(out), uninterrupted), "");
  EXPECT_FALSE(fs::exists(staging));
}

TEST_F(OutputFaults, AKillAtAnyPointLeavesThePreviousResultsOrTheNewOnes) {
  const fs::path out = dir_ / "out";
  const std::string before_suite = Write("before.toml", kBefore);
  RunToEnd(before_suite, out);
  const std::map<std::string, std::string> before = Snapshot(out);
  const std::string after = Write("after.toml", kAfter);
  const auto t0 = std::chrono::steady_clock::now();
  RunToEnd(after, dir_ / "whole");
  const double whole_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::map<std::string, std::string> uninterrupted = Reproducible(dir_ / "whole");

  fs::copy(out, dir_ / "before_copy", fs::copy_options::recursive);

  // Kills at 8 points spread over an uninterrupted run's time (from just after the start to
  // just before its end), each from the previous results, then a resume to the end.
  constexpr int kKills = 8;
  int killed = 0, staged = 0;
  for (int k = 0; k < kKills; ++k) {
    fs::remove_all(out);
    fs::remove_all(dir_ / ".out.partial");
    fs::copy(dir_ / "before_copy", out, fs::copy_options::recursive);
    ASSERT_EQ(Differences(Snapshot(out), before), "");
    const auto delay = std::chrono::duration<double>(whole_s * (0.02 + 0.125 * k));
    const pid_t pid = testing::SpawnProcess({testing::Binary(), "run", after, "--threads", "2", "--out", out.string()});
    ASSERT_NE(pid, 0);
    std::this_thread::sleep_for(delay);
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    killed += WIFSIGNALED(status) ? 1 : 0;
    if (Reproducible(out) != uninterrupted) {
      EXPECT_EQ(Differences(Snapshot(out), before), "") << "kill " << k << ": results neither old nor new";
    }
    staged += fs::exists(dir_ / ".out.partial") ? 1 : 0;
    RunToEnd(after, out);
    EXPECT_EQ(Differences(Reproducible(out), uninterrupted), "") << "kill " << k;
    EXPECT_FALSE(fs::exists(dir_ / ".out.partial")) << "kill " << k;
    EXPECT_FALSE(fs::exists(dir_ / ".out.previous")) << "kill " << k;
  }
  std::printf("output faults: %d of %d runs killed (%d left a staged run) over %.1f s\n", killed, kKills, staged,
              whole_s);
  EXPECT_GE(killed, kKills / 2) << "too few runs were interrupted to test anything";
}

}  // namespace
}  // namespace kickbench::apps

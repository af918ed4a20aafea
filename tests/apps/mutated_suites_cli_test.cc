// 1000 mutated suites through the real binary (issue 20's acceptance): every suite the binary
// refuses gets exit status 2 and exactly one line on stderr, every one it accepts exit 0 and
// nothing on stderr, and no run leaves anything in --out (`run --dry-run`, four processes at a
// time). The mutations are deterministic (a fixed seed): byte and line edits of the project's
// own suites (deletions, insertions of TOML punctuation, control characters and absurd values,
// duplicated, swapped and dropped lines, truncation), and no message carries a control
// character (a terminal would act on it).
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <deque>
#include <map>
#include <random>
#include <sstream>

#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;
using testing::ReadAll;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// One to three random edits of `text`.
std::string Mutate(std::string text, std::mt19937_64& rng) {
  static const std::array<std::string, 28> kTokens = {
      "=", "[", "]", "[[", "]]", "{", "}", "\"", "'", "\"\"\"", ",", ".", "#", "\n", std::string(1, '\0'),
      "\x1b[31m", "1e308", "-1", "nan", "inf", "0", "99999999999999999999", "true", "\"\xff\xfe\"",
      "\"\"\"two\nlines\"\"\"", "'''\n\x1b[2J'''", "\"tab\\there\\u001b\"", "[\"\"\"x\ny\"\"\"]"};
  const auto pick = [&](size_t n) { return static_cast<size_t>(rng() % std::max<size_t>(n, 1)); };
  const int edits = 1 + static_cast<int>(rng() % 3);
  for (int e = 0; e < edits; ++e) {
    std::vector<std::string> lines = Lines(text);
    switch (rng() % 8) {
      case 0:  // delete a few bytes
        if (!text.empty()) text.erase(pick(text.size()), 1 + pick(8));
        break;
      case 1:  // insert a token
        text.insert(pick(text.size() + 1), kTokens[pick(kTokens.size())]);
        break;
      case 2:  // replace a byte with a random one
        if (!text.empty()) text[pick(text.size())] = static_cast<char>(rng() % 256);
        break;
      case 3:  // duplicate a line
        if (!lines.empty()) {
          const size_t i = pick(lines.size());
          lines.insert(lines.begin() + static_cast<long>(pick(lines.size() + 1)), lines[i]);
          text = Join(lines);
        }
        break;
      case 4:  // drop a line
        if (!lines.empty()) {
          lines.erase(lines.begin() + static_cast<long>(pick(lines.size())));
          text = Join(lines);
        }
        break;
      case 5:  // swap two lines
        if (lines.size() > 1) {
          std::swap(lines[pick(lines.size())], lines[pick(lines.size())]);
          text = Join(lines);
        }
        break;
      case 6: {  // replace the value after an '=' with a token
        const size_t eq = text.find('=', pick(text.size()));
        if (eq != std::string::npos) {
          const size_t end = text.find('\n', eq);
          text.replace(eq + 1, (end == std::string::npos ? text.size() : end) - eq - 1,
                       " " + kTokens[pick(kTokens.size())]);
        }
        break;
      }
      default:  // truncate
        text.resize(pick(text.size() + 1));
        break;
    }
  }
  return text;
}

class MutatedSuites : public testing::CliTest {};

TEST_F(MutatedSuites, RefusedWithOneLineAndExit2AndNothingWritten) {
  std::vector<std::string> bases;
  for (const char* name : {"table3.toml", "table4.toml", "symmetry.toml", "variants.toml", "gate/gate_suite.toml"}) {
    bases.push_back(ReadAll(fs::path(KICKBENCH_SOURCE_DIR) / "experiments" / name));
    ASSERT_FALSE(bases.back().empty()) << name;
  }
  constexpr int kSuites = 1000;
  constexpr size_t kInFlight = 4;
  std::mt19937_64 rng(20);
  struct Job {
    int index;
    pid_t pid;
  };
  std::deque<Job> running;
  std::map<int, int> statuses;  // exit status -> count
  int refused = 0;
  const auto finish = [&](const Job& job) {
    int status = 0;
    ASSERT_EQ(::waitpid(job.pid, &status, 0), job.pid);
    const std::string name = "m" + std::to_string(job.index);
    const std::string err = ReadAll(dir_ / (name + ".err"));
    ASSERT_TRUE(WIFEXITED(status)) << name << ": ended by signal " << WTERMSIG(status) << "\n" << err;
    const int code = WEXITSTATUS(status);
    ++statuses[code];
    EXPECT_TRUE(code == 0 || code == 2) << name << ": exit " << code << ": " << err;
    if (code == 2) {
      ++refused;
      EXPECT_EQ(err.rfind("kickbench: ", 0), 0u) << name << ": " << err;
      EXPECT_EQ(err.find('\n'), err.size() - 1) << name << ": not exactly one line: " << err;
      const auto control = std::find_if(err.begin(), err.end() - 1, [](char c) {
        return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
      });
      EXPECT_TRUE(control == err.end() - 1) << name << ": a control character in the message: " << err;
    } else {
      EXPECT_EQ(err, "") << name;
    }
    EXPECT_FALSE(fs::exists(dir_ / (name + "_out"))) << name;
    EXPECT_FALSE(fs::exists(dir_ / ("." + name + "_out.partial"))) << name;
    fs::remove(dir_ / (name + ".toml"));
    fs::remove(dir_ / (name + ".err"));
  };
  for (int i = 0; i < kSuites; ++i) {
    const std::string name = "m" + std::to_string(i);
    const std::string suite = Write(name + ".toml", Mutate(bases[i % bases.size()], rng));
    const pid_t pid = testing::SpawnProcess(
        {testing::Binary(), "run", suite, "--dry-run", "--out", (dir_ / (name + "_out")).string()},
        dir_ / (name + ".err"));
    ASSERT_NE(pid, 0) << "could not start " << testing::Binary();
    running.push_back({i, pid});
    if (running.size() >= kInFlight) {
      finish(running.front());
      running.pop_front();
    }
  }
  while (!running.empty()) {
    finish(running.front());
    running.pop_front();
  }
  std::printf("mutated suites: %d of %d refused (exit 2), %d accepted\n", refused, kSuites, statuses[0]);
  // The mutations are meant to break most suites; a run that refuses (almost) none of them
  // means the check above saw nothing.
  EXPECT_GT(refused, kSuites / 2);
}

}  // namespace
}  // namespace kickbench::apps

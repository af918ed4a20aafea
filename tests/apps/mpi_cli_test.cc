// `--mpi` (engine/mpi/mpi_executor.h, docs/mpi.md) with the real mpirun: a small suite and a
// gate run under `mpirun -np 2 --oversubscribe` write files byte-identical to single-process
// runs with 1 and 2 threads; a rank killed with SIGKILL mid-run ends the job within a minute
// with one line from kickbench, and a rerun with another rank count resumes to byte-identical
// files; a rank that falls silent (SIGSTOP) ends the job after the timeout; bad input is one
// line and exit 2, whatever the rank count. Skipped when the build has no MPI.
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

extern char** environ;

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunResult;

// Two conditions of four short kicks (key-frame kicks, one each side).
const char* kSuite = R"([suite]
name = "mpi_small"
trials = 4
seed = 11

[[conditions]]
name = "first"
kick = "keyframe"
leg = "left"

[[conditions]]
name = "second"
kick = "keyframe"
leg = "right"
)";

// Every file of a results directory with its bytes, summary.json without its context block.
std::map<std::string, std::string> Files(const fs::path& dir) { return testing::FilesUnder(dir, true); }

class MpiCliTest : public testing::CliTest {
 protected:
  void SetUp() override {
    if (!KICKBENCH_HAVE_MPI) GTEST_SKIP() << "this build has no MPI";
    testing::CliTest::SetUp();
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);  // tests and CI run as root
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    suite_ = Write("mpi_small.toml", kSuite);
  }

  // mpirun's own options: quiet (its notes would add lines), any number of ranks on this
  // machine's cores, no binding (a rank's threads may use every core). Under `make sanitize`,
  // KICKBENCH_MPI_RANK_ASAN_OPTIONS gives the ranks their own AddressSanitizer options (the slow
  // unwinder, so that Open MPI's own leaks reach the suppression file: docs/testing.md).
  std::vector<std::string> Mpirun(int ranks) const {
    std::vector<std::string> m = {KICKBENCH_MPIEXEC, "-q", "-np", std::to_string(ranks), "--oversubscribe", "--bind-to", "none"};
    if (const char* asan = std::getenv("KICKBENCH_MPI_RANK_ASAN_OPTIONS")) {
      m.insert(m.end(), {"-x", std::string("ASAN_OPTIONS=") + asan});
    }
    m.push_back(testing::Binary());
    return m;
  }

  RunResult RunMpi(int ranks, const std::string& args) {
    std::string command;
    for (const std::string& a : Mpirun(ranks)) command += "'" + a + "' ";
    const fs::path out = dir_ / "mpi_stdout.txt", err = dir_ / "mpi_stderr.txt";
    command += args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
    const int status = std::system(command.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadAll(out);
    r.err = ReadAll(err);
    return r;
  }

  // Starts `mpirun ... kickbench ARGS` with stderr into `err`; returns mpirun's pid.
  pid_t Spawn(int ranks, const std::vector<std::string>& args, const fs::path& err) {
    std::vector<std::string> all = Mpirun(ranks);
    all.insert(all.end(), args.begin(), args.end());
    const pid_t pid = testing::SpawnProcess(all, err);
    EXPECT_NE(pid, 0);
    return pid;
  }

  // The pid of MPI rank `rank` among mpirun `parent`'s children (0 if none).
  static pid_t RankPid(pid_t parent, int rank) {
    const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
    for (const auto& e : fs::directory_iterator("/proc")) {
      const std::string name = e.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      const std::string stat = ReadAll(e.path() / "stat");
      const size_t close = stat.rfind(')');
      if (close == std::string::npos) continue;
      int ppid = 0;
      char state = 0;
      if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) != 2 || ppid != parent) continue;
      std::string env = ReadAll(e.path() / "environ");
      std::replace(env.begin(), env.end(), '\0', '\n');
      if (("\n" + env).find("\n" + wanted + "\n") != std::string::npos) return std::stoi(name);
    }
    return 0;
  }

  // Waits until `marker` exists (at most two minutes).
  static bool WaitFor(const fs::path& marker) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!fs::exists(marker)) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }

  std::string suite_;
};

TEST_F(MpiCliTest, TwoRanksWriteTheFilesOfOneProcess) {
  const fs::path one = dir_ / "threads1", two = dir_ / "threads2", mpi = dir_ / "mpi";
  const RunResult a = Run("run '" + suite_ + "' --threads 1 --out '" + one.string() + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const RunResult b = Run("run '" + suite_ + "' --threads 2 --out '" + two.string() + "'");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const RunResult m = RunMpi(2, "run '" + suite_ + "' --mpi --threads 1 --out '" + mpi.string() + "'");
  ASSERT_EQ(m.exit_code, 0) << m.err;

  const std::string trials = ReadAll(one / "trials.csv");
  EXPECT_EQ(std::count(trials.begin(), trials.end(), '\n'), 9) << trials;  // header + 2 x 4 kicks
  EXPECT_EQ(trials, ReadAll(two / "trials.csv"));
  EXPECT_EQ(trials, ReadAll(mpi / "trials.csv"));
  // Every file, not just trials.csv: the same names, the same bytes (summary.json but for its
  // context block); nothing else written by the other rank.
  EXPECT_EQ(Files(one), Files(mpi));
  // Rank 0's lines only: each condition's note once, as a single process prints it.
  EXPECT_EQ(std::count(m.err.begin(), m.err.end(), '\n'), std::count(a.err.begin(), a.err.end(), '\n')) << m.err;
  EXPECT_THAT(m.out, HasSubstr("wrote " + mpi.string()));
  // The context says how it ran: 2 ranks of 1 thread; a single process names no ranks.
  const nlohmann::json context = nlohmann::json::parse(ReadAll(mpi / "summary.json"))["context"];
  EXPECT_EQ(context["mpi_ranks"], 2);
  EXPECT_EQ(context["threads"], 1);
  EXPECT_FALSE(nlohmann::json::parse(ReadAll(one / "summary.json"))["context"].contains("mpi_ranks"));
}

TEST_F(MpiCliTest, GateUnderMpiDecidesAsOneProcess) {
  Write("gate_suite.toml", "[suite]\nname = \"g\"\ntrials = 4\nseed = 3\n[[conditions]]\n"
                           "name = \"kf\"\nkick = \"keyframe\"\nleg = \"left\"\n");
  const std::string gate = Write("gate.toml", "[gate]\nsuite = \"gate_suite.toml\"\nstages = [4, 6]\n");
  const fs::path single = dir_ / "base1", mpi = dir_ / "base_mpi";
  ASSERT_EQ(Run("gate --gate '" + gate + "' --update-baseline --threads 2 --baseline '" + single.string() + "'")
                .exit_code, 0);
  const RunResult u = RunMpi(2, "gate --mpi --gate '" + gate + "' --update-baseline --threads 1 --baseline '" +
                                    mpi.string() + "'");
  ASSERT_EQ(u.exit_code, 0) << u.err;
  EXPECT_EQ(ReadAll(single / "kf" / "trials.csv"), ReadAll(mpi / "kf" / "trials.csv"));

  // The candidate, a longer settle phase, against the single process's baseline.
  const std::string candidate = " --engine settle_duration_s=0.8 --baseline '" + single.string() + "' --json";
  const RunResult g1 = Run("gate --gate '" + gate + "' --threads 2 --out '" + (dir_ / "g1").string() + "'" + candidate);
  const RunResult g2 = RunMpi(3, "gate --mpi --gate '" + gate + "' --threads 1 --out '" + (dir_ / "g2").string() +
                                     "'" + candidate);
  EXPECT_EQ(g2.exit_code, g1.exit_code) << g2.err;
  ASSERT_FALSE(g1.out.empty()) << g1.err;
  nlohmann::json j1 = nlohmann::json::parse(g1.out), j2 = nlohmann::json::parse(g2.out);
  EXPECT_EQ(j1["conditions"], j2["conditions"]);
  EXPECT_EQ(j1["verdict"], j2["verdict"]);
}

// The other commands that run kicks: `kick`, `synth kicks` and `replay kicks` under two ranks
// write what one process writes (the discrepancy workflow's kicks: tests/engine/discrepancy_test.cc
// checks that a remote rank rebuilds each of them).
TEST_F(MpiCliTest, KickSynthAndReplayUnderMpiWriteTheBytesOfOneProcess) {
  const std::string suite = Write("three.toml", "[suite]\nname = \"three\"\ntrials = 3\nseed = 5\n[[conditions]]\n"
                                                "name = \"kf\"\nkick = \"keyframe\"\nleg = \"right\"\n");
  const std::string effects = Write("carpet.toml", "[effects.rolling_deceleration]\ndeceleration_m_s2 = 0.6\n");
  const fs::path k1 = dir_ / "kick1", k2 = dir_ / "kick_mpi";
  const std::string kick = "kick --kick keyframe --trials 3 --seed 4 --effects '" + effects + "'";
  ASSERT_EQ(Run(kick + " --threads 2 --out '" + k1.string() + "'").exit_code, 0);
  const RunResult mk = RunMpi(2, kick + " --mpi --threads 1 --out '" + k2.string() + "'");
  ASSERT_EQ(mk.exit_code, 0) << mk.err;
  EXPECT_EQ(ReadAll(k1 / "trials.csv"), ReadAll(k2 / "trials.csv"));
  EXPECT_EQ(Files(k1), Files(k2));

  const fs::path s1 = dir_ / "synth1.csv", s2 = dir_ / "synth_mpi.csv";
  const std::string synth = "synth kicks --suite '" + suite + "' --seed 9 --effects '" + effects + "'";
  ASSERT_EQ(Run(synth + " --threads 2 --out '" + s1.string() + "'").exit_code, 0);
  const RunResult ms = RunMpi(2, synth + " --mpi --threads 1 --out '" + s2.string() + "'");
  ASSERT_EQ(ms.exit_code, 0) << ms.err;
  const std::string data = ReadAll(s1);
  EXPECT_EQ(data, ReadAll(s2));
  EXPECT_EQ(std::count(data.begin(), data.end(), '\n'), 4) << data;  // a header and 3 kicks

  const fs::path r1 = dir_ / "replay1", r2 = dir_ / "replay_mpi";
  const std::string replay = "replay kicks '" + s1.string() + "' --suite '" + suite + "'";
  ASSERT_EQ(Run(replay + " --threads 2 --out '" + r1.string() + "'").exit_code, 0);
  const RunResult mr = RunMpi(2, replay + " --mpi --threads 1 --out '" + r2.string() + "'");
  ASSERT_EQ(mr.exit_code, 0) << mr.err;
  EXPECT_EQ(ReadAll(r1 / "replay.csv"), ReadAll(r2 / "replay.csv"));
  EXPECT_FALSE(ReadAll(r1 / "replay.csv").empty());
}

// A motor study's files with what changes from run to run taken out: the context block (the
// CSVs' '# ' lines, the JSON's "context": date, threads, mpi_ranks), the wall times (in JSON:
// "timing_s" and every "*time_s" key) and the output directory's name.
void DropTimes(nlohmann::json* j) {
  if (!j->is_object() && !j->is_array()) return;
  if (j->is_object()) {
    for (auto it = j->begin(); it != j->end();) {
      const std::string& key = it.key();
      const bool time = key == "timing_s" || key == "context" ||
                        (key.size() >= 6 && key.compare(key.size() - 6, 6, "time_s") == 0);
      it = time ? j->erase(it) : std::next(it);
    }
  }
  for (nlohmann::json& v : *j) DropTimes(&v);
}

std::map<std::string, std::string> StudyFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".png") continue;  // drawn from the CSVs compared here
    std::string text = ReadAll(e.path());
    for (size_t at; (at = text.find(dir.string())) != std::string::npos;) text.replace(at, dir.string().size(), "OUT");
    if (e.path().extension() == ".json") {
      nlohmann::json j = nlohmann::json::parse(text);
      DropTimes(&j);
      files[e.path().filename().string()] = j.dump(1);
      continue;
    }
    std::istringstream in(text);
    std::string kept;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("# ", 0) != 0) kept += line + "\n";
    }
    files[e.path().filename().string()] = kept;
  }
  return files;
}

// The motor studies share their simulations among the ranks (RunEverywhere): the same files
// as one process; bad input is one line from rank 0.
TEST_F(MpiCliTest, MotorStudiesUnderMpiWriteTheFilesOfOneProcess) {
  const fs::path d1 = dir_ / "delay1", d2 = dir_ / "delay_mpi";
  const std::string delay = "motor delay --robots 2 --trials 5 --seed 3";
  ASSERT_EQ(Run(delay + " --out '" + d1.string() + "'").exit_code, 0);
  const RunResult md = RunMpi(2, delay + " --mpi --out '" + d2.string() + "'");
  ASSERT_EQ(md.exit_code, 0) << md.err;
  const auto delay_files = StudyFiles(d1);
  EXPECT_EQ(delay_files, StudyFiles(d2));
  ASSERT_TRUE(delay_files.count("delay_trials.csv"));
  EXPECT_GT(delay_files.at("delay_trials.csv").size(), 2000u);  // 2 robots x 11 motors x 5 trials
  EXPECT_EQ(nlohmann::json::parse(ReadAll(d2 / "delay_summary.json"))["context"]["mpi_ranks"], 2);

  const fs::path e1 = dir_ / "eval1", e2 = dir_ / "eval_mpi";
  const std::string evaluate = "motor evaluate --robots 1,2 --heights-deg 5 --schemes 1:3,2:2 --json";
  const RunResult a = Run(evaluate + " --out '" + e1.string() + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const RunResult me = RunMpi(3, evaluate + " --mpi --out '" + e2.string() + "'");
  ASSERT_EQ(me.exit_code, 0) << me.err;
  EXPECT_EQ(StudyFiles(e1), StudyFiles(e2));
  EXPECT_TRUE(fs::exists(e2 / "table2.md"));

  const RunResult bad = RunMpi(2, "motor delay --robots 0 --mpi --out '" + (dir_ / "bad").string() + "'");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

TEST_F(MpiCliTest, BadInputIsOneLineAndExitTwo) {
  const fs::path out = dir_ / "out";
  const std::string bad = Write("bad.toml", "[suite]\nname = \"x\"\ntrials = -3\nseed = 1\n");
  for (int ranks : {1, 2}) {
    const RunResult r = RunMpi(ranks, "run '" + bad + "' --mpi --out '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("key 'suite.trials'"));
    const RunResult t = RunMpi(ranks, "run '" + suite_ + "' --mpi --threads -1 --out '" + out.string() + "'");
    EXPECT_EQ(t.exit_code, 2) << t.err;
    EXPECT_EQ(std::count(t.err.begin(), t.err.end(), '\n'), 1) << t.err;
    EXPECT_THAT(t.err, HasSubstr("option --threads"));
  }
  EXPECT_FALSE(fs::exists(out));
  ::setenv("KICKBENCH_MPI_TIMEOUT_S", "soon", 1);
  const RunResult e = RunMpi(2, "run '" + suite_ + "' --mpi --out '" + out.string() + "'");
  ::unsetenv("KICKBENCH_MPI_TIMEOUT_S");
  EXPECT_EQ(e.exit_code, 2) << e.err;
  EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
  EXPECT_THAT(e.err, HasSubstr("KICKBENCH_MPI_TIMEOUT_S"));
}

TEST_F(MpiCliTest, AKilledRankEndsTheJobAndAnotherRankCountResumes) {
  const fs::path whole = dir_ / "whole", resumed = dir_ / "resumed", staging = dir_ / ".resumed.partial";
  ASSERT_EQ(Run("run '" + suite_ + "' --threads 2 --out '" + whole.string() + "'").exit_code, 0);

  const fs::path err = dir_ / "killed_stderr.txt";
  const pid_t mpirun = Spawn(2, {"run", suite_, "--mpi", "--threads", "1", "--out", resumed.string()}, err);
  ASSERT_TRUE(WaitFor(staging / "first" / ".complete"));
  const pid_t rank1 = RankPid(mpirun, 1);
  ASSERT_GT(rank1, 0) << "rank 1 not found among mpirun's children";
  ::kill(rank1, SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  int status = 0;
  ::waitpid(mpirun, &status, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("the job ended %.2f s after rank 1 was killed\n", seconds);
  EXPECT_LT(seconds, 60.0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string message = ReadAll(err);
  EXPECT_THAT(message, HasSubstr("kickbench: the MPI job was ended")) << message;
  EXPECT_FALSE(fs::exists(resumed)) << "an unfinished run must not look complete";
  ASSERT_TRUE(fs::exists(staging / "first" / "trials.csv"));

  // Three ranks now: the first condition is kept, the second run, the files the whole run's.
  const RunResult again = RunMpi(3, "run '" + suite_ + "' --mpi --threads 1 --out '" + resumed.string() + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(again.err, HasSubstr("first: done in an earlier run, kept"));
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(ReadAll(whole / "trials.csv"), ReadAll(resumed / "trials.csv"));
  EXPECT_EQ(Files(whole), Files(resumed));
}

TEST_F(MpiCliTest, ASilentRankEndsTheJobAfterTheTimeout) {
  const fs::path out = dir_ / "out";
  // 6 s: rank 0's keep-alive comes every 2 s, with room for a slow (sanitized) build.
  ::setenv("KICKBENCH_MPI_TIMEOUT_S", "6", 1);
  const fs::path err = dir_ / "silent_stderr.txt";
  const pid_t mpirun = Spawn(2, {"run", suite_, "--mpi", "--threads", "1", "--out", out.string()}, err);
  ::unsetenv("KICKBENCH_MPI_TIMEOUT_S");
  // Mid-run: rank 0 has staged its manifest, so every rank is past MPI_Init.
  ASSERT_TRUE(WaitFor(dir_ / ".out.partial" / "manifest.json"));
  const pid_t rank1 = RankPid(mpirun, 1);
  ASSERT_GT(rank1, 0);
  ::kill(rank1, SIGSTOP);  // alive, but silent: no keep-alive, no results
  const auto stopped = std::chrono::steady_clock::now();
  int status = 0;
  ::waitpid(mpirun, &status, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped).count();
  std::printf("the job ended %.2f s after rank 1 fell silent (timeout 6 s)\n", seconds);
  ::kill(rank1, SIGKILL);  // if mpirun left it
  EXPECT_LT(seconds, 60.0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string said = ReadAll(err);
  EXPECT_THAT(said, HasSubstr("kickbench: MPI rank 1 has sent nothing for 6 s")) << said;
  EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;  // why, once
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace kickbench::apps

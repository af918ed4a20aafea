// A run killed while it moves its results into place (engine/runner.h): between moving the
// previous results aside and renaming the staging directory, `out` does not exist; the next run
// puts the previous results back before it resumes, so they are never lost.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/runner.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DisplacedResults, PutBackOnlyWhereTheOutputIsMissing) {
  const fs::path dir = fs::temp_directory_path() / ("kickbench_displaced_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path out = dir / "results" / "suite";
  const fs::path previous = DisplacedResultsPath(out);
  EXPECT_EQ(previous, dir / "results" / ".suite.previous");
  EXPECT_EQ(DisplacedResultsPath(fs::path("suite")), fs::path(".suite.previous"));

  EXPECT_FALSE(RestoreDisplacedResults(out));  // nothing aside: nothing to do
  EXPECT_FALSE(fs::exists(out));

  // Killed between the two renames: the previous results aside, no output.
  fs::create_directories(previous / "a");
  std::ofstream(previous / "trials.csv") << "old trials\n";
  std::ofstream(previous / "a" / "summary.json") << "{}\n";
  EXPECT_TRUE(RestoreDisplacedResults(out));
  EXPECT_EQ(Read(out / "trials.csv"), "old trials\n");
  EXPECT_EQ(Read(out / "a" / "summary.json"), "{}\n");
  EXPECT_FALSE(fs::exists(previous));

  // Killed after the second rename: the new results in place, the old ones still aside; the new
  // ones stay (the next finished run removes what is aside).
  fs::create_directories(previous);
  std::ofstream(previous / "trials.csv") << "older\n";
  EXPECT_FALSE(RestoreDisplacedResults(out));
  EXPECT_EQ(Read(out / "trials.csv"), "old trials\n");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kickbench::engine

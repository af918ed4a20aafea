// `kickbench kick --kick kmc`, a suite's kick = "kmc" and `kickbench kmc export|check`
// (docs/kmc.md): a .kmc kick runs as a variant, its balance stated in summary.json; bad files
// exit 2 with one line and nothing written; the exported reference kick reads back.
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadAll;

const std::string kData = std::string(KICKBENCH_SOURCE_DIR) + "/tests/data/kmc/";

class KmcCliTest : public testing::CliTest {};

TEST_F(KmcCliTest, KmcKickRunsAsAVariantWithItsBalanceStated) {
  const fs::path out = dir_ / "kmc";
  const auto r = Run("kick --kick kmc --kick-file '" + kData + "every_feature.kmc' --leg left --trials 1 --threads 1 --out '" +
                     out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(ReadAll(out / "summary.json"));
  const nlohmann::json& c = s["conditions"][0];
  EXPECT_EQ(c["kick"], "kmc");
  EXPECT_EQ(c["variant"]["kmc"]["balance"], "file_pid");
  EXPECT_EQ(c["variant"]["kmc"]["clock"], "bhuman");
  EXPECT_THAT(c["variant"]["kmc"]["kick_file"].get<std::string>(), HasSubstr("every_feature.kmc"));
  EXPECT_THAT(ReadAll(out / "trials.csv"), HasSubstr("kmc_left,0,"));
}

TEST_F(KmcCliTest, BadKickFilesExitTwoWithOneLineAndWriteNothing) {
  const std::string bad = Write("bad.kmc", "footOrigin = {x = 0; y = 50;};\n");
  const std::string out = (dir_ / "out").string();
  ExpectInputError("kick --kick kmc --kick-file '" + bad + "' --trials 1 --out '" + out + "'",
                   {"bad.kmc:1: key 'footOrigin.z': expected a value (the key is missing)"});
  ExpectInputError("kick --kick kmc --trials 1 --out '" + out + "'", {"kick kmc expects a kick file (.kmc), got none"});
  ExpectInputError("kick --kick dmp --kick-file '" + kData + "every_feature.kmc' --trials 1 --out '" + out + "'",
                   {"a kick file is for kick kmc, got kick dmp"});
  ExpectInputError("kick --kick kmc --kick-file '" + kData + "every_feature.kmc' --kmc-balance pd --trials 1 --out '" +
                       out + "'",
                   {"option --kmc-balance: expected file_pid or preview, got 'pd'"});
  ExpectInputError("kmc check '" + bad + "'", {"bad.kmc:1: key 'footOrigin.z'"});
  const std::string suite = Write("suite.toml", "[suite]\nname = \"s\"\ntrials = 1\nseed = 1\n"
                                                "[[conditions]]\nname = \"a\"\nkick = \"kmc\"\nleg = \"left\"\n"
                                                "kick_file = \"bad.kmc\"\n");
  ExpectInputError("run '" + suite + "' --out '" + out + "'", {"bad.kmc:1: key 'footOrigin.z'"});
  const std::string nofile = Write("nofile.toml", "[suite]\nname = \"s\"\ntrials = 1\nseed = 1\n"
                                                  "[[conditions]]\nname = \"a\"\nkick = \"kmc\"\nleg = \"left\"\n");
  ExpectInputError("run '" + nofile + "' --out '" + out + "'", {"key 'conditions[0].kick_file'", "expected a .kmc file"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(KmcCliTest, ExportedReferenceKickIsARightFootFileWhenAsked) {
  const std::string file = (dir_ / "reference_kick.kmc").string();
  ASSERT_EQ(Run("kmc export --out '" + file + "' --leg right").exit_code, 0);
  const auto r = Run("kmc check '" + file + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kick_foot"], "right");
  EXPECT_GT(j["phases"].get<int>(), 200);
}

}  // namespace
}  // namespace kickbench::apps

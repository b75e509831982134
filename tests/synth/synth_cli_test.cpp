// The `motionsim synth` command: argument checks and its two outputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/test_data.h"

namespace motionsim {
namespace {

using testing::run_cli;
using testing::TempDir;

TEST(SynthCli, RejectsOutOfRangeArgumentsWithUsageExit) {
  TempDir dir;
  const std::string out = " --out '" + dir.path().string() + "'";
  for (const std::string args : {"--movements 0", "--movements 33", "--takes 0", "--takes 100", "--frames 9",
                                 "--frames 100001", "--fps 0", "--fps 1000.5", "--fps nan", "--fps -5",
                                 "--movements x"}) {
    const testing::CliResult result = run_cli("synth" + out + " " + args);
    EXPECT_EQ(result.exit_code, 1) << args;
    EXPECT_NE(result.err.find("motionsim: error:"), std::string::npos) << args << ": " << result.err;
  }
  EXPECT_EQ(run_cli("synth").exit_code, 1);  // --out is required
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // nothing written on a usage error
}

TEST(SynthCli, WritesTheSetAndSaysWhat) {
  TempDir dir;
  const testing::CliResult result =
      run_cli("synth --out '" + dir.path().string() + "' --movements 2 --takes 2 --frames 40 --fps 30 --seed 5");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("wrote 4 takes"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("Jog_02.bvh"), std::string::npos) << result.out;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "manifest.json"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "Walk_01.warp.json"));
}

TEST(SynthCli, JsonSummary) {
  TempDir dir;
  const testing::CliResult result =
      run_cli("synth --out '" + dir.path().string() + "' --movements 1 --takes 3 --frames 30 --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_EQ(summary["movements"], 1);
  EXPECT_EQ(summary["seed"], 1);
  ASSERT_EQ(summary["takes"].size(), 3u);
  EXPECT_EQ(summary["takes"][2]["movement"], "Walk");
  EXPECT_EQ(summary["takes"][2]["take"], 3);
}

}  // namespace
}  // namespace motionsim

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
  for (const std::string args :
       {"--movements 0", "--movements 33", "--takes 0", "--takes 10001", "--frames 9",
        "--frames 100001", "--fps 0", "--fps 1000.5", "--fps nan", "--fps -5", "--movements x"}) {
    const testing::CliResult result = run_cli("synth" + out + " " + args);
    EXPECT_EQ(result.exit_code, 1) << args;
    EXPECT_NE(result.err.find("motionsim: error:"), std::string::npos)
        << args << ": " << result.err;
  }
  EXPECT_EQ(run_cli("synth").exit_code, 1);            // --out is required
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // nothing written on a usage error
}

TEST(SynthCli, WritesTheSetAndSaysWhat) {
  TempDir dir;
  const testing::CliResult result =
      run_cli("synth --out '" + dir.path().string() +
              "' --movements 2 --takes 2 --frames 40 --fps 30 --seed 5");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("wrote 4 takes"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("Jog_02.bvh"), std::string::npos) << result.out;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "manifest.json"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "Walk_01.warp.json"));
}

TEST(SynthCli, JsonSummary) {
  TempDir dir;
  const testing::CliResult result = run_cli("synth --out '" + dir.path().string() +
                                            "' --movements 1 --takes 3 --frames 30 --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_EQ(summary["movements"], 1);
  EXPECT_EQ(summary["seed"], 1);
  ASSERT_EQ(summary["takes"].size(), 3u);
  EXPECT_EQ(summary["takes"][2]["movement"], "Walk");
  EXPECT_EQ(summary["takes"][2]["take"], 3);
}

TEST(SynthCli, RejectsBadSequenceAndScaleArgumentsWithUsageExit) {
  TempDir dir;
  const std::string out = " --out '" + dir.path().string() + "'";
  for (const std::string args :
       {"--sequence 9", "--sequence 3000001", "--sequence x", "--sequence 0",
        "--sequence 600 --transition -1", "--sequence 600 --transition 10.5",
        "--sequence 600 --transition nan", "--sequence 600 --sequences 0",
        "--sequence 600 --sequences 100", "--sequence 600 --takes 5",
        "--sequence 600 --exact-length", "--sequences 2", "--transition 1", "--threads -1",
        "--sequence 600 --movements 33", "--exact-length --frames 5"}) {
    const testing::CliResult result = run_cli("synth" + out + " " + args);
    EXPECT_EQ(result.exit_code, 1) << args << ": " << result.err;
    EXPECT_NE(result.err.find("motionsim: error:"), std::string::npos)
        << args << ": " << result.err;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // nothing written on a usage error
}

TEST(SynthCli, ManyTakesOfExactLength) {
  TempDir dir;
  const testing::CliResult result =
      run_cli("synth --out '" + dir.path().string() +
              "' --movements 1 --takes 120 --frames 12 --exact-length --threads 2 --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  ASSERT_EQ(summary["takes"].size(), 120u);
  for (const auto& take : summary["takes"]) EXPECT_EQ(take["frames"], 12);
  EXPECT_EQ(summary["takes"][119]["take"], 120);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "Walk_120.bvh"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "Walk_09.warp.json"));
}

TEST(SynthCli, WritesASequenceAndSaysWhat) {
  TempDir dir;
  const testing::CliResult result =
      run_cli("synth --out '" + dir.path().string() +
              "' --sequence 900 --sequences 2 --movements 4 --frames 60 --fps 30 "
              "--transition 0.5");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("wrote 2 sequences of 900 frames"), std::string::npos) << result.out;
  for (const char* name :
       {"Sequence_01.bvh", "Sequence_01.segments.json", "Sequence_02.bvh", "sequences.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / name)) << name;
  }
  const nlohmann::json truth =
      nlohmann::json::parse(testing::read_text_file(dir.path() / "Sequence_02.segments.json"));
  EXPECT_EQ(truth["frame_count"], 900);
  EXPECT_EQ(truth["transition_frames"], 15);
  EXPECT_GE(truth["segments"].size(), 10u);
  const testing::CliResult json = run_cli("synth --out '" + dir.path().string() +
                                          "' --sequence 100 --movements 2 --frames 30 --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json summary = nlohmann::json::parse(json.out);
  EXPECT_EQ(summary["sequence_frames"], 100);
  ASSERT_EQ(summary["sequences"].size(), 1u);
  EXPECT_EQ(summary["sequences"][0]["frames"], 100);
  // The info command reads the long take back.
  const testing::CliResult info =
      run_cli("info '" + (dir.path() / "Sequence_01.bvh").string() + "' --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["frames"], 100);
}

}  // namespace
}  // namespace motionsim

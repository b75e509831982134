// motionsim align: the aligned BVH and path CSV, the JSON layout, and the
// usage errors (never overwriting an input, bad flags).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "bad_input_support.h"
#include "motionsim/io/bvh.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

using cli::paper_rig_bvh;
using cli::quote;

struct AlignFiles {
  TempDir dir;
  std::string input = dir.file("input.bvh");
  std::string target = dir.file("target.bvh");
  std::string output = dir.file("aligned.bvh");
  std::string path = dir.file("path.csv");
  AlignFiles(int input_frames, int target_frames) {
    write_text_file(input, paper_rig_bvh(input_frames));
    write_text_file(target, paper_rig_bvh(target_frames, "LeftForeArm", 0.5));
  }
};

TEST(AlignCommand, WritesTheAlignedClipAndThePath) {
  AlignFiles files(30, 45);
  const CliResult r = run_cli("align " + quote(files.input) + " " + quote(files.target) + " -o " +
                              quote(files.output) + " --path " + quote(files.path) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["input"], files.input);
  EXPECT_EQ(json["target"], files.target);
  EXPECT_EQ(json["frames"], 45);  // the target's frame count
  EXPECT_EQ(json["cost_kind"], "angular");
  EXPECT_TRUE(json["band"].is_null());
  EXPECT_EQ(json["output"], files.output);
  EXPECT_EQ(json["path"], files.path);
  EXPECT_GE(json["cost"].get<double>(), 0.0);
  // A monotone path from (0,0) to (29,44) has between max(m,n) and m+n-1 cells.
  const int length = json["path_length"];
  EXPECT_GE(length, 45);
  EXPECT_LE(length, 30 + 45 - 1);
  // DTW can only do better than uniform stretching against the target.
  EXPECT_LE(json["mean_angular_after"].get<double>(),
            json["mean_angular_before"].get<double>() + 1e-12);

  const Motion aligned = read_bvh_file(files.output);
  EXPECT_EQ(aligned.frame_count(), 45);
  const std::vector<std::string> lines = cli::split_lines(read_text_file(files.path));
  ASSERT_EQ(static_cast<int>(lines.size()), length + 1);
  EXPECT_EQ(lines.front(), "target_frame,input_frame");
  EXPECT_EQ(lines[1], "0,0");
  EXPECT_EQ(lines.back(), "44,29");
}

TEST(AlignCommand, SelfAlignmentIsTheDiagonal) {
  AlignFiles files(25, 25);
  const CliResult r = run_cli("align " + quote(files.input) + " " + quote(files.input) + " -o " +
                              quote(files.output) + " --band 0.1 --cost position --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["path_length"], 25);
  EXPECT_EQ(json["band"], 0.1);
  EXPECT_EQ(json["cost_kind"], "position");
  EXPECT_LT(json["cost"].get<double>(), 1e-9);
}

TEST(AlignCommand, HumanOutput) {
  AlignFiles files(20, 30);
  const CliResult r = run_cli("align " + quote(files.input) + " " + quote(files.target) + " -o " +
                              quote(files.output));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("path length"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total cost"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("30 frames"), std::string::npos) << r.out;
}

TEST(AlignCommand, NeverOverwritesAnInput) {
  AlignFiles files(10, 12);
  const std::string before = read_text_file(files.target);
  CliResult r = run_cli("align " + quote(files.input) + " " + quote(files.target) + " -o " +
                        quote(files.target));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("motionsim: error:"), std::string::npos);
  r = run_cli("align " + quote(files.input) + " " + quote(files.target) + " -o " +
              quote(files.output) + " --path " + quote(files.input));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(read_text_file(files.target), before);
  EXPECT_FALSE(std::filesystem::exists(files.output));
}

TEST(AlignCommand, UsageErrors) {
  AlignFiles files(10, 12);
  const std::string base =
      "align " + quote(files.input) + " " + quote(files.target) + " -o " + quote(files.output);
  for (const std::string flags : {" --band 0", " --band -1", " --band nan", " --cost euclid"}) {
    const CliResult r = run_cli(base + flags);
    EXPECT_EQ(r.exit_code, 1) << flags << ": " << r.err;
    EXPECT_NE(r.err.find("motionsim: error:"), std::string::npos) << flags;
  }
  // Missing -o.
  EXPECT_EQ(run_cli("align " + quote(files.input) + " " + quote(files.target)).exit_code, 1);
  // A missing input file is invalid input (2), and nothing is written.
  const CliResult missing = run_cli("align " + quote(files.dir.file("nope.bvh")) + " " +
                                    quote(files.target) + " -o " + quote(files.output));
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(files.output));
}

}  // namespace
}  // namespace motionsim::testing

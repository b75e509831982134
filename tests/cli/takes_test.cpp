// --take and the take listing of `info`, on a two-take ASCII FBX file.

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "bad_input_support.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

using cli::expect_clean_failure;
using cli::quote;

// Root and End; take "Walk" (frames 0..2 at 120 fps, End X keyed 10 -> 30),
// take "Run" (frames 0..4, End X keyed 5 -> 45).
std::string two_take_fbx() {
  std::string curves;
  auto stack = [&](int id, const char* name, long long stop) {
    curves += "\tAnimationStack: " + std::to_string(id) + ", \"AnimStack::" + name +
              "\", \"\" {\n\t\tProperties70:  {\n" +
              "\t\t\tP: \"LocalStart\", \"KTime\", \"Time\", \"\",0\n\t\t\tP: \"LocalStop\", "
              "\"KTime\", \"Time\", \"\"," +
              std::to_string(stop) + "\n\t\t}\n\t}\n\tAnimationLayer: " + std::to_string(id + 1) +
              ", \"AnimLayer::Base\", \"\" {\n\t}\n";
  };
  auto curve = [&](int node, int id, long long stop, int v0, int v1) {
    curves +=
        "\tAnimationCurveNode: " + std::to_string(node) + ", \"AnimCurveNode::T\", \"\" {\n\t}\n";
    curves += "\tAnimationCurve: " + std::to_string(id) +
              ", \"AnimCurve::\", \"\" {\n\t\tKeyTime: *2 {\n\t\t\ta: 0," + std::to_string(stop) +
              "\n\t\t}\n\t\tKeyValueFloat: *2 {\n\t\t\ta: " + std::to_string(v0) + "," +
              std::to_string(v1) + "\n\t\t}\n\t}\n";
  };
  stack(100, "Walk", 2 * 384884650LL);
  stack(110, "Run", 4 * 384884650LL);
  curve(200, 300, 2 * 384884650LL, 10, 30);
  curve(210, 310, 4 * 384884650LL, 5, 45);
  return "; FBX 7.4.0 project file\nGlobalSettings:  {\n\tProperties70:  {\n\t\tP: \"TimeMode\", "
         "\"enum\", \"\", \"\",1\n\t}\n}\n"
         "Objects:  {\n\tModel: 1, \"Model::Root\", \"LimbNode\" {\n\t}\n\tModel: 2, "
         "\"Model::End\", \"LimbNode\" {\n\t}\n" +
         curves +
         "}\nConnections:  {\n\tC: \"OO\",1,0\n\tC: \"OO\",2,1\n\tC: \"OO\",101,100\n\tC: "
         "\"OO\",111,110\n"
         "\tC: \"OO\",200,101\n\tC: \"OP\",200,2, \"Lcl Translation\"\n\tC: \"OP\",300,200, "
         "\"d|X\"\n"
         "\tC: \"OO\",210,111\n\tC: \"OP\",210,2, \"Lcl Translation\"\n\tC: \"OP\",310,210, "
         "\"d|X\"\n}\n";
}

TEST(TakesCommand, InfoListsEveryTakeWithItsSpan) {
  TempDir dir;
  const std::string file = dir.file("two.fbx");
  write_text_file(file, two_take_fbx());
  const CliResult result = run_cli("info " + quote(file) + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json info = nlohmann::json::parse(result.out);
  ASSERT_EQ(info["takes"].size(), 2u);
  EXPECT_EQ(info["takes"][0]["name"], "Walk");
  EXPECT_EQ(info["takes"][0]["frames"], 3);
  EXPECT_EQ(info["takes"][0]["start_s"], 0.0);
  EXPECT_DOUBLE_EQ(info["takes"][0]["stop_s"].get<double>(), 2.0 / 120.0);
  EXPECT_EQ(info["takes"][1]["name"], "Run");
  EXPECT_EQ(info["takes"][1]["frames"], 5);
  EXPECT_EQ(info["frames"], 3);  // the first take by default
  const CliResult run = run_cli("info " + quote(file) + " --json --take Run");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["frames"], 5);
  const CliResult text = run_cli("info " + quote(file));
  EXPECT_NE(text.out.find("Run"), std::string::npos) << text.out;
}

TEST(TakesCommand, ExportReadsTheChosenTake) {
  TempDir dir;
  const std::string file = dir.file("two.fbx");
  write_text_file(file, two_take_fbx());
  const std::string out = dir.file("run.csv");
  const CliResult result =
      run_cli("export " + quote(file) + " --take Run --param euler --joints all -o " + quote(out));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string csv = read_text_file(out);
  // A header line and one line per frame of "Run".
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6) << csv;
}

TEST(TakesCommand, UnknownTakeIsInvalidInputNamingTheTakes) {
  TempDir dir;
  const std::string file = dir.file("two.fbx");
  write_text_file(file, two_take_fbx());
  expect_clean_failure(run_cli("info " + quote(file) + " --take Swim"),
                       "no take named 'Swim' (takes: 'Walk', 'Run')", 2);
  expect_clean_failure(run_cli("compare " + quote(file) + " " + quote(file) + " --take Swim"),
                       "no take named 'Swim'", 2);
  const std::string bvh = dir.file("a.bvh");
  write_text_file(bvh, cli::paper_rig_bvh(12));
  expect_clean_failure(run_cli("info " + quote(bvh) + " --take Walk"), "BVH files have no takes",
                       2);
}

}  // namespace
}  // namespace motionsim::testing

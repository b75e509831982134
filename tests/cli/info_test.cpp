// motionsim info: the resolved paper joints and the rule that found each,
// readable and in --json, on a rig named in a known convention, on a
// numbered rig (topology), on a rig the resolver refuses, and with a joint
// map overriding a joint. And the jobs on the Bandai takes (Bandai Namco
// Research Motion dataset, CC BY-NC 4.0): evaluate, index build and search
// give the same results with no joint map as with the README's map.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "bad_input_support.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

namespace fs = std::filesystem;
using cli::quote;

// A synthetic take (Vicon names) and the same file with every joint
// renamed joint_00, joint_01, ... in the order the hierarchy lists them.
class InfoCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const CliResult synth = run_cli("synth --out " + quote(dir_->file("takes")) +
                                    " --movements 1 --takes 1 --frames 60");
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    for (const auto& entry : fs::directory_iterator(dir_->path() / "takes")) {
      if (entry.path().extension() == ".bvh") vicon_ = entry.path().string();
    }
    ASSERT_FALSE(vicon_.empty());
    std::string text = read_text_file(vicon_);
    std::string out;
    int next = 0;
    std::istringstream lines(text);
    std::string line;
    const std::regex joint_line(R"(^(\s*)(ROOT|JOINT)\s+(\S+)\s*$)");
    std::smatch m;
    while (std::getline(lines, line)) {
      if (std::regex_match(line, m, joint_line)) {
        char name[24];  // "joint_" and any int
        std::snprintf(name, sizeof name, "joint_%02d", next++);
        line = m[1].str() + m[2].str() + " " + name;
      }
      out += line + "\n";
    }
    numbered_ = dir_->file("numbered.bvh");
    write_text_file(numbered_, out);
  }
  static void TearDownTestSuite() { delete dir_; }
  static nlohmann::json info_json(const std::string& args) {
    const CliResult result = run_cli("info " + args + " --json");
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return nlohmann::json::parse(result.out);
  }
  static TempDir* dir_;
  static std::string vicon_, numbered_;
};
TempDir* InfoCli::dir_ = nullptr;
std::string InfoCli::vicon_, InfoCli::numbered_;

TEST_F(InfoCli, ShowsEachPaperJointWithTheRuleThatFoundIt) {
  const nlohmann::json out = info_json(quote(vicon_));
  EXPECT_EQ(out["resolution"]["lshoulder"]["joint"], "LeftArm");
  EXPECT_EQ(out["resolution"]["lshoulder"]["rule"], "name");
  EXPECT_EQ(out["resolution"]["lshoulder"]["detail"],
            "arm: Vicon/MotionBuilder/CMU, Mixamo, Rokoko");
  EXPECT_EQ(out["resolution"]["root"]["joint"], "Hips");
  EXPECT_EQ(out["mapped"]["rknee"], "RightLeg");
  EXPECT_TRUE(out["resolution_warnings"].empty());
  const CliResult text = run_cli("info " + quote(vicon_));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(std::regex_search(text.out, std::regex(R"(lshoulder +LeftArm +name \(arm: )")))
      << text.out;
}

TEST_F(InfoCli, ANumberedRigResolvesByTopologyToTheSameJoints) {
  const nlohmann::json named = info_json(quote(vicon_));
  const nlohmann::json numbered = info_json(quote(numbered_));
  // joint_NN is the NN-th joint of the hierarchy: the same index as the
  // named file's joint.
  std::vector<std::string> names;
  for (const auto& joint : named["joints"]) names.push_back(joint["name"]);
  for (const auto& [paper, entry] : numbered["resolution"].items()) {
    SCOPED_TRACE(paper);
    EXPECT_EQ(entry["rule"], "topology");
    const std::string joint = entry["joint"];
    const int index = std::stoi(joint.substr(6));
    EXPECT_EQ(names.at(index), named["resolution"][paper]["joint"]);
  }
  const CliResult text = run_cli("info " + quote(numbered_));
  EXPECT_NE(text.out.find("topology (leg chain, proximal joint of its two longest bones)"),
            std::string::npos)
      << text.out;
  // And the jobs use it with no map: compare runs on the numbered rig.
  const CliResult compare = run_cli("compare " + quote(numbered_) + " " + quote(numbered_));
  EXPECT_EQ(compare.exit_code, 0) << compare.err;
}

TEST_F(InfoCli, AJointMapOverridesOneJointAndSaysSo) {
  const std::string map = dir_->file("map.csv");
  write_text_file(map, "lknee,joint_03\n");
  const nlohmann::json out = info_json(quote(numbered_) + " --joint-map " + quote(map));
  EXPECT_EQ(out["resolution"]["lknee"]["joint"], "joint_03");
  EXPECT_EQ(out["resolution"]["lknee"]["rule"], "joint map");
  EXPECT_EQ(out["resolution"]["lhip"]["rule"], "topology");
}

TEST_F(InfoCli, ARigItCannotReadShowsWhatWasFoundAndTheLinesToWrite) {
  const std::string lacking = dir_->file("Walk_03.bvh");
  write_text_file(lacking, cli::paper_rig_bvh(16, "LeftHand"));
  const nlohmann::json out = info_json(quote(lacking));
  ASSERT_TRUE(out.contains("mapping_error"));
  const std::string problem = out["mapping_error"];
  EXPECT_NE(problem.find("lelbow"), std::string::npos);
  EXPECT_NE(problem.find("rshoulder=RightArm"), std::string::npos) << problem;
  EXPECT_NE(problem.find("'lelbow,<rig joint>'"), std::string::npos) << problem;
  EXPECT_EQ(out["resolution"]["lelbow"]["rule"], "missing");
  // A job refuses it with the same one line, naming the file.
  const CliResult compare = run_cli("compare " + quote(lacking) + " " + quote(lacking));
  cli::expect_clean_failure(compare, "Walk_03.bvh", 3);
  EXPECT_NE(compare.err.find("'lelbow,<rig joint>'"), std::string::npos) << compare.err;
}

// --- Bandai: no map and the README's map give the same results ----------------

fs::path bandai_dir() {
  const fs::path dir =
      source_dir().parent_path() / "shared" / "data" / "bandai-namco" / "dataset-2";
  std::error_code ec;
  return fs::is_directory(dir, ec) ? dir : fs::path();
}

// Keys whose values name the inputs or the run, not the results.
void drop_run_fields(nlohmann::json& value) {
  if (value.is_object()) {
    for (const char* key : {"joint_map", "index", "index_path", "output", "elapsed_s", "timing",
                            "seconds", "threads", "created", "library"})
      value.erase(key);
    for (auto& [key, child] : value.items()) drop_run_fields(child);
  } else if (value.is_array()) {
    for (auto& child : value) drop_run_fields(child);
  }
}

TEST(BandaiCli, EvaluateIndexAndSearchAreTheSameWithNoMapAsWithTheReadmeMap) {
  if (bandai_dir().empty()) {
    if (running_under_ci()) FAIL() << "CI=true but ../shared/data/bandai-namco is missing";
    GTEST_SKIP() << "../shared/data/bandai-namco not found next to the project: skipped";
  }
  TempDir dir;
  // The README's joints, written here (the rig: UpperArm/LowerArm/UpperLeg/LowerLeg, Hips).
  const std::string map = dir.file("bandai_map.csv");
  write_text_file(map,
                  "paper_joint,rig_joint\nroot,Hips\nlshoulder,UpperArm_L\nlelbow,LowerArm_L\n"
                  "lhip,UpperLeg_L\nlknee,LowerLeg_L\nrshoulder,UpperArm_R\nrelbow,LowerArm_R\n"
                  "rhip,UpperLeg_R\nrknee,LowerLeg_R\n");
  std::string files;
  for (const char* stem : {"walk_normal_001", "walk_normal_002", "walk_normal_003",
                           "run_normal_001", "run_normal_002", "run_normal_003"})
    files += " " + quote((bandai_dir() / ("dataset-2_" + std::string(stem) + ".bvh")).string());
  const std::string with_map = " --joint-map " + quote(map);

  auto json_of = [](const std::string& args) {
    const CliResult result = run_cli(args);
    EXPECT_EQ(result.exit_code, 0) << args << "\n" << result.err;
    nlohmann::json out =
        result.exit_code == 0 ? nlohmann::json::parse(result.out) : nlohmann::json();
    drop_run_fields(out);
    return out;
  };
  const nlohmann::json evaluated =
      json_of("evaluate" + files + " --json --no-timing --bootstrap 0");
  EXPECT_FALSE(evaluated.is_null());
  EXPECT_EQ(evaluated,
            json_of("evaluate" + files + " --json --no-timing --bootstrap 0" + with_map));

  const std::string plain = dir.file("plain.msidx"), mapped = dir.file("mapped.msidx");
  const CliResult built = run_cli("index build" + files + " -o " + quote(plain));
  ASSERT_EQ(built.exit_code, 0) << built.err;
  const CliResult built_map = run_cli("index build" + files + with_map + " -o " + quote(mapped));
  ASSERT_EQ(built_map.exit_code, 0) << built_map.err;
  // search has no --joint-map: it resolves the query with the index's map.
  const std::string query = quote((bandai_dir() / "dataset-2_walk_normal_004.bvh").string());
  const nlohmann::json found = json_of("search " + query + " --index " + quote(plain) + " --json");
  EXPECT_FALSE(found.is_null());
  EXPECT_EQ(found, json_of("search " + query + " --index " + quote(mapped) + " --json"));
}

}  // namespace
}  // namespace motionsim::testing

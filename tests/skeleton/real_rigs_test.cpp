// The resolver on the real takes (read from ../shared/data, never copied):
// the Bandai Namco Research Motion dataset (CC BY-NC 4.0) and the BCU takes.
// Every file resolves with no joint map; one take of each, renamed to every
// convention or numbered, resolves to the joints its rig's roles say.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "motionsim/io/bvh.h"
#include "motionsim/io/load.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/skeleton/posed_frames.h"
#include "rig_fixtures.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;
using testing::Convention;
using testing::conventions;
using testing::expected_joints;
using testing::renamed_motion;

fs::path bandai_dir() {
  const fs::path dir = testing::source_dir().parent_path() / "shared" / "data" / "bandai-namco";
  std::error_code ec;
  return fs::is_directory(dir, ec) ? dir : fs::path();
}

std::vector<fs::path> bandai_files() {
  std::vector<fs::path> out;
  const fs::path dir = bandai_dir();
  if (dir.empty()) return out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() == ".bvh") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

#define REQUIRE_BANDAI_DATA()                                                               \
  do {                                                                                      \
    if (bandai_dir().empty()) {                                                             \
      if (testing::running_under_ci()) FAIL() << "CI=true but bandai-namco is missing";     \
      GTEST_SKIP() << "../shared/data/bandai-namco not found next to the project: skipped"; \
    }                                                                                       \
  } while (0)

// The hierarchy and the first `frames` frames of a BVH file, read as a
// shorter file (so 953 files stay fast): the text up to "Frame Time" with
// the frame count rewritten, then `frames` lines of values.
Motion bvh_head(const fs::path& path, int frames) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  std::string line;
  int kept = -1;
  while (std::getline(in, line)) {
    if (kept < 0) {
      if (line.rfind("Frames:", 0) == 0) {
        const int total = std::stoi(line.substr(7));
        line = "Frames: " + std::to_string(std::min(total, frames));
      }
      if (line.rfind("Frame Time:", 0) == 0) kept = 0;
      out << line << "\n";
      continue;
    }
    if (kept++ >= frames) break;
    out << line << "\n";
  }
  return parse_bvh(out.str(), path.string());
}

std::array<int, kPaperJointCount> indices(const JointResolution& resolution) {
  std::array<int, kPaperJointCount> out;
  for (int i = 0; i < kPaperJointCount; ++i) out[i] = resolution.joints[i].index;
  return out;
}

// Each convention's names, then numbered joints, on one real take.
void check_conventions(const Motion& base, const testing::RoleTable& roles) {
  const auto expected = expected_joints(base.skeleton(), roles);
  for (int i = 0; i < kPaperJointCount; ++i) ASSERT_GE(expected[i], 0) << i;
  for (const Convention& convention : conventions()) {
    SCOPED_TRACE(convention.name);
    Motion renamed = renamed_motion(base, roles, convention);
    attach_posed_frames(renamed);
    const JointResolution resolution = resolve_joints(renamed.skeleton());
    ASSERT_TRUE(resolution.complete()) << resolution.problem;
    EXPECT_EQ(indices(resolution), expected);
    for (int i = 1; i < kPaperJointCount; ++i)
      EXPECT_EQ(resolution.joints[i].rule, JointRule::kName) << i;
    for (const std::string& warning : resolution.warnings) ADD_FAILURE() << warning;
  }
  Motion numbered = renamed_motion(base, testing::numbered_names(base.joint_count()));
  attach_posed_frames(numbered);
  const JointResolution by_topology = resolve_joints(numbered.skeleton());
  ASSERT_TRUE(by_topology.complete()) << by_topology.problem;
  EXPECT_EQ(indices(by_topology), expected);
}

TEST(RealRigs, BandaiTakeInEveryConventionAndNumberedResolvesToItsEightJoints) {
  REQUIRE_BANDAI_DATA();
  const std::vector<fs::path> files = bandai_files();
  ASSERT_FALSE(files.empty());
  check_conventions(bvh_head(files.front(), 240), testing::bandai_roles());
}

TEST(RealRigs, BcuTakeInEveryConventionAndNumberedResolvesToItsEightJoints) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const Motion take = load_motion((testing::bcu_fbx_dir() / "Walk_01.fbx").string());
  check_conventions(take, testing::bcu_roles());
}

TEST(RealRigs, Every953BandaiFileResolvesWithNoMapAsTheReadmeSays) {
  REQUIRE_BANDAI_DATA();
  const std::vector<fs::path> files = bandai_files();
  EXPECT_EQ(files.size(), 953u);
  int by_topology_too = 0;
  for (const fs::path& file : files) {
    // The hierarchy and 30 frames (one second), as evenly sampled posed frames.
    const Motion motion = bvh_head(file, 30);
    const Skeleton& s = motion.skeleton();
    const JointResolution resolution = resolve_joints(s);
    ASSERT_TRUE(resolution.complete()) << file << ": " << resolution.problem;
    // The README's joints, and never the static joint_Root.
    const JointMap map = resolution.map();
    EXPECT_EQ(s.name(map.root()), "Hips") << file;
    EXPECT_EQ(s.name(map.at(PaperJoint::kLShoulder)), "UpperArm_L") << file;
    EXPECT_EQ(s.name(map.at(PaperJoint::kLElbow)), "LowerArm_L") << file;
    EXPECT_EQ(s.name(map.at(PaperJoint::kLHip)), "UpperLeg_L") << file;
    EXPECT_EQ(s.name(map.at(PaperJoint::kLKnee)), "LowerLeg_L") << file;
    EXPECT_EQ(s.name(map.at(PaperJoint::kRShoulder)), "UpperArm_R") << file;
    EXPECT_EQ(s.name(map.at(PaperJoint::kRElbow)), "LowerArm_R") << file;
    EXPECT_EQ(s.name(map.at(PaperJoint::kRHip)), "UpperLeg_R") << file;
    EXPECT_EQ(s.name(map.at(PaperJoint::kRKnee)), "LowerLeg_R") << file;
    for (const std::string& warning : resolution.warnings) ADD_FAILURE() << file << ": " << warning;
    // Numbered, topology alone finds the same joints.
    Motion numbered = renamed_motion(motion, testing::numbered_names(motion.joint_count()));
    attach_posed_frames(numbered);
    const JointResolution topology = resolve_joints(numbered.skeleton());
    if (topology.complete() && indices(topology) == indices(resolution))
      ++by_topology_too;
    else
      ADD_FAILURE() << file << ": numbered copy: " << topology.problem;
  }
  EXPECT_EQ(by_topology_too, static_cast<int>(files.size()));
}

TEST(RealRigs, All48BcuTakesResolveWithNoMap) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const std::vector<fs::path> files = testing::bcu_fbx_files();
  EXPECT_EQ(files.size(), 48u);
  int crawls_refused = 0;
  for (const fs::path& file : files) {
    const Motion motion = load_motion(file.string());
    const JointResolution resolution = resolve_joints(motion.skeleton());
    ASSERT_TRUE(resolution.complete()) << file << ": " << resolution.problem;
    EXPECT_EQ(indices(resolution), expected_joints(motion.skeleton(), testing::bcu_roles()))
        << file;
    for (const std::string& warning : resolution.warnings) ADD_FAILURE() << file << ": " << warning;
    Motion numbered = renamed_motion(motion, testing::numbered_names(motion.joint_count()));
    attach_posed_frames(numbered);
    const JointResolution topology = resolve_joints(numbered.skeleton());
    // A person crawling on all fours is what the topology rule refuses as
    // a quadruped; every other take resolves by topology alone.
    if (file.filename().string().rfind("All_Fours", 0) == 0 && !topology.complete()) {
      EXPECT_NE(topology.problem.find("quadruped"), std::string::npos) << topology.problem;
      ++crawls_refused;
      continue;
    }
    ASSERT_TRUE(topology.complete()) << file << ": numbered copy: " << topology.problem;
    EXPECT_EQ(indices(topology), indices(resolution)) << file;
  }
  EXPECT_LE(crawls_refused, 3);  // at most the three All_Fours takes
}

}  // namespace
}  // namespace motionsim

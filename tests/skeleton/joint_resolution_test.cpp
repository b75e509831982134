// The resolver on whole hierarchies: every naming convention on the
// synthetic human's hierarchy, the topology rule on numbered and non-Latin
// names, refusals of rigs that are not humanoid, the rule and warnings each
// joint records, and the joint map overriding both rules. (The same on the
// real takes' hierarchies: real_rigs_test.cpp.)

#include <gtest/gtest.h>

#include "motionsim/core/error.h"
#include "motionsim/core/motion_subset.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/skeleton/posed_frames.h"
#include "rig_fixtures.h"

namespace motionsim {
namespace {

using testing::Convention;
using testing::conventions;
using testing::expected_joints;
using testing::renamed_motion;
using testing::synthetic_human_roles;

std::array<int, kPaperJointCount> indices(const JointResolution& resolution) {
  std::array<int, kPaperJointCount> out;
  for (int i = 0; i < kPaperJointCount; ++i) out[i] = resolution.joints[i].index;
  return out;
}

const Motion& human() {
  static const Motion motion = testing::synthetic_human_motion();
  return motion;
}

TEST(JointResolution, EveryConventionOnTheSyntheticHumanFindsTheSameJointsByName) {
  const auto expected = expected_joints(human().skeleton(), synthetic_human_roles());
  for (int i = 0; i < kPaperJointCount; ++i) ASSERT_GE(expected[i], 0);
  for (const Convention& convention : conventions()) {
    SCOPED_TRACE(convention.name);
    const bool spaces = convention.patterns[1].find(' ') != std::string::npos;
    Motion renamed = renamed_motion(human(), synthetic_human_roles(), convention);
    // Through the BVH reader where BVH can hold the names, else the posed
    // frames attached as a loader does.
    if (spaces) {
      attach_posed_frames(renamed);
    } else {
      renamed = testing::through_bvh(renamed, convention.name + ".bvh");
    }
    ASSERT_GT(renamed.skeleton().posed_frame_count(), 0);
    const JointResolution resolution = resolve_joints(renamed.skeleton());
    ASSERT_TRUE(resolution.complete()) << resolution.problem;
    EXPECT_EQ(indices(resolution), expected);
    for (int i = 1; i < kPaperJointCount; ++i)
      EXPECT_EQ(resolution.joints[i].rule, JointRule::kName) << i;
    EXPECT_TRUE(resolution.warnings.empty()) << resolution.warnings.front();
  }
}

TEST(JointResolution, NumberedAndNonLatinJointsResolveByTopology) {
  const auto expected = expected_joints(human().skeleton(), synthetic_human_roles());
  const int n = human().joint_count();
  std::vector<std::string> kanji;  // 関節0, 関節1, ...: no token at all
  for (int j = 0; j < n; ++j) kanji.push_back("\xE9\x96\xA2\xE7\xAF\x80" + std::to_string(j));
  for (const std::vector<std::string>& names : {testing::numbered_names(n), kanji}) {
    const Motion renamed = testing::through_bvh(renamed_motion(human(), names), "numbered.bvh");
    const JointResolution resolution = resolve_joints(renamed.skeleton());
    ASSERT_TRUE(resolution.complete()) << resolution.problem;
    EXPECT_EQ(indices(resolution), expected);
    for (int i = 0; i < kPaperJointCount; ++i)
      EXPECT_EQ(resolution.joints[i].rule, JointRule::kTopology) << i;
    // The same through the old entry point every caller uses.
    EXPECT_EQ(resolve_joint_map(renamed.skeleton()).index, expected);
  }
}

TEST(JointResolution, ANumberedRigCutDownToItsMeasuredChainsStillResolves) {
  // Evaluation cuts takes down to the measured joints' chains
  // (keep_joint_chains); the topology rule's joints travel with the cut.
  const Motion numbered = testing::through_bvh(
      renamed_motion(human(), testing::numbered_names(human().joint_count())), "numbered.bvh");
  const JointMap whole = resolve_joint_map(numbered.skeleton());
  std::vector<int> needed = whole.measured();
  needed.push_back(whole.root());
  std::vector<int> old_index;
  const Motion cut = keep_joint_chains(numbered, needed, &old_index);
  ASSERT_LT(cut.joint_count(), numbered.joint_count());
  const JointMap in_cut = resolve_joint_map(cut.skeleton());
  for (int i = 0; i < kPaperJointCount; ++i) EXPECT_EQ(old_index[in_cut.index[i]], whole.index[i]);
}

TEST(JointResolution, MotionOverloadSamplesPosedFramesForAClipBuiltInMemory) {
  const Motion renamed = renamed_motion(human(), testing::numbered_names(human().joint_count()));
  ASSERT_EQ(renamed.skeleton().posed_frame_count(), 0);
  EXPECT_FALSE(resolve_joints(renamed.skeleton()).complete());
  const JointResolution resolution = resolve_joints(renamed);
  ASSERT_TRUE(resolution.complete()) << resolution.problem;
  EXPECT_EQ(indices(resolution), expected_joints(human().skeleton(), synthetic_human_roles()));
}

TEST(JointResolution, TopologyDoesNotDependOnWhichWayTheRigFaces) {
  // The whole clip turned about the vertical (and mirrored names would be
  // caught): left stays left whichever way the body faces.
  const auto expected = expected_joints(human().skeleton(), synthetic_human_roles());
  for (double turn_deg : {90.0, 180.0, 270.0}) {
    Motion turned = renamed_motion(human(), testing::numbered_names(human().joint_count()));
    const Eigen::Quaterniond q(
        Eigen::AngleAxisd(turn_deg * EIGEN_PI / 180.0, Eigen::Vector3d::UnitY()));
    for (int f = 0; f < turned.frame_count(); ++f) {
      turned.rotation(f, 0) = q * turned.rotation(f, 0);
      turned.translation(f, 0) = q * turned.translation(f, 0);
    }
    const JointResolution resolution = resolve_joints(turned);
    ASSERT_TRUE(resolution.complete()) << turn_deg << ": " << resolution.problem;
    EXPECT_EQ(indices(resolution), expected) << turn_deg;
  }
}

// A skeleton from explicit joints and one posed frame of positions.
struct PosedJoint {
  std::string name;
  int parent;
  Eigen::Vector3d position;
};
Skeleton posed_rig(const std::vector<PosedJoint>& joints) {
  std::vector<JointDesc> descs;
  std::vector<Eigen::Vector3d> positions;
  for (const PosedJoint& joint : joints) {
    JointDesc desc;
    desc.name = joint.name;
    desc.parent = joint.parent;
    descs.push_back(desc);
    positions.push_back(joint.position);
  }
  return Skeleton(std::move(descs)).with_posed_positions(std::move(positions));
}

TEST(JointResolution, AQuadrupedIsRefusedSayingWhatWasFoundAndTheLinesToWrite) {
  // A horizontal spine along +Z at 50 cm, four legs to the ground, a head.
  std::vector<PosedJoint> dog = {{"j0", -1, {0, 50, 0}},
                                 {"j1", 0, {0, 50, 20}},
                                 {"j2", 1, {0, 50, 40}},
                                 {"j3", 2, {0, 60, 55}},
                                 {"j4", 3, {0, 62, 65}}};
  auto leg = [&](int from, double x, double z) {
    int parent = from;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(x, 48, z), Eigen::Vector3d(x, 26, z),
                                     Eigen::Vector3d(x, 4, z), Eigen::Vector3d(x, 0, z + 5)}) {
      dog.push_back({"j" + std::to_string(dog.size()), parent, p});
      parent = static_cast<int>(dog.size()) - 1;
    }
  };
  leg(0, 6, 0);
  leg(0, -6, 0);
  leg(2, 6, 40);
  leg(2, -6, 40);
  const Skeleton skeleton = posed_rig(dog);
  const JointResolution resolution = resolve_joints(skeleton);
  ASSERT_FALSE(resolution.complete());
  EXPECT_NE(resolution.problem.find("quadruped"), std::string::npos) << resolution.problem;
  EXPECT_NE(resolution.problem.find("'lshoulder,<rig joint>'"), std::string::npos);
  EXPECT_NE(resolution.problem.find("give a joint map"), std::string::npos);
  try {
    resolve_joint_map(skeleton, {}, "dog.bvh");
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
    EXPECT_EQ(e.field(), "joint_map");  // what resolves it, for a front end to name
    EXPECT_NE(std::string(e.what()).find("dog.bvh"), std::string::npos);
  }
}

TEST(JointResolution, AOneArmedRigIsRefusedNamingTheArmItHas) {
  // The synthetic human without its left arm (clavicle and below), names
  // numbered so only topology could find the arm.
  const Motion& h = human();
  const Skeleton& s = h.skeleton();
  const std::vector<Eigen::Vector3d> all = sample_posed_positions(h, 4);
  const int cut = *s.find("LeftShoulder");
  std::vector<PosedJoint> joints;
  std::vector<int> new_index(s.joint_count(), -1);
  for (int j = 0; j < s.joint_count(); ++j) {
    bool under = false;
    for (int p = j; p >= 0; p = s.parent(p)) under = under || p == cut;
    if (under) continue;
    new_index[j] = static_cast<int>(joints.size());
    joints.push_back({s.name(j), j == 0 ? -1 : new_index[s.parent(j)], all[j]});
  }
  for (bool numbered : {false, true}) {
    std::vector<PosedJoint> rig = joints;
    if (numbered) {
      for (std::size_t j = 0; j < rig.size(); ++j) rig[j].name = "joint_" + std::to_string(j);
    }
    const JointResolution resolution = resolve_joints(posed_rig(rig));
    ASSERT_FALSE(resolution.complete());
    SCOPED_TRACE(resolution.problem);
    EXPECT_NE(resolution.problem.find("one arm chain only"), std::string::npos);
    EXPECT_NE(resolution.problem.find("'lshoulder,<rig joint>'"), std::string::npos);
    EXPECT_NE(resolution.problem.find("'lelbow,<rig joint>'"), std::string::npos);
    if (!numbered) {
      // Names found the rest, and the message says so.
      EXPECT_NE(resolution.problem.find("rshoulder=RightArm"), std::string::npos);
      EXPECT_EQ(resolution.problem.find("'rshoulder,"), std::string::npos);
    }
  }
}

TEST(JointResolution, NamesAndTopologyDisagreeingIsAWarningAndNamesWin) {
  // LeftArm and LeftForeArm swapped: the names now point the shoulder at
  // the elbow joint.
  std::vector<std::string> names(human().skeleton().names().begin(),
                                 human().skeleton().names().end());
  const int arm = *human().skeleton().find("LeftArm");
  const int fore = *human().skeleton().find("LeftForeArm");
  std::swap(names[arm], names[fore]);
  const Motion swapped = testing::through_bvh(renamed_motion(human(), names), "swapped.bvh");
  const JointResolution resolution = resolve_joints(swapped.skeleton());
  ASSERT_TRUE(resolution.complete());
  EXPECT_EQ(resolution.joints[static_cast<int>(PaperJoint::kLShoulder)].index, fore);
  EXPECT_EQ(resolution.joints[static_cast<int>(PaperJoint::kLElbow)].index, arm);
  ASSERT_EQ(resolution.warnings.size(), 2u);
  EXPECT_NE(resolution.warnings[0].find("lshoulder"), std::string::npos);
}

TEST(JointResolution, TheJointMapOverridesNamesAndTopologyJointByJoint) {
  const Motion numbered = testing::through_bvh(
      renamed_motion(human(), testing::numbered_names(human().joint_count())), "numbered.bvh");
  const auto expected = expected_joints(human().skeleton(), synthetic_human_roles());
  const JointResolution resolution = resolve_joints(numbered.skeleton(), {{"lknee", "joint_03"}});
  ASSERT_TRUE(resolution.complete()) << resolution.problem;
  EXPECT_EQ(resolution.joints[static_cast<int>(PaperJoint::kLKnee)].index, 3);
  EXPECT_EQ(resolution.joints[static_cast<int>(PaperJoint::kLKnee)].rule, JointRule::kJointMap);
  EXPECT_EQ(resolution.joints[static_cast<int>(PaperJoint::kLHip)].index,
            expected[static_cast<int>(PaperJoint::kLHip)]);
  EXPECT_EQ(resolution.joints[static_cast<int>(PaperJoint::kLHip)].rule, JointRule::kTopology);
  // A mapped joint the rig lacks is an error, never a silent fallback.
  const JointResolution wrong = resolve_joints(numbered.skeleton(), {{"lknee", "Knee_L"}});
  EXPECT_FALSE(wrong.complete());
  EXPECT_NE(wrong.problem.find("lknee (mapped to 'Knee_L')"), std::string::npos);
}

TEST(JointResolution, RuleNamesAndDetails) {
  EXPECT_EQ(joint_rule_name(JointRule::kName), "name");
  EXPECT_EQ(joint_rule_name(JointRule::kTopology), "topology");
  EXPECT_EQ(joint_rule_name(JointRule::kJointMap), "joint map");
  EXPECT_EQ(joint_rule_name(JointRule::kMissing), "missing");
  const JointResolution resolution = resolve_joints(human());
  EXPECT_EQ(resolution.joints[static_cast<int>(PaperJoint::kLShoulder)].detail,
            "arm: Vicon/MotionBuilder/CMU, Mixamo, Rokoko");
}

}  // namespace
}  // namespace motionsim

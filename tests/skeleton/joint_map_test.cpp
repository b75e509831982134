#include "motionsim/skeleton/joint_map.h"

#include <gtest/gtest.h>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

Skeleton rig(const std::vector<std::string>& names) {
  std::vector<JointDesc> joints(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    joints[i].name = names[i];
    joints[i].parent = static_cast<int>(i) - 1;
  }
  return Skeleton(std::move(joints));
}

const std::vector<std::string> kVicon = {
    "Hips",          "LeftShoulder", "LeftArm",      "LeftForeArm", "LeftUpLeg", "LeftLeg",
    "RightShoulder", "RightArm",     "RightForeArm", "RightUpLeg",  "RightLeg"};

TEST(JointMap, ResolvesViconNamingAndSkipsTheClavicle) {
  const Skeleton skeleton = rig(kVicon);
  const JointMap map = resolve_joint_map(skeleton);
  EXPECT_EQ(skeleton.name(map.root()), "Hips");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kLShoulder)),
            "LeftArm");  // not LeftShoulder (clavicle)
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kRElbow)), "RightForeArm");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kRHip)), "RightUpLeg");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kLKnee)), "LeftLeg");
  EXPECT_EQ(map.measured().size(), 8u);
}

TEST(JointMap, ResolvesMixamoPrefixes) {
  std::vector<std::string> names;
  for (const std::string& name : kVicon) names.push_back("mixamorig:" + name);
  const Skeleton skeleton = rig(names);
  const JointMap map = resolve_joint_map(skeleton);
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kRShoulder)), "mixamorig:RightArm");
}

TEST(JointMap, ResolvesSmplNaming) {
  const Skeleton skeleton = rig({"Pelvis", "L_Hip", "R_Hip", "L_Knee", "R_Knee", "L_Collar",
                                 "L_Shoulder", "R_Shoulder", "L_Elbow", "R_Elbow"});
  const JointMap map = resolve_joint_map(skeleton);
  EXPECT_EQ(skeleton.name(map.root()), "Pelvis");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kLShoulder)), "L_Shoulder");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kRKnee)), "R_Knee");
}

TEST(JointMap, MissingJointListsWhatTheRigHas) {
  const Skeleton skeleton = rig({"Hips", "Spine", "Head"});
  try {
    resolve_joint_map(skeleton, {}, "odd.bvh");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
    const std::string what = e.what();
    EXPECT_NE(what.find("odd.bvh"), std::string::npos);
    EXPECT_NE(what.find("lshoulder"), std::string::npos);
    EXPECT_NE(what.find("Spine, Head"), std::string::npos);
  }
}

TEST(JointMap, CsvOverridesBuiltInNames) {
  const JointMapOverrides overrides = parse_joint_map_csv(
      "paper_joint,rig_joint\n# comment\n\nlshoulder, UpperArm_L\r\nroot,Body\n", "map.csv");
  EXPECT_EQ(overrides.at("lshoulder"), "UpperArm_L");
  std::vector<std::string> names = kVicon;
  names[0] = "Body";
  names.push_back("UpperArm_L");
  const Skeleton skeleton = rig(names);
  const JointMap map = resolve_joint_map(skeleton, overrides);
  EXPECT_EQ(skeleton.name(map.root()), "Body");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kLShoulder)), "UpperArm_L");
}

TEST(JointMap, CsvErrorsNameTheLine) {
  try {
    parse_joint_map_csv("root,Hips\nelbow,LeftForeArm\n", "map.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("map.csv:2:", 0), 0u) << e.what();
  }
  EXPECT_THROW(parse_joint_map_csv("root,Hips\nroot,Pelvis\n", "m.csv"), Error);
  EXPECT_THROW(parse_joint_map_csv("root\n", "m.csv"), Error);
  EXPECT_THROW(parse_joint_map_csv("root,a,b\n", "m.csv"), Error);
}

TEST(JointMap, PairsSelectionsAcrossRigs) {
  std::vector<std::string> mixamo;
  for (const std::string& name : kVicon) mixamo.push_back("mixamorig:" + name);
  const Skeleton a = rig(kVicon);
  const Skeleton b = rig(mixamo);
  const JointPairing paper = pair_joints(a, b, JointSelection{"paper"});
  ASSERT_EQ(paper.size(), 8);
  EXPECT_EQ(a.name(paper.a[0]), "LeftArm");
  EXPECT_EQ(b.name(paper.b[0]), "mixamorig:LeftArm");
  const JointPairing all = pair_joints(a, b, JointSelection{"all"});
  EXPECT_EQ(all.size(), 10);  // every joint but the root
  const JointPairing list = pair_joints(a, b, JointSelection{"relbow, LeftShoulder"});
  ASSERT_EQ(list.size(), 2);
  EXPECT_EQ(b.name(list.b[1]), "mixamorig:LeftShoulder");
  EXPECT_THROW(pair_joints(a, b, JointSelection{"Tail"}), Error);
  EXPECT_THROW(pair_joints(a, b, JointSelection{" "}), Error);
}

TEST(JointMap, PairsWithOneMapPerRig) {
  // Rig a names its left shoulder UpperArm_L, rig b Arm_L; each map only
  // knows its own rig, so one shared map could not pair them.
  std::vector<std::string> names_a = kVicon;
  std::vector<std::string> names_b = kVicon;
  names_a[2] = "UpperArm_L";
  names_b[2] = "Arm_L";
  names_b[0] = "Pelvis_Root";
  const Skeleton a = rig(names_a);
  const Skeleton b = rig(names_b);
  const JointMapOverrides map_a = {{"lshoulder", "UpperArm_L"}};
  const JointMapOverrides map_b = {{"lshoulder", "Arm_L"}, {"root", "Pelvis_Root"}};
  const JointPairing paper =
      pair_joints(a, b, JointSelection{"paper"}, map_a, map_b, "a.bvh", "b.bvh");
  ASSERT_EQ(paper.size(), 8);
  EXPECT_EQ(paper.names[0], "lshoulder");
  EXPECT_EQ(a.name(paper.a[0]), "UpperArm_L");
  EXPECT_EQ(b.name(paper.b[0]), "Arm_L");
  EXPECT_EQ(b.name(paper.root_b), "Pelvis_Root");
  // Each map applies to its own rig only: a's map on b finds no UpperArm_L
  // there, and the error names b's file.
  try {
    pair_joints(a, b, JointSelection{"paper"}, map_a, map_a, "a.bvh", "b.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
    EXPECT_EQ(e.path(), "b.bvh");
  }
  // The one-map form is the two-map form with the same map twice.
  const JointPairing shared = pair_joints(a, a, JointSelection{"paper"}, map_a);
  const JointPairing twice =
      pair_joints(a, a, JointSelection{"paper"}, map_a, map_a, "first clip", "second clip");
  EXPECT_EQ(shared.a, twice.a);
  EXPECT_EQ(shared.b, twice.b);
  // The root of "all" comes from each rig's own map as well.
  const JointPairing all = pair_joints(a, b, JointSelection{"all"}, map_a, map_b, "a.bvh", "b.bvh");
  EXPECT_EQ(b.name(all.root_b), "Pelvis_Root");
}

}  // namespace
}  // namespace motionsim

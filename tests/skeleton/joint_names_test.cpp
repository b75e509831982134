#include "motionsim/skeleton/joint_names.h"

#include <gtest/gtest.h>

namespace motionsim {
namespace {

using Tokens = std::vector<std::string>;

TEST(JointNames, TokensSplitAtSeparatorsCamelCaseDigitsAndNamespaces) {
  EXPECT_EQ(tokenize_joint_name("LeftUpLeg"), (Tokens{"left", "up", "leg"}));
  EXPECT_EQ(tokenize_joint_name("mixamorig:RightForeArm"), (Tokens{"right", "fore", "arm"}));
  EXPECT_EQ(tokenize_joint_name("Character1:LeftArm"), (Tokens{"left", "arm"}));
  EXPECT_EQ(tokenize_joint_name("DEF-upper_arm.L.001"),
            (Tokens{"def", "upper", "arm", "l", "001"}));
  EXPECT_EQ(tokenize_joint_name("Bip01 L Thigh"), (Tokens{"bip", "01", "l", "thigh"}));
  EXPECT_EQ(tokenize_joint_name("Bip01_R_Calf"), (Tokens{"bip", "01", "r", "calf"}));
  EXPECT_EQ(tokenize_joint_name("LThigh"), (Tokens{"l", "thigh"}));
  EXPECT_EQ(tokenize_joint_name("lShldr"), (Tokens{"l", "shldr"}));
  EXPECT_EQ(tokenize_joint_name("LHipJoint"), (Tokens{"l", "hip", "joint"}));
  EXPECT_EQ(tokenize_joint_name("m_avg_L_Knee"), (Tokens{"m", "avg", "l", "knee"}));
  EXPECT_EQ(tokenize_joint_name("grp|rig|upperarm_twist_01_l"),
            (Tokens{"upperarm", "twist", "01", "l"}));
  EXPECT_EQ(tokenize_joint_name("joint_07"), (Tokens{"joint", "07"}));
  EXPECT_TRUE(tokenize_joint_name("").empty());
  EXPECT_TRUE(tokenize_joint_name("::--__").empty());
}

TEST(JointNames, SideAndPhraseAtEitherEndOrInTheMiddle) {
  const auto check = [](const char* name, JointSide side, const char* phrase) {
    const JointNameParse parse = parse_joint_name(name);
    EXPECT_EQ(parse.side, side) << name;
    EXPECT_EQ(parse.phrase, phrase) << name;
  };
  check("LeftArm", JointSide::kLeft, "arm");
  check("UpperArm_R", JointSide::kRight, "upperarm");
  check("DEF-thigh.L", JointSide::kLeft, "thigh");
  check("ORG-shin.R", JointSide::kRight, "shin");
  check("Bip01 L Forearm", JointSide::kLeft, "forearm");
  check("thigh_l", JointSide::kLeft, "thigh");
  check("calf_r", JointSide::kRight, "calf");
  check("lShldr", JointSide::kLeft, "shldr");
  check("RIGHTUPLEG", JointSide::kRight, "upleg");
  check("left_knee", JointSide::kLeft, "knee");
  check("Hips", JointSide::kNone, "hips");
  check("joint_Root", JointSide::kNone, "root");
  check("joint_12", JointSide::kNone, "");
  check("L_Hand_R", JointSide::kNone, "hand");  // two sides: no side
}

TEST(JointNames, ConventionWordsAndTheirTraps) {
  const auto part = [](const char* name) -> std::optional<JointPart> {
    const std::optional<JointNameMatch> m = match_joint_name(parse_joint_name(name));
    return m ? std::optional<JointPart>(m->part) : std::nullopt;
  };
  const auto rank = [](const char* name) { return match_joint_name(parse_joint_name(name))->rank; };
  EXPECT_EQ(part("LeftArm"), JointPart::kShoulder);
  EXPECT_EQ(part("LeftUpperArm"), JointPart::kShoulder);
  EXPECT_EQ(part("upperarm_l"), JointPart::kShoulder);
  EXPECT_EQ(part("L_Shoulder"), JointPart::kShoulder);
  EXPECT_EQ(part("RightForeArm"), JointPart::kElbow);
  EXPECT_EQ(part("lowerarm_r"), JointPart::kElbow);
  EXPECT_EQ(part("R_Elbow"), JointPart::kElbow);
  EXPECT_EQ(part("RightUpLeg"), JointPart::kHip);
  EXPECT_EQ(part("UpperLeg_L"), JointPart::kHip);
  EXPECT_EQ(part("DEF-thigh.R"), JointPart::kHip);
  EXPECT_EQ(part("L_Hip"), JointPart::kHip);
  EXPECT_EQ(part("LeftLeg"), JointPart::kKnee);
  EXPECT_EQ(part("LowerLeg_R"), JointPart::kKnee);
  EXPECT_EQ(part("Bip01_L_Calf"), JointPart::kKnee);
  EXPECT_EQ(part("DEF-shin.L"), JointPart::kKnee);
  EXPECT_EQ(part("Hips"), JointPart::kRoot);
  EXPECT_EQ(part("Bip01 Pelvis"), JointPart::kRoot);
  // A shoulder word ranks below every arm word (the clavicle on Vicon,
  // Mixamo, Unity, Rigify and Bandai rigs), a sided hip below every thigh
  // word (CMU's LHipJoint above LeftUpLeg).
  EXPECT_GT(rank("LeftShoulder"), rank("LeftArm"));
  EXPECT_GT(rank("LeftArm"), rank("UpperArm_L"));
  EXPECT_GT(rank("LHipJoint"), rank("LeftUpLeg"));
  // Not paper joints: a ground root, twist and roll bones, a sideless limb,
  // a sided pelvis bone, numbered joints.
  EXPECT_FALSE(part("joint_Root"));
  EXPECT_FALSE(part("upperarm_twist_01_l"));
  EXPECT_FALSE(part("LeftArmRoll"));
  EXPECT_FALSE(part("UpperArm"));
  EXPECT_FALSE(part("DEF-pelvis.L"));
  EXPECT_FALSE(part("joint_03"));
  EXPECT_FALSE(part("LeftHandThumb1"));
}

}  // namespace
}  // namespace motionsim

#include "motionsim/synth/human_skeleton.h"

#include <string>
#include <vector>

namespace motionsim {
namespace {

// Rough adult proportions (about 175 cm tall), in cm. The leg chain adds up
// to kHumanStandingHipHeightCm: hip drop 3 + thigh 43 + shin 42 + ankle 6.
constexpr double kHipDrop = 3.0, kHipHalfWidth = 9.0, kThigh = 43.0, kShin = 42.0;
constexpr double kAnkleHeight = 6.0, kFootLength = 13.0, kToeLength = 6.0;
constexpr double kUpperArm = 28.0, kForeArm = 25.0, kHand = 18.0, kClavicle = 15.0;
static_assert(kHipDrop + kThigh + kShin + kAnkleHeight == kHumanStandingHipHeightCm);

const std::vector<Channel> kRootChannels = {Channel::kXposition, Channel::kYposition,
                                            Channel::kZposition, Channel::kZrotation,
                                            Channel::kXrotation, Channel::kYrotation};
const std::vector<Channel> kRotationChannels = {Channel::kZrotation, Channel::kXrotation,
                                                Channel::kYrotation};
// The elbows as on the BCU rig (FBX eEulerYZX): R = Rx(x) Rz(z) Ry(y), z locked.
const std::vector<Channel> kElbowChannels = {Channel::kXrotation, Channel::kZrotation,
                                             Channel::kYrotation};

JointDesc joint(std::string name, HumanJoint parent, const Eigen::Vector3d& offset) {
  JointDesc desc;
  desc.name = std::move(name);
  desc.parent = static_cast<int>(parent);
  desc.rest_offset = offset;
  desc.euler_order = EulerOrder::kZXY;
  desc.channels = kRotationChannels;
  return desc;
}

std::vector<JointDesc> human_joints() {
  std::vector<JointDesc> joints;
  JointDesc hips;
  hips.name = "Hips";
  hips.euler_order = EulerOrder::kZXY;
  hips.channels = kRootChannels;
  joints.push_back(hips);
  joints.push_back(joint("Spine", HumanJoint::kHips, {0, 10, 0}));
  joints.push_back(joint("Spine1", HumanJoint::kSpine, {0, 15, 0}));
  joints.push_back(joint("Neck", HumanJoint::kSpine1, {0, 22, 0}));
  joints.push_back(joint("Head", HumanJoint::kNeck, {0, 10, 1}));
  joints.back().end_site = Eigen::Vector3d(0, 18, 0);
  // Arms, left side +X, then the same mirrored.
  for (const double side : {1.0, -1.0}) {
    const std::string prefix = side > 0 ? "Left" : "Right";
    const int base =
        static_cast<int>(side > 0 ? HumanJoint::kLeftShoulder : HumanJoint::kRightShoulder);
    joints.push_back(joint(prefix + "Shoulder", HumanJoint::kSpine1, {side * 3.0, 19, 0}));
    joints.push_back(
        joint(prefix + "Arm", static_cast<HumanJoint>(base), {side * kClavicle, 0, 0}));
    joints.push_back(
        joint(prefix + "ForeArm", static_cast<HumanJoint>(base + 1), {side * kUpperArm, 0, 0}));
    joints.back().euler_order = EulerOrder::kXZY;
    joints.back().channels = kElbowChannels;
    joints.push_back(
        joint(prefix + "Hand", static_cast<HumanJoint>(base + 2), {side * kForeArm, 0, 0}));
    joints.back().end_site = Eigen::Vector3d(side * kHand, 0, 0);
  }
  for (const double side : {1.0, -1.0}) {
    const std::string prefix = side > 0 ? "Left" : "Right";
    const int base = static_cast<int>(side > 0 ? HumanJoint::kLeftUpLeg : HumanJoint::kRightUpLeg);
    joints.push_back(
        joint(prefix + "UpLeg", HumanJoint::kHips, {side * kHipHalfWidth, -kHipDrop, 0}));
    joints.push_back(joint(prefix + "Leg", static_cast<HumanJoint>(base), {0, -kThigh, 0}));
    joints.push_back(joint(prefix + "Foot", static_cast<HumanJoint>(base + 1), {0, -kShin, 0}));
    joints.push_back(joint(prefix + "ToeBase", static_cast<HumanJoint>(base + 2),
                           {0, -kAnkleHeight, kFootLength}));
    joints.back().end_site = Eigen::Vector3d(0, 0, kToeLength);
  }
  return joints;
}

}  // namespace

bool is_locked_human_channel(int joint, int axis) {
  const auto j = static_cast<HumanJoint>(joint);
  if (j == HumanJoint::kLeftForeArm || j == HumanJoint::kRightForeArm) return axis == 2;
  if (j == HumanJoint::kLeftLeg || j == HumanJoint::kRightLeg) return axis != 0;
  return false;
}

std::shared_ptr<const Skeleton> make_human_skeleton() {
  static const std::shared_ptr<const Skeleton> skeleton =
      std::make_shared<const Skeleton>(human_joints(), "synthetic human skeleton");
  return skeleton;
}

}  // namespace motionsim

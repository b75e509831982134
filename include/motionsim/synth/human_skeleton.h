#pragma once
// The standard human skeleton of the synthetic data set.
//
// 21 joints with Vicon/CMU names, so that resolve_joint_map() finds all nine
// paper joints without a map: Hips (root, 6 channels), Spine, Spine1, Neck,
// Head, Left/RightShoulder (the clavicle), Left/RightArm, Left/RightForeArm,
// Left/RightHand, Left/RightUpLeg, Left/RightLeg, Left/RightFoot,
// Left/RightToeBase. Lengths in centimetres, Y up, the character faces +Z
// with its left side towards +X (T-pose: arms along +/-X). Every joint uses
// EulerOrder::kZXY; End Sites sit on the head, hands and toes.
//
// Rotation conventions of the rest pose, useful when reading the curves:
// positive X bends the spine forward, moves a thigh backwards and flexes a
// knee; positive Y turns the body to its left; the right side mirrors the
// left as (x, y, z) -> (x, -y, -z).

#include <memory>

#include "motionsim/core/skeleton.h"

namespace motionsim {

// Joint indices of make_human_skeleton(), parents before children.
enum class HumanJoint : int {
  kHips,
  kSpine,
  kSpine1,
  kNeck,
  kHead,
  kLeftShoulder,
  kLeftArm,
  kLeftForeArm,
  kLeftHand,
  kRightShoulder,
  kRightArm,
  kRightForeArm,
  kRightHand,
  kLeftUpLeg,
  kLeftLeg,
  kLeftFoot,
  kLeftToeBase,
  kRightUpLeg,
  kRightLeg,
  kRightFoot,
  kRightToeBase,
};
inline constexpr int kHumanJointCount = 21;

// Standing height of the Hips above the floor with straight legs and flat
// feet (thigh + shin + ankle height), in cm.
inline constexpr double kHumanStandingHipHeightCm = 94.0;

// One shared immutable instance.
std::shared_ptr<const Skeleton> make_human_skeleton();

}  // namespace motionsim

#pragma once
// The standard human skeleton of the synthetic data set.
//
// 21 joints with Vicon/CMU names, so that resolve_joint_map() finds all nine
// paper joints without a map: Hips (root, 6 channels), Spine, Spine1, Neck,
// Head, Left/RightShoulder (the clavicle), Left/RightArm, Left/RightForeArm,
// Left/RightHand, Left/RightUpLeg, Left/RightLeg, Left/RightFoot,
// Left/RightToeBase. Lengths in centimetres, Y up, the character faces +Z
// with its left side towards +X (T-pose: arms along +/-X). Every joint uses
// EulerOrder::kZXY except the elbows (Left/RightForeArm), which use
// EulerOrder::kXZY like the BCU rig's elbows (FBX eEulerYZX); End Sites sit
// on the head, hands and toes.
//
// Hinges, as on the BCU rig: an elbow turns about X (twist) and Y (flexion)
// with its Z channel locked, a knee about X only with Y and Z locked. Locked
// channels are exactly 0 in every frame of every take (no offset, no noise),
// so the paper's low-amplitude rule applies to them.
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

// Whether Euler channel `axis` (0 = X, 1 = Y, 2 = Z) of `joint` is locked
// (see above): the elbows' Z, the knees' Y and Z.
bool is_locked_human_channel(int joint, int axis);

// One shared immutable instance.
std::shared_ptr<const Skeleton> make_human_skeleton();

}  // namespace motionsim

#pragma once
// Anatomical setters for SynthPose, so that movement code reads as "flex the
// left knee 40 degrees" rather than as raw ZXY channel values.
//
// Angles in degrees, always stated for the left side; the right side is
// written mirrored, (x, y, z) -> (x, -y, -z), which is the exact reflection
// of a rotation through the body's sagittal plane (X -> -X).

#include "motionsim/synth/movement.h"

namespace motionsim::detail {

enum class Side : int { kLeft = 1, kRight = -1 };

inline int joint_index(HumanJoint joint) { return static_cast<int>(joint); }

inline void set_joint(SynthPose& pose, HumanJoint joint, double x, double y, double z) {
  pose.joint[joint_index(joint)].xyz_deg = Eigen::Vector3d(x, y, z);
}

// `left_joint` names the left joint; for Side::kRight its mirror is set.
inline void set_sided(SynthPose& pose, Side side, HumanJoint left_joint, double x, double y,
                      double z) {
  int index = joint_index(left_joint);
  if (side == Side::kRight) {
    index += 4;   // in both the arm and the leg block, right = left + 4
    y = 0.0 - y;  // 0.0 - 0.0 is +0.0: a locked channel stays +0
    z = 0.0 - z;
  }
  pose.joint[index].xyz_deg = Eigen::Vector3d(x, y, z);
}

struct LegAngles {
  double hip_flex = 3;    // thigh forward
  double hip_abduct = 0;  // thigh outward
  double hip_twist = 0;   // toes outward
  double knee_flex = 3;
  double ankle_dorsi = 0;  // toes up; negative points the foot
  double toe_extend = 0;   // toes bent up
};

// Positive X moves a thigh backwards (the rest thigh points down -Y), so hip
// flexion is negative X; knee flexion is positive X; dorsiflexion negative X.
inline void set_leg(SynthPose& pose, Side side, const LegAngles& leg) {
  set_sided(pose, side, HumanJoint::kLeftUpLeg, -leg.hip_flex, leg.hip_twist, leg.hip_abduct);
  set_sided(pose, side, HumanJoint::kLeftLeg, leg.knee_flex, 0, 0);
  set_sided(pose, side, HumanJoint::kLeftFoot, -leg.ankle_dorsi, 0, 0);
  set_sided(pose, side, HumanJoint::kLeftToeBase, -leg.toe_extend, 0, 0);
}

struct ArmAngles {
  double clavicle_raise = 0;
  double shoulder_flex = 3;    // arm forward (180: overhead through the front)
  double shoulder_abduct = 8;  // arm out to the side (90: T-pose)
  double shoulder_twist =
      0;  // about the upper arm; -90 turns the elbow's bend upwards when abducted
  double elbow_flex = 12;
  double elbow_twist = 0;  // about the upper arm's axis, turning the bent forearm (positive: hand
                           // towards +Z for a T-pose)
  double wrist_flex = 0;
};

// With R = Rz(abduct - 90) Rx(twist) Ry(-flex) the left upper arm (rest
// along +X) points along (sin(abd) cos(flex), -cos(abd) cos(flex), sin(flex)):
// spherical coordinates about the hanging arm. The elbow is a hinge with
// two axes, as on the BCU rig: R = Rx(twist) Ry(-flex) (order XZY, Z locked
// at 0): it bends about the upper arm's local Y, towards the front for a
// hanging arm, and the bent forearm turns about the upper arm's axis.
inline void set_arm(SynthPose& pose, Side side, const ArmAngles& arm) {
  set_sided(pose, side, HumanJoint::kLeftShoulder, 0, 0, arm.clavicle_raise);
  set_sided(pose, side, HumanJoint::kLeftArm, arm.shoulder_twist, -arm.shoulder_flex,
            arm.shoulder_abduct - 90.0);
  set_sided(pose, side, HumanJoint::kLeftForeArm, arm.elbow_twist, -arm.elbow_flex, 0);
  set_sided(pose, side, HumanJoint::kLeftHand, 0, 0, -arm.wrist_flex);
}

struct TrunkAngles {
  double flex = 2;     // forward bend, split over Spine and Spine1
  double lateral = 0;  // bend towards the left
  double twist = 0;    // turn the chest to the left
  double neck_flex = 0;
  double head_flex = 0;  // positive looks down
  double head_turn = 0;  // positive looks left
  double head_tilt = 0;  // positive tilts towards the left
};

inline void set_trunk(SynthPose& pose, const TrunkAngles& trunk) {
  set_joint(pose, HumanJoint::kSpine, 0.5 * trunk.flex, 0.5 * trunk.twist, -0.5 * trunk.lateral);
  set_joint(pose, HumanJoint::kSpine1, 0.5 * trunk.flex, 0.5 * trunk.twist, -0.5 * trunk.lateral);
  set_joint(pose, HumanJoint::kNeck, trunk.neck_flex, 0.4 * trunk.head_turn,
            -0.4 * trunk.head_tilt);
  set_joint(pose, HumanJoint::kHead, trunk.head_flex, 0.6 * trunk.head_turn,
            -0.6 * trunk.head_tilt);
}

// Pelvis orientation: pitch forward, yaw to the left, roll towards the left
// (positive Z tilts the up axis towards -X, the right, so roll is negated).
inline void set_pelvis(SynthPose& pose, double pitch, double yaw, double roll) {
  set_joint(pose, HumanJoint::kHips, pitch, yaw, -roll);
}

}  // namespace motionsim::detail

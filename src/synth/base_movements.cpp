// The base movements. Numbers are joint angles in degrees and distances in
// cm, chosen by eye from gait and sports biomechanics figures (hip range
// about -10..25 degrees in walking, swing-phase knee flexion about 60, and so
// on); they only need to look plausible and differ clearly between movements.
#include "base_movements.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "curves.h"
#include "pose_builder.h"
#include "random.h"

namespace motionsim::detail {
namespace {

using std::numbers::pi;

// Breathing: a small trunk motion so that no movement is ever exactly still.
double breathing(double u) { return 1.0 * std::sin(kTwoPi * 3.0 * u); }

// One leg of a walking (`run` = 0) or running (`run` = 1) gait at `phase`
// (radians): heel strike at pi/2, stance to 3pi/2 (toe off), then swing.
LegAngles gait_leg(double phase, double run) {
  LegAngles leg;
  leg.hip_flex = 7.5 + 4.5 * run + (17.5 + 12.5 * run) * std::sin(phase);
  leg.knee_flex = 5 + 15 * run + (55 + 20 * run) * bump(phase + 0.3 + 0.1 * run, 3.0 - 0.5 * run) +
                  (12 + 3 * run) * bump(phase - pi / 2 - 0.6, 4.0);
  leg.ankle_dorsi =
      10 * bump(phase - pi + 0.3 * run, 2.0) - (15 + 5 * run) * bump(phase + pi / 2 + 0.2, 6.0);
  leg.toe_extend = 20 * bump(phase + pi / 2 + 0.35, 6.0);
  return leg;
}

ArmAngles gait_arm(double phase, double run) {
  ArmAngles arm;
  arm.shoulder_flex = 3 + 2 * run + (15 + 15 * run) * std::sin(phase);
  arm.shoulder_abduct = 8 + 4 * run;
  arm.elbow_flex = 18 + 67 * run + (8 + 2 * run) * std::sin(phase);
  return arm;
}

SynthPose gait_pose(double u, double cycles, double run, double stride_cm) {
  SynthPose pose;
  const double p = kTwoPi * cycles * u;
  set_leg(pose, Side::kLeft, gait_leg(p, run));
  set_leg(pose, Side::kRight, gait_leg(p + pi, run));
  // Each arm swings with the opposite leg.
  set_arm(pose, Side::kLeft, gait_arm(p + pi, run));
  set_arm(pose, Side::kRight, gait_arm(p, run));
  TrunkAngles trunk;
  trunk.flex = 2 + 5 * run + 0.5 * breathing(u);
  trunk.twist = (8 + 4 * run) * std::sin(p);  // the chest counter-rotates against the pelvis
  trunk.head_turn = -3 * std::sin(p);
  trunk.head_flex = 3 + 2 * run;
  set_trunk(pose, trunk);
  set_pelvis(pose, 3 + 5 * run + 1.5 * std::cos(2 * p), -(5 + 1 * run) * std::sin(p),
             2 * std::cos(p));
  // Forward speed dips slightly at each double support.
  pose.root_cm = Eigen::Vector3d(2 * std::sin(p), run * 5 * bump(2 * p + 1.0, 4.0),
                                 stride_cm * cycles * u - 2 * std::sin(2 * p) / (1 + run));
  return pose;
}

}  // namespace

SynthPose walk_pose(double u) { return gait_pose(u, 2, 0, 130); }
SynthPose jog_pose(double u) { return gait_pose(u, 3, 1, 240); }

SynthPose jump_pose(double u) {
  SynthPose pose;
  LegAngles leg;
  leg.hip_flex = keyframes({{0, 3},
                            {0.12, 10},
                            {0.3, 65},
                            {0.4, 5},
                            {0.46, -5},
                            {0.55, 25},
                            {0.64, 10},
                            {0.72, 50},
                            {0.85, 15},
                            {1, 3}},
                           u);
  leg.knee_flex = keyframes({{0, 3},
                             {0.12, 15},
                             {0.3, 95},
                             {0.4, 10},
                             {0.46, 5},
                             {0.55, 45},
                             {0.64, 10},
                             {0.72, 75},
                             {0.85, 20},
                             {1, 3}},
                            u);
  leg.ankle_dorsi = keyframes({{0, 0},
                               {0.12, 5},
                               {0.3, 28},
                               {0.4, -30},
                               {0.46, -35},
                               {0.55, -10},
                               {0.64, -20},
                               {0.72, 25},
                               {0.85, 8},
                               {1, 0}},
                              u);
  leg.toe_extend = 25 * window(0.36, 0.42, 0.04, u);
  leg.hip_abduct = 4;
  set_leg(pose, Side::kLeft, leg);
  set_leg(pose, Side::kRight, leg);
  ArmAngles arm;
  arm.shoulder_flex = keyframes({{0, 5},
                                 {0.12, 0},
                                 {0.3, -45},
                                 {0.4, 150},
                                 {0.46, 165},
                                 {0.55, 120},
                                 {0.64, 60},
                                 {0.72, 30},
                                 {0.85, 10},
                                 {1, 5}},
                                u);
  arm.elbow_flex =
      keyframes({{0, 15}, {0.3, 20}, {0.4, 10}, {0.55, 30}, {0.72, 40}, {0.85, 20}, {1, 15}}, u);
  arm.shoulder_abduct = 10 + 10 * window(0.38, 0.6, 0.1, u);
  set_arm(pose, Side::kLeft, arm);
  set_arm(pose, Side::kRight, arm);
  TrunkAngles trunk;
  trunk.flex = keyframes({{0, 2},
                          {0.12, 5},
                          {0.3, 25},
                          {0.4, -5},
                          {0.46, -8},
                          {0.55, 5},
                          {0.72, 20},
                          {0.85, 5},
                          {1, 2}},
                         u) +
               0.5 * breathing(u);
  trunk.head_flex = keyframes({{0, 3}, {0.3, -10}, {0.46, -15}, {0.72, 10}, {1, 3}}, u);
  set_trunk(pose, trunk);
  const double pitch = keyframes({{0, 2},
                                  {0.12, 5},
                                  {0.3, 30},
                                  {0.4, 5},
                                  {0.46, 0},
                                  {0.55, 8},
                                  {0.64, 5},
                                  {0.72, 25},
                                  {0.85, 8},
                                  {1, 2}},
                                 u);
  set_pelvis(pose, pitch, 0, 0);
  // Ballistic flight: a parabola from take-off to landing.
  const double t = (u - 0.54) / 0.11;
  pose.root_cm = Eigen::Vector3d(0, 45 * std::max(0.0, 1 - t * t), 40 * smoothstep(0.42, 0.66, u));
  return pose;
}

SynthPose squat_pose(double u) {
  SynthPose pose;
  // Depth 0..1, two repetitions, a little quicker down than up.
  const double w = kTwoPi * 2 * u;
  const double depth = 0.5 * (1 - std::cos(w + 0.25 * std::sin(w)));
  LegAngles leg;
  leg.hip_flex = 4 + 96 * depth;
  leg.knee_flex = 4 + 112 * depth;
  leg.ankle_dorsi = 30 * depth;
  leg.hip_abduct = 6 + 8 * depth;
  leg.hip_twist = 8;
  set_leg(pose, Side::kLeft, leg);
  set_leg(pose, Side::kRight, leg);
  ArmAngles arm;
  arm.shoulder_flex = 5 + 80 * depth;
  arm.shoulder_abduct = 8 + 6 * depth;
  arm.elbow_flex = 15 - 10 * depth;
  set_arm(pose, Side::kLeft, arm);
  set_arm(pose, Side::kRight, arm);
  TrunkAngles trunk;
  trunk.flex = 2 + 14 * depth + 0.5 * breathing(u);
  trunk.head_flex = 5 - 20 * depth;
  set_trunk(pose, trunk);
  set_pelvis(pose, 3 + 30 * depth, 0, 0);
  pose.root_cm = Eigen::Vector3d(1.5 * std::sin(kTwoPi * u), 0, -8 * depth);
  return pose;
}

SynthPose kick_pose(double u) {
  SynthPose pose;
  LegAngles kick;
  kick.hip_flex = keyframes(
      {{0, 3}, {0.15, 15}, {0.3, 75}, {0.42, 85}, {0.52, 80}, {0.65, 55}, {0.8, 15}, {1, 3}}, u);
  kick.knee_flex = keyframes(
      {{0, 3}, {0.15, 30}, {0.3, 110}, {0.42, 15}, {0.52, 25}, {0.65, 100}, {0.8, 20}, {1, 3}}, u);
  kick.ankle_dorsi = keyframes(
      {{0, 0}, {0.15, -10}, {0.3, -25}, {0.42, -40}, {0.52, -30}, {0.65, -15}, {0.8, 0}, {1, 0}},
      u);
  set_leg(pose, Side::kRight, kick);
  LegAngles support;
  support.hip_flex =
      keyframes({{0, 3}, {0.15, 8}, {0.3, 12}, {0.42, 10}, {0.65, 10}, {0.8, 6}, {1, 3}}, u);
  support.knee_flex =
      keyframes({{0, 3}, {0.15, 12}, {0.3, 18}, {0.42, 15}, {0.65, 16}, {0.8, 10}, {1, 3}}, u);
  support.ankle_dorsi = 8 * window(0.2, 0.7, 0.1, u);
  set_leg(pose, Side::kLeft, support);
  const double guard = window(0.12, 0.82, 0.12, u);
  const double extension = bump((u - 0.44) * kTwoPi * 2.5, 2.0) * window(0.3, 0.58, 0.05, u);
  for (const Side side : {Side::kLeft, Side::kRight}) {
    ArmAngles arm;
    arm.shoulder_flex = 5 + 30 * guard + (side == Side::kLeft ? 20 : -15) * extension;
    arm.shoulder_abduct = 8 + 17 * guard;
    arm.elbow_flex = 15 + 85 * guard;
    set_arm(pose, side, arm);
  }
  TrunkAngles trunk;
  trunk.flex =
      keyframes(
          {{0, 2}, {0.15, 0}, {0.3, -5}, {0.42, -12}, {0.52, -10}, {0.65, -3}, {0.8, 1}, {1, 2}},
          u) +
      0.5 * breathing(u);
  trunk.twist = 10 * extension;
  set_trunk(pose, trunk);
  const double pitch = keyframes(
      {{0, 2}, {0.15, -2}, {0.3, -8}, {0.42, -15}, {0.52, -12}, {0.65, -5}, {0.8, 0}, {1, 2}}, u);
  set_pelvis(pose, pitch, -8 * extension, 3 * guard);
  // Weight onto the left leg, then the kicking foot lands a step ahead.
  pose.root_cm = Eigen::Vector3d(4 * guard, 0, 15 * smoothstep(0.62, 0.92, u));
  return pose;
}

SynthPose wave_pose(double u) {
  SynthPose pose;
  const double raised = window(0.2, 0.8, 0.15, u);
  const double waving = window(0.3, 0.72, 0.06, u);
  const double swing = std::sin(kTwoPi * 5 * u);
  ArmAngles right;
  right.clavicle_raise = 10 * raised;
  right.shoulder_abduct = 10 + 95 * raised;
  right.shoulder_flex = 3 + 15 * raised;
  right.shoulder_twist = -85 * raised + 12 * waving * swing;
  right.elbow_flex = 12 + 78 * raised + 20 * waving * swing;
  right.wrist_flex = 10 * waving * std::sin(kTwoPi * 5 * u - 0.8);
  set_arm(pose, Side::kRight, right);
  ArmAngles left;
  left.shoulder_flex = 3 + 3 * std::sin(kTwoPi * u);
  left.elbow_flex = 12 + 5 * raised;
  set_arm(pose, Side::kLeft, left);
  LegAngles leg;
  leg.knee_flex = 3 + 3 * raised;
  leg.hip_flex = 3 + 2 * raised;
  leg.hip_abduct = 3;
  set_leg(pose, Side::kLeft, leg);
  leg.knee_flex = 3 + 8 * raised;
  leg.hip_flex = 3 + 6 * raised;
  set_leg(pose, Side::kRight, leg);
  TrunkAngles trunk;
  trunk.flex = 1 + 0.5 * breathing(u);
  trunk.lateral = 5 * raised + 1.5 * waving * swing;
  trunk.head_tilt = -4 * raised;
  trunk.head_turn = -10 * raised;
  set_trunk(pose, trunk);
  set_pelvis(pose, 2, -6 * raised, -2 * raised);
  pose.root_cm = Eigen::Vector3d(-3 * raised, 0, 0);
  return pose;
}

SynthPose reach_pose(double u) {
  SynthPose pose;
  const double pitch =
      keyframes({{0, 2}, {0.25, 35}, {0.4, 40}, {0.55, 10}, {0.72, 0}, {0.85, 0}, {1, 2}}, u);
  set_pelvis(pose, pitch, 0, 0);
  LegAngles leg;
  leg.hip_flex = pitch + 1;  // thighs stay about vertical while the body bends
  leg.knee_flex =
      keyframes({{0, 3}, {0.25, 12}, {0.4, 15}, {0.55, 5}, {0.72, 2}, {0.85, 2}, {1, 3}}, u);
  leg.ankle_dorsi =
      keyframes({{0, 0}, {0.25, 8}, {0.4, 10}, {0.55, 0}, {0.72, -22}, {0.85, -5}, {1, 0}}, u);
  leg.toe_extend = 30 * window(0.64, 0.8, 0.07, u);
  set_leg(pose, Side::kLeft, leg);
  set_leg(pose, Side::kRight, leg);
  ArmAngles right;
  right.shoulder_flex =
      keyframes({{0, 5}, {0.25, 95}, {0.4, 110}, {0.55, 140}, {0.72, 170}, {0.85, 120}, {1, 5}}, u);
  right.shoulder_abduct =
      keyframes({{0, 8}, {0.25, 10}, {0.4, 12}, {0.55, 15}, {0.72, 15}, {0.85, 12}, {1, 8}}, u);
  right.elbow_flex =
      keyframes({{0, 15}, {0.25, 5}, {0.4, 5}, {0.55, 10}, {0.72, 5}, {0.85, 40}, {1, 15}}, u);
  right.clavicle_raise = 12 * window(0.55, 0.8, 0.1, u);
  set_arm(pose, Side::kRight, right);
  ArmAngles left;
  left.shoulder_flex =
      keyframes({{0, 5}, {0.25, 20}, {0.4, 25}, {0.55, 15}, {0.72, 10}, {0.85, 8}, {1, 5}}, u);
  left.shoulder_abduct = 8 + 12 * window(0.2, 0.5, 0.1, u);
  left.elbow_flex = keyframes({{0, 15}, {0.25, 30}, {0.4, 30}, {0.55, 20}, {0.72, 15}, {1, 15}}, u);
  set_arm(pose, Side::kLeft, left);
  TrunkAngles trunk;
  trunk.flex =
      keyframes({{0, 2}, {0.25, 20}, {0.4, 25}, {0.55, 5}, {0.72, -5}, {0.85, -3}, {1, 2}}, u) +
      0.5 * breathing(u);
  trunk.twist = keyframes({{0, 0}, {0.25, 10}, {0.4, 12}, {0.55, 5}, {0.72, 0}, {1, 0}}, u);
  trunk.head_flex =
      keyframes({{0, 3}, {0.25, 10}, {0.4, 5}, {0.55, -10}, {0.72, -25}, {0.85, -5}, {1, 3}}, u);
  set_trunk(pose, trunk);
  // The hips move back to balance the forward bend.
  pose.root_cm = Eigen::Vector3d(
      0, 0, keyframes({{0, 0}, {0.25, -5}, {0.4, -6}, {0.55, -2}, {0.72, 0}, {1, 0}}, u));
  return pose;
}

SynthPose turn_pose(double u) {
  SynthPose pose;
  const double s = smoothstep(0.08, 0.92, u);
  const double speed = 4 * s * (1 - s);  // 0..1, largest mid-turn
  const double stepping = window(0.1, 0.9, 0.08, u);
  const double p = kTwoPi * 2 * u;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const double lift = stepping * bump(p + (side == Side::kLeft ? -pi / 2 : pi / 2), 3.0);
    LegAngles leg;
    leg.hip_flex = 3 + 28 * lift;
    leg.knee_flex = 3 + 50 * lift;
    leg.ankle_dorsi = -10 * lift;
    leg.hip_twist = (side == Side::kLeft ? 15 : -5) * lift;
    set_leg(pose, side, leg);
    ArmAngles arm;
    arm.shoulder_abduct = 8 + 12 * speed;
    arm.elbow_flex = 15 + 25 * speed;
    arm.shoulder_flex = 3 + (side == Side::kLeft ? -10 : 15) * speed;
    set_arm(pose, side, arm);
  }
  TrunkAngles trunk;
  trunk.flex = 2 + 0.5 * breathing(u);
  trunk.twist = 15 * speed;  // the chest and head lead the turn
  trunk.head_turn = 20 * speed;
  set_trunk(pose, trunk);
  set_pelvis(pose, 3, 180 * s, 0);
  pose.root_cm = Eigen::Vector3d(0, 0, 0);
  return pose;
}

namespace {

// Half-range (degrees) of the secondary motion per joint axis, and the
// constant it is centred on. Chosen so that the measured ranges of the
// paper joints' free channels (`motionsim measure`, docs/synth.md) come near
// those of the BCU takes.
struct SecondaryAxis {
  HumanJoint joint;  // left joint; the right one gets its own curve
  int axis;
  double half_range_deg;
  double centre_deg;
};

constexpr SecondaryAxis kSecondary[] = {
    {HumanJoint::kLeftArm, 0, 35.0, 0.0},       // shoulder twist
    {HumanJoint::kLeftArm, 1, 12.0, 0.0},       // shoulder flexion (sign as authored)
    {HumanJoint::kLeftArm, 2, 18.0, 0.0},       // shoulder abduction
    {HumanJoint::kLeftForeArm, 0, 35.0, 20.0},  // elbow twist
    {HumanJoint::kLeftForeArm, 1, 15.0, 0.0},   // elbow flexion
    {HumanJoint::kLeftUpLeg, 0, 18.0, 0.0},     // hip flexion
    {HumanJoint::kLeftUpLeg, 1, 14.0, 0.0},     // hip twist
    {HumanJoint::kLeftUpLeg, 2, 14.0, 0.0},     // hip abduction
    {HumanJoint::kLeftLeg, 0, 8.0, 10.0},       // knee flexion
};

// A smooth periodic curve in [-1, 1] with 1, 2 and 3 cycles over u, its
// phases and weights fixed by `key`.
double secondary_curve(std::uint64_t key, double u) {
  constexpr double kWeights[] = {0.6, 0.28, 0.12};
  double value = 0.0;
  for (int k = 0; k < 3; ++k) {
    key = splitmix64(key);
    const double phase = kTwoPi * static_cast<double>(key >> 11) * 0x1.0p-53;
    value += kWeights[k] * std::sin(kTwoPi * (k + 1) * u + phase);
  }
  return value;
}

}  // namespace

void add_secondary_motion(SynthPose& pose, int base, double u) {
  for (const SecondaryAxis& s : kSecondary) {
    for (const Side side : {Side::kLeft, Side::kRight}) {
      int joint = joint_index(s.joint);
      if (side == Side::kRight) joint += 4;  // right = left + 4 in the arm and the leg block
      const std::uint64_t key = (static_cast<std::uint64_t>(base) << 16) ^
                                (static_cast<std::uint64_t>(joint) << 4) ^
                                static_cast<std::uint64_t>(s.axis);
      // Right-side values are written mirrored, like every sided angle.
      const double sign = side == Side::kRight && s.axis != 0 ? -1.0 : 1.0;
      // How much this movement uses the axis: 0.1 to 1.9 of the half-range,
      // so that, as in the real takes, some axes of a movement are nearly
      // still and others sweep widely.
      const double use = 0.1 + 1.8 * static_cast<double>(splitmix64(~key) >> 11) * 0x1.0p-53;
      pose.joint[joint].xyz_deg[s.axis] +=
          sign * (s.centre_deg + use * s.half_range_deg * secondary_curve(key, u));
    }
  }
}

}  // namespace motionsim::detail

#include "motionsim/synth/movement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include "base_movements.h"
#include "motionsim/core/error.h"
#include "pose_builder.h"
#include "random.h"

namespace motionsim {
namespace {

using detail::joint_index;

enum Base : int { kWalk, kJog, kJump, kSquat, kKick, kWave, kReach, kTurn };

// A movement: the lower body and root of `lower` with the upper body of
// `upper`, performed `repeats` times within u in [0, 1], optionally mirrored,
// optionally in a lower stance: hips and knees bent by `stance_deg` more
// (hip flexion, knee flexion) throughout, the same curves otherwise, as the
// BCU's Highchair_Movement and Low_Chair_Movements are the same seated
// movement at two seat heights (docs/synth.md).
struct MovementSpec {
  std::string_view name;
  int lower;
  int upper;
  int repeats;
  bool mirrored;
  double stance_hip_deg = 0.0;
  double stance_knee_deg = 0.0;
};

constexpr std::array<MovementSpec, kMaxSyntheticMovements> kMovements = {{
    {"Walk", kWalk, kWalk, 1, false},
    {"Jog", kJog, kJog, 1, false},
    // Three jumps in a row, as the BCU's 3_Jumps: a repeated movement whose
    // takes differ in timing by up to half a jump (path deviation 0.069,
    // largest 0.15) correlates poorly between takes unless aligned, while
    // its poses stay close (docs/synth.md, "Similarity").
    {"ThreeJumps", kJump, kJump, 3, false},
    {"Squat", kSquat, kSquat, 1, false},
    {"Kick", kKick, kKick, 1, false},
    {"Wave", kWave, kWave, 1, false},
    {"Reach", kReach, kReach, 1, false},
    {"Turn", kTurn, kTurn, 1, false},
    // Variants (docs/synth.md). Mirroring a symmetric movement (walk, jog,
    // jump, squat) would only shift its phase, so those get other variants.
    // Wave in a lower stance (hips and knees bent 25 and 35 degrees more): a
    // movement of its own that shares Wave's curves and timing, as
    // Low_Chair_Movements shares Highchair_Movement's; in the default set.
    {"WaveLow", kWave, kWave, 1, false, 25.0, 35.0},
    {"JogFast", kJog, kJog, 2, false},
    {"JumpTwice", kJump, kJump, 2, false},
    {"SquatReach", kSquat, kReach, 1, false},
    {"KickLeft", kKick, kKick, 1, true},
    {"WaveLeft", kWave, kWave, 1, true},
    {"ReachLeft", kReach, kReach, 1, true},
    {"TurnRight", kTurn, kTurn, 1, true},
    {"WalkFast", kWalk, kWalk, 2, false},
    {"SquatFast", kSquat, kSquat, 2, false},
    {"KickTwice", kKick, kKick, 2, false},
    {"WaveTwice", kWave, kWave, 2, false},
    {"ReachTwice", kReach, kReach, 2, false},
    {"TurnFull", kTurn, kTurn, 2, false},
    {"TurnWave", kTurn, kWave, 1, false},
    {"WalkReach", kWalk, kReach, 1, false},
    {"JogWave", kJog, kWave, 1, false},
    {"SquatWave", kSquat, kWave, 1, false},
    {"KickWave", kKick, kWave, 1, false},
    {"TurnReach", kTurn, kReach, 1, false},
    {"KickLeftTwice", kKick, kKick, 2, true},
    {"WaveLeftTwice", kWave, kWave, 2, true},
    {"WalkWaveLeft", kWalk, kWave, 1, true},
    {"JumpReach", kJump, kReach, 1, false},
}};

SynthPose primary_pose(int base, double u) {
  switch (base) {
    case kWalk:
      return detail::walk_pose(u);
    case kJog:
      return detail::jog_pose(u);
    case kJump:
      return detail::jump_pose(u);
    case kSquat:
      return detail::squat_pose(u);
    case kKick:
      return detail::kick_pose(u);
    case kWave:
      return detail::wave_pose(u);
    case kReach:
      return detail::reach_pose(u);
    default:
      return detail::turn_pose(u);
  }
}

void add_posture(SynthPose& pose, int base);

SynthPose base_pose(int base, double u) {
  SynthPose pose = primary_pose(base, u);
  detail::add_secondary_motion(pose, base, u);
  add_posture(pose, base);
  return pose;
}

bool is_upper_body(int joint) {
  return joint >= joint_index(HumanJoint::kSpine) && joint <= joint_index(HumanJoint::kRightHand);
}

// Left <-> right and (x, y, z) -> (x, -y, -z), root x -> -x.
SynthPose mirror(const SynthPose& pose) {
  SynthPose out;
  for (int j = 0; j < kHumanJointCount; ++j) {
    int source = j;
    if (j >= joint_index(HumanJoint::kLeftShoulder) && j <= joint_index(HumanJoint::kLeftHand))
      source = j + 4;
    if (j >= joint_index(HumanJoint::kRightShoulder) && j <= joint_index(HumanJoint::kRightHand))
      source = j - 4;
    if (j >= joint_index(HumanJoint::kLeftUpLeg) && j <= joint_index(HumanJoint::kLeftToeBase))
      source = j + 4;
    if (j >= joint_index(HumanJoint::kRightUpLeg)) source = j - 4;
    const Eigen::Vector3d& a = pose.joint[source].xyz_deg;
    out.joint[j].xyz_deg = Eigen::Vector3d(a.x(), 0.0 - a.y(), 0.0 - a.z());  // +0 stays +0
  }
  out.root_cm = Eigen::Vector3d(-pose.root_cm.x(), pose.root_cm.y(), pose.root_cm.z());
  return out;
}

SynthPose combined_pose(const MovementSpec& spec, double u) {
  SynthPose pose = base_pose(spec.lower, u);
  if (spec.upper != spec.lower) {
    const SynthPose upper = base_pose(spec.upper, u);
    for (int j = 0; j < kHumanJointCount; ++j) {
      if (is_upper_body(j)) pose.joint[j] = upper.joint[j];
    }
  }
  if (spec.stance_hip_deg != 0.0 || spec.stance_knee_deg != 0.0) {
    // As set_leg writes them: hip flexion is -X, knee flexion +X, and the
    // ankle takes up the shank's extra tilt (knee - hip) so the foot stays flat.
    for (const int side : {0, 4}) {
      pose.joint[joint_index(HumanJoint::kLeftUpLeg) + side].xyz_deg.x() -= spec.stance_hip_deg;
      pose.joint[joint_index(HumanJoint::kLeftLeg) + side].xyz_deg.x() += spec.stance_knee_deg;
      pose.joint[joint_index(HumanJoint::kLeftFoot) + side].xyz_deg.x() -=
          spec.stance_knee_deg - spec.stance_hip_deg;
    }
  }
  return pose;
}

// Each base movement's own posture (its variants inherit it): a constant
// per paper-joint axis, U(-P, P) (knee flexion U(0, P)), fixed by the base,
// and one per axis of the two spine joints, U(-T, T). The BCU movements
// differ in posture (sitting, on all fours, standing, bent over), not only in
// how they move, which is what distances see and correlations do not; the
// trunk's posture is what moves the shoulders and elbows in root-relative
// positions (docs/synth.md, "Similarity").
constexpr double kPostureDeg = 15.0;
constexpr double kTrunkPostureDeg = 10.0;

void add_posture(SynthPose& pose, int base) {
  for (const HumanJoint joint :
       {HumanJoint::kLeftArm, HumanJoint::kLeftForeArm, HumanJoint::kLeftUpLeg,
        HumanJoint::kLeftLeg, HumanJoint::kRightArm, HumanJoint::kRightForeArm,
        HumanJoint::kRightUpLeg, HumanJoint::kRightLeg}) {
    const int j = joint_index(joint);
    for (int axis = 0; axis < 3; ++axis) {
      if (is_locked_human_channel(j, axis)) continue;
      const std::uint64_t key = detail::splitmix64((static_cast<std::uint64_t>(base) << 20) ^
                                                   (static_cast<std::uint64_t>(j) << 4) ^
                                                   static_cast<std::uint64_t>(axis) ^ 0x5eedULL);
      const double unit = static_cast<double>(key >> 11) * 0x1.0p-53;
      const bool knee = joint == HumanJoint::kLeftLeg || joint == HumanJoint::kRightLeg;
      pose.joint[j].xyz_deg[axis] += knee ? kPostureDeg * unit : kPostureDeg * (2.0 * unit - 1.0);
    }
  }
  for (const HumanJoint joint : {HumanJoint::kSpine, HumanJoint::kSpine1}) {
    const int j = joint_index(joint);
    for (int axis = 0; axis < 3; ++axis) {
      const std::uint64_t key = detail::splitmix64((static_cast<std::uint64_t>(base) << 20) ^
                                                   (static_cast<std::uint64_t>(j) << 4) ^
                                                   static_cast<std::uint64_t>(axis) ^ 0x7a0bULL);
      const double unit = static_cast<double>(key >> 11) * 0x1.0p-53;
      pose.joint[j].xyz_deg[axis] += kTrunkPostureDeg * (2.0 * unit - 1.0);
    }
  }
}

}  // namespace

std::string synthetic_movement_name(int movement) {
  if (movement < 0 || movement >= kMaxSyntheticMovements) {
    throw_invalid_argument("synthetic movement index " + std::to_string(movement) + " outside 0.." +
                           std::to_string(kMaxSyntheticMovements - 1));
  }
  return std::string(kMovements[movement].name);
}

SynthRepeatability synthetic_movement_repeatability(int movement) {
  synthetic_movement_name(movement);  // range check
  // Per base movement, from the per-movement DTW path deviation (median
  // 0.031 of the length: factor 1) and linear-fit residual (mean 4.9
  // degrees: factor 1) of the BCU takes (`motionsim measure`, docs/synth.md).
  switch (kMovements[movement].lower) {
    case kWalk:
      return {0.4, 0.4};  // Walk: path 0.011, residual 1.8
    case kJog:
      return {0.6, 0.6};  // between Walk and the others
    // 3_Jumps: path 0.069 (max 0.15), residual 7.2; ThreeJumps with these
    // factors: path 0.074 (max 0.18), residual 6.8, and its aligned pairs
    // correlate as 3_Jumps' do (Kendall on displacement 0.70-0.75, real 0.68-0.75)
    case kJump:
      return {2.0, 1.2};
    case kSquat:
      return {1.0, 0.9};  // Highchair and Low_Chair movements: 0.029-0.038, 3.4-4.5
    case kKick:
      return {0.9, 0.85};  // 1_Punch_1_Kick: 0.026, 4.1
    case kWave:
      return {0.8, 1.1};  // Dance: 0.015, 5.4
    case kReach:
      return {1.4, 0.7};  // One_Hand_Pickup, Two_Handed_Pickup: 0.039-0.044, 3.5-4.5
    default:
      return {1.1, 1.55};  // Turn; Twirls: 0.034, 7.6
  }
}

SynthPose evaluate_synthetic_movement(int movement, double u) {
  synthetic_movement_name(movement);  // range check
  const MovementSpec& spec = kMovements[movement];
  u = std::clamp(u, 0.0, 1.0);
  // Repetition k of `repeats` plays the base at local time `local`; the root
  // travel and heading of the completed repetitions accumulate, so a walk
  // keeps walking and a turn keeps turning.
  const double scaled = u * spec.repeats;
  const int k = std::min(static_cast<int>(std::floor(scaled)), spec.repeats - 1);
  const double local = scaled - k;
  SynthPose pose = combined_pose(spec, local);
  if (k > 0) {
    const SynthPose start = base_pose(spec.lower, 0.0);
    const SynthPose end = base_pose(spec.lower, 1.0);
    const int hips = joint_index(HumanJoint::kHips);
    pose.root_cm.x() += k * (end.root_cm.x() - start.root_cm.x());
    pose.root_cm.z() += k * (end.root_cm.z() - start.root_cm.z());
    pose.joint[hips].xyz_deg.y() +=
        k * (end.joint[hips].xyz_deg.y() - start.joint[hips].xyz_deg.y());
  }
  return spec.mirrored ? mirror(pose) : pose;
}

double root_height_cm(const SynthPose& pose) {
  // Forward kinematics of the two leg chains relative to the Hips, with the
  // root's rotation, to find the lowest point of either foot (heel, ball or
  // toe tip); the Hips then sit that high above the floor.
  const std::shared_ptr<const Skeleton> skeleton = make_human_skeleton();
  const auto rotation = [&](HumanJoint joint) {
    const int j = joint_index(joint);
    return euler_to_quaternion(pose.joint[j], skeleton->euler_orders()[j]);
  };
  const auto offset = [&](HumanJoint joint) {
    return skeleton->rest_offsets()[joint_index(joint)];
  };
  const Eigen::Vector3d kHeelInFoot(0, -6, -4);
  double lowest = std::numeric_limits<double>::infinity();
  for (const HumanJoint up_leg : {HumanJoint::kLeftUpLeg, HumanJoint::kRightUpLeg}) {
    const auto joint = [&](int k) { return static_cast<HumanJoint>(joint_index(up_leg) + k); };
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.rotate(rotation(HumanJoint::kHips));
    t.translate(offset(up_leg));
    t.rotate(rotation(up_leg));
    t.translate(offset(joint(1)));
    t.rotate(rotation(joint(1)));
    t.translate(offset(joint(2)));
    t.rotate(rotation(joint(2)));
    const Eigen::Vector3d heel = t * kHeelInFoot;
    t.translate(offset(joint(3)));
    const Eigen::Vector3d ball = t.translation();
    t.rotate(rotation(joint(3)));
    const Eigen::Vector3d toe = t * skeleton->end_sites()[joint_index(joint(3))].value();
    lowest = std::min({lowest, heel.y(), ball.y(), toe.y()});
  }
  return -lowest + pose.root_cm.y();
}

}  // namespace motionsim

#pragma once
// The synthetic movements: smooth whole-body joint-angle trajectories over
// canonical time u in [0, 1].
//
// Movements 0-7 are the base set: Walk, Jog, ThreeJumps (the jump three
// times in a row), Squat, Kick, Wave, Reach, Turn. Movements 8-31 are
// variants built from them (see docs/synth.md): in a lower stance
// ("WaveLow", 8, in the default set of 9), performed twice in the same time
// ("WalkFast", "JumpTwice"), mirrored to the other side ("KickLeft"), or the
// lower body and root of one movement with the upper body of another
// ("SquatReach"). Each name is unique.

#include <Eigen/Core>
#include <array>
#include <string>

#include "motionsim/rotation/euler.h"
#include "motionsim/synth/human_skeleton.h"

namespace motionsim {

inline constexpr int kBaseMovementCount = 8;
inline constexpr int kMaxSyntheticMovements = 32;

// A pose of the human skeleton: the authored ZXY Euler angles of every joint
// and the root's placement.
struct SynthPose {
  std::array<EulerAngles, kHumanJointCount> joint{};
  // Root x and z on the floor (cm); y is the height above floor contact
  // (0 while a foot is on the floor, > 0 in flight). The absolute root height
  // follows from the leg angles: root_height_cm().
  Eigen::Vector3d root_cm = Eigen::Vector3d::Zero();
};

// Throws Error(kInvalidArgument) unless 0 <= movement < kMaxSyntheticMovements.
std::string synthetic_movement_name(int movement);

// How repeatably a movement is performed: factors on the time-warp bounds
// and on the drift of its takes (synthetic_dataset.h). The BCU takes differ
// in this (docs/synth.md: a walk's takes are nearly identical, jumps and
// twirls differ most); each base movement takes the factors of the real
// movements most like it, variants those of their lower-body base.
struct SynthRepeatability {
  double time_warp = 1.0;
  double drift = 1.0;
};
SynthRepeatability synthetic_movement_repeatability(int movement);

// The canonical pose of `movement` at u (clamped to [0, 1]).
SynthPose evaluate_synthetic_movement(int movement, double u);

// Height of the Hips above the floor at which the lower of the two feet
// touches the floor, from the root pitch and the hip, knee and hip abduction
// angles (the ankle is taken as flat), plus the pose's flight height root_cm.y().
double root_height_cm(const SynthPose& pose);

}  // namespace motionsim

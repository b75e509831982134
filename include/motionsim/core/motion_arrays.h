#pragma once
// Building a Motion from plain arrays: a clip that did not come from a file
// (a NumPy pipeline, SMPL/AMASS data converted by the caller, a generative
// model's output) is checked the way a loader checks a file, then baked into
// the canonical Motion.
//
// Array layouts are row-major (C order), frame-major like Motion's buffers:
// the value of joint j at frame f starts at element (f * joints + j) * width.

#include <span>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/rotation/euler.h"

namespace motionsim {

// How far a quaternion's length may be from 1 (loaders produce lengths
// within about 1e-15; normalise anything coarser before handing it over).
inline constexpr double kUnitQuaternionTolerance = 1e-6;
// How far (radians) a rotation may be from the rotation of the Euler angles
// given with it.
inline constexpr double kEulerRotationTolerance = 1e-6;

struct MotionArrays {
  std::vector<std::string> joint_names;  // unique, non-empty
  // Parent index per joint, -1 for the root. The root is joint 0 and every
  // parent comes before its children (a loaded Motion's order).
  std::vector<int> parents;
  std::span<const double> offsets;  // joints x 3: rest translation from the parent, in its frame
  int frame_count = 0;
  double fps = 0.0;
  // frames x joints x 4: each joint's local rotation as a unit quaternion,
  // scalar first (w, x, y, z).
  std::span<const double> rotations_wxyz;
  // Exactly one of these two: the root's position per frame (frames x 3;
  // every other joint keeps its offset), or every joint's local translation
  // per frame (frames x joints x 3; the root's is its position).
  std::span<const double> root_positions;
  std::span<const double> translations;
  // Rotation order per joint (empty: ZXY for every joint, as most BVH files).
  std::vector<EulerOrder> euler_orders;
  // Optional authored Euler channels, frames x joints x 3 degrees about
  // x, y, z; each must give the rotation beside it (within
  // kEulerRotationTolerance). Empty: the channels are derived from the
  // rotations (Motion::derive_euler_from_rotations), as for FBX.
  std::span<const double> euler_deg;
};

// Checks every array against the others and against the values a Motion
// can hold, then builds it. Throws Error(kCorruptInput) naming `source` and
// the first offending element (array name, frame, joint) for: wrong sizes,
// a parent index out of range, parents forming a cycle, a joint listed before
// its parent, no root or a root other than joint 0, duplicate or empty names,
// non-finite values, quaternions that are not unit, Euler angles that do not
// match their rotation, a frame rate that is not positive and finite.
Motion motion_from_arrays(const MotionArrays& arrays, const std::string& source = "arrays");

}  // namespace motionsim

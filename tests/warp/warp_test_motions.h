#pragma once
// Small motions built in code for the warp tests.

#include <Eigen/Geometry>
#include <memory>

#include "motionsim/core/motion.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim::testing {

// A root ("Hips") with `joints - 1` children, each with its own Euler order
// and a non-identity pre-rotation on joint 1.
std::shared_ptr<const Skeleton> make_star_skeleton(int joints);

// Every non-root joint (and the root) of the star skeleton, paired with itself.
JointPairing pair_all(const Skeleton& skeleton);

// Smooth, non-periodic joint rotations: joint j at time s in [0, 1] turns
// about its own axis by an angle that is a sum of sines of s. The root also
// translates. `frames` samples s = f / (frames - 1).
Motion make_wavy_motion(int frames, int joints, double fps = 120.0);

// Rotation of joint j at time s used by make_wavy_motion.
Eigen::Quaterniond wavy_rotation(int joint, double s);

// Frames first .. last (inclusive) of `motion` as a clip of their own.
Motion slice(const Motion& motion, int first, int last);

// Angle in radians between two rotations (0 for q and -q).
double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace motionsim::testing

#pragma once
// A small hand-built clip on the paper's nine joints (Vicon names), for
// distance and scorer tests that need forward kinematics.

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/core/skeleton.h"

namespace motionsim::testing {

inline std::shared_ptr<const Skeleton> paper_rig() {
  // Root, then each limb's two joints; offsets in cm, Y up.
  const auto joint = [](const char* name, int parent, Eigen::Vector3d offset) {
    JointDesc desc;
    desc.name = name;
    desc.parent = parent;
    desc.rest_offset = offset;
    desc.euler_order = EulerOrder::kZXY;
    return desc;
  };
  std::vector<JointDesc> joints = {
      joint("Hips", -1, {0, 90, 0}),         joint("LeftUpLeg", 0, {9.6, -5, 0}),
      joint("LeftLeg", 1, {0, -42, 0}),      joint("RightUpLeg", 0, {-9.6, -5, 0}),
      joint("RightLeg", 3, {0, -42, 0}),     joint("LeftArm", 0, {17, 45, 0}),
      joint("LeftForeArm", 5, {27, 0, 0}),   joint("RightArm", 0, {-17, 45, 0}),
      joint("RightForeArm", 7, {-27, 0, 0}),
  };
  return std::make_shared<const Skeleton>(std::move(joints), "synthetic");
}

// Every joint swings on all three axes with its own phase and the root walks
// forward along +Z, so no series is flat and every metric has work to do.
// `phase` shifts every curve, giving a second, different clip.
inline Motion walking_clip(int frames, double phase = 0.0) {
  Motion motion(paper_rig(), 120.0, frames, /*has_euler=*/true);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 120.0;
    for (int j = 0; j < motion.joint_count(); ++j) {
      const double w = 2.0 * M_PI * (0.9 + 0.1 * j);
      EulerAngles angles;
      angles.xyz_deg =
          Eigen::Vector3d(30.0 * std::sin(w * t + phase + j), 12.0 * std::sin(1.3 * w * t + 2 * j),
                          8.0 * std::cos(0.7 * w * t + phase - j));
      motion.set_euler(f, j, angles);
    }
    motion.translation(f, 0) =
        Eigen::Vector3d(3.0 * std::sin(2.0 * t + phase), 90.0 + 2.0 * std::sin(9.0 * t), 140.0 * t);
  }
  return motion;
}

// The clip moved rigidly in the world: every frame's root rotation and root
// translation premultiplied by `transform`, so every global joint position p
// becomes transform * p while every root-relative position is unchanged.
inline Motion moved_clip(const Motion& motion, const Eigen::Isometry3d& transform) {
  Motion out = motion.clone();
  const Eigen::Quaterniond turn(transform.rotation());
  for (int f = 0; f < out.frame_count(); ++f) {
    out.rotation(f, 0) = (turn * out.rotation(f, 0)).normalized();
    out.translation(f, 0) = transform * out.translation(f, 0);
  }
  return out;
}

}  // namespace motionsim::testing

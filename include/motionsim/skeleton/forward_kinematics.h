#pragma once
// Forward kinematics: global joint transforms and root-relative positions.

#include <Eigen/Geometry>
#include <span>

#include "motionsim/core/motion.h"

namespace motionsim {

// Global transforms of every joint at one frame. `out_global` has
// joint_count() entries.
void compute_global_transforms(const Motion& motion, int frame,
                               std::span<Eigen::Isometry3d> out_global);

// Global positions of every joint at one frame.
void compute_global_positions(const Motion& motion, int frame,
                              std::span<Eigen::Vector3d> out_positions);

// Positions of `joints` relative to `root` for every frame (eq. 2 of the
// paper: the translation of H^-1 * G_j, with H the root's global transform).
// `out_positions` is frame-major: frame_count() * joints.size() entries.
// Walks only the chains the requested joints need.
void compute_root_relative_positions(const Motion& motion, int root, std::span<const int> joints,
                                     std::span<Eigen::Vector3d> out_positions);

// Same for global positions of `joints`.
void compute_global_joint_positions(const Motion& motion, std::span<const int> joints,
                                    std::span<Eigen::Vector3d> out_positions);

}  // namespace motionsim

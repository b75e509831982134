#pragma once
// A few posed frames of a clip carried by its skeleton, for the joint
// resolver's topology rule (see joint_map.h): loaders attach them once, so
// every caller that resolves joints on a loaded clip's skeleton gets the
// topology rule without passing the clip around.

#include <Eigen/Geometry>
#include <vector>

#include "motionsim/core/motion.h"

namespace motionsim {

// How many frames a loader keeps: enough to read a facing direction and a
// median pose from a clip that turns or bends, small enough to cost nothing.
inline constexpr int kPosedFrameSamples = 16;

// Global joint positions of up to `max_frames` frames spread evenly over the
// clip (first and last included), frame-major; empty for a clip without
// frames or with non-finite positions.
std::vector<Eigen::Vector3d> sample_posed_positions(const Motion& motion,
                                                    int max_frames = kPosedFrameSamples);

// Replaces the motion's skeleton by one carrying sample_posed_positions and
// the topology rule's result on them (Skeleton::topology_joints); nothing
// for a motion without finite frames.
void attach_posed_frames(Motion& motion);

}  // namespace motionsim

#pragma once
// Shared argument check of the whole-clip distance kernels.

#include <cstddef>
#include <span>
#include <string>

#include "motionsim/core/error.h"

namespace motionsim::detail {

// Returns the frame count. Throws Error(kIncompatible) when the arrays cannot
// be two clips of `joint_count` joints with the same number of frames.
inline int checked_frame_count(std::size_t size_a, std::size_t size_b, int joint_count,
                               std::span<double> out_joint_totals, const char* what) {
  if (joint_count <= 0) throw_incompatible(std::string(what) + ": no joints to measure");
  const auto joints = static_cast<std::size_t>(joint_count);
  if (size_a != size_b) {
    throw_incompatible(std::string(what) + ": the two clips hold " + std::to_string(size_a) +
                       " and " + std::to_string(size_b) + " samples");
  }
  if (size_a % joints != 0) {
    throw_incompatible(std::string(what) + ": " + std::to_string(size_a) +
                       " samples are not whole frames of " + std::to_string(joint_count) +
                       " joints");
  }
  if (!out_joint_totals.empty() && out_joint_totals.size() != joints) {
    throw_incompatible(std::string(what) + ": per-joint output has " +
                       std::to_string(out_joint_totals.size()) + " entries for " +
                       std::to_string(joint_count) + " joints");
  }
  for (double& total : out_joint_totals) total = 0.0;
  return static_cast<int>(size_a / joints);
}

}  // namespace motionsim::detail

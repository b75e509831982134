#pragma once
// What library search keeps of one clip: per-frame features of the joints a
// library was built on, extracted once when a clip enters an index (and for
// every query), so that search never reloads or re-derives a source file.
//
// Layout: frame-major, like Motion. The value of selected joint j at frame f
// starts at element (f * joint_count + j) * width, width being 4 for
// rotations, 3 for Euler angles and positions.
//
// Exactness: the arrays hold the loaded Motion's own double values (no
// renormalisation, no float narrowing), so a DTW or a metric computed from
// them equals the same computation on the Motion (`compare`, `align`) bit for
// bit. The only change is the sign of some quaternions (see `rotations`);
// every cost and metric of the project is invariant to it, exactly.

#include <span>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim {

// A read-only view of one clip's features: what an index hands out (its
// arrays may point into a memory-mapped file) and what search reads.
struct ClipView {
  std::string_view name;         // file name without its extension
  std::string_view source_path;  // the file it was loaded from, absolute
  double fps = 0.0;
  int frame_count = 0;
  int joint_count = 0;  // selected joints
  // Per selected joint, in selection order: the selection's display name
  // (paper joint name, e.g. "lshoulder", or the rig joint name), the rig's
  // joint name, and the joint's Euler order.
  std::span<const std::string> joint_labels;
  std::span<const std::string> rig_joint_names;
  std::span<const EulerOrder> euler_orders;
  // Local rotations (w, x, y, z), the Motion's full local rotation of each
  // selected joint (pre-rotation included) as loaded. Each joint's series is
  // put in one hemisphere: q is negated where q . m < 0, m being the joint's
  // mean rotation over the clip (Markley's mean, the same as the
  // parameterisations use), so consecutive values do not jump between q and
  // -q. frame_count * joint_count * 4 values.
  std::span<const double> rotations;
  // Authored Euler channels in degrees (Motion::euler), frame_count *
  // joint_count * 3 values; empty when the source has none.
  std::span<const double> euler_deg;
  // Root-relative positions t(H^-1 G_j) (eq. 2), in the file's length unit.
  // frame_count * joint_count * 3 values.
  std::span<const double> positions;

  bool has_euler() const { return !euler_deg.empty(); }
};

// The owning form, produced by extract_clip_features.
struct ClipFeatures {
  std::string name;
  std::string source_path;
  double fps = 0.0;
  int frame_count = 0;
  std::vector<std::string> joint_labels;
  std::vector<std::string> rig_joint_names;
  std::vector<EulerOrder> euler_orders;
  std::vector<double> rotations;
  std::vector<double> euler_deg;
  std::vector<double> positions;

  int joint_count() const { return static_cast<int>(rig_joint_names.size()); }
  // Valid while this object lives and is not modified.
  ClipView view() const;
};

// Features of the joints `selection` picks on `motion`'s rig (the paper's
// eight by default), the root for positions being the rig's root as resolved
// by the joint map. `source_path` is stored as given, made absolute and
// lexically normal; `name` is its file name without the extension. Throws
// Error(kIncompatible) naming `source_path` when a selected joint is missing.
ClipFeatures extract_clip_features(const Motion& motion, const std::string& source_path,
                                   const JointSelection& selection = {},
                                   const JointMapOverrides& overrides = {});

}  // namespace motionsim

#pragma once
// What the 19 metrics need from one clip alone, computed once for a clip
// that is scored in many pairs.
//
// `evaluate` scores each take and aligned clip in up to 54 pairs; without
// this, every pair recomputed both clips' series, sort orders and forward
// kinematics. A ScoringClip holds them for one clip and joint list, and
// PairScorer reads them instead of computing its own: the scores are the
// same bit for bit. The quaternion and log-map series depend on the pair
// (both clips share one hemisphere per joint, see extract_pair_series); a
// ScoringClip keeps them in the hemisphere of the clip's own mean, which
// PairScorer uses for every joint whose frames all land in the same
// hemisphere under the pair's mean (almost always) and recomputes otherwise.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <span>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/correlation/correlation.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/rotation/parameterisation.h"
#include "motionsim/rotation/pose_track.h"

namespace motionsim {

class ScoringClip {
 public:
  // Computes what `metrics` need from `joints` of `motion` (and `root`, for
  // the positions). `motion` must outlive the ScoringClip. After
  // construction it is only read, so one ScoringClip may serve many threads.
  // Throws what extract_series throws (no authored Euler angles for an
  // Euler metric) and Error(kIncompatible) for joints out of range.
  ScoringClip(const Motion& motion, std::vector<int> joints, int root,
              std::span<const Metric> metrics);
  // The same from any track (its owner must outlive the ScoringClip). A
  // track without a Motion has no positions: Error(kIncompatible) when
  // `metrics` has a position, velocity or point-cloud distance.
  ScoringClip(PoseTrack track, std::span<const Metric> metrics);

  const PoseTrack& track() const { return track_; }
  // Whether this is the ScoringClip of those very samples (same Motion or
  // arrays, joints and root): the condition for a pair to read it.
  bool describes(const PoseTrack& track) const { return track_.same_samples(track); }
  bool describes(const Motion& motion, std::span<const int> joints, int root) const;

  // extract_series of p (quaternion and log map in each joint's own
  // hemisphere), and rank_series of each of its columns, with orders when a
  // Spearman or Kendall metric of p was asked for (and runs for Kendall).
  // Null when no metric of p was.
  const Eigen::MatrixXd* series(Parameterisation p) const;
  const std::vector<RankedSeries>* ranked(Parameterisation p) const;
  bool has_orders(Parameterisation p) const { return has_orders_[index(p)]; }
  // The axes of the own hemispheres (hemisphere_axes), when a quaternion or
  // log-map metric was asked for.
  std::span<const Eigen::Vector4d> own_hemisphere_axes() const { return own_axes_; }

  // Frame-major, frame_count() x the track's joints; empty when not needed.
  // Unit rotations (the angular distance), root-relative positions (position
  // and velocity), global positions (point cloud).
  const std::vector<Eigen::Quaterniond>& rotations() const { return rotations_; }
  const std::vector<Eigen::Vector3d>& relative_positions() const { return relative_; }
  const std::vector<Eigen::Vector3d>& global_positions() const { return global_; }

 private:
  static std::size_t index(Parameterisation p) { return static_cast<std::size_t>(p); }

  PoseTrack track_;
  std::array<Eigen::MatrixXd, 5> series_;
  std::array<std::vector<RankedSeries>, 5> ranked_;
  std::array<bool, 5> has_series_{};
  std::array<bool, 5> has_orders_{};
  std::vector<Eigen::Vector4d> own_axes_;
  std::vector<Eigen::Quaterniond> rotations_;
  std::vector<Eigen::Vector3d> relative_;
  std::vector<Eigen::Vector3d> global_;
};

// The track's rotations normalized, frame-major: what the angular distance compares.
std::vector<Eigen::Quaterniond> gather_unit_rotations(const PoseTrack& track);

// Throws Error(kIncompatible) naming `metric` when `track` has no Motion
// (forward kinematics) for a distance that needs positions.
void check_positions(const PoseTrack& track, DistanceKind kind);

}  // namespace motionsim

#pragma once
// The four distance metrics of section 3.2 of the paper (eqs. 1-4), as
// kernels over flat frame-major arrays: element f * joint_count + j holds
// joint j at frame f. The arrays hold only the joints being measured (the
// caller gathers them), so DTW, the pair scorer and the evaluation share one
// implementation.
//
// Every whole-clip function returns the total distance (the double sum of
// its equation) and, when `out_joint_totals` is non-empty, writes each
// joint's share of that total there (joint_count entries, summing to the
// total). They throw Error(kIncompatible) when the two arrays differ in size
// or are not a whole number of frames of `joint_count` joints.
//
// A distance of 0 means "identical"; NaN inputs give NaN, never 0.

#include <Eigen/Geometry>
#include <span>

namespace motionsim {

// Eq. 1 for one joint: (2/pi) * acos(min(1, |a . b|)), in [0, 1] (0: same
// rotation, 1: half a turn apart), for unit quaternions `a` and `b`; q and -q
// are the same rotation and give 0. Evaluated in the equivalent, well-
// conditioned form (2/pi) * atan2(|v|, |w|) of r = conj(a) * b, so a rotation
// is exactly 0 away from itself and the result does not depend on the
// quaternions' lengths.
double angular_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// Per-frame costs for one frame pair (one entry per joint in each span, unit
// quaternions / root-relative positions): the inner sums of eqs. 1 and 2.
// These are DTW's cost-matrix entries. Sizes are a precondition (asserted).
double angular_frame_distance(std::span<const Eigen::Quaterniond> a,
                              std::span<const Eigen::Quaterniond> b);
double position_frame_distance(std::span<const Eigen::Vector3d> a,
                               std::span<const Eigen::Vector3d> b);

// Eq. 1 summed over all frames and joints (unit quaternions).
double angular_distance_total(std::span<const Eigen::Quaterniond> a,
                              std::span<const Eigen::Quaterniond> b, int joint_count,
                              std::span<double> out_joint_totals = {});

// Eq. 2: sum of |p_a - p_b| over frames and joints, for root-relative
// positions t(H^-1 G_j) (compute_root_relative_positions).
double position_distance_total(std::span<const Eigen::Vector3d> a,
                               std::span<const Eigen::Vector3d> b, int joint_count,
                               std::span<double> out_joint_totals = {});

// Eq. 3: sum over frames f = 1 .. n-1 and joints of |d_a - d_b| where
// d = p(f) - p(f - 1) of root-relative positions: frames - 1 terms per joint
// (0 for a single frame).
double velocity_distance_total(std::span<const Eigen::Vector3d> a,
                               std::span<const Eigen::Vector3d> b, int joint_count,
                               std::span<double> out_joint_totals = {});

// The rigid ground-plane transform of Kovar and Gleicher (2002): a rotation
// by theta about the vertical Y axis followed by a translation (x0, 0, z0).
// Y is up (the convention of BVH and of the FBX takes used here).
struct GroundPlaneTransform {
  double theta_rad = 0.0;
  double x0 = 0.0;
  double z0 = 0.0;
  Eigen::Isometry3d isometry() const;
};

// The transform T minimising sum_i |a_i - T b_i|^2 with equal weights, in
// closed form (Kovar and Gleicher 2002, eq. 3 there):
//   theta = atan2(mean(x z' - x' z) - (xbar z'bar - x'bar zbar),
//                 mean(x x' + z z') - (xbar x'bar + zbar z'bar))
//   x0 = xbar - x'bar cos(theta) - z'bar sin(theta)
//   z0 = zbar + x'bar sin(theta) - z'bar cos(theta)
// with (x, z) from `a`, (x', z') from `b`. Spans of equal, non-zero size.
GroundPlaneTransform fit_ground_plane(std::span<const Eigen::Vector3d> a,
                                      std::span<const Eigen::Vector3d> b);

// Frames each side of the sampled frame in a point cloud: the paper's window
// of seven (section 4.3).
inline constexpr int kPointCloudHalfWindow = 3;

// Eq. 4 on GLOBAL joint positions (compute_global_joint_positions). For each
// frame f the cloud holds every joint at frames f - w .. f + w; frame indices
// outside the clip are CLAMPED to the first / last frame, so every cloud has
// joint_count * (2w + 1) points and the clip ends repeat their edge pose.
// Cloud b is moved onto cloud a by fit_ground_plane (equal weights), and the
// frame's distance is the plain sum of the unsquared point distances
// |p_a - T p_b| over the cloud (alpha_p = 1). A joint's share is the sum over
// its 2w + 1 points. `half_window` must be >= 0.
double point_cloud_distance_total(std::span<const Eigen::Vector3d> a,
                                  std::span<const Eigen::Vector3d> b, int joint_count,
                                  std::span<double> out_joint_totals = {},
                                  int half_window = kPointCloudHalfWindow);

}  // namespace motionsim

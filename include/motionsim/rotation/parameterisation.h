#pragma once
// The five joint-rotation parameterisations of section 3.4 of the paper,
// turned into per-axis time series for correlation.
//
// A series matrix has one row per frame and one column per joint-axis
// series: column c is joint c / dims, axis c % dims. Eigen's default
// column-major storage keeps each series contiguous.

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/rotation/pose_track.h"

namespace motionsim {

enum class Parameterisation : unsigned char {
  kEuler,
  kQuaternion,
  kMatrix,
  kDisplacement,
  kLogmap
};

inline constexpr Parameterisation kAllParameterisations[] = {
    Parameterisation::kEuler, Parameterisation::kQuaternion, Parameterisation::kMatrix,
    Parameterisation::kDisplacement, Parameterisation::kLogmap};

// "euler", "quaternion", "matrix", "displacement", "logmap".
std::string_view parameterisation_name(Parameterisation p);
// Values per joint: 3, 4, 9, 3, 3.
int parameterisation_dims(Parameterisation p);
// Quaternion and log map: their series depend on a hemisphere (q and -q are
// one rotation), chosen per joint from the clip's (or the pair's) mean.
bool needs_hemisphere(Parameterisation p);
// Axis labels used in CSV headers: {"x","y","z"}, {"w","x","y","z"},
// {"m00",...,"m22"} (row-major), {"x","y","z"}, {"x","y","z"}.
std::span<const std::string_view> parameterisation_axes(Parameterisation p);

// Series of one clip, one joint of the track after the other.
// Quaternions (and the log map) are hemispherized within the clip (each
// joint into the hemisphere of its mean rotation). Euler uses the authored
// channel values and throws Error(kIncompatible) when the track has none.
void extract_series(const PoseTrack& track, Parameterisation p, Eigen::MatrixXd& out_series);
// The same of `joints` of `motion` (Error(kInvalidArgument) for one out of range).
void extract_series(const Motion& motion, std::span<const int> joints, Parameterisation p,
                    Eigen::MatrixXd& out_series);

// Series of two clips for comparison: for quaternion and log map, every
// quaternion of a joint in BOTH clips is put into the hemisphere of that
// joint's mean rotation over the pair, so that no series flips between q and
// -q. Joint i of `a` is compared with joint i of `b`.
void extract_pair_series(const PoseTrack& a, const PoseTrack& b, Parameterisation p,
                         Eigen::MatrixXd& out_a, Eigen::MatrixXd& out_b);
// The same with `joints_a[i]` of `a` compared with `joints_b[i]` of `b`.
void extract_pair_series(const Motion& a, std::span<const int> joints_a, const Motion& b,
                         std::span<const int> joints_b, Parameterisation p, Eigen::MatrixXd& out_a,
                         Eigen::MatrixXd& out_b);

// The pieces of extract_series / extract_pair_series, for callers that keep
// one clip's series and reuse them across pairs (metrics/scoring_clip.h).
//
// Per joint, the unit axis (Eigen coefficient order x, y, z, w) of the
// hemisphere the quaternion and log-map series are put in: the mean rotation
// of the track's frames (extract_series), or of a's frames then b's
// (extract_pair_series).
std::vector<Eigen::Vector4d> hemisphere_axes(const PoseTrack& track);
std::vector<Eigen::Vector4d> hemisphere_axes(const Motion& motion, std::span<const int> joints);
std::vector<Eigen::Vector4d> pair_hemisphere_axes(const PoseTrack& a, const PoseTrack& b);
std::vector<Eigen::Vector4d> pair_hemisphere_axes(const Motion& a, std::span<const int> joints_a,
                                                  const Motion& b, std::span<const int> joints_b);
// Joint `joint` of the track (its index in the track): its
// parameterisation_dims(p) columns from `column` on, every frame down the
// rows, the quaternions in the hemisphere of `axis` (ignored by the other
// parameterisations). `out` must already have the rows and columns.
void write_joint_series(const PoseTrack& track, int joint, Parameterisation p,
                        const Eigen::Vector4d& axis, Eigen::MatrixXd& out, Eigen::Index column);
// True when every frame's rotation of joint `joint` of the track lands in
// the same hemisphere under both axes, so that its quaternion and log-map
// series are the same under either, bit for bit.
bool same_hemisphere(const PoseTrack& track, int joint, const Eigen::Vector4d& axis1,
                     const Eigen::Vector4d& axis2);

}  // namespace motionsim

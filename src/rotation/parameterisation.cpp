#include "motionsim/rotation/parameterisation.h"

#include <array>
#include <cmath>
#include <string>

#include "motionsim/core/error.h"
#include "rotation/quaternion_mean.h"

namespace motionsim {
namespace {

constexpr std::array<std::string_view, 3> kXyz = {"x", "y", "z"};
constexpr std::array<std::string_view, 4> kWxyz = {"w", "x", "y", "z"};
constexpr std::array<std::string_view, 9> kMatrixAxes = {"m00", "m01", "m02", "m10", "m11",
                                                         "m12", "m20", "m21", "m22"};

void check_joints(const Motion& motion, std::span<const int> joints, const char* which) {
  for (int joint : joints) {
    if (joint < 0 || joint >= motion.joint_count()) {
      throw_invalid_argument(std::string("joint index ") + std::to_string(joint) +
                             " out of range for " + which + " (" +
                             std::to_string(motion.joint_count()) + " joints)");
    }
  }
}

// The selected joints of `motion` as a track, after the range check this
// module's Motion functions report (Error(kInvalidArgument)).
PoseTrack motion_track(const Motion& motion, std::span<const int> joints, const char* which) {
  check_joints(motion, joints, which);
  return PoseTrack(motion, std::vector<int>(joints.begin(), joints.end()), 0);
}

void check_track_joint(const PoseTrack& track, int joint) {
  if (joint < 0 || joint >= track.joint_count()) {
    throw_invalid_argument("joint " + std::to_string(joint) + " out of range for the track (" +
                           std::to_string(track.joint_count()) + " joints)");
  }
}

void check_parameterisation(const PoseTrack& track, Parameterisation p, const char* which) {
  if (p == Parameterisation::kEuler && !track.has_euler()) {
    throw_incompatible(std::string("Euler parameterisation needs authored Euler angles, which ") +
                       which + " does not have");
  }
}

// Adds sum_f q_f q_f^T over one joint's rotations to `scatter`. The sum does
// not change when any q_f is replaced by -q_f, so the mean taken from it is
// independent of the signs the clip happens to store.
void accumulate_scatter(const PoseTrack& track, int joint, Eigen::Matrix4d& scatter) {
  // Summed in a local (the same additions in the same order), which the
  // compiler keeps in registers instead of storing the caller's matrix per frame.
  Eigen::Matrix4d sum = scatter;
  track.for_each_rotation(joint, [&sum](int, const Eigen::Quaterniond& rotation) {
    const Eigen::Vector4d q = rotation.coeffs();
    sum.noalias() += q * q.transpose();
  });
  scatter = sum;
}

// Whether normalized q leaves the hemisphere of `axis` (unit, Eigen coefficient order).
bool outside_hemisphere(const Eigen::Quaterniond& normalized, const Eigen::Vector4d& axis) {
  return normalized.coeffs().dot(axis) < 0.0;
}

// q put into the hemisphere of `axis` and normalized.
Eigen::Quaterniond hemispherize(const Eigen::Quaterniond& q, const Eigen::Vector4d& axis) {
  Eigen::Quaterniond out = q.normalized();
  if (outside_hemisphere(out, axis)) out.coeffs() = -out.coeffs();
  return out;
}

// Eq. 5 of the paper: ln q = q_vec / sinc(acos(w)) = axis * half_angle.
// Written as q_vec * atan2(|q_vec|, w) / |q_vec|: atan2 stays accurate where
// acos(w) loses half its digits (w -> 1), and the ratio tends to 1 smoothly
// as |q_vec| -> 0. At exactly q_vec = 0 the limit 1 is used (for w = -1 the
// axis is undefined and the result is 0).
Eigen::Vector3d log_map(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d v = q.vec();
  const double n = v.norm();
  const double scale = n > 0.0 ? std::atan2(n, q.w()) / n : 1.0;
  return v * scale;
}

// Writes one joint's `dims` columns starting at `column`, frames down the rows.
void write_joint(const PoseTrack& track, int joint, Parameterisation p, const Eigen::Vector4d* axis,
                 Eigen::MatrixXd& out, Eigen::Index column) {
  const int frames = track.frame_count();
  switch (p) {
    case Parameterisation::kEuler:
      for (int f = 0; f < frames; ++f) {
        const Eigen::Vector3d e = track.euler_deg(f, joint);
        for (int k = 0; k < 3; ++k) out(f, column + k) = e[k];
      }
      return;
    case Parameterisation::kQuaternion:
      track.for_each_rotation(joint, [&](int f, const Eigen::Quaterniond& r) {
        const Eigen::Quaterniond q = hemispherize(r, *axis);
        out(f, column + 0) = q.w();
        out(f, column + 1) = q.x();
        out(f, column + 2) = q.y();
        out(f, column + 3) = q.z();
      });
      return;
    case Parameterisation::kMatrix:
      track.for_each_rotation(joint, [&](int f, const Eigen::Quaterniond& q) {
        const Eigen::Matrix3d m = q.normalized().toRotationMatrix();
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) out(f, column + 3 * r + c) = m(r, c);
        }
      });
      return;
    case Parameterisation::kDisplacement:
      track.for_each_rotation(joint, [&](int f, const Eigen::Quaterniond& q) {
        // R * [0, 1, 0]: the direction the joint's local Y axis points in its parent's frame.
        const Eigen::Vector3d d = q.normalized() * Eigen::Vector3d::UnitY();
        for (int k = 0; k < 3; ++k) out(f, column + k) = d[k];
      });
      return;
    case Parameterisation::kLogmap:
      track.for_each_rotation(joint, [&](int f, const Eigen::Quaterniond& q) {
        const Eigen::Vector3d l = log_map(hemispherize(q, *axis));
        for (int k = 0; k < 3; ++k) out(f, column + k) = l[k];
      });
      return;
  }
}

void check_known(Parameterisation p) {
  if (static_cast<unsigned>(p) > static_cast<unsigned>(Parameterisation::kLogmap)) {
    throw_internal("unknown parameterisation " + std::to_string(static_cast<int>(p)));
  }
}

}  // namespace

std::string_view parameterisation_name(Parameterisation p) {
  switch (p) {
    case Parameterisation::kEuler:
      return "euler";
    case Parameterisation::kQuaternion:
      return "quaternion";
    case Parameterisation::kMatrix:
      return "matrix";
    case Parameterisation::kDisplacement:
      return "displacement";
    case Parameterisation::kLogmap:
      return "logmap";
  }
  return "unknown";
}

bool needs_hemisphere(Parameterisation p) {
  return p == Parameterisation::kQuaternion || p == Parameterisation::kLogmap;
}

int parameterisation_dims(Parameterisation p) {
  switch (p) {
    case Parameterisation::kEuler:
      return 3;
    case Parameterisation::kQuaternion:
      return 4;
    case Parameterisation::kMatrix:
      return 9;
    case Parameterisation::kDisplacement:
      return 3;
    case Parameterisation::kLogmap:
      return 3;
  }
  return 0;
}

std::span<const std::string_view> parameterisation_axes(Parameterisation p) {
  switch (p) {
    case Parameterisation::kQuaternion:
      return kWxyz;
    case Parameterisation::kMatrix:
      return kMatrixAxes;
    case Parameterisation::kEuler:
    case Parameterisation::kDisplacement:
    case Parameterisation::kLogmap:
      return kXyz;
  }
  return {};
}

std::vector<Eigen::Vector4d> hemisphere_axes(const PoseTrack& track) {
  std::vector<Eigen::Vector4d> axes;
  axes.reserve(static_cast<std::size_t>(track.joint_count()));
  for (int i = 0; i < track.joint_count(); ++i) {
    Eigen::Matrix4d scatter = Eigen::Matrix4d::Zero();
    accumulate_scatter(track, i, scatter);
    axes.push_back(detail::mean_rotation_axis(scatter));
  }
  return axes;
}

std::vector<Eigen::Vector4d> hemisphere_axes(const Motion& motion, std::span<const int> joints) {
  return hemisphere_axes(motion_track(motion, joints, "the motion"));
}

namespace {

void check_same_joint_count(std::size_t a, std::size_t b) {
  if (a != b) {
    throw_invalid_argument("joint lists of different lengths (" + std::to_string(a) + " and " +
                           std::to_string(b) + ")");
  }
}

}  // namespace

std::vector<Eigen::Vector4d> pair_hemisphere_axes(const PoseTrack& a, const PoseTrack& b) {
  check_same_joint_count(static_cast<std::size_t>(a.joint_count()),
                         static_cast<std::size_t>(b.joint_count()));
  std::vector<Eigen::Vector4d> axes;
  axes.reserve(static_cast<std::size_t>(a.joint_count()));
  for (int i = 0; i < a.joint_count(); ++i) {
    // One mean over both clips, so a joint's quaternions in a and b share a hemisphere.
    Eigen::Matrix4d scatter = Eigen::Matrix4d::Zero();
    accumulate_scatter(a, i, scatter);
    accumulate_scatter(b, i, scatter);
    axes.push_back(detail::mean_rotation_axis(scatter));
  }
  return axes;
}

std::vector<Eigen::Vector4d> pair_hemisphere_axes(const Motion& a, std::span<const int> joints_a,
                                                  const Motion& b, std::span<const int> joints_b) {
  check_same_joint_count(joints_a.size(), joints_b.size());
  return pair_hemisphere_axes(motion_track(a, joints_a, "the first motion"),
                              motion_track(b, joints_b, "the second motion"));
}

void write_joint_series(const PoseTrack& track, int joint, Parameterisation p,
                        const Eigen::Vector4d& axis, Eigen::MatrixXd& out, Eigen::Index column) {
  check_known(p);
  check_track_joint(track, joint);
  check_parameterisation(track, p, "the motion");
  if (out.rows() != track.frame_count() || column < 0 ||
      column + parameterisation_dims(p) > out.cols()) {
    throw_invalid_argument(
        "series matrix of " + std::to_string(out.rows()) + " x " + std::to_string(out.cols()) +
        " cannot hold " + std::to_string(parameterisation_dims(p)) + " columns from " +
        std::to_string(column) + " for " + std::to_string(track.frame_count()) + " frames");
  }
  write_joint(track, joint, p, &axis, out, column);
}

bool same_hemisphere(const PoseTrack& track, int joint, const Eigen::Vector4d& axis1,
                     const Eigen::Vector4d& axis2) {
  check_track_joint(track, joint);
  if (axis1 == axis2) return true;
  bool same = true;
  track.for_each_rotation(joint, [&](int, const Eigen::Quaterniond& rotation) {
    const Eigen::Quaterniond q = rotation.normalized();
    same = same && outside_hemisphere(q, axis1) == outside_hemisphere(q, axis2);
  });
  return same;
}

void extract_series(const PoseTrack& track, Parameterisation p, Eigen::MatrixXd& out_series) {
  check_known(p);
  check_parameterisation(track, p, "the motion");
  const int dims = parameterisation_dims(p);
  const auto joints = static_cast<std::size_t>(track.joint_count());
  out_series.resize(track.frame_count(), static_cast<Eigen::Index>(joints) * dims);
  const std::vector<Eigen::Vector4d> axes =
      needs_hemisphere(p) ? hemisphere_axes(track)
                          : std::vector<Eigen::Vector4d>(joints, Eigen::Vector4d::Zero());
  for (std::size_t i = 0; i < joints; ++i) {
    write_joint(track, static_cast<int>(i), p, &axes[i], out_series,
                static_cast<Eigen::Index>(i) * dims);
  }
}

void extract_series(const Motion& motion, std::span<const int> joints, Parameterisation p,
                    Eigen::MatrixXd& out_series) {
  check_known(p);
  extract_series(motion_track(motion, joints, "the motion"), p, out_series);
}

void extract_pair_series(const PoseTrack& a, const PoseTrack& b, Parameterisation p,
                         Eigen::MatrixXd& out_a, Eigen::MatrixXd& out_b) {
  check_known(p);
  check_same_joint_count(static_cast<std::size_t>(a.joint_count()),
                         static_cast<std::size_t>(b.joint_count()));
  check_parameterisation(a, p, "the first motion");
  check_parameterisation(b, p, "the second motion");
  const int dims = parameterisation_dims(p);
  const auto joints = static_cast<std::size_t>(a.joint_count());
  const auto columns = static_cast<Eigen::Index>(joints) * dims;
  out_a.resize(a.frame_count(), columns);
  out_b.resize(b.frame_count(), columns);
  const std::vector<Eigen::Vector4d> axes =
      needs_hemisphere(p) ? pair_hemisphere_axes(a, b)
                          : std::vector<Eigen::Vector4d>(joints, Eigen::Vector4d::Zero());
  for (std::size_t i = 0; i < joints; ++i) {
    const auto column = static_cast<Eigen::Index>(i) * dims;
    write_joint(a, static_cast<int>(i), p, &axes[i], out_a, column);
    write_joint(b, static_cast<int>(i), p, &axes[i], out_b, column);
  }
}

void extract_pair_series(const Motion& a, std::span<const int> joints_a, const Motion& b,
                         std::span<const int> joints_b, Parameterisation p, Eigen::MatrixXd& out_a,
                         Eigen::MatrixXd& out_b) {
  check_known(p);
  check_same_joint_count(joints_a.size(), joints_b.size());
  extract_pair_series(motion_track(a, joints_a, "the first motion"),
                      motion_track(b, joints_b, "the second motion"), p, out_a, out_b);
}

}  // namespace motionsim

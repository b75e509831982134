#include "motionsim/core/motion_arrays.h"

#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

struct Checker {
  const MotionArrays& arrays;
  const std::string& source;

  [[noreturn]] void fail(const std::string& message) const {
    throw_corrupt_input(source, 0, message);
  }

  std::string joint_label(int joint) const {
    return std::to_string(joint) + " '" + arrays.joint_names[joint] + "'";
  }
  std::string element(const char* array, int frame, int joint) const {
    return std::string(array) + " at frame " + std::to_string(frame) + ", joint " +
           joint_label(joint);
  }

  void check_size(const char* array, std::size_t size, std::size_t expected,
                  const std::string& shape) const {
    if (size != expected) {
      fail(std::string(array) + " must hold " + shape + " = " + std::to_string(expected) +
           " values, got " + std::to_string(size));
    }
  }

  // Every parent index in range, no cycle, one root at index 0, parents first.
  void check_hierarchy() const {
    const int n = static_cast<int>(arrays.parents.size());
    for (int j = 0; j < n; ++j) {
      const int p = arrays.parents[j];
      if (p < -1 || p >= n) {
        fail("parent of joint " + joint_label(j) + " is " + std::to_string(p) +
             ", not -1 or a joint index below " + std::to_string(n));
      }
    }
    for (int j = 0; j < n; ++j) {
      // Walking up from j reaches a root within n steps unless the chain loops.
      int at = j;
      int steps = 0;
      while (at >= 0 && steps <= n) {
        at = arrays.parents[at];
        ++steps;
      }
      if (at >= 0) {
        // `at` is on the cycle: list it once round.
        std::string cycle = joint_label(at);
        for (int k = arrays.parents[at]; k != at; k = arrays.parents[k])
          cycle += " -> " + joint_label(k);
        fail("parents form a cycle: " + cycle + " -> " + joint_label(at));
      }
    }
    if (arrays.parents[0] != -1)
      fail("joint 0 must be the root (parent -1), its parent is " +
           std::to_string(arrays.parents[0]));
    for (int j = 1; j < n; ++j) {
      const int p = arrays.parents[j];
      if (p == -1)
        fail("joints 0 and " + joint_label(j) + " both have no parent: a motion has one root");
      if (p > j) {
        fail("joint " + joint_label(j) + " is listed before its parent " + joint_label(p) +
             ": list parents before their children");
      }
    }
  }

  void check_finite(const char* array, std::span<const double> values, int width) const {
    const int joints = static_cast<int>(arrays.joint_names.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) {
        const int sample = static_cast<int>(i / static_cast<std::size_t>(width));
        if (std::string_view(array) == "root_positions") {
          fail(std::string(array) + " at frame " + std::to_string(sample) + " is not finite");
        }
        fail(element(array, sample / joints, sample % joints) + " is not finite");
      }
    }
  }
};

Eigen::Quaterniond quaternion_at(std::span<const double> wxyz, std::size_t sample) {
  const double* q = wxyz.data() + 4 * sample;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

Eigen::Vector3d vector_at(std::span<const double> values, std::size_t sample) {
  const double* v = values.data() + 3 * sample;
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// The angle (radians) of the rotation taking q to r, well conditioned near 0.
double angle_between(const Eigen::Quaterniond& q, const Eigen::Quaterniond& r) {
  const Eigen::Quaterniond d = q.conjugate() * r;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace

Motion motion_from_arrays(const MotionArrays& arrays, const std::string& source) {
  const Checker check{arrays, source};
  const std::size_t joints = arrays.joint_names.size();
  if (joints == 0) check.fail("a motion needs at least one joint");
  check.check_size("parents", arrays.parents.size(), joints, "one per joint");
  check.check_size("offsets", arrays.offsets.size(), 3 * joints, "joints x 3");
  if (!arrays.euler_orders.empty())
    check.check_size("euler_orders", arrays.euler_orders.size(), joints, "one per joint");
  check_motion_size(arrays.frame_count, static_cast<std::int64_t>(joints), source);
  if (!(arrays.fps > 0.0) || !std::isfinite(arrays.fps)) {
    check.fail("fps must be positive and finite, got " + std::to_string(arrays.fps));
  }
  const std::size_t frames = static_cast<std::size_t>(arrays.frame_count);
  const std::size_t samples = frames * joints;
  check.check_size("rotations", arrays.rotations_wxyz.size(), 4 * samples, "frames x joints x 4");
  if (arrays.root_positions.empty() == arrays.translations.empty()) {
    check.fail(
        "give either root_positions (frames x 3) or translations (frames x joints x 3), not both "
        "or neither");
  }
  if (!arrays.root_positions.empty()) {
    check.check_size("root_positions", arrays.root_positions.size(), 3 * frames, "frames x 3");
  } else {
    check.check_size("translations", arrays.translations.size(), 3 * samples,
                     "frames x joints x 3");
  }
  if (!arrays.euler_deg.empty())
    check.check_size("euler", arrays.euler_deg.size(), 3 * samples, "frames x joints x 3");
  check.check_hierarchy();

  std::vector<JointDesc> descs(joints);
  for (std::size_t j = 0; j < joints; ++j) {
    descs[j].name = arrays.joint_names[j];
    descs[j].parent = arrays.parents[j];
    descs[j].rest_offset = vector_at(arrays.offsets, j);
    if (!arrays.euler_orders.empty()) descs[j].euler_order = arrays.euler_orders[j];
  }
  // Names (unique, non-empty) and finite offsets are the Skeleton's checks.
  auto skeleton = std::make_shared<const Skeleton>(std::move(descs), source);

  check.check_finite("rotations", arrays.rotations_wxyz, 4);
  check.check_finite("root_positions", arrays.root_positions, 3);
  check.check_finite("translations", arrays.translations, 3);
  check.check_finite("euler", arrays.euler_deg, 3);

  Motion motion(std::move(skeleton), arrays.fps, arrays.frame_count, true);
  const int joint_count = static_cast<int>(joints);
  for (int f = 0; f < arrays.frame_count; ++f) {
    for (int j = 0; j < joint_count; ++j) {
      const std::size_t sample = static_cast<std::size_t>(f) * joints + static_cast<std::size_t>(j);
      const Eigen::Quaterniond q = quaternion_at(arrays.rotations_wxyz, sample);
      const double norm = q.norm();
      if (!(std::abs(norm - 1.0) <= kUnitQuaternionTolerance)) {
        check.fail(check.element("rotations", f, j) + " has length " + std::to_string(norm) +
                   ": quaternions must be unit (normalise them first)");
      }
      motion.rotation(f, j) = q;
      if (!arrays.translations.empty())
        motion.translation(f, j) = vector_at(arrays.translations, sample);
    }
    if (!arrays.root_positions.empty())
      motion.translation(f, 0) = vector_at(arrays.root_positions, f);
  }
  if (arrays.euler_deg.empty()) {
    motion.derive_euler_from_rotations();
    return motion;
  }
  for (int f = 0; f < arrays.frame_count; ++f) {
    for (int j = 0; j < joint_count; ++j) {
      const std::size_t sample = static_cast<std::size_t>(f) * joints + static_cast<std::size_t>(j);
      EulerAngles angles;
      angles.xyz_deg = vector_at(arrays.euler_deg, sample);
      const EulerOrder order = motion.skeleton().euler_orders()[j];
      const double angle = angle_between(motion.rotation(f, j), euler_to_quaternion(angles, order));
      if (!(angle <= kEulerRotationTolerance)) {
        check.fail(check.element("euler", f, j) + " gives a rotation " + std::to_string(angle) +
                   " rad away from the one in rotations (order " +
                   std::string(euler_order_name(order)) + ")");
      }
      motion.euler(f, j) = angles;  // kept as given: authored channels, not a round trip
    }
  }
  return motion;
}

}  // namespace motionsim

#include "warp_test_motions.h"

#include <cmath>
#include <string>
#include <vector>

namespace motionsim::testing {

std::shared_ptr<const Skeleton> make_star_skeleton(int joints) {
  std::vector<JointDesc> descs;
  constexpr EulerOrder kOrders[] = {EulerOrder::kZXY, EulerOrder::kXYZ, EulerOrder::kYZX,
                                    EulerOrder::kZYX, EulerOrder::kXZY, EulerOrder::kYXZ};
  for (int j = 0; j < joints; ++j) {
    JointDesc d;
    d.name = j == 0 ? "Hips" : "Joint" + std::to_string(j);
    d.parent = j == 0 ? -1 : 0;
    d.rest_offset = j == 0 ? Eigen::Vector3d(0, 90, 0) : Eigen::Vector3d(10.0 * j, 5.0, -2.0 * j);
    d.euler_order = kOrders[j % 6];
    if (j == 1)
      d.pre_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
    descs.push_back(d);
  }
  return std::make_shared<const Skeleton>(std::move(descs), "test");
}

JointPairing pair_all(const Skeleton& skeleton) {
  JointPairing p;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    p.names.push_back(skeleton.name(j));
    p.a.push_back(j);
    p.b.push_back(j);
  }
  return p;
}

Eigen::Quaterniond wavy_rotation(int joint, double s) {
  const Eigen::Vector3d axis =
      Eigen::Vector3d(1.0 + joint, 0.5 * joint - 1.0, 2.0 - 0.3 * joint).normalized();
  // Incommensurate frequencies: no pose repeats within s in [0, 1].
  const double angle =
      1.1 * std::sin(5.3 * s + 0.7 * joint) + 0.6 * std::sin(11.9 * s * s + joint) + 0.4 * s;
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
}

Motion make_wavy_motion(int frames, int joints, double fps) {
  Motion m(make_star_skeleton(joints), fps, frames, false);
  for (int f = 0; f < frames; ++f) {
    const double s = frames > 1 ? static_cast<double>(f) / (frames - 1) : 0.0;
    for (int j = 0; j < joints; ++j) m.rotation(f, j) = wavy_rotation(j, s);
    m.translation(f, 0) = Eigen::Vector3d(100.0 * s, 90.0 + 3.0 * std::sin(9.0 * s), 20.0 * s * s);
  }
  return m;
}

Motion slice(const Motion& motion, int first, int last) {
  Motion out(motion.skeleton_ptr(), motion.fps(), last - first + 1, motion.has_euler());
  for (int f = first; f <= last; ++f) {
    for (int j = 0; j < motion.joint_count(); ++j) {
      out.rotation(f - first, j) = motion.rotation(f, j);
      out.translation(f - first, j) = motion.translation(f, j);
      if (motion.has_euler()) out.euler(f - first, j) = motion.euler(f, j);
    }
  }
  return out;
}

double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

}  // namespace motionsim::testing

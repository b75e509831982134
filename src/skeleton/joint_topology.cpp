// The topology rule. From the posed frames: the legs are the two chains of at
// least three joints, leaving one joint (the pelvis), that reach lowest; the
// arms are the two chains of at least three joints that leave one joint
// above the pelvis and mirror each other's bone lengths; on each chain the
// proximal joint of its two longest consecutive bones is the hip or shoulder
// and the next joint the knee or elbow; left is up x forward, forward read
// from the feet (ankle to toe, or the knees' bend) in every posed frame.
// Nothing is read from rest offsets: on some rigs (Bandai) bones at zero
// rotation lie along +X.

#include "skeleton/joint_topology.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace motionsim::detail {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitY();

class Topology {
 public:
  explicit Topology(const Skeleton& skeleton)
      : s_(skeleton), n_(skeleton.joint_count()), frames_(skeleton.posed_frame_count()) {
    children_.resize(n_);
    depth_.assign(n_, 0);
    for (int j = 1; j < n_; ++j) {
      children_[s_.parent(j)].push_back(j);
      depth_[j] = depth_[s_.parent(j)] + 1;
    }
    height_.assign(n_, 0.0);
    reach_.assign(n_, 1);
    for (int j = n_; j-- > 1;) reach_[s_.parent(j)] = std::max(reach_[s_.parent(j)], reach_[j] + 1);
    for (int k = 0; k < frames_; ++k) {
      for (int j = 0; j < n_; ++j) height_[j] += pos(k, j).dot(kUp) / frames_;
    }
  }

  TopologyJoints run() {
    TopologyJoints out;
    out.index.assign(kPaperJointCount, -1);
    if (frames_ == 0) {
      out.problem = "the skeleton has no posed frame to read its topology from";
      return out;
    }
    if (!find_legs(out)) return out;
    if (!find_arms(out)) return out;
    if (!check_humanoid(out)) return out;
    assign_sides(out);
    return out;
  }

 private:
  const Eigen::Vector3d& pos(int k, int j) const {
    return s_.posed_positions()[static_cast<std::size_t>(k) * n_ + j];
  }
  double bone(int a, int b) const {
    double sum = 0.0;
    for (int k = 0; k < frames_; ++k) sum += (pos(k, b) - pos(k, a)).norm();
    return sum / frames_;
  }
  bool in_subtree(int j, int top) const {
    while (j >= 0 && depth_[j] > depth_[top]) j = s_.parent(j);
    return j == top;
  }
  // From `top` down to `bottom` (inclusive).
  std::vector<int> path(int top, int bottom) const {
    std::vector<int> out;
    for (int j = bottom; j >= 0; j = s_.parent(j)) {
      out.push_back(j);
      if (j == top) break;
    }
    std::reverse(out.begin(), out.end());
    return out;
  }
  // From `top` down through the child reaching deepest (the lower index on a tie).
  std::vector<int> deepest_chain(int top) const {
    std::vector<int> out{top};
    for (int j = top; !children_[j].empty();) {
      int best = children_[j][0];
      for (int c : children_[j]) {
        if (reach_[c] > reach_[best]) best = c;
      }
      out.push_back(best);
      j = best;
    }
    return out;
  }
  // Position on `chain` of its proximal limb joint (hip/shoulder): the start
  // of the longest pair of consecutive bones with a third joint (ankle/wrist)
  // after them; -1 for chains of fewer than three joints.
  struct Limb {
    int top = -1;                                          // first joint below the branch point
    int upper = -1, middle = -1, lower = -1, beyond = -1;  // hip/knee/ankle/toe
    double length = 0.0;                                   // upper + middle bone
  };
  Limb limb(const std::vector<int>& chain) const {
    Limb out;
    if (chain.size() < 3) return out;
    std::vector<double> bones(chain.size() - 1);
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) bones[i] = bone(chain[i], chain[i + 1]);
    std::size_t best = 0;
    for (std::size_t i = 1; i + 2 < chain.size(); ++i) {
      if (bones[i] + bones[i + 1] > bones[best] + bones[best + 1] + 1e-9) best = i;
    }
    out.top = chain[0];
    out.upper = chain[best];
    out.middle = chain[best + 1];
    out.lower = chain[best + 2];
    out.beyond = best + 3 < chain.size() ? chain[best + 3] : -1;
    out.length = bones[best] + bones[best + 1];
    return out;
  }

  bool find_legs(TopologyJoints& out) {
    std::vector<int> leaves;
    for (int j = 0; j < n_; ++j) {
      if (children_[j].empty()) leaves.push_back(j);
    }
    std::stable_sort(leaves.begin(), leaves.end(),
                     [&](int a, int b) { return height_[a] < height_[b]; });
    // The lowest leaf and the lowest other leaf whose chains leave a common
    // joint with at least three joints each (not two ends of one foot).
    for (std::size_t ia = 0; ia < leaves.size() && ia < 4; ++ia) {
      const int a = leaves[ia];
      for (const int b : leaves) {
        if (b == a) continue;
        const int l = common_ancestor(s_, a, b);
        if (depth_[a] - depth_[l] < 3 || depth_[b] - depth_[l] < 3) continue;
        pelvis_ = l;
        leg_[0] = limb(path(child_toward(l, a), a));
        leg_[1] = limb(path(child_toward(l, b), b));
        foot_height_ = std::min(height_[a], height_[b]);
        out.index[0] = pelvis_;
        out.found = "pelvis " + s_.name(pelvis_) + ", legs " + s_.name(leg_[0].upper) + " and " +
                    s_.name(leg_[1].upper);
        return true;
      }
    }
    out.problem = "no two chains of three or more joints leave one joint and reach lowest (legs)";
    return false;
  }

  int child_toward(int top, int j) const {
    while (s_.parent(j) != top) j = s_.parent(j);
    return j;
  }

  bool find_arms(TopologyJoints& out) {
    const double leg_length = 0.5 * (leg_[0].length + leg_[1].length);
    double best_asymmetry = 0.0;
    std::vector<std::string> single;  // arm-like chains without a mirror
    for (int x = 0; x < n_; ++x) {
      if (in_leg(x)) continue;
      std::vector<Limb> limbs;
      for (int c : children_[x]) {
        if (in_leg(c) || in_subtree(pelvis_, c)) continue;
        const Limb l = limb(deepest_chain(c));
        if (l.upper >= 0 && l.length >= 0.4 * leg_length) limbs.push_back(l);
      }
      for (std::size_t i = 0; i < limbs.size(); ++i) {
        for (std::size_t k = i + 1; k < limbs.size(); ++k) {
          const double asymmetry = std::abs(limbs[i].length - limbs[k].length) /
                                   std::max(limbs[i].length, limbs[k].length);
          if (asymmetry > 0.15) continue;
          if (arm_root_ >= 0 && asymmetry >= best_asymmetry) continue;
          best_asymmetry = asymmetry;
          arm_root_ = x;
          arm_[0] = limbs[i];
          arm_[1] = limbs[k];
        }
      }
      for (const Limb& l : limbs) single.push_back(s_.name(l.upper));
    }
    if (arm_root_ < 0) {
      out.problem = single.empty()
                        ? "no arm chains (two mirrored chains of three or more joints "
                          "above the pelvis)"
                        : "one arm chain only (at " + single[0] + "), no mirrored second arm";
      return false;
    }
    out.found += ", arms " + s_.name(arm_[0].upper) + " and " + s_.name(arm_[1].upper) +
                 " (leaving " + s_.name(arm_root_) + ")";
    return true;
  }

  bool in_leg(int j) const { return in_subtree(j, leg_[0].top) || in_subtree(j, leg_[1].top); }

  bool check_humanoid(TopologyJoints& out) {
    const double leg_height = height_[pelvis_] - foot_height_;
    if (!(leg_height > 0.0)) {
      out.problem = "the legs' ends are not below the pelvis " + s_.name(pelvis_);
      return false;
    }
    if (height_[arm_root_] - height_[pelvis_] < 0.2 * leg_height) {
      out.problem =
          "the arm chains leave " + s_.name(arm_root_) + ", not above the pelvis (a quadruped?)";
      return false;
    }
    const double hands = std::min(height_[arm_[0].lower], height_[arm_[1].lower]);
    if (hands - foot_height_ < 0.25 * leg_height) {
      out.problem = "the arm chains reach the ground as the legs do (a quadruped?)";
      return false;
    }
    return true;
  }

  // Left of the body in frame k: up x forward, forward from the feet (ankle
  // to toe) and the knees' bend (knee ahead of the hip-ankle line), not
  // normalized: a frame where a foot points down or a leg is straight says
  // little and weighs little.
  std::optional<Eigen::Vector3d> left(int k) const {
    Eigen::Vector3d forward = Eigen::Vector3d::Zero();
    for (const Limb& l : leg_) {
      if (l.beyond >= 0) forward += pos(k, l.beyond) - pos(k, l.lower);
      forward += pos(k, l.middle) - 0.5 * (pos(k, l.upper) + pos(k, l.lower));
    }
    forward -= forward.dot(kUp) * kUp;
    if (!(forward.norm() > 1e-9)) return std::nullopt;
    return kUp.cross(forward);
  }

  // Lateral offset of a limb's proximal joint (hip, shoulder) from its
  // branch point, summed over the frames (the knee, ankle and hand swing
  // forward and back far more than they sit to one side).
  double lateral(const Limb& l, int from) const {
    double sum = 0.0;
    for (int k = 0; k < frames_; ++k) {
      const std::optional<Eigen::Vector3d> side = left(k);
      if (side) sum += (pos(k, l.upper) - pos(k, from)).dot(*side);
    }
    return sum;
  }

  void assign_sides(TopologyJoints& out) {
    const double leg0 = lateral(leg_[0], pelvis_), leg1 = lateral(leg_[1], pelvis_);
    const double arm0 = lateral(arm_[0], arm_root_), arm1 = lateral(arm_[1], arm_root_);
    if (!(leg0 * leg1 < 0.0) || !(arm0 * arm1 < 0.0)) {
      out.problem =
          "cannot tell left from right: the limbs are not on opposite sides of the body "
          "facing the feet's direction";
      return;
    }
    const Limb& lleg = leg0 > 0.0 ? leg_[0] : leg_[1];
    const Limb& rleg = leg0 > 0.0 ? leg_[1] : leg_[0];
    const Limb& larm = arm0 > 0.0 ? arm_[0] : arm_[1];
    const Limb& rarm = arm0 > 0.0 ? arm_[1] : arm_[0];
    auto set = [&](PaperJoint p, int j) { out.index[static_cast<int>(p)] = j; };
    set(PaperJoint::kLShoulder, larm.upper);
    set(PaperJoint::kLElbow, larm.middle);
    set(PaperJoint::kRShoulder, rarm.upper);
    set(PaperJoint::kRElbow, rarm.middle);
    set(PaperJoint::kLHip, lleg.upper);
    set(PaperJoint::kLKnee, lleg.middle);
    set(PaperJoint::kRHip, rleg.upper);
    set(PaperJoint::kRKnee, rleg.middle);
  }

  const Skeleton& s_;
  int n_;
  int frames_;
  std::vector<std::vector<int>> children_;
  std::vector<int> depth_;
  std::vector<int> reach_;  // joints on the longest downward path, self included
  std::vector<double> height_;
  int pelvis_ = -1;
  int arm_root_ = -1;
  double foot_height_ = 0.0;
  Limb leg_[2];
  Limb arm_[2];
};

}  // namespace

int common_ancestor(const Skeleton& skeleton, int a, int b) {
  auto depth = [&](int j) {
    int d = 0;
    for (int p = skeleton.parent(j); p >= 0; p = skeleton.parent(p)) ++d;
    return d;
  };
  int da = depth(a), db = depth(b);
  while (da > db) a = skeleton.parent(a), --da;
  while (db > da) b = skeleton.parent(b), --db;
  while (a != b) a = skeleton.parent(a), b = skeleton.parent(b);
  return a;
}

TopologyJoints find_joints_by_topology(const Skeleton& skeleton) {
  return Topology(skeleton).run();
}

TopologyJoints topology_of(const Skeleton& skeleton) {
  const TopologyJoints* stored = skeleton.topology_joints();
  if (stored != nullptr && stored->index.size() == kPaperJointCount) return *stored;
  return find_joints_by_topology(skeleton);
}

}  // namespace motionsim::detail

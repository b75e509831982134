// resolve_joints: the joint map, then names, then topology (see joint_map.h).

#include "skeleton/joint_resolver.h"

#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/skeleton/joint_names.h"
#include "motionsim/skeleton/posed_frames.h"
#include "skeleton/joint_topology.h"

namespace motionsim {
namespace {

// Paper joint index of a sided limb part: lshoulder .. lknee, rshoulder .. rknee.
int paper_index(JointPart part, JointSide side) {
  const int offset = static_cast<int>(part) - 1;  // shoulder 0 .. knee 3
  return 1 + offset + (side == JointSide::kRight ? 4 : 0);
}

int depth_of(const Skeleton& skeleton, int j) {
  int d = 0;
  for (int p = skeleton.parent(j); p >= 0; p = skeleton.parent(p)) ++d;
  return d;
}

bool is_ancestor_or_self(const Skeleton& skeleton, int ancestor, int j) {
  for (; j >= 0; j = skeleton.parent(j)) {
    if (j == ancestor) return true;
  }
  return false;
}

std::string_view topology_detail(int paper) {
  if (paper == 0) return "the joint both leg chains leave";
  switch ((paper - 1) % 4) {
    case 0:
      return "arm chain, proximal joint of its two longest bones";
    case 1:
      return "arm chain, joint after the shoulder";
    case 2:
      return "leg chain, proximal joint of its two longest bones";
    default:
      return "leg chain, joint after the hip";
  }
}

// Names: the best-ranked match per paper joint, the joint nearest the root
// among equals (Rigify's `DEF-upper_arm.L` above its `.001` segment).
void resolve_by_name(const Skeleton& skeleton, JointResolution& out,
                     std::array<int, kPaperJointCount>& rank) {
  rank.fill(1 << 20);
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const JointNameParse name = parse_joint_name(skeleton.name(j));
    const std::optional<JointNameMatch> match = match_joint_name(name);
    if (!match) continue;
    const int paper = match->part == JointPart::kRoot ? 0 : paper_index(match->part, name.side);
    ResolvedJoint& slot = out.joints[paper];
    if (slot.rule == JointRule::kJointMap) continue;
    const bool better =
        slot.index < 0 || match->rank < rank[paper] ||
        (match->rank == rank[paper] && depth_of(skeleton, j) < depth_of(skeleton, slot.index));
    if (!better) continue;
    rank[paper] = match->rank;
    slot.index = j;
    slot.rule = JointRule::kName;
    slot.detail = std::string(match->word) + ": " + std::string(match->conventions);
  }
}

// The root must be above both hips: a `Hips` elsewhere (or none) gives way
// to the hips' nearest common ancestor.
void settle_root(const Skeleton& skeleton, JointResolution& out) {
  ResolvedJoint& root = out.joints[0];
  const int lhip = out.joints[static_cast<int>(PaperJoint::kLHip)].index;
  const int rhip = out.joints[static_cast<int>(PaperJoint::kRHip)].index;
  if (root.rule == JointRule::kJointMap || lhip < 0 || rhip < 0) return;
  if (root.index >= 0 && is_ancestor_or_self(skeleton, root.index, lhip) &&
      is_ancestor_or_self(skeleton, root.index, rhip) && root.index != lhip && root.index != rhip)
    return;
  int common = detail::common_ancestor(skeleton, lhip, rhip);
  if ((common == lhip || common == rhip) && skeleton.parent(common) >= 0)
    common = skeleton.parent(common);
  root.index = common;
  root.rule = JointRule::kTopology;
  root.detail = "the hips' nearest common ancestor";
}

std::string describe_found(const Skeleton& skeleton, const JointResolution& resolution) {
  std::string out;
  for (int i = 0; i < kPaperJointCount; ++i) {
    const ResolvedJoint& joint = resolution.joints[i];
    if (joint.index < 0) continue;
    if (!out.empty()) out += ", ";
    out += std::string(paper_joint_name(static_cast<PaperJoint>(i))) + "=" +
           skeleton.name(joint.index);
  }
  return out.empty() ? "none" : out;
}

}  // namespace

std::string_view joint_rule_name(JointRule rule) {
  switch (rule) {
    case JointRule::kJointMap:
      return "joint map";
    case JointRule::kName:
      return "name";
    case JointRule::kTopology:
      return "topology";
    default:
      return "missing";
  }
}

JointMap JointResolution::map(const std::string& source) const {
  // The joint map is what resolves it: a front end names its argument.
  if (!complete()) throw Error(ErrorKind::kIncompatible, problem, source, 0, "joint_map");
  JointMap out;
  for (int i = 0; i < kPaperJointCount; ++i) out.index[i] = joints[i].index;
  return out;
}

JointResolution resolve_joints(const Skeleton& skeleton, const JointMapOverrides& overrides) {
  JointResolution out;
  std::string unmapped;
  // 1. The user's map.
  for (int i = 0; i < kPaperJointCount; ++i) {
    const auto it = overrides.find(std::string(paper_joint_name(static_cast<PaperJoint>(i))));
    if (it == overrides.end()) continue;
    ResolvedJoint& joint = out.joints[i];
    joint.rule = JointRule::kJointMap;
    joint.detail = it->second;
    if (const std::optional<int> found = detail::find_rig_joint(skeleton, it->second)) {
      joint.index = *found;
    } else {
      if (!unmapped.empty()) unmapped += ", ";
      unmapped += std::string(paper_joint_name(static_cast<PaperJoint>(i))) + " (mapped to '" +
                  it->second + "')";
    }
  }
  // 2. Names.
  std::array<int, kPaperJointCount> rank{};
  resolve_by_name(skeleton, out, rank);
  // 3. Topology, for what is still missing and to check what names found.
  const TopologyJoints topology = detail::topology_of(skeleton);
  auto taken = [&](int j) {
    for (const ResolvedJoint& other : out.joints) {
      if (other.index == j) return true;
    }
    return false;
  };
  for (int i = 1; i < kPaperJointCount; ++i) {
    ResolvedJoint& joint = out.joints[i];
    const int by_topology = topology.complete() ? topology.index[i] : -1;
    // A joint the names gave another paper joint is not taken twice.
    if (joint.rule == JointRule::kMissing && by_topology >= 0 && !taken(by_topology)) {
      joint.index = by_topology;
      joint.rule = JointRule::kTopology;
      joint.detail = std::string(topology_detail(i));
    } else if (joint.rule == JointRule::kName && by_topology >= 0 && by_topology != joint.index) {
      out.warnings.push_back(std::string(paper_joint_name(static_cast<PaperJoint>(i))) +
                             ": the name says " + skeleton.name(joint.index) +
                             ", the topology says " + skeleton.name(by_topology) +
                             " (the name is used)");
    }
  }
  settle_root(skeleton, out);
  if (out.joints[0].index < 0 && topology.complete()) {
    out.joints[0] = {topology.index[0], JointRule::kTopology, std::string(topology_detail(0))};
  }

  std::string missing;
  std::string lines;
  for (int i = 0; i < kPaperJointCount; ++i) {
    if (out.joints[i].index >= 0 || out.joints[i].rule == JointRule::kJointMap) continue;
    const std::string paper(paper_joint_name(static_cast<PaperJoint>(i)));
    if (!missing.empty()) missing += ", ";
    missing += paper;
    lines += " '" + paper + ",<rig joint>'";
  }
  if (!unmapped.empty()) missing = missing.empty() ? unmapped : unmapped + ", " + missing;
  if (!missing.empty()) {
    std::string why =
        topology.complete() ? "the topology rule found the joints but disagrees" : topology.problem;
    if (!topology.found.empty()) why += "; it found " + topology.found;
    out.problem = "cannot find paper joint(s) " + missing +
                  " on this rig (by name: " + describe_found(skeleton, out) +
                  "; by topology: " + why + "); it has: " + detail::list_joint_names(skeleton) +
                  " (give a joint map of paper_joint,rig_joint lines" +
                  (lines.empty() ? std::string() : ", e.g." + lines) + ")";
  }
  return out;
}

JointResolution resolve_joints(const Motion& motion, const JointMapOverrides& overrides) {
  if (motion.skeleton().posed_frame_count() > 0)
    return resolve_joints(motion.skeleton(), overrides);
  std::vector<Eigen::Vector3d> positions = sample_posed_positions(motion);
  if (positions.empty()) return resolve_joints(motion.skeleton(), overrides);
  return resolve_joints(motion.skeleton().with_posed_positions(std::move(positions)), overrides);
  // (with_posed_positions without a stored result: topology_of computes it)
}

}  // namespace motionsim

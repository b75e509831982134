#pragma once
// Resolving the paper's joints (root plus left/right shoulder, elbow, hip,
// knee) on a rig, and selecting the joints a metric runs on.
//
// Three rules, in this order, each joint recording the one that found it:
//  1. the user's joint map (a CSV of `paper_joint,rig_joint` lines), which
//     overrides the others joint by joint;
//  2. names, understood by joint_names.h: Vicon/MotionBuilder/CMU, Mixamo,
//     Rokoko, SMPL/SMPL-X, Unreal (UE4/UE5 mannequin), Unity Humanoid,
//     Blender Rigify (DEF-/ORG-), 3ds Max Biped, Daz/Poser, Bandai and the
//     BCU rig; the root is the `Hips`/`Pelvis` joint above both hips, else
//     the hips' nearest common ancestor;
//  3. topology, for the joints names leave unfound, from the hierarchy and
//     the posed frames a loader attaches to the skeleton
//     (Skeleton::posed_positions): the pelvis, the two legs (the chains
//     reaching lowest), the two arms (mirrored chains above the pelvis), the
//     hip/knee and shoulder/elbow by chain position, left and right from the
//     facing direction of the feet.
// Where names and topology both find a joint and disagree, the names win
// and the resolution carries a warning. A rig neither rule reads fully (a
// quadruped, a missing limb) is refused with what was found and the joint
// map lines to write.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/core/skeleton.h"

namespace motionsim {

enum class PaperJoint : int {
  kRoot,
  kLShoulder,
  kLElbow,
  kLHip,
  kLKnee,
  kRShoulder,
  kRElbow,
  kRHip,
  kRKnee
};
inline constexpr int kPaperJointCount = 9;

// "root", "lshoulder", "lelbow", "lhip", "lknee", "rshoulder", "relbow", "rhip", "rknee".
std::string_view paper_joint_name(PaperJoint joint);
std::optional<PaperJoint> parse_paper_joint(std::string_view name);

// paper joint name -> rig joint name, as read from a user's CSV map.
using JointMapOverrides = std::map<std::string, std::string>;

// Parses a CSV map file. Accepts an optional header line `paper_joint,rig_joint`,
// blank lines and `#` comments. Throws Error(kCorruptInput) naming the file
// and line on an unknown paper joint, a duplicate, or a malformed line;
// load_joint_map_csv also Error(kNotFound) for a file it cannot open and
// Error(kResourceLimit) for one over 1 MiB.
JointMapOverrides load_joint_map_csv(const std::string& path);
JointMapOverrides parse_joint_map_csv(std::string_view text, const std::string& path_for_errors);

// The paper's joints resolved to joint indices of one skeleton.
struct JointMap {
  std::array<int, kPaperJointCount> index{};
  int root() const { return index[0]; }
  int at(PaperJoint joint) const { return index[static_cast<int>(joint)]; }
  // The eight measured joints in the paper's order (lshoulder .. rknee).
  std::vector<int> measured() const;
};

// Which rule found a paper joint.
enum class JointRule { kMissing, kJointMap, kName, kTopology };
std::string_view joint_rule_name(JointRule rule);  // "missing", "joint map", "name", "topology"

struct ResolvedJoint {
  int index = -1;  // -1 when not found
  JointRule rule = JointRule::kMissing;
  // name: the word matched and the conventions using it ("upperarm: Unity
  // Humanoid, Unreal, ..."); topology: the chain position read
  // ("leg chain, proximal joint"); joint map: the CSV's joint name.
  std::string detail;
};

struct JointResolution {
  std::array<ResolvedJoint, kPaperJointCount> joints;  // in PaperJoint order
  std::vector<std::string> warnings;                   // e.g. names and topology disagree
  // Empty when every paper joint was found; otherwise one line: the joints
  // missing, what each rule found, the rig's joints and the joint map lines
  // to write.
  std::string problem;
  bool complete() const { return problem.empty(); }
  // The indices; throws Error(kIncompatible) with `problem` naming `source`
  // when incomplete.
  JointMap map(const std::string& source = {}) const;
};

// Never throws for a rig it cannot read: the result says what is missing.
JointResolution resolve_joints(const Skeleton& skeleton, const JointMapOverrides& overrides = {});
// The same for a motion whose skeleton carries no posed frames (one built
// in memory): they are sampled from the motion first.
JointResolution resolve_joints(const Motion& motion, const JointMapOverrides& overrides = {});

// resolve_joints(...).map(source): throws Error(kIncompatible) listing the
// missing paper joints, what was found and the joints the rig has, naming
// `source`.
JointMap resolve_joint_map(const Skeleton& skeleton, const JointMapOverrides& overrides = {},
                           const std::string& source = {});

// Which joints to measure, as a user says it: "paper" (the eight), "all"
// (every joint both rigs share by name, root excluded), or a comma list of
// paper joint names or rig joint names.
struct JointSelection {
  std::string spec = "paper";
};

// Joint indices chosen in two rigs, matched one to one, plus each rig's root.
struct JointPairing {
  std::vector<std::string> names;  // a display name per matched joint
  std::vector<int> a;
  std::vector<int> b;
  int root_a = 0;
  int root_b = 0;
  int size() const { return static_cast<int>(a.size()); }
};

// Throws Error(kIncompatible) when a requested joint is missing in either rig
// and Error(kInvalidArgument) on an empty selection.
// `source_a` and `source_b` name the clips in error messages (their paths).
JointPairing pair_joints(const Skeleton& a, const Skeleton& b, const JointSelection& selection,
                         const JointMapOverrides& overrides = {},
                         const std::string& source_a = "first clip",
                         const std::string& source_b = "second clip");
// The same with one map per rig (clips from different rigs, each with its
// own map): `overrides_a` resolves the paper joints on `a`, `overrides_b` on `b`.
JointPairing pair_joints(const Skeleton& a, const Skeleton& b, const JointSelection& selection,
                         const JointMapOverrides& overrides_a, const JointMapOverrides& overrides_b,
                         const std::string& source_a, const std::string& source_b);

// Whether `selection` is "all" (any case, spaces around ignored): every
// joint two rigs share by name, so the joints of a clip depend on the clip
// it is paired with.
bool selects_every_joint(const JointSelection& selection);

// The same selection on one rig (for export and single-clip work).
struct JointSubset {
  std::vector<std::string> names;
  std::vector<int> index;
  int root = 0;
};
JointSubset select_joints(const Skeleton& skeleton, const JointSelection& selection,
                          const JointMapOverrides& overrides = {}, const std::string& source = {});

}  // namespace motionsim

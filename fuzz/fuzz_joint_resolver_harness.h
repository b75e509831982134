#pragma once
// What fuzz_joint_resolver checks on one input, shared with the regression
// replay (tests/fuzz_regressions): the BVH reader on the bytes, then the
// joint resolver on what it read, whose answer must be consistent whether
// or not the rig resolves. Throws motionsim::Error for input the reader
// refuses; calls `fail` with a reason for a broken promise.

#include <set>
#include <string>
#include <string_view>

#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/skeleton/joint_names.h"

namespace motionsim::fuzzing {

template <typename Fail>
void check_joint_resolution(std::string_view text, Fail fail) {
  const Motion motion = parse_bvh(text, "fuzz.bvh");
  const Skeleton& skeleton = motion.skeleton();
  for (int j = 0; j < skeleton.joint_count(); ++j)
    (void)match_joint_name(parse_joint_name(skeleton.name(j)));
  const JointResolution resolution = resolve_joints(skeleton);
  std::set<int> measured;
  for (int i = 0; i < kPaperJointCount; ++i) {
    const ResolvedJoint& joint = resolution.joints[i];
    if (joint.index < -1 || joint.index >= skeleton.joint_count()) fail("joint index out of range");
    if ((joint.index < 0) != (joint.rule == JointRule::kMissing)) fail("rule and index disagree");
    if (i > 0 && joint.index >= 0 && !measured.insert(joint.index).second)
      fail("one rig joint resolved as two paper joints");
  }
  for (int i = 0; i < kPaperJointCount; ++i) {
    if (resolution.complete() && resolution.joints[i].index < 0)
      fail("complete with a joint missing");
  }
  if (resolution.problem.find('\n') != std::string::npos) fail("the problem is not one line");
  // The entry points every caller uses agree with the resolution.
  try {
    const JointMap map = resolve_joint_map(skeleton, {}, "fuzz.bvh");
    if (!resolution.complete()) fail("resolve_joint_map found what resolve_joints did not");
    for (int i = 0; i < kPaperJointCount; ++i) {
      if (map.index[i] != resolution.joints[i].index) fail("resolve_joint_map disagrees");
    }
    const JointPairing pairing = pair_joints(skeleton, skeleton, JointSelection{"paper"});
    if (pairing.size() != 8) fail("pair_joints did not pair eight joints");
  } catch (const Error& e) {
    if (resolution.complete()) fail("a complete resolution threw");
    if (e.kind() != ErrorKind::kIncompatible) fail("refusal with the wrong error kind");
  }
}

}  // namespace motionsim::fuzzing

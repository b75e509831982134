#pragma once
// Real hierarchies with their joints renamed to each naming convention, for
// the resolver's tests: a base motion (the synthetic human, a Bandai take, a
// BCU take) whose joints are given roles by hand, and per convention the
// name of each role. What the resolver must find is read from the roles,
// never from the resolver.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim::testing {

enum class Role {
  kGround,  // a static node above the pelvis (Bandai joint_Root)
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kClavicle,
  kUpperArm,
  kForeArm,
  kHand,
  kThigh,
  kCalf,
  kFoot,
  kToe,
  kCount
};

struct SidedRole {
  Role role = Role::kGround;
  int side = 0;  // 0 none, 1 left, 2 right
};

struct Convention {
  std::string name;
  std::string left, right;  // what replaces '%' in a pattern
  std::array<std::string, static_cast<int>(Role::kCount)> patterns;
};

// Vicon/MotionBuilder/CMU, Mixamo, SMPL/SMPL-X, UE4/UE5, Unity Humanoid,
// Rigify DEF-/ORG-, 3ds Max Biped (spaces and underscores), Rokoko, Bandai,
// Daz/Poser.
const std::vector<Convention>& conventions();

// Base joint name -> role; joints without one are renamed "x_<index>".
using RoleTable = std::map<std::string, SidedRole>;
const RoleTable& synthetic_human_roles();
const RoleTable& bandai_roles();
const RoleTable& bcu_roles();

// The paper joints the roles say (index by PaperJoint), -1 where absent.
std::array<int, kPaperJointCount> expected_joints(const Skeleton& base, const RoleTable& roles);

// The base motion with every joint renamed: by role through `convention`,
// others "x_<index>". At most `max_frames` frames kept (evenly spread).
Motion renamed_motion(const Motion& base, const RoleTable& roles, const Convention& convention,
                      int max_frames = 64);
// Every joint renamed by `name_of(index)`.
Motion renamed_motion(const Motion& base, const std::vector<std::string>& names,
                      int max_frames = 64);
// "joint_00", "joint_01", ...
std::vector<std::string> numbered_names(int count);

// The synthetic human (Vicon names) walking, 64 frames.
Motion synthetic_human_motion();

// The motion written as BVH text and read back (so the reader attaches the
// posed frames as it does for files).
Motion through_bvh(const Motion& motion, const std::string& name);

}  // namespace motionsim::testing

#pragma once
// The joint resolver's topology rule: the paper's joints found from the
// hierarchy and the skeleton's posed frames alone, for rigs whose names say
// nothing (see joint_map.h).

#include "motionsim/core/skeleton.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim::detail {

// From the skeleton's posed positions (a problem when it has none). Up is
// the world +Y axis (BVH and the FBX reader's output are Y-up).
TopologyJoints find_joints_by_topology(const Skeleton& skeleton);

// The skeleton's stored result (Skeleton::topology_joints) when it has one,
// else find_joints_by_topology.
TopologyJoints topology_of(const Skeleton& skeleton);

// The deepest joint that is an ancestor of (or equal to) both.
int common_ancestor(const Skeleton& skeleton, int a, int b);

}  // namespace motionsim::detail

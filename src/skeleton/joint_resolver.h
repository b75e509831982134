#pragma once
// Helpers the joint map and the resolver share.

#include <optional>
#include <string>
#include <string_view>

#include "motionsim/core/skeleton.h"

namespace motionsim::detail {

// Exact name first, then the name without its namespace, case-insensitive.
std::optional<int> find_rig_joint(const Skeleton& skeleton, std::string_view name);
// "a, b, c": every joint of the rig.
std::string list_joint_names(const Skeleton& skeleton);

}  // namespace motionsim::detail

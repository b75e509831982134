#pragma once
// BVH reading and writing (own parser: Assimp's importer drops the authored
// channel values).
//
// Reading accepts any channel order per joint, any subset of the six
// channels, End Site, CRLF, tabs, exponent notation. Root position channels
// are absolute (they replace the root OFFSET, as Blender and MotionBuilder
// write them). Errors name the file and line.

#include <ostream>
#include <string>
#include <string_view>

#include "motionsim/core/motion.h"

namespace motionsim {

Motion read_bvh_file(const std::string& path);
// `path_for_errors` is only used in messages.
Motion parse_bvh(std::string_view text, const std::string& path_for_errors);

// Writes the skeleton with each joint's channel layout (the one read, or
// for skeletons without one: 6 channels on the root, 3 rotation channels in
// the joint's order elsewhere) and the Euler values (derived from rotations
// when the motion has none). Values are written with enough digits that a
// read reproduces them to 1e-9.
void write_bvh(const Motion& motion, std::ostream& out);
void write_bvh_file(const Motion& motion, const std::string& path);  // atomic

}  // namespace motionsim

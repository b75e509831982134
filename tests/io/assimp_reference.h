#pragma once
// The FBX path the library had before its own reader (Assimp 5.2 and its
// baked keys), kept in the tests only as a second oracle: global joint
// positions of a take as Assimp sees them.
//
// Frame i is Assimp tick i (key times relative to the take start at the
// file's frame rate); keys are looked up by time, linear / slerp between
// them. A node's global transform is the product of its ancestors' and its
// own local transforms: a node with an animation channel uses the channel
// (which Assimp bakes to the complete local transform, pivot helpers
// included), the others their static transform.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace motionsim::testing::assimpref {

struct Take {
  int frame_count = 0;
  // Global position of every animated node, by name, per frame.
  std::map<std::string, std::vector<Eigen::Vector3d>> positions;
};

// Throws std::runtime_error when Assimp cannot read the file.
Take load_take(const std::string& path, int frame_count);

}  // namespace motionsim::testing::assimpref

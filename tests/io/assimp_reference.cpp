#include "assimp_reference.h"

#include <assimp/config.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <stdexcept>
#include <string_view>

namespace motionsim::testing::assimpref {
namespace {

constexpr std::string_view kHelperMarker = "_$AssimpFbx$_";
constexpr double kKeyTimeTolerance = 1e-4;  // ticks

bool is_helper(const aiNode* node) {
  return std::string_view(node->mName.C_Str()).find(kHelperMarker) != std::string_view::npos;
}

Eigen::Affine3d to_affine(const aiMatrix4x4& m) {
  Eigen::Matrix4d matrix;
  matrix << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return Eigen::Affine3d(matrix);
}

struct Bracket {
  unsigned lo = 0;
  unsigned hi = 0;
  double weight = 0.0;
};

template <typename Key>
Bracket bracket(const Key* keys, unsigned count, double t) {
  unsigned hi = 0;
  while (hi < count && keys[hi].mTime < t - kKeyTimeTolerance) ++hi;
  if (hi == count) return {count - 1, count - 1, 0.0};
  if (keys[hi].mTime <= t + kKeyTimeTolerance || hi == 0) return {hi, hi, 0.0};
  const unsigned lo = hi - 1;
  return {lo, hi, (t - keys[lo].mTime) / (keys[hi].mTime - keys[lo].mTime)};
}

Eigen::Affine3d sample(const aiNodeAnim& channel, double t) {
  const Bracket p = bracket(channel.mPositionKeys, channel.mNumPositionKeys, t);
  const Bracket r = bracket(channel.mRotationKeys, channel.mNumRotationKeys, t);
  const Bracket s = bracket(channel.mScalingKeys, channel.mNumScalingKeys, t);
  auto vec = [](const aiVector3D& v) { return Eigen::Vector3d(v.x, v.y, v.z); };
  auto quat = [](const aiQuaternion& q) {
    return Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized();
  };
  const Eigen::Vector3d position = (1.0 - p.weight) * vec(channel.mPositionKeys[p.lo].mValue) +
                                   p.weight * vec(channel.mPositionKeys[p.hi].mValue);
  const Eigen::Quaterniond rotation =
      quat(channel.mRotationKeys[r.lo].mValue)
          .slerp(r.weight, quat(channel.mRotationKeys[r.hi].mValue));
  const Eigen::Vector3d scaling = (1.0 - s.weight) * vec(channel.mScalingKeys[s.lo].mValue) +
                                  s.weight * vec(channel.mScalingKeys[s.hi].mValue);
  Eigen::Affine3d out = Eigen::Affine3d::Identity();
  out.translate(position).rotate(rotation).scale(scaling);
  return out;
}

}  // namespace

Take load_take(const std::string& path, int frame_count) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ANIMATIONS, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_MATERIALS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_OPTIMIZE_EMPTY_ANIMATION_CURVES, false);
  importer.SetPropertyBool(AI_CONFIG_FBX_CONVERT_TO_M, false);
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr || scene->mRootNode == nullptr || scene->mNumAnimations == 0) {
    throw std::runtime_error("Assimp cannot read " + path + ": " + importer.GetErrorString());
  }
  const aiAnimation& animation = *scene->mAnimations[0];
  std::map<std::string, const aiNodeAnim*> channels;
  for (unsigned c = 0; c < animation.mNumChannels; ++c)
    channels[animation.mChannels[c]->mNodeName.C_Str()] = animation.mChannels[c];

  Take take;
  take.frame_count = frame_count;
  // Node paths from the scene root's children down to each animated node.
  struct Entry {
    const aiNode* node;
    std::vector<const aiNode*> path;
  };
  std::vector<Entry> stack;
  for (unsigned c = 0; c < scene->mRootNode->mNumChildren; ++c)
    stack.push_back({scene->mRootNode->mChildren[c], {}});
  std::vector<Entry> animated;
  while (!stack.empty()) {
    Entry entry = std::move(stack.back());
    stack.pop_back();
    entry.path.push_back(entry.node);
    if (!is_helper(entry.node) && channels.count(entry.node->mName.C_Str()))
      animated.push_back(entry);
    for (unsigned c = 0; c < entry.node->mNumChildren; ++c)
      stack.push_back({entry.node->mChildren[c], entry.path});
  }
  for (const Entry& entry : animated) {
    std::vector<Eigen::Vector3d>& out = take.positions[entry.node->mName.C_Str()];
    for (int f = 0; f < frame_count; ++f) {
      const double t = f;
      Eigen::Affine3d global = Eigen::Affine3d::Identity();
      // Group each real node with its helpers; a node whose own channel
      // exists and whose helpers have none replaces the whole group.
      std::size_t group_begin = 0;
      for (std::size_t i = 0; i < entry.path.size(); ++i) {
        const aiNode* node = entry.path[i];
        if (is_helper(node)) continue;
        bool helpers_animated = false;
        for (std::size_t h = group_begin; h < i; ++h)
          helpers_animated |= channels.count(entry.path[h]->mName.C_Str()) > 0;
        const auto own = channels.find(node->mName.C_Str());
        if (own != channels.end() && !helpers_animated) {
          global = global * sample(*own->second, t);
        } else {
          for (std::size_t h = group_begin; h <= i; ++h) {
            const auto it = channels.find(entry.path[h]->mName.C_Str());
            global = global * (it != channels.end() ? sample(*it->second, t)
                                                    : to_affine(entry.path[h]->mTransformation));
          }
        }
        group_begin = i + 1;
      }
      out.push_back(global.translation());
    }
  }
  return take;
}

}  // namespace motionsim::testing::assimpref

// FBX reading through Assimp 5.2.
//
// Pipeline: read the file into memory, validate its structure ourselves
// (fbx_validate.cpp: Assimp trusts corrupted files), hand the bytes to
// Assimp, then bake its first animation into a Motion.
//
// Frames. Assimp reports key times in ticks relative to the take's start
// (the AnimationStack's LocalStart, the same as the take's LocalTime start),
// with mTicksPerSecond the file's frame rate (GlobalSettings TimeMode /
// CustomFrameRate). Frame i of the Motion is FBX time
//     LocalStart + i / fps,   i = 0 .. N-1,   N = round(mDuration in frames) + 1,
// i.e. the take's declared span [LocalStart, LocalStop] sampled at every frame,
// both ends included. For the BCU takes (LocalStart = 1/120 s) frame i is
// key i+1 of the curves, at (i+1)/120 s; key 0 (time 0, an exact copy of
// key 1, tick -1 in Assimp) lies before the span and is not a frame.
// Each joint is looked up by time: a key within 1e-4 frame of the sample time
// is used as is; otherwise the neighbouring keys are interpolated (linear for
// translations, slerp for rotations), clamped to the first/last key outside.
//
// Joints. Assimp represents FBX pivots with helper nodes `X_$AssimpFbx$_...`
// (Translation, PreRotation, Rotation, ...) above the real node X. When only
// X has an animation channel, that channel is X's complete local transform
// (translation * pre-rotation * rotation * post-rotation) and the helpers are
// redundant: applying them too would apply pre-rotations twice. So helpers
// are never joints; a joint's local transform is its channel, and the
// helpers only contribute when they carry channels of their own (Assimp's
// "complex" pivot chains) or belong to an unanimated node between two joints.
// Joints are the animated nodes that are not FBX Null nodes, parents before
// children; with several top-level candidates the one with the largest
// subtree is the skeleton root. Transforms of the nodes above the root (e.g.
// the `char1`/`Solving` nulls of the BCU rig, identity there) are baked into
// the root's channel so that global positions are preserved.
//
// Units: the file's own length unit (cm for FBX files with UnitScaleFactor 1).
// AI_CONFIG_FBX_CONVERT_TO_M is off (its default, set explicitly), no
// aiProcess_GlobalScale is requested, and the transform of Assimp's own scene
// root (where unit or axis conversion would go) is not applied.

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <map>
#include <string_view>
#include <vector>

#include "io/fbx_model_facts.h"
#include "io/fbx_validate.h"
#include "io/isolated_load.h"
#include "motionsim/core/error.h"
#include "motionsim/io/fbx.h"

namespace motionsim {
namespace {

constexpr std::string_view kHelperMarker = "_$AssimpFbx$_";
constexpr int kMaxJoints = 10000;
constexpr double kKeyTimeTolerance = 1e-4;  // in ticks (frames for FBX)

bool is_helper(const aiNode* node) {
  return std::string_view(node->mName.C_Str()).find(kHelperMarker) != std::string_view::npos;
}

bool is_null_node(const aiNode* node) {
  bool is_null = false;
  return node->mMetaData != nullptr && node->mMetaData->Get("IsNull", is_null) && is_null;
}

Eigen::Isometry3d to_isometry(const aiMatrix4x4& m) {
  Eigen::Matrix4d matrix;
  matrix << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  // Drops any scale: a Motion has none. Polar decomposition keeps the rotation.
  out.linear() = Eigen::Affine3d(matrix).rotation();
  out.translation() = matrix.block<3, 1>(0, 3);
  return out;
}

// A channel's keys, checked and converted once.
struct Track {
  std::vector<double> position_times;
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> rotation_times;
  std::vector<Eigen::Quaterniond> rotations;
};

Track make_track(const aiNodeAnim& channel, const std::string& path) {
  const std::string name = channel.mNodeName.C_Str();
  if (channel.mNumPositionKeys == 0 || channel.mNumRotationKeys == 0 || channel.mPositionKeys == nullptr ||
      channel.mRotationKeys == nullptr) {
    throw_invalid_input(path, 0, "animation channel of '" + name + "' has no keys");
  }
  Track track;
  track.position_times.reserve(channel.mNumPositionKeys);
  track.positions.reserve(channel.mNumPositionKeys);
  for (unsigned k = 0; k < channel.mNumPositionKeys; ++k) {
    const aiVectorKey& key = channel.mPositionKeys[k];
    const Eigen::Vector3d value(key.mValue.x, key.mValue.y, key.mValue.z);
    if (!std::isfinite(key.mTime) || !value.allFinite()) {
      throw_invalid_input(path, 0, "non-finite translation key of '" + name + "'");
    }
    if (k > 0 && !(key.mTime >= track.position_times.back())) {
      throw_invalid_input(path, 0, "translation keys of '" + name + "' are not in time order");
    }
    track.position_times.push_back(key.mTime);
    track.positions.push_back(value);
  }
  track.rotation_times.reserve(channel.mNumRotationKeys);
  track.rotations.reserve(channel.mNumRotationKeys);
  for (unsigned k = 0; k < channel.mNumRotationKeys; ++k) {
    const aiQuatKey& key = channel.mRotationKeys[k];
    const Eigen::Quaterniond value(key.mValue.w, key.mValue.x, key.mValue.y, key.mValue.z);
    const double norm = value.norm();
    if (!std::isfinite(key.mTime) || !(norm > 1e-6) || !std::isfinite(norm)) {
      throw_invalid_input(path, 0, "invalid rotation key of '" + name + "'");
    }
    if (k > 0 && !(key.mTime >= track.rotation_times.back())) {
      throw_invalid_input(path, 0, "rotation keys of '" + name + "' are not in time order");
    }
    track.rotation_times.push_back(key.mTime);
    track.rotations.push_back(value.normalized());
  }
  return track;
}

// Index pair and weight for sampling sorted `times` at `t`: the key itself
// when one lies within the tolerance, clamped outside the keyed range.
struct Bracket {
  std::size_t lo = 0;
  std::size_t hi = 0;
  double weight = 0.0;  // of hi
};

Bracket bracket(const std::vector<double>& times, double t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t - kKeyTimeTolerance);
  if (it == times.end()) return {times.size() - 1, times.size() - 1, 0.0};
  const auto hi = static_cast<std::size_t>(it - times.begin());
  if (*it <= t + kKeyTimeTolerance || hi == 0) return {hi, hi, 0.0};
  const std::size_t lo = hi - 1;
  return {lo, hi, (t - times[lo]) / (times[hi] - times[lo])};
}

Eigen::Isometry3d sample_track(const Track& track, double t) {
  const Bracket p = bracket(track.position_times, t);
  const Bracket r = bracket(track.rotation_times, t);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = (1.0 - p.weight) * track.positions[p.lo] + p.weight * track.positions[p.hi];
  out.linear() = track.rotations[r.lo].slerp(r.weight, track.rotations[r.hi]).toRotationMatrix();
  return out;
}

// One step of a joint's path from its parent joint: a node with its static
// transform, or with a channel that replaces it.
struct PathStep {
  const aiNode* node = nullptr;
  const Track* track = nullptr;
};

struct JointSource {
  const aiNode* node = nullptr;
  int parent = -1;
  std::vector<PathStep> path;  // nodes after the parent joint, down to and including this one
};

// Transform of `path` at tick `t`, with the helper rule described at the top.
Eigen::Isometry3d path_transform(const std::vector<PathStep>& path, double t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  std::size_t group_begin = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (is_helper(path[i].node)) continue;
    // path[group_begin .. i] are real node path[i] and its helpers.
    bool helpers_animated = false;
    for (std::size_t h = group_begin; h < i; ++h) helpers_animated = helpers_animated || path[h].track != nullptr;
    if (path[i].track != nullptr && !helpers_animated) {
      out = out * sample_track(*path[i].track, t);
    } else {
      for (std::size_t h = group_begin; h <= i; ++h) {
        out = out * (path[h].track != nullptr ? sample_track(*path[h].track, t)
                                              : to_isometry(path[h].node->mTransformation));
      }
    }
    group_begin = i + 1;
  }
  return out;
}

class SceneBaker {
 public:
  SceneBaker(const aiScene& scene, const detail::FbxFileFacts& facts, const std::string& path)
      : scene_(scene), facts_(facts), path_(path) {}

  Motion bake() {
    if (scene_.mRootNode == nullptr) throw_invalid_input(path_, 0, "FBX file has no node hierarchy");
    if (scene_.mNumAnimations == 0 || scene_.mAnimations == nullptr || scene_.mAnimations[0] == nullptr) {
      throw_invalid_input(path_, 0, "FBX file has no animation (no take with animated nodes)");
    }
    const aiAnimation& animation = *scene_.mAnimations[0];
    for (unsigned c = 0; c < animation.mNumChannels; ++c) {
      const aiNodeAnim* channel = animation.mChannels[c];
      if (channel == nullptr) continue;
      tracks_.emplace(channel->mNodeName.C_Str(), make_track(*channel, path_));
    }
    if (tracks_.empty()) throw_invalid_input(path_, 0, "FBX animation has no animated nodes");

    find_joints();
    const double ticks_per_second = animation.mTicksPerSecond;
    if (!(ticks_per_second > 1.0) || !std::isfinite(ticks_per_second)) {
      throw_invalid_input(path_, 0, "FBX file declares no usable frame rate (time mode 'default' or invalid)");
    }
    // Assimp's ticks are the file's frames (FBXConverter: anim_fps from TimeMode / CustomFrameRate).
    const double fps = ticks_per_second;
    const double span_frames = animation.mDuration;
    if (!(span_frames >= 0.0) || !(span_frames < 1e9)) {
      throw_invalid_input(path_, 0, "FBX take has an invalid time span");
    }
    const auto frame_count = static_cast<std::int64_t>(std::floor(span_frames + 1e-6)) + 1;
    // Frames past the last key are clamped copies. A span far beyond the keys
    // (here: more than 10 minutes) is a corrupted LocalStop, refused before
    // allocating; check_motion_size bounds the rest.
    double last_key = 0.0;
    for (const auto& [name, track] : tracks_) {
      last_key = std::max({last_key, track.position_times.back(), track.rotation_times.back()});
    }
    if (span_frames > last_key + 600.0 * fps) {
      throw_invalid_input(path_, 0, "FBX take span of " + std::to_string(frame_count) +
                                        " frames extends far beyond its last key (frame " +
                                        std::to_string(static_cast<std::int64_t>(last_key)) + ")");
    }
    check_motion_size(frame_count, static_cast<std::int64_t>(joints_.size()), path_);

    const int frames = static_cast<int>(frame_count);
    const int joints = static_cast<int>(joints_.size());
    std::vector<JointDesc> descs(joints_.size());
    for (int j = 0; j < joints; ++j) {
      JointDesc& desc = descs[j];
      desc.name = joints_[j].node->mName.C_Str();
      desc.parent = joints_[j].parent;
      desc.rest_offset = path_transform(joints_[j].path, 0.0).translation();  // animated translation, first frame
      desc.euler_order = euler_order_of(desc.name);
      desc.pre_rotation = pre_rotation_of(joints_[j]);
      desc.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                       Channel::kXrotation, Channel::kYrotation, Channel::kZrotation};
    }
    auto skeleton = std::make_shared<const Skeleton>(std::move(descs), path_);
    Motion motion(skeleton, fps, frames, true);
    for (int f = 0; f < frames; ++f) {
      const double t = static_cast<double>(f);  // tick f = frame f (see the top of this file)
      for (int j = 0; j < joints; ++j) {
        const Eigen::Isometry3d local = path_transform(joints_[j].path, t);
        motion.translation(f, j) = local.translation();
        motion.rotation(f, j) = Eigen::Quaterniond(local.linear()).normalized();
      }
    }
    derive_euler(motion);
    return motion;
  }

 private:
  const Track* track_of(const aiNode* node) const {
    const auto it = tracks_.find(node->mName.C_Str());
    return it == tracks_.end() ? nullptr : &it->second;
  }

  bool is_joint_candidate(const aiNode* node) const {
    return !is_helper(node) && track_of(node) != nullptr && !is_null_node(node);
  }

  // Depth-first, iterative (a corrupted hierarchy must not exhaust the stack).
  void find_joints() {
    struct Visit {
      const aiNode* node;
      int parent_candidate;            // index into candidates_, -1 above any
      std::vector<PathStep> path;      // since that candidate (or the scene root)
    };
    std::vector<JointSource> candidates;
    std::vector<Visit> stack;
    for (unsigned c = scene_.mRootNode->mNumChildren; c-- > 0;) {
      if (scene_.mRootNode->mChildren[c] != nullptr) stack.push_back({scene_.mRootNode->mChildren[c], -1, {}});
    }
    std::size_t visited = 0;
    while (!stack.empty()) {
      Visit visit = std::move(stack.back());
      stack.pop_back();
      if (++visited > 10'000'000) throw_invalid_input(path_, 0, "FBX node hierarchy too large");
      visit.path.push_back({visit.node, track_of(visit.node)});
      int parent_for_children = visit.parent_candidate;
      std::vector<PathStep> path_for_children = visit.path;
      if (is_joint_candidate(visit.node)) {
        if (candidates.size() >= static_cast<std::size_t>(kMaxJoints)) {
          throw_invalid_input(path_, 0, "FBX file has more than " + std::to_string(kMaxJoints) + " animated nodes");
        }
        candidates.push_back({visit.node, visit.parent_candidate, std::move(visit.path)});
        parent_for_children = static_cast<int>(candidates.size()) - 1;
        path_for_children.clear();
      }
      for (unsigned c = visit.node->mNumChildren; c-- > 0;) {
        if (visit.node->mChildren[c] != nullptr) {
          stack.push_back({visit.node->mChildren[c], parent_for_children, path_for_children});
        }
      }
    }
    if (candidates.empty()) {
      throw_invalid_input(path_, 0, "FBX file has no skeleton (no animated node other than null nodes)");
    }
    // Candidates are in depth-first order, so parents come first. Keep the
    // largest top-level subtree.
    std::vector<int> subtree(candidates.size(), 1);
    for (std::size_t i = candidates.size(); i-- > 0;) {
      if (candidates[i].parent >= 0) subtree[candidates[i].parent] += subtree[i];
    }
    int root = -1;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (candidates[i].parent < 0 && (root < 0 || subtree[i] > subtree[root])) root = static_cast<int>(i);
    }
    std::vector<int> new_index(candidates.size(), -1);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const bool keep = static_cast<int>(i) == root || (candidates[i].parent >= 0 && new_index[candidates[i].parent] >= 0);
      if (!keep) continue;
      new_index[i] = static_cast<int>(joints_.size());
      JointSource joint = std::move(candidates[i]);
      joint.parent = joint.parent >= 0 ? new_index[joint.parent] : -1;
      joints_.push_back(std::move(joint));
    }
  }

  // Motion::derive_euler_from_rotations(), except that the first frame's
  // branch is the one nearest the node's authored static Lcl Rotation when
  // the file gives one (e.g. Hips authored as (-9, -170, -5), not the
  // equivalent (171, -10, 175)).
  void derive_euler(Motion& motion) const {
    motion.derive_euler_from_rotations();
    const Skeleton& skeleton = motion.skeleton();
    for (int j = 0; j < motion.joint_count(); ++j) {
      const auto it = facts_.models.find(skeleton.name(j));
      if (it == facts_.models.end() || !it->second.lcl_rotation_deg) continue;
      const std::array<double, 3>& seed_deg = *it->second.lcl_rotation_deg;
      EulerAngles previous;
      previous.xyz_deg = Eigen::Vector3d(seed_deg[0], seed_deg[1], seed_deg[2]);
      if (!previous.xyz_deg.allFinite()) continue;
      const Eigen::Quaterniond pre_inverse = skeleton.pre_rotations()[j].conjugate();
      const EulerOrder order = skeleton.euler_orders()[j];
      for (int f = 0; f < motion.frame_count(); ++f) {
        motion.euler(f, j) = quaternion_to_euler(pre_inverse * motion.rotation(f, j), order, &previous);
        previous = motion.euler(f, j);
      }
    }
  }

  EulerOrder euler_order_of(const std::string& name) const {
    const auto it = facts_.models.find(name);
    const int fbx_order = it == facts_.models.end() ? 0 : it->second.rotation_order;
    const std::optional<EulerOrder> order = euler_order_from_fbx(fbx_order);
    if (!order) {
      throw_invalid_input(path_, 0, "node '" + name + "' uses an unsupported rotation order (FBX enum " +
                                        std::to_string(fbx_order) + ")");
    }
    return *order;
  }

  // From Assimp's `X_$AssimpFbx$_PreRotation` helper, identity without one.
  static Eigen::Quaterniond pre_rotation_of(const JointSource& joint) {
    const std::string helper = std::string(joint.node->mName.C_Str()) + std::string(kHelperMarker) + "PreRotation";
    for (const PathStep& step : joint.path) {
      if (helper == step.node->mName.C_Str()) {
        return Eigen::Quaterniond(to_isometry(step.node->mTransformation).linear()).normalized();
      }
    }
    return Eigen::Quaterniond::Identity();
  }

  const aiScene& scene_;
  const detail::FbxFileFacts& facts_;
  const std::string& path_;
  std::map<std::string, Track> tracks_;
  std::vector<JointSource> joints_;
};

}  // namespace

namespace {

// The Assimp import and the baking of its scene, run in a child process by
// read_fbx_file (see io/isolated_load.h for why).
Motion import_with_assimp(const std::vector<std::uint8_t>& bytes, const detail::FbxFileFacts& facts,
                          const std::string& path) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ANIMATIONS, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_MATERIALS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_CAMERAS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_LIGHTS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_WEIGHTS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ALL_GEOMETRY_LAYERS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_STRICT_MODE, false);
  // Pivot helpers kept (the default); see the top of this file for how they are collapsed.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
  // Keep every curve: a constant translation curve must not fall back to the
  // node's static default translation, which differs in 21 BCU takes.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_OPTIMIZE_EMPTY_ANIMATION_CURVES, false);
  importer.SetPropertyBool(AI_CONFIG_FBX_CONVERT_TO_M, false);  // keep the file's units

  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, "fbx");
  } catch (const std::exception& e) {
    throw_invalid_input(path, 0, std::string("Assimp failed to read the FBX file: ") + e.what());
  }
  if (scene == nullptr) {
    throw_invalid_input(path, 0, std::string("Assimp failed to read the FBX file: ") + importer.GetErrorString());
  }
  try {
    return SceneBaker(*scene, facts, path).bake();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw_invalid_input(path, 0, std::string("cannot build a motion from the FBX file: ") + e.what());
  }
}

// Generous: the real takes import in well under a second, a 1 GiB file
// (the size limit) in about a minute.
constexpr std::chrono::milliseconds kImportTimeout{120'000};

}  // namespace

Motion read_fbx_file(const std::string& path) { return parse_fbx(detail::read_fbx_bytes(path), path); }

Motion parse_fbx(std::span<const std::uint8_t> file_bytes, const std::string& path) {
  if (file_bytes.size() > static_cast<std::size_t>(detail::kMaxFbxFileBytes)) {
    throw_invalid_input(path, 0, "FBX file larger than 1 GiB");
  }
  const std::vector<std::uint8_t> bytes(file_bytes.begin(), file_bytes.end());
  detail::FbxFileFacts facts;
  if (detail::is_binary_fbx(bytes)) {
    facts = detail::binary_fbx_facts(detail::parse_binary_fbx(bytes, path));
  } else {
    detail::validate_ascii_fbx(bytes, path);
    facts = detail::ascii_fbx_facts(bytes);
  }
  return detail::load_in_child_process(
      path, [&] { return import_with_assimp(bytes, facts, path); }, kImportTimeout);
}

}  // namespace motionsim

#include "io/fbx_motion_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "io/fbx_curve.h"
#include "io/fbx_transform.h"
#include "motionsim/core/error.h"
#include "motionsim/skeleton/posed_frames.h"

namespace motionsim::detail {
namespace {

constexpr int kMaxJoints = 10000;
constexpr double kMaxSpanBeyondKeys_s = 600.0;
// Nodes between two joints whose rotation changes less than this (radians)
// over the take count as a constant pre-rotation.
constexpr double kConstantChainTolerance_rad = 1e-9;

// Frame rate and frame times of a take.
struct Timeline {
  double fps = 0.0;
  std::int64_t start = 0;
  std::int64_t stop = 0;
  int frames = 0;
  std::int64_t ticks_per_frame = 0;  // exact, when fps divides the tick rate

  std::int64_t time(int frame) const {
    if (ticks_per_frame > 0) return start + ticks_per_frame * frame;
    return start +
           std::llround(static_cast<double>(frame) * static_cast<double>(kFbxTicksPerSecond) / fps);
  }
};

double file_fps(const FbxScene& scene, const std::string& path) {
  const double fps = fbx_time_mode_fps(scene.settings.time_mode, scene.settings.custom_frame_rate);
  if (!(fps > 0.0) || !std::isfinite(fps) || fps > 1e6) {
    throw_corrupt_input(path, 0,
                        "FBX file declares no usable frame rate (GlobalSettings TimeMode " +
                            std::to_string(scene.settings.time_mode) + ")");
  }
  return fps;
}

// Key range of the curves a stack uses, when it declares no span.
std::optional<std::pair<std::int64_t, std::int64_t>> key_range(FbxScene& scene,
                                                               const FbxStack& stack,
                                                               const std::string& path) {
  std::optional<std::pair<std::int64_t, std::int64_t>> out;
  for (int l : stack.layers) {
    for (const FbxBinding& binding : scene.layers[l].bindings) {
      for (int c : scene.curve_nodes[binding.curve_node].curves) {
        if (c < 0) continue;
        load_fbx_curve(scene, c, false, path);
        const FbxCurve& curve = scene.curves[c];
        const std::int64_t lo = curve.times.front();
        const std::int64_t hi = curve.times.back();
        out = out ? std::pair{std::min(out->first, lo), std::max(out->second, hi)}
                  : std::pair{lo, hi};
      }
    }
  }
  return out;
}

Timeline timeline(FbxScene& scene, const FbxStack& stack, const std::string& path) {
  Timeline t;
  t.fps = file_fps(scene, path);
  const auto keys = key_range(scene, stack, path);
  if (stack.has_span) {
    t.start = stack.start;
    t.stop = stack.stop;
  } else if (keys) {
    t.start = keys->first;
    t.stop = keys->second;
  }
  const double span_frames = (static_cast<double>(t.stop) - static_cast<double>(t.start)) * t.fps /
                             static_cast<double>(kFbxTicksPerSecond);
  if (!(span_frames >= 0.0) || !(span_frames < 1e9)) {
    throw_corrupt_input(path, 0, "FBX take '" + stack.name + "' has an invalid time span");
  }
  const double last_key_s =
      keys ? static_cast<double>(keys->second) / static_cast<double>(kFbxTicksPerSecond) : 0.0;
  const double stop_s = static_cast<double>(t.stop) / static_cast<double>(kFbxTicksPerSecond);
  if (stop_s > std::max(last_key_s, 0.0) + kMaxSpanBeyondKeys_s) {
    throw_corrupt_input(path, 0,
                        "FBX take '" + stack.name + "' span of " +
                            std::to_string(static_cast<std::int64_t>(span_frames) + 1) +
                            " frames extends far beyond its last key");
  }
  t.frames = static_cast<int>(std::floor(span_frames + 1e-6)) + 1;
  const double tpf = static_cast<double>(kFbxTicksPerSecond) / t.fps;
  if (tpf == std::floor(tpf)) t.ticks_per_frame = static_cast<std::int64_t>(tpf);
  return t;
}

// Rotation taking file coordinates to Y-up (see the header), identity when
// the axis system is mirrored or malformed.
Eigen::Quaterniond axis_conversion(const FbxSettings& s) {
  const int axes[3] = {s.coord_axis, s.up_axis, s.front_axis};
  const int signs[3] = {s.coord_sign, s.up_sign, s.front_sign};
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int row = 0; row < 3; ++row) {
    if (axes[row] < 0 || axes[row] > 2 || (signs[row] != 1 && signs[row] != -1))
      return Eigen::Quaterniond::Identity();
    m(row, axes[row]) = signs[row];
  }
  if (std::abs(m.determinant() - 1.0) > 1e-9) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(m).normalized();
}

EulerOrder order_of(const FbxModel& model, const std::string& path) {
  const std::optional<EulerOrder> order = euler_order_from_fbx(model.rotation_order);
  if (!order) {
    throw_unsupported(path, "node '" + model.name +
                                "' uses an unsupported rotation order (FBX enum " +
                                std::to_string(model.rotation_order) + ")");
  }
  return *order;
}

// One layer's curve node for one channel of a model.
struct ChannelSource {
  const FbxCurveNode* node = nullptr;
  double weight = 1.0;  // fraction
  int blend_mode = 0;
  bool base = false;
  std::array<std::size_t, 3> cursors = {0, 0, 0};
};

class Builder {
 public:
  Builder(FbxScene& scene, int stack, const std::string& path)
      : scene_(scene), stack_(scene.stacks[stack]), path_(path) {}

  Motion run() {
    const Timeline time = timeline(scene_, stack_, path_);
    collect_sources();
    find_joints();
    check_motion_size(time.frames, static_cast<std::int64_t>(joints_.size()), path_);
    const int joint_count = static_cast<int>(joints_.size());
    orders_.resize(scene_.models.size(), EulerOrder::kZYX);
    pre_.resize(scene_.models.size());
    post_.resize(scene_.models.size());
    for (int m : needed_) {
      orders_[m] = order_of(scene_.models[m], path_);
      pre_[m] = fbx_pre_rotation(scene_.models[m]);
      post_[m] = fbx_post_rotation(scene_.models[m]);
    }
    load_curves(time);

    // Frame 0 gives the rest offsets and the chains that become pre-rotations.
    evaluate(time.time(0));
    std::vector<JointDesc> descs(joints_.size());
    chain0_.resize(joints_.size());
    for (int j = 0; j < joint_count; ++j) {
      const FbxModel& model = scene_.models[joints_[j].model];
      JointDesc& desc = descs[j];
      desc.name = model.name;
      desc.parent = joints_[j].parent;
      desc.euler_order = orders_[joints_[j].model];
      chain0_[j] = chain(j);
      desc.pre_rotation = chain0_[j] * pre_[joints_[j].model];
      desc.post_rotation = post_[joints_[j].model];
      desc.rest_offset = joint_translation(j);
      // No channel list: FBX has no BVH channel layout, so a BVH writer uses
      // each joint's own rotation order and writes the authored angles.
    }
    auto skeleton = std::make_shared<const Skeleton>(std::move(descs), path_);
    // A joint directly below its parent joint: its node's local rotation is
    // then computed with the skeleton's own (normalized) pre- and
    // post-rotation, so it equals Skeleton::local_rotation of the authored
    // angles bit for bit and is used as it is.
    std::vector<char> direct(joints_.size(), 0);
    for (int j = 0; j < joint_count; ++j) {
      const int m = joints_[j].model;
      const int parent_joint_model = joints_[j].parent >= 0 ? joints_[joints_[j].parent].model : -1;
      direct[j] = parent_joint_model >= 0 && scene_.models[m].parent == parent_joint_model;
      if (direct[j]) {
        pre_[m] = skeleton->pre_rotations()[j];
        post_[m] = skeleton->post_rotations()[j];
      }
    }
    Motion motion(skeleton, time.fps, time.frames, true);
    std::vector<char> derived(joints_.size(), 0);
    for (int f = 0; f < time.frames; ++f) {
      evaluate(time.time(f));
      for (int j = 0; j < joint_count; ++j) {
        const int m = joints_[j].model;
        motion.translation(f, j) = joint_translation(j);
        const EulerAngles authored{rotation_deg_[m]};
        if (!derived[j] && chain(j).angularDistance(chain0_[j]) > kConstantChainTolerance_rad)
          derived[j] = 1;
        if (direct[j]) {
          motion.euler(f, j) = authored;
          motion.rotation(f, j) = local_[m].rotation;
        } else if (!derived[j]) {
          motion.set_euler(f, j, authored);
        } else {
          motion.rotation(f, j) = (chain(j) * local_[m].rotation).normalized();
          motion.euler(f, j) = skeleton->animated_euler(j, motion.rotation(f, j),
                                                        f > 0 ? &motion.euler(f - 1, j) : nullptr);
        }
      }
    }
    attach_posed_frames(motion);  // for the joint resolver's topology rule
    return motion;
  }

 private:
  struct Joint {
    int model = -1;
    int parent = -1;  // joint index
  };

  void collect_sources() {
    sources_.assign(scene_.models.size(), {});
    bool first = true;
    for (int l : stack_.layers) {
      const FbxLayer& layer = scene_.layers[l];
      const bool base = first;
      first = false;
      if (layer.mute) continue;
      for (const FbxBinding& binding : layer.bindings) {
        ChannelSource source;
        source.node = &scene_.curve_nodes[binding.curve_node];
        source.weight =
            std::isfinite(layer.weight) ? std::clamp(layer.weight / 100.0, 0.0, 1.0) : 1.0;
        source.blend_mode = layer.blend_mode;
        source.base = base;
        sources_[binding.model][static_cast<int>(binding.channel)].push_back(source);
      }
    }
  }

  // Decodes the curves of the needed models; key attributes only for curves
  // with a frame strictly between two keys (else every frame is a key value
  // or an end value, and attributes cannot matter).
  void load_curves(const Timeline& time) {
    for (const int m : needed_) {
      for (const auto& list : sources_[m]) {
        for (const ChannelSource& source : list) {
          for (const int c : source.node->curves) {
            if (c < 0) continue;
            load_fbx_curve(scene_, c, false, path_);
            if (frame_between_keys(scene_.curves[c], time)) load_fbx_curve(scene_, c, true, path_);
          }
        }
      }
    }
  }

  static bool frame_between_keys(const FbxCurve& curve, const Timeline& time) {
    std::size_t k = 0;
    const std::vector<std::int64_t>& keys = curve.times;
    for (int f = 0; f < time.frames; ++f) {
      const std::int64_t t = time.time(f);
      if (t <= keys.front()) continue;
      if (t >= keys.back()) return false;  // frame times increase
      while (k + 1 < keys.size() && keys[k + 1] <= t) ++k;
      if (keys[k] != t) return true;
    }
    return false;
  }

  bool animated(int m) const {
    for (const auto& list : sources_[m]) {
      if (!list.empty()) return true;
    }
    return false;
  }

  void find_joints() {
    const std::size_t n = scene_.models.size();
    // Skeleton nodes: LimbNodes and animated nodes other than nulls (a
    // rig's animated nulls are helpers: references, markers). A file with
    // none is a hierarchy of animated nulls or plain models (hand-keyed
    // files, exporters that write no LimbNode): those are its skeleton.
    std::vector<char> candidate(n, 0);
    bool any = false;
    for (std::size_t m = 0; m < n; ++m) {
      const FbxModel& model = scene_.models[m];
      candidate[m] =
          model.type != "Null" && (animated(static_cast<int>(m)) || model.type == "LimbNode");
      any = any || candidate[m];
    }
    if (!any) {
      for (std::size_t m = 0; m < n; ++m) candidate[m] = animated(static_cast<int>(m));
    }
    // Depth-first from the scene root, children in connection order
    // (iterative: a deep hierarchy must not exhaust the stack). Models in a
    // parent cycle are not reachable and are ignored.
    struct Visit {
      int model;
      int parent_candidate;
    };
    std::vector<int> candidate_model;
    std::vector<int> candidate_parent;
    std::vector<Visit> stack;
    for (std::size_t m = n; m-- > 0;) {
      if (scene_.models[m].parent < 0) stack.push_back({static_cast<int>(m), -1});
    }
    while (!stack.empty()) {
      const Visit visit = stack.back();
      stack.pop_back();
      int parent_for_children = visit.parent_candidate;
      if (candidate[visit.model]) {
        if (candidate_model.size() >= static_cast<std::size_t>(kMaxJoints)) {
          throw_resource_limit(
              path_, "FBX file has more than " + std::to_string(kMaxJoints) + " skeleton nodes");
        }
        candidate_model.push_back(visit.model);
        candidate_parent.push_back(visit.parent_candidate);
        parent_for_children = static_cast<int>(candidate_model.size()) - 1;
      }
      const std::vector<int>& children = scene_.models[visit.model].children;
      for (std::size_t c = children.size(); c-- > 0;)
        stack.push_back({children[c], parent_for_children});
    }
    if (candidate_model.empty()) {
      throw_corrupt_input(path_, 0, "FBX file has no skeleton (no LimbNode and no animated node)");
    }
    std::vector<int> subtree(candidate_model.size(), 1);
    for (std::size_t i = candidate_model.size(); i-- > 0;) {
      if (candidate_parent[i] >= 0) subtree[candidate_parent[i]] += subtree[i];
    }
    int root = -1;
    for (std::size_t i = 0; i < candidate_model.size(); ++i) {
      if (candidate_parent[i] < 0 && (root < 0 || subtree[i] > subtree[root]))
        root = static_cast<int>(i);
    }
    std::vector<int> new_index(candidate_model.size(), -1);
    for (std::size_t i = 0; i < candidate_model.size(); ++i) {
      const bool keep = static_cast<int>(i) == root ||
                        (candidate_parent[i] >= 0 && new_index[candidate_parent[i]] >= 0);
      if (!keep) continue;
      new_index[i] = static_cast<int>(joints_.size());
      joints_.push_back(
          {candidate_model[i], candidate_parent[i] >= 0 ? new_index[candidate_parent[i]] : -1});
    }
    // The models whose transforms are needed: the joints and their
    // ancestors, parents first.
    std::vector<char> need(n, 0);
    for (const Joint& joint : joints_) {
      for (int m = joint.model; m >= 0 && !need[m]; m = scene_.models[m].parent) need[m] = 1;
    }
    for (std::size_t m = 0; m < n; ++m) {
      if (scene_.models[m].parent < 0 && need[m]) add_needed(static_cast<int>(m), need);
    }
    local_.resize(n);
    global_.resize(n);
    rotation_deg_.resize(n, Eigen::Vector3d::Zero());
    root_frame_.rotation = axis_conversion(scene_.settings);
    root_frame_.linear = root_frame_.rotation.toRotationMatrix();
  }

  void add_needed(int root, const std::vector<char>& need) {
    std::vector<int> stack = {root};
    while (!stack.empty()) {
      const int m = stack.back();
      stack.pop_back();
      needed_.push_back(m);
      const std::vector<int>& children = scene_.models[m].children;
      for (std::size_t c = children.size(); c-- > 0;) {
        if (need[children[c]]) stack.push_back(children[c]);
      }
    }
  }

  Eigen::Vector3d channel_value(int m, FbxChannel channel, std::int64_t time) {
    const FbxModel& model = scene_.models[m];
    Eigen::Vector3d value = channel == FbxChannel::kTranslation ? model.translation
                            : channel == FbxChannel::kRotation  ? model.rotation_deg
                                                                : model.scaling;
    for (ChannelSource& source : sources_[m][static_cast<int>(channel)]) {
      Eigen::Vector3d layer;
      for (int a = 0; a < 3; ++a) {
        const int c = source.node->curves[a];
        layer[a] = c >= 0 ? evaluate_fbx_curve(scene_.curves[c], time, source.cursors[a])
                          : source.node->defaults[a];
      }
      if (source.base) {
        value = layer;
      } else if (source.blend_mode == 0) {
        if (channel == FbxChannel::kScaling) {
          for (int a = 0; a < 3; ++a) value[a] *= std::pow(layer[a], source.weight);
        } else {
          value += source.weight * layer;
        }
      } else {
        value = (1.0 - source.weight) * value + source.weight * layer;
      }
    }
    return value;
  }

  void evaluate(std::int64_t time) {
    for (const int m : needed_) {
      const FbxModel& model = scene_.models[m];
      rotation_deg_[m] = channel_value(m, FbxChannel::kRotation, time);
      local_[m] = fbx_local_transform(
          model, orders_[m], pre_[m], post_[m], channel_value(m, FbxChannel::kTranslation, time),
          rotation_deg_[m], channel_value(m, FbxChannel::kScaling, time));
      const FbxGlobalTransform& parent = model.parent >= 0 ? global_[model.parent] : root_frame_;
      global_[m] = fbx_compose(parent, local_[m], model.inherit_type);
    }
  }

  // Rotation of the nodes between joint j's parent joint (or the world) and
  // joint j's node, at the evaluated time.
  Eigen::Quaterniond chain(int j) const {
    const int m = joints_[j].model;
    const int parent_model = scene_.models[m].parent;
    const int parent_joint_model = joints_[j].parent >= 0 ? joints_[joints_[j].parent].model : -1;
    if (parent_model == parent_joint_model && parent_model >= 0)
      return Eigen::Quaterniond::Identity();
    const Eigen::Quaterniond above =
        parent_model >= 0 ? global_[parent_model].rotation : root_frame_.rotation;
    if (parent_joint_model < 0) return above.normalized();
    return (global_[parent_joint_model].rotation.conjugate() * above).normalized();
  }

  Eigen::Vector3d joint_translation(int j) const {
    const double unit = scene_.settings.unit_scale_cm;
    const FbxGlobalTransform& node = global_[joints_[j].model];
    if (joints_[j].parent < 0) return unit * node.origin;
    const FbxGlobalTransform& parent = global_[joints_[joints_[j].parent].model];
    return unit * (parent.rotation.conjugate() * (node.origin - parent.origin));
  }

  FbxScene& scene_;
  const FbxStack& stack_;
  const std::string& path_;
  std::vector<std::array<std::vector<ChannelSource>, 3>> sources_;
  std::vector<Joint> joints_;
  std::vector<int> needed_;
  std::vector<EulerOrder> orders_;
  std::vector<Eigen::Quaterniond> pre_, post_;
  std::vector<FbxLocalTransform> local_;
  std::vector<FbxGlobalTransform> global_;
  std::vector<Eigen::Vector3d> rotation_deg_;
  std::vector<Eigen::Quaterniond> chain0_;
  FbxGlobalTransform root_frame_;
};

}  // namespace

int find_fbx_stack(const FbxScene& scene, const std::string& take, const std::string& path) {
  if (scene.stacks.empty())
    throw_corrupt_input(path, 0, "FBX file has no animation (no AnimationStack)");
  if (take.empty()) return 0;
  std::string names;
  for (std::size_t s = 0; s < scene.stacks.size(); ++s) {
    if (scene.stacks[s].name == take) return static_cast<int>(s);
    names += (s > 0 ? ", '" : "'") + scene.stacks[s].name + "'";
  }
  throw_not_found(path, "FBX file has no take named '" + take + "' (takes: " + names + ")");
}

std::vector<TakeInfo> fbx_takes(FbxScene& scene, const std::string& path) {
  std::vector<TakeInfo> out;
  for (const FbxStack& stack : scene.stacks) {
    const Timeline t = timeline(scene, stack, path);
    const double ticks = static_cast<double>(kFbxTicksPerSecond);
    out.push_back({stack.name, static_cast<double>(t.start) / ticks,
                   static_cast<double>(t.stop) / ticks, t.frames});
  }
  return out;
}

Motion build_fbx_motion(FbxScene& scene, int stack, const std::string& path) {
  return Builder(scene, stack, path).run();
}

}  // namespace motionsim::detail

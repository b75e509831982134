// BVH writer.
//
// Channel layout: when any joint of the skeleton carries a channel list (it
// came from a BVH file), every joint's list is taken as authored, an empty
// one meaning "CHANNELS 0". Otherwise (FBX, synthetic skeletons) the root
// gets Xposition Yposition Zposition plus its three rotations, every other
// joint its three rotations, plus position channels when its translation is
// animated away from its rest offset. A layout that cannot express a joint's
// values (a missing axis whose value is not the default) is widened by
// appending the missing channels, which leaves the implied Euler order
// unchanged, so that nothing is lost.
//
// Angles: the stored Euler values are written as they are when they describe
// the rotation in the order the layout implies. BVH cannot express
// pre- or post-rotations, so for a joint with either (and for
// motions without Euler values, or a layout order that differs from the
// joint's) the written angles are a decomposition of the full local
// rotation, pre_rotation * animated * post_rotation^-1, continuous along
// time; the file read back then has identity pre- and post-rotations and the
// same forward kinematics. (FBX pivots are already in the translations.)
//
// Round trip: the reader unwraps Euler curves, and unwrapping is not
// idempotent for steps of exactly 180 degrees (a -180 step becomes +180).
// The writer simulates the reader's unwrapping and, where needed, writes the
// value shifted by 360 degrees that unwraps back to the stored one, so that
// read(write(m)) reproduces the Euler values of any m whose curves are
// already unwrapped (every motion this reader returns).
//
// Joints are written depth first (the only order BVH has); a skeleton not in
// depth-first order comes back with its joints renumbered.

#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "io/bvh_channels.h"
#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"

namespace motionsim {
namespace {

constexpr double kAngleTolerance_deg = 1e-7;

bool is_identity(const Eigen::Quaterniond& q) {
  return q.angularDistance(Eigen::Quaterniond::Identity()) < 1e-12;
}

// Shortest text that parses back to exactly the same double.
void append_number(std::string& out, double value) {
  std::array<char, 32> buffer;
  const auto [ptr, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), ptr);
}

[[noreturn]] void refuse(const std::string& message) {
  throw Error(ErrorKind::kOutputNotWritable, "cannot write BVH: " + message);
}

// What one joint contributes to each frame line.
struct JointPlan {
  std::vector<Channel> layout;
  EulerOrder order = EulerOrder::kZXY;  // implied by the layout
  bool decompose = false;               // angles from rotation(f, j), not the stored Euler values
};

// Yields one joint's angles frame after frame (decompositions continue from
// the previous frame, so frames must come in order).
class AngleSource {
 public:
  AngleSource(const Motion& motion, int joint, const JointPlan& plan)
      : motion_(motion), joint_(joint), plan_(plan) {}

  EulerAngles at(int frame) {
    if (!plan_.decompose) return motion_.euler(frame, joint_);
    previous_ = quaternion_to_euler(motion_.rotation(frame, joint_), plan_.order,
                                    frame > 0 ? &previous_ : nullptr);
    return previous_;
  }

 private:
  const Motion& motion_;
  int joint_;
  const JointPlan& plan_;
  EulerAngles previous_;
};

bool has_authored_layout(const Skeleton& skeleton) {
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (!skeleton.channels(j).empty()) return true;
  }
  return false;
}

bool translation_animated(const Motion& motion, int joint) {
  const Eigen::Vector3d& rest = motion.skeleton().rest_offsets()[joint];
  for (int f = 0; f < motion.frame_count(); ++f) {
    if ((motion.translation(f, joint) - rest).cwiseAbs().maxCoeff() >
        1e-9 * std::max(1.0, rest.norm()))
      return true;
  }
  return false;
}

JointPlan plan_joint(const Motion& motion, int joint, bool authored) {
  const Skeleton& skeleton = motion.skeleton();
  JointPlan plan;
  if (authored) {
    const auto channels = skeleton.channels(joint);
    plan.layout.assign(channels.begin(), channels.end());
    plan.order = detail::euler_order_from_channels(plan.layout);
  } else {
    plan.order = skeleton.euler_orders()[joint];
    if (joint == 0 || translation_animated(motion, joint)) {
      for (int axis = 0; axis < 3; ++axis) plan.layout.push_back(detail::position_channel(axis));
    }
    for (int position = 0; position < 3; ++position) {
      plan.layout.push_back(detail::rotation_channel(euler_axis(plan.order, position)));
    }
  }
  plan.decompose = !motion.has_euler() || !is_identity(skeleton.pre_rotations()[joint]) ||
                   !is_identity(skeleton.post_rotations()[joint]) ||
                   plan.order != skeleton.euler_orders()[joint];

  // Widen a layout that would drop values.
  bool present[6] = {false, false, false, false, false, false};
  for (const Channel channel : plan.layout) present[static_cast<int>(channel)] = true;
  bool needed[6] = {false, false, false, false, false, false};
  const Eigen::Vector3d& rest = skeleton.rest_offsets()[joint];
  AngleSource angles(motion, joint, plan);
  for (int f = 0; f < motion.frame_count(); ++f) {
    const EulerAngles value = angles.at(f);
    const Eigen::Vector3d& translation = motion.translation(f, joint);
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(translation[axis] - rest[axis]) > 1e-9 * std::max(1.0, std::abs(rest[axis])))
        needed[axis] = true;
      if (std::abs(value.xyz_deg[axis]) > kAngleTolerance_deg) needed[3 + axis] = true;
    }
  }
  for (int i = 0; i < 6; ++i) {
    if (needed[i] && !present[i]) plan.layout.push_back(static_cast<Channel>(i));
  }
  return plan;
}

// Depth-first (pre-order) joint order with each joint's children in index order.
std::vector<int> depth_first_order(const Skeleton& skeleton,
                                   std::vector<std::vector<int>>& out_children) {
  const int n = skeleton.joint_count();
  out_children.assign(static_cast<std::size_t>(n), {});
  for (int j = 1; j < n; ++j) out_children[skeleton.parent(j)].push_back(j);
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(n));
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int joint = stack.back();
    stack.pop_back();
    order.push_back(joint);
    const auto& children = out_children[joint];
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
  }
  return order;
}

void check_name(const std::string& name) {
  for (const char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      // Shown with '?' for control bytes: the message must stay one line.
      std::string shown;
      for (const char d : name)
        shown += static_cast<unsigned char>(d) < 0x20 || d == 0x7f ? '?' : d;
      refuse("joint name '" + shown + "' contains a control character");
    }
  }
  if (name.front() == ' ' || name.back() == ' ' || name.back() == '{') {
    refuse("joint name '" + name +
           "' cannot be read back from BVH (leading/trailing blank or '{')");
  }
}

void append_vector(std::string& out, const Eigen::Vector3d& v) {
  for (int axis = 0; axis < 3; ++axis) {
    out += ' ';
    append_number(out, v[axis]);
  }
}

void write_hierarchy(const Motion& motion, const std::vector<JointPlan>& plans, std::ostream& out) {
  const Skeleton& skeleton = motion.skeleton();
  std::vector<std::vector<int>> children;
  depth_first_order(skeleton, children);
  std::string text = "HIERARCHY\n";
  // Explicit stack (joint, next child) so deep chains cannot overflow the call stack.
  std::vector<std::pair<int, std::size_t>> stack;
  auto open = [&](int joint) {
    const std::string indent(stack.size(), '\t');
    check_name(skeleton.name(joint));
    text +=
        indent + (joint == 0 ? "ROOT " : "JOINT ") + skeleton.name(joint) + "\n" + indent + "{\n";
    text += indent + "\tOFFSET";
    append_vector(text, skeleton.rest_offsets()[joint]);
    text += "\n" + indent + "\tCHANNELS " + std::to_string(plans[joint].layout.size());
    for (const Channel channel : plans[joint].layout) {
      text += ' ';
      text += detail::bvh_channel_name(channel);
    }
    text += '\n';
    stack.emplace_back(joint, 0);
  };
  open(0);
  while (!stack.empty()) {
    auto& [joint, next] = stack.back();
    if (next < children[joint].size()) {
      const int child = children[joint][next++];
      open(child);
      continue;
    }
    const std::string indent(stack.size() - 1, '\t');
    if (const auto& end_site = skeleton.end_sites()[joint]) {
      text += indent + "\tEnd Site\n" + indent + "\t{\n" + indent + "\t\tOFFSET";
      append_vector(text, *end_site);
      text += "\n" + indent + "\t}\n";
    }
    text += indent + "}\n";
    stack.pop_back();
  }
  out << text;
}

}  // namespace

void write_bvh(const Motion& motion, std::ostream& out) {
  const Skeleton& skeleton = motion.skeleton();
  const int joint_count = skeleton.joint_count();
  const bool authored = has_authored_layout(skeleton);
  std::vector<JointPlan> plans;
  plans.reserve(static_cast<std::size_t>(joint_count));
  for (int j = 0; j < joint_count; ++j) plans.push_back(plan_joint(motion, j, authored));

  write_hierarchy(motion, plans, out);
  const double frame_time = 1.0 / motion.fps();
  std::string text = "MOTION\nFrames: " + std::to_string(motion.frame_count()) + "\nFrame Time: ";
  append_number(text, frame_time);
  text += '\n';
  out << text;

  std::vector<std::vector<int>> children;
  const std::vector<int> order = depth_first_order(skeleton, children);
  std::vector<AngleSource> sources;
  sources.reserve(static_cast<std::size_t>(joint_count));
  for (int j = 0; j < joint_count; ++j) sources.emplace_back(motion, j, plans[j]);
  // What the reader will hold for the previous frame after unwrapping.
  std::vector<EulerAngles> read_back(static_cast<std::size_t>(joint_count));

  std::string line;
  for (int f = 0; f < motion.frame_count(); ++f) {
    line.clear();
    for (const int j : order) {
      const EulerAngles angles = sources[j].at(f);
      const Eigen::Vector3d& translation = motion.translation(f, j);
      EulerAngles written = angles;
      // Fast path: the reader's unwrapping leaves the values as they are (it
      // never touches the first frame).
      const bool unchanged = f == 0 || unwrap_euler(angles, read_back[j]).xyz_deg == angles.xyz_deg;
      for (int axis = 0; axis < 3 && !unchanged; ++axis) {
        const double wanted = angles.xyz_deg[axis];
        for (const double candidate : {wanted, wanted + 360.0, wanted - 360.0}) {
          EulerAngles probe = read_back[j];
          probe.xyz_deg[axis] = candidate;
          const double unwrapped = unwrap_euler(probe, read_back[j]).xyz_deg[axis];
          if (std::abs(unwrapped - wanted) <= 1e-9) {
            written.xyz_deg[axis] = candidate;
            break;
          }
        }
      }
      // The reader's value for this frame (wanted itself when no candidate
      // reproduces it: curves that are not unwrapped come back unwrapped).
      read_back[j] = unchanged ? written : unwrap_euler(written, read_back[j]);
      for (const Channel channel : plans[j].layout) {
        const int axis = detail::channel_axis(channel);
        const double value =
            detail::is_position(channel) ? translation[axis] : written.xyz_deg[axis];
        if (!std::isfinite(value)) {
          refuse("non-finite value for joint '" + skeleton.name(j) + "' at frame " +
                 std::to_string(f));
        }
        if (!line.empty()) line += ' ';
        append_number(line, value);
      }
    }
    line += '\n';
    out << line;
  }
  if (!out) refuse("stream write failed");
}

void write_bvh_file(const Motion& motion, const std::string& path) {
  try {
    write_file_atomic(path, [&motion](std::ostream& out) { write_bvh(motion, out); });
  } catch (const Error& error) {
    if (!error.path().empty()) throw;
    throw Error(error.kind(), error.message(), path);
  }
}

}  // namespace motionsim

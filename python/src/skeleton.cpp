// skeleton: forward kinematics on a Motion (motionsim/skeleton/forward_kinematics.h)
// and the paper's joints (joint_map.h).

#include <numeric>

#include "bindings.h"
#include "motionsim/skeleton/forward_kinematics.h"

namespace motionsim::python {
namespace {

// (frames, joints, 3) positions of every joint, written by `compute` into
// a fresh array without the GIL.
template <typename Compute>
py::array positions(const Motion& motion, Compute compute) {
  const py::ssize_t frames = motion.frame_count();
  const py::ssize_t joints = motion.joint_count();
  py::array_t<double> out({frames, joints, py::ssize_t{3}});
  const std::span<Eigen::Vector3d> target(reinterpret_cast<Eigen::Vector3d*>(out.mutable_data()),
                                          static_cast<std::size_t>(frames * joints));
  {
    py::gil_scoped_release release;
    std::vector<int> all(static_cast<std::size_t>(joints));
    std::iota(all.begin(), all.end(), 0);
    compute(motion, all, target);
  }
  return make_readonly(out);
}

}  // namespace

void bind_skeleton(py::module_& module) {
  auto motion_class = py::reinterpret_borrow<py::class_<PyMotion, std::shared_ptr<PyMotion>>>(
      module.attr("Motion"));
  motion_class.def(
      "global_positions",
      [](const PyMotion& self) {
        return positions(*self.motion, [](const Motion& mo, std::span<const int> joints,
                                          std::span<Eigen::Vector3d> out) {
          compute_global_joint_positions(mo, joints, out);
        });
      },
      R"doc(
Global position of every joint at every frame (forward kinematics).

Returns
-------
(frames, joints, 3) float64 ndarray, new (read-only), in the file's unit.
)doc");
  motion_class.def(
      "root_relative_positions",
      [](const PyMotion& self) {
        const int root = select_joints(self.motion->skeleton(), JointSelection{"all"},
                                       self.joint_map, self.source)
                             .root;
        return positions(*self.motion, [root](const Motion& mo, std::span<const int> joints,
                                              std::span<Eigen::Vector3d> out) {
          compute_root_relative_positions(mo, root, joints, out);
        });
      },
      R"doc(
Position of every joint relative to the root, eq. 2 of the paper: the
translation of H^-1 G_j, H the root's global transform, G_j the joint's.

The root is the one the metrics use: the paper's root joint found by name
(Hips, Pelvis, ...) or through the motion's joint_map, joint 0 otherwise.

Returns
-------
(frames, joints, 3) float64 ndarray, new (read-only).
)doc");
  motion_class.def(
      "joint_resolution",
      [](const PyMotion& self) {
        const JointResolution resolution = resolve_joints(*self.motion, self.joint_map);
        const Skeleton& skeleton = self.motion->skeleton();
        py::dict joints;
        for (int i = 0; i < kPaperJointCount; ++i) {
          const ResolvedJoint& joint = resolution.joints[i];
          py::dict entry;
          entry["joint"] = joint.index >= 0 ? py::object(py::str(skeleton.name(joint.index)))
                                            : py::object(py::none());
          entry["rule"] = std::string(joint_rule_name(joint.rule));
          entry["detail"] = joint.detail;
          joints[py::str(std::string(paper_joint_name(static_cast<PaperJoint>(i))))] = entry;
        }
        py::dict out;
        out["joints"] = joints;
        out["warnings"] = py::cast(resolution.warnings);
        out["problem"] = resolution.complete() ? py::object(py::none())
                                               : py::object(py::str(resolution.problem));
        return out;
      },
      R"doc(
How the paper's joints resolve on this motion's rig, as `motionsim info`
shows it: the motion's joint_map first, then joint names (naming
conventions), then the rig's topology and posed frames.

Returns
-------
dict with "joints" ({paper joint: {"joint": rig joint name or None,
"rule": "joint map" | "name" | "topology" | "missing", "detail": str}}),
"warnings" (list of str: where names and topology disagree) and "problem"
(None, or why the rig cannot be read, with the joint map lines to write).
)doc");
  std::vector<std::string> paper;
  for (int i = 0; i < kPaperJointCount; ++i)
    paper.emplace_back(paper_joint_name(static_cast<PaperJoint>(i)));
  module.attr("PAPER_JOINTS") = py::tuple(py::cast(paper));
  module.def(
      "_parse_joint_map",
      [](const std::string& text, const std::string& path) {
        return parse_joint_map_csv(text, path);
      },
      py::arg("text"), py::arg("path"),
      "A joint map CSV's text parsed (errors name `path` and the line).");
}

}  // namespace motionsim::python

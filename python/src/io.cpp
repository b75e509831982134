// io: load, load_bytes, list_takes and save_bvh (motionsim/io/load.h, bvh.h).

#include "bindings.h"
#include "motionsim/core/atomic_file.h"
#include "motionsim/io/bvh.h"
#include "motionsim/io/load.h"

namespace motionsim::python {
namespace {

std::shared_ptr<PyMotion> load(py::object path, std::optional<std::string> take,
                               py::object joint_map) {
  const std::string file = to_path(path);
  JointMapOverrides map = to_joint_map(joint_map);
  auto out = std::make_shared<PyMotion>();
  {
    py::gil_scoped_release release;
    out->motion = std::make_shared<const Motion>(load_motion(file, LoadOptions{take.value_or("")}));
  }
  out->source = file;
  out->from_file = true;
  out->joint_map = std::move(map);
  return out;
}

std::shared_ptr<PyMotion> load_bytes(py::bytes data, const std::string& name, py::object take,
                                     py::object joint_map) {
  if (!take.is_none()) {
    throw_invalid_argument(
        "take: this build reads the first take of a file only (load_motion has no take selection "
        "yet)");
  }
  JointMapOverrides map = to_joint_map(joint_map);
  const std::string_view view(
      data);  // the bytes object stays alive (and immutable) during the call
  auto out = std::make_shared<PyMotion>();
  {
    py::gil_scoped_release release;
    const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(view.data()),
                                              view.size());
    out->motion = std::make_shared<const Motion>(load_motion_from_bytes(bytes, name));
  }
  out->source = name;
  out->joint_map = std::move(map);
  return out;
}

void save_bvh(const PyMotion& motion, py::object path) {
  const std::string file = to_path(path);
  py::gil_scoped_release release;
  if (motion.from_file) refuse_overwriting_inputs(file, {motion.source});
  write_bvh_file(*motion.motion, file);
}

py::list list_takes_of(py::object path) {
  const std::string file = to_path(path);
  std::vector<TakeInfo> takes;
  {
    py::gil_scoped_release release;
    takes = list_takes(file);
  }
  py::list out;
  for (const TakeInfo& take : takes) {
    py::dict d;
    d["name"] = take.name;
    d["start_s"] = take.start_s;
    d["stop_s"] = take.stop_s;
    d["frames"] = take.frames;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_io(py::module_& module) {
  module.def("load", &load, py::arg("path"), py::arg("take") = py::none(),
             py::arg("joint_map") = py::none(), R"doc(
Load a motion file: BVH or FBX (binary or ASCII), chosen by extension.

Parameters
----------
path : str or os.PathLike
take : str or None
    The FBX take (animation stack) to read, by name (see list_takes);
    None: the file's first. BVH files have no takes.
joint_map : mapping, str/os.PathLike or None
    How the paper's joints are named on this rig, when the built-in names
    (Vicon/MotionBuilder, CMU, Mixamo, SMPL) do not find them: a mapping of
    paper joint -> rig joint name (keys root, lshoulder, lelbow, lhip, lknee,
    rshoulder, relbow, rhip, rknee) or a CSV file of paper_joint,rig_joint
    lines. compare and align use each motion's own map.

Returns
-------
Motion

Raises
------
NotFoundError (a FileNotFoundError)
    The file is missing or has no take of that name.
FormatError
    The file is malformed, truncated or corrupted (the message names the
    file, and the line for BVH).
UnsupportedError
    Not a .bvh or .fbx file, or an FBX version or rotation order not read.
ResourceLimitError
    The file or the clip is over motionsim's limits.
    (All four are InvalidInputError, a ValueError.)
UsageError
    An unknown paper joint in joint_map.
)doc");
  module.def("load_bytes", &load_bytes, py::arg("data"), py::arg("name"),
             py::arg("take") = py::none(), py::arg("joint_map") = py::none(), R"doc(
Load a motion from the bytes of a BVH or FBX file held in memory (a file
read elsewhere, e.g. shipped to a cluster worker that cannot reach it).

Parameters
----------
data : bytes
    The whole file.
name : str
    The file's name or path: its extension (.bvh, .fbx) gives the format,
    and it names the file in error messages and as Motion.source, as the
    path does for load.
take, joint_map
    As for load.

Returns
-------
Motion
    The motion load(name) gives for a file holding these bytes.

Raises
------
InvalidInputError
    FormatError for malformed or truncated data, ResourceLimitError for
    oversized data, UnsupportedError for an unknown extension (the message
    names ``name``, and the line for BVH).
)doc");
  module.def("list_takes", &list_takes_of, py::arg("path"), R"doc(
The takes (FBX animation stacks) of a motion file, in file order, as
``motionsim info --json`` lists them: [{'name', 'start_s', 'stop_s',
'frames'}, ...] (frames at the file's frame rate, both ends included). BVH
files have none: [].
)doc");
  module.def("save_bvh", &save_bvh, py::arg("motion"), py::arg("path"), R"doc(
Write a motion as BVH, atomically (a temporary file renamed into place).

Each joint keeps the channel layout it was read with (6 channels on the root
and 3 rotation channels in the joint's order for motions from arrays); values
are written so that reading the file back reproduces them to 1e-9.

Raises
------
UsageError
    path is the file the motion was loaded from (inputs are never overwritten).
OutputError
    The file cannot be written.
)doc");
}

}  // namespace motionsim::python

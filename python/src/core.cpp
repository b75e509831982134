// core: the error classes, Motion and its arrays, Motion.from_arrays
// (motionsim/core/error.h, motion.h, motion_arrays.h).

#include <algorithm>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>

#include "bindings.h"
#include "motionsim/core/error.h"
#include "motionsim/core/motion_arrays.h"
#include "motionsim/skeleton/posed_frames.h"

namespace motionsim::python {
namespace {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double),
              "Vector3d buffers are viewed as (n, 3) doubles");
static_assert(sizeof(EulerAngles) == 3 * sizeof(double) && std::is_standard_layout_v<EulerAngles>,
              "EulerAngles buffers are viewed as (n, 3) doubles");

// The exception classes, created once and kept for the life of the process.
struct ErrorClasses {
  PyObject* base = nullptr;
  PyObject* invalid_argument = nullptr;
  PyObject* invalid_input = nullptr;  // the base of the four below
  PyObject* not_found = nullptr;
  PyObject* unsupported = nullptr;
  PyObject* format = nullptr;
  PyObject* resource_limit = nullptr;
  PyObject* incompatible = nullptr;
  PyObject* output = nullptr;
  PyObject* internal = nullptr;
};
ErrorClasses error_classes;

PyObject* new_error_class(py::module_& module, const char* name, const char* doc, py::tuple bases,
                          py::dict dict = py::dict()) {
  const std::string qualified = std::string("motionsim.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), dict.ptr());
  if (type == nullptr) throw py::error_already_set();
  module.add_object(name,
                    py::handle(type));  // the module holds a reference too; ours is never released
  return type;
}

// The CLI prints what() on one line; so does str() of the exception.
std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

void raise_error(const Error& e) {
  // The one table from a kind to its class.
  PyObject* type = error_classes.internal;
  switch (e.kind()) {
    case ErrorKind::kInvalidArgument:
      type = error_classes.invalid_argument;
      break;
    case ErrorKind::kNotFound:
      type = error_classes.not_found;
      break;
    case ErrorKind::kUnsupported:
      type = error_classes.unsupported;
      break;
    case ErrorKind::kCorruptInput:
      type = error_classes.format;
      break;
    case ErrorKind::kResourceLimit:
      type = error_classes.resource_limit;
      break;
    case ErrorKind::kIncompatible:
      type = error_classes.incompatible;
      break;
    case ErrorKind::kOutputNotWritable:
      type = error_classes.output;
      break;
    case ErrorKind::kInternal:
      type = error_classes.internal;
      break;
  }
  py::object instance = py::reinterpret_borrow<py::object>(type)(one_line(e.what()));
  instance.attr("kind") = std::string(error_kind_name(e.kind()));
  instance.attr("code") = exit_code(e.kind());
  instance.attr("field") =
      e.field().empty() ? py::object(py::none()) : py::object(py::str(e.field()));
  if (e.kind() == ErrorKind::kNotFound && !e.path().empty())
    instance.attr("filename") = e.path();  // as FileNotFoundError carries it
  instance.attr("path") = e.path().empty() ? py::object(py::none()) : py::object(py::str(e.path()));
  instance.attr("line") = e.line() > 0 ? py::object(py::int_(e.line())) : py::object(py::none());
  instance.attr("reason") = one_line(e.message());
  PyErr_SetObject(type, instance.ptr());
}

std::vector<EulerOrder> to_euler_orders(py::object value, std::size_t joints,
                                        const std::string& source) {
  if (value.is_none()) return {};
  const std::vector<std::string> names = to_strings(value, "euler_orders");
  std::vector<EulerOrder> out;
  for (const std::string& name : names) {
    const std::optional<EulerOrder> order = parse_euler_order(name);
    if (!order) {
      throw Error(ErrorKind::kCorruptInput,
                  "euler_orders: unknown rotation order '" + name +
                      "' (expected XYZ, XZY, YXZ, YZX, ZXY or ZYX)",
                  source);
    }
    out.push_back(*order);
  }
  // One string names the order of every joint.
  if (py::isinstance<py::str>(value)) out.assign(joints, out.front());
  return out;
}

// Checks the shape of one argument of from_arrays: `expected` holds the
// sizes, -1 where any size is accepted (then written back).
void check_shape(const py::array& array, const std::string& what, const std::string& layout,
                 std::vector<py::ssize_t>& expected, const std::string& source) {
  bool ok = array.ndim() == static_cast<py::ssize_t>(expected.size());
  for (std::size_t i = 0; ok && i < expected.size(); ++i) {
    ok = expected[i] < 0 || array.shape(static_cast<py::ssize_t>(i)) == expected[i];
  }
  if (!ok) {
    std::string want = "(";
    for (std::size_t i = 0; i < expected.size(); ++i) {
      want +=
          (i ? ", " : "") + (expected[i] < 0 ? std::string("frames") : std::to_string(expected[i]));
    }
    throw Error(ErrorKind::kCorruptInput,
                what + " must have shape " + layout + " = " + want +
                    (expected.size() == 1 ? ",)" : ")") + ", got " + shape_string(array),
                source);
  }
  for (std::size_t i = 0; i < expected.size(); ++i)
    expected[i] = array.shape(static_cast<py::ssize_t>(i));
}

std::span<const double> span_of(const py::array_t<double, py::array::c_style>& array) {
  return {array.data(), static_cast<std::size_t>(array.size())};
}

std::shared_ptr<PyMotion> from_arrays(py::object joint_names, py::object parents,
                                      py::object offsets, py::object rotations,
                                      py::object root_positions, double fps,
                                      py::object euler_orders, py::object translations,
                                      py::object euler, py::object joint_map,
                                      const std::string& name) {
  const ErrorKind bad = ErrorKind::kCorruptInput;
  MotionArrays arrays;
  if (py::isinstance<py::str>(joint_names)) {
    throw Error(bad, "joint_names must be a sequence of names, not one string", name);
  }
  arrays.joint_names = to_strings(joint_names, "joint_names");
  const py::ssize_t joints = static_cast<py::ssize_t>(arrays.joint_names.size());
  const std::string per_joint = " (joints = " + std::to_string(joints) + ", one per joint name)";

  const auto parent_array = to_int_array(parents, "parents", name, bad);
  std::vector<py::ssize_t> shape = {joints};
  check_shape(parent_array, "parents", "(joints,)" + per_joint, shape, name);
  arrays.parents.assign(parent_array.data(), parent_array.data() + parent_array.size());

  const auto offset_array = to_float_array(offsets, "offsets", name, bad);
  shape = {joints, 3};
  check_shape(offset_array, "offsets", "(joints, 3)" + per_joint, shape, name);
  arrays.offsets = span_of(offset_array);

  const auto rotation_array = to_float_array(rotations, "rotations", name, bad);
  shape = {-1, joints, 4};
  check_shape(rotation_array, "rotations", "(frames, joints, 4), w x y z" + per_joint, shape, name);
  const py::ssize_t frames = shape[0];
  arrays.frame_count =
      static_cast<int>(std::min<py::ssize_t>(frames, std::numeric_limits<int>::max()));
  arrays.rotations_wxyz = span_of(rotation_array);

  py::array_t<double, py::array::c_style> position_array, translation_array, euler_array;
  if (root_positions.is_none() == translations.is_none()) {
    throw Error(bad, "give either root_positions (frames, 3) or translations= (frames, joints, 3)",
                name);
  }
  if (!root_positions.is_none()) {
    position_array = to_float_array(root_positions, "root_positions", name, bad);
    shape = {frames, 3};
    check_shape(position_array, "root_positions", "(frames, 3)", shape, name);
    arrays.root_positions = span_of(position_array);
  } else {
    translation_array = to_float_array(translations, "translations", name, bad);
    shape = {frames, joints, 3};
    check_shape(translation_array, "translations", "(frames, joints, 3)", shape, name);
    arrays.translations = span_of(translation_array);
  }
  if (!euler.is_none()) {
    euler_array = to_float_array(euler, "euler", name, bad);
    shape = {frames, joints, 3};
    check_shape(euler_array, "euler", "(frames, joints, 3) degrees about x, y, z", shape, name);
    arrays.euler_deg = span_of(euler_array);
  }
  arrays.euler_orders = to_euler_orders(euler_orders, arrays.joint_names.size(), name);
  arrays.fps = fps;
  JointMapOverrides map = to_joint_map(joint_map);

  auto out = std::make_shared<PyMotion>();
  {
    py::gil_scoped_release release;
    Motion motion = motion_from_arrays(arrays, name);
    attach_posed_frames(motion);  // the joint resolver's topology rule, as a loaded file has
    out->motion = std::make_shared<const Motion>(std::move(motion));
  }
  out->source = name;
  out->joint_map = std::move(map);
  return out;
}

py::array rotations_wxyz(const Motion& motion) {
  py::array_t<double> out({static_cast<py::ssize_t>(motion.frame_count()),
                           static_cast<py::ssize_t>(motion.joint_count()), py::ssize_t{4}});
  double* data = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (const Eigen::Quaterniond& q : motion.all_rotations()) {
      *data++ = q.w();
      *data++ = q.x();
      *data++ = q.y();
      *data++ = q.z();
    }
  }
  return make_readonly(out);
}

}  // namespace

void bind_errors(py::module_& module) {
  py::handle exception(PyExc_Exception), value_error(PyExc_ValueError), os_error(PyExc_OSError),
      not_found_error(PyExc_FileNotFoundError), runtime_error(PyExc_RuntimeError);
  error_classes.base = new_error_class(
      module, "Error",
      "Base class of motionsim's errors; the class says the kind of error.\n\n"
      "str(error) is the one-line message the command line prints after 'motionsim: error: '.\n\n"
      "Attributes\n----------\n"
      "kind : str\n    invalid_argument, not_found, unsupported, corrupt_input, resource_limit, "
      "incompatible, output_not_writable or internal.\n"
      "code : int\n    The command line's exit code for the kind (1 invalid argument; 2 not "
      "found, unsupported, corrupt input, resource limit, internal; 3 incompatible inputs; 4 "
      "output).\n"
      "field : str or None\n    The argument at fault (or that would resolve it), when there is "
      "one.\n"
      "path : str or None\n    The file (or source) at fault, when there is one.\n"
      "line : int or None\n    The 1-based line, for text formats.\n"
      "reason : str\n    The message without path and line.",
      py::make_tuple(exception));
  py::handle base(error_classes.base);
  error_classes.invalid_argument = new_error_class(
      module, "InvalidArgumentError",
      "An argument the caller got wrong (kind invalid_argument, exit code 1). Also a ValueError; "
      "UsageError is the same class.",
      py::make_tuple(base, value_error));
  module.add_object("UsageError", py::handle(error_classes.invalid_argument));
  error_classes.invalid_input = new_error_class(
      module, "InvalidInputError",
      "An input that cannot be used (exit code 2): the base of NotFoundError, UnsupportedError, "
      "FormatError and ResourceLimitError. Also a ValueError.",
      py::make_tuple(base, value_error));
  py::handle invalid_input(error_classes.invalid_input);
  // str() stays the CLI's line: OSError's own __str__ would print
  // "[Errno None] None: 'path'" once filename is set.
  py::dict plain_str;
  plain_str["__str__"] = py::handle(PyExc_BaseException).attr("__str__");
  error_classes.not_found =
      new_error_class(module, "NotFoundError",
                      "A file, folder, take or clip that does not exist (kind not_found). Also a "
                      "FileNotFoundError (filename: the path).",
                      py::make_tuple(invalid_input, not_found_error), plain_str);
  error_classes.unsupported = new_error_class(
      module, "UnsupportedError",
      "An input that uses what motionsim does not read: a file type, an FBX version, a rotation "
      "order (kind unsupported). A ValueError like the other input errors (not a "
      "NotImplementedError: the input is refused, no method is missing).",
      py::make_tuple(invalid_input));
  error_classes.format = new_error_class(
      module, "FormatError",
      "A file or array that does not parse or is inconsistent: malformed, truncated, corrupted "
      "(kind corrupt_input). A ValueError.",
      py::make_tuple(invalid_input));
  error_classes.resource_limit = new_error_class(
      module, "ResourceLimitError",
      "An input larger than motionsim's limits (a file, a clip's samples, a joint map; kind "
      "resource_limit). A ValueError, not a MemoryError: the size is refused before any "
      "allocation fails.",
      py::make_tuple(invalid_input));
  error_classes.incompatible =
      new_error_class(module, "IncompatibleError",
                      "Inputs that are each valid but cannot be used together, e.g. a rig without "
                      "a paper joint (kind incompatible, exit code 3). Also a ValueError.",
                      py::make_tuple(base, value_error));
  error_classes.output = new_error_class(
      module, "OutputError",
      "An output that cannot be written (kind output_not_writable, exit code 4). Also an OSError.",
      py::make_tuple(base, os_error));
  error_classes.internal = new_error_class(
      module, "InternalError",
      "A broken internal contract: a bug in motionsim, please report it (kind internal). Also a "
      "RuntimeError.",
      py::make_tuple(base, runtime_error));
  py::register_exception_translator([](std::exception_ptr pointer) {
    try {
      if (pointer) std::rethrow_exception(pointer);
    } catch (const Error& e) {
      raise_error(e);
    }
  });
}

void bind_core(py::module_& module) {
  py::class_<PyMotion, std::shared_ptr<PyMotion>> motion_class(module, "Motion", R"doc(
A motion clip: a skeleton and, per frame, every joint's local rotation and
translation (and its Euler channels).

Immutable. Make one with ``motionsim.load(path)`` or ``Motion.from_arrays``.

Arrays are frame-major: ``array[frame, joint, ...]``. Those marked *view*
share the C++ buffers (no copy; read-only; they keep the motion's data alive
after the Motion itself is gone); *copy* properties build a new read-only
array on each access (the C++ layout differs), so keep the result rather than
indexing the property in a loop.

- ``translations`` (frames, joints, 3), view: local translation from the
  parent; the root's is its position.
- ``euler`` (frames, joints, 3), view: Euler channels in degrees about x, y, z
  (always in that component order, whatever the rotation order), applied in
  ``euler_orders[j]`` (``"ZXY"`` means R = Rz Rx Ry).
- ``offsets`` (joints, 3), view: rest offsets from the parent.
- ``rotations`` (frames, joints, 4), copy: unit quaternions w, x, y, z
  (scalar first; Eigen stores x, y, z, w). A joint's rotation includes its
  pre-rotation (FBX).
- ``parents`` (joints,), copy: parent index, -1 for the root (joint 0).
)doc");
  motion_class
      .def_property_readonly(
          "source", [](const PyMotion& m) { return m.source; },
          "The file the motion was loaded from, or the name given to from_arrays; errors name it.")
      .def_property_readonly(
          "path",
          [](const PyMotion& m) {
            return m.from_file ? py::object(py::str(m.source)) : py::object(py::none());
          },
          "The file the motion was loaded from, or None.")
      .def_property_readonly(
          "fps", [](const PyMotion& m) { return m.motion->fps(); }, "Frames per second.")
      .def_property_readonly(
          "frame_count", [](const PyMotion& m) { return m.motion->frame_count(); },
          "Number of frames.")
      .def_property_readonly(
          "joint_count", [](const PyMotion& m) { return m.motion->joint_count(); },
          "Number of joints.")
      .def_property_readonly(
          "duration", [](const PyMotion& m) { return m.motion->duration_s(); },
          "(frame_count - 1) / fps, in seconds.")
      .def_property_readonly(
          "joint_names",
          [](const PyMotion& m) {
            const auto names = m.motion->skeleton().names();
            return std::vector<std::string>(names.begin(), names.end());
          },
          "Joint names, parents before children (a new list on each access).")
      .def_property_readonly(
          "parents",
          [](const PyMotion& m) {
            const auto parents = m.motion->skeleton().parents();
            return make_readonly(
                py::array_t<int>(static_cast<py::ssize_t>(parents.size()), parents.data()));
          },
          "(joints,) int array, copy: each joint's parent index, -1 for the root.")
      .def_property_readonly(
          "offsets",
          [](const PyMotion& m) {
            const Skeleton& skeleton = m.motion->skeleton();
            return readonly_view(
                reinterpret_cast<const double*>(skeleton.rest_offsets().data()),
                {skeleton.joint_count(), 3},
                {static_cast<py::ssize_t>(sizeof(Eigen::Vector3d)), py::ssize_t{sizeof(double)}},
                m.motion);
          },
          "(joints, 3) float64, view: rest offset of each joint from its parent, in the file's "
          "unit.")
      .def_property_readonly(
          "rotations", [](const PyMotion& m) { return rotations_wxyz(*m.motion); },
          "(frames, joints, 4) float64, copy: local rotations as unit quaternions w, x, y, z.")
      .def_property_readonly(
          "translations",
          [](const PyMotion& m) {
            const Motion& motion = *m.motion;
            const py::ssize_t row = sizeof(Eigen::Vector3d);
            return readonly_view(reinterpret_cast<const double*>(motion.all_translations().data()),
                                 {motion.frame_count(), motion.joint_count(), 3},
                                 {row * motion.joint_count(), row, py::ssize_t{sizeof(double)}},
                                 m.motion);
          },
          "(frames, joints, 3) float64, view: local translations (the root's: its position).")
      .def_property_readonly(
          "euler",
          [](const PyMotion& m) -> py::object {
            const Motion& motion = *m.motion;
            if (!motion.has_euler()) return py::none();
            const py::ssize_t row = sizeof(EulerAngles);
            return readonly_view(reinterpret_cast<const double*>(motion.all_euler().data()),
                                 {motion.frame_count(), motion.joint_count(), 3},
                                 {row * motion.joint_count(), row, py::ssize_t{sizeof(double)}},
                                 m.motion);
          },
          "(frames, joints, 3) float64, view: Euler channels in degrees about x, y, z, unwrapped "
          "along time\n"
          "(None for a motion without Euler channels). The order of each joint is euler_orders[j].")
      .def_property_readonly(
          "euler_orders",
          [](const PyMotion& m) {
            std::vector<std::string> out;
            for (EulerOrder order : m.motion->skeleton().euler_orders())
              out.emplace_back(euler_order_name(order));
            return out;
          },
          "Rotation order of each joint, named by the order of multiplication: 'ZXY' means R = Rz "
          "Rx Ry\n"
          "(which is also the order of BVH's channels).")
      .def_property_readonly(
          "joint_map", [](const PyMotion& m) { return m.joint_map; },
          "The joint map given to load or from_arrays (paper joint -> rig joint name).")
      .def("__repr__",
           [](const PyMotion& m) {
             std::ostringstream out;
             out << "<motionsim.Motion " << m.source << ": " << m.motion->frame_count()
                 << " frames, " << m.motion->joint_count() << " joints, " << m.motion->fps()
                 << " fps>";
             return out.str();
           })
      .def_static("from_arrays", &from_arrays, py::arg("joint_names"), py::arg("parents"),
                  py::arg("offsets"), py::arg("rotations"), py::arg("root_positions"),
                  py::arg("fps"), py::arg("euler_orders") = py::none(), py::kw_only(),
                  py::arg("translations") = py::none(), py::arg("euler") = py::none(),
                  py::arg("joint_map") = py::none(), py::arg("name") = "Motion.from_arrays",
                  R"doc(
A motion from arrays: any NumPy pipeline's output (SMPL/AMASS axis-angle
converted to quaternions by the caller, a generative model's clips).

Parameters
----------
joint_names : sequence of str, length J
    Unique names. Joint 0 is the root; parents come before their children.
parents : (J,) int array_like
    Parent index of each joint, -1 for the root.
offsets : (J, 3) array_like
    Rest offset of each joint from its parent, in the parent's frame.
rotations : (F, J, 4) array_like
    Local rotations as unit quaternions, scalar first (w, x, y, z); the
    length may differ from 1 by at most 1e-6 (normalise first).
root_positions : (F, 3) array_like or None
    The root's position per frame; every other joint stays at its offset.
    None when ``translations`` is given.
fps : float
    Frames per second (positive).
euler_orders : str, sequence of J str, or None
    Rotation order of every joint ('ZXY' means R = Rz Rx Ry) or of each
    joint; None: 'ZXY'. The Euler metrics and BVH output use it.
translations : (F, J, 3) array_like, keyword only
    Every joint's local translation per frame, instead of root_positions.
euler : (F, J, 3) array_like, keyword only
    Authored Euler channels in degrees about x, y, z; each must give the
    rotation beside it (within 1e-6 rad). None: derived from the rotations.
joint_map : mapping or path, keyword only
    Paper joint -> rig joint names for rigs the built-in names miss
    (keys root, lshoulder, lelbow, lhip, lknee, rshoulder, relbow, rhip, rknee).
name : str, keyword only
    What errors and results call this motion.

Arrays of any real dtype are converted to float64 (integers for parents).

Raises
------
InvalidInputError (a ValueError)
    For wrong shapes or dtypes, non-finite values, quaternions that are not
    unit, Euler angles that disagree with the rotations, parent indices out
    of range, cyclic parents, a joint listed before its parent, duplicate
    names, a frame rate that is not positive.
)doc");
}

}  // namespace motionsim::python

// NumPy and Python argument conversions shared by the binding files.

#include <string>
#include <string_view>

#include "bindings.h"
#include "motionsim/core/error.h"
#include "motionsim/search/search.h"

namespace motionsim::python {
namespace {

[[noreturn]] void fail(ErrorKind code, const std::string& source, const std::string& message) {
  throw Error(code, message, source);
}

py::array as_numpy(py::handle value) { return py::module_::import("numpy").attr("asarray")(value); }

}  // namespace

py::array make_readonly(py::array array) {
  array.attr("flags").attr("writeable") = false;
  return array;
}

py::object json_value(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

py::module_ import_pandas() {
  try {
    return py::module_::import("pandas");
  } catch (const py::error_already_set&) {
    throw py::import_error("to_frame() needs pandas (apt install python3-pandas)");
  }
}

std::string shape_string(const py::array& array) {
  std::string out = "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i) {
    if (i > 0) out += ", ";
    out += std::to_string(array.shape(i));
  }
  if (array.ndim() == 1) out += ",";
  return out + ")";
}

py::array_t<double, py::array::c_style> to_float_array(py::handle value, const std::string& what,
                                                       const std::string& source, ErrorKind code) {
  py::array array;
  try {
    array = as_numpy(value);
  } catch (const py::error_already_set& e) {
    fail(code, source, what + " is not an array of numbers (" + std::string(e.what()) + ")");
  }
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    fail(code, source,
         what + " must hold real numbers, got dtype " + py::str(array.dtype()).cast<std::string>());
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
}

py::array_t<int, py::array::c_style> to_int_array(py::handle value, const std::string& what,
                                                  const std::string& source, ErrorKind code) {
  py::array array;
  try {
    array = as_numpy(value);
  } catch (const py::error_already_set& e) {
    fail(code, source, what + " is not an array of integers (" + std::string(e.what()) + ")");
  }
  const char kind = array.dtype().kind();
  if (kind != 'i' && kind != 'u') {
    fail(code, source,
         what + " must hold integers, got dtype " + py::str(array.dtype()).cast<std::string>());
  }
  // Values beyond int are refused rather than wrapped.
  py::module_ numpy = py::module_::import("numpy");
  if (array.size() > 0) {
    const long long low = numpy.attr("min")(array).cast<long long>();
    const long long high = numpy.attr("max")(array).cast<long long>();
    if (low < -2147483648LL || high > 2147483647LL)
      fail(code, source, what + " holds values out of range");
  }
  return py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(array);
}

std::string to_path(py::handle path) {
  py::object fspath = py::module_::import("os").attr("fspath");
  py::object text;
  try {
    text = fspath(path);
  } catch (const py::error_already_set&) {
    throw py::type_error("expected a path (str or os.PathLike), got " +
                         py::str(py::type::of(path)).cast<std::string>());
  }
  if (!py::isinstance<py::str>(text))
    throw py::type_error("paths must be str or os.PathLike of str, not bytes");
  return text.cast<std::string>();
}

std::vector<std::string> to_paths(py::handle paths) {
  if (py::isinstance<py::str>(paths) || py::hasattr(paths, "__fspath__")) return {to_path(paths)};
  if (!py::isinstance<py::iterable>(paths))
    throw py::type_error("expected a path or a sequence of paths");
  std::vector<std::string> out;
  for (py::handle item : paths) out.push_back(to_path(item));
  return out;
}

std::vector<std::string> to_strings(py::handle value, const std::string& what) {
  if (py::isinstance<py::str>(value)) return {value.cast<std::string>()};
  if (!py::isinstance<py::iterable>(value))
    throw py::type_error(what + " must be a string or a sequence of strings");
  std::vector<std::string> out;
  for (py::handle item : value) {
    if (!py::isinstance<py::str>(item)) {
      throw py::type_error(what +
                           " must be a string or a sequence of strings, got an item of type " +
                           py::str(py::type::of(item)).cast<std::string>());
    }
    out.push_back(item.cast<std::string>());
  }
  return out;
}

std::string with_shortlist_default(std::string doc) {
  static constexpr std::string_view kPlaceholder = "{shortlist_default}";
  const std::string value = shortlist_default_text();
  for (std::size_t at = doc.find(kPlaceholder); at != std::string::npos;
       at = doc.find(kPlaceholder, at + value.size()))
    doc.replace(at, kPlaceholder.size(), value);
  return doc;
}

JointMapOverrides to_joint_map(py::handle value) {
  if (value.is_none()) return {};
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    const std::string path = to_path(value);
    py::gil_scoped_release release;
    return load_joint_map_csv(path);
  }
  if (!py::isinstance<py::dict>(value) && !py::hasattr(value, "items")) {
    throw py::type_error(
        "joint_map must be None, a CSV file path or a mapping of paper joint to rig joint names");
  }
  JointMapOverrides out;
  for (py::handle item : value.attr("items")()) {
    const py::tuple pair = py::reinterpret_borrow<py::tuple>(item);
    if (!py::isinstance<py::str>(pair[0]) || !py::isinstance<py::str>(pair[1])) {
      throw py::type_error("joint_map keys and values must be strings");
    }
    const std::string paper = pair[0].cast<std::string>();
    if (!parse_paper_joint(paper)) {
      std::string names;
      for (int i = 0; i < kPaperJointCount; ++i) {
        names += (i ? ", " : "") + std::string(paper_joint_name(static_cast<PaperJoint>(i)));
      }
      throw_invalid_argument("joint_map: unknown paper joint '" + paper + "' (expected " + names +
                             ")");
    }
    out[std::string(paper_joint_name(*parse_paper_joint(paper)))] = pair[1].cast<std::string>();
  }
  return out;
}

JointSelection to_joint_selection(py::handle value) {
  if (value.is_none()) return JointSelection{"paper"};
  if (py::isinstance<py::str>(value)) return JointSelection{value.cast<std::string>()};
  std::string spec;
  for (const std::string& name : to_strings(value, "joints")) {
    if (name.find(',') != std::string::npos)
      throw_invalid_argument("joints: a joint name cannot hold a comma: '" + name + "'");
    spec += (spec.empty() ? "" : ",") + name;
  }
  if (spec.empty()) throw_invalid_argument("joints: empty joint selection");
  return JointSelection{spec};
}

}  // namespace motionsim::python

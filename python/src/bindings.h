#pragma once
// What the binding files share: the Motion as Python holds it, NumPy
// conversions, and one bind_<module>() per library module. The bindings
// convert and call; every computation is the C++ library's.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/core/motion.h"
#include "motionsim/jobs/retrieval_job.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim::python {

namespace py = pybind11;

// An immutable Motion shared between Python objects and the NumPy views of
// its buffers, with the name it goes by in messages (its path, or the name
// given to from_arrays) and the joint map it was loaded with.
struct PyMotion {
  std::shared_ptr<const Motion> motion;
  std::string source;
  bool from_file = false;
  JointMapOverrides joint_map;
};

// A read-only NumPy array over memory owned by `keep_alive` (a shared_ptr
// copied into a capsule that is the array's base).
template <typename T, typename Owner>
py::array readonly_view(const T* data, std::vector<py::ssize_t> shape,
                        std::vector<py::ssize_t> strides,
                        const std::shared_ptr<Owner>& keep_alive) {
  auto* holder = new std::shared_ptr<const void>(keep_alive);
  py::capsule base(holder, [](void* p) { delete static_cast<std::shared_ptr<const void>*>(p); });
  py::array out(py::dtype::of<T>(), std::move(shape), std::move(strides), data, base);
  out.attr("flags").attr("writeable") = false;
  return out;
}

// Marks a freshly made array read-only (copies handed out as properties).
py::array make_readonly(py::array array);

// Converts any array-like to a C-contiguous float64 array, refusing what is
// not real numbers (strings, objects, complex, booleans). `what` names the
// argument in the Error(code) raised, prefixed by `source` when given.
py::array_t<double, py::array::c_style> to_float_array(py::handle value, const std::string& what,
                                                       const std::string& source, ErrorKind code);
// The same for integers (parent indices).
py::array_t<int, py::array::c_style> to_int_array(py::handle value, const std::string& what,
                                                  const std::string& source, ErrorKind code);

// A JSON document the library wrote, as Python values (json.loads).
py::object json_value(const std::string& text);

// pandas, for the results' to_frame(); ImportError naming the Debian
// package when it is not installed.
py::module_ import_pandas();

// "(3, 4, 2)" for messages.
std::string shape_string(const py::array& array);

// str or os.PathLike to a file system path.
std::string to_path(py::handle path);
// A path, a sequence of paths.
std::vector<std::string> to_paths(py::handle paths);
// A string, or a sequence of strings (joined with `separator` if requested).
std::vector<std::string> to_strings(py::handle value, const std::string& what);

// `doc` with every "{shortlist_default}" replaced by the library's default
// rerank shortlist ("5 x k"), so that a docstring never restates it.
std::string with_shortlist_default(std::string doc);

// Retrieval scores (motionsim/jobs/retrieval_job.h) as an array (queries,
// rankings, 4): hits, precision, recall, average precision; and back.
py::array_t<double> retrieval_scores_array(const std::vector<QueryRetrieval>& scores);
std::vector<QueryRetrieval> retrieval_scores_of(py::handle array);

// None: {}; a str or os.PathLike: the CSV file (load_joint_map_csv); a
// mapping of paper joint -> rig joint names (keys checked).
JointMapOverrides to_joint_map(py::handle value);
// None: "paper"; "paper", "all" or a comma list; a sequence of joint names.
JointSelection to_joint_selection(py::handle value);

void bind_errors(py::module_& module);
void bind_core(py::module_& module);
void bind_io(py::module_& module);
void bind_skeleton(py::module_& module);
void bind_correlation(py::module_& module);
void bind_metrics(py::module_& module);
void bind_warp(py::module_& module);
void bind_eval(py::module_& module);
void bind_report(py::module_& module);
void bind_synth(py::module_& module);
void bind_search(py::module_& module);
void bind_retrieval(py::module_& module);

}  // namespace motionsim::python

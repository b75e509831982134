// warp: align, dtw on a cost matrix, lock-step costs, uniform resampling
// (motionsim/warp/dynamic_time_warp.h, uniform_time_warp.h).

#include <Eigen/Core>
#include <cmath>

#include "bindings.h"
#include "motionsim/jobs/align_job.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim::python {
namespace {

// The library's checks of the requests' fields of these names.
DtwCost to_cost(const std::string& name) {
  std::vector<RequestProblem> problems;
  check_dtw_cost("cost", name, problems);
  throw_if_invalid(problems);
  return *parse_dtw_cost(name);
}

UtwMode to_utw(const std::string& name) {
  std::vector<RequestProblem> problems;
  check_utw(name, problems);
  throw_if_invalid(problems);
  return *parse_utw_mode(name);
}

// (k, 2) int64: input frame, target frame per path cell.
py::array path_array(const DtwResult& warp) {
  py::array_t<std::int64_t> out({static_cast<py::ssize_t>(warp.path.size()), py::ssize_t{2}});
  std::int64_t* data = out.mutable_data();
  for (const auto& [input, target] : warp.path) {
    *data++ = input;
    *data++ = target;
  }
  return make_readonly(out);
}

std::shared_ptr<PyMotion> wrap(Motion motion, std::string source, const JointMapOverrides& map) {
  auto out = std::make_shared<PyMotion>();
  out->motion = std::make_shared<const Motion>(std::move(motion));
  out->source = std::move(source);
  out->joint_map = map;
  return out;
}

py::tuple align(const PyMotion& input, const PyMotion& target, std::optional<double> band,
                const std::string& cost, py::object joints) {
  AlignRequest request;
  request.cost = cost;
  request.band = band;
  request.joints = to_joint_selection(joints);
  std::optional<AlignResult> result;
  {
    py::gil_scoped_release release;
    result.emplace(run_align(*input.motion, *target.motion, request, input.source, target.source,
                             input.joint_map, target.joint_map));
  }
  return py::make_tuple(
      wrap(std::move(result->aligned), input.source + "->" + target.source, input.joint_map),
      path_array(result->warp));
}

DtwResult dtw(py::object cost_matrix, std::optional<double> band, std::int64_t max_cells) {
  const auto cost = to_float_array(cost_matrix, "cost_matrix", {}, ErrorKind::kInvalidArgument);
  if (cost.ndim() != 2)
    throw_invalid_argument("cost_matrix must be 2-D (input frames x target frames), got shape " +
                           shape_string(cost));
  DtwOptions options;
  options.band = band;
  options.max_cells = max_cells;
  const Eigen::Index rows = cost.shape(0), columns = cost.shape(1);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
      view(cost.data(), rows, columns);
  py::gil_scoped_release release;
  const Eigen::MatrixXd matrix = view;  // the library takes a column-major matrix
  return dtw_from_cost_matrix(matrix, options);
}

py::array lockstep_costs(const PyMotion& a, const PyMotion& b, const std::string& cost,
                         py::object joints) {
  const DtwCost kind = to_cost(cost);
  const JointSelection selection = to_joint_selection(joints);
  std::vector<double> costs;
  {
    py::gil_scoped_release release;
    const JointPairing pairing = pair_joints(a.motion->skeleton(), b.motion->skeleton(), selection,
                                             a.joint_map, b.joint_map, a.source, b.source);
    costs = lockstep_frame_costs(*a.motion, *b.motion, pairing, kind);
  }
  return make_readonly(py::array_t<double>(static_cast<py::ssize_t>(costs.size()), costs.data()));
}

std::shared_ptr<PyMotion> resample(const PyMotion& motion, int frame_count,
                                   const std::string& utw) {
  const UtwMode mode = to_utw(utw);
  std::optional<Motion> out;
  {
    py::gil_scoped_release release;
    out.emplace(resample_uniform(*motion.motion, frame_count, mode));
  }
  return wrap(std::move(*out), motion.source, motion.joint_map);
}

}  // namespace

void bind_warp(py::module_& module) {
  py::class_<DtwResult>(module, "DtwResult",
                        "The result of motionsim.dtw: the warping path and its cost.")
      .def_property_readonly(
          "path", &path_array,
          "(k, 2) int64: the path cells (row = input frame, column = target frame) from (0, 0) "
          "to (m-1, n-1).")
      .def_readonly("total_cost", &DtwResult::total_cost, "Accumulated cost T[m-1][n-1].")
      .def_property_readonly(
          "input_frame_of_target",
          [](const DtwResult& r) {
            return make_readonly(
                py::array_t<int>(static_cast<py::ssize_t>(r.input_frame_of_target.size()),
                                 r.input_frame_of_target.data()));
          },
          "(n,) int: for each target frame (column), the first input frame (row) matched to it.")
      .def_readonly("stored_cells", &DtwResult::stored_cells,
                    "Cells computed and stored (m * n without a band).")
      .def_property_readonly(
          "band_half_width",
          [](const DtwResult& r) {
            return r.band_half_width >= 0 ? py::object(py::int_(r.band_half_width)) : py::none();
          },
          "The band's half-width in cells, or None without a band.")
      .def("__repr__", [](const DtwResult& r) {
        return "<motionsim.DtwResult: " + std::to_string(r.path.size()) +
               " path cells, total cost " + std::to_string(r.total_cost) + ">";
      });

  module.def("align", &align, py::arg("input"), py::arg("target"), py::arg("band") = py::none(),
             py::arg("cost") = AlignRequest{}.cost, py::arg("joints") = py::none(), R"doc(
Align ``input`` to ``target`` in time by dynamic time warping (section 4.3
of the paper), as ``motionsim align`` does.

C[i][j] is the cost of input frame i against target frame j (``cost``:
"angular", eq. 1 summed over the joints, or "position", the root-relative
joint position distance); T[i][j] = C[i][j] + min(T[i-1][j-1], T[i-1][j],
T[i][j-1]); the path is traced back from the last cell, ties to the
diagonal, then (i-1, j), then (i, j-1).

Parameters
----------
input, target : Motion
band : float or None
    Sakoe-Chiba band half-width as a fraction of the longer clip; None: no band.
cost : {"angular", "position"}
joints : str, sequence of str or None
    As for compare ("paper" by default).

Returns
-------
(Motion, ndarray)
    The aligned motion (target's frame count and frame rate; frame j copies
    the first input frame matched to target frame j) and the path as a
    (k, 2) int64 array of (input_frame, target_frame) cells.

Raises
------
UsageError
    A band that is not a positive fraction, an unknown cost, a matrix too
    large without a band (the message suggests one).
IncompatibleError
    A joint missing on a rig.
)doc");
  module.def("dtw", &dtw, py::arg("cost_matrix"), py::arg("band") = py::none(),
             py::arg("max_cells") = std::int64_t{1} << 28, R"doc(
Dynamic time warping on any cost matrix, with motionsim's recursion, tie
rule and band (see align).

Parameters
----------
cost_matrix : (m, n) array_like of real numbers
    Rows are input frames, columns target frames; every entry finite.
band : float or None
    Sakoe-Chiba band half-width as a fraction of max(m, n).
max_cells : int
    Refuse (UsageError) when more cells than this would be stored.

Returns
-------
DtwResult
    .path (k, 2), .total_cost, .input_frame_of_target, .stored_cells,
    .band_half_width.
)doc");
  module.def("lockstep_costs", &lockstep_costs, py::arg("a"), py::arg("b"),
             py::arg("cost") = AlignRequest{}.cost, py::arg("joints") = py::none(), R"doc(
The per-frame cost of two motions of equal length, frame f against frame f:
the DTW cell cost C[f][f] (cost="angular": eq. 1, (2/pi) acos|q_a . q_b|,
summed over the joints; 0 where the clips agree).

Returns
-------
(frames,) float64 ndarray. Its mean divided by the joint count is the mean
angular distance per joint and frame that ``motionsim align`` reports.

Raises
------
IncompatibleError
    The frame counts differ, or a joint is missing on a rig.
)doc");
  module.def("resample", &resample, py::arg("motion"), py::arg("frame_count"),
             py::arg("utw") = "slerp", R"doc(
Uniform time warping: the motion resampled to ``frame_count`` frames.

Frame i samples the input at time i (n_in - 1) / (n_out - 1) (first and last
frames coincide); the frame rate is scaled so the duration is kept. utw:
"slerp" (rotations by slerp, translations and Euler channels linearly) or
"euler" (Euler channels linearly, rotations rebuilt from them).
)doc");
}

}  // namespace motionsim::python

// metrics: compare and the metric names (motionsim/metrics/compare.h, metric.h).

#include "bindings.h"
#include "motionsim/metrics/compare.h"

namespace motionsim::python {
namespace {

// The layout of `motionsim compare --json`.
py::dict compare(const PyMotion& a, const PyMotion& b, py::object metrics, const std::string& warp,
                 const std::string& utw, py::object joints) {
  CompareOptions options;
  options.metrics = select_metrics(metrics.is_none() ? std::vector<std::string>{} : to_strings(metrics, "metrics"));
  const std::optional<WarpMode> warp_mode = parse_warp_mode(warp);
  if (!warp_mode) throw_usage("unknown warp '" + warp + "' (expected utw, none or dtw)");
  options.warp = *warp_mode;
  const std::optional<UtwMode> utw_mode = parse_utw_mode(utw);
  if (!utw_mode) throw_usage("unknown utw mode '" + utw + "' (expected slerp or euler)");
  options.utw = *utw_mode;
  options.joints = to_joint_selection(joints);
  options.joint_map_a = a.joint_map;
  options.joint_map_b = b.joint_map;

  CompareResult result;
  {
    py::gil_scoped_release release;
    result = compare_motions(*a.motion, *b.motion, options, a.source, b.source);
  }
  py::dict out;
  out["a"] = a.source;
  out["b"] = b.source;
  out["frames"] = result.frames;
  out["warp"] = warp;
  out["utw"] = utw;
  out["joints"] = result.joints.names;
  py::dict scores, per_joint;
  for (std::size_t i = 0; i < result.metrics.size(); ++i) {
    const std::string name = result.metrics[i].name();
    scores[py::str(name)] = result.scores[i].score;
    py::dict joint_values;
    for (int j = 0; j < result.joints.size(); ++j) {
      joint_values[py::str(result.joints.names[j])] = result.scores[i].per_joint[j];
    }
    per_joint[py::str(name)] = joint_values;
  }
  out["scores"] = scores;
  out["per_joint"] = per_joint;
  return out;
}

}  // namespace

void bind_metrics(py::module_& module) {
  std::vector<std::string> names;
  for (const Metric& metric : Metric::all()) names.push_back(metric.name());
  module.attr("METRICS") = py::tuple(py::cast(names));
  module.def("compare", &compare, py::arg("a"), py::arg("b"), py::arg("metrics") = py::none(), py::arg("warp") = "utw",
        py::arg("utw") = "slerp", py::arg("joints") = py::none(), R"doc(
Score the similarity of two motions with the paper's metrics, as
``motionsim compare A B --json`` does (the same numbers, the same layout).

Parameters
----------
a, b : Motion
    ``a`` is brought to ``b``'s length (and timing, with warp="dtw").
metrics : str, sequence of str or None
    Metric names (see motionsim.METRICS): pearson-euler ... kendall-logmap,
    angular, position, velocity, pointcloud. None: all 19. Reported in the
    paper's Table 1 order, each once.
warp : {"utw", "none", "dtw"}
    "utw": resample a uniformly when the lengths differ; "none": refuse
    clips of different lengths; "dtw": align a to b by dynamic time warping.
utw : {"slerp", "euler"}
    Uniform resampling mode: rotations by slerp, or the Euler channels
    linearly (as resampling animation curves does).
joints : str, sequence of str or None
    "paper" (None; the paper's eight joints), "all" (every joint both rigs
    share), or joint names (paper names such as "relbow" or rig names).
    Each motion's joint_map resolves the paper's names on its rig.

Returns
-------
dict
    {"a": a.source, "b": b.source, "frames": int, "warp": str, "utw": str,
    "joints": [name, ...], "scores": {metric: float},
    "per_joint": {metric: {joint: float}}}. Correlations: 1 = identical
    (higher is more similar); distances: 0 = identical.

Raises
------
UsageError
    Unknown metric, warp or utw mode; an empty joint selection.
IncompatibleError
    A joint missing on a rig (the message names the file), or clips of
    different lengths under warp="none".

Notes
-----
Releases the GIL: calls from several threads run in parallel.
)doc");
}

}  // namespace motionsim::python

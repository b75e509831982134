// metrics: compare, score_pairs, pairwise and the metric names
// (motionsim/metrics/compare.h, pairwise.h, metric.h).

#include <algorithm>
#include <cmath>

#include "bindings.h"
#include "motionsim/core/thread_limit.h"
#include "motionsim/jobs/compare_job.h"
#include "motionsim/metrics/pairwise.h"

namespace motionsim::python {
namespace {

// The request compare, score_pairs and pairwise share (checked by the library).
CompareRequest compare_request(const py::object& metrics, const std::string& warp,
                               const std::string& utw, const py::object& joints,
                               std::optional<double> band) {
  CompareRequest request;
  if (!metrics.is_none()) request.metrics = to_strings(metrics, "metrics");
  request.warp = warp;
  request.utw = utw;
  request.band = band;
  request.joints = to_joint_selection(joints);
  return request;
}

CompareOptions compare_options(const py::object& metrics, const std::string& warp,
                               const std::string& utw, const py::object& joints,
                               std::optional<double> band) {
  return compare_request(metrics, warp, utw, joints, band).options();
}

// `motionsim compare --json`'s document.
py::dict compare(const PyMotion& a, const PyMotion& b, py::object metrics, const std::string& warp,
                 const std::string& utw, py::object joints, std::optional<double> band) {
  const CompareRequest request = compare_request(metrics, warp, utw, joints, band);
  std::optional<CompareReport> report;
  {
    py::gil_scoped_release release;
    report.emplace(
        run_compare(*a.motion, *b.motion, request, a.source, b.source, a.joint_map, b.joint_map));
  }
  // The library's document, its metrics and joints in the order measured
  // (Table 1 order, the pairing's order) rather than by name.
  const py::dict document = json_value(compare_report_json(*report)).cast<py::dict>();
  py::dict scores, per_joint;
  for (const Metric& metric : report->result.metrics) {
    const py::str name(metric.name());
    scores[name] = document["scores"][name];
    py::dict per_joint_of_metric;
    for (const std::string& joint : report->result.joints.names)
      per_joint_of_metric[py::str(joint)] = document["per_joint"][name][py::str(joint)];
    per_joint[name] = per_joint_of_metric;
  }
  document["scores"] = scores;
  document["per_joint"] = per_joint;
  return document;
}

std::vector<PairwiseClip> pairwise_clips(py::handle motions, const std::string& what) {
  if (!py::isinstance<py::sequence>(motions))
    throw py::type_error(what + " must be a sequence of Motion");
  std::vector<PairwiseClip> clips;
  for (py::handle item : motions) {
    if (!py::isinstance<PyMotion>(item)) {
      throw py::type_error(what + " must be a sequence of Motion, got an item of type " +
                           py::str(py::type::of(item)).cast<std::string>());
    }
    const auto& motion = item.cast<const PyMotion&>();
    clips.push_back({motion.motion.get(), motion.source, motion.joint_map});
  }
  return clips;
}

// Keeps the Motions alive while the GIL is released.
std::vector<std::shared_ptr<const Motion>> hold(py::handle motions) {
  std::vector<std::shared_ptr<const Motion>> out;
  for (py::handle item : motions) out.push_back(item.cast<const PyMotion&>().motion);
  return out;
}

py::array score_pairs(py::object motions, py::object pairs, py::object metrics,
                      const std::string& warp, const std::string& utw, py::object joints,
                      std::optional<double> band, int threads) {
  const CompareOptions options = compare_options(metrics, warp, utw, joints, band);
  const std::vector<PairwiseClip> clips = pairwise_clips(motions, "motions");
  const auto held = hold(motions);
  const auto index = to_int_array(pairs, "pairs", {}, ErrorKind::kInvalidArgument);
  if (!(index.ndim() == 2 && index.shape(1) == 2) && !(index.ndim() == 1 && index.shape(0) == 0)) {
    throw_invalid_argument("pairs must have shape (n, 2) (clip a, clip b), got " +
                           shape_string(index));
  }
  std::vector<ClipPairIndex> list(index.ndim() == 2 ? static_cast<std::size_t>(index.shape(0)) : 0);
  for (std::size_t p = 0; p < list.size(); ++p) list[p] = {index.at(p, 0), index.at(p, 1)};
  std::vector<double> scores;
  {
    py::gil_scoped_release release;
    const ThreadLimit limit(threads);
    scores = score_clip_pairs(clips, list, options);
  }
  const std::size_t metric_count = options.metrics.size();
  py::array_t<double> out(
      {static_cast<py::ssize_t>(list.size()), static_cast<py::ssize_t>(metric_count)});
  std::copy(scores.begin(), scores.end(), out.mutable_data());
  return out;
}

py::array pairwise(py::object motions, const std::string& metric, py::object queries,
                   const std::string& warp, const std::string& utw, py::object joints,
                   std::optional<double> band, bool symmetric, int threads) {
  const CompareOptions options = compare_options(py::str(metric), warp, utw, joints, band);
  const std::vector<PairwiseClip> library = pairwise_clips(motions, "motions");
  const auto held = hold(motions);
  std::vector<PairwiseClip> query_clips;
  std::vector<std::shared_ptr<const Motion>> held_queries;
  if (!queries.is_none()) {
    query_clips = pairwise_clips(queries, "queries");
    held_queries = hold(queries);
  }
  std::vector<double> values;
  {
    py::gil_scoped_release release;
    const ThreadLimit limit(threads);
    values = queries.is_none() ? pairwise_matrix(library, options, symmetric)
                               : pairwise_block(query_clips, library, options);
  }
  const auto rows =
      static_cast<py::ssize_t>(queries.is_none() ? library.size() : query_clips.size());
  py::array_t<double> out({rows, static_cast<py::ssize_t>(library.size())});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

void check_pairwise_motion(const PyMotion& motion, py::object joints) {
  CompareOptions options;
  options.joints = to_joint_selection(joints);
  check_pairwise_clip({motion.motion.get(), motion.source, motion.joint_map}, options);
}

}  // namespace

void bind_metrics(py::module_& module) {
  std::vector<std::string> names;
  for (const Metric& metric : Metric::all()) names.push_back(metric.name());
  module.attr("METRICS") = py::tuple(py::cast(names));
  const CompareRequest defaults;
  module.def("compare", &compare, py::arg("a"), py::arg("b"), py::arg("metrics") = py::none(),
             py::arg("warp") = defaults.warp, py::arg("utw") = defaults.utw,
             py::arg("joints") = py::none(), py::arg("band") = py::none(), R"doc(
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
band : float or None
    Sakoe-Chiba band of the DTW alignment (warp="dtw"), a fraction of the
    longer clip, as for align; None: the whole cost matrix.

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

  module.def("score_pairs", &score_pairs, py::arg("motions"), py::arg("pairs"),
             py::arg("metrics") = py::none(), py::arg("warp") = "dtw",
             py::arg("utw") = defaults.utw, py::arg("joints") = py::none(),
             py::arg("band") = py::none(), py::arg("threads") = 0,
             R"doc(
Score many pairs of motions, each exactly as compare scores it: the batch
step of a similarity matrix (motionsim.distributed sends such batches to the
workers of a cluster).

Parameters
----------
motions : sequence of Motion
pairs : (n, 2) int array-like
    Rows (a, b): motions[a] is brought onto motions[b] (compare(a, b)).
metrics : str, sequence of str or None
    As for compare (None: all 19, in Table 1 order).
warp, utw, joints, band
    As for compare; the default warp here is "dtw". Each motion's joint_map
    resolves the paper's joints on its rig.
threads : int
    Threads to score with (0: all cores). Results do not depend on it.

Returns
-------
(n, metrics) float64 ndarray
    Row p: the scores of pair p, one column per metric in Table 1 order.

Raises
------
UsageError
    Bad options, or a pair index out of range.
IncompatibleError
    A motion lacks a selected joint (for the first such pair in order).

Notes
-----
Releases the GIL.
)doc");
  module.def("pairwise", &pairwise, py::arg("motions"), py::arg("metric") = "angular",
             py::arg("queries") = py::none(), py::arg("warp") = "dtw",
             py::arg("utw") = defaults.utw, py::arg("joints") = py::none(),
             py::arg("band") = py::none(), py::arg("symmetric") = true, py::arg("threads") = 0,
             R"doc(
The similarity matrix of a library of motions under one metric, in this
process (motionsim.distributed.pairwise computes the same on a cluster).

Entry (row, column) is the column motion brought onto the row motion,
compare(column, row): the row motion plays the query, as library search
scores a library clip against its query.

Parameters
----------
motions : sequence of Motion
    The library (the columns).
metric : str
    One metric name (see METRICS).
queries : sequence of Motion or None
    None: the (n, n) matrix of the library against itself; otherwise the
    (queries, n) block of the queries against the library.
warp, utw, joints, band
    As for compare; the default warp here is "dtw".
symmetric : bool
    For the library against itself: compute the entries on and above the
    diagonal and mirror them below it (n (n + 1) / 2 pairs); False
    computes all n * n (DTW alignment does not commute).
threads : int
    Threads to score with (0: all cores). Results do not depend on it.

Returns
-------
(n, n) or (queries, n) float64 ndarray

Notes
-----
Releases the GIL.
)doc");
  module.def("_check_pairwise_clip", &check_pairwise_motion, py::arg("motion"),
             py::arg("joints") = py::none(),
             "Raises IncompatibleError naming the motion when it lacks a selected joint.");
}

}  // namespace motionsim::python

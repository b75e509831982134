// eval: the paper's evaluation on takes (motionsim/eval/evaluation.h, takes.h).

#include <tbb/global_control.h>

#include "bindings.h"
#include "eval_result.h"
#include "motionsim/eval/takes.h"
#include "motionsim/metrics/compare.h"

namespace motionsim::python {
namespace {

py::dict statistic(const StatisticWithCi& s) {
  py::dict out;
  out["value"] = s.value;
  out["low"] = s.ci.low;
  out["high"] = s.ci.high;
  return out;
}

py::dict normality(const NormalityResult& r) {
  py::dict out;
  out["valid"] = r.valid;
  out["statistic"] = r.statistic;
  out["p_value"] = r.p_value;
  return out;
}

// One metric's tests: per comparison the overlap and MAP with intervals and
// the set means; per set the normality tests.
py::dict metric_result(const MetricResult& m) {
  py::dict out;
  out["metric"] = m.metric.name();
  for (Comparison c : {Comparison::kAlignment, Comparison::kSimilarity}) {
    const ComparisonResult& r = m.of(c);
    py::dict d;
    d["overlap"] = statistic(r.overlap);
    d["map"] = statistic(r.map);
    d["mean_first"] = r.mean_first;
    d["mean_second"] = r.mean_second;
    d["expected_direction"] = r.expected_direction;
    out[py::str(std::string(comparison_name(c)))] = d;
  }
  py::dict sets;
  for (PairSet set : kAllPairSets) {
    const NormalityOfSet& n = m.normality[static_cast<int>(set)];
    py::dict d;
    d["shapiro_wilk"] = normality(n.shapiro_wilk);
    d["skew"] = normality(n.skew);
    d["kurtosis"] = normality(n.kurtosis);
    sets[py::str(std::string(pair_set_name(set)))] = d;
  }
  out["normality"] = sets;
  return out;
}

std::shared_ptr<PyEvaluation> evaluate(py::object paths, py::object metrics, std::optional<std::string> group,
                                       const std::string& utw, py::object joints, py::object joint_map,
                                       std::optional<double> band, int bootstrap, std::uint64_t seed, int threads,
                                       bool timing) {
  EvaluationOptions options;
  if (!metrics.is_none()) options.metrics = select_metrics(to_strings(metrics, "metrics"));
  const std::optional<UtwMode> utw_mode = parse_utw_mode(utw);
  if (!utw_mode) throw_usage("unknown utw mode '" + utw + "' (expected slerp or euler)");
  options.utw = *utw_mode;
  options.joints = to_joint_selection(joints);
  options.joint_overrides = to_joint_map(joint_map);
  options.dtw.band = band;
  options.bootstrap = bootstrap;
  options.seed = seed;
  options.measure_timing = timing;
  if (threads < 0) throw_usage("threads must be 0 (all cores) or more");
  auto out = std::make_shared<PyEvaluation>();
  out->inputs = to_paths(paths);
  {
    py::gil_scoped_release release;
    std::optional<tbb::global_control> limit;
    if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const TakeGrouping grouping = group_takes(collect_take_files(out->inputs), group);
    out->result = std::make_shared<const EvaluationResult>(evaluate_takes(grouping, options));
  }
  return out;
}

}  // namespace

void bind_eval(py::module_& module) {
  py::class_<PyEvaluation, std::shared_ptr<PyEvaluation>>(module, "Evaluation", R"doc(
The result of motionsim.evaluate: the paper's Table 1 (and Tables 2-3) on a
set of takes. See ``table1``, ``scores``, ``metric_results`` and ``to_json()``.
)doc")
      .def_property_readonly(
          "movements",
          [](const PyEvaluation& e) {
            py::list out;
            for (const Movement& movement : e.result->movements) {
              py::dict d;
              d["name"] = movement.name;
              d["takes"] = movement.takes;
              out.append(d);
            }
            return out;
          },
          "The movements evaluated: [{'name': str, 'takes': [path, path, path]}, ...].")
      .def_property_readonly("warnings", [](const PyEvaluation& e) { return e.result->warnings; },
                             "Takes left out and other warnings, as the command line prints them.")
      .def_property_readonly("joint_names", [](const PyEvaluation& e) { return e.result->joint_names; },
                             "The joints measured.")
      .def_property_readonly("metrics", [](const PyEvaluation& e) {
            std::vector<std::string> out;
            for (const MetricResult& r : e.result->metrics) out.push_back(r.metric.name());
            return out;
          }, "The metrics evaluated, in Table 1 order.")
      .def_property_readonly(
          "metric_results",
          [](const PyEvaluation& e) {
            py::list out;
            for (const MetricResult& r : e.result->metrics) out.append(metric_result(r));
            return out;
          },
          "Per metric: {'metric', 'alignment': {'overlap': {'value', 'low', 'high'}, 'map': {...},\n"
          "'mean_first', 'mean_second', 'expected_direction'}, 'similarity': {...}, 'normality': {set: {...}}}.\n"
          "low and high bound the 95% bootstrap interval (NaN with bootstrap=0).")
      .def_property_readonly("bootstrap", [](const PyEvaluation& e) { return e.result->bootstrap; },
                             "Bootstrap replicates drawn.")
      .def_property_readonly("seed", [](const PyEvaluation& e) { return e.result->seed; }, "Bootstrap seed.")
      .def_property_readonly("utw", [](const PyEvaluation& e) { return std::string(utw_mode_name(e.result->utw)); },
                             "Resampling mode of unequal-length pairs.")
      .def_property_readonly("seconds", [](const PyEvaluation& e) { return e.result->seconds; },
                             "Wall time of the run.")
      .def("__repr__", [](const PyEvaluation& e) {
        return "<motionsim.Evaluation: " + std::to_string(e.result->movements.size()) + " movements, " +
               std::to_string(e.result->metrics.size()) + " metrics>";
      });

  module.def("evaluate", &evaluate, py::arg("paths"), py::arg("metrics") = py::none(), py::arg("group") = py::none(),
        py::arg("utw") = "slerp", py::arg("joints") = py::none(), py::arg("joint_map") = py::none(),
        py::arg("band") = py::none(), py::arg("bootstrap") = 1000, py::arg("seed") = 1, py::arg("threads") = 0,
        py::arg("timing") = true, R"doc(
The paper's evaluation (Table 1, Tables 2-3) on takes recorded three per
movement, as ``motionsim evaluate`` does: DTW-aligned clips, the Aligned,
Non-aligned, Similar and Dissimilar pair sets, every metric on every pair,
the overlap (Mann-Whitney) and MAP tests with bootstrap intervals.

Parameters
----------
paths : path or sequence of paths
    BVH/FBX files and folders of them (folders: not recursive).
metrics : str, sequence of str or None
    None: all 19.
group : str or None
    Regex on the file name (no extension) giving the movement (first
    capture group, or the whole match); None: the name without its trailing
    take number.
utw : {"slerp", "euler"}
    Resampling of unequal-length pairs.
joints, joint_map
    As for compare and load; one map for every take.
band : float or None
    Sakoe-Chiba band of the DTW alignments.
bootstrap : int
    Resamples of movements for the 95% intervals (0: none).
seed : int
threads : int
    Worker threads (0: all cores). Results do not depend on it.
timing : bool
    Measure the per-frame time of each metric (Tables 2-3).

Returns
-------
Evaluation
    ``.table1`` (rows with the intervals), ``.scores`` (one record per
    pair, metric and set: ``pandas.DataFrame(e.scores)``), ``.metric_results``,
    ``.timing``, ``.to_json()`` (the command line's --json output).

Notes
-----
Releases the GIL. Loads FBX takes in a child process: start it while no
other thread of this process is busy in native code.
)doc");
}

}  // namespace motionsim::python

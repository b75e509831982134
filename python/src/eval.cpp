// eval: the paper's evaluation on takes (motionsim/eval/evaluation.h, takes.h).

#include <tbb/global_control.h>

#include "bindings.h"
#include "eval_result.h"
#include "motionsim/eval/claims.h"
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
py::dict metric_result(const EvaluationResult& run, const MetricResult& m) {
  py::dict out;
  out["utw"] = std::string(utw_mode_name(run.utw));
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

py::dict difference(const PairedDifference& d) {
  py::dict out;
  out["value"] = d.value;
  out["low"] = d.ci.low;
  out["high"] = d.ci.high;
  out["verdict"] = std::string(verdict_name(d.verdict));
  return out;
}

py::dict claim_result(const EvaluationResult& run, const ClaimResult& c) {
  py::dict out;
  out["utw"] = std::string(utw_mode_name(run.utw));
  out["key"] = c.claim.key;
  out["statement"] = c.claim.statement;
  out["task"] = std::string(comparison_name(c.claim.task));
  out["verdict"] = std::string(verdict_name(c.verdict));
  out["holds"] = c.holds;
  out["not_separated"] = c.not_separated;
  out["reversed"] = c.reversed;
  py::list comparisons;
  for (const ComparisonTest& t : c.comparisons) {
    py::dict d;
    d["a"] = t.comparison.a.key;
    d["b"] = t.comparison.b.key;
    d["verdict"] = std::string(verdict_name(t.verdict));
    d["overlap"] = difference(t.overlap);
    d["map"] = difference(t.map);
    comparisons.append(d);
  }
  out["comparisons"] = comparisons;
  return out;
}

std::shared_ptr<PyEvaluation> evaluate(py::object paths, py::object metrics, std::optional<std::string> group,
                                       const std::string& utw, py::object joints, py::object joint_map,
                                       std::optional<double> band, int bootstrap, std::uint64_t seed, int threads,
                                       bool timing, std::optional<std::string> take) {
  EvaluationOptions options;
  if (!metrics.is_none()) options.metrics = select_metrics(to_strings(metrics, "metrics"));
  std::vector<UtwMode> modes;
  if (utw == "both") {
    modes = {UtwMode::kSlerp, UtwMode::kEuler};
  } else {
    const std::optional<UtwMode> mode = parse_utw_mode(utw);
    if (!mode) throw_usage("unknown utw mode '" + utw + "' (expected slerp, euler or both)");
    modes = {*mode};
  }
  options.utw = modes.front();
  options.joints = to_joint_selection(joints);
  options.joint_overrides = to_joint_map(joint_map);
  options.dtw.band = band;
  options.bootstrap = bootstrap;
  options.seed = seed;
  options.measure_timing = timing;
  options.take = take.value_or("");
  if (threads < 0) throw_usage("threads must be 0 (all cores) or more");
  auto out = std::make_shared<PyEvaluation>();
  out->inputs = to_paths(paths);
  {
    py::gil_scoped_release release;
    std::optional<tbb::global_control> limit;
    if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const TakeGrouping grouping = group_takes(collect_take_files(out->inputs), group);
    out->runs = std::make_shared<const std::vector<EvaluationResult>>(evaluate_takes_each_utw(grouping, options, modes));
  }
  out->options = std::move(options);
  return out;
}

}  // namespace

void bind_eval(py::module_& module) {
  py::class_<PyEvaluation, std::shared_ptr<PyEvaluation>>(module, "Evaluation", R"doc(
The result of motionsim.evaluate: the paper's Table 1 (and Tables 2-3, and its
claims tested) on a set of takes, for one UTW mode or each of two
(utw="both"; records then carry their mode in 'utw'). See ``table1``,
``scores``, ``metric_results``, ``claims`` and ``to_json()``.
)doc")
      .def_property_readonly(
          "movements",
          [](const PyEvaluation& e) {
            py::list out;
            for (const Movement& movement : e.first().movements) {
              py::dict d;
              d["name"] = movement.name;
              d["takes"] = movement.takes;
              out.append(d);
            }
            return out;
          },
          "The movements evaluated: [{'name': str, 'takes': [path, path, path]}, ...].")
      .def_property_readonly("warnings", [](const PyEvaluation& e) { return e.first().warnings; },
                             "Takes left out and other warnings, as the command line prints them.")
      .def_property_readonly("joint_names", [](const PyEvaluation& e) { return e.first().joint_names; },
                             "The joints measured.")
      .def_property_readonly(
          "metrics",
          [](const PyEvaluation& e) {
            std::vector<std::string> out;
            for (const MetricResult& r : e.first().metrics) out.push_back(r.metric.name());
            return out;
          },
          "The metrics evaluated, in Table 1 order.")
      .def_property_readonly(
          "metric_results",
          [](const PyEvaluation& e) {
            py::list out;
            for (const EvaluationResult& run : *e.runs) {
              for (const MetricResult& r : run.metrics) out.append(metric_result(run, r));
            }
            return out;
          },
          "Per UTW mode and metric: {'utw', 'metric', 'alignment': {'overlap': {'value', 'low', 'high'},\n"
          "'map': {...}, 'mean_first', 'mean_second', 'expected_direction'}, 'similarity': {...},\n"
          "'normality': {set: {'shapiro_wilk' | 'skew' | 'kurtosis': {'valid', 'statistic', 'p_value'}}}}.\n"
          "low and high bound the 95% bootstrap interval (NaN with bootstrap=0).")
      .def_property_readonly(
          "claims",
          [](const PyEvaluation& e) {
            py::list out;
            for (const EvaluationResult& run : *e.runs) {
              for (const ClaimResult& c : test_claims(run)) out.append(claim_result(run, c));
            }
            return out;
          },
          "The paper's conclusions tested by a paired bootstrap over movements (eval/claims.h), per UTW\n"
          "mode and claim: {'utw', 'key', 'statement', 'task', 'verdict' ('holds', 'not separated',\n"
          "'reversed', 'untested'), 'holds', 'not_separated', 'reversed' (comparison counts),\n"
          "'comparisons': [{'a', 'b', 'verdict', 'overlap': {'value', 'low', 'high', 'verdict'}, 'map': {...}}]}.")
      .def_property_readonly("bootstrap", [](const PyEvaluation& e) { return e.first().bootstrap; },
                             "Bootstrap replicates drawn.")
      .def_property_readonly("seed", [](const PyEvaluation& e) { return e.first().seed; }, "Bootstrap seed.")
      .def_property_readonly(
          "utw_modes",
          [](const PyEvaluation& e) {
            std::vector<std::string> out;
            for (const EvaluationResult& run : *e.runs) out.emplace_back(utw_mode_name(run.utw));
            return out;
          },
          "The resampling modes of unequal-length pairs evaluated, one run each: ['slerp'], ['euler'] or\n"
          "['slerp', 'euler'] (utw='both').")
      .def_property_readonly("seconds", [](const PyEvaluation& e) { return e.first().seconds; },
                             "Wall time of the run.")
      .def("__repr__", [](const PyEvaluation& e) {
        return "<motionsim.Evaluation: " + std::to_string(e.first().movements.size()) + " movements, " +
               std::to_string(e.first().metrics.size()) + " metrics, " + std::to_string(e.runs->size()) +
               " UTW mode(s)>";
      });

  module.def("evaluate", &evaluate, py::arg("paths"), py::arg("metrics") = py::none(), py::arg("group") = py::none(),
        py::arg("utw") = "slerp", py::arg("joints") = py::none(), py::arg("joint_map") = py::none(),
        py::arg("band") = py::none(), py::arg("bootstrap") = 1000, py::arg("seed") = 1, py::arg("threads") = 0,
        py::arg("timing") = true, py::arg("take") = py::none(), R"doc(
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
utw : {"slerp", "euler", "both"}
    Resampling of unequal-length pairs; "both" evaluates each (the takes are
    loaded and aligned once), as ``motionsim evaluate --utw both``.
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
take : str or None
    The FBX take to load from every file; None: each file's first.

Returns
-------
Evaluation
    ``.table1`` (rows with the intervals), ``.scores`` (one record per
    pair, metric and set: ``pandas.DataFrame(e.scores)``), ``.metric_results``,
    ``.claims``, ``.timing``, ``.to_json()`` (the command line's --json
    output), ``.markdown()`` (its text output), ``.write_report(dir)``.

Notes
-----
Releases the GIL.
)doc");
}

}  // namespace motionsim::python

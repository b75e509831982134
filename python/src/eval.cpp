// eval: the paper's evaluation on takes (motionsim/eval/evaluation.h, takes.h).

#include <chrono>
#include <cmath>

#include "bindings.h"
#include "eval_result.h"
#include "motionsim/core/thread_limit.h"
#include "motionsim/eval/claims.h"
#include "motionsim/eval/duplicates.h"
#include "motionsim/eval/evaluate_request.h"
#include "motionsim/eval/evaluation_steps.h"
#include "motionsim/eval/takes.h"
#include "motionsim/metrics/compare.h"
#include "motionsim/report/html_report.h"
#include "motionsim/report/table1.h"
#include "motionsim/report/viewer_pages.h"

namespace motionsim::python {
namespace {

py::list warnings_to_python(const std::vector<EvaluationWarning>& warnings) {
  py::list out;
  for (const EvaluationWarning& w : warnings)
    out.append(py::make_tuple(w.kind, w.singular, w.plural, w.names));
  return out;
}

std::vector<EvaluationWarning> warnings_from_python(py::handle list) {
  std::vector<EvaluationWarning> out;
  for (py::handle item : list) {
    const auto t =
        item.cast<std::tuple<std::string, std::string, std::string, std::vector<std::string>>>();
    out.push_back({std::get<0>(t), std::get<2>(t), std::get<1>(t), std::get<3>(t)});
  }
  return out;
}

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

// The request's options from Python's arguments (utw: "slerp", "euler" or
// "both"). Checks are the request's (EvaluateRequest::validate).
EvaluateRequest to_request(py::object metrics, const std::string& utw, py::object joints,
                           py::object joint_map, std::optional<double> band, int bootstrap,
                           std::uint64_t seed, bool timing) {
  EvaluateRequest request;
  EvaluationOptions& options = request.options;
  if (!metrics.is_none()) options.metrics = parse_metrics(to_strings(metrics, "metrics"));
  set_utw_modes(request, utw);
  options.joints = to_joint_selection(joints);
  options.joint_overrides = to_joint_map(joint_map);
  options.dtw.band = band;
  options.bootstrap = bootstrap;
  options.seed = seed;
  options.measure_timing = timing;
  return request;
}

void fill_selection(TakeSelection& selection, std::optional<std::string> group,
                    std::optional<std::string> labels, const std::string& label_column,
                    bool ignore_unlabelled, int max_takes) {
  selection.group = std::move(group);
  selection.labels = labels.value_or("");
  selection.label_column = label_column;
  selection.ignore_unlabelled = ignore_unlabelled;
  selection.max_takes = max_takes;
}

std::shared_ptr<PyEvaluation> evaluate(
    py::object paths, py::object metrics, std::optional<std::string> group, const std::string& utw,
    py::object joints, py::object joint_map, std::optional<double> band, int bootstrap,
    std::uint64_t seed, int threads, bool timing, std::optional<std::string> take,
    py::object labels, const std::string& label_column, bool ignore_unlabelled, int max_takes) {
  EvaluateRequest request =
      to_request(metrics, utw, joints, joint_map, band, bootstrap, seed, timing);
  request.options.take = take.value_or("");
  request.takes.paths = to_paths(paths);
  fill_selection(request.takes, std::move(group),
                 labels.is_none() ? std::nullopt : std::optional<std::string>(to_path(labels)),
                 label_column, ignore_unlabelled, max_takes);
  check_request(request);
  const ThreadLimit limit(threads);
  auto out = std::make_shared<PyEvaluation>();
  out->inputs = request.takes.paths;
  {
    py::gil_scoped_release release;
    out->runs = std::make_shared<const std::vector<EvaluationResult>>(run_evaluation(request));
  }
  out->options = std::move(request.options);
  return out;
}

// ---- The evaluation in steps (motionsim/eval/evaluation_steps.h), private:
// motionsim.distributed runs them on the workers of a cluster.

// The options and plan of one evaluation, under one or more UTW modes.
struct PyEvaluationSetup {
  EvaluationOptions options;
  std::vector<UtwMode> modes;
  EvaluationPlan plan;
};

// A TakeGrouping as plain Python data (picklable, sent to the workers):
// {"movements": [(name, [take...], [(file, reason)...])], "skipped_movements":
// [...], "warnings": [(kind, singular, plural, [name...])]}.
py::dict grouping_to_python(const TakeGrouping& grouping) {
  const auto movements = [](const std::vector<Movement>& list) {
    py::list out;
    for (const Movement& m : list) {
      py::list skipped;
      for (const SkippedTake& t : m.skipped) skipped.append(py::make_tuple(t.file, t.reason));
      out.append(py::make_tuple(m.name, m.takes, skipped));
    }
    return out;
  };
  py::dict out;
  out["movements"] = movements(grouping.movements);
  out["skipped_movements"] = movements(grouping.skipped_movements);
  out["warnings"] = warnings_to_python(grouping.warnings);
  return out;
}

TakeGrouping grouping_from_python(py::dict data) {
  const auto movements = [](py::handle list) {
    std::vector<Movement> out;
    for (py::handle item : list) {
      const py::tuple movement(py::reinterpret_borrow<py::object>(item));
      if (movement.size() != 3)
        throw py::type_error("movements must be (name, [take...], [(file, reason)...]) tuples");
      Movement m{movement[0].cast<std::string>(), to_paths(movement[1]), {}};
      for (py::handle skipped : movement[2]) {
        const auto pair = skipped.cast<std::pair<std::string, std::string>>();
        m.skipped.push_back({pair.first, pair.second});
      }
      out.push_back(std::move(m));
    }
    return out;
  };
  TakeGrouping grouping;
  grouping.movements = movements(data["movements"]);
  grouping.skipped_movements = movements(data["skipped_movements"]);
  grouping.warnings = warnings_from_python(data["warnings"]);
  return grouping;
}

std::shared_ptr<PyEvaluationSetup> make_setup(py::dict grouping, py::object metrics,
                                              const std::string& utw, py::object joints,
                                              py::object joint_map, std::optional<double> band,
                                              int bootstrap, std::uint64_t seed, bool timing) {
  auto setup = std::make_shared<PyEvaluationSetup>();
  EvaluateRequest request =
      to_request(metrics, utw, joints, joint_map, band, bootstrap, seed, timing);
  request.takes.paths = {
      "(grouped)"};  // the takes come grouped; the rest of the request is checked
  check_request(request);
  setup->options = std::move(request.options);
  setup->modes = std::move(request.utw_modes);
  setup->plan = plan_evaluation(grouping_from_python(grouping), setup->options);
  return setup;
}

std::vector<int> to_pair_list(py::handle pairs, std::size_t pair_count) {
  const auto array = to_int_array(pairs, "pairs", {}, ErrorKind::kInvalidArgument);
  if (array.ndim() != 1)
    throw_invalid_argument("pairs must be 1-D, got shape " + shape_string(array));
  std::vector<int> out(array.data(), array.data() + array.size());
  for (int p : out) {
    if (p < 0 || static_cast<std::size_t>(p) >= pair_count)
      throw_invalid_argument("pair " + std::to_string(p) + " out of range");
  }
  return out;
}

// take number -> Motion, from a dict; the shared_ptrs keep them alive
// without the GIL.
std::vector<std::shared_ptr<const Motion>> to_takes(const PyEvaluationSetup& setup,
                                                    py::dict takes) {
  std::vector<std::shared_ptr<const Motion>> out(static_cast<std::size_t>(setup.plan.take_count()));
  for (auto [key, value] : takes) {
    const int take = key.cast<int>();
    if (take < 0 || take >= setup.plan.take_count())
      throw_invalid_argument("take " + std::to_string(take) + " out of range");
    out[take] = value.cast<const PyMotion&>().motion;
  }
  return out;
}

TakeSource take_source(const std::vector<std::shared_ptr<const Motion>>& takes) {
  return [&takes](int take) -> const Motion& {
    if (!takes[take]) throw_invalid_argument("take " + std::to_string(take) + " was not given");
    return *takes[take];
  };
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Scores of a batch under every mode: {"modes": [{"raw": (metrics, n),
// "per_joint": [None | (n, joints)] per metric}], "align_seconds", "score_seconds"}.
py::dict score_batch(const PyEvaluationSetup& setup, py::dict takes, py::object pairs,
                     int threads) {
  const std::vector<int> batch = to_pair_list(pairs, setup.plan.sets.pairs.size());
  const auto held = to_takes(setup, takes);
  const ThreadLimit limit(threads);
  std::vector<PairScores> scores;
  double align_seconds = 0.0, score_seconds = 0.0;
  {
    py::gil_scoped_release release;
    // The takes as evaluate_takes scores them (measured_take).
    std::vector<std::shared_ptr<const Motion>> measured(held.size());
    for (std::size_t t = 0; t < held.size(); ++t) {
      if (!held[t]) continue;
      std::optional<Motion> cut =
          measured_take(*held[t], setup.options, setup.plan.take_path(static_cast<int>(t)));
      measured[t] = cut ? std::make_shared<const Motion>(std::move(*cut)) : held[t];
    }
    EvaluationClips clips(setup.plan, setup.options, take_source(measured));
    auto start = std::chrono::steady_clock::now();
    clips.align(clips.aligned_clips_of(batch));
    align_seconds = seconds_since(start);
    start = std::chrono::steady_clock::now();
    for (UtwMode mode : setup.modes)
      scores.push_back(score_evaluation_pairs(setup.plan, setup.options, mode, batch, clips));
    score_seconds = seconds_since(start);
  }
  py::list modes;
  for (const PairScores& s : scores) {
    const auto metrics = static_cast<py::ssize_t>(s.raw.size());
    const auto n = static_cast<py::ssize_t>(batch.size());
    py::array_t<double> raw({metrics, n});
    for (py::ssize_t k = 0; k < metrics; ++k)
      std::copy(s.raw[k].begin(), s.raw[k].end(), raw.mutable_data(k, 0));
    py::list per_joint;
    for (py::ssize_t k = 0; k < metrics; ++k) {
      if (s.per_joint[k].empty()) {
        per_joint.append(py::none());
        continue;
      }
      const auto joints = static_cast<py::ssize_t>(s.per_joint[k].front().size());
      py::array_t<double> values({n, joints});
      for (py::ssize_t i = 0; i < n; ++i) {
        if (static_cast<py::ssize_t>(s.per_joint[k][i].size()) != joints)
          throw_invalid_argument("per-joint sizes differ");
        std::copy(s.per_joint[k][i].begin(), s.per_joint[k][i].end(), values.mutable_data(i, 0));
      }
      per_joint.append(values);
    }
    py::dict d;
    d["raw"] = raw;
    d["per_joint"] = per_joint;
    modes.append(d);
  }
  py::dict out;
  out["modes"] = modes;
  out["align_seconds"] = align_seconds;
  out["score_seconds"] = score_seconds;
  return out;
}

// Tables 2-3 under one mode: {"metrics": [(name, mean_us, min_us)], "frames", "seconds"}.
py::dict time_batch(const PyEvaluationSetup& setup, py::dict takes, const std::string& mode) {
  const std::optional<UtwMode> utw = parse_utw_mode(mode);
  if (!utw) throw_invalid_argument("unknown utw mode '" + mode + "'");
  const auto held = to_takes(setup, takes);
  EvaluationResult result;
  result.utw = *utw;
  {
    py::gil_scoped_release release;
    time_evaluation_metrics(result, setup.plan, setup.options, take_source(held));
  }
  py::list metrics;
  for (const MetricTiming& t : result.timing) {
    metrics.append(py::make_tuple(t.metric.name(), t.mean_us_per_frame, t.min_us_per_frame));
  }
  py::dict out;
  out["metrics"] = metrics;
  out["frames"] = result.timing_frames;
  out["seconds"] = result.stage_seconds.empty() ? 0.0 : result.stage_seconds.front().second;
  return out;
}

std::shared_ptr<PyEvaluation> finish(const PyEvaluationSetup& setup, const std::string& mode,
                                     py::object raw, py::list per_joint,
                                     std::vector<std::string> joint_names, py::object warnings,
                                     std::vector<std::pair<std::string, double>> stage_seconds,
                                     double seconds, py::object timing, py::object inputs) {
  const std::optional<UtwMode> utw = parse_utw_mode(mode);
  if (!utw) throw_invalid_argument("unknown utw mode '" + mode + "'");
  const std::size_t pair_count = setup.plan.sets.pairs.size();
  const std::size_t metric_count = setup.plan.metrics.size();
  const auto raw_array = to_float_array(raw, "raw", {}, ErrorKind::kInvalidArgument);
  if (raw_array.ndim() != 2 || static_cast<std::size_t>(raw_array.shape(0)) != metric_count ||
      static_cast<std::size_t>(raw_array.shape(1)) != pair_count) {
    throw_invalid_argument("raw must have shape (" + std::to_string(metric_count) + ", " +
                           std::to_string(pair_count) + "), got " + shape_string(raw_array));
  }
  if (per_joint.size() != metric_count)
    throw_invalid_argument("per_joint needs one entry per metric");
  PairScores scores;
  scores.raw.resize(metric_count);
  scores.per_joint.resize(metric_count);
  for (std::size_t k = 0; k < metric_count; ++k) {
    scores.raw[k].assign(raw_array.data(k, 0), raw_array.data(k, 0) + pair_count);
    if (per_joint[k].is_none()) continue;
    const auto values = to_float_array(per_joint[k], "per_joint", {}, ErrorKind::kInvalidArgument);
    if (values.ndim() != 2 || static_cast<std::size_t>(values.shape(0)) != pair_count) {
      throw_invalid_argument("per_joint entries must have shape (pairs, joints), got " +
                             shape_string(values));
    }
    const auto joints = static_cast<std::size_t>(values.shape(1));
    scores.per_joint[k].resize(pair_count);
    for (std::size_t p = 0; p < pair_count; ++p)
      scores.per_joint[k][p].assign(values.data(p, 0), values.data(p, 0) + joints);
  }
  std::vector<MetricTiming> metric_timing;
  int timing_frames = 0;
  std::optional<double> timing_seconds;
  if (!timing.is_none()) {
    const py::dict t = timing.cast<py::dict>();
    for (py::handle item : t["metrics"]) {
      const py::tuple row = py::reinterpret_borrow<py::tuple>(item);
      const std::optional<Metric> metric = Metric::parse(row[0].cast<std::string>());
      if (!metric) throw_invalid_argument("timing: unknown metric");
      metric_timing.push_back({*metric, row[1].cast<double>(), row[2].cast<double>()});
    }
    timing_frames = t["frames"].cast<int>();
    timing_seconds = t["seconds"].cast<double>();
  }
  std::vector<EvaluationWarning> warning_details = warnings_from_python(warnings);
  auto out = std::make_shared<PyEvaluation>();
  out->inputs = to_paths(inputs);
  {
    py::gil_scoped_release release;
    EvaluationResult result =
        finish_evaluation(setup.plan, setup.options, *utw, scores, joint_names);
    result.warning_details = std::move(warning_details);
    result.warnings = warning_lines(result.warning_details);
    stage_seconds.insert(stage_seconds.end(), result.stage_seconds.begin(),
                         result.stage_seconds.end());
    if (timing_seconds) stage_seconds.emplace_back("timing metrics", *timing_seconds);
    result.stage_seconds = std::move(stage_seconds);
    result.timing = std::move(metric_timing);
    result.timing_frames = timing_frames;
    result.seconds = seconds;
    out->runs = std::make_shared<const std::vector<EvaluationResult>>(
        std::vector<EvaluationResult>{std::move(result)});
  }
  out->options = setup.options;
  out->options.utw = *utw;
  return out;
}

py::array pair_table(const PyEvaluationSetup& setup) {
  const auto& pairs = setup.plan.sets.pairs;
  py::array_t<int> out({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{4}});
  int* data = out.mutable_data();
  for (const ClipPair& pair : pairs) {
    *data++ = pair.a.triplet;
    *data++ = pair.a.clip;
    *data++ = pair.b.triplet;
    *data++ = pair.b.clip;
  }
  return make_readonly(out);
}

std::vector<EvaluationResult> to_runs(py::handle evaluations) {
  std::vector<EvaluationResult> runs;
  for (py::handle item : evaluations) {
    const PyEvaluation& e = item.cast<const PyEvaluation&>();
    runs.insert(runs.end(), e.runs->begin(), e.runs->end());
  }
  if (runs.empty()) throw_invalid_argument("no evaluation given");
  return runs;
}

// The report folder of `motionsim evaluate --report DIR`: viewer pages of
// the first run (their takes are loaded here), then the tables and pages.
std::vector<std::string> write_runs_report(const PyEvaluationSetup& setup, py::object evaluations,
                                           py::object dir, py::object inputs) {
  const std::vector<EvaluationResult> runs = to_runs(evaluations);
  const std::string path = to_path(dir);
  const std::vector<std::string> input_paths = to_paths(inputs);
  std::vector<std::string> files;
  py::gil_scoped_release release;
  const std::vector<ViewerPageLink> viewers =
      write_viewer_pages(runs.front(), setup.options, path, input_paths);
  write_report_dir(runs, path, input_paths, viewers);
  for (const ViewerPageLink& viewer : viewers) files.push_back(viewer.file);
  return files;
}

void bind_evaluation_steps(py::module_& module) {
  py::class_<PyEvaluationSetup, std::shared_ptr<PyEvaluationSetup>>(module, "_EvaluationSetup",
                                                                    R"doc(
The options and plan of one evaluation (motionsim/eval/evaluation_steps.h),
for running its steps apart: score batches of pairs anywhere, then finish.
Private: motionsim.distributed uses it.
)doc")
      .def(py::init(&make_setup), py::arg("grouping"), py::arg("metrics") = py::none(),
           py::arg("utw") = "slerp", py::arg("joints") = py::none(),
           py::arg("joint_map") = py::none(), py::arg("band") = py::none(),
           py::arg("bootstrap") = EvaluationOptions{}.bootstrap,
           py::arg("seed") = EvaluationOptions{}.seed, py::arg("timing") = true)
      .def_property_readonly("pair_count",
                             [](const PyEvaluationSetup& s) { return s.plan.sets.pairs.size(); })
      .def_property_readonly("take_count",
                             [](const PyEvaluationSetup& s) { return s.plan.take_count(); })
      .def_property_readonly("movement_names",
                             [](const PyEvaluationSetup& s) {
                               std::vector<std::string> out;
                               for (const Movement& m : s.plan.movements) out.push_back(m.name);
                               return out;
                             })
      .def_property_readonly("triplet_count",
                             [](const PyEvaluationSetup& s) { return s.plan.triplets.size(); })
      .def(
          "triplet_takes",
          [](const PyEvaluationSetup& s) {
            py::array_t<int> out(
                {static_cast<py::ssize_t>(s.plan.triplets.size()), py::ssize_t{4}});
            int* data = out.mutable_data();
            for (const TakeTriplet& t : s.plan.triplets) {
              *data++ = t.movement;
              for (int take : t.takes) *data++ = take;
            }
            return make_readonly(out);
          },
          "(triplets, 4) int array: movement, then the three take numbers.")
      .def_property_readonly("modes",
                             [](const PyEvaluationSetup& s) {
                               std::vector<std::string> out;
                               for (UtwMode mode : s.modes) out.emplace_back(utw_mode_name(mode));
                               return out;
                             })
      .def_property_readonly("metric_names",
                             [](const PyEvaluationSetup& s) {
                               std::vector<std::string> out;
                               for (const Metric& m : s.plan.metrics) out.push_back(m.name());
                               return out;
                             })
      .def_property_readonly(
          "timing_takes",
          [](const PyEvaluationSetup& s) { return timing_takes(s.plan, s.options); })
      .def("take_path",
           [](const PyEvaluationSetup& s, int take) {
             if (take < 0 || take >= s.plan.take_count())
               throw_invalid_argument("take out of range");
             return s.plan.take_path(take);
           })
      .def("pairs", &pair_table,
           "(pairs, 4) int array: triplet and clip of a, triplet and clip of b.")
      .def("takes_of",
           [](const PyEvaluationSetup& s, py::object pairs) {
             return takes_of_pairs(s.plan, to_pair_list(pairs, s.plan.sets.pairs.size()));
           })
      .def("check_take",
           [](const PyEvaluationSetup& s, const PyMotion& take, int number) {
             if (number < 0 || number >= s.plan.take_count())
               throw_invalid_argument("take out of range");
             return check_take(*take.motion, s.options, s.plan.take_path(number));
           })
      .def("duplicate_warnings",
           [](const PyEvaluationSetup& s, std::vector<std::pair<int, int>> pairs) {
             return warnings_to_python(duplicate_take_warnings(s.plan, pairs));
           })
      .def("score", &score_batch, py::arg("takes"), py::arg("pairs"), py::arg("threads") = 1)
      .def("time_metrics", &time_batch, py::arg("takes"), py::arg("mode"))
      .def("write_report", &write_runs_report, py::arg("evaluations"), py::arg("dir"),
           py::arg("inputs"))
      .def("finish", &finish, py::arg("mode"), py::arg("raw"), py::arg("per_joint"),
           py::arg("joint_names"), py::arg("warnings"), py::arg("stage_seconds"),
           py::arg("seconds"), py::arg("timing"), py::arg("inputs"));

  module.def(
      "_group_take_files",
      [](std::vector<std::string> files, std::optional<std::string> group,
         std::optional<std::string> labels, const std::string& label_column, bool ignore_unlabelled,
         int max_takes, std::uint64_t seed) {
        TakeSelection selection;
        selection.paths = files;
        fill_selection(selection, std::move(group), std::move(labels), label_column,
                       ignore_unlabelled, max_takes);
        throw_if_invalid(selection.validate());
        TakeGrouping grouping;
        {
          py::gil_scoped_release release;
          grouping = group_selected_files(selection, files, seed);
        }
        return grouping_to_python(grouping);
      },
      py::arg("files"), py::arg("group") = py::none(), py::arg("labels") = py::none(),
      py::arg("label_column") = TakeSelection{}.label_column, py::arg("ignore_unlabelled") = false,
      py::arg("max_takes") = 0, py::arg("seed") = EvaluationOptions{}.seed,
      "Files (sorted as evaluate sorts them) grouped into movements, as evaluate groups them: "
      "{'movements', 'skipped_movements', 'warnings'}.");
  module.def(
      "_collect_take_files",
      [](py::object paths) {
        const std::vector<std::string> inputs = to_paths(paths);
        py::gil_scoped_release release;
        return collect_take_files(inputs);
      },
      py::arg("paths"), "The motion files of files and folders, as evaluate collects them.");
  module.def(
      "_evaluate_defaults",
      [] {
        const EvaluateRequest request;
        py::dict out;
        out["bootstrap"] = request.options.bootstrap;
        out["seed"] = request.options.seed;
        out["utw"] = std::string(utw_mode_name(request.utw_modes.front()));
        out["label_column"] = request.takes.label_column;
        out["max_takes"] = request.takes.max_takes;
        return out;
      },
      "The evaluate request's defaults (motionsim/eval/evaluate_request.h), for front ends.");
  module.def(
      "_join_runs",
      [](py::object evaluations) {
        auto out = std::make_shared<PyEvaluation>();
        out->runs = std::make_shared<const std::vector<EvaluationResult>>(to_runs(evaluations));
        const PyEvaluation& first =
            py::reinterpret_borrow<py::sequence>(evaluations)[0].cast<const PyEvaluation&>();
        out->options = first.options;
        out->inputs = first.inputs;
        return out;
      },
      py::arg("evaluations"),
      "One Evaluation of the runs of several (utw='both': slerp, then euler).");
  module.def(
      "_runs_json", [](py::object evaluations) { return evaluation_json(to_runs(evaluations)); },
      py::arg("evaluations"), "evaluation_json of one or more runs (motionsim evaluate --json).");
  module.def(
      "_runs_markdown",
      [](py::object evaluations) { return evaluation_markdown(to_runs(evaluations)); },
      py::arg("evaluations"),
      "evaluation_markdown of one or more runs (motionsim evaluate's text).");
  module.def(
      "_motion_data_hash", [](const PyMotion& m) { return motion_data_hash(*m.motion); },
      py::arg("motion"));
  module.def(
      "_same_motion_data",
      [](const PyMotion& a, const PyMotion& b) { return same_motion_data(*a.motion, *b.motion); },
      py::arg("a"), py::arg("b"));
  module.def(
      "_equal_hash_pairs",
      [](std::vector<std::uint64_t> hashes) { return equal_hash_pairs(hashes); },
      py::arg("hashes"));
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
          "The movements evaluated: [{'name': str, 'takes': [path, ...]}, ...], takes in design "
          "order.")
      .def_property_readonly(
          "warnings", [](const PyEvaluation& e) { return e.first().warnings; },
          "Takes left out and other warnings, one line per kind, as the command line prints "
          "them (every name: to_json()['warning_details']).")
      .def_property_readonly(
          "joint_names", [](const PyEvaluation& e) { return e.first().joint_names; },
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
          "Per UTW mode and metric: {'utw', 'metric', 'alignment': {'overlap': {'value', 'low', "
          "'high'},\n"
          "'map': {...}, 'mean_first', 'mean_second', 'expected_direction'}, 'similarity': {...},\n"
          "'normality': {set: {'shapiro_wilk' | 'skew' | 'kurtosis': {'valid', 'statistic', "
          "'p_value'}}}}.\n"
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
          "The paper's conclusions tested by a paired bootstrap over movements (eval/claims.h), "
          "per UTW\n"
          "mode and claim: {'utw', 'key', 'statement', 'task', 'verdict' ('holds', 'not "
          "separated',\n"
          "'reversed', 'untested'), 'holds', 'not_separated', 'reversed' (comparison counts),\n"
          "'comparisons': [{'a', 'b', 'verdict', 'overlap': {'value', 'low', 'high', 'verdict'}, "
          "'map': {...}}]}.")
      .def_property_readonly(
          "bootstrap", [](const PyEvaluation& e) { return e.first().bootstrap; },
          "Bootstrap replicates drawn.")
      .def_property_readonly(
          "seed", [](const PyEvaluation& e) { return e.first().seed; }, "Bootstrap seed.")
      .def_property_readonly(
          "utw_modes",
          [](const PyEvaluation& e) {
            std::vector<std::string> out;
            for (const EvaluationResult& run : *e.runs) out.emplace_back(utw_mode_name(run.utw));
            return out;
          },
          "The resampling modes of unequal-length pairs evaluated, one run each: ['slerp'], "
          "['euler'] or\n"
          "['slerp', 'euler'] (utw='both').")
      .def_property_readonly(
          "seconds", [](const PyEvaluation& e) { return e.first().seconds; },
          "Wall time of the run.")
      .def("__repr__", [](const PyEvaluation& e) {
        return "<motionsim.Evaluation: " + std::to_string(e.first().movements.size()) +
               " movements, " + std::to_string(e.first().metrics.size()) + " metrics, " +
               std::to_string(e.runs->size()) + " UTW mode(s)>";
      });

  module.def("evaluate", &evaluate, py::arg("paths"), py::arg("metrics") = py::none(),
             py::arg("group") = py::none(), py::arg("utw") = "slerp",
             py::arg("joints") = py::none(), py::arg("joint_map") = py::none(),
             py::arg("band") = py::none(), py::arg("bootstrap") = EvaluationOptions{}.bootstrap,
             py::arg("seed") = EvaluationOptions{}.seed, py::arg("threads") = 0,
             py::arg("timing") = true, py::arg("take") = py::none(), py::arg("labels") = py::none(),
             py::arg("label_column") = TakeSelection{}.label_column,
             py::arg("ignore_unlabelled") = false, py::arg("max_takes") = 0, R"doc(
The paper's evaluation (Table 1, Tables 2-3) on a library of takes, three or
more per movement, as ``motionsim evaluate`` does: each movement's takes in
triplets (docs/evaluation.md, "Libraries"), DTW-aligned clips, the Aligned,
Non-aligned, Similar and Dissimilar pair sets, every metric on every pair,
the overlap (Mann-Whitney) and MAP tests with bootstrap intervals.

Parameters
----------
paths : path or sequence of paths
    BVH/FBX files and folders of them (folders: not recursive).
metrics : str, sequence of str or None
    None: all 19; otherwise in the order given, each once (as
    ``motionsim evaluate --metric``).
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
    Seed of the bootstrap and of the take design.
threads : int
    Worker threads (0: all cores). Results do not depend on it.
timing : bool
    Measure the per-frame time of each metric (Tables 2-3).
take : str or None
    The FBX take to load from every file; None: each file's first.
labels : path or None
    A CSV manifest (header row; a ``file`` column: a path relative to the
    manifest or a file name; a label column) giving each take's movement.
label_column : str
    The manifest's column naming the movement.
ignore_unlabelled : bool
    Manifest mismatches as warnings (unlisted inputs are left out).
max_takes : int
    Takes kept per movement, a seeded choice (0: every take).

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
  bind_evaluation_steps(module);
}

}  // namespace motionsim::python

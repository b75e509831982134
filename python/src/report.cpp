// report: Table 1, the per-pair scores, the timing tables and the report
// folder of an Evaluation (motionsim/report/table1.h, html_report.h).

#include "bindings.h"
#include "eval_result.h"
#include "motionsim/metrics/timing.h"
#include "motionsim/report/html_report.h"
#include "motionsim/report/table1.h"
#include "motionsim/report/viewer_pages.h"

namespace motionsim::python {
namespace {

py::list table1(const PyEvaluation& e) {
  py::list out;
  for (const EvaluationResult& run : *e.runs) {
    for (const Table1Row& row : table1_rows(run)) {
      py::dict d;
      d["utw"] = std::string(utw_mode_name(run.utw));
      d["label"] = row.label;
      d["key"] = row.key;
      d["is_mean"] = row.is_mean;
      for (Comparison c : {Comparison::kAlignment, Comparison::kSimilarity}) {
        const std::string prefix(comparison_name(c));
        const int i = static_cast<int>(c);
        d[py::str(prefix + "_overlap")] = row.overlap[i].value;
        d[py::str(prefix + "_overlap_low")] = row.overlap[i].ci.low;
        d[py::str(prefix + "_overlap_high")] = row.overlap[i].ci.high;
        d[py::str(prefix + "_map")] = row.map[i].value;
        d[py::str(prefix + "_map_low")] = row.map[i].ci.low;
        d[py::str(prefix + "_map_high")] = row.map[i].ci.high;
      }
      out.append(d);
    }
  }
  return out;
}

py::list scores(const PyEvaluation& e) {
  py::list out;
  for (const EvaluationResult& run : *e.runs) {
    std::vector<ScoreRecord> records;
    {
      py::gil_scoped_release release;
      records = score_records(run);
    }
    const std::string utw(utw_mode_name(run.utw));
    for (const ScoreRecord& r : records) {
      py::dict d;
      d["utw"] = utw;
      d["set"] = std::string(pair_set_name(r.set));
      d["a"] = r.a;
      d["b"] = r.b;
      d["metric"] = r.metric;
      d["score"] = r.score;
      d["raw_score"] = r.raw_score;
      out.append(d);
    }
  }
  return out;
}

py::list timing(const PyEvaluation& e) {
  py::list out;
  for (const MetricTiming& t : e.first().timing) {
    py::dict d;
    d["metric"] = t.metric.name();
    d["mean_us_per_frame"] = t.mean_us_per_frame;
    d["min_us_per_frame"] = t.min_us_per_frame;
    d["paper_us_per_frame"] = paper_us_per_frame(t.metric);
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_report(py::module_& module) {
  auto evaluation = py::reinterpret_borrow<py::class_<PyEvaluation, std::shared_ptr<PyEvaluation>>>(
      module.attr("Evaluation"));
  evaluation
      .def_property_readonly("table1", &table1, R"doc(
Table 1 as records, per UTW mode one per row in the paper's order (metrics,
the mean of each parameterisation and of each correlation method, the
distances): {'utw', 'label', 'key', 'is_mean', 'alignment_overlap', 'alignment_overlap_low',
'alignment_overlap_high', 'alignment_map', 'alignment_map_low',
'alignment_map_high', and the same for 'similarity_...'}. low/high bound
the 95% bootstrap interval (NaN with bootstrap=0). Overlap: lower is better;
MAP: higher is better. ``pandas.DataFrame(e.table1)`` accepts it.
)doc")
      .def_property_readonly("scores", &scores, R"doc(
Every score as the tests used it, one record per UTW mode, metric, pair set
and pair: {'utw', 'set': 'aligned' | 'non-aligned' | 'similar' | 'dissimilar', 'a', 'b'
(clip names), 'metric', 'score' (distances normalised per joint),
'raw_score'}. ``pandas.DataFrame(e.scores)`` accepts it; the command line's
scores.csv has the same rows.
)doc")
      .def_property_readonly(
          "timing", &timing,
          "Tables 2-3 (of the first UTW mode): per metric {'metric', 'mean_us_per_frame',\n"
          "'min_us_per_frame', 'paper_us_per_frame'} (empty when timing=False).")
      .def(
          "to_json", [](const PyEvaluation& e) { return evaluation_json(*e.runs); },
          "The whole result as JSON text: what ``motionsim evaluate --json`` prints.")
      .def(
          "markdown", [](const PyEvaluation& e) { return evaluation_markdown(*e.runs); },
          "Table 1, the claims and Tables 2-3 as Markdown: what ``motionsim evaluate`` prints.")
      .def(
          "html", [](const PyEvaluation& e) { return html_report(*e.runs); },
          "The self-contained HTML report page (without the viewer pages write_report adds).")
      .def(
          "write_report",
          [](const PyEvaluation& e, py::object dir) {
            const std::string path = to_path(dir);
            py::gil_scoped_release release;
            const std::vector<ViewerPageLink> viewers =
                write_viewer_pages(e.first(), e.options, path, e.inputs);
            write_report_dir(*e.runs, path, e.inputs, viewers);
          },
          py::arg("dir"), R"doc(
Write table1.md, table1.json, scores.csv (with utw="both": scores-slerp.csv
and scores-euler.csv), report.html and the viewer pages of the pairs worth
watching (viewers/) into ``dir`` (created if missing), each atomically, as
``motionsim evaluate --report``.
Raises UsageError when dir is one of the inputs, OutputError when it cannot
be written.
)doc");
}

}  // namespace motionsim::python

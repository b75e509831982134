// retrieval: the retrieval benchmark by label (motionsim/jobs/retrieval_job.h,
// `motionsim index evaluate`). motionsim.evaluate_index converts its
// arguments into the library's RetrievalRequest (whose defaults and checks
// these are) and returns the library's result with its document, table and
// report.

#include <cmath>

#include "bindings.h"
#include "motionsim/jobs/retrieval_job.h"

namespace motionsim::python {
namespace {

struct PyRetrieval {
  RetrievalResult result;
};

py::object interval_value(double v) {
  return std::isfinite(v) ? py::object(py::float_(v)) : py::none();
}

// One row per ranking and class, then the ranking over all queries (class
// None), with its intervals.
py::object retrieval_frame(const PyRetrieval& r) {
  const py::module_ pandas = import_pandas();
  py::list rows;
  for (const RankingRetrieval& ranking : r.result.rankings) {
    py::dict all;
    all["ranking"] = ranking.name;
    all["class"] = py::none();
    all["clips"] = r.result.labelled;
    all["queries"] = r.result.queries;
    all["precision"] = ranking.precision.value;
    all["precision_low"] = interval_value(ranking.precision.ci.low);
    all["precision_high"] = interval_value(ranking.precision.ci.high);
    all["recall"] = ranking.recall.value;
    all["recall_low"] = interval_value(ranking.recall.ci.low);
    all["recall_high"] = interval_value(ranking.recall.ci.high);
    all["map"] = ranking.map.value;
    all["map_low"] = interval_value(ranking.map.ci.low);
    all["map_high"] = interval_value(ranking.map.ci.high);
    rows.append(all);
    for (const ClassRetrieval& c : ranking.classes) {
      py::dict row;
      row["ranking"] = ranking.name;
      row["class"] = c.label;
      row["clips"] = c.clips;
      row["queries"] = c.queries;
      row["precision"] = c.precision;
      row["recall"] = c.recall;
      row["map"] = c.map;
      rows.append(row);
    }
  }
  const py::list columns = py::cast(std::vector<std::string>{
      "ranking", "class", "clips", "queries", "precision", "precision_low", "precision_high",
      "recall", "recall_low", "recall_high", "map", "map_low", "map_high"});
  return pandas.attr("DataFrame")(rows, py::arg("columns") = columns);
}

std::shared_ptr<PyRetrieval> evaluate_index(py::object index, py::object labels,
                                            const std::string& label_column, bool ignore_unlabelled,
                                            int k, std::optional<int> shortlist,
                                            std::optional<int> queries, std::uint64_t seed,
                                            std::optional<double> band, int bootstrap,
                                            int threads) {
  RetrievalRequest request;
  request.index = to_path(index);
  request.labels = to_path(labels);
  request.label_column = label_column;
  request.ignore_unlabelled = ignore_unlabelled;
  request.k = k;
  request.shortlist = shortlist;
  request.queries = queries;
  request.seed = seed;
  request.band = band;
  request.bootstrap = bootstrap;
  request.threads = threads;
  auto out = std::make_shared<PyRetrieval>();
  py::gil_scoped_release release;
  out->result = run_retrieval(request);
  return out;
}

}  // namespace

void bind_retrieval(py::module_& module) {
  const RetrievalRequest d;
  py::class_<PyRetrieval, std::shared_ptr<PyRetrieval>>(module, "Retrieval", R"doc(
The retrieval benchmark's result (``motionsim index evaluate``): for each
ranking (angular, position, rerank:<metric>) precision@k, recall@k and
MAP@k over all queries with bootstrap intervals, and per class.
)doc")
      .def(
          "to_dict", [](const PyRetrieval& r) { return json_value(retrieval_json(r.result)); },
          "The document of ``motionsim index evaluate --json``.")
      .def(
          "to_json",
          [](const PyRetrieval& r, int indent) { return retrieval_json(r.result, indent); },
          py::arg("indent") = 2, "The document as text.")
      .def(
          "to_text", [](const PyRetrieval& r) { return retrieval_text(r.result); },
          "The table ``motionsim index evaluate`` prints.")
      .def("__str__", [](const PyRetrieval& r) { return retrieval_text(r.result); })
      .def("to_frame", &retrieval_frame,
           "One row per ranking: over all queries (class None, with intervals), then per class "
           "(needs pandas).")
      .def(
          "write_report",
          [](const PyRetrieval& r, py::object dir) {
            const std::string path = to_path(dir);
            py::gil_scoped_release release;
            write_retrieval_report(r.result, path);
          },
          py::arg("dir"),
          "Writes retrieval.json, retrieval.txt and report.html into dir, as ``--report DIR``.")
      .def_property_readonly(
          "rankings",
          [](const PyRetrieval& r) {
            std::vector<std::string> names;
            for (const RankingRetrieval& ranking : r.result.rankings) names.push_back(ranking.name);
            return names;
          },
          "The rankings' names, in the document's order.")
      .def_property_readonly(
          "queries", [](const PyRetrieval& r) { return r.result.query_clips; },
          "The queries' clip names, in index order.")
      .def_property_readonly(
          "seconds", [](const PyRetrieval& r) { return r.result.seconds; }, "The whole run.")
      .def("__repr__", [](const PyRetrieval& r) {
        return "<Retrieval by '" + r.result.label_column + "' on " + r.result.index + ": " +
               std::to_string(r.result.queries) + " queries, " +
               std::to_string(r.result.rankings.size()) + " rankings>";
      });

  module.def("evaluate_index", &evaluate_index, py::arg("index"), py::arg("labels"),
             py::arg("label_column") = d.label_column,
             py::arg("ignore_unlabelled") = d.ignore_unlabelled, py::arg("k") = d.k,
             py::arg("shortlist") = d.shortlist, py::arg("queries") = d.queries,
             py::arg("seed") = d.seed, py::arg("band") = d.band, py::arg("bootstrap") = d.bootstrap,
             py::arg("threads") = d.threads,
             with_shortlist_default(R"doc(
The retrieval benchmark by label, as ``motionsim index evaluate INDEX
--labels LABELS`` runs it (docs/search.md, "Retrieval benchmark by label"):
every labelled clip (or a seeded, class-stratified sample of ``queries``)
as a query against the rest, ranked by the angular and the position
distance and by the angular shortlist reranked by each of the 15
correlation metrics.

Parameters
----------
index : path
    The library index (.msidx).
labels : path
    The manifest (CSV: file and label columns).
label_column : str
    The manifest column that names each clip's class.
ignore_unlabelled : bool
    Leave out the index clips the manifest does not list (otherwise an
    error naming them).
k : int
    List length of precision@k, recall@k and MAP@k.
shortlist : int or None
    Rerank shortlist (default {shortlist_default}), at least k.
queries : int or None
    A class-stratified sample of this many queries (default: every clip).
seed : int
    Seeds the sample and the bootstrap.
band : float or None
    Sakoe-Chiba band of every ranking's DTW.
bootstrap : int
    Resamples of the classes for the intervals; 0: none.
threads : int
    0: all cores; results do not depend on it.

Returns
-------
Retrieval
    ``.to_dict()`` (the ``--json`` document), ``.to_text()``,
    ``.to_frame()`` (pandas), ``.write_report(dir)``.

Raises
------
InvalidArgumentError
    A bad argument (every problem named, before any file is read).
NotFoundError, FormatError
    The index or the manifest is missing or cannot be read.

Notes
-----
Releases the GIL.
)doc")
                 .c_str());
}

}  // namespace motionsim::python

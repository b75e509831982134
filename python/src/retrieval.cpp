// retrieval: the retrieval benchmark by label (motionsim/jobs/retrieval_job.h,
// `motionsim index evaluate`). motionsim.evaluate_index converts its
// arguments into the library's RetrievalRequest (whose defaults and checks
// these are) and returns the library's result with its document, table and
// report.

#include <cmath>

#include "bindings.h"
#include "motionsim/jobs/retrieval_job.h"
#include "motionsim/jobs/search_job.h"
#include "motionsim/search/search.h"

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

// A planned retrieval run (the distributed index evaluate's client side).
struct PyRetrievalPlan {
  RetrievalPlan plan;
};

RetrievalRequest retrieval_request(py::object index, py::object labels,
                                   const std::string& label_column, bool ignore_unlabelled, int k,
                                   std::optional<int> shortlist, std::optional<int> queries,
                                   std::uint64_t seed, std::optional<double> band, int bootstrap,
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
  return request;
}

std::shared_ptr<PyRetrieval> evaluate_index(py::object index, py::object labels,
                                            const std::string& label_column, bool ignore_unlabelled,
                                            int k, std::optional<int> shortlist,
                                            std::optional<int> queries, std::uint64_t seed,
                                            std::optional<double> band, int bootstrap,
                                            int threads) {
  const RetrievalRequest request =
      retrieval_request(std::move(index), std::move(labels), label_column, ignore_unlabelled, k,
                        shortlist, queries, seed, band, bootstrap, threads);
  auto out = std::make_shared<PyRetrieval>();
  py::gil_scoped_release release;
  out->result = run_retrieval(request);
  return out;
}

std::shared_ptr<PyRetrievalPlan> plan_index_retrieval(
    py::object index, py::object labels, const std::string& label_column, bool ignore_unlabelled,
    int k, std::optional<int> shortlist, std::optional<int> queries, std::uint64_t seed,
    std::optional<double> band, int bootstrap) {
  const RetrievalRequest request =
      retrieval_request(std::move(index), std::move(labels), label_column, ignore_unlabelled, k,
                        shortlist, queries, seed, band, bootstrap, 0);
  auto out = std::make_shared<PyRetrievalPlan>();
  py::gil_scoped_release release;
  throw_if_invalid(request.validate());
  const SearchIndex opened(request.index);
  out->plan = plan_retrieval(request, opened);
  return out;
}

py::tuple work_state(const RetrievalWork& w) {
  return py::make_tuple(w.clips, w.clip_digest, w.k, w.shortlist, w.band, w.cutoff, w.metrics,
                        w.class_of_clip, w.class_size, w.queries);
}

RetrievalWork work_of_state(const py::tuple& t) {
  if (t.size() != 10) throw_invalid_argument("not a pickled retrieval work");
  RetrievalWork w;
  w.clips = t[0].cast<std::size_t>();
  w.clip_digest = t[1].cast<std::uint64_t>();
  w.k = t[2].cast<int>();
  w.shortlist = t[3].cast<int>();
  w.band = t[4].cast<std::optional<double>>();
  w.cutoff = t[5].cast<int>();
  w.metrics = t[6].cast<std::vector<std::string>>();
  w.class_of_clip = t[7].cast<std::vector<int>>();
  w.class_size = t[8].cast<std::vector<int>>();
  w.queries = t[9].cast<std::vector<int>>();
  return w;
}

}  // namespace

py::array_t<double> retrieval_scores_array(const std::vector<QueryRetrieval>& scores) {
  const py::ssize_t rankings = scores.empty() ? 0 : static_cast<py::ssize_t>(scores[0].size());
  py::array_t<double> out({static_cast<py::ssize_t>(scores.size()), rankings, py::ssize_t{4}});
  auto view = out.mutable_unchecked<3>();
  for (py::ssize_t q = 0; q < view.shape(0); ++q) {
    for (py::ssize_t r = 0; r < rankings; ++r) {
      const RetrievalScores& s =
          scores[static_cast<std::size_t>(q)].at(static_cast<std::size_t>(r));
      view(q, r, 0) = s.hits;
      view(q, r, 1) = s.precision;
      view(q, r, 2) = s.recall;
      view(q, r, 3) = s.average_precision;
    }
  }
  return out;
}

std::vector<QueryRetrieval> retrieval_scores_of(py::handle array) {
  const auto table = to_float_array(array, "scores", {}, ErrorKind::kInvalidArgument);
  if (table.size() == 0) return {};
  if (table.ndim() != 3 || table.shape(2) != 4)
    throw_invalid_argument("scores must have shape (queries, rankings, 4), got " +
                           shape_string(table));
  auto view = table.unchecked<3>();
  std::vector<QueryRetrieval> out(static_cast<std::size_t>(view.shape(0)));
  for (py::ssize_t q = 0; q < view.shape(0); ++q) {
    for (py::ssize_t r = 0; r < view.shape(1); ++r) {
      RetrievalScores s;
      s.hits = static_cast<int>(view(q, r, 0));
      s.precision = view(q, r, 1);
      s.recall = view(q, r, 2);
      s.average_precision = view(q, r, 3);
      out[static_cast<std::size_t>(q)].push_back(s);
    }
  }
  return out;
}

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
      .def_property_readonly(
          "warnings", [](const PyRetrieval& r) { return warning_lines(r.result.warnings); },
          "The run's warnings, grouped (a count and a few names), as the command line prints "
          "them.")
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

  // The same run in three steps (retrieval_job.h), for the distributed
  // index evaluate: the client plans and finishes, the workers score
  // ranges of the plan's queries (Index._retrieval_scores).
  py::class_<RetrievalWork>(module, "_RetrievalWork",
                            "What scoring a retrieval query needs besides the index (picklable).")
      .def_property_readonly("queries", [](const RetrievalWork& w) { return w.queries.size(); })
      .def(py::pickle(&work_state, &work_of_state));
  py::class_<PyRetrievalPlan, std::shared_ptr<PyRetrievalPlan>>(module, "_RetrievalPlan",
                                                                "A planned retrieval run.")
      .def_property_readonly("work", [](const PyRetrievalPlan& p) { return p.plan.work; })
      .def_property_readonly("query_clips",
                             [](const PyRetrievalPlan& p) { return p.plan.result.query_clips; });
  module.def(
      "_retrieval_plan", &plan_index_retrieval, py::arg("index"), py::arg("labels"),
      py::arg("label_column") = d.label_column, py::arg("ignore_unlabelled") = d.ignore_unlabelled,
      py::arg("k") = d.k, py::arg("shortlist") = d.shortlist, py::arg("queries") = d.queries,
      py::arg("seed") = d.seed, py::arg("band") = d.band, py::arg("bootstrap") = d.bootstrap,
      "evaluate_index's request checked, its manifest matched to the index's clips and its "
      "queries chosen (the errors evaluate_index raises); reads the index and the manifest.");
  module.def(
      "_retrieval_defaults",
      [d] {
        py::dict out;
        out["label_column"] = d.label_column;
        out["ignore_unlabelled"] = d.ignore_unlabelled;
        out["k"] = d.k;
        out["seed"] = d.seed;
        out["bootstrap"] = d.bootstrap;
        out["shortlist"] = shortlist_default_text();
        return out;
      },
      "The retrieval request's defaults (motionsim/jobs/retrieval_job.h), for front ends.");
  module.def(
      "_retrieval_finish",
      [](const PyRetrievalPlan& plan, py::object scores, double seconds) {
        const std::vector<QueryRetrieval> parsed = retrieval_scores_of(scores);
        auto out = std::make_shared<PyRetrieval>();
        out->result = finish_retrieval(plan.plan, parsed);
        out->result.seconds = seconds;
        return out;
      },
      py::arg("plan"), py::arg("scores"), py::arg("seconds"),
      "The Retrieval of a plan from every query's scores in plan order (an array (queries, "
      "rankings, 4), Index._retrieval_scores' rows stacked).");
}

}  // namespace motionsim::python

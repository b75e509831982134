// search: library indexes and search (motionsim/jobs/index_jobs.h and
// search_job.h). Public: motionsim.Index (an index opened once), search,
// build_index, add_to_index and index_info, whose documents are the
// library's own (`motionsim index build|add|info --json`, `motionsim search
// --json`). Private (a leading underscore): what motionsim.distributed runs
// on cluster workers and on its client: index a file, write an index in
// file order, check a search request, search a shard, merge shards and make
// a query's document. Every check, default and document is the library's.

#include <filesystem>

#include "bindings.h"
#include "motionsim/core/atomic_file.h"
#include "motionsim/core/thread_limit.h"
#include "motionsim/io/load.h"
#include "motionsim/jobs/index_jobs.h"
#include "motionsim/jobs/retrieval_job.h"
#include "motionsim/jobs/search_job.h"
#include "motionsim/search/index_writer.h"

namespace motionsim::python {
namespace {

const SearchRequest kSearchDefaults;

template <typename T>
py::array_t<T> array_of(const std::vector<T>& values) {
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

std::vector<double> doubles_of(py::handle value) {
  const auto array = to_float_array(value, "features", {}, ErrorKind::kInvalidArgument);
  return {array.data(), array.data() + array.size()};
}

// ---- Indexing a file: features and arrays as a plain dict (picklable).

py::dict indexed_dict(const IndexedFile& file) {
  py::dict out;
  if (file.failure) {
    // By exit code, as the distributed layer carries every failure.
    out["failure"] =
        py::make_tuple(file.failure->path, exit_code(file.failure->kind), file.failure->error);
    return out;
  }
  const ClipFeatures& f = *file.features;
  py::dict features;
  features["name"] = f.name;
  features["source_path"] = f.source_path;
  features["fps"] = f.fps;
  features["frame_count"] = f.frame_count;
  features["joint_labels"] = f.joint_labels;
  features["rig_joint_names"] = f.rig_joint_names;
  std::vector<int> orders;
  for (EulerOrder order : f.euler_orders) orders.push_back(static_cast<int>(order));
  features["euler_orders"] = orders;
  features["rotations"] = array_of(f.rotations);
  features["euler_deg"] = array_of(f.euler_deg);
  features["positions"] = array_of(f.positions);
  py::list arrays;
  for (const NamedArray& a : file.arrays)
    arrays.append(py::make_tuple(a.name, array_of(a.values), a.summary));
  out["features"] = features;
  out["arrays"] = arrays;
  return out;
}

// A kind that has `code` as its exit code (the distributed layer carries
// failures by exit code; only the code of a skipped file is reported).
ErrorKind kind_of_exit_code(int code) {
  switch (code) {
    case 1:
      return ErrorKind::kInvalidArgument;
    case 3:
      return ErrorKind::kIncompatible;
    case 4:
      return ErrorKind::kOutputNotWritable;
    default:
      return ErrorKind::kCorruptInput;
  }
}

IndexedFile indexed_from_dict(py::dict value) {
  IndexedFile file;
  if (value.contains("failure")) {
    const py::tuple failure = value["failure"].cast<py::tuple>();
    file.failure =
        SkippedFile{failure[0].cast<std::string>(), kind_of_exit_code(failure[1].cast<int>()),
                    failure[2].cast<std::string>()};
    return file;
  }
  const py::dict f = value["features"].cast<py::dict>();
  ClipFeatures features;
  features.name = f["name"].cast<std::string>();
  features.source_path = f["source_path"].cast<std::string>();
  features.fps = f["fps"].cast<double>();
  features.frame_count = f["frame_count"].cast<int>();
  features.joint_labels = f["joint_labels"].cast<std::vector<std::string>>();
  features.rig_joint_names = f["rig_joint_names"].cast<std::vector<std::string>>();
  for (int order : f["euler_orders"].cast<std::vector<int>>())
    features.euler_orders.push_back(static_cast<EulerOrder>(order));
  features.rotations = doubles_of(f["rotations"]);
  features.euler_deg = doubles_of(f["euler_deg"]);
  features.positions = doubles_of(f["positions"]);
  file.features = std::move(features);
  for (py::handle item : value["arrays"]) {
    const py::tuple a = py::reinterpret_borrow<py::tuple>(item);
    file.arrays.push_back({a[0].cast<std::string>(), doubles_of(a[1]), a[2].cast<bool>()});
  }
  return file;
}

py::dict index_motion_binding(const PyMotion& motion, const std::string& path, py::object joints,
                              py::object joint_map) {
  const JointSelection selection = to_joint_selection(joints);
  const JointMapOverrides map = to_joint_map(joint_map);
  IndexedFile file;
  {
    py::gil_scoped_release release;
    file = index_motion(*motion.motion, path, selection, map);
  }
  return indexed_dict(file);
}

// ---- Writing an index in file order (the distributed build's client).

struct PyIndexWriter {
  std::unique_ptr<IndexWriter> writer;
  IndexBuildReport report;
};

std::shared_ptr<PyIndexWriter> make_writer(const std::string& path, py::object joints,
                                           py::object joint_map, std::vector<std::string> inputs) {
  refuse_overwriting_inputs(path, inputs);
  IndexBuildOptions options;
  options.joints = to_joint_selection(joints);
  options.joint_map = to_joint_map(joint_map);
  auto out = std::make_shared<PyIndexWriter>();
  out->report.output = path;
  out->report.files = inputs.size();
  out->writer = std::make_unique<IndexWriter>(path, index_metadata(options));
  return out;
}

// ---- Search requests and results as Python passes them.

// A search request from keyword arguments (the names of SearchRequest's
// fields); an unknown name is refused.
SearchRequest search_request(const py::dict& options) {
  SearchRequest request;
  for (const auto& [key, value] : options) {
    const std::string name = py::str(key);
    if (name == "k") {
      request.k = value.cast<int>();
    } else if (name == "by") {
      request.by = value.cast<std::string>();
    } else if (name == "band") {
      request.band = value.cast<std::optional<double>>();
    } else if (name == "rerank") {
      request.rerank = value.cast<std::optional<std::string>>();
    } else if (name == "shortlist") {
      request.shortlist = value.cast<std::optional<int>>();
    } else if (name == "subsequence") {
      request.subsequence = value.cast<bool>();
    } else if (name == "exclude_self") {
      request.exclude_self = value.is_none() || value.cast<bool>();
    } else if (name == "threads") {
      request.threads = value.cast<int>();
    } else if (name == "brute_force") {
      request.brute_force = value.cast<bool>();
    } else {
      throw_invalid_argument("unknown search option '" + name + "'");
    }
  }
  return request;
}

py::dict result_dict(const SearchResult& result) {
  py::list matches;
  for (const SearchMatch& m : result.matches) {
    matches.append(
        py::make_tuple(m.clip, m.start_frame, m.end_frame, m.distance,
                       m.score ? py::object(py::float_(*m.score)) : py::object(py::none())));
  }
  py::dict stats;
  stats["candidates"] = result.stats.candidates;
  py::list pruned;
  for (const PrunedCount& p : result.stats.pruned) pruned.append(py::make_tuple(p.bound, p.count));
  stats["pruned"] = pruned;
  stats["dtw_computed"] = result.stats.dtw_computed;
  stats["skipped"] = result.stats.skipped;
  stats["cells"] = result.stats.cells;
  stats["cells_pruned"] = result.stats.cells_pruned;
  stats["seconds"] = result.stats.seconds;
  py::dict out;
  out["matches"] = matches;
  out["stats"] = stats;
  return out;
}

SearchResult result_from_dict(py::dict value) {
  SearchResult result;
  for (py::handle item : value["matches"]) {
    const py::tuple m = py::reinterpret_borrow<py::tuple>(item);
    SearchMatch match{m[0].cast<int>(), m[1].cast<int>(), m[2].cast<int>(), m[3].cast<double>(),
                      std::nullopt};
    if (!m[4].is_none()) match.score = m[4].cast<double>();
    result.matches.push_back(match);
  }
  const py::dict stats = value["stats"].cast<py::dict>();
  result.stats.candidates = stats["candidates"].cast<std::int64_t>();
  for (py::handle item : stats["pruned"]) {
    const py::tuple p = py::reinterpret_borrow<py::tuple>(item);
    result.stats.pruned.push_back({p[0].cast<std::string>(), p[1].cast<std::int64_t>()});
  }
  result.stats.dtw_computed = stats["dtw_computed"].cast<std::int64_t>();
  result.stats.skipped = stats["skipped"].cast<std::int64_t>();
  result.stats.cells = stats["cells"].cast<std::int64_t>();
  result.stats.cells_pruned = stats["cells_pruned"].cast<std::int64_t>();
  result.stats.seconds = stats["seconds"].cast<double>();
  return result;
}

// ---- motionsim.Index

struct PyIndex {
  std::shared_ptr<const SearchIndex> index;  // null once closed

  std::shared_ptr<const SearchIndex> open() const {
    if (!index) throw_invalid_argument("the index is closed");
    return index;
  }
};

struct PyQuery {
  SearchQuery query;
};

// One query's answer: a sequence of SearchHit with the report around it.
struct PySearchResults {
  SearchReport report;
};

// A clip of an index as Index.clips lists it.
struct IndexClip {
  std::string name;
  std::string path;
  int frames;
  double fps;
};

// The query of Index.search: a Motion, a path, or the name of a clip of the
// index (a str that names no file but a clip).
SearchQuery make_query(const SearchIndex& index, py::handle query) {
  if (py::isinstance<PyMotion>(query)) {
    const PyMotion& motion = query.cast<const PyMotion&>();
    const std::shared_ptr<const Motion> held = motion.motion;
    py::gil_scoped_release release;
    return index.query(*held, motion.source);
  }
  const bool text = py::isinstance<py::str>(query);
  const std::string path = to_path(query);
  py::gil_scoped_release release;
  std::error_code ec;
  if (text && !std::filesystem::exists(path, ec)) {
    for (const ClipView& clip : index.clips()) {
      if (clip.name == path) return index.query_clip(index.clip_named(path));
    }
  }
  return index.query_file(path);
}

std::shared_ptr<PySearchResults> index_search(const PyIndex& self, py::handle query,
                                              const SearchRequest& request) {
  const SearchOptions options = request.options();  // checked before any file is read
  const std::shared_ptr<const SearchIndex> index = self.open();
  const SearchQuery prepared = make_query(*index, query);
  auto out = std::make_shared<PySearchResults>();
  py::gil_scoped_release release;
  out->report = index->search(prepared, options, request.exclude_self);
  return out;
}

SearchRequest request_of(int k, const std::string& by, std::optional<double> band,
                         std::optional<std::string> rerank, std::optional<int> shortlist,
                         bool subsequence, std::optional<bool> exclude_self, int threads) {
  SearchRequest request;
  request.k = k;
  request.by = by;
  request.band = band;
  request.rerank = std::move(rerank);
  request.shortlist = shortlist;
  request.subsequence = subsequence;
  request.exclude_self = exclude_self.value_or(true);
  request.threads = threads;
  return request;
}

// A row of the library's document.
py::object hit_dict(const SearchHit& hit) { return json_value(search_hit_json(hit)); }

py::object to_frame(const PySearchResults& results) {
  const py::module_ pandas = import_pandas();
  py::list rows;
  for (const SearchHit& hit : results.report.results) rows.append(hit_dict(hit));
  // The document's keys (its JSON object sorts them), in the order of the table.
  const py::list columns =
      py::cast(std::vector<std::string>{"rank", "clip", "path", "distance", "score", "start_frame",
                                        "end_frame", "start_s", "end_s", "index_clip"});
  return pandas.attr("DataFrame")(rows, py::arg("columns") = columns);
}

// ---- The index jobs.

py::object build_index_binding(py::object paths, py::object out, py::object joints,
                               py::object joint_map, bool recursive, int threads) {
  IndexBuildRequest request;
  request.paths = to_paths(paths);
  request.output = to_path(out);
  request.joints = to_joint_selection(joints);
  request.joint_map = to_joint_map(joint_map);
  request.recursive = recursive;
  request.threads = threads;
  std::string document;
  {
    py::gil_scoped_release release;
    document = index_build_report_json(run_index_build(request));
  }
  return json_value(document);
}

py::object add_to_index_binding(py::object index, py::object paths, py::object out, bool recursive,
                                int threads) {
  IndexAddRequest request;
  request.library = to_path(index);
  request.paths = to_paths(paths);
  if (!out.is_none()) request.output = to_path(out);
  request.recursive = recursive;
  request.threads = threads;
  std::string document;
  {
    py::gil_scoped_release release;
    document = index_build_report_json(run_index_add(request));
  }
  return json_value(document);
}

py::object index_info_binding(py::object index, bool verify) {
  IndexInfoRequest request;
  request.index = to_path(index);
  request.verify = verify;
  std::string document;
  {
    py::gil_scoped_release release;
    document = index_info_json(run_index_info(request));
  }
  return json_value(document);
}

}  // namespace

void bind_search(py::module_& module) {
  const SearchRequest& d = kSearchDefaults;
  module.def("build_index", &build_index_binding, py::arg("paths"), py::arg("out"),
             py::arg("joints") = py::none(), py::arg("joint_map") = py::none(),
             py::arg("recursive") = false, py::arg("threads") = 0, R"doc(
Build a library index (.msidx, docs/index-format.md) of BVH/FBX files, as
``motionsim index build PATH... -o OUT`` does.

Parameters
----------
paths : path or sequence of paths
    Motion files and folders of them (``recursive`` for subfolders).
out : path
    The index to write (atomically; never one of the inputs).
joints, joint_map
    The joints stored, as for load and compare (default: the paper's 8).
threads : int
    0: all cores; results do not depend on it.

Returns
-------
dict
    The report ``motionsim index build --json`` prints: {'index', 'files',
    'clips', 'clips_added', 'clips_kept', 'skipped': [{'path', 'code',
    'error'}], 'duplicates', 'bytes', 'seconds'}. Files that cannot be
    indexed are skipped and listed (the command line then exits with 2).

Raises
------
InvalidInputError, IncompatibleError
    No file could be indexed (the first file's reason), nothing written.
UsageError
    No motion files given, or ``out`` is one of them.
OutputError
    ``out`` cannot be written.

Notes
-----
Releases the GIL.
)doc");
  module.def("add_to_index", &add_to_index_binding, py::arg("index"), py::arg("paths"),
             py::arg("out") = py::none(), py::arg("recursive") = false, py::arg("threads") = 0,
             R"doc(
Add clips to a library index, as ``motionsim index add INDEX PATH... [-o OUT]``:
the index's clips followed by those of ``paths``, indexed with the index's
joint selection and map. Files already in the index are left as indexed
(listed in 'duplicates').

Parameters
----------
index : path
    The library index; rewritten in place (a new file renamed over it) when
    ``out`` is None.
paths : path or sequence of paths
    Motion files and folders of them.
out : path or None
    Write the result here instead.
recursive, threads
    As for build_index.

Returns
-------
dict
    The report of build_index (``motionsim index add --json``).

Raises
------
InvalidInputError
    The index cannot be read or is corrupted, or no new file could be
    indexed (nothing is written).
IncompatibleError, UsageError, OutputError
    As for build_index.

Notes
-----
Releases the GIL.
)doc");
  module.def(
      "_search_defaults",
      [] {
        py::dict out;
        out["k"] = kSearchDefaults.k;
        out["by"] = kSearchDefaults.by;
        out["shortlist"] = shortlist_default_text();
        return out;
      },
      "The search request's defaults (motionsim/jobs/search_job.h, search.h), for front ends.");
  module.def("index_info", &index_info_binding, py::arg("index"), py::arg("verify") = false, R"doc(
What a library index holds, as ``motionsim index info INDEX --json``.

Parameters
----------
index : path
verify : bool
    Check every clip's checksum too (reads the whole file).

Returns
-------
dict
    {'index', 'format_version', 'created_by', 'created_at', 'bytes',
    'clip_count', 'frames', 'duration_s', 'joint_count', 'joints',
    'joint_selection', 'joint_map', 'take', 'rig_count',
    'summaries_version', 'arrays', 'clips': [{'name', 'path', 'frames',
    'fps', 'duration_s', 'has_euler', 'rig_joints'}]} (and 'verified').

Raises
------
InvalidInputError
    Not an index, truncated, or (verify) a clip's checksum differs.

Notes
-----
Releases the GIL.
)doc");

  py::class_<SearchHit>(module, "SearchHit",
                        "One search result, with the fields of ``motionsim search --json``.")
      .def_readonly("rank", &SearchHit::rank, "1-based rank")
      .def_readonly("clip", &SearchHit::clip, "the clip's name")
      .def_readonly("path", &SearchHit::path, "the clip's source path")
      .def_readonly("distance", &SearchHit::distance,
                    "the DTW distance to the query (clip mode: d of docs/search.md)")
      .def_readonly("score", &SearchHit::score, "the rerank metric's score, or None")
      .def_readonly("start_frame", &SearchHit::start_frame,
                    "first frame of the match in the clip (0 in clip mode)")
      .def_readonly("end_frame", &SearchHit::end_frame,
                    "last frame of the match in the clip, inclusive")
      .def_readonly("start_s", &SearchHit::start_s,
                    "start_frame in seconds (the clip's frame rate)")
      .def_readonly("end_s", &SearchHit::end_s, "end_frame in seconds (the clip's frame rate)")
      .def_readonly("index_clip", &SearchHit::index_clip, "the clip's position in the index")
      .def("to_dict", &hit_dict, "The result as a dict (a row of the JSON document).")
      .def("__repr__", [](const SearchHit& h) {
        return "SearchHit(rank=" + std::to_string(h.rank) + ", clip='" + h.clip +
               "', distance=" + py::repr(py::float_(h.distance)).cast<std::string>() + ")";
      });

  py::class_<PySearchResults, std::shared_ptr<PySearchResults>>(
      module, "SearchResults",
      "One query's results, best first: a sequence of SearchHit, with the query, the stats and "
      "the document of ``motionsim search --json``.")
      .def("__len__", [](const PySearchResults& r) { return r.report.results.size(); })
      .def("__getitem__",
           [](const PySearchResults& r, py::ssize_t i) {
             const auto n = static_cast<py::ssize_t>(r.report.results.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("search result index out of range");
             return r.report.results[static_cast<std::size_t>(i)];
           })
      .def(
          "__iter__",
          [](const PySearchResults& r) {
            return py::make_iterator(r.report.results.begin(), r.report.results.end());
          },
          py::keep_alive<0, 1>())
      .def_property_readonly(
          "query", [](const PySearchResults& r) { return r.report.query; },
          "The query as named (its path, a Motion's source, or a clip's stored path).")
      .def_property_readonly(
          "excluded",
          [](const PySearchResults& r) -> py::object {
            if (!r.report.excluded) return py::none();
            return py::str(r.report.excluded_name);
          },
          "The name of the query's own clip, left out, or None.")
      .def_property_readonly(
          "stats",
          [](const PySearchResults& r) {
            return py::object(json_value(search_report_json(r.report, -1))["stats"]);
          },
          "{'candidates', 'pruned', 'dtw_computed', 'seconds' (this query's search), 'skipped', "
          "('cells', 'cells_pruned')}")
      .def(
          "to_dict",
          [](const PySearchResults& r) { return json_value(search_report_json(r.report, -1)); },
          "The document of ``motionsim search --json``.")
      .def(
          "to_json", [](const PySearchResults& r) { return search_report_json(r.report, 2); },
          "The document of ``motionsim search --json`` as text, exactly as the command prints it.")
      .def(
          "to_text", [](const PySearchResults& r) { return search_report_text(r.report); },
          "The table ``motionsim search`` prints.")
      .def("__str__", [](const PySearchResults& r) { return search_report_text(r.report); })
      .def("to_frame", &to_frame,
           "The results as a pandas DataFrame, one row per result (needs pandas).")
      .def("__repr__", [](const PySearchResults& r) {
        return "<SearchResults of " + r.report.query + ": " +
               std::to_string(r.report.results.size()) + " results>";
      });

  py::class_<IndexClip>(module, "IndexClip", "A clip of an index: name, path, frames, fps.")
      .def_readonly("name", &IndexClip::name, "the clip's name (its file name without extension)")
      .def_readonly("path", &IndexClip::path, "the clip's source path (absolute)")
      .def_readonly("frames", &IndexClip::frames, "the clip's frame count")
      .def_readonly("fps", &IndexClip::fps, "the clip's frame rate")
      .def("__repr__", [](const IndexClip& c) {
        return "IndexClip('" + c.name + "', frames=" + std::to_string(c.frames) + ")";
      });

  py::class_<PyQuery, std::shared_ptr<PyQuery>>(module, "_SearchQuery",
                                                "A query prepared for one index.");
  py::class_<PyIndex, std::shared_ptr<PyIndex>>(module, "Index", R"doc(
A library index (.msidx) opened once for many searches, as ``motionsim
search QUERY... --index PATH`` opens it: a context manager (``with
motionsim.Index(path) as index:``), ``close()``, ``len()``, ``.clips``, and
``.search(query, ...)``. Searches release the GIL, and one Index may be
searched from several threads at once.
)doc")
      .def(py::init([](py::object path) {
             const std::string name = to_path(path);
             auto out = std::make_shared<PyIndex>();
             py::gil_scoped_release release;
             out->index = std::make_shared<const SearchIndex>(name);
             return out;
           }),
           py::arg("path"))
      .def(
          "close", [](PyIndex& self) { self.index.reset(); }, "Releases the mapping.")
      .def("__enter__", [](std::shared_ptr<PyIndex> self) { return self; })
      .def("__exit__", [](PyIndex& self, py::args) { self.index.reset(); })
      .def_property_readonly(
          "closed", [](const PyIndex& self) { return !self.index; }, "Whether close() was called.")
      .def_property_readonly(
          "path", [](const PyIndex& self) { return self.open()->path(); }, "The index file.")
      .def("__len__", [](const PyIndex& self) { return self.open()->size(); })
      .def_property_readonly(
          "clips",
          [](const PyIndex& self) {
            std::vector<IndexClip> out;
            for (const ClipView& c : self.open()->clips())
              out.push_back(
                  {std::string(c.name), std::string(c.source_path), c.frame_count, c.fps});
            return out;
          },
          "The clips in index order (name, path, frames, fps).")
      .def(
          "search",
          [](const PyIndex& self, py::object query, int k, const std::string& by,
             std::optional<double> band, std::optional<std::string> rerank,
             std::optional<int> shortlist, bool subsequence, bool exclude_self, int threads) {
            return index_search(self, query,
                                request_of(k, by, band, std::move(rerank), shortlist, subsequence,
                                           exclude_self, threads));
          },
          py::arg("query"), py::arg("k") = d.k, py::arg("by") = d.by, py::arg("band") = d.band,
          py::arg("rerank") = d.rerank, py::arg("shortlist") = d.shortlist,
          py::arg("subsequence") = d.subsequence, py::arg("exclude_self") = d.exclude_self,
          py::arg("threads") = d.threads,
          with_shortlist_default(R"doc(
The index clips (or, with subsequence, segments of them) nearest to a query
under DTW, as ``motionsim search QUERY --index PATH`` finds them
(definitions: docs/search.md).

Parameters
----------
query : path, Motion or str
    A BVH/FBX file, a loaded Motion (named by its source), or the name of
    a clip of this index (a str that names no file).
k : int
    Number of results.
by : {'angular', 'position'}
    DTW cost and distance.
band : float or None
    Sakoe-Chiba band, a fraction of the longer clip (clip mode).
rerank : str or None
    Order the distance stage's shortlist by this correlation metric
    (e.g. 'kendall-displacement'), the paper's two-stage ranking.
shortlist : int or None
    Shortlist size for rerank, at least k (default {shortlist_default}).
subsequence : bool
    Find segments of index clips matching the whole query.
exclude_self : bool
    Leave out the query's own clip (its path, or the clip named).
threads : int
    0: all cores; results do not depend on it.

Returns
-------
SearchResults
    A sequence of SearchHit (rank, clip, path, distance, score,
    start_frame, end_frame, start_s, end_s, index_clip), best first, with
    ``.stats``, ``.to_dict()`` (the document of ``motionsim search
    --json``), ``.to_json()`` and ``.to_frame()`` (pandas).

Raises
------
UsageError
    A bad argument (every problem named, before any file is read), or a
    closed index.
InvalidInputError
    The query cannot be read, or an index clip is corrupted.
IncompatibleError
    The query lacks the index's joints, or (subsequence) is longer than
    every index clip.

Notes
-----
Releases the GIL; safe to call from several threads at once.
)doc")
              .c_str())
      // The distributed search's steps (workers and client).
      .def(
          "_find_source",
          [](const PyIndex& self, const std::string& path) -> py::object {
            const std::optional<std::size_t> found = self.open()->index().find_source(path);
            return found ? py::object(py::int_(*found)) : py::object(py::none());
          },
          py::arg("path"))
      .def(
          "_query",
          [](const PyIndex& self, const PyMotion& motion, const std::string& name) {
            const std::shared_ptr<const SearchIndex> index = self.open();
            auto out = std::make_shared<PyQuery>();
            py::gil_scoped_release release;
            out->query = index->query(*motion.motion, name);
            return out;
          },
          py::arg("motion"), py::arg("name"))
      .def(
          "_search_shard",
          [](const PyIndex& self, const PyQuery& query, std::size_t begin, std::size_t end,
             py::dict options) {
            const SearchRequest request = search_request(options);
            SearchOptions engine = request.options();
            const std::shared_ptr<const SearchIndex> index = self.open();
            std::optional<std::size_t> own;
            if (request.exclude_self && query.query.own_clip) own = query.query.own_clip;
            if (own) engine.exclude.push_back(static_cast<int>(*own));
            SearchResult result;
            {
              py::gil_scoped_release release;
              const ClipView view = query.query.features ? query.query.features->view()
                                                         : index->clips()[*query.query.index_clip];
              result = index->search_shard(view, begin, end, engine);
            }
            py::dict out = result_dict(result);
            out["self"] = own ? py::object(py::int_(*own)) : py::object(py::none());
            return out;
          },
          py::arg("query"), py::arg("begin"), py::arg("end"), py::arg("options"))
      .def(
          "_pair_scores",
          [](const PyIndex& self, py::object pairs, const std::string& metric,
             std::optional<double> band, int threads) {
            const std::optional<Metric> parsed = Metric::parse(metric);
            if (!parsed) throw_invalid_argument("unknown metric '" + metric + "'");
            const auto table = to_int_array(pairs, "pairs", {}, ErrorKind::kInvalidArgument);
            if (!(table.ndim() == 2 && table.shape(1) == 2) && table.size() != 0)
              throw_invalid_argument("pairs must have shape (n, 2), got " + shape_string(table));
            std::vector<std::pair<int, int>> list(
                table.ndim() == 2 ? static_cast<std::size_t>(table.shape(0)) : 0);
            for (std::size_t p = 0; p < list.size(); ++p)
              list[p] = {table.at(p, 0), table.at(p, 1)};
            const std::shared_ptr<const SearchIndex> index = self.open();
            std::vector<double> scores;
            {
              py::gil_scoped_release release;
              const ThreadLimit limit(threads);
              scores = index->pair_scores(list, *parsed, band);
            }
            return array_of(scores);
          },
          py::arg("pairs"), py::arg("metric") = "angular", py::arg("band") = py::none(),
          py::arg("threads") = 0)
      .def(
          "_retrieval_scores",
          [](const PyIndex& self, const RetrievalWork& work, std::size_t begin, std::size_t end,
             int threads) {
            const std::shared_ptr<const SearchIndex> index = self.open();
            std::vector<QueryRetrieval> scores;
            {
              py::gil_scoped_release release;
              scores = score_retrieval_queries(work, *index, begin, end, threads);
            }
            return retrieval_scores_array(scores);
          },
          py::arg("work"), py::arg("begin"), py::arg("end"), py::arg("threads") = 1,
          "Queries [begin, end) of a retrieval plan's work scored on this index: an array "
          "(queries, rankings, 4) of hits, precision, recall and average precision (the "
          "distributed index evaluate's tasks).");

  module.def(
      "search",
      [](py::object query, py::object index_path, int k, const std::string& by,
         std::optional<double> band, std::optional<std::string> rerank,
         std::optional<int> shortlist, bool subsequence, std::optional<bool> exclude_self,
         int threads) {
        const SearchRequest request = request_of(k, by, band, std::move(rerank), shortlist,
                                                 subsequence, exclude_self, threads);
        throw_if_invalid(request.validate());  // before any file is read
        PyIndex index;
        const std::string path = to_path(index_path);
        {
          py::gil_scoped_release release;
          index.index = std::make_shared<const SearchIndex>(path);
        }
        const std::shared_ptr<PySearchResults> results = index_search(index, query, request);
        return json_value(search_report_json(results->report, -1));
      },
      py::arg("query"), py::arg("index"), py::arg("k") = d.k, py::arg("by") = d.by,
      py::arg("band") = d.band, py::arg("rerank") = d.rerank, py::arg("shortlist") = d.shortlist,
      py::arg("subsequence") = d.subsequence, py::arg("exclude_self") = py::none(),
      py::arg("threads") = d.threads, R"doc(
One query against a library index, as ``motionsim search QUERY --index
INDEX --json``: ``Index(index).search(query, ...).to_dict()`` in one call
(opening the index each time; keep an Index open for many queries).

Parameters
----------
query : path, Motion or str
    As for Index.search.
index : path
    The library index (.msidx, from build_index or ``motionsim index build``).
k, by, band, rerank, shortlist, subsequence, threads
    As for Index.search.
exclude_self : bool or None
    Leave out the query's own clip when its path is in the index (None,
    the default, and True; the command line's default); False keeps it
    (--include-self).

Returns
-------
dict
    {'query', 'index', 'mode', 'by', 'k', 'band', 'rerank', ('shortlist'),
    'excluded', 'results': [{'rank', 'clip', 'path', 'distance', 'score',
    'start_frame', 'end_frame', 'start_s', 'end_s', 'index_clip'}],
    'stats': {'candidates', 'pruned', 'dtw_computed', 'seconds',
    'skipped', ('cells', 'cells_pruned')}}.

Raises
------
UsageError
    A bad argument (checked before any file is read).
InvalidInputError
    The query or the index cannot be read.
IncompatibleError
    The query lacks the index's joints, or (subsequence) is longer than
    every library clip.

Notes
-----
Releases the GIL.
)doc");

  module.def(
      "_check_search",
      [](py::kwargs options) { throw_if_invalid(search_request(options).validate()); },
      "Refuses (UsageError, every problem named) a search request given as keyword arguments.");
  module.def(
      "_merge_search",
      [](py::list shards, py::dict options) {
        const SearchOptions engine = search_request(options).options();
        std::vector<SearchResult> results;
        for (py::handle shard : shards) results.push_back(result_from_dict(shard.cast<py::dict>()));
        return result_dict(merge_search_shards(results, engine));
      },
      py::arg("shards"), py::arg("options"), "merge_search_shards of shard results.");
  module.def(
      "_search_results",
      [](const std::string& query, const std::string& index, py::dict options, py::dict merged,
         std::optional<std::size_t> excluded, const std::vector<std::string>& names,
         const std::vector<std::string>& paths, const std::vector<double>& fps, double seconds) {
        SearchResult result = result_from_dict(merged);
        result.stats.seconds = seconds;
        auto out = std::make_shared<PySearchResults>();
        out->report =
            make_search_report(query, index, names.size(), search_request(options).options(),
                               excluded, result, [&](std::size_t clip) {
                                 return ClipLabel{names.at(clip), paths.at(clip), fps.at(clip)};
                               });
        return out;
      },
      py::arg("query"), py::arg("index"), py::arg("options"), py::arg("merged"),
      py::arg("excluded"), py::arg("names"), py::arg("paths"), py::arg("fps"), py::arg("seconds"),
      "The SearchResults of merged shard results (stats.seconds: `seconds`).");

  module.def("_index_motion", &index_motion_binding, py::arg("motion"), py::arg("path"),
             py::arg("joints") = py::none(), py::arg("joint_map") = py::none(),
             "index_motion: a loaded file's features and search arrays ({'features', 'arrays'} or "
             "{'failure'}).");
  module.def(
      "_collect_motion_files",
      [](std::vector<std::string> paths, bool recursive) {
        py::gil_scoped_release release;
        return collect_motion_files(paths, recursive);
      },
      py::arg("paths"), py::arg("recursive") = false,
      "collect_motion_files, as motionsim index build collects files.");
  module.def(
      "_absolute_normal",
      [](const std::string& path) {
        std::error_code ec;
        std::filesystem::path absolute = std::filesystem::absolute(path, ec);
        if (ec) absolute = path;
        return absolute.lexically_normal().string();
      },
      py::arg("path"),
      "The path made absolute (here) and lexically normal, as an index stores source paths.");

  py::class_<PyIndexWriter, std::shared_ptr<PyIndexWriter>>(
      module, "_IndexWriter", "An index written clip by clip, in file order.")
      .def(py::init(&make_writer), py::arg("path"), py::arg("joints") = py::none(),
           py::arg("joint_map") = py::none(), py::arg("inputs") = std::vector<std::string>{})
      .def(
          "add",
          [](PyIndexWriter& w, py::dict file) {
            IndexedFile indexed = indexed_from_dict(file);
            py::gil_scoped_release release;
            add_indexed_file(*w.writer, indexed, w.report);
          },
          py::arg("file"))
      .def(
          "commit",
          [](PyIndexWriter& w, double seconds) {
            {
              py::gil_scoped_release release;
              commit_index(*w.writer, w.report);
            }
            w.report.seconds = seconds;
            return json_value(index_build_report_json(w.report));
          },
          py::arg("seconds") = 0.0,
          "Writes the index; the document of motionsim index build --json.");
}

}  // namespace motionsim::python

// search: library indexes and search (motionsim/search/motion_index.h,
// index_build.h, index_writer.h, search.h). Public: build_index,
// add_to_index, index_info and search, with the numbers and documents of
// `motionsim index build|add|info --json` and `motionsim search --json`.
// Private (a leading underscore): the pieces motionsim.distributed runs on
// cluster workers: index a file, write an index in file order, search a shard
// of an index, merge the shards' results, score pairs of index clips.

#include "motionsim/search/search.h"

#include <tbb/global_control.h>

#include <filesystem>
#include <set>

#include "bindings.h"
#include "motionsim/core/atomic_file.h"
#include "motionsim/io/load.h"
#include "motionsim/search/index_build.h"
#include "motionsim/search/index_writer.h"
#include "motionsim/search/motion_index.h"

namespace motionsim::python {
namespace {

std::optional<tbb::global_control> limit_threads(int threads) {
  if (threads < 0) throw_usage("threads must be 0 (all cores) or more");
  std::optional<tbb::global_control> limit;
  if (threads > 0)
    limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  return limit;
}

template <typename T>
py::array_t<T> array_of(const std::vector<T>& values) {
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

std::vector<double> doubles_of(py::handle value) {
  const auto array = to_float_array(value, "features", {}, ErrorCode::kUsage);
  return {array.data(), array.data() + array.size()};
}

// ---- Indexing a file: features and arrays as a plain dict (picklable).

py::dict indexed_dict(const IndexedFile& file) {
  py::dict out;
  if (file.failure) {
    out["failure"] = py::make_tuple(file.failure->path, static_cast<int>(file.failure->code),
                                    file.failure->error);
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

IndexedFile indexed_from_dict(py::dict value) {
  IndexedFile file;
  if (value.contains("failure")) {
    const py::tuple failure = value["failure"].cast<py::tuple>();
    file.failure =
        SkippedFile{failure[0].cast<std::string>(), static_cast<ErrorCode>(failure[1].cast<int>()),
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

// ---- Writing an index in file order.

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

py::dict report_dict(const IndexBuildReport& report) {
  py::dict out;
  out["output"] = report.output;
  out["files"] = report.files;
  out["clips_added"] = report.clips_added;
  out["clip_count"] = report.clip_count;
  out["bytes"] = report.bytes;
  py::list skipped;
  for (const SkippedFile& s : report.skipped)
    skipped.append(py::make_tuple(s.path, static_cast<int>(s.code), s.error));
  out["skipped"] = skipped;
  return out;
}

// ---- An index opened for search.

struct PyIndex {
  std::shared_ptr<const MotionIndex> index;
  std::vector<ClipView> clips;
};

struct PyQuery {
  ClipFeatures features;
  std::string path;
};

std::shared_ptr<PyIndex> open_index(const std::string& path) {
  auto out = std::make_shared<PyIndex>();
  py::gil_scoped_release release;
  out->index = std::make_shared<const MotionIndex>(MotionIndex::open(path));
  out->clips = out->index->clips_unverified();
  return out;
}

// The query's features as `motionsim search` extracts them, refused as it
// refuses them when its joints are not the index's.
std::shared_ptr<PyQuery> make_query(const PyIndex& index, const PyMotion& motion,
                                    const std::string& path) {
  auto out = std::make_shared<PyQuery>();
  out->path = path;
  const IndexMetadata& metadata = index.index->metadata();
  py::gil_scoped_release release;
  out->features =
      extract_clip_features(*motion.motion, path, metadata.selection(), metadata.joint_map);
  if (out->features.joint_count() != index.index->joint_count() ||
      out->features.joint_labels != metadata.joint_labels) {
    throw_incompatible(path + ": its joints (" + std::to_string(out->features.joint_count()) +
                       ") are not the index's (" + std::to_string(index.index->joint_count()) +
                       ", selection '" + metadata.joint_selection + "')");
  }
  return out;
}

SearchOptions search_options(int k, const std::string& by, std::optional<double> band,
                             std::optional<std::string> rerank, int shortlist, bool subsequence,
                             std::vector<int> exclude, bool prune, int threads) {
  SearchOptions options;
  options.mode = subsequence ? SearchMode::kSubsequence : SearchMode::kClip;
  options.k = k;
  const std::optional<DtwCost> cost = parse_dtw_cost(by);
  if (!cost) throw_usage("unknown by '" + by + "' (expected angular or position)");
  options.by = *cost;
  options.band = band;
  if (rerank) {
    const std::optional<Metric> metric = Metric::parse(*rerank);
    if (!metric || !metric->is_correlation()) {
      throw_usage(
          "rerank needs a correlation metric name (pearson-euler ... kendall-logmap), got '" +
          *rerank + "'");
    }
    options.rerank = *metric;
  }
  options.shortlist = shortlist;
  options.exclude = std::move(exclude);
  options.prune = prune;
  options.threads = threads;
  return options;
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

py::dict search_shard(const PyIndex& index, const PyQuery& query, std::size_t begin,
                      std::size_t end, int k, const std::string& by, std::optional<double> band,
                      std::optional<std::string> rerank, int shortlist, bool subsequence,
                      std::vector<int> exclude, bool prune, int threads) {
  const SearchOptions options = search_options(k, by, band, rerank, shortlist, subsequence,
                                               std::move(exclude), prune, threads);
  SearchResult result;
  {
    py::gil_scoped_release release;
    result = search_library_shard(query.features.view(), SearchLibrary(*index.index), begin, end,
                                  options);
  }
  return result_dict(result);
}

py::dict merge_shards(py::list shards, int k, const std::string& by, std::optional<double> band,
                      std::optional<std::string> rerank, int shortlist, bool subsequence) {
  const SearchOptions options =
      search_options(k, by, band, rerank, shortlist, subsequence, {}, true, 0);
  std::vector<SearchResult> results;
  for (py::handle shard : shards) results.push_back(result_from_dict(shard.cast<py::dict>()));
  return result_dict(merge_search_shards(results, options));
}

py::array index_pair_scores_binding(const PyIndex& index, py::object pairs,
                                    const std::string& metric, std::optional<double> band,
                                    int threads) {
  const std::optional<Metric> parsed = Metric::parse(metric);
  if (!parsed) throw_usage("unknown metric '" + metric + "'");
  const auto table = to_int_array(pairs, "pairs", {}, ErrorCode::kUsage);
  if (!(table.ndim() == 2 && table.shape(1) == 2) && table.size() != 0) {
    throw_usage("pairs must have shape (n, 2), got " + shape_string(table));
  }
  std::vector<std::pair<int, int>> list(table.ndim() == 2 ? static_cast<std::size_t>(table.shape(0))
                                                          : 0);
  for (std::size_t p = 0; p < list.size(); ++p) list[p] = {table.at(p, 0), table.at(p, 1)};
  std::vector<double> scores;
  {
    py::gil_scoped_release release;
    const auto limit = limit_threads(threads);
    for (const auto& [a, b] : list) {
      for (int c : {a, b}) {
        if (c >= 0 && c < static_cast<int>(index.clips.size()))
          index.index->verify_clip(static_cast<std::size_t>(c));
      }
    }
    scores = index_pair_scores(index.clips, list, *parsed, band);
  }
  return array_of(scores);
}

// ---- The public API: what the index and search commands print as JSON.

py::dict build_report_dict(const IndexBuildReport& report) {
  py::list skipped;
  for (const SkippedFile& s : report.skipped) {
    py::dict file;
    file["path"] = s.path;
    file["code"] = static_cast<int>(s.code);
    file["error"] = s.error;
    skipped.append(file);
  }
  py::dict out;
  out["index"] = report.output;
  out["files"] = report.files;
  out["clips"] = report.clip_count;
  out["clips_added"] = report.clips_added;
  out["clips_kept"] = report.clips_kept;
  out["skipped"] = skipped;
  out["duplicates"] = report.duplicates;
  out["bytes"] = report.bytes;
  out["seconds"] = report.seconds;
  return out;
}

py::dict build_index_binding(py::object paths, py::object out, py::object joints,
                             py::object joint_map, bool recursive, int threads) {
  IndexBuildOptions options;
  options.joints = to_joint_selection(joints);
  options.joint_map = to_joint_map(joint_map);
  options.recursive = recursive;
  const std::vector<std::string> inputs = to_paths(paths);
  const std::string output = to_path(out);
  IndexBuildReport report;
  {
    py::gil_scoped_release release;
    const auto limit = limit_threads(threads);
    report = build_index(inputs, output, options);
  }
  return build_report_dict(report);
}

py::dict add_to_index_binding(py::object index, py::object paths, py::object out, bool recursive,
                              int threads) {
  const std::string library = to_path(index);
  const std::vector<std::string> inputs = to_paths(paths);
  const std::string output = out.is_none() ? library : to_path(out);
  IndexAppendOptions options;
  options.recursive = recursive;
  IndexBuildReport report;
  {
    py::gil_scoped_release release;
    const auto limit = limit_threads(threads);
    report = append_to_index(library, inputs, output, options);
  }
  return build_report_dict(report);
}

double clip_duration_s(const ClipView& clip) {
  return clip.frame_count > 1 ? (clip.frame_count - 1) / clip.fps : 0.0;
}

py::dict index_info_binding(py::object index_path, bool verify) {
  const std::string path = to_path(index_path);
  std::optional<MotionIndex> opened;
  {
    py::gil_scoped_release release;
    opened.emplace(MotionIndex::open(path));
    if (verify) opened->verify();
  }
  const MotionIndex& index = *opened;
  const IndexMetadata& metadata = index.metadata();
  const std::vector<ClipView> clips = index.clips_unverified();
  long long frames = 0;
  double duration = 0.0;
  std::set<const std::string*> rigs;
  py::list listing;
  for (const ClipView& clip : clips) {
    frames += clip.frame_count;
    duration += clip_duration_s(clip);
    rigs.insert(clip.rig_joint_names.data());
    py::dict entry;
    entry["name"] = std::string(clip.name);
    entry["path"] = std::string(clip.source_path);
    entry["frames"] = clip.frame_count;
    entry["fps"] = clip.fps;
    entry["duration_s"] = clip_duration_s(clip);
    entry["has_euler"] = clip.has_euler();
    entry["rig_joints"] =
        std::vector<std::string>(clip.rig_joint_names.begin(), clip.rig_joint_names.end());
    listing.append(entry);
  }
  py::dict map;
  for (const auto& [paper, rig] : metadata.joint_map) map[py::str(paper)] = rig;
  py::list arrays;
  for (const IndexArrayInfo& array : index.arrays()) {
    py::dict entry;
    entry["name"] = array.name;
    entry["summary"] = array.summary;
    entry["contiguous"] = array.contiguous;
    entry["width"] = array.width;
    arrays.append(entry);
  }
  py::dict out;
  out["index"] = path;
  out["format_version"] = metadata.format_version;
  out["created_by"] = metadata.created_by;
  out["created_at"] = metadata.created_at;
  out["bytes"] = index.file_size();
  out["clip_count"] = clips.size();
  out["frames"] = frames;
  out["duration_s"] = duration;
  out["joint_count"] = index.joint_count();
  out["joints"] = metadata.joint_labels;
  out["joint_selection"] = metadata.joint_selection;
  out["joint_map"] = map;
  out["take"] = metadata.take.empty() ? py::object(py::none()) : py::object(py::str(metadata.take));
  out["rig_count"] = rigs.size();
  out["summaries_version"] = metadata.summaries_version;
  out["arrays"] = arrays;
  py::list sections;  // as `motionsim index info --json`
  for (const IndexSectionInfo& section : index.sections()) {
    py::dict entry;
    entry["name"] = section.name;
    entry["offset"] = section.offset;
    entry["bytes"] = section.size;
    entry["bytes_per_frame"] =
        frames > 0 ? static_cast<double>(section.size) / static_cast<double>(frames) : 0.0;
    entry["checked_on_open"] = section.checked_on_open;
    sections.append(entry);
  }
  out["sections"] = sections;
  out["clips"] = listing;
  if (verify) out["verified"] = true;
  return out;
}

// `motionsim search QUERY --index INDEX --json`'s document.
py::dict search_binding(py::object query, py::object index_path, int k, const std::string& by,
                        std::optional<double> band, std::optional<std::string> rerank,
                        std::optional<int> shortlist, bool subsequence,
                        std::optional<bool> exclude_self, int threads) {
  // Every argument checked before a file is read, with the command line's messages.
  if (k < 1) throw_usage("-k must be at least 1, got " + std::to_string(k));
  if (band && !(*band > 0.0))
    throw_usage("band must be a positive fraction of the longer clip, got " +
                std::to_string(*band));
  if (shortlist) {
    if (*shortlist < 1)
      throw_usage("shortlist must be at least 1, got " + std::to_string(*shortlist));
    if (!rerank) throw_usage("shortlist needs rerank");
  }
  if (threads < 0)
    throw_usage("threads must be 0 (all cores) or more, got " + std::to_string(threads));
  SearchOptions options =
      search_options(k, by, band, rerank, shortlist.value_or(0), subsequence, {}, true, threads);
  if (subsequence && band) throw_usage("band applies to clip mode only, not to subsequence");
  if (subsequence && rerank) throw_usage("rerank applies to clip mode only, not to subsequence");
  const std::string index_name = to_path(index_path);
  std::shared_ptr<const Motion> held;
  std::string query_name;
  if (py::isinstance<PyMotion>(query)) {
    const PyMotion& motion = query.cast<const PyMotion&>();
    held = motion.motion;
    query_name = motion.source;
  } else {
    query_name = to_path(query);
  }
  std::optional<MotionIndex> opened;
  SearchResult result;
  std::optional<std::size_t> self;
  {
    py::gil_scoped_release release;
    opened.emplace(MotionIndex::open(index_name));
    const MotionIndex& index = *opened;
    const IndexMetadata& metadata = index.metadata();
    if (!held) held = std::make_shared<const Motion>(load_motion(query_name));
    const ClipFeatures features =
        extract_clip_features(*held, query_name, metadata.selection(), metadata.joint_map);
    if (features.joint_count() != index.joint_count() ||
        features.joint_labels != metadata.joint_labels) {
      throw_incompatible(query_name + ": its joints (" + std::to_string(features.joint_count()) +
                         ") are not the index's (" + std::to_string(index.joint_count()) +
                         ", selection '" + metadata.joint_selection + "')");
    }
    if (exclude_self.value_or(true)) self = index.find_source(query_name);
    if (self) options.exclude.push_back(static_cast<int>(*self));
    result = search_library(features.view(), SearchLibrary(index), options);
  }
  const MotionIndex& index = *opened;
  py::dict out;
  out["query"] = query_name;
  out["index"] = index_name;
  out["mode"] = std::string(search_mode_name(options.mode));
  out["by"] = std::string(dtw_cost_name(options.by));
  out["k"] = options.k;
  out["band"] = options.band ? py::object(py::float_(*options.band)) : py::object(py::none());
  out["rerank"] =
      options.rerank ? py::object(py::str(options.rerank->name())) : py::object(py::none());
  if (options.rerank) out["shortlist"] = options.shortlist > 0 ? options.shortlist : 5 * options.k;
  out["excluded"] = self ? py::object(py::str(std::string(index.clip_unverified(*self).name)))
                         : py::object(py::none());
  py::list results;
  int rank = 0;
  for (const SearchMatch& m : result.matches) {
    const ClipView clip = index.clip_unverified(static_cast<std::size_t>(m.clip));
    py::dict r;
    r["rank"] = ++rank;
    r["clip"] = std::string(clip.name);
    r["path"] = std::string(clip.source_path);
    r["distance"] = m.distance;
    r["score"] = m.score ? py::object(py::float_(*m.score)) : py::object(py::none());
    r["start_frame"] = m.start_frame;
    r["end_frame"] = m.end_frame;
    r["start_s"] = m.start_frame / clip.fps;
    r["end_s"] = m.end_frame / clip.fps;
    r["index_clip"] = m.clip;
    results.append(r);
  }
  out["results"] = results;
  py::dict stats;
  stats["candidates"] = result.stats.candidates;
  py::dict pruned;
  for (const PrunedCount& p : result.stats.pruned) pruned[py::str(p.bound)] = p.count;
  stats["pruned"] = pruned;
  stats["dtw_computed"] = result.stats.dtw_computed;
  stats["seconds"] = result.stats.seconds;
  stats["skipped"] = result.stats.skipped;
  if (options.mode == SearchMode::kSubsequence) {
    stats["cells"] = result.stats.cells;
    stats["cells_pruned"] = result.stats.cells_pruned;
  }
  out["stats"] = stats;
  return out;
}

}  // namespace

void bind_search(py::module_& module) {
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
  module.def("search", &search_binding, py::arg("query"), py::arg("index"), py::arg("k") = 10,
             py::arg("by") = "angular", py::arg("band") = py::none(),
             py::arg("rerank") = py::none(), py::arg("shortlist") = py::none(),
             py::arg("subsequence") = false, py::arg("exclude_self") = py::none(),
             py::arg("threads") = 0, R"doc(
The library clips (or, with subsequence, segments of them) nearest to a
query under DTW, as ``motionsim search QUERY --index INDEX --json``
(definitions: docs/search.md).

Parameters
----------
query : path or Motion
    The query clip: a BVH/FBX file, or a loaded Motion (named by its
    source).
index : path
    The library index (.msidx, from build_index or ``motionsim index build``).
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
    Shortlist size for rerank (default 5 x k).
subsequence : bool
    Find segments of library clips matching the whole query.
exclude_self : bool or None
    Leave out the query's own clip when its path is in the index (None,
    the default, and True; the command line's default); False keeps it
    (--include-self).
threads : int
    0: all cores; results do not depend on it.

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
      .def("commit", [](PyIndexWriter& w) {
        {
          py::gil_scoped_release release;
          w.report.clip_count = w.writer->clip_count();
          if (w.report.clips_added == 0 && !w.report.skipped.empty()) {
            const SkippedFile& first = w.report.skipped.front();
            throw Error(first.code, "no clip could be indexed: all " +
                                        std::to_string(w.report.skipped.size()) +
                                        " files were skipped (first: " + first.error + ")");
          }
          w.report.bytes = w.writer->commit();
        }
        return report_dict(w.report);
      });

  py::class_<PyQuery, std::shared_ptr<PyQuery>>(module, "_SearchQuery",
                                                "A query's features for one index.");
  py::class_<PyIndex, std::shared_ptr<PyIndex>>(module, "_SearchIndex",
                                                "A library index opened for search.")
      .def(py::init(&open_index), py::arg("path"))
      .def_property_readonly("clip_count", [](const PyIndex& i) { return i.clips.size(); })
      .def_property_readonly("clip_names",
                             [](const PyIndex& i) {
                               std::vector<std::string> out;
                               for (const ClipView& c : i.clips) out.emplace_back(c.name);
                               return out;
                             })
      .def_property_readonly("clip_paths",
                             [](const PyIndex& i) {
                               std::vector<std::string> out;
                               for (const ClipView& c : i.clips) out.emplace_back(c.source_path);
                               return out;
                             })
      .def_property_readonly("clip_fps",
                             [](const PyIndex& i) {
                               std::vector<double> out;
                               for (const ClipView& c : i.clips) out.push_back(c.fps);
                               return out;
                             })
      .def(
          "find_source",
          [](const PyIndex& i, const std::string& path) -> py::object {
            const std::optional<std::size_t> found = i.index->find_source(path);
            return found ? py::object(py::int_(*found)) : py::object(py::none());
          },
          py::arg("path"))
      .def("query", &make_query, py::arg("motion"), py::arg("path"))
      .def("search_shard", &search_shard, py::arg("query"), py::arg("begin"), py::arg("end"),
           py::arg("k") = 10, py::arg("by") = "angular", py::arg("band") = py::none(),
           py::arg("rerank") = py::none(), py::arg("shortlist") = 0, py::arg("subsequence") = false,
           py::arg("exclude") = std::vector<int>{}, py::arg("prune") = true, py::arg("threads") = 1)
      .def("pair_scores", &index_pair_scores_binding, py::arg("pairs"),
           py::arg("metric") = "angular", py::arg("band") = py::none(), py::arg("threads") = 0);
  module.def("_merge_search", &merge_shards, py::arg("shards"), py::arg("k") = 10,
             py::arg("by") = "angular", py::arg("band") = py::none(),
             py::arg("rerank") = py::none(), py::arg("shortlist") = 0,
             py::arg("subsequence") = false, "merge_search_shards of shard results.");
}

}  // namespace motionsim::python

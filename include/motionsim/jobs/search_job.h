#pragma once
// The search job (`motionsim search`, Python's motionsim.Index and
// motionsim.search, motionsim.distributed.search): the request and its
// checks, an index opened once for many queries, and the report of one
// query with its JSON document and its table. Definitions of the search:
// motionsim/search/search.h and docs/search.md.
//
// Every front end goes through here: the CLI parses flags into a
// SearchRequest, Python converts its arguments into one, and the
// distributed search runs SearchIndex::search_shard on its workers and
// make_search_report on the client. The wiring of an index into the engine
// (the per-clip arrays and the first-use checksums) lives only in
// src/jobs/search_job.cpp.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/jobs/request.h"
#include "motionsim/search/clip_features.h"
#include "motionsim/search/motion_index.h"
#include "motionsim/search/search.h"
#include "motionsim/search/search_library.h"

namespace motionsim {

// What to search for, as a front end gives it: names and numbers, checked
// by validate(). The defaults here are the only ones.
struct SearchRequest {
  int k = 10;                         // results, >= 1
  std::string by = "angular";         // DTW cost and distance: angular or position
  std::optional<double> band;         // Sakoe-Chiba band, > 0 (clip mode only)
  std::optional<std::string> rerank;  // a correlation metric (clip mode only)
  std::optional<int> shortlist;       // >= 1, with rerank only; default search.h shortlist_size
  bool subsequence = false;           // segments of library clips instead of whole clips
  bool exclude_self = true;           // leave out the query's own clip of the index
  int threads = 0;                    // 0: all cores, else >= 1
  bool brute_force = false;           // every candidate fully computed (same results)

  // Every problem of the request, in field order (empty: valid).
  std::vector<RequestProblem> validate() const;
  // The engine's options; throws Error(kInvalidArgument) listing every problem.
  SearchOptions options() const;
};

// One result as the front ends show it (the fields of `search --json`).
struct SearchHit {
  int rank = 0;        // 1-based
  int index_clip = 0;  // the clip's position in the index
  std::string clip;    // its name
  std::string path;    // its source path
  int start_frame = 0;
  int end_frame = 0;
  double start_s = 0.0;
  double end_s = 0.0;
  double distance = 0.0;
  std::optional<double> score;
};

// One query's answer: what was asked, what was found, the engine's stats.
struct SearchReport {
  std::string query;  // as the caller named it (a path, or a clip's source path)
  std::string index;  // the index path as given
  std::size_t clip_count = 0;
  SearchOptions options;
  std::optional<std::size_t> excluded;  // the query's own clip, left out
  std::string excluded_name;
  std::vector<SearchHit> results;
  SearchStats stats;  // stats.seconds: this query's search only
};

// `motionsim search --json`'s document: indented by `indent` spaces, or on
// one line with indent < 0 (one document per query per line).
std::string search_report_json(const SearchReport& report, int indent = 2);
// One result as the document's `results` hold it (compact JSON).
std::string search_hit_json(const SearchHit& hit);
// `motionsim search`'s table for people.
std::string search_report_text(const SearchReport& report);

// The name, path and rate of an index clip, for reports made away from the
// index (the distributed client).
struct ClipLabel {
  std::string name;
  std::string path;
  double fps = 0.0;
};
SearchReport make_search_report(std::string query, std::string index, std::size_t clip_count,
                                const SearchOptions& options, std::optional<std::size_t> excluded,
                                const SearchResult& result,
                                const std::function<ClipLabel(std::size_t)>& label);

// A query ready for one index: its features as the index's joint selection
// and map resolve them on its rig, and its own clip of the index if any.
struct SearchQuery {
  std::string name;
  std::shared_ptr<const ClipFeatures> features;  // null for a clip of the index
  std::optional<std::size_t> index_clip;         // the query is this clip of the index
  std::optional<std::size_t> own_clip;           // the index clip with the query's source path
};

// An index opened once for search, safe to search from several threads at
// once (clips are verified on first use, once).
class SearchIndex {
 public:
  // Opens `path` (MotionIndex::open; throws as it does).
  explicit SearchIndex(const std::string& path);

  const std::string& path() const { return path_; }
  const MotionIndex& index() const { return *index_; }
  std::span<const ClipView> clips() const { return library_->clips(); }
  std::size_t size() const { return library_->clips().size(); }
  // The engine's view of the index (for engines beyond search_library, e.g.
  // search_library_reranks).
  const SearchLibrary& library() const { return *library_; }

  // A loaded motion named `source` (its path): throws Error(kIncompatible)
  // naming it when its joints are not the index's.
  SearchQuery query(const Motion& motion, const std::string& source) const;
  // A file, loaded (throws as load_motion does).
  SearchQuery query_file(const std::string& path) const;
  // Clip `clip` of the index (its features verified).
  SearchQuery query_clip(std::size_t clip) const;
  // The clip named `name`; throws Error(kInvalidArgument) when no clip or several have it.
  std::size_t clip_named(std::string_view name) const;

  // The whole index searched for one query; `request` validated first.
  SearchReport search(const SearchQuery& query, const SearchRequest& request) const;
  SearchReport search(const SearchQuery& query, const SearchOptions& options,
                      bool exclude_self) const;
  // Clips [begin, end) only (search_library_shard); options.exclude as given.
  SearchResult search_shard(const ClipView& query, std::size_t begin, std::size_t end,
                            const SearchOptions& options) const;
  // index_pair_scores over this index's clips, each clip verified first.
  std::vector<double> pair_scores(std::span<const std::pair<int, int>> pairs, const Metric& metric,
                                  std::optional<double> band) const;

 private:
  ClipView view(const SearchQuery& query) const;

  std::string path_;
  std::shared_ptr<const MotionIndex> index_;
  // The engine's typed view of the index (its summaries looked up once,
  // each clip verified on first use), built once.
  std::shared_ptr<const SearchLibrary> library_;
};

// `motionsim search`'s whole run: every query (files; folders give their
// motion files, collect_motion_files) or, with queries_from_index, every
// clip of the index, each against the index opened once; `each` is called
// with each query's report, in order.
struct SearchJob {
  std::string index;
  std::vector<std::string> queries;
  bool queries_from_index = false;
  SearchRequest request;

  std::vector<RequestProblem> validate() const;  // the request's problems and the inputs'
};
void run_search(const SearchJob& job, const std::function<void(const SearchReport&)>& each);

}  // namespace motionsim

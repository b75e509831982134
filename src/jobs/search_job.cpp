// The search job's request checks, and the one place where an opened index
// is wired into the engine (SearchLibrary: its summaries and its clips'
// first-use checksums).

#include "motionsim/jobs/search_job.h"

#include <filesystem>
#include <sstream>
#include <utility>

#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/search/index_build.h"

namespace motionsim {
std::vector<RequestProblem> SearchRequest::validate() const {
  std::vector<RequestProblem> problems;
  if (k < 1) problems.push_back({"k", "k must be at least 1, got " + std::to_string(k)});
  check_dtw_cost("by", by, problems);
  check_band(band, problems);
  if (rerank) {
    const std::optional<Metric> metric = Metric::parse(*rerank);
    if (!metric || !metric->is_correlation()) {
      problems.push_back({"rerank",
                          "rerank needs a correlation metric name (pearson-euler ... "
                          "kendall-logmap), got '" +
                              *rerank + "'"});
    }
  }
  check_shortlist(shortlist, k, problems);
  if (shortlist && !rerank) problems.push_back({"shortlist", "shortlist needs rerank"});
  if (subsequence && band)
    problems.push_back({"band", "band applies to clip mode only, not to subsequence"});
  if (subsequence && rerank)
    problems.push_back({"rerank", "rerank applies to clip mode only, not to subsequence"});
  check_threads(threads, problems);
  return problems;
}

SearchOptions SearchRequest::options() const {
  throw_if_invalid(validate());
  SearchOptions options;
  options.mode = subsequence ? SearchMode::kSubsequence : SearchMode::kClip;
  options.k = k;
  options.by = *parse_dtw_cost(by);
  options.band = band;
  if (rerank) options.rerank = Metric::parse(*rerank);
  options.shortlist = shortlist.value_or(0);
  options.threads = threads;
  options.prune = !brute_force;
  return options;
}

// ---- The opened index.

SearchIndex::SearchIndex(const std::string& path)
    : path_(path), index_(std::make_shared<const MotionIndex>(MotionIndex::open(path))) {
  library_ = std::make_shared<const SearchLibrary>(*index_);
}

SearchQuery SearchIndex::query(const Motion& motion, const std::string& source) const {
  const IndexMetadata& metadata = index_->metadata();
  auto features = std::make_shared<const ClipFeatures>(
      extract_clip_features(motion, source, metadata.selection(), metadata.joint_map));
  if (features->joint_count() != index_->joint_count() ||
      features->joint_labels != metadata.joint_labels) {
    throw_incompatible(source + ": its joints (" + std::to_string(features->joint_count()) +
                       ") are not the index's (" + std::to_string(index_->joint_count()) +
                       ", selection '" + metadata.joint_selection + "')");
  }
  SearchQuery out;
  out.name = source;
  out.features = std::move(features);
  out.own_clip = index_->find_source(source);
  return out;
}

SearchQuery SearchIndex::query_file(const std::string& path) const {
  return query(load_motion(path), path);
}

SearchQuery SearchIndex::query_clip(std::size_t clip) const {
  if (clip >= size()) {
    throw_invalid_argument("clip " + std::to_string(clip) + " is not in " + path_ + " (" +
                           std::to_string(size()) + " clips)");
  }
  index_->verify_clip(clip);
  SearchQuery out;
  out.name = std::string(clips()[clip].source_path);
  out.index_clip = clip;
  out.own_clip = clip;
  return out;
}

std::size_t SearchIndex::clip_named(std::string_view name) const {
  std::optional<std::size_t> found;
  int count = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (clips()[i].name == name) {
      if (!found) found = i;
      ++count;
    }
  }
  if (!found) throw_invalid_argument("no clip named '" + std::string(name) + "' in " + path_);
  if (count > 1) {
    throw_invalid_argument(std::to_string(count) + " clips of " + path_ + " are named '" +
                           std::string(name) + "'; name the query by its path");
  }
  return *found;
}

ClipView SearchIndex::view(const SearchQuery& query) const {
  return query.features ? query.features->view() : clips()[*query.index_clip];
}

SearchResult SearchIndex::search_shard(const ClipView& query, std::size_t begin, std::size_t end,
                                       const SearchOptions& options) const {
  if (begin == 0 && end == size()) return search_library(query, *library_, options);
  return search_library_shard(query, *library_, begin, end, options);
}

SearchReport SearchIndex::search(const SearchQuery& query, const SearchOptions& given,
                                 bool exclude_self) const {
  SearchOptions options = given;
  std::optional<std::size_t> excluded;
  if (exclude_self && query.own_clip) {
    excluded = query.own_clip;
    options.exclude.push_back(static_cast<int>(*excluded));
  }
  const SearchResult result = search_shard(view(query), 0, size(), options);
  return make_search_report(
      query.name, path_, size(), options, excluded, result, [&](std::size_t clip) {
        const ClipView& c = clips()[clip];
        return ClipLabel{std::string(c.name), std::string(c.source_path), c.fps};
      });
}

SearchReport SearchIndex::search(const SearchQuery& query, const SearchRequest& request) const {
  return search(query, request.options(), request.exclude_self);
}

std::vector<double> SearchIndex::pair_scores(std::span<const std::pair<int, int>> pairs,
                                             const Metric& metric,
                                             std::optional<double> band) const {
  for (const auto& [a, b] : pairs) {
    for (int c : {a, b}) {
      if (c >= 0 && c < static_cast<int>(size())) index_->verify_clip(static_cast<std::size_t>(c));
    }
  }
  return index_pair_scores(clips(), pairs, metric, band);
}

// ---- The command's run.

std::vector<RequestProblem> SearchJob::validate() const {
  std::vector<RequestProblem> problems = request.validate();
  if (index.empty()) problems.push_back({"index", "no library index given"});
  if (queries.empty() && !queries_from_index) {
    problems.push_back(
        {"queries", "no query given: name query files or folders, or set queries_from_index"});
  }
  if (!queries.empty() && queries_from_index) {
    problems.push_back(
        {"queries", "queries and queries_from_index exclude each other: give one of them"});
  }
  return problems;
}

void run_search(const SearchJob& job, const std::function<void(const SearchReport&)>& each) {
  throw_if_invalid(job.validate());
  const SearchOptions options = job.request.options();
  // Folders are expanded before the index is opened, so a bad query path
  // fails before any work.
  std::vector<std::string> files;
  for (const std::string& query : job.queries) {
    std::error_code ec;
    if (std::filesystem::is_directory(query, ec)) {
      for (std::string& file : collect_motion_files({query})) files.push_back(std::move(file));
    } else {
      files.push_back(query);
    }
  }
  const SearchIndex index(job.index);
  if (job.queries_from_index) {
    for (std::size_t clip = 0; clip < index.size(); ++clip)
      each(index.search(index.query_clip(clip), options, job.request.exclude_self));
    return;
  }
  for (const std::string& file : files)
    each(index.search(index.query_file(file), options, job.request.exclude_self));
}

}  // namespace motionsim

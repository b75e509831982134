// The retrieval benchmark's request checks and run (docs/search.md
// "Retrieval benchmark"): labels matched to the index's clips, the queries
// chosen, every ranking of every query scored, the scores folded per class
// and bootstrapped over classes.

#include "motionsim/jobs/retrieval_job.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>
#include <unordered_map>

#include "motionsim/core/error.h"
#include "motionsim/jobs/search_job.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/search/retrieval_metrics.h"
#include "motionsim/search/search_reranks.h"
#include "search/index_hash.h"
#include "synth/random.h"

namespace motionsim {

std::vector<RequestProblem> RetrievalRequest::validate() const {
  std::vector<RequestProblem> problems;
  if (index.empty()) problems.push_back({"index", "no library index given"});
  if (labels.empty()) problems.push_back({"labels", "no label manifest given"});
  if (label_column.empty()) problems.push_back({"label_column", "label_column is empty"});
  if (k < 1) problems.push_back({"k", "k must be at least 1, got " + std::to_string(k)});
  check_shortlist(shortlist, k, problems);
  if (queries && *queries < 1)
    problems.push_back({"queries", "queries must be at least 1, got " + std::to_string(*queries)});
  check_band(band, problems);
  if (bootstrap < 0) {
    problems.push_back(
        {"bootstrap", "bootstrap must be 0 (off) or more, got " + std::to_string(bootstrap)});
  }
  check_threads(threads, problems);
  return problems;
}

namespace {

// The index's clips with their classes.
struct ClipClasses {
  std::vector<std::string> labels;  // sorted, unique
  std::vector<int> of_clip;         // class of each index clip, -1 unlabelled
  std::vector<int> size;            // labelled clips per class
};

ClipClasses classify(const SearchIndex& index, const LabelManifest& manifest,
                     bool ignore_unlabelled, std::vector<EvaluationWarning>& warnings) {
  std::vector<std::string> files;
  for (const ClipView& clip : index.clips()) files.emplace_back(clip.source_path);
  LabelledTakes labelled = label_takes(manifest, files, ignore_unlabelled);
  for (EvaluationWarning& w : labelled.warnings) warnings.push_back(std::move(w));
  std::unordered_map<std::string, std::string> label_of(labelled.takes.begin(),
                                                        labelled.takes.end());
  ClipClasses out;
  for (const auto& [file, label] : labelled.takes) out.labels.push_back(label);
  std::sort(out.labels.begin(), out.labels.end());
  out.labels.erase(std::unique(out.labels.begin(), out.labels.end()), out.labels.end());
  out.size.assign(out.labels.size(), 0);
  for (const std::string& file : files) {
    const auto found = label_of.find(file);
    int c = -1;
    if (found != label_of.end()) {
      c = static_cast<int>(std::lower_bound(out.labels.begin(), out.labels.end(), found->second) -
                           out.labels.begin());
      ++out.size[c];
    }
    out.of_clip.push_back(c);
  }
  return out;
}

// The queries: every labelled clip of a class with another clip, or a
// sample of `wanted` of them, allocated to the classes in proportion to
// their queries (largest remainders, ties to the earlier class) and drawn
// in each class by a seeded hash order; in index order.
std::vector<int> choose_queries(const std::vector<int>& eligible, const ClipClasses& classes,
                                std::optional<int> wanted, std::uint64_t seed) {
  if (!wanted || static_cast<std::size_t>(*wanted) >= eligible.size()) return eligible;
  const std::size_t class_count = classes.labels.size();
  std::vector<std::vector<int>> by_class(class_count);
  for (int clip : eligible) by_class[classes.of_clip[clip]].push_back(clip);
  const double total = static_cast<double>(eligible.size());
  std::vector<std::size_t> take(class_count);
  std::vector<std::pair<double, std::size_t>> remainders;
  std::size_t given = 0;
  for (std::size_t c = 0; c < class_count; ++c) {
    const double share = *wanted * static_cast<double>(by_class[c].size()) / total;
    take[c] = static_cast<std::size_t>(share);
    given += take[c];
    remainders.emplace_back(share - static_cast<double>(take[c]), c);
  }
  std::stable_sort(remainders.begin(), remainders.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t r = 0; given < static_cast<std::size_t>(*wanted) && r < remainders.size(); ++r) {
    const std::size_t c = remainders[r].second;
    if (take[c] < by_class[c].size()) {
      ++take[c];
      ++given;
    }
  }
  std::vector<int> chosen;
  for (std::size_t c = 0; c < class_count; ++c) {
    std::vector<std::pair<std::uint64_t, int>> order;
    for (int clip : by_class[c])
      order.emplace_back(detail::splitmix64(seed ^ detail::splitmix64(clip)), clip);
    std::sort(order.begin(), order.end());
    for (std::size_t i = 0; i < take[c]; ++i) chosen.push_back(order[i].second);
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

// The correlation metrics every clip can be scored by: the Euler ones only
// when every labelled clip has authored Euler angles.
std::vector<Metric> rerank_metrics(const SearchIndex& index, const ClipClasses& classes,
                                   std::vector<EvaluationWarning>& warnings) {
  bool euler = true;
  std::string first_without;
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (classes.of_clip[i] >= 0 && !index.clips()[i].has_euler()) {
      if (euler) first_without = std::string(index.clips()[i].source_path);
      euler = false;
    }
  }
  std::vector<Metric> out;
  for (const Metric& metric : Metric::all()) {
    if (!metric.is_correlation()) continue;
    if (metric.parameterisation() == Parameterisation::kEuler && !euler) {
      add_warning(
          warnings, "no-euler",
          "ranking left out: clips without authored Euler angles (first: " + first_without +
              "): {}",
          "rankings left out: clips without authored Euler angles (first: " + first_without + ")",
          "rerank:" + metric.name());
      continue;
    }
    out.push_back(metric);
  }
  return out;
}

RetrievalValue bootstrapped(const std::vector<double>& sums, const std::vector<int>& queries,
                            const std::vector<std::vector<int>>& counts) {
  RetrievalValue out;
  const double total_queries = std::accumulate(queries.begin(), queries.end(), 0.0);
  out.value = std::accumulate(sums.begin(), sums.end(), 0.0) / total_queries;
  if (counts.empty()) return out;
  std::vector<double> replicates;
  replicates.reserve(counts.size());
  for (const std::vector<int>& drawn : counts) {
    double sum = 0.0;
    double n = 0.0;
    for (std::size_t c = 0; c < sums.size(); ++c) {
      sum += drawn[c] * sums[c];
      n += drawn[c] * queries[c];
    }
    replicates.push_back(sum / n);  // n > 0: every class drawn has a query
  }
  out.ci = percentile_interval(replicates);
  return out;
}

}  // namespace

std::uint64_t retrieval_clip_digest(const SearchIndex& index) {
  std::string key;
  for (const ClipView& clip : index.clips()) {
    key.append(clip.name).push_back('\0');
    key.append(clip.source_path).push_back('\0');
    key.append(std::to_string(clip.frame_count)).push_back('\n');
  }
  return detail::xxhash64(key.data(), key.size());
}

RetrievalPlan plan_retrieval(const RetrievalRequest& request, const SearchIndex& index) {
  throw_if_invalid(request.validate());
  const LabelManifest manifest = load_label_manifest(request.labels, request.label_column);

  RetrievalPlan plan;
  RetrievalResult& result = plan.result;
  result.index = request.index;
  result.labels = request.labels;
  result.label_column = request.label_column;
  result.k = request.k;
  result.band = request.band;
  result.clips = index.size();
  result.bootstrap = request.bootstrap;
  result.seed = request.seed;

  ClipClasses classes = classify(index, manifest, request.ignore_unlabelled, result.warnings);
  std::vector<int> eligible;
  for (std::size_t i = 0; i < index.size(); ++i) {
    const int c = classes.of_clip[i];
    if (c < 0) continue;
    ++result.labelled;
    if (classes.size[c] >= 2) {
      eligible.push_back(static_cast<int>(i));
    } else {
      add_warning(result.warnings, "single-clip-class",
                  "class has one clip, so no relevant clip to find: not a query: {}",
                  "classes have one clip, so no relevant clip to find: not queries",
                  classes.labels[c]);
    }
  }
  if (eligible.empty()) {
    throw Error(ErrorKind::kCorruptInput,
                "no class has two labelled clips in the index, so no query has a relevant clip",
                request.labels);
  }
  RetrievalWork& work = plan.work;
  work.queries = choose_queries(eligible, classes, request.queries, request.seed);
  result.queries = work.queries.size();
  result.sampled = work.queries.size() < eligible.size();
  for (int clip : work.queries) result.query_clips.emplace_back(index.clips()[clip].name);
  for (const Metric& m : rerank_metrics(index, classes, result.warnings))
    work.metrics.push_back(m.name());

  work.clips = index.size();
  work.clip_digest = retrieval_clip_digest(index);
  work.k = request.k;
  work.band = request.band;
  SearchOptions sized;
  sized.k = request.k;
  sized.shortlist = request.shortlist.value_or(0);
  work.shortlist = shortlist_size(sized);
  result.shortlist = work.shortlist;
  work.cutoff = std::min<int>(request.k, static_cast<int>(result.labelled) - 1);
  work.class_of_clip = std::move(classes.of_clip);
  work.class_size = std::move(classes.size);
  plan.class_labels = std::move(classes.labels);
  return plan;
}

std::vector<QueryRetrieval> score_retrieval_queries(const RetrievalWork& work,
                                                    const SearchIndex& index, std::size_t begin,
                                                    std::size_t end, int threads,
                                                    const RetrievalProgress* progress) {
  if (work.clips != index.size() || work.class_of_clip.size() != index.size()) {
    throw Error(ErrorKind::kIncompatible,
                "the retrieval work was planned on an index of " + std::to_string(work.clips) +
                    " clips, this one has " + std::to_string(index.size()),
                index.path());
  }
  if (work.clip_digest != retrieval_clip_digest(index)) {
    throw Error(ErrorKind::kIncompatible,
                "the retrieval work was planned on another index of " + std::to_string(work.clips) +
                    " clips (their names, paths or lengths differ)",
                index.path());
  }
  // The work may come from another process (the distributed run): what
  // would index out of the index or its classes is refused, not read.
  const auto classes = static_cast<int>(work.class_size.size());
  const bool classes_valid = std::all_of(work.class_of_clip.begin(), work.class_of_clip.end(),
                                         [&](int c) { return c >= -1 && c < classes; });
  const bool queries_valid = std::all_of(work.queries.begin(), work.queries.end(), [&](int q) {
    return q >= 0 && static_cast<std::size_t>(q) < work.class_of_clip.size() &&
           work.class_of_clip[q] >= 0;
  });
  if (work.k < 1 || work.shortlist < work.k || work.cutoff < 0 || work.cutoff > work.k ||
      !classes_valid || !queries_valid) {
    throw_invalid_argument("the retrieval work is not one plan_retrieval makes");
  }
  if (begin > end || end > work.queries.size()) {
    throw_invalid_argument("queries [" + std::to_string(begin) + ", " + std::to_string(end) +
                           ") outside the plan's " + std::to_string(work.queries.size()));
  }
  std::vector<Metric> metrics;
  for (const std::string& name : work.metrics) {
    const std::optional<Metric> metric = Metric::parse(name);
    if (!metric || !metric->is_correlation())
      throw_invalid_argument("the retrieval work names an unknown rerank metric " + name);
    metrics.push_back(*metric);
  }
  SearchOptions angular;
  angular.k = work.k;
  angular.band = work.band;
  angular.shortlist = work.shortlist;
  angular.threads = 1;  // the queries run in parallel instead
  for (std::size_t i = 0; i < work.class_of_clip.size(); ++i) {
    if (work.class_of_clip[i] < 0)
      angular.exclude.push_back(static_cast<int>(i));  // never candidates
  }
  SearchOptions position = angular;
  position.by = DtwCost::kPosition;
  position.shortlist = 0;

  std::vector<QueryRetrieval> scores(end - begin);
  if (progress && progress->begin) progress->begin(scores.size());
  const int cores = tbb::info::default_concurrency();
  tbb::task_arena arena(threads > 0 ? std::min(threads, cores) : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(begin, end, [&](std::size_t q) {
      const int clip = work.queries[q];
      const int label = work.class_of_clip[clip];
      index.query_clip(static_cast<std::size_t>(clip));  // verified before it is read
      const ClipView& view = index.clips()[clip];
      SearchOptions a = angular;
      a.exclude.push_back(clip);
      SearchOptions p = position;
      p.exclude.push_back(clip);
      const RerankedSearch reranked = search_library_reranks(view, index.library(), a, metrics);
      const SearchResult by_position = index.search_shard(view, 0, index.size(), p);
      auto score = [&](std::span<const SearchMatch> list) {
        std::vector<std::uint8_t> relevant;
        for (const SearchMatch& m : list) relevant.push_back(work.class_of_clip[m.clip] == label);
        return retrieval_scores(relevant, work.class_size[label] - 1, work.cutoff);
      };
      QueryRetrieval& out = scores[q - begin];
      const std::size_t first_k =
          std::min(reranked.shortlist.size(), static_cast<std::size_t>(work.k));
      out.push_back(score(std::span(reranked.shortlist).first(first_k)));
      out.push_back(score(by_position.matches));
      for (const std::vector<SearchMatch>& list : reranked.reranked) out.push_back(score(list));
      if (progress && progress->advance) progress->advance(1);
    });
  });
  return scores;
}

RetrievalResult finish_retrieval(const RetrievalPlan& plan,
                                 std::span<const QueryRetrieval> scores) {
  const RetrievalWork& work = plan.work;
  const std::vector<int>& queries = work.queries;
  std::vector<std::string> names = {"angular", "position"};
  for (const std::string& m : work.metrics) names.push_back("rerank:" + m);
  if (scores.size() != queries.size()) {
    throw_invalid_argument("finish_retrieval: " + std::to_string(scores.size()) +
                           " queries scored, the plan has " + std::to_string(queries.size()));
  }
  for (const QueryRetrieval& query : scores) {
    if (query.size() != names.size()) {
      throw_invalid_argument("finish_retrieval: a query scored for " +
                             std::to_string(query.size()) + " rankings, the plan has " +
                             std::to_string(names.size()));
    }
  }
  RetrievalResult result = plan.result;
  const std::vector<int>& class_of = work.class_of_clip;

  // Per class sums, in label order; the classes with queries are the
  // bootstrap's units.
  std::vector<int> class_of_unit;
  std::vector<int> unit_of_class(plan.class_labels.size(), -1);
  for (int clip : queries) {
    const int c = class_of[clip];
    if (unit_of_class[c] < 0) unit_of_class[c] = 0;
  }
  for (std::size_t c = 0; c < plan.class_labels.size(); ++c) {
    if (unit_of_class[c] >= 0) {
      unit_of_class[c] = static_cast<int>(class_of_unit.size());
      class_of_unit.push_back(static_cast<int>(c));
    }
  }
  result.classes = class_of_unit.size();
  std::vector<int> unit_queries(class_of_unit.size(), 0);
  for (int clip : queries) ++unit_queries[unit_of_class[class_of[clip]]];
  const std::vector<std::vector<int>> counts =
      draw_movement_counts(static_cast<int>(class_of_unit.size()), result.bootstrap, result.seed);

  for (std::size_t r = 0; r < names.size(); ++r) {
    std::vector<double> precision(class_of_unit.size(), 0.0);
    std::vector<double> recall(class_of_unit.size(), 0.0);
    std::vector<double> ap(class_of_unit.size(), 0.0);
    for (std::size_t q = 0; q < queries.size(); ++q) {
      const int u = unit_of_class[class_of[queries[q]]];
      precision[u] += scores[q][r].precision;
      recall[u] += scores[q][r].recall;
      ap[u] += scores[q][r].average_precision;
    }
    RankingRetrieval ranking;
    ranking.name = names[r];
    ranking.precision = bootstrapped(precision, unit_queries, counts);
    ranking.recall = bootstrapped(recall, unit_queries, counts);
    ranking.map = bootstrapped(ap, unit_queries, counts);
    for (std::size_t u = 0; u < class_of_unit.size(); ++u) {
      const int c = class_of_unit[u];
      const double n = unit_queries[u];
      ranking.classes.push_back({plan.class_labels[c], work.class_size[c], unit_queries[u],
                                 precision[u] / n, recall[u] / n, ap[u] / n});
    }
    result.rankings.push_back(std::move(ranking));
  }
  return result;
}

RetrievalResult run_retrieval(const RetrievalRequest& request, const RetrievalProgress* progress) {
  const auto start = std::chrono::steady_clock::now();
  throw_if_invalid(request.validate());
  const SearchIndex index(request.index);
  const RetrievalPlan plan = plan_retrieval(request, index);
  const std::vector<QueryRetrieval> scores = score_retrieval_queries(
      plan.work, index, 0, plan.work.queries.size(), request.threads, progress);
  RetrievalResult result = finish_retrieval(plan, scores);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace motionsim

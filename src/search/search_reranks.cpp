// search_library_reranks: one distance stage, every rerank metric scored on
// it (see the header).

#include "motionsim/search/search_reranks.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <optional>

#include "motionsim/core/error.h"
#include "search/clip_engine.h"
#include "search/rerank.h"
#include "search/search_engine.h"

namespace motionsim {

RerankedSearch search_library_reranks(const ClipView& query, const SearchLibrary& library,
                                      const SearchOptions& options,
                                      std::span<const Metric> metrics) {
  const auto start = std::chrono::steady_clock::now();
  if (options.mode != SearchMode::kClip)
    throw_invalid_argument("search_library_reranks: clip mode only, not subsequence");
  if (options.rerank)
    throw_invalid_argument("search_library_reranks: give the metrics, not options.rerank");
  for (const Metric& metric : metrics) {
    if (!metric.is_correlation())
      throw_invalid_argument("a rerank metric must be a correlation, got " + metric.name());
  }
  detail::check_search_inputs(query, library.clips(), options);
  for (const Metric& metric : metrics) detail::check_euler(query, metric);

  RerankedSearch out;
  const std::size_t capacity = static_cast<std::size_t>(shortlist_size(options));
  std::optional<detail::clip_mode::ClipEngine> engine;
  detail::run_in_arena(options.threads, [&] { engine.emplace(query, library, options); });
  engine->keep_alignments();  // the shortlist's paths, for its scoring below
  for (const detail::clip_mode::Ranked& r : engine->run(capacity, out.stats)) {
    out.shortlist.push_back(
        {r.clip, 0, library.clip(r.clip).frame_count - 1, r.distance, std::nullopt});
  }

  // scores[r][m]: metric m of shortlisted clip r (each clip aligned once).
  const PoseTrack query_track = clip_track(query);
  // The query's series and sort orders once, not once per shortlisted clip.
  const std::optional<ScoringClip> query_scoring =
      metrics.empty() ? std::nullopt
                      : std::optional<ScoringClip>(std::in_place, query_track, metrics);
  std::vector<std::vector<double>> scores(out.shortlist.size());
  detail::run_in_arena(options.threads, [&] {
    tbb::parallel_for(std::size_t{0}, out.shortlist.size(), [&](std::size_t r) {
      const int c = out.shortlist[r].clip;
      scores[r] = detail::correlations_of(library.features(c), engine->alignment(c), query_track,
                                          metrics, query_scoring ? &*query_scoring : nullptr);
    });
  });
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    std::vector<SearchMatch> list = out.shortlist;
    for (std::size_t r = 0; r < list.size(); ++r) list[r].score = scores[r][m];
    detail::sort_by_rerank_score(list);
    if (list.size() > static_cast<std::size_t>(options.k)) list.resize(options.k);
    out.reranked.push_back(std::move(list));
  }
  out.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace motionsim

// Clip mode's entry points: search_library (both modes start here), the
// plain distance of one clip, and the cascade's bounds for the tests.

#include <chrono>
#include <optional>

#include "motionsim/search/search.h"
#include "motionsim/search/search_reranks.h"
#include "search/band_cell_costs.h"
#include "search/clip_engine.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"
#include "warp/dtw_kernel.h"

namespace motionsim {

SearchResult search_library(const ClipView& query, std::span<const ClipView> library,
                            const SearchOptions& options) {
  return search_library(query, SearchLibrary(library), options);
}

SearchResult search_library(const ClipView& query, const SearchLibrary& library,
                            const SearchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  detail::check_search_inputs(query, library.clips(), options);
  SearchResult result;
  if (options.mode == SearchMode::kSubsequence) {
    result = detail::search_subsequences(query, library, options);
  } else if (options.rerank) {
    // The two-stage ranking is search_library_reranks' with one metric: one
    // path for the CLI's --rerank and the retrieval benchmark's 15.
    SearchOptions distance_stage = options;
    distance_stage.rerank.reset();
    RerankedSearch reranked =
        search_library_reranks(query, library, distance_stage, {&*options.rerank, 1});
    result.matches = std::move(reranked.reranked.front());
    result.stats = reranked.stats;
  } else {
    std::optional<detail::clip_mode::ClipEngine> engine;
    detail::run_in_arena(options.threads, [&] { engine.emplace(query, library, options); });
    for (const detail::clip_mode::Ranked& r : engine->run(options.k, result.stats)) {
      result.matches.push_back(
          {r.clip, 0, library.clip(r.clip).frame_count - 1, r.distance, std::nullopt});
    }
  }
  result.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace detail {
std::vector<double> clip_mode_bounds(const ClipView& query, const ClipView& library_clip,
                                     DtwCost by, std::optional<double> band,
                                     const ClipSummaries& summaries) {
  SearchOptions options;
  options.by = by;
  options.band = band;
  const ClipView clips[] = {library_clip};
  const ClipSummaries stored[] = {summaries};
  const SearchLibrary library(clips, stored);
  clip_mode::ClipEngine engine(query, library, options);
  return engine.bounds(0);
}
}  // namespace detail

DtwResult detail::plain_clip_dtw(const ClipView& library_clip, const ClipView& query, DtwCost by,
                                 std::optional<double> band) {
  const DtwBand geometry =
      make_dtw_band(library_clip.frame_count, query.frame_count, band, DtwOptions{}.max_cells);
  const DtwTargetColumns columns(by == DtwCost::kAngular ? query.rotations : query.positions,
                                 query.frame_count, query.joint_count, by);
  const std::vector<double> prepared = prepared_values(library_clip, by);
  const std::vector<double> cells = band_cells(geometry, columns, prepared);
  return run_dtw(geometry, BandCellCosts(geometry, cells.data()));
}

double clip_distance(const ClipView& library_clip, const ClipView& query, DtwCost by,
                     std::optional<double> band) {
  const DtwResult warp = detail::plain_clip_dtw(library_clip, query, by, band);
  return detail::aligned_distance(library_clip, query, warp.input_frame_of_target, by);
}

}  // namespace motionsim

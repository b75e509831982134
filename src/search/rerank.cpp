// The rerank stage (two-stage ranking): a correlation between the aligned
// library clip and the query, as `compare L Q --warp dtw --metric M` scores it.

#include "search/rerank.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/search/search.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"

namespace motionsim {
namespace detail {
void check_euler(const ClipView& clip, const Metric& metric) {
  if (metric.parameterisation() == Parameterisation::kEuler && !clip.has_euler()) {
    throw Error(ErrorKind::kIncompatible,
                std::string(clip.source_path.empty() ? clip.name : clip.source_path) +
                    ": the rerank metric " + metric.name() +
                    " needs authored Euler angles, which this clip does not have",
                {}, 0, "rerank");
  }
}

double correlation_of(const ClipView& library_clip, std::span<const int> alignment,
                      const PoseTrack& query_track, const Metric& metric) {
  return correlations_of(library_clip, alignment, query_track, {&metric, 1}).front();
}

std::vector<double> correlations_of(const ClipView& library_clip, std::span<const int> alignment,
                                    const PoseTrack& query_track, std::span<const Metric> metrics,
                                    const ScoringClip* query_scoring) {
  for (const Metric& metric : metrics) check_euler(library_clip, metric);
  PairScorer scorer(aligned_clip_track(library_clip, alignment, query_track.fps()), query_track,
                    nullptr, query_scoring);
  std::vector<double> scores;
  scores.reserve(metrics.size());
  for (const Metric& metric : metrics) scores.push_back(scorer.score(metric).score);
  return scores;
}

void sort_by_rerank_score(std::vector<SearchMatch>& matches) {
  std::stable_sort(matches.begin(), matches.end(), [](const SearchMatch& a, const SearchMatch& b) {
    const double x = *a.score;
    const double y = *b.score;
    if (std::isnan(y)) return !std::isnan(x);
    return x > y;
  });
}

}  // namespace detail

double rerank_score(const ClipView& library_clip, const ClipView& query, const Metric& metric,
                    DtwCost by, std::optional<double> band) {
  if (!metric.is_correlation())
    throw_invalid_argument("a rerank metric must be a correlation, got " + metric.name());
  detail::check_euler(query, metric);
  const DtwResult warp = detail::plain_clip_dtw(library_clip, query, by, band);
  return detail::correlation_of(library_clip, warp.input_frame_of_target, clip_track(query),
                                metric);
}

}  // namespace motionsim

// The rerank stage (two-stage ranking): a correlation between the aligned
// library clip and the query, as `compare L Q --warp dtw --metric M` scores it.

#include "search/rerank.h"

#include <string>

#include "motionsim/core/error.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/search/search.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"

namespace motionsim {
namespace detail {
namespace {

JointPairing flat_pairing(const ClipView& clip) {
  JointPairing pairing;
  for (int q = 0; q < clip.joint_count; ++q) {
    pairing.names.push_back(q < static_cast<int>(clip.joint_labels.size())
                                ? clip.joint_labels[q]
                                : "joint" + std::to_string(q));
    pairing.a.push_back(q + 1);
    pairing.b.push_back(q + 1);
  }
  return pairing;
}

}  // namespace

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
                      const Motion& query_motion, const ClipView& query, const Metric& metric) {
  check_euler(library_clip, metric);
  const Motion aligned = aligned_clip_motion(library_clip, alignment, query.fps);
  PairScorer scorer(aligned, query_motion, flat_pairing(query));
  return scorer.score(metric).score;
}

}  // namespace detail

double rerank_score(const ClipView& library_clip, const ClipView& query, const Metric& metric,
                    DtwCost by, std::optional<double> band) {
  if (!metric.is_correlation())
    throw_invalid_argument("a rerank metric must be a correlation, got " + metric.name());
  detail::check_euler(query, metric);
  const DtwResult warp = detail::plain_clip_dtw(library_clip, query, by, band);
  const Motion query_motion = clip_motion(query);
  return detail::correlation_of(library_clip, warp.input_frame_of_target, query_motion, query,
                                metric);
}

}  // namespace motionsim

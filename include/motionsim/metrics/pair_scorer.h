#pragma once
// Scoring one pair of equal-length clips with any of the 19 metrics.
//
// The scorer computes each intermediate (series per parameterisation,
// root-relative positions) once and reuses it for every metric asked.

#include <memory>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/metrics/scoring_clip.h"
#include "motionsim/rotation/pose_track.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim {

struct MetricScore {
  // Correlation: mean over all joint-axis series scores.
  // Distance: total distance / (joints x frames) (velocity: x (frames - 1)).
  double score = 0.0;
  // Per joint of the pairing: correlation, mean over the joint's axes;
  // distance, the joint's total over frames / frames (the evaluation
  // normalises these per joint across a data set).
  std::vector<double> per_joint;
};

class PairScorer {
 public:
  // Throws Error(kIncompatible) when frame counts differ or the pairing is empty.
  // `a` and `b` must outlive the scorer.
  PairScorer(const Motion& a, const Motion& b, JointPairing joints);
  // The same scores, reading a clip's own intermediates from its ScoringClip
  // instead of computing them (either may be null). A ScoringClip must be of
  // that very Motion (same object) and of the pairing's joints and root of
  // its side (Error(kInvalidArgument) otherwise), and must outlive the scorer.
  PairScorer(const Motion& a, const Motion& b, JointPairing joints, const ScoringClip* shared_a,
             const ScoringClip* shared_b);
  // Any two tracks of equal length and joint count, joint i of `a` paired
  // with joint i of `b` (what the rerank scores: an aligned search clip and
  // the query, neither a Motion). A ScoringClip must be of its side's very
  // samples (ScoringClip::describes). The tracks' owners must outlive the
  // scorer. The position, velocity and point-cloud distances need each
  // side's Motion: Error(kIncompatible) for a track of arrays.
  PairScorer(PoseTrack a, PoseTrack b, const ScoringClip* shared_a = nullptr,
             const ScoringClip* shared_b = nullptr);
  ~PairScorer();
  PairScorer(PairScorer&&) noexcept;

  MetricScore score(const Metric& metric);
  int frame_count() const;

 private:
  struct Cache;
  void start(PoseTrack a, PoseTrack b, const ScoringClip* shared_a, const ScoringClip* shared_b);
  std::unique_ptr<Cache> cache_;
};

}  // namespace motionsim

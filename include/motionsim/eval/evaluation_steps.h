#pragma once
// The evaluation of evaluation.h as separate steps, so that its expensive
// middle (aligning takes by DTW, scoring every pair) can run elsewhere and in
// pieces (motionsim.distributed sends batches of pairs to a Dask cluster)
// while the result stays exactly evaluate_takes's. evaluate_takes_each_utw
// is these steps run in one process:
//
//   1. plan_evaluation           movements, metrics, pair sets, clip names (reads no file)
//   2. load_motion, check_take   every take, with the selected joints
//      measured_take             cut down to the measured joints
//   3. duplicate_take_warnings   takes that hold identical motion data
//   4. EvaluationClips           the six DTW-aligned clips of each movement
//   5. score_evaluation_pairs    every metric on any subset of the pairs
//   6. finish_evaluation         the tests, from the scores of every pair
//   7. time_evaluation_metrics   Tables 2-3 on the first take pairs
//
// A pair's scores depend only on its two clips and an aligned clip only on
// its two takes, so batches scored anywhere, in any order and with any
// number of threads give the same numbers, and finish_evaluation the same
// tests.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/eval/evaluation.h"

namespace motionsim {

struct EvaluationPlan {
  std::vector<Movement> movements;
  std::vector<Movement> skipped_movements;  // the grouping's
  std::vector<EvaluationWarning> warnings;  // the grouping's
  std::vector<Metric> metrics;              // options.metrics, or all 19 in Table 1 order
  // Takes are numbered movement by movement, each movement's in design
  // order; with three takes per movement, take = movement * 3 + t.
  std::vector<std::string> take_paths;
  std::vector<TakeTriplet> triplets;  // each movement's movement_triplets, movement by movement
  PairSets sets;
  // Display name per clip: [triplet][clip] ("Walk_01", "Walk_01->Walk_02").
  std::vector<std::array<std::string, kClipsPerTriplet>> clip_names;

  int take_count() const { return static_cast<int>(take_paths.size()); }
  const std::string& take_path(int take) const {
    return take_paths.at(static_cast<std::size_t>(take));
  }
  // The take behind a take clip (ClipRef::clip 6..8).
  int take_of(const ClipRef& clip) const {
    return triplets[clip.triplet].takes[clip.clip - kAlignedPerTriplet];
  }
  // The input and target takes of an aligned clip (ClipRef::clip 0..5).
  std::pair<int, int> aligned_takes(const ClipRef& clip) const;
};

// Checks the options (EvaluationOptions::validate) and the grouping:
// Error(kInvalidArgument) for invalid options, Error(kIncompatible) with fewer than two
// movements.
EvaluationPlan plan_evaluation(const TakeGrouping& grouping, const EvaluationOptions& options);

// Checks that a loaded take has every selected joint (Error(kIncompatible)
// naming `path` otherwise) and returns the display names of the joints
// measured on it (those of take 0 are the evaluation's joint_names).
std::vector<std::string> check_take(const Motion& take, const EvaluationOptions& options,
                                    const std::string& path);

// The take as the warps and metrics read it: cut down to the measured
// joints and their chains (the same numbers with half the copying of a
// typical rig); nullopt when every joint is selected: the take itself is
// used ("all" pairs joints by name across rigs, so its joints depend on the
// pair). Both evaluate_takes and the Dask path score these.
std::optional<Motion> measured_take(const Motion& take, const EvaluationOptions& options,
                                    const std::string& path);

// The warning of the pairs of takes (take numbers, i < j) holding identical
// motion data (eval/duplicates.h), in the words evaluate_takes uses; none
// when there are none.
std::vector<EvaluationWarning> duplicate_take_warnings(
    const EvaluationPlan& plan, std::span<const std::pair<int, int>> duplicate_takes);

// The takes that the pairs `pairs` (indices into plan.sets.pairs) use,
// directly or through their aligned clips, in increasing order: what a
// batch of pairs must load.
std::vector<int> takes_of_pairs(const EvaluationPlan& plan, std::span<const int> pairs);

// The takes as a step borrows them: take number -> loaded take. Only the
// takes a step needs are asked for.
using TakeSource = std::function<const Motion&(int take)>;

// The clips of an evaluation's pairs: take clips are the takes themselves;
// aligned clip k of a triplet is its take spec.input_take DTW-aligned onto
// its take spec.target_take (aligned_clip_spec(k)), computed by align().
class EvaluationClips {
 public:
  EvaluationClips(const EvaluationPlan& plan, const EvaluationOptions& options, TakeSource takes);
  EvaluationClips(const EvaluationClips&) = delete;
  EvaluationClips& operator=(const EvaluationClips&) = delete;

  // Aligned clips (numbered triplet * 6 + k) that `pairs` (indices into
  // plan.sets.pairs) use, in increasing order.
  std::vector<int> aligned_clips_of(std::span<const int> pairs) const;
  // Computes the aligned clips `aligned` (as numbered above) that are not
  // computed yet, in parallel (oneTBB); `advance` is called once per clip.
  void align(std::span<const int> aligned, const std::function<void()>& advance = {});
  // A take, or an aligned clip already computed (a bug otherwise).
  const Motion& clip(const ClipRef& clip) const;

 private:
  const EvaluationPlan& plan_;
  const EvaluationOptions& options_;
  TakeSource takes_;
  std::vector<std::unique_ptr<Motion>> aligned_;
};

// Raw scores of a batch of pairs (PairScorer's score and per-joint values,
// before the per-joint normalisation of the tests).
struct PairScores {
  std::vector<std::vector<double>> raw;  // [metric][i], i-th pair of the batch
  std::vector<std::vector<std::vector<double>>>
      per_joint;  // [metric][i][joint]; empty for correlations
};

// Every metric of the plan on the pairs `pairs` (indices into
// plan.sets.pairs, any subset, any order), under UTW mode `mode` for
// unequal lengths. The clips must hold the aligned clips the pairs use.
// Runs the pairs in parallel; `advance` is called once per pair.
PairScores score_evaluation_pairs(const EvaluationPlan& plan, const EvaluationOptions& options,
                                  UtwMode mode, std::span<const int> pairs,
                                  const EvaluationClips& clips,
                                  const std::function<void()>& advance = {});

// The tests of every metric (overlap, MAP, bootstrap intervals, normality)
// from the scores of every pair of plan.sets.pairs, in that order. Fills the
// result but for what the other steps measure: warnings beyond the plan's,
// joint_names and joint_count (set here from `joint_names`), timing, and
// the seconds. Throws Error(kInvalidArgument) when the scores do not match the plan.
EvaluationResult finish_evaluation(const EvaluationPlan& plan, const EvaluationOptions& options,
                                   UtwMode mode, const PairScores& scores,
                                   const std::vector<std::string>& joint_names,
                                   EvaluationProgress* progress = nullptr);

// The takes the per-frame timing uses (none when timing is off).
std::vector<int> timing_takes(const EvaluationPlan& plan, const EvaluationOptions& options);

// Tables 2 and 3: each metric timed on the first options.timing_pairs take
// pairs (take 0 of a movement's first triplet with its take 1, then with its
// take 2, movement after movement),
// single-threaded on the calling thread; sets result.timing and
// result.timing_frames. Does nothing when timing is off.
void time_evaluation_metrics(EvaluationResult& result, const EvaluationPlan& plan,
                             const EvaluationOptions& options, const TakeSource& takes,
                             EvaluationProgress* progress = nullptr);

}  // namespace motionsim

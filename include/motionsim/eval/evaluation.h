#pragma once
// The whole evaluation of sections 4 and 5 of the paper: takes -> DTW
// aligned clips -> the four pair sets -> every metric on every pair ->
// per-joint normalisation of distances -> overlap and MAP tests with
// bootstrap confidence intervals, normality tests and per-frame timing.
//
// Results do not depend on the number of threads: every parallel stage
// writes into pre-sized slots by index and reduces in index order.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motionsim/core/request_problem.h"
#include "motionsim/eval/bootstrap.h"
#include "motionsim/eval/pair_sets.h"
#include "motionsim/eval/statistics.h"
#include "motionsim/eval/takes.h"
#include "motionsim/eval/warnings.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/metrics/timing.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim {

struct EvaluationOptions {
  std::vector<Metric> metrics;  // empty: all 19, in Table 1 order
  std::string take;  // FBX take (animation stack) to load from every file; empty: each file's first
  UtwMode utw = UtwMode::kSlerp;
  JointSelection joints;
  JointMapOverrides joint_overrides;
  DtwOptions dtw;
  int bootstrap = 1000;  // replicates; 0 turns the intervals off
  std::uint64_t seed = 1;
  // Per-frame timing of each metric (Tables 2 and 3) on a few pairs; off
  // for runs whose output must be byte-identical.
  bool measure_timing = true;
  int timing_pairs = 4;
  int timing_repeat = 3;

  // Every problem of these options, in their own terms (field names and
  // values); empty when they are valid.
  std::vector<RequestProblem> validate() const;
};

// Stage reports for a progress display: begin(stage, total) then advance().
struct EvaluationProgress {
  virtual ~EvaluationProgress() = default;
  virtual void begin(std::string_view stage, long total) = 0;
  virtual void advance(long steps = 1) = 0;
  virtual void end() {}
};

enum class Comparison : unsigned char {
  kAlignment,   // Aligned (more similar) vs Non-aligned
  kSimilarity,  // Similar (more similar) vs Dissimilar
};
std::string_view comparison_name(Comparison comparison);  // "alignment" / "similarity"
// The two sets compared: first the one expected to be more similar.
std::array<PairSet, 2> comparison_sets(Comparison comparison);

struct StatisticWithCi {
  double value = 0.0;
  ConfidenceInterval ci;  // NaN bounds without bootstrap
};

struct ComparisonResult {
  StatisticWithCi overlap;
  StatisticWithCi map;
  // Means of the scores of the two sets, and whether the set expected to be
  // more similar (Aligned, Similar) is so on average for this metric.
  double mean_first = 0.0;
  double mean_second = 0.0;
  bool expected_direction = true;
  // Bootstrap replicate values (empty without bootstrap), kept so means of
  // several metrics get intervals from the same resamples.
  std::vector<double> overlap_replicates;
  std::vector<double> map_replicates;
};

struct NormalityOfSet {
  NormalityResult shapiro_wilk;
  NormalityResult skew;
  NormalityResult kurtosis;
};

struct MetricResult {
  Metric metric = Metric::distance(DistanceKind::kAngular);
  std::array<ComparisonResult, 2> comparisons;  // by Comparison
  // Scores as the tests saw them, per set in PairSets::of(set) order:
  // correlations as computed; distances normalised per joint over the two
  // sets of that set's comparison (see docs/evaluation.md).
  std::array<std::vector<double>, 4> scores;
  // Raw scores (PairScorer's score) per distinct pair, PairSets::pairs order.
  std::vector<double> raw;
  std::array<NormalityOfSet, 4> normality;  // by PairSet
  const ComparisonResult& of(Comparison c) const { return comparisons[static_cast<int>(c)]; }
};

// Three takes of one movement: the paper's unit (pair_sets.h). `takes` are
// take numbers: takes are numbered movement by movement, each movement's in
// design order (Movement::takes).
struct TakeTriplet {
  int movement = 0;
  std::array<int, kTakesPerTriplet> takes{};
};

struct EvaluationResult {
  std::vector<Movement> movements;
  std::vector<Movement> skipped_movements;  // fewer than three takes
  std::vector<std::string> take_paths;      // by take number
  std::vector<TakeTriplet> triplets;
  PairSets sets;
  // Display name per clip: [triplet][clip] ("Walk_01", "Walk_01->Walk_02").
  std::vector<std::array<std::string, kClipsPerTriplet>> clip_names;
  std::vector<MetricResult> metrics;
  std::vector<MetricTiming> timing;                // empty when not measured
  int timing_frames = 0;                           // frames per pair timed, summed
  std::vector<std::string> warnings;               // one line per kind (EvaluationWarning::line)
  std::vector<EvaluationWarning> warning_details;  // the same, every name
  // Echo of the settings that shaped the numbers.
  UtwMode utw = UtwMode::kSlerp;
  int bootstrap = 0;
  std::uint64_t seed = 0;
  int joint_count = 0;
  std::vector<std::string> joint_names;
  double seconds = 0.0;  // wall time of the run
  // Wall time of each stage (loading, aligning, scoring, testing, timing).
  std::vector<std::pair<std::string, double>> stage_seconds;

  const std::string& clip_name(const ClipRef& clip) const {
    return clip_names[clip.triplet][clip.clip];
  }
};

// Groups the takes (see takes.h), loads them, checks for duplicates, aligns,
// scores and tests. Throws Error(kIncompatible) with fewer than two usable
// movements, and whatever loading or scoring throws.
EvaluationResult evaluate_takes(const TakeGrouping& grouping, const EvaluationOptions& options,
                                EvaluationProgress* progress = nullptr);

// The same evaluation under each UTW mode of `modes`, in that order
// (options.utw is ignored). The takes are loaded and DTW-aligned once; the
// modes differ only in how unequal-length pairs are resampled before
// scoring. Every mode uses the same bootstrap resamples, so its results are
// those evaluate_takes gives with that mode (apart from timing). Each
// result's `seconds` counts the shared stages once plus its own.
std::vector<EvaluationResult> evaluate_takes_each_utw(const TakeGrouping& grouping,
                                                      const EvaluationOptions& options,
                                                      std::span<const UtwMode> modes,
                                                      EvaluationProgress* progress = nullptr);

// The statistics part alone, on already computed raw scores (for tests and
// for re-running the tests on stored scores): `per_joint[pair][joint]` holds
// each distance metric's per-joint values (empty for correlations).
MetricResult test_metric(const Metric& metric, const PairSets& sets, std::span<const double> raw,
                         const std::vector<std::vector<double>>& per_joint,
                         const std::vector<std::vector<int>>& bootstrap_counts);

// Per-joint normalisation of section 4.5: for each joint, the mean of its
// distance over the pairs `members`; each pair's score is the mean over
// joints of distance / joint mean (joints whose mean is 0 everywhere are
// left out; with none left, the score is 0). Returns one score per member.
std::vector<double> normalise_per_joint(const std::vector<std::vector<double>>& per_joint,
                                        std::span<const int> members);

}  // namespace motionsim

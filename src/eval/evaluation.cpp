#include "motionsim/eval/evaluation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <exception>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "motionsim/core/error.h"
#include "motionsim/eval/duplicates.h"
#include "motionsim/io/load.h"
#include "motionsim/metrics/pair_scorer.h"

namespace motionsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Forwards to an optional progress display.
class Stage {
 public:
  Stage(EvaluationProgress* progress, std::string_view name, long total, EvaluationResult& result)
      : progress_(progress), name_(name), result_(result), start_(std::chrono::steady_clock::now()) {
    if (progress_) progress_->begin(name, total);
  }
  ~Stage() {
    if (progress_) progress_->end();
    result_.stage_seconds.emplace_back(name_,
                                       std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  Stage(const Stage&) = delete;
  Stage& operator=(const Stage&) = delete;
  void advance() {
    if (progress_) progress_->advance(1);
  }

 private:
  EvaluationProgress* progress_;
  std::string name_;
  EvaluationResult& result_;
  std::chrono::steady_clock::time_point start_;
};

NormalityOfSet normality_of(std::span<const double> scores) {
  return {shapiro_wilk(scores), dagostino_skew(scores), dagostino_kurtosis(scores)};
}

}  // namespace

std::string_view comparison_name(Comparison comparison) {
  return comparison == Comparison::kAlignment ? "alignment" : "similarity";
}

std::array<PairSet, 2> comparison_sets(Comparison comparison) {
  if (comparison == Comparison::kAlignment) return {PairSet::kAligned, PairSet::kNonAligned};
  return {PairSet::kSimilar, PairSet::kDissimilar};
}

std::vector<double> normalise_per_joint(const std::vector<std::vector<double>>& per_joint,
                                        std::span<const int> members) {
  std::vector<double> result(members.size(), 0.0);
  if (members.empty()) return result;
  const std::size_t joints = per_joint[members[0]].size();
  std::vector<double> joint_mean(joints, 0.0);
  for (int member : members) {
    for (std::size_t j = 0; j < joints; ++j) joint_mean[j] += per_joint[member][j];
  }
  int used = 0;
  for (std::size_t j = 0; j < joints; ++j) {
    joint_mean[j] /= static_cast<double>(members.size());
    if (joint_mean[j] != 0.0) ++used;  // a joint that never differs carries no information
  }
  if (used == 0) return result;
  for (std::size_t i = 0; i < members.size(); ++i) {
    double sum = 0.0;
    for (std::size_t j = 0; j < joints; ++j) {
      if (joint_mean[j] != 0.0) sum += per_joint[members[i]][j] / joint_mean[j];
    }
    result[i] = sum / used;
  }
  return result;
}

MetricResult test_metric(const Metric& metric, const PairSets& sets, std::span<const double> raw,
                         const std::vector<std::vector<double>>& per_joint,
                         const std::vector<std::vector<int>>& bootstrap_counts) {
  MetricResult result;
  result.metric = metric;
  result.raw.assign(raw.begin(), raw.end());
  for (Comparison comparison : {Comparison::kAlignment, Comparison::kSimilarity}) {
    const auto [first, second] = comparison_sets(comparison);
    const std::vector<int>& first_members = sets.of(first);
    const std::vector<int>& second_members = sets.of(second);
    std::vector<int> members = first_members;
    members.insert(members.end(), second_members.begin(), second_members.end());

    std::vector<double> scores;
    const bool normalise = metric.is_distance() && !per_joint.empty() && !members.empty() &&
                           !per_joint[members[0]].empty();
    if (normalise) {
      scores = normalise_per_joint(per_joint, members);
    } else {
      for (int member : members) scores.push_back(raw[member]);
    }
    const std::span<const double> all(scores);
    const std::span<const double> a = all.first(first_members.size());
    const std::span<const double> b = all.subspan(first_members.size());
    result.scores[static_cast<int>(first)].assign(a.begin(), a.end());
    result.scores[static_cast<int>(second)].assign(b.begin(), b.end());
    result.normality[static_cast<int>(first)] = normality_of(a);
    result.normality[static_cast<int>(second)] = normality_of(b);

    ComparisonResult& out = result.comparisons[static_cast<int>(comparison)];
    out.overlap.value = overlap_probability(a, b);
    out.map.value = mean_average_precision(a, b);
    out.mean_first = mean(a);
    out.mean_second = mean(b);
    out.expected_direction = metric.higher_is_more_similar() ? out.mean_first > out.mean_second
                                                             : out.mean_first < out.mean_second;
    out.overlap.ci = {kNaN, kNaN};
    out.map.ci = {kNaN, kNaN};
    if (!bootstrap_counts.empty()) {
      auto movements_of = [&](const std::vector<int>& set_members) {
        std::vector<std::pair<int, int>> movements;
        movements.reserve(set_members.size());
        for (int member : set_members) {
          movements.emplace_back(sets.pairs[member].a.movement, sets.pairs[member].b.movement);
        }
        return movements;
      };
      const auto a_movements = movements_of(first_members);
      const auto b_movements = movements_of(second_members);
      const BootstrapPool pool = make_bootstrap_pool(a, a_movements, b, b_movements);
      BootstrapReplicates replicates = bootstrap_statistics(pool, bootstrap_counts);
      out.overlap.ci = percentile_interval(replicates.overlap);
      out.map.ci = percentile_interval(replicates.map);
      out.overlap_replicates = std::move(replicates.overlap);
      out.map_replicates = std::move(replicates.map);
    }
  }
  return result;
}

namespace {

// Stages 5-7 of one UTW mode on the shared clips: scores, tests, timing.
void score_and_test(EvaluationResult& result, UtwMode mode, const std::vector<Metric>& metrics,
                    const std::vector<std::vector<int>>& counts, const EvaluationOptions& options,
                    const std::function<const Motion&(const ClipRef&)>& clip,
                    const std::vector<std::unique_ptr<Motion>>& takes, EvaluationProgress* progress) {
  result.utw = mode;
  const int movement_count = static_cast<int>(result.movements.size());
  // 5. Every metric on every distinct pair, UTW first where lengths differ.
  const std::size_t pair_count = result.sets.pairs.size();
  const std::size_t metric_count = metrics.size();
  std::vector<std::vector<double>> raw(metric_count, std::vector<double>(pair_count, 0.0));
  std::vector<std::vector<std::vector<double>>> per_joint(metric_count);
  for (std::size_t k = 0; k < metric_count; ++k) {
    if (metrics[k].is_distance()) per_joint[k].resize(pair_count);
  }
  {
    Stage stage(progress, "scoring pairs", static_cast<long>(pair_count), result);
    tbb::parallel_for(std::size_t{0}, pair_count, [&](std::size_t p) {
      const ClipPair& pair = result.sets.pairs[p];
      const Motion& a = clip(pair.a);
      const Motion& b = clip(pair.b);
      std::optional<Motion> resampled;
      if (a.frame_count() != b.frame_count()) resampled = resample_uniform(a, b.frame_count(), mode);
      const Motion& a_used = resampled ? *resampled : a;
      PairScorer scorer(a_used, b, pair_joints(a_used.skeleton(), b.skeleton(), options.joints, options.joint_overrides));
      for (std::size_t k = 0; k < metric_count; ++k) {
        MetricScore score = scorer.score(metrics[k]);
        raw[k][p] = score.score;
        if (metrics[k].is_distance()) per_joint[k][p] = std::move(score.per_joint);
      }
      stage.advance();
    });
  }

  // 6. Tests, with the same bootstrap resamples for every metric (and every
  // UTW mode).
  result.metrics.resize(metric_count);
  {
    Stage stage(progress, options.bootstrap > 0 ? "testing (bootstrap)" : "testing", static_cast<long>(metric_count), result);
    tbb::parallel_for(std::size_t{0}, metric_count, [&](std::size_t k) {
      result.metrics[k] = test_metric(metrics[k], result.sets, raw[k], per_joint[k], counts);
      stage.advance();
    });
  }

  // 7. Per-frame timing (Tables 2 and 3) on the first take pairs, one at a
  // time on this thread, after the parallel work so nothing competes.
  if (options.measure_timing && options.timing_pairs > 0) {
    Stage stage(progress, "timing metrics", options.timing_pairs, result);
    std::vector<double> mean_total(metric_count, 0.0), min_total(metric_count, 0.0);
    int frames = 0;
    for (int i = 0; i < options.timing_pairs; ++i) {
      const int m = i % movement_count;
      const int other = (i / movement_count) % 2 + 1;  // t0 with t1, then t0 with t2
      const Motion& b = *takes[m * kTakesPerMovement];
      const Motion& a_full = *takes[m * kTakesPerMovement + other];
      std::optional<Motion> resampled;
      if (a_full.frame_count() != b.frame_count()) resampled = resample_uniform(a_full, b.frame_count(), mode);
      const Motion& a = resampled ? *resampled : a_full;
      const JointPairing joints = pair_joints(a.skeleton(), b.skeleton(), options.joints, options.joint_overrides);
      const std::vector<MetricTiming> timing = time_metrics(a, b, joints, metrics, options.timing_repeat);
      for (std::size_t k = 0; k < metric_count; ++k) {
        mean_total[k] += timing[k].mean_us_per_frame * b.frame_count();
        min_total[k] += timing[k].min_us_per_frame * b.frame_count();
      }
      frames += b.frame_count();
      stage.advance();
    }
    result.timing_frames = frames;
    for (std::size_t k = 0; k < metric_count; ++k) {
      result.timing.push_back({metrics[k], mean_total[k] / frames, min_total[k] / frames});
    }
  }
}

}  // namespace

EvaluationResult evaluate_takes(const TakeGrouping& grouping, const EvaluationOptions& options,
                                EvaluationProgress* progress) {
  const UtwMode modes[] = {options.utw};
  return std::move(evaluate_takes_each_utw(grouping, options, modes, progress).front());
}

std::vector<EvaluationResult> evaluate_takes_each_utw(const TakeGrouping& grouping, const EvaluationOptions& options,
                                                      std::span<const UtwMode> modes, EvaluationProgress* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (modes.empty()) throw_usage("evaluate: no UTW mode given");
  // `result` holds what every mode shares (takes, warnings, pair sets, the
  // loading and DTW stages); each mode's result starts as a copy of it.
  EvaluationResult result;
  result.movements = grouping.movements;
  result.warnings = grouping.warnings;
  result.bootstrap = options.bootstrap;
  result.seed = options.seed;
  const int movement_count = static_cast<int>(result.movements.size());
  if (movement_count < 2) {
    throw_incompatible("evaluate needs at least two movements of three takes each; found " +
                       std::to_string(movement_count));
  }
  if (options.bootstrap < 0) throw_usage("--bootstrap must be 0 or more");
  const std::vector<Metric> metrics =
      options.metrics.empty() ? std::vector<Metric>(Metric::all().begin(), Metric::all().end()) : options.metrics;

  // 1. Load every take, in parallel. The error reported for bad files is the
  // first file's in take order, whatever the threads' timing.
  const int take_count = movement_count * kTakesPerMovement;
  std::vector<std::unique_ptr<Motion>> takes(static_cast<std::size_t>(take_count));
  {
    Stage stage(progress, "loading takes", take_count, result);
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(take_count));
    const LoadOptions load_options{options.take};
    tbb::parallel_for(0, take_count, [&](int t) {
      const std::string& path = result.movements[t / kTakesPerMovement].takes[t % kTakesPerMovement];
      try {
        takes[t] = std::make_unique<Motion>(load_motion(path, load_options));
      } catch (...) {
        errors[t] = std::current_exception();
      }
      stage.advance();
    });
    for (const std::exception_ptr& error : errors) {
      if (error) std::rethrow_exception(error);
    }
  }
  // Every take must have the selected joints; check here so that the error
  // names the take's file rather than a pair.
  for (int t = 0; t < take_count; ++t) {
    select_joints(takes[t]->skeleton(), options.joints, options.joint_overrides,
                  result.movements[t / kTakesPerMovement].takes[t % kTakesPerMovement]);
  }
  result.clip_names.resize(movement_count);
  for (int m = 0; m < movement_count; ++m) {
    std::array<std::string, kTakesPerMovement> names;
    for (int t = 0; t < kTakesPerMovement; ++t) names[t] = stem(result.movements[m].takes[t]);
    for (int t = 0; t < kTakesPerMovement; ++t) result.clip_names[m][take_clip(t)] = names[t];
    for (int k = 0; k < kAlignedPerMovement; ++k) {
      const AlignedClipSpec spec = aligned_clip_spec(k);
      result.clip_names[m][k] = names[spec.input_take] + "->" + names[spec.target_take];
    }
  }

  // 2. Duplicated takes (identical motion data) bias the sets: say so.
  {
    std::vector<const Motion*> pointers;
    for (const auto& take : takes) pointers.push_back(take.get());
    for (const auto& [i, j] : find_duplicate_motions(pointers)) {
      result.warnings.push_back("takes " + stem(result.movements[i / 3].takes[i % 3]) + " and " +
                                stem(result.movements[j / 3].takes[j % 3]) +
                                " hold identical motion data: their pairs score as identical");
    }
  }

  // 3. DTW: each take aligned onto each other take of its movement.
  const int aligned_count = movement_count * kAlignedPerMovement;
  std::vector<std::unique_ptr<Motion>> aligned(static_cast<std::size_t>(aligned_count));
  {
    Stage stage(progress, "aligning (DTW)", aligned_count, result);
    tbb::parallel_for(0, aligned_count, [&](int index) {
      const int m = index / kAlignedPerMovement;
      const AlignedClipSpec spec = aligned_clip_spec(index % kAlignedPerMovement);
      const Motion& input = *takes[m * kTakesPerMovement + spec.input_take];
      const Motion& target = *takes[m * kTakesPerMovement + spec.target_take];
      const JointPairing joints =
          pair_joints(input.skeleton(), target.skeleton(), options.joints, options.joint_overrides);
      const DtwResult warp = dynamic_time_warp(input, target, joints, options.dtw);
      aligned[index] = std::make_unique<Motion>(apply_time_warp(input, warp, target.fps()));
      stage.advance();
    });
  }
  auto clip = [&](const ClipRef& ref) -> const Motion& {
    if (is_take_clip(ref.clip)) return *takes[ref.movement * kTakesPerMovement + (ref.clip - kAlignedPerMovement)];
    return *aligned[ref.movement * kAlignedPerMovement + ref.clip];
  };

  // 4. The pair sets and the joints every pair is scored on.
  result.sets = build_pair_sets(movement_count);
  {
    const JointPairing first_joints = pair_joints(takes[0]->skeleton(), takes[0]->skeleton(), options.joints,
                                                  options.joint_overrides);
    result.joint_count = first_joints.size();
    result.joint_names = first_joints.names;
  }
  const double shared_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<std::vector<int>> counts = draw_movement_counts(movement_count, options.bootstrap, options.seed);

  std::vector<EvaluationResult> results;
  for (const UtwMode mode : modes) {
    const auto mode_start = std::chrono::steady_clock::now();
    results.push_back(result);
    score_and_test(results.back(), mode, metrics, counts, options, clip, takes, progress);
    results.back().seconds =
        shared_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - mode_start).count();
  }
  return results;
}

}  // namespace motionsim

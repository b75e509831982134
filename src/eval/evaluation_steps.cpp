#include "motionsim/eval/evaluation_steps.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <filesystem>
#include <optional>

#include "eval/evaluation_stage.h"
#include "motionsim/core/error.h"
#include "motionsim/core/motion_subset.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/metrics/scoring_clip.h"

namespace motionsim {
namespace {

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Timed pair i: take 0 of a movement's first triplet with its take 1, then
// with its take 2, movement after movement. Returns (b, a): a is resampled
// onto b.
std::pair<int, int> timing_pair(const EvaluationPlan& plan, int i) {
  const int movement_count = static_cast<int>(plan.movements.size());
  const int m = i % movement_count;
  const int other = (i / movement_count) % 2 + 1;  // t0 with t1, then t0 with t2
  std::size_t first = 0;
  while (plan.triplets[first].movement != m) ++first;
  const TakeTriplet& triplet = plan.triplets[first];
  return {triplet.takes[0], triplet.takes[other]};
}

}  // namespace

std::pair<int, int> EvaluationPlan::aligned_takes(const ClipRef& clip) const {
  const AlignedClipSpec spec = aligned_clip_spec(clip.clip);
  const TakeTriplet& triplet = triplets[clip.triplet];
  return {triplet.takes[spec.input_take], triplet.takes[spec.target_take]};
}

EvaluationPlan plan_evaluation(const TakeGrouping& grouping, const EvaluationOptions& options) {
  throw_if_invalid(options.validate());
  EvaluationPlan plan;
  plan.movements = grouping.movements;
  plan.skipped_movements = grouping.skipped_movements;
  plan.warnings = grouping.warnings;
  const int movement_count = static_cast<int>(plan.movements.size());
  if (movement_count < 2) {
    throw_incompatible("evaluate needs at least two movements of three takes or more; found " +
                       std::to_string(movement_count));
  }
  plan.metrics = options.metrics.empty()
                     ? std::vector<Metric>(Metric::all().begin(), Metric::all().end())
                     : options.metrics;
  std::vector<int> triplet_movement;
  for (int m = 0; m < movement_count; ++m) {
    const Movement& movement = plan.movements[m];
    if (movement.takes.size() < kTakesPerTriplet) {
      throw_invalid_argument("movement " + movement.name + " has " +
                             std::to_string(movement.takes.size()) +
                             " takes; an evaluation needs at least three per movement");
    }
    const int first = plan.take_count();
    plan.take_paths.insert(plan.take_paths.end(), movement.takes.begin(), movement.takes.end());
    for (const auto& local : movement_triplets(static_cast<int>(movement.takes.size()))) {
      TakeTriplet triplet{m, {}};
      for (int t = 0; t < kTakesPerTriplet; ++t) triplet.takes[t] = first + local[t];
      plan.triplets.push_back(triplet);
      triplet_movement.push_back(m);
    }
  }
  plan.sets = build_pair_sets(triplet_movement);
  plan.clip_names.resize(plan.triplets.size());
  for (std::size_t i = 0; i < plan.triplets.size(); ++i) {
    std::array<std::string, kTakesPerTriplet> names;
    for (int t = 0; t < kTakesPerTriplet; ++t)
      names[t] = stem(plan.take_path(plan.triplets[i].takes[t]));
    for (int t = 0; t < kTakesPerTriplet; ++t) plan.clip_names[i][take_clip(t)] = names[t];
    for (int k = 0; k < kAlignedPerTriplet; ++k) {
      const AlignedClipSpec spec = aligned_clip_spec(k);
      plan.clip_names[i][k] = names[spec.input_take] + "->" + names[spec.target_take];
    }
  }
  return plan;
}

std::vector<std::string> check_take(const Motion& take, const EvaluationOptions& options,
                                    const std::string& path) {
  select_joints(take.skeleton(), options.joints, options.joint_overrides, path);
  return pair_joints(take.skeleton(), take.skeleton(), options.joints, options.joint_overrides)
      .names;
}

std::optional<Motion> measured_take(const Motion& take, const EvaluationOptions& options,
                                    const std::string& path) {
  if (selects_every_joint(options.joints)) return std::nullopt;
  const JointSubset subset =
      select_joints(take.skeleton(), options.joints, options.joint_overrides, path);
  std::vector<int> needed = subset.index;
  needed.push_back(subset.root);
  return keep_joint_chains(take, needed);
}

std::vector<EvaluationWarning> duplicate_take_warnings(
    const EvaluationPlan& plan, std::span<const std::pair<int, int>> duplicate_takes) {
  std::vector<EvaluationWarning> warnings;
  for (const auto& [i, j] : duplicate_takes) {
    add_warning(warnings, "duplicate-takes",
                "takes {} hold identical motion data: their pairs score as identical",
                "pairs of takes hold identical motion data (their pairs score as identical)",
                stem(plan.take_path(i)) + " and " + stem(plan.take_path(j)));
  }
  return warnings;
}

std::vector<int> takes_of_pairs(const EvaluationPlan& plan, std::span<const int> pairs) {
  std::vector<int> takes;
  for (int p : pairs) {
    const ClipPair& pair = plan.sets.pairs.at(static_cast<std::size_t>(p));
    for (const ClipRef& ref : {pair.a, pair.b}) {
      if (is_take_clip(ref.clip)) {
        takes.push_back(plan.take_of(ref));
      } else {
        const auto [input, target] = plan.aligned_takes(ref);
        takes.push_back(input);
        takes.push_back(target);
      }
    }
  }
  std::sort(takes.begin(), takes.end());
  takes.erase(std::unique(takes.begin(), takes.end()), takes.end());
  return takes;
}

EvaluationClips::EvaluationClips(const EvaluationPlan& plan, const EvaluationOptions& options,
                                 TakeSource takes)
    : plan_(plan),
      options_(options),
      takes_(std::move(takes)),
      aligned_(plan.triplets.size() * kAlignedPerTriplet) {}

std::vector<int> EvaluationClips::aligned_clips_of(std::span<const int> pairs) const {
  std::vector<int> out;
  for (int p : pairs) {
    const ClipPair& pair = plan_.sets.pairs.at(static_cast<std::size_t>(p));
    for (const ClipRef& ref : {pair.a, pair.b}) {
      if (!is_take_clip(ref.clip)) out.push_back(ref.triplet * kAlignedPerTriplet + ref.clip);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void EvaluationClips::align(std::span<const int> aligned, const std::function<void()>& advance) {
  std::vector<int> missing;
  for (int index : aligned) {
    if (index < 0 || index >= static_cast<int>(aligned_.size())) {
      throw_invalid_argument("aligned clip " + std::to_string(index) + " out of range");
    }
    if (!aligned_[index]) missing.push_back(index);
  }
  tbb::parallel_for(std::size_t{0}, missing.size(), [&](std::size_t i) {
    const int index = missing[i];
    const auto [input_take, target_take] =
        plan_.aligned_takes({index / kAlignedPerTriplet, index % kAlignedPerTriplet});
    const Motion& input = takes_(input_take);
    const Motion& target = takes_(target_take);
    const JointPairing joints =
        pair_joints(input.skeleton(), target.skeleton(), options_.joints, options_.joint_overrides);
    const DtwResult warp = dynamic_time_warp(input, target, joints, options_.dtw);
    aligned_[index] = std::make_unique<Motion>(apply_time_warp(input, warp, target.fps()));
    if (advance) advance();
  });
}

const Motion& EvaluationClips::clip(const ClipRef& ref) const {
  if (is_take_clip(ref.clip)) return takes_(plan_.take_of(ref));
  const std::unique_ptr<Motion>& aligned = aligned_[ref.triplet * kAlignedPerTriplet + ref.clip];
  assert(aligned && "EvaluationClips::align must compute an aligned clip before it is used");
  return *aligned;
}

PairScores score_evaluation_pairs(const EvaluationPlan& plan, const EvaluationOptions& options,
                                  UtwMode mode, std::span<const int> pairs,
                                  const EvaluationClips& clips,
                                  const std::function<void()>& advance) {
  const std::size_t count = pairs.size();
  const std::size_t metric_count = plan.metrics.size();
  for (int p : pairs) {
    if (p < 0 || static_cast<std::size_t>(p) >= plan.sets.pairs.size()) {
      throw_invalid_argument("pair " + std::to_string(p) + " out of range (" +
                             std::to_string(plan.sets.pairs.size()) + " pairs)");
    }
  }
  PairScores out;
  out.raw.assign(metric_count, std::vector<double>(count, 0.0));
  out.per_joint.resize(metric_count);
  for (std::size_t k = 0; k < metric_count; ++k) {
    if (plan.metrics[k].is_distance()) out.per_joint[k].resize(count);
  }
  // A clip scored as it is (every b, and an a of b's length) is in up to
  // 54 pairs: its own series, ranks and positions are computed once, in a
  // ScoringClip, rather than once per pair. Resampled clips are per pair.
  // The pairs within one triplet are scored a chunk of triplets at a time,
  // then the pairs across triplets (which use only each triplet's first two
  // takes): only one chunk's ScoringClips are held at once, so memory stays
  // that of a few dozen triplets however large the library. Shared or not,
  // a pair's scores are the same bit for bit.
  constexpr int kTripletsPerChunk = 32;
  const int triplet_chunks =
      (static_cast<int>(plan.triplets.size()) + kTripletsPerChunk - 1) / kTripletsPerChunk;
  std::vector<std::vector<std::size_t>> chunks(static_cast<std::size_t>(triplet_chunks) + 1);
  for (std::size_t i = 0; i < count; ++i) {
    const ClipPair& pair = plan.sets.pairs[pairs[i]];
    chunks[pair.a.triplet == pair.b.triplet ? pair.a.triplet / kTripletsPerChunk : triplet_chunks]
        .push_back(i);
  }
  const auto slot_of = [](const ClipRef& ref) { return ref.triplet * kClipsPerTriplet + ref.clip; };
  std::vector<std::unique_ptr<ScoringClip>> shared(plan.triplets.size() * kClipsPerTriplet);
  std::vector<char> wanted(shared.size(), 0);
  // A ScoringClip serves a pair when the pairing picked the same joints for that clip.
  const auto usable = [](const ScoringClip* clip, const Motion& motion,
                         const std::vector<int>& joints, int root) {
    return clip && clip->describes(motion, joints, root) ? clip : nullptr;
  };
  for (const std::vector<std::size_t>& chunk : chunks) {
    std::vector<ClipRef> to_share;
    for (std::size_t i : chunk) {
      const ClipPair& pair = plan.sets.pairs[pairs[i]];
      const bool same_length = clips.clip(pair.a).frame_count() == clips.clip(pair.b).frame_count();
      const auto want = [&](const ClipRef& ref) {
        if (wanted[slot_of(ref)]) return;
        wanted[slot_of(ref)] = 1;
        to_share.push_back(ref);
      };
      if (same_length) want(pair.a);
      want(pair.b);
    }
    tbb::parallel_for(std::size_t{0}, to_share.size(), [&](std::size_t i) {
      const Motion& motion = clips.clip(to_share[i]);
      JointPairing own = pair_joints(motion.skeleton(), motion.skeleton(), options.joints,
                                     options.joint_overrides);
      shared[slot_of(to_share[i])] =
          std::make_unique<ScoringClip>(motion, std::move(own.a), own.root_a, plan.metrics);
    });
    tbb::parallel_for(std::size_t{0}, chunk.size(), [&](std::size_t c) {
      const std::size_t i = chunk[c];
      const ClipPair& pair = plan.sets.pairs[pairs[i]];
      const Motion& a = clips.clip(pair.a);
      const Motion& b = clips.clip(pair.b);
      std::optional<Motion> resampled;
      if (a.frame_count() != b.frame_count())
        resampled = resample_uniform(a, b.frame_count(), mode);
      const Motion& a_used = resampled ? *resampled : a;
      JointPairing joints =
          pair_joints(a_used.skeleton(), b.skeleton(), options.joints, options.joint_overrides);
      const ScoringClip* shared_a =
          usable(shared[slot_of(pair.a)].get(), a_used, joints.a, joints.root_a);
      const ScoringClip* shared_b =
          usable(shared[slot_of(pair.b)].get(), b, joints.b, joints.root_b);
      PairScorer scorer(a_used, b, std::move(joints), shared_a, shared_b);
      for (std::size_t k = 0; k < metric_count; ++k) {
        MetricScore score = scorer.score(plan.metrics[k]);
        out.raw[k][i] = score.score;
        if (plan.metrics[k].is_distance()) out.per_joint[k][i] = std::move(score.per_joint);
      }
      if (advance) advance();
    });
    for (const ClipRef& ref : to_share) {
      shared[slot_of(ref)].reset();
      wanted[slot_of(ref)] = 0;
    }
  }
  return out;
}

EvaluationResult finish_evaluation(const EvaluationPlan& plan, const EvaluationOptions& options,
                                   UtwMode mode, const PairScores& scores,
                                   const std::vector<std::string>& joint_names,
                                   EvaluationProgress* progress) {
  const std::size_t pair_count = plan.sets.pairs.size();
  const std::size_t metric_count = plan.metrics.size();
  bool matches = scores.raw.size() == metric_count && scores.per_joint.size() == metric_count;
  for (std::size_t k = 0; matches && k < metric_count; ++k) {
    matches = scores.raw[k].size() == pair_count &&
              scores.per_joint[k].size() == (plan.metrics[k].is_distance() ? pair_count : 0);
  }
  if (!matches) {
    throw_invalid_argument("finish_evaluation: the scores do not cover the plan's " +
                           std::to_string(metric_count) + " metrics x " +
                           std::to_string(pair_count) + " pairs");
  }
  EvaluationResult result;
  result.movements = plan.movements;
  result.skipped_movements = plan.skipped_movements;
  result.take_paths = plan.take_paths;
  result.triplets = plan.triplets;
  result.sets = plan.sets;
  result.clip_names = plan.clip_names;
  result.warning_details = plan.warnings;
  result.warnings = warning_lines(plan.warnings);
  result.utw = mode;
  result.bootstrap = options.bootstrap;
  result.seed = options.seed;
  result.joint_names = joint_names;
  result.joint_count = static_cast<int>(joint_names.size());

  // The same bootstrap resamples for every metric (and every UTW mode).
  const std::vector<std::vector<int>> counts = draw_movement_counts(
      static_cast<int>(plan.movements.size()), options.bootstrap, options.seed);
  result.metrics.resize(metric_count);
  detail::EvaluationStage stage(progress, options.bootstrap > 0 ? "testing (bootstrap)" : "testing",
                                static_cast<long>(metric_count), result.stage_seconds);
  tbb::parallel_for(std::size_t{0}, metric_count, [&](std::size_t k) {
    result.metrics[k] =
        test_metric(plan.metrics[k], plan.sets, scores.raw[k], scores.per_joint[k], counts);
    stage.advance();
  });
  return result;
}

std::vector<int> timing_takes(const EvaluationPlan& plan, const EvaluationOptions& options) {
  std::vector<int> takes;
  if (!options.measure_timing) return takes;
  for (int i = 0; i < options.timing_pairs; ++i) {
    const auto [b, a] = timing_pair(plan, i);
    takes.push_back(b);
    takes.push_back(a);
  }
  std::sort(takes.begin(), takes.end());
  takes.erase(std::unique(takes.begin(), takes.end()), takes.end());
  return takes;
}

void time_evaluation_metrics(EvaluationResult& result, const EvaluationPlan& plan,
                             const EvaluationOptions& options, const TakeSource& takes,
                             EvaluationProgress* progress) {
  if (!options.measure_timing || options.timing_pairs <= 0) return;
  const std::size_t metric_count = plan.metrics.size();
  detail::EvaluationStage stage(progress, "timing metrics", options.timing_pairs,
                                result.stage_seconds);
  std::vector<double> mean_total(metric_count, 0.0), min_total(metric_count, 0.0);
  int frames = 0;
  for (int i = 0; i < options.timing_pairs; ++i) {
    const auto [b_take, a_take] = timing_pair(plan, i);
    const Motion& b = takes(b_take);
    const Motion& a_full = takes(a_take);
    std::optional<Motion> resampled;
    if (a_full.frame_count() != b.frame_count())
      resampled = resample_uniform(a_full, b.frame_count(), result.utw);
    const Motion& a = resampled ? *resampled : a_full;
    const JointPairing joints =
        pair_joints(a.skeleton(), b.skeleton(), options.joints, options.joint_overrides);
    const std::vector<MetricTiming> timing =
        time_metrics(a, b, joints, plan.metrics, options.timing_repeat);
    for (std::size_t k = 0; k < metric_count; ++k) {
      mean_total[k] += timing[k].mean_us_per_frame * b.frame_count();
      min_total[k] += timing[k].min_us_per_frame * b.frame_count();
    }
    frames += b.frame_count();
    stage.advance();
  }
  result.timing_frames = frames;
  result.timing.clear();
  for (std::size_t k = 0; k < metric_count; ++k) {
    result.timing.push_back({plan.metrics[k], mean_total[k] / frames, min_total[k] / frames});
  }
}

}  // namespace motionsim

#include "motionsim/eval/evaluation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>

#include "eval/evaluation_stage.h"
#include "motionsim/core/error.h"
#include "motionsim/core/motion_subset.h"
#include "motionsim/eval/duplicates.h"
#include "motionsim/eval/evaluation_steps.h"
#include "motionsim/io/load.h"
#include "motionsim/metrics/pair_scorer.h"

namespace motionsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

NormalityOfSet normality_of(std::span<const double> scores) {
  return {shapiro_wilk(scores), dagostino_skew(scores), dagostino_kurtosis(scores)};
}

}  // namespace

std::vector<RequestProblem> EvaluationOptions::validate() const {
  std::vector<RequestProblem> problems;
  if (bootstrap < 0) {
    problems.push_back(
        {"bootstrap", "bootstrap must be 0 or more, got " + std::to_string(bootstrap)});
  }
  check_band(dtw.band, problems);
  if (timing_pairs < 0) {
    problems.push_back(
        {"timing_pairs", "timing_pairs must be 0 or more, got " + std::to_string(timing_pairs)});
  }
  if (timing_repeat < 1) {
    problems.push_back(
        {"timing_repeat", "timing_repeat must be 1 or more, got " + std::to_string(timing_repeat)});
  }
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (metrics[i] == metrics[j])
        problems.push_back({"metrics", "metrics gives " + metrics[i].name() + " twice"});
    }
  }
  return problems;
}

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
          movements.emplace_back(sets.movement_of(sets.pairs[member].a),
                                 sets.movement_of(sets.pairs[member].b));
        }
        return movements;
      };
      const auto a_movements = movements_of(first_members);
      const auto b_movements = movements_of(second_members);
      const BootstrapPool pool = make_bootstrap_pool(a, a_movements, b, b_movements);
      BootstrapReplicates replicates = bootstrap_statistics(pool, bootstrap_counts, out.map.value);
      out.overlap.ci = percentile_interval(replicates.overlap);
      out.map.ci = percentile_interval(replicates.map);
      out.overlap_replicates = std::move(replicates.overlap);
      out.map_replicates = std::move(replicates.map);
    }
  }
  return result;
}

EvaluationResult evaluate_takes(const TakeGrouping& grouping, const EvaluationOptions& options,
                                EvaluationProgress* progress) {
  const UtwMode modes[] = {options.utw};
  return std::move(evaluate_takes_each_utw(grouping, options, modes, progress).front());
}

std::vector<EvaluationResult> evaluate_takes_each_utw(const TakeGrouping& grouping,
                                                      const EvaluationOptions& options,
                                                      std::span<const UtwMode> modes,
                                                      EvaluationProgress* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (modes.empty()) throw_invalid_argument("evaluate: no UTW mode given");
  // The steps of evaluation_steps.h, in one process. What every mode shares
  // (takes, aligned clips, warnings, the loading and DTW stages) is done once.
  const EvaluationPlan plan = plan_evaluation(grouping, options);
  std::vector<std::pair<std::string, double>> shared_stages;
  EvaluationResult result;
  result.movements = plan.movements;

  // 1. Load every take, in parallel. The error reported for bad files is the
  // first file's in take order, whatever the threads' timing.
  const int take_count = plan.take_count();
  std::vector<std::unique_ptr<Motion>> takes(static_cast<std::size_t>(take_count));
  {
    detail::EvaluationStage stage(progress, "loading takes", take_count, shared_stages);
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(take_count));
    const LoadOptions load_options{options.take};
    tbb::parallel_for(0, take_count, [&](int t) {
      const std::string& path = plan.take_path(t);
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
  std::vector<std::string> joint_names;
  for (int t = 0; t < take_count; ++t) {
    std::vector<std::string> names = check_take(*takes[t], options, plan.take_path(t));
    if (t == 0) joint_names = std::move(names);
  }

  // 2. Duplicated takes (identical motion data) bias the sets: say so.
  std::vector<EvaluationWarning> warnings = plan.warnings;
  {
    std::vector<const Motion*> pointers;
    pointers.reserve(takes.size());
    for (const auto& take : takes) pointers.push_back(take.get());
    for (EvaluationWarning& warning :
         duplicate_take_warnings(plan, find_duplicate_motions(pointers))) {
      warnings.push_back(std::move(warning));
    }
  }

  // Warps and metrics read only the measured joints and their chains.
  std::vector<std::unique_ptr<Motion>> measured(static_cast<std::size_t>(take_count));
  const bool every_joint = selects_every_joint(options.joints);
  if (!every_joint) {
    tbb::parallel_for(0, take_count, [&](int t) {
      measured[t] = std::make_unique<Motion>(*measured_take(*takes[t], options, plan.take_path(t)));
    });
  }
  const auto measured_take_of = [&](int take) -> const Motion& {
    return every_joint ? *takes[take] : *measured[take];
  };

  // 3. DTW: each take aligned onto each other take of its movement.
  EvaluationClips clips(plan, options, measured_take_of);
  {
    std::vector<int> aligned(plan.triplets.size() * kAlignedPerTriplet);
    for (std::size_t i = 0; i < aligned.size(); ++i) aligned[i] = static_cast<int>(i);
    detail::EvaluationStage stage(progress, "aligning (DTW)", static_cast<long>(aligned.size()),
                                  shared_stages);
    clips.align(aligned, [&stage] { stage.advance(); });
  }
  std::vector<int> all_pairs(plan.sets.pairs.size());
  for (std::size_t p = 0; p < all_pairs.size(); ++p) all_pairs[p] = static_cast<int>(p);
  const double shared_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<EvaluationResult> results;
  for (const UtwMode mode : modes) {
    const auto mode_start = std::chrono::steady_clock::now();
    // 4. Every metric on every distinct pair, UTW first where lengths differ.
    std::vector<std::pair<std::string, double>> stages = shared_stages;
    PairScores scores;
    {
      detail::EvaluationStage stage(progress, "scoring pairs", static_cast<long>(all_pairs.size()),
                                    stages);
      scores = score_evaluation_pairs(plan, options, mode, all_pairs, clips,
                                      [&stage] { stage.advance(); });
    }
    // 5. Tests, with the same bootstrap resamples for every metric (and
    // every UTW mode).
    EvaluationResult run = finish_evaluation(plan, options, mode, scores, joint_names, progress);
    run.warning_details = warnings;
    run.warnings = warning_lines(warnings);
    stages.insert(stages.end(), run.stage_seconds.begin(), run.stage_seconds.end());
    run.stage_seconds = std::move(stages);
    // 6. Per-frame timing (Tables 2 and 3) on the first take pairs, one at
    // a time on this thread, after the parallel work so nothing competes.
    time_evaluation_metrics(
        run, plan, options, [&takes](int take) -> const Motion& { return *takes[take]; }, progress);
    run.seconds =
        shared_seconds +
        std::chrono::duration<double>(std::chrono::steady_clock::now() - mode_start).count();
    results.push_back(std::move(run));
  }
  return results;
}

}  // namespace motionsim

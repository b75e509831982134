#include "motionsim/metrics/pairwise.h"

#include <tbb/parallel_for.h>

#include <exception>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

std::size_t metric_count(const CompareOptions& options) {
  return options.metrics.empty() ? Metric::all().size() : options.metrics.size();
}

void require_one_metric(const CompareOptions& options) {
  if (options.metrics.size() != 1) {
    throw_invalid_argument("a pairwise matrix takes exactly one metric, got " +
                           std::to_string(options.metrics.size()));
  }
}

}  // namespace

void check_pairwise_clip(const PairwiseClip& clip, const CompareOptions& options) {
  select_joints(clip.motion->skeleton(), options.joints, clip.joint_map, clip.source);
}

std::vector<double> score_clip_pairs(std::span<const PairwiseClip> clips,
                                     std::span<const ClipPairIndex> pairs,
                                     const CompareOptions& options) {
  const auto count = static_cast<int>(clips.size());
  for (const ClipPairIndex& pair : pairs) {
    if (pair.a < 0 || pair.a >= count || pair.b < 0 || pair.b >= count) {
      throw_invalid_argument("pair (" + std::to_string(pair.a) + ", " + std::to_string(pair.b) +
                             ") refers to a clip out of range (" + std::to_string(count) +
                             " clips)");
    }
  }
  const std::size_t metrics = metric_count(options);
  std::vector<double> scores(pairs.size() * metrics, 0.0);
  std::vector<std::exception_ptr> errors(pairs.size());
  tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t p) {
    const PairwiseClip& a = clips[pairs[p].a];
    const PairwiseClip& b = clips[pairs[p].b];
    try {
      CompareOptions pair_options = options;
      pair_options.joint_map_a = a.joint_map;
      pair_options.joint_map_b = b.joint_map;
      const CompareResult result =
          compare_motions(*a.motion, *b.motion, pair_options, a.source, b.source);
      for (std::size_t k = 0; k < metrics; ++k) scores[p * metrics + k] = result.scores[k].score;
    } catch (...) {
      errors[p] = std::current_exception();
    }
  });
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return scores;
}

std::vector<ClipPairIndex> matrix_pairs(int n, bool symmetric) {
  if (n < 0) throw_invalid_argument("a matrix needs a clip count of 0 or more");
  std::vector<ClipPairIndex> pairs;
  const auto size = static_cast<std::size_t>(n);
  pairs.reserve(symmetric ? size * (size + 1) / 2 : size * size);
  for (int row = 0; row < n; ++row) {
    for (int column = symmetric ? row : 0; column < n; ++column) pairs.push_back({column, row});
  }
  return pairs;
}

std::vector<double> pairwise_matrix(std::span<const PairwiseClip> clips,
                                    const CompareOptions& options, bool symmetric) {
  require_one_metric(options);
  const auto n = static_cast<int>(clips.size());
  const std::vector<ClipPairIndex> pairs = matrix_pairs(n, symmetric);
  const std::vector<double> scores = score_clip_pairs(clips, pairs, options);
  std::vector<double> matrix(clips.size() * clips.size(), 0.0);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto row = static_cast<std::size_t>(pairs[p].b);
    const auto column = static_cast<std::size_t>(pairs[p].a);
    matrix[row * clips.size() + column] = scores[p];
    if (symmetric) matrix[column * clips.size() + row] = scores[p];
  }
  return matrix;
}

std::vector<double> pairwise_block(std::span<const PairwiseClip> queries,
                                   std::span<const PairwiseClip> library,
                                   const CompareOptions& options) {
  require_one_metric(options);
  std::vector<PairwiseClip> clips(library.begin(), library.end());
  clips.insert(clips.end(), queries.begin(), queries.end());
  std::vector<ClipPairIndex> pairs;
  pairs.reserve(queries.size() * library.size());
  const auto library_count = static_cast<int>(library.size());
  for (int q = 0; q < static_cast<int>(queries.size()); ++q) {
    for (int l = 0; l < library_count; ++l) pairs.push_back({l, library_count + q});
  }
  return score_clip_pairs(clips, pairs, options);
}

}  // namespace motionsim

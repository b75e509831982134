#include "motionsim/metrics/pairwise.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <string>
#include <vector>

#include "metrics/synthetic_clip.h"
#include "motionsim/core/error.h"

namespace motionsim {
namespace {

// Four clips of different lengths and phases: every pair needs a real warp.
std::vector<Motion> library() {
  std::vector<Motion> out;
  out.push_back(testing::walking_clip(40, 0.0));
  out.push_back(testing::walking_clip(47, 0.4));
  out.push_back(testing::walking_clip(36, 1.1));
  out.push_back(testing::walking_clip(52, 2.0));
  return out;
}

std::vector<PairwiseClip> views(const std::vector<Motion>& motions) {
  std::vector<PairwiseClip> out;
  for (std::size_t i = 0; i < motions.size(); ++i)
    out.push_back({&motions[i], "clip" + std::to_string(i) + ".bvh", {}});
  return out;
}

CompareOptions dtw_options(std::vector<std::string> metrics,
                           std::optional<double> band = std::nullopt) {
  CompareOptions options;
  options.metrics = select_metrics(metrics);
  options.warp = WarpMode::kDtw;
  options.dtw.band = band;
  return options;
}

TEST(Pairwise, MatrixPairsInRowMajorOrder) {
  // n = 3 by hand: (row, column) = (0,0) (0,1) (0,2) (1,1) (1,2) (2,2), as {a = column, b = row}.
  const std::vector<ClipPairIndex> upper = matrix_pairs(3, true);
  const std::vector<ClipPairIndex> expected = {{0, 0}, {1, 0}, {2, 0}, {1, 1}, {2, 1}, {2, 2}};
  EXPECT_EQ(upper, expected);
  const std::vector<ClipPairIndex> all = matrix_pairs(3, false);
  ASSERT_EQ(all.size(), 9u);
  EXPECT_EQ(all[1], (ClipPairIndex{1, 0}));
  EXPECT_EQ(all[3], (ClipPairIndex{0, 1}));
  EXPECT_TRUE(matrix_pairs(0, true).empty());
  EXPECT_EQ(matrix_pairs(100, true).size(), 5050u);
  EXPECT_THROW(matrix_pairs(-1, true), Error);
}

TEST(Pairwise, EveryPairIsScoredAsCompareScoresIt) {
  const std::vector<Motion> motions = library();
  const std::vector<PairwiseClip> clips = views(motions);
  const CompareOptions options = dtw_options({"angular", "kendall-displacement", "position"}, 0.3);
  const std::vector<ClipPairIndex> pairs = {{0, 1}, {1, 0}, {2, 3}, {3, 3}, {1, 2}};
  const std::vector<double> scores = score_clip_pairs(clips, pairs, options);
  ASSERT_EQ(scores.size(), pairs.size() * 3);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const CompareResult expected =
        compare_motions(motions[pairs[p].a], motions[pairs[p].b], options);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(scores[p * 3 + k], expected.scores[k].score) << "pair " << p << " metric " << k;
    }
  }
  // Columns in Table 1 order: kendall-displacement, angular, position. A
  // clip aligned onto itself is identical: Kendall 1, distances 0.
  EXPECT_EQ(scores[3 * 3 + 0], 1.0);
  EXPECT_EQ(scores[3 * 3 + 1], 0.0);
  EXPECT_EQ(scores[3 * 3 + 2], 0.0);
  // The DTW alignment does not commute: (0 onto 1) and (1 onto 0) are different pairs.
  EXPECT_NE(scores[0 * 3 + 1], scores[1 * 3 + 1]);
}

TEST(Pairwise, ScoresDoNotDependOnThreadsOrBatches) {
  const std::vector<Motion> motions = library();
  const std::vector<PairwiseClip> clips = views(motions);
  const CompareOptions options = dtw_options({}, 0.25);  // all 19 metrics
  const std::vector<ClipPairIndex> pairs = matrix_pairs(4, false);
  std::vector<double> one_thread;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one_thread = score_clip_pairs(clips, pairs, options);
  }
  EXPECT_EQ(score_clip_pairs(clips, pairs, options), one_thread);
  // Batches of 1, 3 and the rest, concatenated.
  std::vector<double> batched;
  for (auto [begin, end] : {std::pair<std::size_t, std::size_t>{0, 1}, {1, 4}, {4, pairs.size()}}) {
    const std::span<const ClipPairIndex> batch(pairs.data() + begin, end - begin);
    const std::vector<double> part = score_clip_pairs(clips, batch, options);
    batched.insert(batched.end(), part.begin(), part.end());
  }
  EXPECT_EQ(batched, one_thread);
}

TEST(Pairwise, SymmetricMatrixMirrorsTheUpperTriangle) {
  const std::vector<Motion> motions = library();
  const std::vector<PairwiseClip> clips = views(motions);
  const CompareOptions options = dtw_options({"angular"}, 0.2);
  const std::vector<double> matrix = pairwise_matrix(clips, options, true);
  const std::vector<double> full = pairwise_matrix(clips, options, false);
  ASSERT_EQ(matrix.size(), 16u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(matrix[i * 4 + i], 0.0);  // each clip against itself
    for (int j = 0; j < 4; ++j) {
      // Row i plays the query: column clip j brought onto row clip i.
      EXPECT_EQ(full[i * 4 + j], compare_motions(motions[j], motions[i], options).scores[0].score)
          << i << "," << j;
      const int row = std::min(i, j), column = std::max(i, j);
      EXPECT_EQ(matrix[i * 4 + j], full[row * 4 + column]) << i << "," << j;
    }
  }
}

TEST(Pairwise, BlockScoresLibraryClipsOntoQueries) {
  const std::vector<Motion> motions = library();
  const std::vector<PairwiseClip> all = views(motions);
  const std::span<const PairwiseClip> queries(all.data(), 1), rest(all.data() + 1, 3);
  const CompareOptions options = dtw_options({"pearson-quaternion"});
  const std::vector<double> block = pairwise_block(queries, rest, options);
  ASSERT_EQ(block.size(), 3u);
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(block[l], compare_motions(motions[1 + l], motions[0], options).scores[0].score) << l;
  }
}

TEST(Pairwise, RefusalsNameTheClip) {
  const std::vector<Motion> motions = library();
  std::vector<PairwiseClip> clips = views(motions);
  const CompareOptions options = dtw_options({"angular"});
  const std::vector<ClipPairIndex> out_of_range = {{0, 4}};
  try {
    score_clip_pairs(clips, out_of_range, options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
  }
  CompareOptions two = options;
  two.metrics = select_metrics(std::vector<std::string>{"angular", "position"});
  EXPECT_THROW(pairwise_matrix(clips, two), Error);

  // A rig whose right knee has a name that says nothing (and no posed
  // frames for the topology rule): refused, unless its own map resolves it.
  std::vector<JointDesc> descs = motions[2].skeleton().descs();
  for (JointDesc& desc : descs) {
    if (desc.name == "RightLeg") desc.name = "Q17";
  }
  const Motion& source = motions[2];
  Motion renamed(std::make_shared<const Skeleton>(std::move(descs)), source.fps(),
                 source.frame_count(), true);
  for (int f = 0; f < source.frame_count(); ++f) {
    for (int j = 0; j < source.joint_count(); ++j) {
      renamed.rotation(f, j) = source.rotation(f, j);
      renamed.translation(f, j) = source.translation(f, j);
      renamed.euler(f, j) = source.euler(f, j);
    }
  }
  clips[2] = {&renamed, "odd_rig.bvh", {}};
  try {
    check_pairwise_clip(clips[2], options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
    EXPECT_NE(std::string(e.what()).find("odd_rig.bvh"), std::string::npos) << e.what();
  }
  const std::vector<ClipPairIndex> pairs = {{0, 1}, {2, 0}, {3, 2}};
  try {
    score_clip_pairs(clips, pairs, options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
    EXPECT_NE(std::string(e.what()).find("odd_rig.bvh"), std::string::npos) << e.what();
  }
  clips[2].joint_map = {{"rknee", "Q17"}};
  check_pairwise_clip(clips[2], options);
  const std::vector<double> scores = score_clip_pairs(clips, pairs, options);
  // The renamed rig carries clip 2's motion: the same scores as clip 2 itself.
  const std::vector<PairwiseClip> plain = views(motions);
  EXPECT_EQ(scores, score_clip_pairs(plain, pairs, options));
}

}  // namespace
}  // namespace motionsim

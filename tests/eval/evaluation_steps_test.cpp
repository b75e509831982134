#include "motionsim/eval/evaluation_steps.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/eval/duplicates.h"
#include "motionsim/io/load.h"
#include "motionsim/report/table1.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

// Three synthetic movements of three short takes of different lengths.
class EvaluationSteps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    SynthOptions synth;
    synth.movements = 3;
    synth.frames = 48;
    synth.seed = 11;
    write_synthetic_dataset(synth, dir_->path().string());
    grouping_ = new TakeGrouping(group_takes(collect_take_files({dir_->path().string()})));
  }
  static void TearDownTestSuite() {
    delete grouping_;
    delete dir_;
  }
  static EvaluationOptions options() {
    EvaluationOptions out;
    out.bootstrap = 50;
    out.seed = 5;
    out.measure_timing = false;
    out.dtw.band = 0.5;
    return out;
  }
  // The JSON document of a run without its "timing" part (wall times).
  static nlohmann::json without_timing(const EvaluationResult& result) {
    nlohmann::json json = nlohmann::json::parse(evaluation_json(result));
    json.erase("timing");
    return json;
  }
  static testing::TempDir* dir_;
  static TakeGrouping* grouping_;
};
testing::TempDir* EvaluationSteps::dir_ = nullptr;
TakeGrouping* EvaluationSteps::grouping_ = nullptr;

TEST_F(EvaluationSteps, PlanNumbersTakesAndNamesClips) {
  const EvaluationPlan plan = plan_evaluation(*grouping_, options());
  ASSERT_EQ(plan.movements.size(), 3u);
  EXPECT_EQ(plan.take_count(), 9);
  EXPECT_EQ(plan.take_path(4), plan.movements[1].takes[1]);
  EXPECT_EQ(plan.take_of({2, take_clip(1)}), 7);
  EXPECT_EQ(plan.triplets.size(), 3u);  // one per movement of three takes
  EXPECT_EQ(plan.aligned_takes({1, 0}), (std::pair<int, int>{3, 4}));  // a(0->1) of movement 1
  EXPECT_EQ(plan.metrics.size(), 19u);
  // 36 similar pairs per movement and 4 dissimilar per pair of movements.
  EXPECT_EQ(plan.sets.pairs.size(), 3u * 36 + 4 * 3);
  const std::string first = std::filesystem::path(plan.movements[0].takes[0]).stem().string();
  const std::string second = std::filesystem::path(plan.movements[0].takes[1]).stem().string();
  EXPECT_EQ(plan.clip_names[0][take_clip(0)], first);
  EXPECT_EQ(plan.clip_names[0][0], first + "->" + second);  // aligned clip 0: take 0 onto take 1

  TakeGrouping one = *grouping_;
  one.movements.resize(1);
  EXPECT_THROW(plan_evaluation(one, options()), Error);
  EvaluationOptions negative = options();
  negative.bootstrap = -1;
  EXPECT_THROW(plan_evaluation(*grouping_, negative), Error);
  TakeGrouping short_movement = *grouping_;
  short_movement.movements[1].takes.pop_back();
  EXPECT_THROW(plan_evaluation(short_movement, options()), Error);
}

TEST_F(EvaluationSteps, TimingTakesByHand) {
  EvaluationOptions timed = options();
  timed.measure_timing = true;
  timed.timing_pairs = 4;
  const EvaluationPlan plan = plan_evaluation(*grouping_, timed);
  // Pairs i = 0..3 over 3 movements: (m0: t0, t1), (m1: t0, t1), (m2: t0, t1),
  // then movement 0 again with its take 2: takes 0 1 3 4 6 7 and 2.
  EXPECT_EQ(timing_takes(plan, timed), (std::vector<int>{0, 1, 2, 3, 4, 6, 7}));
  EXPECT_TRUE(timing_takes(plan, options()).empty());
}

TEST_F(EvaluationSteps, BatchesScoredApartFinishAsTheWholeEvaluation) {
  const EvaluationOptions opts = options();
  const UtwMode modes[] = {UtwMode::kSlerp, UtwMode::kEuler};
  const std::vector<EvaluationResult> whole = evaluate_takes_each_utw(*grouping_, opts, modes);

  const EvaluationPlan plan = plan_evaluation(*grouping_, opts);
  std::vector<Motion> takes;
  std::vector<std::string> joint_names;
  for (int t = 0; t < plan.take_count(); ++t) {
    takes.push_back(load_motion(plan.take_path(t)));
    const std::vector<std::string> names = check_take(takes.back(), opts, plan.take_path(t));
    if (t == 0) joint_names = names;
  }
  std::vector<const Motion*> pointers;
  for (const Motion& take : takes) pointers.push_back(&take);
  const std::vector<EvaluationWarning> duplicates =
      duplicate_take_warnings(plan, find_duplicate_motions(pointers));
  EXPECT_TRUE(duplicates.empty());

  // Pairs in batches of 7, from the last pair backwards; each batch on its
  // own clips (as on another worker) and one thread.
  const int pair_count = static_cast<int>(plan.sets.pairs.size());
  for (std::size_t m = 0; m < 2; ++m) {
    const UtwMode mode = modes[m];
    PairScores all;
    all.raw.assign(plan.metrics.size(), std::vector<double>(pair_count));
    all.per_joint.resize(plan.metrics.size());
    for (std::size_t k = 0; k < plan.metrics.size(); ++k) {
      if (plan.metrics[k].is_distance()) all.per_joint[k].resize(pair_count);
    }
    for (int end = pair_count; end > 0; end -= 7) {
      std::vector<int> batch;
      for (int p = std::max(0, end - 7); p < end; ++p) batch.push_back(p);
      std::reverse(batch.begin(), batch.end());
      EvaluationClips clips(plan, opts,
                            [&takes](int take) -> const Motion& { return takes[take]; });
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
      clips.align(clips.aligned_clips_of(batch));
      const PairScores part = score_evaluation_pairs(plan, opts, mode, batch, clips);
      for (std::size_t k = 0; k < plan.metrics.size(); ++k) {
        for (std::size_t i = 0; i < batch.size(); ++i) {
          all.raw[k][batch[i]] = part.raw[k][i];
          if (!all.per_joint[k].empty()) all.per_joint[k][batch[i]] = part.per_joint[k][i];
        }
      }
    }
    EvaluationResult result = finish_evaluation(plan, opts, mode, all, joint_names);
    EXPECT_EQ(without_timing(result), without_timing(whole[m])) << utw_mode_name(mode);
    ASSERT_EQ(result.metrics.size(), whole[m].metrics.size());
    for (std::size_t k = 0; k < result.metrics.size(); ++k) {
      EXPECT_EQ(result.metrics[k].raw, whole[m].metrics[k].raw) << result.metrics[k].metric.name();
      EXPECT_EQ(result.metrics[k].scores, whole[m].metrics[k].scores)
          << result.metrics[k].metric.name();
    }
  }
}

TEST_F(EvaluationSteps, AlignedClipsOfPairsAndTheirRefusals) {
  const EvaluationOptions opts = options();
  const EvaluationPlan plan = plan_evaluation(*grouping_, opts);
  std::vector<Motion> takes;
  for (int t = 0; t < plan.take_count(); ++t) takes.push_back(load_motion(plan.take_path(t)));
  EvaluationClips clips(plan, opts, [&takes](int take) -> const Motion& { return takes[take]; });
  // Pair 0 is movement 0's similar pair of aligned clips 0 and 1; the
  // dissimilar pairs (the last 12) are takes only.
  const int first[] = {0};
  EXPECT_EQ(clips.aligned_clips_of(first), (std::vector<int>{0, 1}));
  std::vector<int> dissimilar(plan.sets.of(PairSet::kDissimilar).begin(),
                              plan.sets.of(PairSet::kDissimilar).end());
  EXPECT_TRUE(clips.aligned_clips_of(dissimilar).empty());
  // Movement 0's pair 0 needs takes 0, 1 (aligned clip 0: 0 onto 1) and 2
  // (aligned clip 1: 0 onto 2); dissimilar pairs use takes 0 and 1 of each movement.
  EXPECT_EQ(takes_of_pairs(plan, first), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(takes_of_pairs(plan, dissimilar), (std::vector<int>{0, 1, 3, 4, 6, 7}));
  const PairScores scores = score_evaluation_pairs(plan, opts, UtwMode::kSlerp, dissimilar, clips);
  EXPECT_EQ(scores.raw[0].size(), 12u);
  EXPECT_TRUE(scores.per_joint[0].empty());       // pearson-euler: a correlation
  EXPECT_EQ(scores.per_joint[15].size(), 12u);    // angular: per joint
  EXPECT_EQ(scores.per_joint[15][0].size(), 8u);  // the paper's eight joints
  const int out_of_range[] = {static_cast<int>(plan.sets.pairs.size())};
  EXPECT_THROW(score_evaluation_pairs(plan, opts, UtwMode::kSlerp, out_of_range, clips), Error);
  const int bad_clip[] = {-1};
  EXPECT_THROW(clips.align(bad_clip), Error);

  PairScores short_scores = scores;  // 12 pairs, not the plan's 120
  EXPECT_THROW(finish_evaluation(plan, opts, UtwMode::kSlerp, short_scores, {}), Error);
}

TEST(EvaluationStepsUnits, EqualHashPairsInIndexOrder) {
  const std::uint64_t hashes[] = {7, 3, 7, 9, 3, 7};
  const std::vector<std::pair<int, int>> expected = {{0, 2}, {0, 5}, {1, 4}, {2, 5}};
  EXPECT_EQ(equal_hash_pairs(hashes), expected);
}

TEST(EvaluationStepsUnits, DuplicateWarningsNameTheTakes) {
  EvaluationPlan plan;
  plan.take_paths = {"d/Walk_01.bvh", "d/Walk_02.bvh", "d/Walk_03.bvh",
                     "d/Run_1.fbx",   "d/Run_2.fbx",   "d/Run_3.fbx"};
  const std::pair<int, int> duplicates[] = {{1, 5}, {0, 3}};
  const std::vector<EvaluationWarning> warnings = duplicate_take_warnings(plan, duplicates);
  ASSERT_EQ(warnings.size(), 1u);  // one kind, grouped
  EXPECT_EQ(warnings[0].kind, "duplicate-takes");
  EXPECT_EQ(warnings[0].names,
            (std::vector<std::string>{"Walk_02 and Run_3", "Walk_01 and Run_1"}));
  EXPECT_EQ(warnings[0].line(),
            "2 pairs of takes hold identical motion data (their pairs score as identical): "
            "Walk_02 and Run_3, Walk_01 and Run_1");
  // One pair: the line of one warning per pair, as before grouping.
  const std::pair<int, int> one[] = {{1, 5}};
  EXPECT_EQ(duplicate_take_warnings(plan, one)[0].line(),
            "takes Walk_02 and Run_3 hold identical motion data: their pairs score as identical");
  EXPECT_TRUE(duplicate_take_warnings(plan, {}).empty());
}

TEST(EvaluationStepsUnits, CheckTakeNamesTheFile) {
  const Motion take = load_motion(testing::test_data("two_bone_zxy.bvh"));
  try {
    check_take(take, EvaluationOptions{}, "two_bone_zxy.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
    EXPECT_NE(std::string(e.what()).find("two_bone_zxy.bvh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motionsim

#include "motionsim/metrics/timing.h"

#include <gtest/gtest.h>

#include "metrics/synthetic_clip.h"
#include "motionsim/core/error.h"

namespace motionsim {
namespace {

TEST(Timing, PaperTablesTwoAndThree) {
  // Values copied from Tables 2 and 3 of Randall et al. 2023.
  EXPECT_EQ(paper_us_per_frame(*Metric::parse("pearson-euler")), 36);
  EXPECT_EQ(paper_us_per_frame(*Metric::parse("kendall-matrix")), 69);
  EXPECT_EQ(paper_us_per_frame(*Metric::parse("spearman-logmap")), 1559);
  EXPECT_EQ(paper_us_per_frame(*Metric::parse("velocity")), 1017);
  EXPECT_EQ(paper_us_per_frame(*Metric::parse("pointcloud")), 1769);
}

TEST(Timing, OneEntryPerMetricInOrder) {
  // Structure only: no claim about speed in a unit test.
  const Motion clip = testing::walking_clip(20);
  const JointPairing joints =
      pair_joints(clip.skeleton(), clip.skeleton(), JointSelection{"paper"});
  const auto metrics = Metric::all().subspan(15);  // the four distances
  const std::vector<MetricTiming> timings = time_metrics(clip, clip, joints, metrics, 1);
  ASSERT_EQ(timings.size(), 4u);
  for (std::size_t i = 0; i < timings.size(); ++i) {
    EXPECT_EQ(timings[i].metric, metrics[i]);
    EXPECT_GE(timings[i].mean_us_per_frame, timings[i].min_us_per_frame);
    EXPECT_GE(timings[i].min_us_per_frame, 0.0);
  }
}

TEST(Timing, RejectsBadRepeatCountsAndPairs) {
  const Motion a = testing::walking_clip(20);
  const Motion b = testing::walking_clip(21);
  const JointPairing joints = pair_joints(a.skeleton(), b.skeleton(), JointSelection{"paper"});
  EXPECT_THROW(time_metrics(a, a, joints, Metric::all(), 0), Error);
  EXPECT_THROW(time_metrics(a, b, joints, Metric::all(), 1), Error);
}

}  // namespace
}  // namespace motionsim

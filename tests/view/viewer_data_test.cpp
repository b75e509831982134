// The viewer's data: frame maps (hand values and the rounding rule on many
// sizes), the downsampled cost matrix against a brute-force one built from
// eq. 1, and the per-clip positions, maps, distances and scores against the
// library functions they come from.

#include "motionsim/view/viewer_data.h"

#include <gtest/gtest.h>

#include <cmath>

#include "motionsim/core/error.h"
#include "motionsim/distance/distance.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "warp/warp_test_motions.h"

namespace motionsim::testing {
namespace {

// A wavy motion with Euler channels (the Euler metrics need them).
Motion wavy(int frames, int joints) {
  Motion motion = make_wavy_motion(frames, joints);
  motion.derive_euler_from_rotations();
  return motion;
}

TEST(FrameMaps, UniformByHand) {
  // 3 input frames over 5 target frames: times 0, 0.5, 1, 1.5, 2; halves round up.
  EXPECT_EQ(uniform_frame_map(3, 5), (std::vector<int>{0, 1, 1, 2, 2}));
  // 5 over 3: times 0, 2, 4.
  EXPECT_EQ(uniform_frame_map(5, 3), (std::vector<int>{0, 2, 4}));
  // 4 over 3: times 0, 1.5, 3.
  EXPECT_EQ(uniform_frame_map(4, 3), (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(uniform_frame_map(7, 1), (std::vector<int>{0}));
  EXPECT_EQ(uniform_frame_map(1, 4), (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(uniform_frame_map(6, 6), (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(FrameMaps, UniformIsTheNearestFrameRoundingHalfUp) {
  for (int m = 1; m <= 40; ++m) {
    for (int n = 2; n <= 40; ++n) {
      const std::vector<int> map = uniform_frame_map(m, n);
      ASSERT_EQ(static_cast<int>(map.size()), n);
      for (int j = 0; j < n; ++j) {
        // Exact: t = j (m - 1) / (n - 1); halves up means map[j] - t in
        // (-1/2, 1/2], i.e. -(n - 1) < 2 (map[j] (n - 1) - j (m - 1)) <= n - 1.
        const long long twice =
            2LL * (static_cast<long long>(map[j]) * (n - 1) - static_cast<long long>(j) * (m - 1));
        EXPECT_GT(twice, -(n - 1)) << m << " " << n << " " << j;
        EXPECT_LE(twice, n - 1) << m << " " << n << " " << j;
      }
      EXPECT_EQ(map.front(), 0);
      EXPECT_EQ(map.back(), m - 1);
    }
  }
}

TEST(FrameMaps, LockstepHoldsTheLastFrame) {
  EXPECT_EQ(lockstep_frame_map(3, 5), (std::vector<int>{0, 1, 2, 2, 2}));
  EXPECT_EQ(lockstep_frame_map(5, 3), (std::vector<int>{0, 1, 2}));
  EXPECT_THROW(lockstep_frame_map(0, 3), Error);
  EXPECT_THROW(uniform_frame_map(3, 0), Error);
}

TEST(ViewWarpNames, RoundTrip) {
  for (ViewWarp warp : {ViewWarp::kDtw, ViewWarp::kUtw, ViewWarp::kNone}) {
    EXPECT_EQ(parse_view_warp(view_warp_name(warp)), warp);
  }
  EXPECT_FALSE(parse_view_warp("lockstep").has_value());
}

// C[i][j] by eq. 1 summed over the pairing, straight from the definition.
double brute_cost(const Motion& a, const Motion& b, const JointPairing& joints, int i, int j) {
  double sum = 0.0;
  for (int q = 0; q < joints.size(); ++q) {
    sum += angular_distance(a.rotation(i, joints.a[q]).normalized(),
                            b.rotation(j, joints.b[q]).normalized());
  }
  return sum;
}

TEST(DownsampledCostMatrix, FullSizeIsTheCostMatrix) {
  const Motion a = wavy(13, 4);
  const Motion b = wavy(17, 4);
  const JointPairing joints = pair_all(a.skeleton());
  const CostImage image = downsampled_cost_matrix(a, b, joints, DtwCost::kAngular, 100, 100);
  ASSERT_EQ(image.rows, 13);
  ASSERT_EQ(image.cols, 17);
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < 13; ++i) {
    for (int j = 0; j < 17; ++j) {
      const double expected = brute_cost(a, b, joints, i, j);
      EXPECT_NEAR(image.values[static_cast<std::size_t>(i) * 17 + j], expected,
                  1e-6 * (1.0 + expected));
      lo = std::min(lo, expected);
      hi = std::max(hi, expected);
    }
  }
  EXPECT_NEAR(image.min, lo, 1e-6);
  EXPECT_NEAR(image.max, hi, 1e-6);
}

TEST(DownsampledCostMatrix, CellsAreBlockMeans) {
  // 10 input frames into 3 rows: blocks [0, 3), [3, 6), [6, 10); 7 target
  // frames into 2 columns: [0, 3), [3, 7).
  const Motion a = wavy(10, 3);
  const Motion b = wavy(7, 3);
  const JointPairing joints = pair_all(a.skeleton());
  const CostImage image = downsampled_cost_matrix(a, b, joints, DtwCost::kAngular, 3, 2);
  ASSERT_EQ(image.rows, 3);
  ASSERT_EQ(image.cols, 2);
  const int row_bounds[] = {0, 3, 6, 10}, col_bounds[] = {0, 3, 7};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 2; ++c) {
      double sum = 0.0;
      int count = 0;
      for (int i = row_bounds[r]; i < row_bounds[r + 1]; ++i) {
        for (int j = col_bounds[c]; j < col_bounds[c + 1]; ++j) {
          sum += brute_cost(a, b, joints, i, j);
          ++count;
        }
      }
      EXPECT_NEAR(image.values[static_cast<std::size_t>(r) * 2 + c], sum / count, 1e-6)
          << r << " " << c;
    }
  }
  EXPECT_THROW(downsampled_cost_matrix(a, b, joints, DtwCost::kAngular, 0, 2), Error);
}

TEST(BuildViewerData, PositionsMapsDistancesAndScores) {
  const Motion a = wavy(21, 4);
  const Motion b = slice(wavy(40, 4), 5, 34);  // 30 frames, shifted in time
  const JointPairing joints = pair_all(a.skeleton());
  const ViewerData data = build_viewer_data(a, b, joints, {}, "a.bvh", "b.bvh");

  EXPECT_EQ(data.a.name, "a.bvh");
  EXPECT_EQ(data.b.frame_count, 30);
  EXPECT_EQ(data.a.measured, joints.a);
  // Global positions of every joint at every frame, as forward kinematics gives them.
  std::vector<Eigen::Vector3d> expected(static_cast<std::size_t>(b.joint_count()));
  for (int f = 0; f < b.frame_count(); ++f) {
    compute_global_positions(b, f, expected);
    for (int j = 0; j < b.joint_count(); ++j) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(data.b.positions[(static_cast<std::size_t>(f) * b.joint_count() + j) * 3 + c],
                  static_cast<float>(expected[j][c]));
      }
    }
  }
  // Maps: DTW as dynamic_time_warp says; UTW and lock-step by their rules.
  const DtwResult warp = dynamic_time_warp(a, b, joints);
  EXPECT_EQ(data.alignment(ViewWarp::kDtw).input_frame_of_target, warp.input_frame_of_target);
  EXPECT_EQ(data.dtw_path, warp.path);
  EXPECT_DOUBLE_EQ(data.dtw_total_cost, warp.total_cost);
  EXPECT_EQ(data.alignment(ViewWarp::kUtw).input_frame_of_target, uniform_frame_map(21, 30));
  EXPECT_EQ(data.alignment(ViewWarp::kNone).input_frame_of_target, lockstep_frame_map(21, 30));
  // Per-frame distances: eq. 1 between the frames shown together.
  for (const ViewerAlignment& alignment : data.alignments) {
    ASSERT_EQ(alignment.joint_distance.size(), static_cast<std::size_t>(30 * joints.size()));
    for (int j = 0; j < 30; ++j) {
      for (int q = 0; q < joints.size(); ++q) {
        const double d = angular_distance(
            a.rotation(alignment.input_frame_of_target[j], joints.a[q]).normalized(),
            b.rotation(j, joints.b[q]).normalized());
        EXPECT_FLOAT_EQ(alignment.joint_distance[static_cast<std::size_t>(j) * joints.size() + q],
                        static_cast<float>(d));
      }
    }
  }
  // Scores: 19 under DTW and UTW; none in lock-step on unequal lengths.
  ASSERT_EQ(data.metrics.size(), 19u);
  EXPECT_EQ(data.alignment(ViewWarp::kDtw).scores.size(), 19u);
  EXPECT_EQ(data.alignment(ViewWarp::kUtw).scores.size(), 19u);
  EXPECT_TRUE(data.alignment(ViewWarp::kNone).scores.empty());
  EXPECT_NE(data.alignment(ViewWarp::kNone).note.find("differ in length"), std::string::npos);
  // The UTW angular score is that of the resampled clip.
  const Motion resampled = resample_uniform(a, 30);
  PairScorer scorer(resampled, b, joints);
  const auto angular_index =
      static_cast<std::size_t>(std::find(data.metrics.begin(), data.metrics.end(),
                                         Metric::distance(DistanceKind::kAngular)) -
                               data.metrics.begin());
  EXPECT_DOUBLE_EQ(data.alignment(ViewWarp::kUtw).scores[angular_index],
                   scorer.score(Metric::distance(DistanceKind::kAngular)).score);
}

TEST(BuildViewerData, AClipAgainstItselfIsIdentical) {
  const Motion a = wavy(25, 3);
  const JointPairing joints = pair_all(a.skeleton());
  ViewerOptions options;
  options.initial = ViewWarp::kNone;
  const ViewerData data = build_viewer_data(a, a, joints, options, "a", "a");
  EXPECT_EQ(data.initial, ViewWarp::kNone);
  for (const ViewerAlignment& alignment : data.alignments) {
    for (int j = 0; j < 25; ++j) EXPECT_EQ(alignment.input_frame_of_target[j], j);
    for (float d : alignment.joint_distance) EXPECT_EQ(d, 0.0f);
    ASSERT_EQ(alignment.scores.size(), 19u);
    for (std::size_t i = 0; i < data.metrics.size(); ++i) {
      // Correlations of a clip with itself are 1, distances 0.
      EXPECT_NEAR(alignment.scores[i], data.metrics[i].is_correlation() ? 1.0 : 0.0, 1e-9)
          << data.metrics[i].name();
    }
  }
  // The diagonal of the cost image is 0 (each frame against itself).
  for (int i = 0; i < 25; ++i)
    EXPECT_NEAR(data.cost.values[static_cast<std::size_t>(i) * 25 + i], 0.0, 1e-7);
}

}  // namespace
}  // namespace motionsim::testing

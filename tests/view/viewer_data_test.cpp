// The viewer's data: frame maps (hand values and the rounding rule on many
// sizes), the downsampled cost matrix against a brute-force one built from
// eq. 1, and the per-clip positions, maps, distances and scores against the
// library functions they come from.

#include "motionsim/view/viewer_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "motionsim/core/error.h"
#include "motionsim/distance/distance.h"
#include "motionsim/io/load.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "support/test_data.h"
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

TEST(FrameRateLabel, RoundedToTwoDecimalsWithoutTrailingZeros) {
  // A BVH frame time of 0.0333333 s (Bandai Namco's files) is 30.00003 fps.
  EXPECT_EQ(frame_rate_label(1.0 / 0.0333333), "30");
  EXPECT_EQ(frame_rate_label(30.0), "30");
  EXPECT_EQ(frame_rate_label(120.0), "120");
  EXPECT_EQ(frame_rate_label(100.0), "100");               // zeros before the point stay
  EXPECT_EQ(frame_rate_label(30000.0 / 1001.0), "29.97");  // NTSC, 29.97003
  EXPECT_EQ(frame_rate_label(24000.0 / 1001.0), "23.98");  // 23.976
  EXPECT_EQ(frame_rate_label(119.88), "119.88");
  EXPECT_EQ(frame_rate_label(12.5), "12.5");
  EXPECT_EQ(frame_rate_label(0.5), "0.5");
}

// "Ground" (the root, at the origin) > "Hips" > two children: the shape of
// the Bandai Namco rig's joint_Root > Hips.
std::shared_ptr<const Skeleton> grounded_skeleton() {
  std::vector<JointDesc> descs(4);
  descs[0].name = "Ground";
  descs[1].name = "Hips";
  descs[1].parent = 0;
  descs[1].rest_offset = Eigen::Vector3d(-0.7, 93.3, -2.0);
  descs[2].name = "Spine";
  descs[2].parent = 1;
  descs[2].rest_offset = Eigen::Vector3d(15.7, 0, 0);
  descs[3].name = "Leg";
  descs[3].parent = 1;
  descs[3].rest_offset = Eigen::Vector3d(0, -40, 8);
  return std::make_shared<const Skeleton>(std::move(descs), "grounded");
}

// Ground still at the origin; Hips walks 5 m away from it and turns.
Motion grounded_walk(int frames) {
  Motion m(grounded_skeleton(), 30.0, frames, false);
  for (int f = 0; f < frames; ++f) {
    const double s = frames > 1 ? static_cast<double>(f) / (frames - 1) : 0.0;
    m.translation(f, 1) = Eigen::Vector3d(1.0, 93.0 + 2.0 * std::sin(7.0 * s), -543.0 + 500.0 * s);
    m.rotation(f, 1) = Eigen::Quaterniond(Eigen::AngleAxisd(0.8 * s, Eigen::Vector3d::UnitY()));
    m.rotation(f, 3) =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * std::sin(9.0 * s), Eigen::Vector3d::UnitX()));
  }
  m.derive_euler_from_rotations();  // the Euler metrics need them
  return m;
}

TEST(StaticRoots, AStillRootAboveAMovingChild) {
  EXPECT_EQ(static_roots(grounded_walk(20), {}), std::vector<int>{0});
  // Below the tolerance (1e-9): still.
  Motion noisy = grounded_walk(20);
  noisy.translation(7, 0) = Eigen::Vector3d(1e-12, 0, 0);
  EXPECT_EQ(static_roots(noisy, {}), std::vector<int>{0});
}

TEST(StaticRoots, DrawnWhenItMovesOrNothingMovesOrItIsMeasured) {
  Motion translated = grounded_walk(20);
  translated.translation(19, 0) = Eigen::Vector3d(0, 0, 0.01);
  EXPECT_TRUE(static_roots(translated, {}).empty());
  Motion turned = grounded_walk(20);
  turned.rotation(3, 0) = Eigen::Quaterniond(Eigen::AngleAxisd(1e-3, Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(static_roots(turned, {}).empty());
  // Its child (Hips) still: the root carries nothing away from anything.
  Motion still_hips(grounded_skeleton(), 30.0, 20, false);
  still_hips.rotation(5, 3) = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(static_roots(still_hips, {}).empty());
  // One frame: nothing moves.
  EXPECT_TRUE(static_roots(grounded_walk(1), {}).empty());
  // A measured joint is always drawn.
  const std::vector<int> measured{0, 3};
  EXPECT_TRUE(static_roots(grounded_walk(20), measured).empty());
  // A rig whose root moves (the wavy motion's Hips): nothing hidden.
  EXPECT_TRUE(static_roots(wavy(20, 4), {}).empty());
}

// Bounds of every joint but `hidden` over every frame, from the positions.
void expect_bounds(const ViewerClip& clip, const std::vector<int>& hidden) {
  const std::size_t n = clip.joint_names.size();
  for (int c = 0; c < 3; ++c) {
    float lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < clip.positions.size() / 3; ++i) {
      if (std::find(hidden.begin(), hidden.end(), static_cast<int>(i % n)) != hidden.end())
        continue;
      lo = std::min(lo, clip.positions[3 * i + c]);
      hi = std::max(hi, clip.positions[3 * i + c]);
    }
    EXPECT_EQ(clip.bounds_min[c], lo) << c;
    EXPECT_EQ(clip.bounds_max[c], hi) << c;
  }
}

TEST(BuildViewerData, StaticRootNotDrawnNorInTheBounds) {
  const Motion a = grounded_walk(30);
  const Motion b = grounded_walk(24);
  JointPairing joints;
  joints.names = {"spine", "leg"};
  joints.a = joints.b = {2, 3};
  joints.root_a = joints.root_b = 1;
  const ViewerData data = build_viewer_data(a, b, joints, {}, "a.bvh", "b.bvh");
  EXPECT_EQ(data.a.static_roots, std::vector<int>{0});
  EXPECT_EQ(data.b.static_roots, std::vector<int>{0});
  expect_bounds(data.a, {0});
  expect_bounds(data.b, {0});
  // The origin (Ground) is not in them: Hips ends at z = -43, its children
  // within 10 of it.
  EXPECT_LT(data.a.bounds_max[2], -30.0f);
  EXPECT_EQ(data.a.fps, 30.0);
  EXPECT_EQ(data.a.fps_label, "30");
  // A rig whose root moves: every joint is in the bounds.
  const Motion w = wavy(21, 4);
  const ViewerData all = build_viewer_data(w, w, pair_all(w.skeleton()), {}, "w", "w");
  EXPECT_TRUE(all.a.static_roots.empty());
  expect_bounds(all.a, {});
  EXPECT_EQ(all.a.fps_label, "120");
}

// Whether the root's six channels (the first six numbers of each frame
// line) are the same in every frame, read from the BVH text.
bool root_channels_still(const std::filesystem::path& file) {
  std::istringstream text(read_text_file(file));
  std::string line;
  while (std::getline(text, line) && line.rfind("Frame Time", 0) != 0) {
  }
  std::vector<std::string> first;
  while (std::getline(text, line)) {
    std::istringstream values(line);
    std::vector<std::string> root(6);
    for (std::string& v : root) values >> v;
    if (root[0].empty()) continue;
    if (first.empty()) first = root;
    for (int c = 0; c < 6; ++c) {
      if (std::stod(root[c]) != std::stod(first[c])) return false;
    }
  }
  return true;
}

// The Bandai Namco Research Motion dataset (CC BY-NC 4.0), read in place:
// a take's joint_Root is found static from the data exactly when its
// channels are the same in every frame (all zero in most takes; in a few
// of dataset-1 it travels, and then it is drawn). No joint map is needed
// (static_roots reads only the motion).
TEST(StaticRoots, BandaiNamcoJointRootAndNoneOnTheBcuTakes) {
  const std::filesystem::path bandai =
      source_dir().parent_path() / "shared" / "data" / "bandai-namco" / "dataset-1";
  if (!std::filesystem::is_directory(bandai)) {
    if (running_under_ci()) FAIL() << "CI=true but " << bandai << " is missing";
    GTEST_SKIP() << bandai << " not found: skipped";
  }
  int takes = 0, still_takes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(bandai)) {
    if (entry.path().extension() != ".bvh") continue;
    const Motion motion = load_motion(entry.path().string());
    ASSERT_EQ(motion.skeleton().name(0), "joint_Root") << entry.path();
    const bool still = root_channels_still(entry.path());
    EXPECT_EQ(static_roots(motion, {}), still ? std::vector<int>{0} : std::vector<int>{})
        << entry.path();
    still_takes += still ? 1 : 0;
    EXPECT_NEAR(motion.fps(), 30.0, 1e-4);
    EXPECT_EQ(frame_rate_label(motion.fps()), "30");
    ++takes;
  }
  EXPECT_GT(takes, 100);
  EXPECT_GT(still_takes, takes / 2);
  MOTIONSIM_REQUIRE_BCU_DATA();
  for (const std::string name : {"Two_Handed_Pickup_01.fbx", "Two_Handed_Pickup_03.fbx"}) {
    EXPECT_TRUE(static_roots(load_motion((bcu_fbx_dir() / name).string()), {}).empty()) << name;
  }
}

}  // namespace
}  // namespace motionsim::testing

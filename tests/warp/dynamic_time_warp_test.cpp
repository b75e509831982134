// DTW of motions: eq. 1 cost, identical clips, a non-uniformly stretched copy,
// the position cost and the memory refusal.

#include "motionsim/warp/dynamic_time_warp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/warp/uniform_time_warp.h"
#include "warp_test_motions.h"

namespace motionsim {
namespace {

using testing::make_wavy_motion;
using testing::pair_all;

TEST(DynamicTimeWarp, CostNames) {
  EXPECT_EQ(dtw_cost_name(DtwCost::kAngular), "angular");
  EXPECT_EQ(parse_dtw_cost("position"), DtwCost::kPosition);
  EXPECT_EQ(parse_dtw_cost("euclid"), std::nullopt);
}

TEST(DynamicTimeWarp, CellCostIsEquationOne) {
  // One joint, one frame each: a quarter turn about Z against identity.
  // |q_a . q_b| = cos(pi/4), so (2/pi) acos(cos(pi/4)) = 0.5 (closed form).
  auto skeleton = testing::make_star_skeleton(2);
  Motion a(skeleton, 30.0, 1, false);
  Motion b(skeleton, 30.0, 1, false);
  a.rotation(0, 1) = Eigen::Quaterniond::Identity();
  b.rotation(0, 1) =
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  JointPairing p;
  p.names = {"Joint1"};
  p.a = {1};
  p.b = {1};
  EXPECT_NEAR(dynamic_time_warp(a, b, p).total_cost, 0.5, 1e-15);
  // q and -q are the same rotation: the absolute value makes the cost 0.
  b.rotation(0, 1) = Eigen::Quaterniond(-1, 0, 0, 0);
  EXPECT_NEAR(dynamic_time_warp(a, b, p).total_cost, 0.0, 1e-7);
  // Unnormalized quaternions are normalized first (a scaled identity is identity).
  b.rotation(0, 1) = Eigen::Quaterniond(3, 0, 0, 0);
  EXPECT_NEAR(dynamic_time_warp(a, b, p).total_cost, 0.0, 1e-7);
}

TEST(DynamicTimeWarp, MatchesTheKernelOnTheSameCostMatrix) {
  // The motion path and dtw_from_cost_matrix must agree when given the cost
  // matrix computed cell by cell from eq. 1 with Eigen (an independent
  // evaluation: std::acos on Eigen's dot product).
  const Motion a = make_wavy_motion(37, 5);
  const Motion b = make_wavy_motion(52, 5);
  const JointPairing p = pair_all(a.skeleton());
  Eigen::MatrixXd c(37, 52);
  for (int i = 0; i < 37; ++i) {
    for (int j = 0; j < 52; ++j) {
      double sum = 0.0;
      for (int k = 0; k < p.size(); ++k) {
        const double dot =
            a.rotation(i, p.a[k]).normalized().dot(b.rotation(j, p.b[k]).normalized());
        sum += 2.0 / std::numbers::pi * std::acos(std::min(1.0, std::abs(dot)));
      }
      c(i, j) = sum;
    }
  }
  const DtwResult from_motion = dynamic_time_warp(a, b, p);
  const DtwResult from_matrix = dtw_from_cost_matrix(c);
  // Not tighter: where two rotations nearly coincide (frame 0 of both clips)
  // |dot| is 1 - O(1e-16) and acos turns that rounding into O(1e-8).
  EXPECT_NEAR(from_motion.total_cost, from_matrix.total_cost, 1e-7);
  EXPECT_EQ(from_motion.path, from_matrix.path);
}

TEST(DynamicTimeWarp, IdenticalClipsGiveTheDiagonal) {
  const Motion a = make_wavy_motion(120, 9);
  const Motion b = a.clone();
  for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
    DtwOptions options;
    options.cost = cost;
    const DtwResult r = dynamic_time_warp(a, b, pair_all(a.skeleton()), options);
    ASSERT_EQ(r.path.size(), 120u);
    for (int f = 0; f < 120; ++f) EXPECT_EQ(r.path[f], std::make_pair(f, f));
    // Zero up to rounding: a unit quaternion's dot with itself can be one ulp
    // under 1, and acos(1 - 1.1e-16) is already 1.5e-8.
    EXPECT_LT(r.total_cost, 1e-5);
  }
}

// `base` cut at knots and each piece resampled to a new length, so the copy
// is faster in some parts and slower in others. Returns the copy and, for
// each of its frames, the (fractional) base frame it shows.
struct Stretched {
  Motion motion;
  std::vector<double> base_time;
};

Stretched stretch(const Motion& base, const std::vector<int>& knots,
                  const std::vector<int>& lengths) {
  std::vector<Motion> pieces;
  std::vector<double> times;
  int total = 0;
  for (std::size_t p = 0; p + 1 < knots.size(); ++p) {
    pieces.push_back(resample_uniform(testing::slice(base, knots[p], knots[p + 1]), lengths[p]));
    for (int r = p == 0 ? 0 : 1; r < lengths[p];
         ++r) {  // a piece's first frame repeats the previous last
      times.push_back(knots[p] +
                      static_cast<double>(r) * (knots[p + 1] - knots[p]) / (lengths[p] - 1));
    }
    total += p == 0 ? lengths[p] : lengths[p] - 1;
  }
  Motion out(base.skeleton_ptr(), base.fps(), total, false);
  int f = 0;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    for (int r = p == 0 ? 0 : 1; r < pieces[p].frame_count(); ++r, ++f) {
      for (int j = 0; j < base.joint_count(); ++j) {
        out.rotation(f, j) = pieces[p].rotation(r, j);
        out.translation(f, j) = pieces[p].translation(r, j);
      }
    }
  }
  return {std::move(out), std::move(times)};
}

TEST(DynamicTimeWarp, RecoversANonUniformStretch) {
  const Motion base = make_wavy_motion(200, 9);
  // Base frames 0-60 slowed to 100 frames, 60-130 sped up to 40, 130-199 to 90.
  const Stretched target = stretch(base, {0, 60, 130, 199}, {100, 40, 90});
  ASSERT_EQ(target.motion.frame_count(), 228);
  const JointPairing p = pair_all(base.skeleton());
  const DtwResult r = dynamic_time_warp(base, target.motion, p);
  ASSERT_EQ(r.input_frame_of_target.size(), 228u);
  int within_one = 0;
  for (int j = 0; j < 228; ++j) {
    if (std::abs(r.input_frame_of_target[j] - target.base_time[j]) <= 1.0) ++within_one;
  }
  EXPECT_GE(within_one, static_cast<int>(std::ceil(0.95 * 228))) << within_one << " of 228";

  // Aligning must beat stretching uniformly.
  const Motion aligned = apply_time_warp(base, r, target.motion.fps());
  const Motion uniform = resample_uniform(base, 228);
  const double after = mean_lockstep_cost(aligned, target.motion, p);
  const double before = mean_lockstep_cost(uniform, target.motion, p);
  EXPECT_LT(after, before);
  EXPECT_LT(after, 0.5 * before);
}

TEST(DynamicTimeWarp, PositionCostUsesRootRelativePositions) {
  // Moving the root in the world changes nothing root-relative: a copy whose
  // root is shifted and turned still matches at zero cost, along the diagonal.
  const Motion a = make_wavy_motion(40, 4);
  Motion b = a.clone();
  for (int f = 0; f < 40; ++f) {
    b.translation(f, 0) += Eigen::Vector3d(500, -20, 7);
    b.rotation(f, 0) =
        Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY())) * b.rotation(f, 0);
  }
  JointPairing p = pair_all(a.skeleton());
  DtwOptions options;
  options.cost = DtwCost::kPosition;
  const DtwResult r = dynamic_time_warp(a, b, p, options);
  EXPECT_LT(r.total_cost, 1e-9);
  EXPECT_EQ(r.path.size(), 40u);
}

TEST(DynamicTimeWarp, PositionCellIsTheDistanceBetweenRootRelativePositions) {
  std::vector<JointDesc> da(2);
  da[0].name = "Hips";
  da[1].name = "Knee";
  da[1].parent = 0;
  da[1].rest_offset = Eigen::Vector3d(1, 0, 0);
  std::vector<JointDesc> db = da;
  db[1].rest_offset = Eigen::Vector3d(4, 4, 0);
  Motion a(std::make_shared<const Skeleton>(da), 30.0, 1, false);
  Motion b(std::make_shared<const Skeleton>(db), 30.0, 1, false);
  JointPairing p;
  p.names = {"Knee"};
  p.a = {1};
  p.b = {1};
  DtwOptions options;
  options.cost = DtwCost::kPosition;
  // |(1,0,0) - (4,4,0)| = |(-3,-4,0)| = 5 (3-4-5 triangle).
  EXPECT_NEAR(dynamic_time_warp(a, b, p, options).total_cost, 5.0, 1e-12);
}

TEST(DynamicTimeWarp, RefusesAnUnbandedMatrixThatDoesNotFit) {
  // 72,000 frames (10 minutes at 120 fps) each: 5.2e9 cells, about 4.8 GiB.
  auto skeleton = testing::make_star_skeleton(3);
  const Motion a(skeleton, 120.0, 72'000, false);
  const Motion b(skeleton, 120.0, 72'000, false);
  try {
    dynamic_time_warp(a, b, pair_all(*skeleton));
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    const std::string message = e.what();
    EXPECT_NE(message.find("GiB"), std::string::npos) << message;
    EXPECT_NE(message.find("use a band of"), std::string::npos) << message;
    EXPECT_EQ(message.find("--"), std::string::npos) << message;  // no CLI flag
    EXPECT_EQ(e.field(), "band");
    EXPECT_NE(message.find("72000 x 72000"), std::string::npos) << message;
  }
}

TEST(DynamicTimeWarp, RefusesBadJoints) {
  const Motion a = make_wavy_motion(5, 3);
  JointPairing empty;
  EXPECT_THROW(dynamic_time_warp(a, a, empty), Error);
  JointPairing out_of_range;
  out_of_range.names = {"x"};
  out_of_range.a = {7};
  out_of_range.b = {1};
  EXPECT_THROW(dynamic_time_warp(a, a, out_of_range), Error);
}

TEST(DynamicTimeWarp, ReportsNonFiniteRotations) {
  const Motion a = make_wavy_motion(5, 3);
  Motion b = a.clone();
  b.rotation(2, 1) = Eigen::Quaterniond(std::nan(""), 0, 0, 0);
  try {
    dynamic_time_warp(a, b, pair_all(a.skeleton()));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
  }
}

TEST(DynamicTimeWarp, MeanLockstepCost) {
  // One joint turned a quarter turn on every frame: eq. 1 gives 0.5 per frame.
  auto skeleton = testing::make_star_skeleton(2);
  Motion a(skeleton, 30.0, 4, false);
  Motion b(skeleton, 30.0, 4, false);
  for (int f = 0; f < 4; ++f) {
    a.rotation(f, 1) = Eigen::Quaterniond::Identity();  // replaces the rig's pre-rotation
    b.rotation(f, 1) =
        Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  }
  JointPairing p = pair_all(*skeleton);  // root (cost 0) and Joint1 (cost 0.5): mean 0.25
  EXPECT_NEAR(mean_lockstep_cost(a, b, p), 0.25, 1e-12);
  EXPECT_THROW(mean_lockstep_cost(a, make_wavy_motion(5, 2), p), Error);
}

TEST(DynamicTimeWarp, LockstepFrameCostsArePerFrameEquationOne) {
  // Joint1 of b turned by f * 30 degrees at frame f: eq. 1
  // gives (2 / pi) * (f * pi / 6) / 2 = f / 6 for that joint, 0 for the root.
  auto skeleton = testing::make_star_skeleton(2);
  Motion a(skeleton, 30.0, 4, false);
  Motion b(skeleton, 30.0, 4, false);
  for (int f = 0; f < 4; ++f) {
    a.rotation(f, 1) = Eigen::Quaterniond::Identity();
    b.rotation(f, 1) =
        Eigen::Quaterniond(Eigen::AngleAxisd(f * std::numbers::pi / 6, Eigen::Vector3d::UnitY()));
  }
  const JointPairing p = pair_all(*skeleton);
  const std::vector<double> costs = lockstep_frame_costs(a, b, p);
  ASSERT_EQ(costs.size(), 4u);
  for (int f = 0; f < 4; ++f) EXPECT_NEAR(costs[f], f / 6.0, 1e-12) << f;
  // Their mean per joint is mean_lockstep_cost: (0 + 1 + 2 + 3) / 6 / 4 / 2.
  EXPECT_NEAR(mean_lockstep_cost(a, b, p), 6.0 / 6.0 / 8.0, 1e-12);
  // A clip against itself: 0 on every frame (exactly for these rotations,
  // whose |q . q| rounds to 1; in general acos near 1 leaves about 1e-8).
  for (double cost : lockstep_frame_costs(b, b, p)) EXPECT_EQ(cost, 0.0);
  EXPECT_THROW(lockstep_frame_costs(a, make_wavy_motion(5, 2), p), Error);
}

}  // namespace
}  // namespace motionsim

// The search's restructured kernels (session 4 of issue 22) against the
// plain formulas they replace: the same values bit for bit (EXPECT_EQ on
// doubles), so that the bounds, the candidates' order and the reported
// distances are unchanged.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "search/search_bounds.h"
#include "search/search_engine.h"
#include "search_test_support.h"

namespace motionsim {
namespace {

using testing::random_clip;

// Boxes of random prepared values (frames x joints x width), one per segment.
std::vector<double> random_segment_boxes(std::mt19937_64& rng, int segments, int joints,
                                         int width) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> values(static_cast<std::size_t>(segments) * 4 * joints * width);
  for (double& v : values) v = normal(rng);
  std::vector<double> boxes;
  for (int s = 0; s < segments; ++s)
    detail::append_box(values.data(), 4 * s, 4 * s + 3, joints, width, boxes);
  return boxes;
}

TEST(SearchKernels, MergedBoxesAreTheRangesMinimaAndMaxima) {
  std::mt19937_64 rng(5);
  for (const int width : {3, 4, 5}) {
    const int joints = 7;
    const int segments = 9;
    const std::vector<double> boxes = random_segment_boxes(rng, segments, joints, width);
    const std::size_t per = static_cast<std::size_t>(joints) * 2 * width;
    for (int s0 = 0; s0 < segments; ++s0) {
      for (int s1 = s0; s1 < segments; ++s1) {
        std::vector<double> merged(per, 0.0);
        detail::merge_boxes(boxes.data(), s0, s1, joints, width, merged.data());
        for (int q = 0; q < joints; ++q) {
          for (int c = 0; c < width; ++c) {
            double lo = boxes[per * s0 + q * 2 * width + c];
            double hi = boxes[per * s0 + q * 2 * width + width + c];
            for (int s = s0 + 1; s <= s1; ++s) {
              lo = std::min(lo, boxes[per * s + q * 2 * width + c]);
              hi = std::max(hi, boxes[per * s + q * 2 * width + width + c]);
            }
            ASSERT_EQ(merged[q * 2 * width + c], lo) << width << " " << s0 << " " << s1;
            ASSERT_EQ(merged[q * 2 * width + width + c], hi) << width << " " << s0 << " " << s1;
          }
        }
      }
    }
  }
}

TEST(SearchKernels, DotsAcrossSegmentsAreTheBoxBoxDots) {
  std::mt19937_64 rng(6);
  for (const int segments : {1, 7, 8, 9, 23}) {
    const int joints = 3;
    const std::vector<double> boxes = random_segment_boxes(rng, segments, joints, 4);
    const std::vector<double> other = random_segment_boxes(rng, 1, joints, 4);
    const std::size_t stride = (static_cast<std::size_t>(segments) + 7) / 8 * 8;
    for (int q = 0; q < joints; ++q) {
      std::vector<double> transposed(8 * stride, 0.0);
      for (int s = 0; s < segments; ++s) {
        for (int r = 0; r < 8; ++r)
          transposed[r * stride + s] = boxes[(static_cast<std::size_t>(s) * joints + q) * 8 + r];
      }
      std::vector<double> out(stride, -1.0);
      detail::box_dots_across(transposed.data(), stride, segments, other.data() + 8 * q,
                              out.data());
      for (int s = 0; s < segments; ++s) {
        const double expected = detail::box_box_dot(
            boxes.data() + (static_cast<std::size_t>(s) * joints + q) * 8, other.data() + 8 * q);
        ASSERT_EQ(out[s], expected) << segments << " " << q << " " << s;
      }
    }
  }
}

TEST(SearchKernels, ClipBoxBoundIsTheSumOfItsAngles) {
  std::mt19937_64 rng(7);
  for (const int frames : {5, 16, 17, 100, 161}) {
    const int joints = 4;
    const ClipFeatures query = random_clip(rng, frames, joints, "q");
    const ClipFeatures clip = random_clip(rng, 50, joints, "c", 0.2);
    const detail::PreparedQuery prepared(query.view(), DtwCost::kAngular);
    const std::vector<double> box =
        detail::clip_box(clip.view(), ClipSummaries{}, DtwCost::kAngular);
    // The plain formula: the |dot| bound per segment and joint in segment
    // order, their angles, summed per segment in joint order, then weighted.
    const std::size_t segments = prepared.segment_sizes.size();
    std::vector<double> u(segments * joints);
    for (std::size_t s = 0; s < segments; ++s) {
      for (int q = 0; q < joints; ++q)
        u[s * joints + q] = detail::box_box_dot(
            prepared.segment_boxes.data() + (s * joints + q) * 8, box.data() + 8 * q);
    }
    detail::angle_bounds(u.data(), static_cast<int>(u.size()), u.data());
    double expected = 0.0;
    for (std::size_t s = 0; s < segments; ++s) {
      double segment = 0.0;
      for (int q = 0; q < joints; ++q) segment += u[s * joints + q];
      expected += segment * prepared.segment_sizes[s];
    }
    EXPECT_EQ(detail::clip_box_bound_total(prepared, box), expected) << frames;
    EXPECT_GT(expected, 0.0);
  }
}

// The position box bounds as session 4 computed them: per joint, the gaps
// max(0, ...) of the three coordinates squared and summed in order, then
// the square root (the plain formula, written out here).
double plain_box_box(const double* a, const double* b) {
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double gap = std::max({0.0, a[c] - b[3 + c], b[c] - a[3 + c]});
    sum += gap * gap;
  }
  return std::sqrt(sum);
}
double plain_value_box(const double* v, const double* box) {
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double gap = std::max({0.0, box[c] - v[c], v[c] - box[3 + c]});
    sum += gap * gap;
  }
  return std::sqrt(sum);
}

TEST(SearchKernels, PositionBoxBoundsAreThePlainFormula) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const int joints : {1, 3, 8, 13, 70}) {
    // Boxes that overlap in some coordinates and not in others (so that
    // both the zero and the gap of every coordinate occur), and values
    // inside, on and outside them.
    std::vector<double> a(6 * joints), b(6 * joints), v(3 * joints);
    for (int q = 0; q < joints; ++q) {
      for (int c = 0; c < 3; ++c) {
        const double a_lo = normal(rng), b_lo = normal(rng);
        a[6 * q + c] = a_lo;
        a[6 * q + 3 + c] = a_lo + std::abs(normal(rng));
        b[6 * q + c] = b_lo;
        b[6 * q + 3 + c] = q % 4 == 0 ? b_lo : b_lo + std::abs(normal(rng));
        v[3 * q + c] = q % 5 == 0 ? a_lo : normal(rng);
      }
    }
    double pairs = 0.0;
    double values = 0.0;
    for (int q = 0; q < joints; ++q) {
      const double expected = plain_box_box(&a[6 * q], &b[6 * q]);
      ASSERT_EQ(detail::box_box_bound(&a[6 * q], &b[6 * q], DtwCost::kPosition), expected);
      ASSERT_EQ(std::sqrt(detail::box_gap_sq(&a[6 * q], &b[6 * q])), expected);
      const double to_value = plain_value_box(&v[3 * q], &a[6 * q]);
      ASSERT_EQ(detail::value_box_bound(&v[3 * q], &a[6 * q], DtwCost::kPosition), to_value);
      pairs += expected;
      values += to_value;
    }
    std::vector<double> scratch(joints);
    EXPECT_EQ(detail::box_pairs_bound(a.data(), 6, b.data(), 6, joints, DtwCost::kPosition,
                                      scratch.data()),
              pairs)
        << joints;
    EXPECT_EQ(detail::joints_box_bound(v.data(), a.data(), joints, DtwCost::kPosition), values)
        << joints;
    EXPECT_GT(pairs, 0.0);
  }
}

TEST(SearchKernels, SquareRootsAreStdSqrt) {
  std::mt19937_64 rng(12);
  std::exponential_distribution<double> positive(1.0);
  for (const int count : {1, 7, 8, 9, 64, 1001}) {
    std::vector<double> in(count), out(count);
    for (int k = 0; k < count; ++k)
      in[k] = k % 7 == 0 ? 0.0 : positive(rng) * std::pow(10.0, k % 13 - 6);
    detail::square_roots(in.data(), count, out.data());
    for (int k = 0; k < count; ++k) ASSERT_EQ(out[k], std::sqrt(in[k])) << count << " " << k;
    detail::square_roots(in.data(), count, in.data());  // in place
    EXPECT_EQ(in, out);
  }
}

TEST(SearchKernels, PositionClipBoxBoundIsTheSumOfItsJoints) {
  std::mt19937_64 rng(13);
  for (const int frames : {5, 16, 17, 100, 161}) {
    const int joints = 5;
    const ClipFeatures query = random_clip(rng, frames, joints, "q");
    const ClipFeatures clip = random_clip(rng, 50, joints, "c", 0.2);
    const detail::PreparedQuery prepared(query.view(), DtwCost::kPosition);
    const std::vector<double> box =
        detail::clip_box(clip.view(), ClipSummaries{}, DtwCost::kPosition);
    double expected = 0.0;
    for (std::size_t s = 0; s < prepared.segment_sizes.size(); ++s) {
      double segment = 0.0;
      for (int q = 0; q < joints; ++q)
        segment +=
            plain_box_box(prepared.segment_boxes.data() + (s * joints + q) * 6, box.data() + 6 * q);
      expected += segment * prepared.segment_sizes[s];
    }
    EXPECT_EQ(detail::clip_box_bound_total(prepared, box), expected) << frames;
  }
}

// The box stages' angle bound (asin's truncated series) against acos in
// long double: never above (2/pi) acos(min(1, u + kDotSlack)), within 0.8%
// of it at |dot| = 0 and within 1e-4 of it (relative) below 60 degrees of
// rotation, and the same value in the vectorized pass and the scalar one.
TEST(SearchKernels, BoxAngleBoundIsBelowTheAngleAndClose) {
  std::vector<double> u;
  for (int k = 0; k <= 20000; ++k) u.push_back(k / 20000.0);
  for (int k = 1; k <= 200; ++k) u.push_back(1.0 - std::ldexp(1.0, -k / 4));  // near 1
  u.push_back(1.0 - 1e-14);
  u.push_back(1.0 + 1e-9);  // rounded above 1: clamped
  std::vector<double> bounds(u.size());
  detail::angle_bounds(u.data(), static_cast<int>(u.size()), bounds.data());
  const long double two_over_pi = 2.0L / 3.141592653589793238462643383279503L;
  for (std::size_t k = 0; k < u.size(); ++k) {
    // x as the bound computes it, u + kDotSlack rounded to double (that
    // rounding, below 2^-53, is inside the slack's margin over the dots'
    // few-ulp errors).
    const long double x = std::min(1.0, u[k] + detail::kDotSlack);
    const long double angle = two_over_pi * std::acos(x);
    ASSERT_LE(static_cast<long double>(bounds[k]), angle) << u[k];
    ASSERT_GE(bounds[k], 0.0);
    ASSERT_GE(static_cast<long double>(bounds[k]), angle * (1.0L - 0.008L)) << u[k];
    // Within 1e-4 where the angle of the quaternions' dot is below 60
    // degrees of rotation (|dot| above cos 30 degrees).
    if (x > 0.8660254L) {
      ASSERT_GE(static_cast<long double>(bounds[k]), angle * (1.0L - 1e-4L)) << u[k];
    }
    // The scalar bound (value_box_bound's) agrees to an ulp or two (the
    // vectorized build may fuse multiply-adds).
    const double value[4] = {1.0, 0.0, 0.0, 0.0};
    const double box[8] = {u[k], 0.0, 0.0, 0.0, u[k], 0.0, 0.0, 0.0};
    if (u[k] <= 1.0) {
      ASSERT_NEAR(detail::value_box_bound(value, box, DtwCost::kAngular), bounds[k], 1e-15) << u[k];
    }
  }
}

TEST(SearchKernels, CentreDistancesAreTheScalarFormula) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const int count : {1, 3, 8, 13, 64, 101}) {
    std::vector<double> dot(count), norm(count);
    for (int k = 0; k < count; ++k) {
      norm[k] = k % 5 == 0 ? 0.0 : std::abs(normal(rng)) + 0.1;
      dot[k] = normal(rng) * std::sqrt(norm[k]) * 0.5;
    }
    std::vector<double> out(count);
    detail::centre_distances(dot.data(), norm.data(), count, out.data());
    for (int k = 0; k < count; ++k) {
      const double n = std::sqrt(norm[k]);
      const double expected = n > 0.0 ? 1.0 - std::abs(dot[k]) / n : 1.0;
      ASSERT_EQ(out[k], expected) << count << " " << k;
    }
    // In place (out = dot), as ordering_key calls it.
    detail::centre_distances(dot.data(), norm.data(), count, dot.data());
    EXPECT_EQ(dot, out);
  }
}

TEST(SearchKernels, ReusedAlignedDistanceIsTheAlignedDistance) {
  std::mt19937_64 rng(9);
  std::vector<Eigen::Quaterniond> scratch;
  for (const int frames : {1, 12, 40}) {
    const ClipFeatures query = random_clip(rng, frames, 5, "q");
    const ClipFeatures clip = random_clip(rng, 30, 5, "c");
    std::vector<int> path(frames);
    std::uniform_int_distribution<int> pick(0, 29);
    for (int& i : path) i = pick(rng);
    std::sort(path.begin(), path.end());
    const std::vector<Eigen::Quaterniond> normalized = detail::normalized_rotations(query.view());
    const double reused = detail::aligned_angular_distance(clip.view(), normalized, path, scratch);
    EXPECT_EQ(reused, detail::aligned_distance(clip.view(), query.view(), path, DtwCost::kAngular));
    EXPECT_GT(reused, 0.0);
  }
}

}  // namespace
}  // namespace motionsim

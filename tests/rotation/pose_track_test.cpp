#include "motionsim/rotation/pose_track.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "metrics/synthetic_clip.h"
#include "motionsim/core/error.h"
#include "motionsim/rotation/parameterisation.h"

namespace motionsim {
namespace {

// Selected joints of the synthetic rig (not in rig order, one twice), so a
// track that read the wrong column would show.
const std::vector<int> kJoints = {5, 1, 8, 3, 5};

// `joints` of `motion` as the flat arrays of a search clip: rotations
// w, x, y, z and Euler x, y, z, frame-major.
struct Arrays {
  std::vector<double> rotations;
  std::vector<double> euler;
};

Arrays arrays_of(const Motion& motion, const std::vector<int>& joints) {
  Arrays out;
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (int j : joints) {
      const Eigen::Quaterniond& q = motion.rotation(f, j);
      out.rotations.insert(out.rotations.end(), {q.w(), q.x(), q.y(), q.z()});
      const Eigen::Vector3d& e = motion.euler(f, j).xyz_deg;
      out.euler.insert(out.euler.end(), {e.x(), e.y(), e.z()});
    }
  }
  return out;
}

// A Motion whose frame t is `source`'s frame frames[t], copied (what the
// rerank built before it read the aligned clip in place).
Motion copied_frames(const Motion& source, const std::vector<int>& frames) {
  Motion out(source.skeleton_ptr(), source.fps(), static_cast<int>(frames.size()),
             source.has_euler());
  for (std::size_t t = 0; t < frames.size(); ++t) {
    for (int j = 0; j < source.joint_count(); ++j) {
      out.rotation(static_cast<int>(t), j) = source.rotation(frames[t], j);
      out.euler(static_cast<int>(t), j) = source.euler(frames[t], j);
    }
  }
  return out;
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_same_bits(const Eigen::MatrixXd& got, const Eigen::MatrixXd& expected,
                      const std::string& what) {
  ASSERT_EQ(got.rows(), expected.rows()) << what;
  ASSERT_EQ(got.cols(), expected.cols()) << what;
  for (Eigen::Index c = 0; c < got.cols(); ++c) {
    for (Eigen::Index r = 0; r < got.rows(); ++r)
      ASSERT_EQ(bits(got(r, c)), bits(expected(r, c))) << what << " row " << r << " col " << c;
  }
}

std::optional<ErrorKind> error_of(const auto& make, std::string* message = nullptr) {
  try {
    make();
  } catch (const Error& e) {
    if (message) *message = e.what();
    return e.kind();
  }
  return std::nullopt;
}

TEST(PoseTrack, OfAMotionReadsItsSelectedJoints) {
  const Motion motion = testing::walking_clip(7);
  const PoseTrack track(motion, kJoints, 0);
  EXPECT_EQ(track.frame_count(), 7);
  EXPECT_EQ(track.fps(), motion.fps());
  EXPECT_EQ(track.joint_count(), 5);
  EXPECT_TRUE(track.has_euler());
  EXPECT_EQ(track.motion(), &motion);
  EXPECT_EQ(track.root(), 0);
  for (int f = 0; f < 7; ++f) {
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(track.rotation(f, i).coeffs(), motion.rotation(f, kJoints[i]).coeffs());
      EXPECT_EQ(track.euler_deg(f, i), motion.euler(f, kJoints[i]).xyz_deg);
    }
  }
}

TEST(PoseTrack, OfArraysReadsWxyzAndDegrees) {
  // Two frames of two joints, values by hand.
  const std::vector<double> rotations = {1, 0, 0, 0, 0.5, 0.5, 0.5, 0.5, 0, 1, 0, 0, 2, 3, 4, 5};
  const std::vector<double> euler = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const PoseTrack track = PoseTrack::of_arrays(30.0, 2, 2, rotations, euler);
  EXPECT_EQ(track.frame_count(), 2);
  EXPECT_EQ(track.joint_count(), 2);
  EXPECT_EQ(track.motion(), nullptr);
  const Eigen::Quaterniond q = track.rotation(1, 1);  // not unit: read as stored
  EXPECT_EQ(q.w(), 2);
  EXPECT_EQ(q.x(), 3);
  EXPECT_EQ(q.y(), 4);
  EXPECT_EQ(q.z(), 5);
  EXPECT_EQ(track.rotation(1, 0).x(), 1);
  EXPECT_EQ(track.euler_deg(1, 0), Eigen::Vector3d(7, 8, 9));
  EXPECT_FALSE(PoseTrack::of_arrays(30.0, 2, 2, rotations, {}).has_euler());
}

TEST(PoseTrack, AFrameMapPicksTheStoredFrames) {
  const Motion motion = testing::walking_clip(6);
  const Arrays arrays = arrays_of(motion, kJoints);
  const std::vector<int> frames = {0, 0, 3, 5, 5, 5, 2, 1};
  const PoseTrack track =
      PoseTrack::of_mapped_arrays(120.0, 6, 5, arrays.rotations, arrays.euler, frames);
  EXPECT_EQ(track.frame_count(), 8);
  for (int t = 0; t < 8; ++t) {
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(track.rotation(t, i).coeffs(), motion.rotation(frames[t], kJoints[i]).coeffs());
      EXPECT_EQ(track.euler_deg(t, i), motion.euler(frames[t], kJoints[i]).xyz_deg);
    }
  }
}

TEST(PoseTrack, RefusesFramesAndArraysItDoesNotHave) {
  const Motion motion = testing::walking_clip(4);
  const Arrays arrays = arrays_of(motion, kJoints);
  std::string message;
  for (const std::vector<int>& frames : {std::vector<int>{0, 4}, std::vector<int>{-1, 0}}) {
    EXPECT_EQ(error_of(
                  [&] {
                    return PoseTrack::of_mapped_arrays(120.0, 4, 5, arrays.rotations, arrays.euler,
                                                       frames);
                  },
                  &message),
              ErrorKind::kInvalidArgument);
    EXPECT_NE(message.find("alignment refers to a frame the clip does not have"), std::string::npos)
        << message;
  }
  EXPECT_EQ(error_of([&] { return PoseTrack::of_arrays(120.0, 5, 5, arrays.rotations, {}); }),
            ErrorKind::kInvalidArgument);
  EXPECT_EQ(error_of([&] {
              return PoseTrack::of_arrays(120.0, 4, 5, arrays.rotations,
                                          std::span(arrays.euler).first(3));
            }),
            ErrorKind::kInvalidArgument);
  EXPECT_EQ(error_of([&] { return PoseTrack(motion, {0, 9}, 0); }), ErrorKind::kIncompatible);
  EXPECT_EQ(error_of([&] { return PoseTrack(motion, {0}, -1); }), ErrorKind::kIncompatible);
}

TEST(PoseTrack, SeriesOfArraysAreTheMotionsBitForBit) {
  const Motion a = testing::walking_clip(40, 0.0);
  const Motion b = testing::walking_clip(40, 0.9);
  const Arrays arrays_a = arrays_of(a, kJoints);
  const PoseTrack track_a = PoseTrack::of_arrays(120.0, 40, 5, arrays_a.rotations, arrays_a.euler);
  const PoseTrack track_b(b, kJoints, 0);
  for (Parameterisation p : kAllParameterisations) {
    const std::string name(parameterisation_name(p));
    Eigen::MatrixXd expected, got;
    extract_series(a, kJoints, p, expected);
    extract_series(track_a, p, got);
    expect_same_bits(got, expected, name + " alone");
    Eigen::MatrixXd expected_a, expected_b, got_a, got_b;
    extract_pair_series(a, kJoints, b, kJoints, p, expected_a, expected_b);
    extract_pair_series(track_a, track_b, p, got_a, got_b);
    expect_same_bits(got_a, expected_a, name + " pair, a");
    expect_same_bits(got_b, expected_b, name + " pair, b");
  }
}

TEST(PoseTrack, SeriesOfAMappedTrackAreThoseOfTheCopiedFrames) {
  const Motion source = testing::walking_clip(30, 0.4);
  const Arrays arrays = arrays_of(source, kJoints);
  std::vector<int> frames;
  for (int t = 0; t < 45; ++t) frames.push_back((t * 2) / 3);  // a warp that repeats frames
  const PoseTrack track =
      PoseTrack::of_mapped_arrays(120.0, 30, 5, arrays.rotations, arrays.euler, frames);
  const Motion copied = copied_frames(source, frames);
  for (Parameterisation p : kAllParameterisations) {
    Eigen::MatrixXd expected, got;
    extract_series(copied, kJoints, p, expected);
    extract_series(track, p, got);
    expect_same_bits(got, expected, std::string(parameterisation_name(p)));
  }
}

TEST(PoseTrack, SameSamplesMeansSameStorageFramesJointsAndRoot) {
  const Motion motion = testing::walking_clip(5);
  const Motion copy = motion.clone();
  EXPECT_TRUE(PoseTrack(motion, kJoints, 0).same_samples(PoseTrack(motion, kJoints, 0)));
  EXPECT_FALSE(PoseTrack(motion, kJoints, 0).same_samples(PoseTrack(copy, kJoints, 0)));
  EXPECT_FALSE(PoseTrack(motion, kJoints, 0).same_samples(PoseTrack(motion, {5, 1}, 0)));
  EXPECT_FALSE(PoseTrack(motion, kJoints, 0).same_samples(PoseTrack(motion, kJoints, 1)));
  const Arrays arrays = arrays_of(motion, kJoints);
  const std::vector<int> frames = {0, 1, 2, 3, 4};
  const PoseTrack plain = PoseTrack::of_arrays(120.0, 5, 5, arrays.rotations, arrays.euler);
  EXPECT_TRUE(
      plain.same_samples(PoseTrack::of_arrays(120.0, 5, 5, arrays.rotations, arrays.euler)));
  EXPECT_FALSE(plain.same_samples(
      PoseTrack::of_mapped_arrays(120.0, 5, 5, arrays.rotations, arrays.euler, frames)));
}

}  // namespace
}  // namespace motionsim

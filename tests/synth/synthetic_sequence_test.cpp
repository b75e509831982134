// Long synthetic sequences: the ground truth (which movement occupies which
// frames) checked against the takes regenerated independently, exact
// length, smooth transitions, determinism, and the streamed BVH against the
// BVH writer.
#include "motionsim/synth/synthetic_sequence.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;
constexpr int kHips = static_cast<int>(HumanJoint::kHips);

SynthSequenceOptions small_options() {
  SynthSequenceOptions options;
  options.takes.movements = 6;
  options.takes.frames = 60;
  options.takes.fps = 60.0;
  options.takes.seed = 3;
  options.frames = 2000;
  options.transition_s = 0.25;  // 15 frames
  return options;
}

double rounded(double v) { return std::nearbyint(v * 1e4) / 1e4; }

TEST(SyntheticSequence, SegmentsAreTheTakesTheySayTheyAre) {
  const SynthSequenceOptions options = small_options();
  const SynthSequence sequence = generate_synthetic_sequence(options, 1);
  ASSERT_EQ(sequence.motion.frame_count(), 2000);
  ASSERT_GE(sequence.segments.size(), 20u);  // 2000 / (60 +- 15% + 15)
  // The performances, regenerated on their own from the recorded seed.
  SynthOptions takes = options.takes;
  takes.seed = sequence.takes_seed;
  takes.takes = static_cast<int>(sequence.segments.size());
  int expected_first = 0;
  for (std::size_t k = 0; k < sequence.segments.size(); ++k) {
    const SynthSegment& s = sequence.segments[k];
    SCOPED_TRACE(::testing::Message() << "segment " << k << " " << s.movement_name);
    EXPECT_EQ(s.take, static_cast<int>(k) + 1);
    EXPECT_EQ(s.first_frame, expected_first);  // transitions of exactly 15 frames between
    if (k > 0) {
      EXPECT_NE(s.movement, sequence.segments[k - 1].movement);  // never the same twice in a row
    }
    const SynthTake take = generate_synthetic_take(takes, s.movement, s.take);
    EXPECT_EQ(s.movement_name, take.movement_name);
    EXPECT_EQ(s.parameters.take_seed, take.parameters.take_seed);
    const int frames = s.last_frame - s.first_frame + 1;
    EXPECT_EQ(s.complete, frames == take.motion.frame_count());
    if (k + 1 < sequence.segments.size()) {
      EXPECT_TRUE(s.complete);
    }
    ASSERT_EQ(static_cast<int>(s.canonical_time_of_frame.size()), frames);
    // Every joint but the root's yaw as the take has it (rounded to 1e-4);
    // the yaw shifted by one constant (the heading it continues).
    const double heading = sequence.motion.euler(s.first_frame, kHips).xyz_deg.y() -
                           take.motion.euler(0, kHips).xyz_deg.y();
    for (int f = 0; f < frames; ++f) {
      ASSERT_EQ(s.canonical_time_of_frame[f], take.canonical_time_of_frame[f]);
      for (int j = 0; j < kHumanJointCount; ++j) {
        for (int axis = 0; axis < 3; ++axis) {
          const double expected = j == kHips && axis == 1
                                      ? take.motion.euler(f, j).xyz_deg[axis] + heading
                                      : take.motion.euler(f, j).xyz_deg[axis];
          ASSERT_NEAR(sequence.motion.euler(s.first_frame + f, j).xyz_deg[axis], rounded(expected),
                      2e-4)
              << "frame " << f << " joint " << j << " axis " << axis;
        }
      }
      // The height is the take's; the path on the floor the take's, turned
      // by the heading (distances kept).
      ASSERT_NEAR(sequence.motion.translation(s.first_frame + f, 0).y(),
                  rounded(take.motion.translation(f, 0).y()), 1e-4);
      const Eigen::Vector3d path = sequence.motion.translation(s.first_frame + f, 0) -
                                   sequence.motion.translation(s.first_frame, 0);
      const Eigen::Vector3d take_path =
          take.motion.translation(f, 0) - take.motion.translation(0, 0);
      ASSERT_NEAR(std::hypot(path.x(), path.z()), std::hypot(take_path.x(), take_path.z()), 3e-4);
    }
    expected_first = s.last_frame + 1 + 15;
  }
  // The sequence ends exactly at its length, inside a performance or a transition.
  const SynthSegment& last = sequence.segments.back();
  EXPECT_LE(last.last_frame, 1999);
  EXPECT_GE(last.last_frame + 15, 1999);
}

TEST(SyntheticSequence, TransitionsAreSmooth) {
  // Frame-to-frame steps of every channel at the joins (transitions and
  // their ends) are no larger than inside the performances: no jumps.
  const SynthSequenceOptions options = small_options();
  const SynthSequence sequence = generate_synthetic_sequence(options, 2);
  const Motion& m = sequence.motion;
  double largest_inside = 0.0;
  double largest_join = 0.0;
  std::vector<bool> in_segment(static_cast<std::size_t>(m.frame_count()), false);
  for (const SynthSegment& s : sequence.segments) {
    for (int f = s.first_frame; f <= s.last_frame; ++f) in_segment[f] = true;
  }
  for (int f = 1; f < m.frame_count(); ++f) {
    double step = 0.0;
    for (int j = 0; j < kHumanJointCount; ++j) {
      step =
          std::max(step, (m.euler(f, j).xyz_deg - m.euler(f - 1, j).xyz_deg).cwiseAbs().maxCoeff());
    }
    step = std::max(step, (m.translation(f, 0) - m.translation(f - 1, 0)).cwiseAbs().maxCoeff());
    double& largest = in_segment[f] && in_segment[f - 1] ? largest_inside : largest_join;
    largest = std::max(largest, step);
  }
  std::cout << "largest step per frame: inside performances " << largest_inside
            << ", in transitions " << largest_join << "\n";
  // The joins move no faster than the performances themselves do.
  EXPECT_GT(largest_join, 0.0);
  EXPECT_LE(largest_join, largest_inside);
}

TEST(SyntheticSequence, DeterministicAndIndependentOfOtherSequences) {
  SynthSequenceOptions options = small_options();
  options.frames = 600;
  const SynthSequence a = generate_synthetic_sequence(options, 3);
  const SynthSequence b = generate_synthetic_sequence(options, 3);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.motion.all_euler().size(); ++i) {
    ASSERT_EQ(a.motion.all_euler()[i].xyz_deg, b.motion.all_euler()[i].xyz_deg);
  }
  const SynthSequence other = generate_synthetic_sequence(options, 4);
  EXPECT_NE(a.motion.euler(300, 5).xyz_deg, other.motion.euler(300, 5).xyz_deg);
  // Writing one sequence or three: Sequence_01 is the same file.
  testing::TempDir one, three;
  write_synthetic_sequences(options, 1, one.path().string());
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    write_synthetic_sequences(options, 3, three.path().string());
  }
  EXPECT_EQ(testing::read_text_file(one.path() / "Sequence_01.bvh"),
            testing::read_text_file(three.path() / "Sequence_01.bvh"));
  EXPECT_EQ(testing::read_text_file(one.path() / "Sequence_01.segments.json"),
            testing::read_text_file(three.path() / "Sequence_01.segments.json"));
  EXPECT_TRUE(fs::exists(three.path() / "Sequence_03.bvh"));
}

TEST(SyntheticSequence, StreamedBvhIsWhatTheBvhWriterWrites) {
  SynthSequenceOptions options = small_options();
  options.frames = 3500;  // several batches of performances
  testing::TempDir dir;
  const SynthSequenceSummary summary = write_synthetic_sequences(options, 1, dir.path().string());
  ASSERT_EQ(summary.sequences.size(), 1u);
  EXPECT_EQ(summary.sequences[0].frame_count, 3500);
  const SynthSequence sequence = generate_synthetic_sequence(options, 1);
  write_bvh_file(sequence.motion, dir.file("written.bvh"));
  EXPECT_EQ(testing::read_text_file(dir.path() / "Sequence_01.bvh"),
            testing::read_text_file(dir.path() / "written.bvh"));
  // And it reads back as generated.
  const Motion loaded = read_bvh_file(dir.file("Sequence_01.bvh"));
  ASSERT_EQ(loaded.frame_count(), 3500);
  for (int f = 0; f < 3500; f += 97) {
    for (int j = 0; j < kHumanJointCount; ++j) {
      ASSERT_EQ(loaded.euler(f, j).xyz_deg, sequence.motion.euler(f, j).xyz_deg) << f << " " << j;
    }
    ASSERT_EQ(loaded.translation(f, 0), sequence.motion.translation(f, 0));
  }
  // The ground truth file lists the same segments.
  const nlohmann::json truth =
      nlohmann::json::parse(testing::read_text_file(dir.path() / "Sequence_01.segments.json"));
  EXPECT_EQ(truth["frame_count"], 3500);
  EXPECT_EQ(truth["takes_seed"], sequence.takes_seed);
  ASSERT_EQ(truth["segments"].size(), sequence.segments.size());
  for (std::size_t k = 0; k < sequence.segments.size(); ++k) {
    EXPECT_EQ(truth["segments"][k]["movement"], sequence.segments[k].movement_name);
    EXPECT_EQ(truth["segments"][k]["first_frame"], sequence.segments[k].first_frame);
    EXPECT_EQ(truth["segments"][k]["last_frame"], sequence.segments[k].last_frame);
    EXPECT_EQ(truth["segments"][k]["canonical_time"].size(),
              sequence.segments[k].canonical_time_of_frame.size());
  }
  // Segments and transitions tile the frames.
  int covered = 0;
  for (const auto& s : truth["segments"])
    covered += s["last_frame"].get<int>() - s["first_frame"].get<int>() + 1;
  for (const auto& t : truth["transitions"])
    covered += t["last_frame"].get<int>() - t["first_frame"].get<int>() + 1;
  EXPECT_EQ(covered, 3500);
  const nlohmann::json manifest =
      nlohmann::json::parse(testing::read_text_file(dir.path() / "sequences.json"));
  EXPECT_EQ(manifest["sequences"][0]["bvh"], "Sequence_01.bvh");
}

TEST(SyntheticSequence, WithoutTransitionsPerformancesAbut) {
  SynthSequenceOptions options = small_options();
  options.transition_s = 0.0;
  options.frames = 500;
  const SynthSequence sequence = generate_synthetic_sequence(options, 1);
  for (std::size_t k = 1; k < sequence.segments.size(); ++k) {
    EXPECT_EQ(sequence.segments[k].first_frame, sequence.segments[k - 1].last_frame + 1);
  }
}

TEST(SyntheticSequence, RefusesBadOptions) {
  SynthSequenceOptions options = small_options();
  for (int frames : {9, kMaxSyntheticSequenceFrames + 1}) {
    options.frames = frames;
    EXPECT_THROW(validate_synth_sequence_options(options), Error) << frames;
  }
  options = small_options();
  for (double t : {-0.1, 10.5, std::nan("")}) {
    options.transition_s = t;
    EXPECT_THROW(validate_synth_sequence_options(options), Error) << t;
  }
  options = small_options();
  testing::TempDir dir;
  EXPECT_THROW(write_synthetic_sequences(options, 0, dir.path().string()), Error);
  EXPECT_THROW(write_synthetic_sequences(options, kMaxSyntheticSequences + 1, dir.path().string()),
               Error);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace motionsim

#pragma once
// Long synthetic recordings: many performances of the synthetic movements in
// a row, joined by smooth transitions, with ground truth saying which
// movement occupies which frames -- a library clip to search in for
// subsequence search (an hour at 120 fps is 432,000 frames).
//
// Sequence NN (1-based) is a chain of performances: performance k is take
// k + 1 of a movement drawn from the first `takes.movements` (never the same
// as the one before), made exactly as synthetic_dataset.h makes takes (its
// own length, timing, gamma, amplitude, offsets and noise) but from the
// sequence's own seed, so a sequence shares no take with a data set of the
// same seed. Each performance continues where the previous one left off: its
// root path is turned to the previous heading (the Hips' yaw channel) and
// moved to the previous position plus the distance covered in the
// transition. Between two performances, `transition_s` seconds of cubic
// Hermite interpolation, per Euler channel and root coordinate, from the
// last frame's value and velocity to the next performance's first (so the
// curves are C1), with white noise like that of the performances around it.
// The sequence is cut to exactly `frames` frames; the last performance may
// be incomplete.
//
// Values are rounded to 1e-4 (degrees, cm), far below the noise, so that a
// BVH line is about half as long as with all 17 digits: an hour of 21 joints
// is 218 MB.
//
// Determinism: a sequence depends on its options and its number only (not on
// how many are written or on threads). The movement order comes from
// std::mt19937_64 seeded by SplitMix64 of (seed, sequence number), the
// transitions' noise from generators seeded per transition.

#include <cstdint>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/synth/synthetic_dataset.h"

namespace motionsim {

inline constexpr int kMaxSyntheticSequenceFrames =
    3'000'000;  // the BVH reader takes 3.19 million of 21 joints
inline constexpr int kMaxSyntheticSequences = 99;

struct SynthSequenceOptions {
  // The performances: the first takes.movements movements, takes.frames
  // canonical frames each (varied as takes are), at takes.fps, from
  // takes.seed, with takes.variation. takes.takes is not used.
  SynthOptions takes;
  int frames = 432000;        // of each sequence, 10..kMaxSyntheticSequenceFrames
  double transition_s = 0.5;  // between two performances, [0, 10]
};

// Throws Error(kInvalidArgument) naming the offending option.
void validate_synth_sequence_options(const SynthSequenceOptions& options);

// One performance within a sequence.
struct SynthSegment {
  int movement = 0;
  std::string movement_name;
  int take = 1;  // its number among the sequence's performances (k + 1)
  SynthTakeParameters parameters;
  int first_frame = 0;  // frames of the sequence it occupies, inclusive
  int last_frame = 0;
  bool complete = true;  // false when the sequence ends inside it
  // Per frame first_frame..last_frame: the canonical time of the movement
  // (as SynthTake::canonical_time_of_frame; a prefix of it when incomplete).
  std::vector<double> canonical_time_of_frame;
};

struct SynthSequence {
  int index = 1;
  // The SynthOptions::seed its performances are made with (segment k is
  // generate_synthetic_take with this seed, movement and take k + 1).
  std::uint64_t takes_seed = 0;
  Motion motion;
  std::vector<SynthSegment> segments;  // in frame order; transitions fill the gaps
  std::string file_stem() const;       // "Sequence_NN"
};

// The whole sequence in memory (about 80 bytes per joint and frame: for
// tests and short sequences; write_synthetic_sequences streams).
SynthSequence generate_synthetic_sequence(const SynthSequenceOptions& options, int index);

struct SynthWrittenSequence {
  int index = 1;
  std::string bvh_path;
  std::string segments_path;
  int frame_count = 0;
  int segment_count = 0;
};

struct SynthSequenceSummary {
  std::string out_dir;
  std::string manifest_path;
  std::vector<SynthWrittenSequence> sequences;
};

// Writes Sequence_NN.bvh and Sequence_NN.segments.json (the ground truth,
// docs/synth.md) for NN = 1..count, and sequences.json listing them, into
// `out_dir` (created when missing; other files are left alone). The BVH is
// written as it is generated, never held whole, through a temporary file
// renamed into place; byte for byte what write_bvh_file writes for
// generate_synthetic_sequence's motion. Throws Error(kInvalidArgument) for bad options
// and Error(kOutputNotWritable) when the folder cannot be created or written.
SynthSequenceSummary write_synthetic_sequences(const SynthSequenceOptions& options, int count,
                                               const std::string& out_dir);

}  // namespace motionsim

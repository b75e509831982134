// Long synthetic recordings (include/motionsim/synth/synthetic_sequence.h):
// performances chained with transitions, generated a batch of performances
// at a time (the takes in parallel), and streamed to BVH.
#include "motionsim/synth/synthetic_sequence.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>

#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/synth/human_skeleton.h"
#include "random.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using detail::SynthRandom;

constexpr int kFormatVersion = 1;
constexpr double kValuesPerUnit = 1e4;  // values are rounded to 1 / kValuesPerUnit (degrees, cm)
constexpr int kVelocityFrames = 8;  // a performance's end velocities: mean over this many frames
constexpr int kBatchPerformances = 32;      // performances made together (in parallel)
constexpr double kRootNoiseCmPerDeg = 0.5;  // as in the takes
constexpr int kHips = static_cast<int>(HumanJoint::kHips);
// Streams of random numbers of a sequence, kept apart by these tags.
constexpr std::uint64_t kOrderTag = 0x5345'5155'454e'4345ULL;  // "SEQUENCE"
constexpr std::uint64_t kTakeTag = 0x5441'4b45'5345'4544ULL;   // "TAKESEED"
constexpr std::uint64_t kNoiseTag = 0x4e4f'4953'4553'4551ULL;  // "NOISESEQ"

std::uint64_t sequence_seed(std::uint64_t seed, std::uint64_t tag, std::uint64_t index) {
  return detail::splitmix64(detail::splitmix64(seed ^ tag) ^ index);
}

std::uint64_t takes_seed(const SynthSequenceOptions& options, int index) {
  return sequence_seed(options.takes.seed, kTakeTag, static_cast<std::uint64_t>(index));
}

double round_value(double value) { return std::nearbyint(value * kValuesPerUnit) / kValuesPerUnit; }

// One frame of the sequence: every joint's Euler angles and the root's position.
struct Frame {
  Frame() {
    for (Eigen::Vector3d& e : euler_deg) e.setZero();
  }
  std::array<Eigen::Vector3d, kHumanJointCount> euler_deg;
  Eigen::Vector3d root_cm = Eigen::Vector3d::Zero();
};

Frame operator+(const Frame& a, const Frame& b) {
  Frame out;
  for (int j = 0; j < kHumanJointCount; ++j) out.euler_deg[j] = a.euler_deg[j] + b.euler_deg[j];
  out.root_cm = a.root_cm + b.root_cm;
  return out;
}
Frame operator*(double s, const Frame& a) {
  Frame out;
  for (int j = 0; j < kHumanJointCount; ++j) out.euler_deg[j] = s * a.euler_deg[j];
  out.root_cm = s * a.root_cm;
  return out;
}

// Turns a horizontal offset by `heading_deg` about the vertical (a positive
// heading turns the body to its left, +Z towards +X, as the Hips' yaw does).
Eigen::Vector3d turn(const Eigen::Vector3d& v, double heading_deg) {
  const double a = heading_deg * std::numbers::pi / 180.0;
  return Eigen::Vector3d(std::cos(a) * v.x() + std::sin(a) * v.z(), v.y(),
                         -std::sin(a) * v.x() + std::cos(a) * v.z());
}

// A performance placed in the sequence: its Hips' yaw shifted by `heading`,
// its root path (relative to its first frame) turned by it and started at
// `start` (x and z; y as generated).
struct Placement {
  double heading_deg = 0.0;
  Eigen::Vector3d start_cm = Eigen::Vector3d::Zero();
};

Frame placed_frame(const Motion& motion, int f, const Placement& p) {
  Frame out;
  for (int j = 0; j < kHumanJointCount; ++j) out.euler_deg[j] = motion.euler(f, j).xyz_deg;
  out.euler_deg[kHips].y() += p.heading_deg;
  const Eigen::Vector3d& root = motion.translation(f, 0);
  Eigen::Vector3d travel = turn(root - motion.translation(0, 0), p.heading_deg);
  travel.y() = 0.0;
  out.root_cm = p.start_cm + travel;
  out.root_cm.y() = root.y();
  return out;
}

// Velocity (per frame) at a performance's first or last frame.
Frame end_velocity(const Motion& motion, const Placement& p, bool at_end) {
  const int n = motion.frame_count();
  const int w = std::min(kVelocityFrames, n - 1);
  const int a = at_end ? n - 1 - w : 0;
  const int b = at_end ? n - 1 : w;
  return (1.0 / w) * (placed_frame(motion, b, p) + (-1.0) * placed_frame(motion, a, p));
}

// Builds a sequence frame by frame, a batch of performances at a time.
class SequenceBuilder {
 public:
  SequenceBuilder(const SynthSequenceOptions& options, int index)
      : options_(options),
        index_(index),
        generator_([&] {
          SynthOptions o = options.takes;
          o.seed = takes_seed(options, index);
          return o;
        }()),
        order_(sequence_seed(options.takes.seed, kOrderTag, static_cast<std::uint64_t>(index))),
        transition_frames_(
            static_cast<int>(std::lround(options.transition_s * options.takes.fps))) {}

  // Appends the next frames (those of one batch of performances and the
  // transitions before them) to `out`; false once the sequence is complete.
  bool next(std::vector<Frame>& out) {
    if (done_ == options_.frames) return false;
    std::vector<int> movements(kBatchPerformances);
    for (int& m : movements) {
      const int count = options_.takes.movements;
      const double u = order_.uniform01();
      m = previous_movement_ < 0 || count == 1
              ? std::min(count - 1, static_cast<int>(u * count))
              : (previous_movement_ + 1 + std::min(count - 2, static_cast<int>(u * (count - 1)))) %
                    count;
      previous_movement_ = m;
    }
    std::vector<std::optional<SynthTake>> takes(static_cast<std::size_t>(kBatchPerformances));
    const int first_take = performances_ + 1;
    tbb::parallel_for(tbb::blocked_range<int>(0, kBatchPerformances, 1),
                      [&](const tbb::blocked_range<int>& r) {
                        for (int k = r.begin(); k != r.end(); ++k)
                          takes[k].emplace(generator_.take(movements[k], first_take + k));
                      });
    for (const std::optional<SynthTake>& take : takes) {
      if (!append(*take, out)) return false;
    }
    return done_ < options_.frames;
  }

  std::vector<SynthSegment>& segments() { return segments_; }

 private:
  void emit(const Frame& frame, std::vector<Frame>& out) {
    Frame rounded;
    for (int j = 0; j < kHumanJointCount; ++j) {
      for (int axis = 0; axis < 3; ++axis)
        rounded.euler_deg[j][axis] = round_value(frame.euler_deg[j][axis]);
    }
    for (int axis = 0; axis < 3; ++axis) rounded.root_cm[axis] = round_value(frame.root_cm[axis]);
    // A BVH reader unwraps steps of 180 degrees or more; the curves here are
    // smooth, so none occurs (and the file reads back as written).
    if (done_ > 0) {
      for (int j = 0; j < kHumanJointCount; ++j) {
        if ((rounded.euler_deg[j] - last_written_.euler_deg[j]).cwiseAbs().maxCoeff() >= 180.0) {
          throw Error(ErrorKind::kOutputNotWritable,
                      "synthetic sequence: an Euler curve jumps by 180 degrees at frame " +
                          std::to_string(done_));
        }
      }
    }
    last_written_ = rounded;
    out.push_back(rounded);
    ++done_;
  }

  // The transition before `take` and the take itself; false when the
  // sequence ended on the way.
  bool append(const SynthTake& take, std::vector<Frame>& out) {
    const Motion& motion = take.motion;
    Placement placement;
    if (performances_ == 0) {
      placement.start_cm = motion.translation(0, 0);
    } else {
      // Continue the heading the previous performance ended with, and cover
      // in the transition the distance its end and this start speeds imply.
      placement.heading_deg =
          previous_.heading_deg + previous_last_yaw_ - motion.euler(0, kHips).xyz_deg.y();
      const Frame start_velocity = end_velocity(motion, placement, false);
      const double span = transition_frames_ + 1.0;
      Eigen::Vector3d start =
          last_.root_cm + 0.5 * span * (last_velocity_.root_cm + start_velocity.root_cm);
      start.y() = 0.0;
      placement.start_cm = start;
      const Frame first = placed_frame(motion, 0, placement);
      // Cubic Hermite from (last, velocity) to (first, velocity) over span
      // frame steps, plus white noise like the performances'.
      SynthRandom noise(sequence_seed(
          options_.takes.seed, kNoiseTag,
          (static_cast<std::uint64_t>(index_) << 32) | static_cast<std::uint64_t>(performances_)));
      const double sigma = 0.5 * (previous_noise_deg_ + take.parameters.noise_deg);
      for (int i = 1; i <= transition_frames_; ++i) {
        if (done_ == options_.frames) return false;
        const double t = i / span;
        const double t2 = t * t;
        const double t3 = t2 * t;
        Frame frame = (2 * t3 - 3 * t2 + 1) * last_ + ((t3 - 2 * t2 + t) * span) * last_velocity_ +
                      (-2 * t3 + 3 * t2) * first + ((t3 - t2) * span) * start_velocity;
        if (sigma > 0.0) {
          for (int j = 0; j < kHumanJointCount; ++j) {
            for (int axis = 0; axis < 3; ++axis) frame.euler_deg[j][axis] += sigma * noise.normal();
          }
          for (int axis = 0; axis < 3; ++axis)
            frame.root_cm[axis] += kRootNoiseCmPerDeg * sigma * noise.normal();
        }
        emit(frame, out);
      }
    }
    SynthSegment segment;
    segment.movement = take.movement;
    segment.movement_name = take.movement_name;
    segment.take = take.take;
    segment.parameters = take.parameters;
    segment.first_frame = done_;
    const int n = motion.frame_count();
    int f = 0;
    for (; f < n && done_ < options_.frames; ++f) emit(placed_frame(motion, f, placement), out);
    segment.last_frame = done_ - 1;
    segment.complete = f == n;
    segment.canonical_time_of_frame.assign(take.canonical_time_of_frame.begin(),
                                           take.canonical_time_of_frame.begin() + f);
    segments_.push_back(std::move(segment));
    ++performances_;
    previous_ = placement;
    previous_last_yaw_ = motion.euler(n - 1, kHips).xyz_deg.y();
    previous_noise_deg_ = take.parameters.noise_deg;
    last_ = placed_frame(motion, n - 1, placement);
    last_velocity_ = end_velocity(motion, placement, true);
    return f == n;
  }

  const SynthSequenceOptions& options_;
  int index_;
  SynthTakeGenerator generator_;
  SynthRandom order_;
  int transition_frames_;
  int done_ = 0;
  int performances_ = 0;
  int previous_movement_ = -1;
  Placement previous_;
  double previous_last_yaw_ = 0.0;
  double previous_noise_deg_ = 0.0;
  Frame last_;
  Frame last_velocity_;
  Frame last_written_;
  std::vector<SynthSegment> segments_;
};

// The BVH text before the frames, and the channels of each frame line (joint
// and axis, position or rotation), taken from what write_bvh writes for the
// synthetic skeleton so that the two agree byte for byte.
struct BvhLayout {
  std::string header;
  struct Value {
    int joint;
    int axis;
    bool position;
  };
  std::vector<Value> values;
};

BvhLayout bvh_layout(double fps, int frames) {
  const std::shared_ptr<const Skeleton> skeleton = make_human_skeleton();
  std::ostringstream text;
  write_bvh(Motion(skeleton, fps, 1, true), text);
  const std::string one = text.str();
  BvhLayout layout;
  const std::size_t motion = one.find("MOTION\n");
  layout.header = one.substr(0, motion);
  std::array<char, 32> buffer;
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), 1.0 / fps);
  layout.header += "MOTION\nFrames: " + std::to_string(frames) +
                   "\nFrame Time: " + std::string(buffer.data(), end) + "\n";
  std::istringstream lines(layout.header);
  std::string line;
  int joint = -1;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "ROOT" || word == "JOINT") {
      std::string name;
      words >> name;
      joint = skeleton->find(name).value();
    } else if (word == "CHANNELS") {
      int count = 0;
      words >> count;
      for (int c = 0; c < count; ++c) {
        std::string channel;
        words >> channel;
        layout.values.push_back(
            {joint, channel[0] - 'X', channel.find("position") != std::string::npos});
      }
    }
  }
  return layout;
}

void append_frames(const BvhLayout& layout, const Frame* frames, int count, std::string& text) {
  std::array<char, 32> buffer;
  for (int f = 0; f < count; ++f) {
    bool first = true;
    for (const BvhLayout::Value& v : layout.values) {
      const double value =
          v.position ? frames[f].root_cm[v.axis] : frames[f].euler_deg[v.joint][v.axis];
      if (!first) text += ' ';
      first = false;
      const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
      text.append(buffer.data(), end);
    }
    text += '\n';
  }
}

Json segments_json(const SynthSequence& sequence, const SynthSequenceOptions& options,
                   int frame_count, int transition_frames) {
  const double fps = options.takes.fps;
  Json segments = Json::array();
  Json transitions = Json::array();
  int previous_last = -1;
  for (const SynthSegment& s : sequence.segments) {
    if (s.first_frame > previous_last + 1) {
      transitions.push_back(
          Json{{"first_frame", previous_last + 1}, {"last_frame", s.first_frame - 1}});
    }
    previous_last = s.last_frame;
    segments.push_back(Json{{"movement", s.movement_name},
                            {"take", s.take},
                            {"take_seed", s.parameters.take_seed},
                            {"first_frame", s.first_frame},
                            {"last_frame", s.last_frame},
                            {"start_s", s.first_frame / fps},
                            {"end_s", s.last_frame / fps},
                            {"complete", s.complete},
                            {"canonical_time", s.canonical_time_of_frame}});
  }
  if (previous_last + 1 < frame_count) {
    transitions.push_back(
        Json{{"first_frame", previous_last + 1}, {"last_frame", frame_count - 1}});
  }
  return Json{{"format", "motionsim-synth-sequence"},
              {"version", kFormatVersion},
              {"sequence", sequence.index},
              {"bvh", sequence.file_stem() + ".bvh"},
              {"fps", fps},
              {"frame_count", frame_count},
              {"canonical_frame_count", options.takes.frames},
              {"seed", options.takes.seed},
              {"takes_seed", sequence.takes_seed},
              {"transition_frames", transition_frames},
              {"values_rounded_to", 1.0 / kValuesPerUnit},
              // Per segment: the movement performed in frames first..last
              // (inclusive), and per frame its canonical time u in [0, 1];
              // canonical frame = u (canonical_frame_count - 1).
              {"segments", segments},
              {"transitions", transitions}};
}

int transition_frames(const SynthSequenceOptions& options) {
  return static_cast<int>(std::lround(options.transition_s * options.takes.fps));
}

}  // namespace

void validate_synth_sequence_options(const SynthSequenceOptions& options) {
  validate_synth_options(options.takes);
  if (options.frames < 10 || options.frames > kMaxSyntheticSequenceFrames) {
    throw_invalid_field("sequence_frames", "sequence_frames must be 10.." +
                                               std::to_string(kMaxSyntheticSequenceFrames) +
                                               " frames, got " + std::to_string(options.frames));
  }
  if (!(options.transition_s >= 0.0 && options.transition_s <= 10.0)) {
    throw_invalid_field("transition_s", "transition_s must be in [0, 10] seconds, got " +
                                            std::to_string(options.transition_s));
  }
}

std::string SynthSequence::file_stem() const {
  return "Sequence_" + std::string(index < 10 ? "0" : "") + std::to_string(index);
}

SynthSequence generate_synthetic_sequence(const SynthSequenceOptions& options, int index) {
  validate_synth_sequence_options(options);
  if (index < 1 || index > kMaxSyntheticSequences)
    throw_invalid_argument("sequence number out of range");
  SynthSequence sequence{index,
                         takes_seed(options, index),
                         Motion(make_human_skeleton(), options.takes.fps, options.frames, true),
                         {}};
  SequenceBuilder builder(options, index);
  std::vector<Frame> frames;
  int f = 0;
  bool more = true;
  while (more) {
    frames.clear();
    more = builder.next(frames);
    for (const Frame& frame : frames) {
      for (int j = 0; j < kHumanJointCount; ++j)
        sequence.motion.set_euler(f, j, EulerAngles{frame.euler_deg[j]});
      sequence.motion.translation(f, 0) = frame.root_cm;
      ++f;
    }
  }
  sequence.segments = std::move(builder.segments());
  return sequence;
}

SynthSequenceSummary write_synthetic_sequences(const SynthSequenceOptions& options, int count,
                                               const std::string& out_dir) {
  if (out_dir.empty()) throw_invalid_argument("no output folder given");
  validate_synth_sequence_options(options);
  if (count < 1 || count > kMaxSyntheticSequences) {
    throw_invalid_field("sequences", "sequences must be 1.." +
                                         std::to_string(kMaxSyntheticSequences) + ", got " +
                                         std::to_string(count));
  }
  ensure_output_folder(out_dir, "cannot write output: not a folder", "output folder");
  const fs::path dir(out_dir);
  const BvhLayout layout = bvh_layout(options.takes.fps, options.frames);
  SynthSequenceSummary summary;
  summary.out_dir = out_dir;
  Json listed = Json::array();
  for (int index = 1; index <= count; ++index) {
    SynthSequence sequence{index,
                           takes_seed(options, index),
                           Motion(make_human_skeleton(), options.takes.fps, 1, true),
                           {}};
    SequenceBuilder builder(options, index);
    SynthWrittenSequence written;
    written.index = index;
    written.bvh_path = (dir / (sequence.file_stem() + ".bvh")).string();
    written.segments_path = (dir / (sequence.file_stem() + ".segments.json")).string();
    int frame_count = 0;
    write_file_atomic(written.bvh_path, [&](std::ostream& out) {
      out << layout.header;
      std::vector<Frame> frames;
      constexpr int kFramesPerText = 1024;
      std::vector<std::string> texts;
      bool more = true;
      while (more) {
        frames.clear();
        more = builder.next(frames);
        const int n = static_cast<int>(frames.size());
        const int pieces = (n + kFramesPerText - 1) / kFramesPerText;
        texts.assign(static_cast<std::size_t>(pieces), {});
        tbb::parallel_for(tbb::blocked_range<int>(0, pieces, 1),
                          [&](const tbb::blocked_range<int>& r) {
                            for (int p = r.begin(); p != r.end(); ++p) {
                              const int first = p * kFramesPerText;
                              append_frames(layout, frames.data() + first,
                                            std::min(kFramesPerText, n - first), texts[p]);
                            }
                          });
        for (const std::string& text : texts)
          out.write(text.data(), static_cast<std::streamsize>(text.size()));
        frame_count += n;
      }
    });
    sequence.segments = std::move(builder.segments());
    written.frame_count = frame_count;
    written.segment_count = static_cast<int>(sequence.segments.size());
    write_file_atomic(
        written.segments_path,
        segments_json(sequence, options, frame_count, transition_frames(options)).dump(1) + "\n");
    listed.push_back(Json{{"sequence", index},
                          {"bvh", sequence.file_stem() + ".bvh"},
                          {"segments", sequence.file_stem() + ".segments.json"},
                          {"frame_count", frame_count},
                          {"segment_count", written.segment_count}});
    summary.sequences.push_back(std::move(written));
  }
  Json movements = Json::array();
  for (int m = 0; m < options.takes.movements; ++m) movements.push_back(synthetic_movement_name(m));
  const Json manifest{{"format", "motionsim-synth-sequences"},
                      {"version", kFormatVersion},
                      {"generator", "motionsim synth --sequence"},
                      {"skeleton", "motionsim human (21 joints, Vicon/CMU names, cm, Y up)"},
                      {"options",
                       {{"movements", options.takes.movements},
                        {"frames", options.takes.frames},
                        {"fps", options.takes.fps},
                        {"seed", options.takes.seed},
                        {"sequence_frames", options.frames},
                        {"transition_s", options.transition_s}}},
                      {"movements", movements},
                      {"sequences", listed}};
  summary.manifest_path = (dir / "sequences.json").string();
  write_file_atomic(summary.manifest_path, manifest.dump(2) + "\n");
  return summary;
}

}  // namespace motionsim

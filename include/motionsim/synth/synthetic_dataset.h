#pragma once
// The built-in synthetic data set: several takes of each synthetic movement,
// varied the way repeated performances vary (the transforms of the paper's
// Figure 1 plus timing), with each take's exact time map to the movement's
// canonical timing as ground truth.
//
// A take of `n` frames samples its movement at canonical time
//   u_i = c(s_i),  s_i = i / (n - 1),
//   c(s) = s + sum_k a_k sin(k pi s) / (k pi),  k = 1..3,
// a smooth monotone warp (c(0) = 0, c(1) = 1, c'(s) = 1 + sum a_k cos(k pi s)
// >= 1 - sum |a_k| > 0). Each joint-axis curve x(u) of the movement, with
// canonical range [lo, hi] and mean m over u, then becomes
//   g(x) = lo + (hi - lo) ((x - lo) / (hi - lo))^gamma     (gamma on the normalised curve)
//   x'   = m + amplitude (g(x) - m) + drift_j(u) + offset_j + noise
// with per-take amplitude and gamma, a smooth per-take drift
// drift_j(u) = sum_k b_k sin(k pi u + phi_k), k = 1..4, per joint-axis
// offsets and white Gaussian noise drawn per frame. Locked hinge channels
// (is_locked_human_channel) stay exactly as authored (0). The time-warp
// bounds and the drift are scaled per movement by
// synthetic_movement_repeatability(), and the trunk's offsets and drift by
// 0.25. The defaults are fitted to the BCU takes (docs/synth.md). The root's travel from its start
// is scaled by amplitude, shifted by a floor offset, and its height recomputed from the new leg
// angles so the feet stay on the floor. See docs/synth.md.
//
// Everything is drawn from std::mt19937_64 (specified exactly by the C++
// standard) through motionsim's own uniform and normal transforms, seeded per
// take from (seed, movement, take): the same options give the same takes, and
// a take does not depend on how many movements or takes were asked for.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/synth/movement.h"

namespace motionsim {

// Ranges the per-take variation is drawn from (uniformly unless stated).
// Setting a range to zero width (or noise to 0) switches that transform off.
struct SynthVariation {
  double length_jitter = 0.15;  // frames x U(1 - j, 1 + j), rounded
  double time_warp =
      1.5;  // scales the bounds 0.2, 0.1, 0.05 of a_1, a_2, a_3 (x repeatability, at most 2)
  double offset_deg = 2.7;         // per joint-axis offset U(-o, o)
  double root_offset_cm = 5.0;     // floor position offset U(-r, r) in x and z
  double amplitude_jitter = 0.08;  // amplitude U(1 - a, 1 + a)
  double gamma_max = 1.15;         // gamma = exp(U(-ln g, ln g)), so in [1/g, g]
  double noise_min_deg = 0.03;     // noise standard deviation U(min, max), degrees
  double noise_max_deg = 0.12;     // (the root position gets 0.5 cm per degree)
  double drift_deg = 4.5;          // RMS of each channel's smooth per-take drift, degrees

  static SynthVariation none();  // every transform off: takes are the canonical movement
};

// Most takes per movement (so that 32 movements give well over 10,000
// distinct takes for search benchmarks).
inline constexpr int kMaxSyntheticTakes = 10000;

struct SynthOptions {
  int movements = 9;   // 1..kMaxSyntheticMovements
  int takes = 3;       // per movement, 1..kMaxSyntheticTakes
  int frames = 300;    // canonical length; each take's varies by length_jitter; 10..100000
  double fps = 120.0;  // (0, 1000]
  std::uint64_t seed = 1;
  SynthVariation variation;
};

// Throws Error(kInvalidArgument) naming the offending option.
void validate_synth_options(const SynthOptions& options);

// What was drawn for one take: enough to reproduce it and to know what the
// metrics should find.
struct SynthTakeParameters {
  std::uint64_t take_seed = 0;
  double length_factor = 1.0;
  std::vector<double> time_warp_coefficients;  // a_1 .. a_3
  double amplitude = 1.0;
  double gamma = 1.0;
  double noise_deg = 0.0;
  double drift_deg = 0.0;
  Eigen::Vector3d root_offset_cm = Eigen::Vector3d::Zero();
  std::vector<EulerAngles> joint_offsets;  // per joint of make_human_skeleton()
};

struct SynthTake {
  int movement = 0;  // index into the synthetic movements
  std::string movement_name;
  int take = 1;  // 1-based
  Motion motion;
  // Per frame of the take: its canonical time u in [0, 1] (0 at the first
  // frame, 1 at the last, strictly increasing). Canonical frame = u (frames - 1),
  // canonical seconds = u (frames - 1) / fps, with the options' frames and fps.
  std::vector<double> canonical_time_of_frame;
  SynthTakeParameters parameters;

  // "<Movement>_<NN>", NN from 01.
  std::string file_stem() const;
};

// Movement-major: all takes of movement 0, then movement 1, ...
std::vector<SynthTake> generate_synthetic_takes(const SynthOptions& options);
// One take alone (the same as the matching element of the above).
SynthTake generate_synthetic_take(const SynthOptions& options, int movement, int take);

// Many takes of the same options, in any order and from any threads: each
// movement's canonical curve statistics (what gamma and amplitude are
// relative to) are computed once, not per take. take(m, t) is
// generate_synthetic_take(options, m, t); t may exceed options.takes (long
// sequences use take numbers of their own, see synthetic_sequence.h).
class SynthTakeGenerator {
 public:
  // Throws Error(kInvalidArgument) for bad options.
  explicit SynthTakeGenerator(const SynthOptions& options);
  const SynthOptions& options() const;
  // 0 <= movement < options().movements, take >= 1.
  SynthTake take(int movement, int take) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

struct SynthWrittenTake {
  std::string movement_name;
  int take = 1;
  std::string bvh_path;
  std::string warp_path;
  int frame_count = 0;
};

struct SynthDatasetSummary {
  std::string out_dir;
  std::string manifest_path;
  std::vector<SynthWrittenTake> takes;
};

// Writes <Movement>_<NN>.bvh, <Movement>_<NN>.warp.json per take and
// manifest.json into `out_dir`, creating it when missing. Only files of
// these names are (over)written; nothing else in the folder is touched or
// removed. Every file is written atomically. Throws Error(kInvalidArgument) for bad
// options and Error(kOutputNotWritable) when the folder cannot be created or written.
SynthDatasetSummary write_synthetic_dataset(const SynthOptions& options,
                                            const std::string& out_dir);

}  // namespace motionsim

// Generating takes: drawing the per-take variation and applying it to the
// canonical movement (formulas in include/motionsim/synth/synthetic_dataset.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "motionsim/core/error.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "random.h"

namespace motionsim {
namespace {

using detail::SynthRandom;

constexpr int kWarpTerms = 3;
constexpr std::array<double, kWarpTerms> kWarpBounds = {0.2, 0.1, 0.05};
// Canonical curves are sampled this finely for their range and mean.
constexpr int kStatSamples = 1025;
// Below this range (degrees) a curve is taken as constant and gamma skipped.
constexpr double kFlatRangeDeg = 1e-9;
constexpr double kRootNoiseCmPerDeg = 0.5;
// The drift of a channel: sum_k b_k sin(k pi u + phi_k), k = 1..kDriftTerms
// (half a cycle to two cycles over the take).
constexpr int kDriftTerms = 4;

struct DriftTerm {
  double amplitude_deg = 0.0;
  double phase = 0.0;
};
using ChannelDrift = std::array<DriftTerm, kDriftTerms>;

// The trunk (spine, neck, head, clavicles) of the BCU takes varies about a
// quarter as much as the limbs (`motionsim measure --joints
// Spine,Spine1,Spine2,Spine3,Neck,RightShoulder,LeftShoulder`: linear-fit
// residual 0.1-1.9 degrees, offsets 0.1-1.4, against 3-7 and 1.4-7 for the
// paper joints; docs/synth.md), so their offsets and drift are scaled down.
constexpr double kTrunkVariation = 0.25;

double variation_scale(int joint) {
  switch (static_cast<HumanJoint>(joint)) {
    case HumanJoint::kSpine:
    case HumanJoint::kSpine1:
    case HumanJoint::kNeck:
    case HumanJoint::kHead:
    case HumanJoint::kLeftShoulder:
    case HumanJoint::kRightShoulder:
      return kTrunkVariation;
    default:
      return 1.0;
  }
}

// Per joint and axis; empty terms for locked channels and without drift.
std::vector<std::array<ChannelDrift, 3>> draw_drift(double drift_deg, SynthRandom& random) {
  std::vector<std::array<ChannelDrift, 3>> drift(kHumanJointCount);
  if (!(drift_deg > 0.0)) return drift;
  // b_k ~ N(0, 2 d^2 / K): the curve's mean square over u is then d^2 on average.
  for (int j = 0; j < kHumanJointCount; ++j) {
    const double scale = variation_scale(j) * drift_deg * std::sqrt(2.0 / kDriftTerms);
    for (int axis = 0; axis < 3; ++axis) {
      if (is_locked_human_channel(j, axis)) continue;
      for (DriftTerm& term : drift[j][axis]) {
        term.amplitude_deg = scale * random.normal();
        term.phase = 2.0 * std::numbers::pi * random.uniform01();
      }
    }
  }
  return drift;
}

double drift_at(const ChannelDrift& drift, double u) {
  double value = 0.0;
  for (int k = 0; k < kDriftTerms; ++k) {
    if (drift[k].amplitude_deg != 0.0)
      value += drift[k].amplitude_deg * std::sin((k + 1) * std::numbers::pi * u + drift[k].phase);
  }
  return value;
}

// Range and mean of every joint-axis curve of one movement over u.
struct CurveStats {
  std::array<Eigen::Vector3d, kHumanJointCount> lo, hi, mean;
};

CurveStats curve_stats(int movement) {
  CurveStats stats;
  for (int j = 0; j < kHumanJointCount; ++j) {
    stats.lo[j].setConstant(std::numeric_limits<double>::infinity());
    stats.hi[j].setConstant(-std::numeric_limits<double>::infinity());
    stats.mean[j].setZero();
  }
  for (int i = 0; i < kStatSamples; ++i) {
    const SynthPose pose =
        evaluate_synthetic_movement(movement, static_cast<double>(i) / (kStatSamples - 1));
    for (int j = 0; j < kHumanJointCount; ++j) {
      stats.lo[j] = stats.lo[j].cwiseMin(pose.joint[j].xyz_deg);
      stats.hi[j] = stats.hi[j].cwiseMax(pose.joint[j].xyz_deg);
      stats.mean[j] += pose.joint[j].xyz_deg / kStatSamples;
    }
  }
  return stats;
}

bool in_range(double value, double lo, double hi) {
  return value >= lo && value <= hi;
}  // false for NaN

void check_range(double value, double lo, double hi, const std::string& what) {
  if (!in_range(value, lo, hi)) {
    throw_invalid_argument(what + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                           "], got " + std::to_string(value));
  }
}

std::uint64_t take_seed(std::uint64_t seed, int movement, int take) {
  std::uint64_t h = detail::splitmix64(seed);
  h = detail::splitmix64(h ^ static_cast<std::uint64_t>(movement));
  return detail::splitmix64(h ^ static_cast<std::uint64_t>(take));
}

// c(s) of the header.
double warp_time(const std::vector<double>& a, double s) {
  double c = s;
  for (int k = 1; k <= static_cast<int>(a.size()); ++k) {
    c += a[k - 1] * std::sin(k * std::numbers::pi * s) / (k * std::numbers::pi);
  }
  return std::clamp(c, 0.0, 1.0);
}

// Gamma on the curve normalised to its canonical range. Odd extension below
// 0, so values a sampling step outside the sampled range stay finite and the
// map stays monotone.
double apply_gamma(double x, double lo, double hi, double gamma) {
  if (gamma == 1.0 || !(hi - lo > kFlatRangeDeg)) return x;
  const double n = (x - lo) / (hi - lo);
  const double g = n >= 0 ? std::pow(n, gamma) : -std::pow(-n, gamma);
  return lo + (hi - lo) * g;
}

SynthTakeParameters draw_parameters(const SynthOptions& options, int movement, std::uint64_t seed,
                                    SynthRandom& random) {
  const SynthVariation& v = options.variation;
  const SynthRepeatability repeatability = synthetic_movement_repeatability(movement);
  // Capped at 2 so that c'(s) >= 1 - 2 (0.2 + 0.1 + 0.05) > 0.
  const double warp_scale = std::min(2.0, v.time_warp * repeatability.time_warp);
  SynthTakeParameters p;
  p.take_seed = seed;
  // The draw order is part of the data set's definition: keep it.
  p.length_factor = random.uniform(1.0 - v.length_jitter, 1.0 + v.length_jitter);
  for (int k = 0; k < kWarpTerms; ++k) {
    const double bound = kWarpBounds[k] * warp_scale;
    p.time_warp_coefficients.push_back(random.uniform(-bound, bound));
  }
  p.amplitude = random.uniform(1.0 - v.amplitude_jitter, 1.0 + v.amplitude_jitter);
  const double log_gamma = std::log(v.gamma_max);
  p.gamma = std::exp(random.uniform(-log_gamma, log_gamma));
  p.noise_deg = random.uniform(v.noise_min_deg, v.noise_max_deg);
  p.root_offset_cm = Eigen::Vector3d(random.uniform(-v.root_offset_cm, v.root_offset_cm), 0.0,
                                     random.uniform(-v.root_offset_cm, v.root_offset_cm));
  p.drift_deg = v.drift_deg * repeatability.drift;
  p.joint_offsets.resize(kHumanJointCount);
  for (int j = 0; j < kHumanJointCount; ++j) {
    for (int axis = 0; axis < 3; ++axis) {
      // Locked hinge channels get no offset (and no draw).
      if (is_locked_human_channel(j, axis)) continue;
      const double bound = variation_scale(j) * v.offset_deg;
      p.joint_offsets[j].xyz_deg[axis] = random.uniform(-bound, bound);
    }
  }
  // An exactly-off transform stays exactly off (uniform(1, 1) is 1, exp(0) is 1).
  return p;
}

SynthTake make_take(const SynthOptions& options, int movement, int take, const CurveStats& stats) {
  const std::uint64_t seed = take_seed(options.seed, movement, take);
  SynthRandom random(seed);
  SynthTake out{movement, synthetic_movement_name(movement),
                take,     Motion(make_human_skeleton(), options.fps, 1, true),
                {},       draw_parameters(options, movement, seed, random)};
  const SynthTakeParameters& p = out.parameters;
  const std::vector<std::array<ChannelDrift, 3>> drift = draw_drift(p.drift_deg, random);
  const int frame_count =
      std::max(2, static_cast<int>(std::lround(options.frames * p.length_factor)));
  out.motion = Motion(make_human_skeleton(), options.fps, frame_count, true);
  out.canonical_time_of_frame.resize(frame_count);

  const SynthPose start = evaluate_synthetic_movement(movement, 0.0);
  for (int f = 0; f < frame_count; ++f) {
    const double s = static_cast<double>(f) / (frame_count - 1);
    const double u = f == frame_count - 1 ? 1.0 : warp_time(p.time_warp_coefficients, s);
    out.canonical_time_of_frame[f] = u;
    const SynthPose canonical = evaluate_synthetic_movement(movement, u);
    SynthPose pose;
    for (int j = 0; j < kHumanJointCount; ++j) {
      Eigen::Vector3d& angles = pose.joint[j].xyz_deg;
      for (int axis = 0; axis < 3; ++axis) {
        if (is_locked_human_channel(j, axis)) {
          angles[axis] =
              canonical.joint[j].xyz_deg[axis];  // a hinge's locked channel: exactly as authored
          continue;
        }
        double x = apply_gamma(canonical.joint[j].xyz_deg[axis], stats.lo[j][axis],
                               stats.hi[j][axis], p.gamma);
        if (p.amplitude != 1.0) x = stats.mean[j][axis] + p.amplitude * (x - stats.mean[j][axis]);
        x += drift_at(drift[j][axis], u);
        x += p.joint_offsets[j].xyz_deg[axis];
        if (p.noise_deg > 0.0) x += p.noise_deg * random.normal();
        angles[axis] = x;
      }
      out.motion.set_euler(f, j, pose.joint[j]);
    }
    Eigen::Vector3d root =
        start.root_cm + p.amplitude * (canonical.root_cm - start.root_cm) + p.root_offset_cm;
    pose.root_cm.y() = p.amplitude * canonical.root_cm.y();  // flight height
    root.y() = root_height_cm(pose);
    if (p.noise_deg > 0.0) {
      for (int axis = 0; axis < 3; ++axis)
        root[axis] += kRootNoiseCmPerDeg * p.noise_deg * random.normal();
    }
    out.motion.translation(f, 0) = root;
  }
  return out;
}

}  // namespace

SynthVariation SynthVariation::none() {
  SynthVariation v;
  v.length_jitter = 0.0;
  v.time_warp = 0.0;
  v.offset_deg = 0.0;
  v.root_offset_cm = 0.0;
  v.amplitude_jitter = 0.0;
  v.gamma_max = 1.0;
  v.noise_min_deg = 0.0;
  v.noise_max_deg = 0.0;
  v.drift_deg = 0.0;
  return v;
}

void validate_synth_options(const SynthOptions& o) {
  if (o.movements < 1 || o.movements > kMaxSyntheticMovements) {
    throw_invalid_field("movements", "movements must be 1.." +
                                         std::to_string(kMaxSyntheticMovements) + ", got " +
                                         std::to_string(o.movements));
  }
  if (o.takes < 1 || o.takes > kMaxSyntheticTakes) {
    throw_invalid_field("takes", "takes must be 1.." + std::to_string(kMaxSyntheticTakes) +
                                     ", got " + std::to_string(o.takes));
  }
  if (o.frames < 10 || o.frames > 100000) {
    throw_invalid_field("frames", "frames must be 10..100000, got " + std::to_string(o.frames));
  }
  if (!(o.fps > 0.0 && o.fps <= 1000.0))
    throw_invalid_field("fps", "fps must be in (0, 1000], got " + std::to_string(o.fps));
  const SynthVariation& v = o.variation;
  check_range(v.length_jitter, 0.0, 0.5, "length jitter");
  check_range(v.time_warp, 0.0, 2.0, "time warp scale");  // sum of bounds 0.35 x 2 < 1 keeps c' > 0
  check_range(v.offset_deg, 0.0, 45.0, "joint offset range (degrees)");
  check_range(v.root_offset_cm, 0.0, 1000.0, "root offset range (cm)");
  check_range(v.amplitude_jitter, 0.0, 0.5, "amplitude jitter");
  check_range(v.gamma_max, 1.0, 4.0, "largest gamma");
  check_range(v.noise_min_deg, 0.0, 10.0, "smallest noise (degrees)");
  check_range(v.noise_max_deg, v.noise_min_deg, 10.0, "largest noise (degrees)");
  check_range(v.drift_deg, 0.0, 45.0, "drift (degrees)");
}

std::string SynthTake::file_stem() const {
  return movement_name + "_" + (take < 10 ? "0" : "") + std::to_string(take);
}

SynthTake generate_synthetic_take(const SynthOptions& options, int movement, int take) {
  validate_synth_options(options);
  if (movement < 0 || movement >= options.movements)
    throw_invalid_argument("movement index out of range");
  if (take < 1 || take > options.takes) throw_invalid_argument("take number out of range");
  return make_take(options, movement, take, curve_stats(movement));
}

std::vector<SynthTake> generate_synthetic_takes(const SynthOptions& options) {
  validate_synth_options(options);
  std::vector<SynthTake> takes;
  takes.reserve(static_cast<std::size_t>(options.movements) *
                static_cast<std::size_t>(options.takes));
  for (int m = 0; m < options.movements; ++m) {
    const CurveStats stats = curve_stats(m);
    for (int t = 1; t <= options.takes; ++t) takes.push_back(make_take(options, m, t, stats));
  }
  return takes;
}

// SynthTakeGenerator: the statistics of every movement once, then takes
// made exactly as generate_synthetic_take makes them.
struct SynthTakeGenerator::Impl {
  SynthOptions options;
  std::vector<CurveStats> stats;  // per movement
};

SynthTakeGenerator::SynthTakeGenerator(const SynthOptions& options) {
  validate_synth_options(options);
  auto impl = std::make_shared<Impl>();
  impl->options = options;
  impl->stats.resize(static_cast<std::size_t>(options.movements));
  for (int m = 0; m < options.movements; ++m) impl->stats[m] = curve_stats(m);
  impl_ = std::move(impl);
}

const SynthOptions& SynthTakeGenerator::options() const { return impl_->options; }

SynthTake SynthTakeGenerator::take(int movement, int take) const {
  if (movement < 0 || movement >= impl_->options.movements)
    throw_invalid_argument("movement index out of range");
  if (take < 1) throw_invalid_argument("take number out of range");
  return make_take(impl_->options, movement, take, impl_->stats[movement]);
}

}  // namespace motionsim

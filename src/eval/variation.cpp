// Measuring how the takes of a movement vary (definitions in
// include/motionsim/eval/variation.h).
#include "motionsim/eval/variation.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>

#include "motionsim/core/error.h"
#include "motionsim/correlation/correlation.h"
#include "motionsim/io/load.h"
#include "motionsim/rotation/euler.h"

namespace motionsim {
namespace {

constexpr int kTakes = 3;
constexpr int kPairsPerMovement = 6;
constexpr std::array<std::pair<int, int>, kPairsPerMovement> kPairs = {
    {{0, 1}, {0, 2}, {1, 0}, {1, 2}, {2, 0}, {2, 1}}};
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Quadratic Savitzky-Golay over 2m + 1 = 11 frames: w_k = (267 - 15 k^2) / 1287.
constexpr int kSgHalf = 5;
constexpr double kSgDenominator = 1287.0;
constexpr double kSgCentreWeight = 267.0 / kSgDenominator;
constexpr double kNormalMadScale = 0.6744897501960817;  // median |N(0, 1)|

double mean_of(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / x.size();
}

double sd_of(const std::vector<double>& x) {
  const double m = mean_of(x);
  double s = 0.0;
  for (const double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / x.size());
}

double range_of(const std::vector<double>& x) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  return *hi - *lo;
}

double median_of(std::vector<double> x) {
  if (x.empty()) return kNaN;
  const std::size_t mid = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + mid, x.end());
  const double upper = x[mid];
  if (x.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(x.begin(), x.begin() + mid));
}

double rms_of(const std::vector<double>& x) {
  if (x.empty()) return kNaN;
  double s = 0.0;
  for (const double v : x) s += v * v;
  return std::sqrt(s / x.size());
}

std::vector<double> channel(const Motion& motion, int joint, int axis) {
  std::vector<double> out(static_cast<std::size_t>(motion.frame_count()));
  for (int f = 0; f < motion.frame_count(); ++f) out[f] = motion.euler(f, joint).xyz_deg[axis];
  return out;
}

double gamma_cost(const std::vector<double>& na, const std::vector<double>& nt, double log_gamma) {
  const double gamma = std::exp(log_gamma);
  double cost = 0.0;
  for (std::size_t i = 0; i < na.size(); ++i) {
    const double d = nt[i] - std::pow(na[i], gamma);
    cost += d * d;
  }
  return cost;
}

std::vector<double> normalised(const std::vector<double>& x) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double low = *lo, span = *hi - *lo;
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = span > 0 ? (x[i] - low) / span : 0.0;
  return out;
}

// Frame of a take at canonical time u: c^-1(u) by linear interpolation.
double frame_at(const std::vector<double>& canonical, double u) {
  const auto upper = std::lower_bound(canonical.begin(), canonical.end(), u);
  if (upper == canonical.begin()) return 0.0;
  if (upper == canonical.end()) return static_cast<double>(canonical.size() - 1);
  const auto hi = static_cast<std::size_t>(upper - canonical.begin());
  const double t = (u - canonical[hi - 1]) / (canonical[hi] - canonical[hi - 1]);
  return static_cast<double>(hi - 1) + t;
}

// The take's ground-truth canonical times from `<stem>.warp.json`, when that
// file exists and holds one strictly increasing value per frame.
std::optional<std::vector<double>> read_ground_truth(const std::string& take_path,
                                                     int frame_count) {
  std::filesystem::path path(take_path);
  path.replace_extension(".warp.json");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream in(path);
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
  if (json.is_discarded() || !json.contains("canonical_time") ||
      !json["canonical_time"].is_array()) {
    throw_corrupt_input(path.string(), 0,
                        "not a motionsim ground-truth file (no canonical_time array)");
  }
  std::vector<double> times;
  for (const auto& value : json["canonical_time"]) {
    if (!value.is_number())
      throw_corrupt_input(path.string(), 0, "canonical_time holds a non-number");
    times.push_back(value.get<double>());
  }
  if (static_cast<int>(times.size()) != frame_count) {
    throw_incompatible(path.string() + ": canonical_time has " + std::to_string(times.size()) +
                       " values but the take has " + std::to_string(frame_count) + " frames");
  }
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1]))
      throw_corrupt_input(path.string(), 0, "canonical_time is not strictly increasing");
  }
  return times;
}

// What one aligned pair contributes, per selected joint and axis.
struct PairMeasure {
  std::vector<std::array<double, 3>> offset;     // per joint
  std::vector<std::array<double, 3>> amplitude;  // NaN where the series does not qualify
  std::vector<std::array<double, 3>> log_gamma;
  std::vector<std::array<double, 3>> residual;
  double path_rms = 0.0, path_max = 0.0;
  double recovery = kNaN;
};

PairMeasure measure_pair(const Motion& input, const Motion& target, const JointPairing& joints,
                         const VariationOptions& options, const std::vector<double>* truth_input,
                         const std::vector<double>* truth_target) {
  const DtwResult warp = dynamic_time_warp(input, target, joints, options.dtw);
  const Motion aligned = apply_time_warp(input, warp, target.fps());
  PairMeasure out;
  const int n_in = input.frame_count(), n_t = target.frame_count();
  std::vector<double> deviation;
  for (int j = 0; j < n_t; ++j) {
    const double diagonal = n_t > 1 ? j * static_cast<double>(n_in - 1) / (n_t - 1) : 0.0;
    deviation.push_back((warp.input_frame_of_target[j] - diagonal) / std::max(1, n_in - 1));
  }
  out.path_rms = rms_of(deviation);
  for (const double d : deviation) out.path_max = std::max(out.path_max, std::abs(d));
  if (truth_input != nullptr && truth_target != nullptr) {
    int close = 0;
    for (int j = 0; j < n_t; ++j) {
      const double truth = frame_at(*truth_input, (*truth_target)[j]);
      if (std::abs(warp.input_frame_of_target[j] - truth) <= options.recovery_tolerance_frames)
        ++close;
    }
    out.recovery = static_cast<double>(close) / n_t;
  }
  for (int k = 0; k < joints.size(); ++k) {
    std::array<double, 3> offset{}, amplitude{}, log_gamma{}, residual{};
    for (int axis = 0; axis < 3; ++axis) {
      const std::vector<double> a = channel(aligned, joints.a[k], axis);
      const std::vector<double> t = channel(target, joints.b[k], axis);
      offset[axis] = mean_of(a) - mean_of(t);
      residual[axis] = 0.0;
      if (range_of(a) >= kFlatSeriesRange && range_of(t) >= kFlatSeriesRange) {
        const double r = pearson(a, t);
        residual[axis] = sd_of(t) * std::sqrt(std::max(0.0, 1.0 - r * r));
      }
      amplitude[axis] = log_gamma[axis] = kNaN;
      if (range_of(a) >= options.min_range_deg && range_of(t) >= options.min_range_deg) {
        amplitude[axis] = std::log(sd_of(a) / sd_of(t));
        log_gamma[axis] = std::log(fit_gamma(a, t));
      }
    }
    out.offset.push_back(offset);
    out.amplitude.push_back(amplitude);
    out.log_gamma.push_back(log_gamma);
    out.residual.push_back(residual);
  }
  return out;
}

}  // namespace

double smoothing_residual_noise(const std::vector<double>& series) {
  const int n = static_cast<int>(series.size());
  if (n < 2 * kSgHalf + 1) return 0.0;
  std::vector<double> residual;
  residual.reserve(static_cast<std::size_t>(n - 2 * kSgHalf));
  for (int i = kSgHalf; i < n - kSgHalf; ++i) {
    double smooth = 0.0;
    for (int k = -kSgHalf; k <= kSgHalf; ++k) smooth += (267.0 - 15.0 * k * k) * series[i + k];
    residual.push_back(std::abs(series[i] - smooth / kSgDenominator));
  }
  return median_of(std::move(residual)) / (kNormalMadScale * std::sqrt(1.0 - kSgCentreWeight));
}

double fit_gamma(const std::vector<double>& a, const std::vector<double>& t) {
  const std::vector<double> na = normalised(a), nt = normalised(t);
  // Golden-section search on ln gamma.
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = -1.5, hi = 1.5;
  double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
  double f1 = gamma_cost(na, nt, x1), f2 = gamma_cost(na, nt, x2);
  for (int iteration = 0; iteration < 60; ++iteration) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - ratio * (hi - lo);
      f1 = gamma_cost(na, nt, x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + ratio * (hi - lo);
      f2 = gamma_cost(na, nt, x2);
    }
  }
  return std::exp(0.5 * (lo + hi));
}

VariationReport measure_variation(const TakeGrouping& grouping, const VariationOptions& options) {
  VariationReport report;
  report.warnings = warning_lines(grouping.warnings);
  const int movement_count = static_cast<int>(grouping.movements.size());
  if (movement_count < 1)
    throw_incompatible("measuring variation needs at least one movement of three takes");
  const int take_count = movement_count * kTakes;
  report.take_count = take_count;

  // Loading one after the other on this thread (the FBX loader forks, io/fbx.h).
  std::vector<std::unique_ptr<Motion>> takes(static_cast<std::size_t>(take_count));
  std::vector<std::optional<std::vector<double>>> truth(static_cast<std::size_t>(take_count));
  for (int t = 0; t < take_count; ++t) {
    const std::string& path = grouping.movements[t / kTakes].takes[t % kTakes];
    takes[t] = std::make_unique<Motion>(load_motion(path));
    if (!takes[t]->has_euler())
      throw_incompatible(path + ": the take has no Euler channels to measure");
    select_joints(takes[t]->skeleton(), options.joints, options.joint_overrides, path);
    truth[t] = read_ground_truth(path, takes[t]->frame_count());
  }
  const JointPairing first = pair_joints(takes[0]->skeleton(), takes[0]->skeleton(), options.joints,
                                         options.joint_overrides);
  const int joint_count = first.size();

  // Aligned pairs, in parallel.
  std::vector<PairMeasure> pairs(static_cast<std::size_t>(movement_count * kPairsPerMovement));
  tbb::parallel_for(0, static_cast<int>(pairs.size()), [&](int index) {
    const int m = index / kPairsPerMovement;
    const auto [i, j] = kPairs[index % kPairsPerMovement];
    const Motion& input = *takes[m * kTakes + i];
    const Motion& target = *takes[m * kTakes + j];
    const JointPairing joints =
        pair_joints(input.skeleton(), target.skeleton(), options.joints, options.joint_overrides);
    const auto& ti = truth[m * kTakes + i];
    const auto& tj = truth[m * kTakes + j];
    pairs[index] =
        measure_pair(input, target, joints, options, ti ? &*ti : nullptr, tj ? &*tj : nullptr);
  });

  // Per take: ranges, locks, noise, variance shares.
  std::vector<std::vector<std::array<double, 3>>> ranges(take_count), noise(take_count);
  std::vector<std::vector<double>> variance(take_count);
  for (int t = 0; t < take_count; ++t) {
    const JointSubset subset =
        select_joints(takes[t]->skeleton(), options.joints, options.joint_overrides);
    for (int k = 0; k < joint_count; ++k) {
      std::array<double, 3> r{}, s{};
      double v = 0.0;
      for (int axis = 0; axis < 3; ++axis) {
        const std::vector<double> x = channel(*takes[t], subset.index[k], axis);
        r[axis] = range_of(x);
        s[axis] = smoothing_residual_noise(x);
        v += sd_of(x) * sd_of(x);
      }
      ranges[t].push_back(r);
      noise[t].push_back(s);
      variance[t].push_back(v);
    }
  }

  std::vector<double> all_offset, all_amplitude, all_gamma, all_noise, all_residual;
  for (int k = 0; k < joint_count; ++k) {
    JointVariation joint;
    joint.name = first.names[k];
    joint.rig_joint = takes[0]->skeleton().names()[first.a[k]];
    joint.euler_order =
        std::string(euler_order_name(takes[0]->skeleton().euler_orders()[first.a[k]]));
    for (int axis = 0; axis < 3; ++axis) {
      AxisVariation& out = joint.axes[axis];
      std::vector<double> range, take_noise, offset, amplitude, gamma, residual;
      for (int t = 0; t < take_count; ++t) {
        range.push_back(ranges[t][k][axis]);
        if (ranges[t][k][axis] < kFlatSeriesRange) {
          ++out.locked_takes;
        } else {
          take_noise.push_back(noise[t][k][axis]);
        }
      }
      for (const PairMeasure& p : pairs) {
        offset.push_back(p.offset[k][axis]);
        residual.push_back(p.residual[k][axis]);
        if (!std::isnan(p.amplitude[k][axis])) amplitude.push_back(p.amplitude[k][axis]);
        if (!std::isnan(p.log_gamma[k][axis])) gamma.push_back(p.log_gamma[k][axis]);
      }
      out.range_deg = median_of(range);
      out.noise_deg = take_noise.empty() ? 0.0 : median_of(take_noise);
      out.offset_rms_deg = rms_of(offset);
      out.amplitude_log_rms = rms_of(amplitude);
      out.gamma_log_rms = rms_of(gamma);
      out.residual_rms_deg = rms_of(residual);
      if (out.locked_takes < take_count) {
        all_offset.insert(all_offset.end(), offset.begin(), offset.end());
        all_residual.insert(all_residual.end(), residual.begin(), residual.end());
        all_noise.insert(all_noise.end(), take_noise.begin(), take_noise.end());
      }
      all_amplitude.insert(all_amplitude.end(), amplitude.begin(), amplitude.end());
      all_gamma.insert(all_gamma.end(), gamma.begin(), gamma.end());
    }
    for (int t = 0; t < take_count; ++t) {
      const double total = std::accumulate(variance[t].begin(), variance[t].end(), 0.0);
      if (total > 0) joint.variance_share += variance[t][k] / total / take_count;
    }
    report.joints.push_back(joint);
  }
  report.offset_rms_deg = rms_of(all_offset);
  report.amplitude_log_rms = rms_of(all_amplitude);
  report.gamma_log_rms = rms_of(all_gamma);
  report.residual_rms_deg = rms_of(all_residual);
  report.noise_deg = median_of(all_noise);

  // Timing per movement.
  std::vector<double> log_lengths, ratios, path_rms, recoveries;
  bool all_truth = true;
  for (int m = 0; m < movement_count; ++m) {
    MovementTiming timing;
    timing.name = grouping.movements[m].name;
    double mean_log = 0.0;
    for (int t = 0; t < kTakes; ++t) {
      timing.frames[t] = takes[m * kTakes + t]->frame_count();
      mean_log += std::log(static_cast<double>(timing.frames[t])) / kTakes;
    }
    for (int t = 0; t < kTakes; ++t)
      log_lengths.push_back(std::log(static_cast<double>(timing.frames[t])) - mean_log);
    timing.length_ratio =
        static_cast<double>(*std::max_element(timing.frames.begin(), timing.frames.end())) /
        *std::min_element(timing.frames.begin(), timing.frames.end());
    std::vector<double> movement_residual;
    for (int p = 0; p < kPairsPerMovement; ++p) {
      for (const auto& joint : pairs[m * kPairsPerMovement + p].residual) {
        for (const double r : joint) {
          if (r > 0.0) movement_residual.push_back(r);
        }
      }
    }
    timing.residual_rms_deg = movement_residual.empty() ? 0.0 : rms_of(movement_residual);
    double recovery = 0.0;
    bool has_truth = true;
    for (int p = 0; p < kPairsPerMovement; ++p) {
      const PairMeasure& pair = pairs[m * kPairsPerMovement + p];
      timing.path_rms_deviation += pair.path_rms / kPairsPerMovement;
      timing.path_max_deviation = std::max(timing.path_max_deviation, pair.path_max);
      if (std::isnan(pair.recovery)) has_truth = false;
      recovery += pair.recovery / kPairsPerMovement;
    }
    if (has_truth) {
      timing.warp_recovery = recovery;
      recoveries.push_back(recovery);
    }
    all_truth = all_truth && has_truth;
    ratios.push_back(timing.length_ratio);
    path_rms.push_back(timing.path_rms_deviation);
    report.movements.push_back(timing);
  }
  report.length_log_sd = rms_of(log_lengths) *
                         std::sqrt(static_cast<double>(log_lengths.size()) /
                                   std::max<std::size_t>(1, log_lengths.size() - movement_count));
  report.length_ratio_median = median_of(ratios);
  report.path_rms_deviation = median_of(path_rms);
  if (all_truth) report.warp_recovery = mean_of(recoveries);
  return report;
}

}  // namespace motionsim

#pragma once
// How the takes of one movement differ: the measurements behind the
// synthetic generator's defaults (docs/synth.md), computed on any takes
// grouped three per movement as `motionsim evaluate` groups them.
//
// For each movement every take i is DTW-aligned onto every other take j
// (eq. 6-7, angular cost, as in the evaluation), giving six aligned pairs
// (a = take i warped onto take j, t = take j). On the authored Euler channels
// of the selected joints (degrees):
//
//  - offset:    mean(a) - mean(t) per series; reported as the RMS over pairs;
//  - amplitude: ln(sd(a) / sd(t)); RMS over pairs;
//  - gamma:     both series normalised to [0, 1] by their own minimum and
//               maximum, gamma = argmin sum (n_t - n_a^gamma)^2 (golden
//               section on ln gamma in [-1.5, 1.5]); RMS of ln gamma;
//    amplitude and gamma only on series whose range is at least
//    min_range_deg in both clips (smaller ones are dominated by noise);
//  - residual:  what the three transforms above cannot explain: the RMS
//               residual of the least-squares line t ~ alpha + beta a,
//               sd(t) sqrt(1 - r^2) with r the Pearson correlation of a and
//               t (0 when either is flat); reported as the RMS over pairs;
//  - noise:     per take and series, the residual of a centred quadratic
//               Savitzky-Golay smoother over 11 frames, r = x - S x; for
//               white noise of deviation s, r is normal with deviation
//               s sqrt(1 - w0), w0 = 267/1287 (the centre weight), so
//               noise = median|r| / (0.67449 sqrt(1 - w0)); a smooth curve
//               of degree <= 3 leaves r = 0. Median over takes;
//  - locked:    takes in which the series' range is below kFlatSeriesRange
//               (1e-5, the paper's low-amplitude rule);
//  - variance share: per take, the joint's summed channel variances over
//               all the joints' sum; mean over takes.
//
// Per movement, timing: frame counts, the length ratio (longest / shortest
// take) and the DTW path's deviation from the diagonal: for target frame j,
// d_j = input_frame(j) - j (n_in - 1) / (n_t - 1), as a fraction of
// n_in - 1, RMS over j (mean over the six pairs) and largest |d_j|. When every
// take has a ground-truth file `<stem>.warp.json` beside it (as `motionsim
// synth` writes), also the DTW recovery: the share of target frames whose
// DTW input frame lies within 3 frames of the truth c_i^-1(c_j(frame)),
// averaged over the six pairs.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "motionsim/eval/takes.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim {

struct VariationOptions {
  JointSelection joints;
  JointMapOverrides joint_overrides;
  DtwOptions dtw;
  double min_range_deg = 5.0;  // amplitude and gamma only on series moving this much
  double recovery_tolerance_frames = 3.0;
};

// One Euler channel (x, y or z) of one joint, pooled over all movements.
struct AxisVariation {
  double range_deg = 0.0;          // median over takes of max - min
  int locked_takes = 0;            // takes with range < kFlatSeriesRange
  double offset_rms_deg = 0.0;     // RMS over aligned pairs of mean(a) - mean(t)
  double amplitude_log_rms = 0.0;  // RMS of ln(sd(a) / sd(t)); NaN when no series qualifies
  double gamma_log_rms = 0.0;      // RMS of ln gamma; NaN when no series qualifies
  double residual_rms_deg = 0.0;   // RMS over aligned pairs of the linear-fit residual
  double noise_deg = 0.0;          // median over takes; 0 for locked series
};

struct JointVariation {
  std::string name;                   // the selection's display name (e.g. "relbow")
  std::string rig_joint;              // the joint in the first take's rig
  std::string euler_order;            // of the first take, e.g. "ZXY"
  std::array<AxisVariation, 3> axes;  // x, y, z
  double variance_share = 0.0;
};

struct MovementTiming {
  std::string name;
  std::array<int, 3> frames{};
  double length_ratio = 1.0;        // longest / shortest take
  double path_rms_deviation = 0.0;  // mean over the six pairs, fraction of the input length
  double path_max_deviation = 0.0;  // largest over the six pairs
  double residual_rms_deg = 0.0;    // RMS of the linear-fit residual over pairs and moving series
  std::optional<double> warp_recovery;  // share of frames within the tolerance, mean over pairs
};

struct VariationReport {
  int take_count = 0;
  std::vector<JointVariation> joints;
  std::vector<MovementTiming> movements;
  // Pooled summaries (over every movement, pair and non-locked series).
  double offset_rms_deg = 0.0;
  double amplitude_log_rms = 0.0;
  double gamma_log_rms = 0.0;
  double residual_rms_deg = 0.0;
  double noise_deg = 0.0;      // median over takes and non-locked series
  double length_log_sd = 0.0;  // SD of ln(frames / movement mean frames)
  double length_ratio_median = 1.0;
  double path_rms_deviation = 0.0;      // median over movements
  std::optional<double> warp_recovery;  // mean over movements, when every take has ground truth
  std::vector<std::string> warnings;
};

// Loads the takes (one after the other on the calling thread), aligns and
// measures them. Throws Error(kIncompatible) without a usable movement, and
// whatever loading throws.
VariationReport measure_variation(const TakeGrouping& grouping,
                                  const VariationOptions& options = {});

// The noise estimate above for one series (degrees); 0 for fewer than 11 samples.
double smoothing_residual_noise(const std::vector<double>& series);
// The gamma fit above for one pair of series, normalised by their own ranges.
double fit_gamma(const std::vector<double>& a, const std::vector<double>& t);

}  // namespace motionsim

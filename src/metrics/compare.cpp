#include "motionsim/metrics/compare.h"

#include <algorithm>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

std::string valid_metric_names() {
  std::string out;
  for (const Metric& metric : Metric::all()) {
    if (!out.empty()) out += ", ";
    out += metric.name();
  }
  return out;
}

// A resampled or warped copy of `a` with b's frame count, or nothing when a
// is used as it is.
std::optional<Motion> bring_to_length(const Motion& a, const Motion& b, const JointPairing& joints,
                                      const CompareOptions& options, const std::string& source_a,
                                      const std::string& source_b) {
  if (options.warp == WarpMode::kDtw) {
    // DTW is applied whatever the lengths: it also fixes timing differences
    // between clips of equal length.
    const DtwResult warp = dynamic_time_warp(a, b, joints, options.dtw);
    return apply_time_warp(a, warp, b.fps());
  }
  if (a.frame_count() == b.frame_count()) return std::nullopt;
  if (options.warp == WarpMode::kNone) {
    throw_incompatible("the clips have different lengths (" + source_a + ": " +
                       std::to_string(a.frame_count()) + " frames, " + source_b + ": " +
                       std::to_string(b.frame_count()) + " frames); warp them with utw or dtw");
  }
  return resample_uniform(a, b.frame_count(), options.utw);
}

}  // namespace

std::string_view warp_mode_name(WarpMode mode) {
  switch (mode) {
    case WarpMode::kUtw:
      return "utw";
    case WarpMode::kNone:
      return "none";
    case WarpMode::kDtw:
      return "dtw";
  }
  return "unknown";
}

std::optional<WarpMode> parse_warp_mode(std::string_view name) {
  for (WarpMode mode : {WarpMode::kUtw, WarpMode::kNone, WarpMode::kDtw}) {
    if (name == warp_mode_name(mode)) return mode;
  }
  return std::nullopt;
}

std::vector<Metric> parse_metrics(std::span<const std::string> names) {
  std::vector<Metric> out;
  for (const std::string& name : names) {
    const std::optional<Metric> metric = Metric::parse(name);
    if (!metric) {
      throw Error(ErrorKind::kInvalidArgument,
                  "unknown metric '" + name + "'; valid metrics: " + valid_metric_names(), {}, 0,
                  "metrics");
    }
    out.push_back(*metric);
  }
  return out;
}

std::vector<Metric> select_metrics(std::span<const std::string> names) {
  if (names.empty()) return {Metric::all().begin(), Metric::all().end()};
  const std::vector<Metric> wanted = parse_metrics(names);
  std::vector<Metric> out;
  for (const Metric& metric : Metric::all()) {
    if (std::find(wanted.begin(), wanted.end(), metric) != wanted.end()) out.push_back(metric);
  }
  return out;
}

CompareResult compare_motions(const Motion& a, const Motion& b, const CompareOptions& options,
                              const std::string& source_a, const std::string& source_b) {
  CompareResult result;
  result.metrics = options.metrics.empty()
                       ? std::vector<Metric>(Metric::all().begin(), Metric::all().end())
                       : options.metrics;
  result.joints = pair_joints(a.skeleton(), b.skeleton(), options.joints, options.joint_map_a,
                              options.joint_map_b, source_a, source_b);
  const std::optional<Motion> a_warped =
      bring_to_length(a, b, result.joints, options, source_a, source_b);
  PairScorer scorer(a_warped ? *a_warped : a, b, result.joints);
  result.frames = scorer.frame_count();
  result.scores.reserve(result.metrics.size());
  for (const Metric& metric : result.metrics) result.scores.push_back(scorer.score(metric));
  return result;
}

}  // namespace motionsim

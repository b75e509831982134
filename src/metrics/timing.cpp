#include "motionsim/metrics/timing.h"

#include <algorithm>
#include <array>
#include <chrono>

#include "motionsim/core/error.h"
#include "motionsim/metrics/pair_scorer.h"

namespace motionsim {
namespace {

// Keeps the compiler from discarding a score it can see is unused.
volatile double g_sink = 0.0;

double time_once_us(const Motion& a, const Motion& b, const JointPairing& joints,
                    const Metric& metric) {
  const auto start = std::chrono::steady_clock::now();
  PairScorer scorer(a, b, joints);
  g_sink = scorer.score(metric).score;
  const auto stop = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::micro>(stop - start).count();
}

}  // namespace

std::vector<MetricTiming> time_metrics(const Motion& a, const Motion& b, const JointPairing& joints,
                                       std::span<const Metric> metrics, int repeat) {
  if (!(repeat >= 1))
    throw_invalid_argument("the repeat count must be at least 1, got " + std::to_string(repeat));
  // Checks the pair once, before any timing.
  const PairScorer check(a, b, joints);
  const double frames = check.frame_count();
  std::vector<MetricTiming> out;
  out.reserve(metrics.size());
  for (const Metric& metric : metrics) {
    time_once_us(a, b, joints, metric);  // warm-up: caches, page faults, lazy statics
    double sum = 0.0;
    double best = 0.0;
    for (int r = 0; r < repeat; ++r) {
      const double us = time_once_us(a, b, joints, metric);
      sum += us;
      best = r == 0 ? us : std::min(best, us);
    }
    out.push_back(MetricTiming{metric, sum / repeat / frames, best / frames});
  }
  return out;
}

double paper_us_per_frame(const Metric& metric) {
  if (metric.is_distance()) {
    // Table 3: angular, positional, positional velocity, point cloud.
    constexpr std::array<double, 4> kTable3 = {114, 1016, 1017, 1769};
    return kTable3[static_cast<std::size_t>(metric.distance_kind())];
  }
  // Table 2: rows euler, quaternion, matrix, displacement, logmap; columns
  // Pearson, Spearman, Kendall.
  constexpr std::array<std::array<double, 3>, 5> kTable2 = {{
      {36, 50, 39},
      {84, 93, 96},
      {50, 86, 69},
      {720, 740, 716},
      {1463, 1559, 1490},
  }};
  return kTable2[static_cast<std::size_t>(metric.parameterisation())]
                [static_cast<std::size_t>(metric.method())];
}

}  // namespace motionsim

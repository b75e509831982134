#pragma once
// Timing the 19 metrics the way the paper's Tables 2 and 3 do: average time
// to evaluate one frame of a pair, single-threaded, from the raw clips.

#include <optional>
#include <span>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim {

struct MetricTiming {
  Metric metric;
  double mean_us_per_frame = 0.0;  // mean over the repetitions
  double min_us_per_frame = 0.0;   // fastest repetition (least disturbed by other load)
};

// Times each of `metrics` on the equal-length pair (a, b): every repetition
// builds a fresh PairScorer and scores that one metric, so the cost of the
// parameterisation / forward kinematics is included, as in the paper. One
// untimed warm-up run per metric precedes `repeat` timed ones. Runs on the
// calling thread. Throws Error(kInvalidArgument) for repeat < 1 and what PairScorer
// throws for an incompatible pair.
std::vector<MetricTiming> time_metrics(const Motion& a, const Motion& b, const JointPairing& joints,
                                       std::span<const Metric> metrics, int repeat);

// The paper's measurement for `metric` (Tables 2 and 3, microseconds per
// frame on an Intel i7 at about 3.85 GHz).
double paper_us_per_frame(const Metric& metric);

}  // namespace motionsim

#pragma once
// The 19 similarity metrics of the paper and their names.
//
// Names: "<method>-<parameterisation>" for the 15 correlation metrics
// (pearson-euler ... kendall-logmap) and "angular", "position", "velocity",
// "pointcloud" for the distance metrics.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "motionsim/correlation/correlation.h"
#include "motionsim/rotation/parameterisation.h"

namespace motionsim {

enum class DistanceKind : unsigned char { kAngular, kPosition, kVelocity, kPointCloud };

class Metric {
 public:
  static Metric correlation(CorrelationMethod method, Parameterisation p) {
    return Metric(false, method, p, {});
  }
  static Metric distance(DistanceKind kind) { return Metric(true, {}, {}, kind); }
  static std::optional<Metric> parse(std::string_view name);
  // All 19 in the paper's Table 1 order: parameterisations outer, methods
  // inner (pearson, spearman, kendall), then the four distances.
  static std::span<const Metric> all();

  bool is_correlation() const { return !is_distance_; }
  bool is_distance() const { return is_distance_; }
  CorrelationMethod method() const { return method_; }
  Parameterisation parameterisation() const { return param_; }
  DistanceKind distance_kind() const { return distance_; }
  // Higher is more similar for correlations, lower for distances.
  bool higher_is_more_similar() const { return !is_distance_; }
  std::string name() const;

  friend bool operator==(const Metric&, const Metric&) = default;

 private:
  Metric(bool is_distance, CorrelationMethod method, Parameterisation p, DistanceKind kind)
      : is_distance_(is_distance), method_(method), param_(p), distance_(kind) {}
  bool is_distance_;
  CorrelationMethod method_;
  Parameterisation param_;
  DistanceKind distance_;
};

}  // namespace motionsim

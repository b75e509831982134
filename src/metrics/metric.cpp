#include "motionsim/metrics/metric.h"

#include <array>
#include <vector>

namespace motionsim {
namespace {

// Names are spelled here rather than built from correlation_method_name and
// parameterisation_name so that naming a metric needs nothing else linked;
// the metrics tests check that both spellings agree.
constexpr std::array<std::string_view, 3> kMethodNames = {"pearson", "spearman", "kendall"};
constexpr std::array<std::string_view, 5> kParamNames = {"euler", "quaternion", "matrix",
                                                         "displacement", "logmap"};
constexpr std::array<std::string_view, 4> kDistanceNames = {"angular", "position", "velocity",
                                                            "pointcloud"};

std::vector<Metric> make_all() {
  std::vector<Metric> out;
  out.reserve(19);
  for (Parameterisation p : kAllParameterisations) {
    for (CorrelationMethod m : kAllCorrelationMethods) out.push_back(Metric::correlation(m, p));
  }
  for (DistanceKind kind : {DistanceKind::kAngular, DistanceKind::kPosition,
                            DistanceKind::kVelocity, DistanceKind::kPointCloud}) {
    out.push_back(Metric::distance(kind));
  }
  return out;
}

}  // namespace

std::span<const Metric> Metric::all() {
  static const std::vector<Metric> kAll = make_all();
  return kAll;
}

std::string Metric::name() const {
  if (is_distance_) return std::string(kDistanceNames[static_cast<std::size_t>(distance_)]);
  std::string out(kMethodNames[static_cast<std::size_t>(method_)]);
  out += '-';
  out += kParamNames[static_cast<std::size_t>(param_)];
  return out;
}

std::optional<Metric> Metric::parse(std::string_view name) {
  for (const Metric& metric : all()) {
    if (metric.name() == name) return metric;
  }
  return std::nullopt;
}

}  // namespace motionsim

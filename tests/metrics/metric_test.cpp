#include "motionsim/metrics/metric.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace motionsim {
namespace {

TEST(Metric, NineteenInTableOneOrder) {
  const auto all = Metric::all();
  ASSERT_EQ(all.size(), 19u);
  // Table 1 of the paper: parameterisations outer, methods inner, then the
  // four distances.
  const char* expected[] = {"pearson-euler",
                            "spearman-euler",
                            "kendall-euler",
                            "pearson-quaternion",
                            "spearman-quaternion",
                            "kendall-quaternion",
                            "pearson-matrix",
                            "spearman-matrix",
                            "kendall-matrix",
                            "pearson-displacement",
                            "spearman-displacement",
                            "kendall-displacement",
                            "pearson-logmap",
                            "spearman-logmap",
                            "kendall-logmap",
                            "angular",
                            "position",
                            "velocity",
                            "pointcloud"};
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].name(), expected[i]) << i;
  for (std::size_t i = 0; i < 15; ++i) EXPECT_TRUE(all[i].is_correlation()) << i;
  for (std::size_t i = 15; i < 19; ++i) EXPECT_TRUE(all[i].is_distance()) << i;
}

TEST(Metric, ParseOfNameRoundTrips) {
  std::set<std::string> names;
  for (const Metric& metric : Metric::all()) {
    const auto parsed = Metric::parse(metric.name());
    ASSERT_TRUE(parsed.has_value()) << metric.name();
    EXPECT_EQ(*parsed, metric) << metric.name();
    names.insert(metric.name());
  }
  EXPECT_EQ(names.size(), 19u);  // all distinct
}

TEST(Metric, UnknownNamesDoNotParse) {
  EXPECT_FALSE(Metric::parse("").has_value());
  EXPECT_FALSE(Metric::parse("pearson").has_value());
  EXPECT_FALSE(Metric::parse("Pearson-Euler").has_value());
  EXPECT_FALSE(Metric::parse("point-cloud").has_value());
}

TEST(Metric, FieldsAndDirection) {
  const Metric kendall =
      Metric::correlation(CorrelationMethod::kKendall, Parameterisation::kDisplacement);
  EXPECT_EQ(kendall.method(), CorrelationMethod::kKendall);
  EXPECT_EQ(kendall.parameterisation(), Parameterisation::kDisplacement);
  EXPECT_TRUE(kendall.higher_is_more_similar());
  const Metric cloud = Metric::distance(DistanceKind::kPointCloud);
  EXPECT_EQ(cloud.distance_kind(), DistanceKind::kPointCloud);
  EXPECT_FALSE(cloud.higher_is_more_similar());
  EXPECT_NE(kendall, cloud);
}

TEST(Metric, NamesAgreeWithTheModuleNames) {
  // metric.cpp spells the names itself; they must match the correlation and
  // rotation modules' own names.
  for (const Metric& metric : Metric::all()) {
    if (!metric.is_correlation()) continue;
    EXPECT_EQ(metric.name(), std::string(correlation_method_name(metric.method())) + "-" +
                                 std::string(parameterisation_name(metric.parameterisation())));
  }
}

}  // namespace
}  // namespace motionsim

// Uses the installed package: parses a metric name and an Euler order.
#include <motionsim/metrics/metric.h>
#include <motionsim/rotation/euler.h>

#include <cstdio>

int main() {
  const auto metric = motionsim::Metric::parse("kendall-displacement");
  const auto order = motionsim::parse_euler_order("ZXY");
  if (!metric || !order) return 1;
  std::printf("%s %zu metrics\n", metric->name().c_str(), motionsim::Metric::all().size());
  return motionsim::Metric::all().size() == 19 ? 0 : 1;
}

// Uses the installed package: parses a metric name and an Euler order, and
// checks that the installed version header is the package's version.
#include <motionsim/metrics/metric.h>
#include <motionsim/rotation/euler.h>
#include <motionsim/version.h>

#include <cstdio>
#include <string>

int main() {
  const auto metric = motionsim::Metric::parse("kendall-displacement");
  const auto order = motionsim::parse_euler_order("ZXY");
  if (!metric || !order) return 1;
  if (motionsim::kVersion != PACKAGE_VERSION) {
    std::printf("version.h says %s, the package %s\n", std::string(motionsim::kVersion).c_str(),
                PACKAGE_VERSION);
    return 1;
  }
  std::printf("%s %zu metrics\n", metric->name().c_str(), motionsim::Metric::all().size());
  return motionsim::Metric::all().size() == 19 ? 0 : 1;
}

// End-to-end runs of `motionsim evaluate` on real takes (2 movements x 3).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/test_data.h"

namespace motionsim {
namespace {

// The first six BCU takes: 1_Punch_1_Kick_01..03 and 3_Jumps_01, _02_, _03.
std::string six_takes() {
  const auto files = testing::bcu_fbx_files();
  std::string args;
  for (int i = 0; i < 6 && i < static_cast<int>(files.size()); ++i)
    args += " '" + files[i].string() + "'";
  return args;
}

nlohmann::json without_timing(const std::string& text) {
  nlohmann::json json = nlohmann::json::parse(text);
  json.erase("timing");  // wall times: the only part that varies between runs
  return json;
}

TEST(EvaluateCli, TwoMovementsCountsAndThreadIndependence) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const std::string common =
      "evaluate" + six_takes() +
      " --metric kendall-displacement angular --bootstrap 50 --json --no-timing";
  const testing::CliResult one = testing::run_cli(common + " --threads 1");
  const testing::CliResult two = testing::run_cli(common + " --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const nlohmann::json a = without_timing(one.out);
  // Section 4.2 counts for m = 2: 6m, 9m, 36m, 4 C(2, 2).
  EXPECT_EQ(a["pairs"]["aligned"], 12);
  EXPECT_EQ(a["pairs"]["non-aligned"], 18);
  EXPECT_EQ(a["pairs"]["similar"], 72);
  EXPECT_EQ(a["pairs"]["dissimilar"], 4);
  EXPECT_EQ(a, without_timing(two.out));  // identical whatever the thread count
  // Statistics are in range and carry intervals.
  for (const char* metric : {"kendall-displacement", "angular"}) {
    for (const char* comparison : {"alignment", "similarity"}) {
      const nlohmann::json& s = a["metrics"][metric][comparison];
      EXPECT_GE(s["overlap"].get<double>(), 0.0);
      EXPECT_LE(s["overlap"].get<double>(), 0.5);
      EXPECT_GE(s["map"].get<double>(), 0.0);
      EXPECT_LE(s["map"].get<double>(), 1.0);
      EXPECT_EQ(s["overlap_ci"].size(), 2u);
    }
  }
  // Aligned pairs are more similar than non-aligned ones for the paper's
  // best alignment metric.
  EXPECT_TRUE(a["metrics"]["kendall-displacement"]["alignment"]["expected_direction"].get<bool>());
}

TEST(EvaluateCli, ReportFolderAndRefusals) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  testing::TempDir dir;
  const std::string report = dir.file("report");
  const testing::CliResult run = testing::run_cli(
      "evaluate" + six_takes() + " --metric pearson-euler --bootstrap 0 --no-timing --report '" +
      report + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* name : {"table1.md", "table1.json", "scores.csv", "report.html"}) {
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(report) / name)) << name;
  }
  const std::string html = testing::read_text_file(std::filesystem::path(report) / "report.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);  // self-contained, no scripts
  EXPECT_EQ(html.find("http://"),
            html.find("http://www.w3.org/2000/svg"));  // only the SVG namespace
  // 12 + 18 + 72 + 4 rows plus the header.
  const std::string csv = testing::read_text_file(std::filesystem::path(report) / "scores.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 107);
  // A report folder that is an input is refused.
  const std::string data = testing::bcu_fbx_dir().string();
  const testing::CliResult refused =
      testing::run_cli("evaluate '" + data + "' --report '" + data + "'");
  EXPECT_EQ(refused.exit_code, 1) << refused.err;
  EXPECT_NE(refused.err.find("refusing"), std::string::npos);
  // Too few movements.
  const auto files = testing::bcu_fbx_files();
  const testing::CliResult one_movement =
      testing::run_cli("evaluate '" + files[0].string() + "' '" + files[1].string() + "' '" +
                       files[2].string() + "'");
  EXPECT_EQ(one_movement.exit_code, 3) << one_movement.err;
}

}  // namespace
}  // namespace motionsim

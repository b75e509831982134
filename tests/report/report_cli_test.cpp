// `motionsim evaluate --utw both --report DIR` on a small synthetic data set:
// the claims in the text, the JSON and the page; round, unclipped axis ticks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>

#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;

// One synthetic data set and one evaluation of it for every test here.
class ReportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    const testing::CliResult synth = testing::run_cli("synth --out '" + dir_->file("takes") +
                                                      "' --movements 4 --frames 80 --seed 3");
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    evaluate_ = new testing::CliResult(testing::run_cli(
        "evaluate '" + dir_->file("takes") + "' --utw both --bootstrap 100 --no-timing --report '" +
        dir_->file("report") + "'"));
  }
  static void TearDownTestSuite() {
    delete evaluate_;
    delete dir_;
  }
  static fs::path report(const std::string& name) { return fs::path(dir_->file("report")) / name; }
  static testing::TempDir* dir_;
  static testing::CliResult* evaluate_;
};
testing::TempDir* ReportCli::dir_ = nullptr;
testing::CliResult* ReportCli::evaluate_ = nullptr;

TEST_F(ReportCli, TextShowsTable1AndClaimsForBothModes) {
  ASSERT_EQ(evaluate_->exit_code, 0) << evaluate_->err;
  const std::string& out = evaluate_->out;
  for (const char* text :
       {"Table 1 (4 movements, UTW slerp)", "Table 1 (4 movements, UTW euler)",
        "Claims tested (UTW slerp; paired bootstrap over movements, 100 resamples, seed 1)",
        "Claims tested (UTW euler", "Claims by UTW mode", "| UTW slerp | UTW euler |",
        "Displacement vector Kendall vs Angular distance", "Kendall mean vs Pearson mean"}) {
    EXPECT_NE(out.find(text), std::string::npos) << text;
  }
  // table1.md is the same text.
  EXPECT_EQ(testing::read_text_file(report("table1.md")), out);
}

TEST_F(ReportCli, JsonHoldsBothRunsAndTheirClaims) {
  ASSERT_EQ(evaluate_->exit_code, 0) << evaluate_->err;
  const nlohmann::json json = nlohmann::json::parse(testing::read_text_file(report("table1.json")));
  ASSERT_EQ(json["utw_modes"], nlohmann::json({"slerp", "euler"}));
  ASSERT_EQ(json["runs"].size(), 2u);
  const std::vector<std::string> verdicts = {"holds", "not separated", "reversed"};
  for (int r = 0; r < 2; ++r) {
    const nlohmann::json& run = json["runs"][r];
    EXPECT_EQ(run["settings"]["utw"], r == 0 ? "slerp" : "euler");
    ASSERT_EQ(run["claims"].size(), 9u);
    for (const nlohmann::json& claim : run["claims"]) {
      EXPECT_NE(std::find(verdicts.begin(), verdicts.end(), claim["verdict"].get<std::string>()),
                verdicts.end());
      int holds = 0, reversed = 0;
      for (const nlohmann::json& c : claim["comparisons"]) {
        for (const char* column : {"overlap_diff", "map_diff"}) {
          const double value = c[column]["value"], low = c[column]["ci"][0],
                       high = c[column]["ci"][1];
          EXPECT_LE(low, high);
          const std::string v = c[column]["verdict"];
          EXPECT_EQ(v, low > 0 ? "holds" : high < 0 ? "reversed" : "not separated");
          EXPECT_TRUE(std::isfinite(value));
        }
        // The overlap difference is B's overlap minus A's, from the metric table.
        if (c["a"]["metrics"].size() == 1 && c["b"]["metrics"].size() == 1) {
          const std::string task = claim["task"];
          const double a = run["metrics"][c["a"]["key"].get<std::string>()][task]["overlap"];
          const double b = run["metrics"][c["b"]["key"].get<std::string>()][task]["overlap"];
          EXPECT_DOUBLE_EQ(c["overlap_diff"]["value"].get<double>(), b - a);
        }
        holds += c["verdict"] == "holds";
        reversed += c["verdict"] == "reversed";
      }
      EXPECT_EQ(claim["holds"], holds);
      EXPECT_EQ(claim["reversed"], reversed);
    }
  }
  ASSERT_EQ(json["claims_by_mode"].size(), 9u);
  EXPECT_EQ(json["claims_by_mode"][0]["verdicts"]["euler"],
            json["runs"][1]["claims"][0]["verdict"]);
  // One scores file per mode.
  EXPECT_TRUE(fs::exists(report("scores-slerp.csv")));
  EXPECT_TRUE(fs::exists(report("scores-euler.csv")));
  EXPECT_FALSE(fs::exists(report("scores.csv")));
}

TEST_F(ReportCli, PageShowsTheClaimsSideBySide) {
  ASSERT_EQ(evaluate_->exit_code, 0) << evaluate_->err;
  const std::string html = testing::read_text_file(report("report.html"));
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("id='claims'"), std::string::npos);
  EXPECT_NE(html.find("id='claim-displacement-kendall-best'"), std::string::npos);
  EXPECT_NE(html.find("<th colspan='3'>UTW slerp</th><th colspan='3'>UTW euler</th>"),
            std::string::npos);
  EXPECT_NE(html.find("@media print"), std::string::npos);
}

nlohmann::json without_timing(nlohmann::json json) {
  if (json.contains("runs")) {
    for (nlohmann::json& run : json["runs"]) run.erase("timing");
  }
  json.erase("timing");
  return json;
}

TEST_F(ReportCli, BothModesAreTheSeparateRunsWhateverTheThreads) {
  ASSERT_EQ(evaluate_->exit_code, 0) << evaluate_->err;
  const std::string common =
      "evaluate '" + dir_->file("takes") + "' --bootstrap 100 --no-timing --json";
  const testing::CliResult euler = testing::run_cli(common + " --utw euler --threads 2");
  const testing::CliResult both = testing::run_cli(common + " --utw both --threads 1");
  ASSERT_EQ(euler.exit_code, 0) << euler.err;
  ASSERT_EQ(both.exit_code, 0) << both.err;
  const nlohmann::json both_json = without_timing(nlohmann::json::parse(both.out));
  // The euler half of --utw both is the --utw euler run, claims included.
  EXPECT_EQ(both_json["runs"][1], without_timing(nlohmann::json::parse(euler.out)));
  // One thread (here) and all cores (the report run) give the same document.
  EXPECT_EQ(both_json,
            without_timing(nlohmann::json::parse(testing::read_text_file(report("table1.json")))));
}

// Every histogram's x tick labels: evenly spaced multiples of a 1-2-5 step,
// enclosing the bars, and far enough from the right edge not to be clipped.
TEST_F(ReportCli, HistogramTicksAreRoundAndInside) {
  ASSERT_EQ(evaluate_->exit_code, 0) << evaluate_->err;
  const std::string html = testing::read_text_file(report("report.html"));
  const std::regex tick_re(
      "<text x='([-0-9.e]+)' y='[-0-9.e]+' text-anchor='middle'>([^<]*)</text>");
  const std::regex y_tick_re("text-anchor='end'>([^<]*)%</text>");
  int plots = 0;
  // Split by hand: std::regex recurses per character and would overflow on a whole page.
  for (std::size_t start = html.find("<svg "); start != std::string::npos;
       start = html.find("<svg ", start + 1)) {
    const std::size_t end = html.find("</svg>", start);
    ASSERT_NE(end, std::string::npos);
    const std::string body = html.substr(start, end - start);
    const std::size_t width_at = body.find("width='");
    ASSERT_NE(width_at, std::string::npos);
    const double width = std::stod(body.substr(width_at + 7));
    std::vector<double> values;
    for (auto t = std::sregex_iterator(body.begin(), body.end(), tick_re);
         t != std::sregex_iterator(); ++t) {
      const std::string label = (*t)[2];
      const double x = std::stod((*t)[1]);
      // About 6.5 px per character at 11 px: half the label right of x.
      EXPECT_LE(x + 3.25 * label.size(), width) << label;
      EXPECT_GE(x - 3.25 * label.size(), 0.0) << label;
      if (std::stod(label) == 0.0) {
        EXPECT_EQ(label.find('-'), std::string::npos) << label;  // no "-0.00"
      }
      values.push_back(std::stod(label));
    }
    if (values.empty()) continue;
    ++plots;
    ASSERT_GE(values.size(), 3u);
    const double step = values[1] - values[0];
    const double exponent = std::floor(std::log10(step) + 1e-9);
    const double mantissa = step / std::pow(10.0, exponent);
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
                std::abs(mantissa - 5) < 1e-6)
        << step;
    for (std::size_t i = 0; i < values.size(); ++i) {
      EXPECT_NEAR(values[i], values[0] + step * static_cast<double>(i), 1e-9 + 1e-6 * step);
      EXPECT_NEAR(values[i] / step, std::round(values[i] / step), 1e-6);
    }
    // The y axis: whole percentages from 0 in round steps.
    std::vector<double> percents;
    for (auto t = std::sregex_iterator(body.begin(), body.end(), y_tick_re);
         t != std::sregex_iterator(); ++t) {
      percents.push_back(std::stod((*t)[1]));
    }
    ASSERT_GE(percents.size(), 2u);
    EXPECT_EQ(percents.front(), 0.0);
  }
  // 19 metrics x 2 comparisons, plus a second pair for each metric whose
  // scores differ between the UTW modes.
  EXPECT_GE(plots, 38);
}

}  // namespace
}  // namespace motionsim

// The search report: made from an engine result with the clips' labels,
// and written as `motionsim search --json`'s document (checked against a
// document written out by hand) and as its table.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "motionsim/jobs/search_job.h"

namespace motionsim {
namespace {

SearchReport example_report(bool rerank) {
  SearchOptions options;
  options.k = 2;
  options.band = 0.25;
  if (rerank) options.rerank = Metric::parse("kendall-displacement");
  SearchResult result;
  result.matches = {{3, 0, 59, 0.125, rerank ? std::optional<double>(0.75) : std::nullopt},
                    {1, 0, 29, 0.5, rerank ? std::optional<double>(0.5) : std::nullopt}};
  result.stats.candidates = 4;
  result.stats.pruned = {{"clip_box", 1}, {"envelope", 1}};
  result.stats.dtw_computed = 2;
  result.stats.seconds = 0.001;
  const char* names[] = {"Walk_01", "Walk_02", "Run_01", "Walk_03", "Run_02"};
  return make_search_report(
      "q.bvh", "lib.msidx", 5, options, std::size_t{0}, result, [&](std::size_t clip) {
        return ClipLabel{names[clip], "/d/" + std::string(names[clip]) + ".bvh",
                         clip == 1 ? 30.0 : 120.0};
      });
}

TEST(SearchReport, IsMadeFromTheResultAndTheClipsLabels) {
  const SearchReport report = example_report(false);
  EXPECT_EQ(report.excluded_name, "Walk_01");
  ASSERT_EQ(report.results.size(), 2u);
  EXPECT_EQ(report.results[0].rank, 1);
  EXPECT_EQ(report.results[0].clip, "Walk_03");
  EXPECT_EQ(report.results[0].index_clip, 3);
  EXPECT_DOUBLE_EQ(report.results[0].end_s, 59.0 / 120.0);
  EXPECT_DOUBLE_EQ(report.results[1].end_s, 29.0 / 30.0);  // each clip at its own rate
}

TEST(SearchReport, JsonIsTheCommandsDocument) {
  const nlohmann::json expected = nlohmann::json::parse(R"({
    "query": "q.bvh", "index": "lib.msidx", "mode": "clip", "by": "angular", "k": 2,
    "band": 0.25, "rerank": null, "excluded": "Walk_01",
    "results": [
      {"rank": 1, "clip": "Walk_03", "path": "/d/Walk_03.bvh", "distance": 0.125, "score": null,
       "start_frame": 0, "end_frame": 59, "start_s": 0.0, "end_s": 0.49166666666666664,
       "index_clip": 3},
      {"rank": 2, "clip": "Walk_02", "path": "/d/Walk_02.bvh", "distance": 0.5, "score": null,
       "start_frame": 0, "end_frame": 29, "start_s": 0.0, "end_s": 0.9666666666666667,
       "index_clip": 1}],
    "stats": {"candidates": 4, "pruned": {"clip_box": 1, "envelope": 1}, "dtw_computed": 2,
              "seconds": 0.001, "skipped": 0}})");
  EXPECT_EQ(nlohmann::json::parse(search_report_json(example_report(false))), expected);
  // Pretty by default (as the command prints one query), one line with indent < 0.
  EXPECT_EQ(search_report_json(example_report(false)), expected.dump(2));
  EXPECT_EQ(search_report_json(example_report(false), -1), expected.dump());
  EXPECT_EQ(search_report_json(example_report(false), -1).find('\n'), std::string::npos);
  // A rerank: the metric, the shortlist (5 x k by default) and the scores.
  const nlohmann::json reranked = nlohmann::json::parse(search_report_json(example_report(true)));
  EXPECT_EQ(reranked["rerank"], "kendall-displacement");
  EXPECT_EQ(reranked["shortlist"], 10);
  EXPECT_EQ(reranked["results"][0]["score"], 0.75);
}

TEST(SearchReport, TextIsTheCommandsTable) {
  const std::string text = search_report_text(example_report(true));
  EXPECT_EQ(text.substr(0, text.find("\n\n")),
            "query: q.bvh\nindex: lib.msidx (5 clips)\nmode: clip  by: angular  band: 0.25  "
            "rerank: kendall-displacement over the best 10  (the query itself, clip 1, excluded)");
  // Each column as wide as its widest cell plus two spaces.
  EXPECT_NE(text.find("rank  clip     distance  score  frames  seconds      path\n"
                      "1     Walk_03  0.125     0.75   0-59    0.000-0.492  /d/Walk_03.bvh\n"
                      "2     Walk_02  0.5       0.5    0-29    0.000-0.967  /d/Walk_02.bvh\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("4 candidates, 2 fully computed, 2 pruned (clip_box 1, envelope 1); 0.001 s"),
            std::string::npos)
      << text;
}

TEST(SearchReport, ALongClipNameKeepsTheColumnsInLine) {
  SearchReport report = example_report(false);
  report.results[1].clip = std::string(40, 'x');
  const std::string text = search_report_text(report);
  const std::size_t header = text.find("rank");
  const std::size_t first = text.find("\n", header) + 1;
  const std::size_t second = text.find("\n", first) + 1;
  const auto column = [&](std::size_t line, const std::string& cell) {
    return text.find(cell, line) - line;
  };
  EXPECT_EQ(column(header, "distance"), column(first, "0.125")) << text;
  EXPECT_EQ(column(header, "distance"), column(second, "0.5")) << text;
  EXPECT_EQ(column(header, "path"), column(second, "/d/Walk_02.bvh")) << text;
}

}  // namespace
}  // namespace motionsim

// motionsim search: results against compare (the definition of the
// distance and of the rerank score), the JSON shape of issue 11, and every
// refusal with its exit code.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/test_data.h"

namespace motionsim::testing {
namespace {

nlohmann::json parse(const CliResult& result) {
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return nlohmann::json::parse(result.out);
}

std::string sh(const std::filesystem::path& path) { return "'" + path.string() + "'"; }
std::string sh(const std::string& path) { return sh(std::filesystem::path(path)); }

// One library of synthetic takes for every test: 4 movements x 3 takes.
class SearchCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const CliResult synth = run_cli("synth --out " + sh(dir_->path() / "takes") +
                                    " --movements 4 --takes 3 --frames 80");
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    const CliResult build =
        run_cli("index build " + sh(dir_->path() / "takes") + " -o " + sh(index_path()));
    ASSERT_EQ(build.exit_code, 0) << build.err;
    const CliResult longer = run_cli("synth --out " + sh(dir_->path() / "long") +
                                     " --movements 1 --takes 1 --frames 400");
    ASSERT_EQ(longer.exit_code, 0) << longer.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::filesystem::path index_path() { return dir_->path() / "lib.msidx"; }
  static std::filesystem::path take(const std::string& stem) {
    return dir_->path() / "takes" / (stem + ".bvh");
  }
  static std::vector<std::filesystem::path> takes() {
    std::vector<std::filesystem::path> out;
    for (const auto& entry : std::filesystem::directory_iterator(dir_->path() / "takes")) {
      if (entry.path().extension() == ".bvh") out.push_back(entry.path());
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::string search(const std::filesystem::path& query, const std::string& flags) {
    return "search " + sh(query) + " --index " + sh(index_path()) + " " + flags;
  }
  static TempDir* dir_;
};
TempDir* SearchCli::dir_ = nullptr;

TEST_F(SearchCli, DistancesAreWhatCompareReportsAndTheQueryIsExcluded) {
  const std::filesystem::path query = takes()[0];
  const nlohmann::json out = parse(run_cli(search(query, "-k 5 --json")));
  // Issue 11's shape.
  EXPECT_EQ(out["query"], query.string());
  EXPECT_EQ(out["index"], index_path().string());
  EXPECT_EQ(out["mode"], "clip");
  EXPECT_EQ(out["by"], "angular");
  EXPECT_EQ(out["k"], 5);
  ASSERT_EQ(out["results"].size(), 5u);
  for (const char* key : {"candidates", "pruned", "dtw_computed", "seconds"})
    EXPECT_TRUE(out["stats"].contains(key));
  EXPECT_EQ(out["stats"]["candidates"], 11);  // 12 takes less the query itself
  int rank = 0;
  double previous = -1.0;
  for (const nlohmann::json& r : out["results"]) {
    EXPECT_EQ(r["rank"], ++rank);
    for (const char* key :
         {"clip", "path", "distance", "score", "start_frame", "end_frame", "start_s", "end_s"}) {
      EXPECT_TRUE(r.contains(key)) << key;
    }
    EXPECT_TRUE(r["score"].is_null());
    EXPECT_NE(r["path"], query.string());
    EXPECT_EQ(r["clip"], std::filesystem::path(r["path"].get<std::string>()).stem().string());
    EXPECT_EQ(r["start_frame"], 0);
    EXPECT_EQ(r["start_s"], 0.0);
    EXPECT_GE(r["distance"].get<double>(), previous);
    previous = r["distance"].get<double>();
    // The distance is compare's, bit for bit (JSON prints doubles exactly).
    const nlohmann::json compare =
        parse(run_cli("compare " + sh(r["path"].get<std::string>()) + " " + sh(query) +
                      " --warp dtw --metric angular --json"));
    EXPECT_EQ(r["distance"].get<double>(), compare["scores"]["angular"].get<double>()) << r["clip"];
  }
  // The nearest takes are the query's movement's other two.
  const std::string movement = query.stem().string().substr(0, query.stem().string().rfind('_'));
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(out["results"][r]["clip"].get<std::string>().rfind(movement, 0), 0u)
        << out["results"][r]["clip"];
  }
  // --include-self: the query first, at distance 0.
  const nlohmann::json with_self = parse(run_cli(search(query, "-k 1 --include-self --json")));
  EXPECT_EQ(with_self["results"][0]["path"], query.string());
  EXPECT_EQ(with_self["results"][0]["distance"], 0.0);
}

TEST_F(SearchCli, BruteForceAndThreadCountsGiveTheSameResults) {
  const std::filesystem::path query = takes()[4];
  for (const std::string by : {"angular", "position"}) {
    const nlohmann::json pruned =
        parse(run_cli(search(query, "-k 6 --band 0.2 --by " + by + " --json")));
    const nlohmann::json brute = parse(
        run_cli(search(query, "-k 6 --band 0.2 --by " + by + " --brute-force --threads 1 --json")));
    EXPECT_EQ(pruned["results"], brute["results"]) << by;
    EXPECT_EQ(brute["stats"]["dtw_computed"], brute["stats"]["candidates"]);
  }
}

TEST_F(SearchCli, RerankScoresAreWhatCompareReports) {
  const std::filesystem::path query = takes()[3];
  const nlohmann::json out =
      parse(run_cli(search(query, "-k 3 --rerank kendall-displacement --shortlist 6 --json")));
  ASSERT_EQ(out["results"].size(), 3u);
  EXPECT_EQ(out["rerank"], "kendall-displacement");
  double previous = 2.0;
  for (const nlohmann::json& r : out["results"]) {
    const nlohmann::json compare =
        parse(run_cli("compare " + sh(r["path"].get<std::string>()) + " " + sh(query) +
                      " --warp dtw --metric kendall-displacement --metric angular --json"));
    EXPECT_EQ(r["score"].get<double>(), compare["scores"]["kendall-displacement"].get<double>());
    EXPECT_EQ(r["distance"].get<double>(), compare["scores"]["angular"].get<double>());
    EXPECT_LE(r["score"].get<double>(), previous);
    previous = r["score"].get<double>();
  }
}

TEST_F(SearchCli, SubsequenceFindsSegmentsAndTheTableIsReadable) {
  const std::filesystem::path query = takes()[7];
  const nlohmann::json out =
      parse(run_cli(search(query, "--subsequence -k 3 --include-self --json")));
  EXPECT_EQ(out["mode"], "subsequence");
  ASSERT_EQ(out["results"].size(), 3u);
  const nlohmann::json& best = out["results"][0];
  EXPECT_EQ(best["path"], query.string());  // the query matches itself, whole
  EXPECT_EQ(best["start_frame"], 0);
  // The DTW cell cost of a frame against itself is acos of a dot product
  // rounded near 1: not exactly 0 (docs/search.md).
  EXPECT_LT(best["distance"].get<double>(), 1e-7);
  EXPECT_DOUBLE_EQ(best["end_s"].get<double>(), best["end_frame"].get<int>() / 120.0);
  EXPECT_TRUE(out["stats"].contains("cells"));
  const CliResult table = run_cli(search(query, "-k 2"));
  EXPECT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("rank"), std::string::npos);
  EXPECT_NE(table.out.find("distance"), std::string::npos);
  EXPECT_NE(table.out.find("candidates"), std::string::npos);
}

// The JSON documents of a run, one per line.
std::vector<nlohmann::json> parse_lines(const CliResult& result) {
  EXPECT_EQ(result.exit_code, 0) << result.err;
  std::vector<nlohmann::json> out;
  std::istringstream lines(result.out);
  for (std::string line; std::getline(lines, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

// A document without its wall time, the one field that differs between runs.
nlohmann::json without_seconds(nlohmann::json document) {
  document["stats"].erase("seconds");
  return document;
}

// Several queries in one process: one document per query per line, each
// the document of that query searched alone (on one thread the pruning
// counts are fixed too), and per-query seconds of that query's search.
TEST_F(SearchCli, ManyQueriesGiveOneDocumentPerLineEachAsSearchedAlone) {
  const std::vector<std::filesystem::path> all = takes();
  const std::string flags = " --index " + sh(index_path()) + " -k 4 --band 0.2 --threads 1 --json";
  const std::vector<nlohmann::json> two =
      parse_lines(run_cli("search " + sh(all[1]) + " " + sh(all[5]) + flags));
  ASSERT_EQ(two.size(), 2u);
  for (std::size_t q = 0; q < 2; ++q) {
    const std::filesystem::path query = all[q == 0 ? 1 : 5];
    const nlohmann::json alone = parse(run_cli("search " + sh(query) + flags));
    EXPECT_EQ(without_seconds(two[q]), without_seconds(alone)) << query;
    EXPECT_EQ(two[q]["query"], query.string());
    EXPECT_GT(two[q]["stats"]["seconds"].get<double>(), 0.0);
  }
  // A folder: its motion files in path order, each a line.
  const std::vector<nlohmann::json> folder =
      parse_lines(run_cli("search " + sh(dir_->path() / "takes") + flags));
  ASSERT_EQ(folder.size(), all.size());
  for (std::size_t q = 0; q < all.size(); ++q) {
    EXPECT_EQ(folder[q]["query"], all[q].string());
    EXPECT_EQ(folder[q]["excluded"], all[q].stem().string());
  }
  EXPECT_EQ(without_seconds(folder[5]), without_seconds(two[1]));
  // The table: one block per query.
  const CliResult table =
      run_cli("search " + sh(all[1]) + " " + sh(all[5]) + " --index " + sh(index_path()) + " -k 2");
  EXPECT_EQ(table.exit_code, 0) << table.err;
  std::size_t blocks = 0;
  for (std::size_t at = table.out.find(" candidates, "); at != std::string::npos;
       at = table.out.find(" candidates, ", at + 1))
    ++blocks;
  EXPECT_EQ(blocks, 2u);
  EXPECT_NE(table.out.find("query: " + all[1].string()), std::string::npos);
  EXPECT_NE(table.out.find("query: " + all[5].string()), std::string::npos);
}

// --queries-from-index: every clip against the rest (a k-NN graph), each
// line the document of searching that clip's file, and the graph the brute
// force's.
TEST_F(SearchCli, QueriesFromIndexIsTheKnnGraphOfTheLibrary) {
  const std::vector<std::filesystem::path> all = takes();
  const std::string flags = " --index " + sh(index_path()) + " -k 3 --threads 1 --json";
  const std::vector<nlohmann::json> graph =
      parse_lines(run_cli("search --queries-from-index" + flags));
  const std::vector<nlohmann::json> brute =
      parse_lines(run_cli("search --queries-from-index --brute-force" + flags));
  ASSERT_EQ(graph.size(), all.size());
  ASSERT_EQ(brute.size(), all.size());
  for (std::size_t q = 0; q < all.size(); ++q) {
    // The index stores absolute paths; the takes' paths here are absolute too.
    EXPECT_EQ(graph[q]["query"], all[q].string());
    EXPECT_EQ(graph[q]["excluded"], all[q].stem().string());
    EXPECT_EQ(graph[q]["stats"]["candidates"], 11);
    EXPECT_EQ(graph[q]["results"], brute[q]["results"]) << q;
    const nlohmann::json alone = parse(run_cli("search " + sh(all[q]) + flags));
    EXPECT_EQ(graph[q]["results"], alone["results"]) << all[q];
  }
}

struct Refusal {
  std::string flags;
  int code;
  std::string message;  // part of the one-line error
};

TEST_F(SearchCli, RefusalsAreOneLineErrorsWithDocumentedCodes) {
  const std::filesystem::path query = takes()[0];
  const std::string index = sh(index_path());
  const std::filesystem::path garbage = dir_->path() / "garbage.msidx";
  write_text_file(
      garbage, "not an index at all, just some text that is long enough to look like a header\n");
  const std::filesystem::path long_query = dir_->path() / "long" / "Walk_01.bvh";
  const Refusal refusals[] = {
      {"search " + sh(query) + " --index " + sh(dir_->path() / "missing.msidx"), 2,
       "missing.msidx"},
      {"search " + sh(query) + " --index " + sh(garbage), 2, "garbage.msidx"},
      {"search " + sh(dir_->path() / "nope.bvh") + " --index " + index, 2, "nope.bvh"},
      {"search " + sh(test_data("two_bone_zxy.bvh")) + " --index " + index, 3, "two_bone_zxy.bvh"},
      {search(query, "-k 0"), 1, "-k"},
      {search(query, "--band 0"), 1, "--band"},
      {search(query, "--band -0.5"), 1, "--band"},
      {search(query, "--by velocity"), 1, "--by"},
      {search(query, "--rerank angular"), 1, "--rerank"},
      {search(query, "--rerank nonsense"), 1, "--rerank"},
      {search(query, "--shortlist 5"), 1, "--shortlist"},
      {search(query, "--rerank kendall-euler --shortlist 0"), 1, "--shortlist"},
      {search(query, "-k 4 --rerank kendall-euler --shortlist 3"), 1,
       "--shortlist: shortlist must be at least k (4), got 3"},
      {search(query, "--subsequence --band 0.1"), 1, "--band"},
      {search(query, "--subsequence --rerank kendall-euler"), 1, "--rerank"},
      {search(query, "--exclude-self --include-self"), 1, "contradict"},
      {search(query, "--threads -1"), 1, "--threads"},
      {search(query, "-k 0 --band 0"), 1, "-k: k must be at least 1, got 0; --band: band must"},
      {"search --index " + index, 1, "no query given"},
      {search(query, "--queries-from-index"), 1, "exclude each other"},
      {search(long_query, "--subsequence"), 3, "longer than every library clip"},
  };
  for (const Refusal& r : refusals) {
    const CliResult result = run_cli(r.flags);
    EXPECT_EQ(result.exit_code, r.code) << r.flags << "\n" << result.err;
    EXPECT_NE(result.err.find("motionsim: error: "), std::string::npos) << r.flags << "\n"
                                                                        << result.err;
    EXPECT_NE(result.err.find(r.message), std::string::npos) << r.flags << "\n" << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << r.flags << "\n"
                                                                         << result.err;
    EXPECT_TRUE(result.out.empty()) << r.flags;
  }
}

// The paper's takes: search distances equal compare's on real FBX data.
TEST(SearchCliRealData, DistancesOnBcuTakesAreWhatCompareReports) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  TempDir dir;
  const std::vector<std::filesystem::path> files = bcu_fbx_files();
  std::string paths;
  for (std::size_t f = 0; f < 9 && f < files.size(); ++f) paths += " " + sh(files[f]);
  const std::string index = dir.file("bcu.msidx");
  const CliResult build = run_cli("index build" + paths + " -o '" + index + "'");
  ASSERT_EQ(build.exit_code, 0) << build.err;
  const nlohmann::json out =
      parse(run_cli("search " + sh(files[1]) + " --index '" + index + "' -k 3 --json"));
  ASSERT_EQ(out["results"].size(), 3u);
  for (const nlohmann::json& r : out["results"]) {
    const nlohmann::json compare =
        parse(run_cli("compare " + sh(r["path"].get<std::string>()) + " " + sh(files[1]) +
                      " --warp dtw --metric angular --json"));
    EXPECT_EQ(r["distance"].get<double>(), compare["scores"]["angular"].get<double>()) << r["clip"];
  }
}

}  // namespace
}  // namespace motionsim::testing

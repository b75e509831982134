// End-to-end runs of `motionsim evaluate` on libraries: a labels manifest,
// movements of uneven take counts (every take used), --max-takes, grouped
// warnings, determinism across --threads, and the Bandai Namco Research
// Motion dataset (CC BY-NC 4.0) labelled from a manifest made from its file
// names in a temporary folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "motionsim/synth/synthetic_dataset.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;

nlohmann::json without_timing(const std::string& text) {
  nlohmann::json json = nlohmann::json::parse(text);
  json.erase("timing");
  return json;
}

// Four synthetic movements with 7 takes each, written once; the tests pick
// uneven counts from them through a manifest.
class EvaluateLibrary : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    SynthOptions synth;
    synth.movements = 4;
    synth.takes = 7;
    synth.frames = 30;
    synth.seed = 3;
    write_synthetic_dataset(synth, (dir_->path() / "takes").string());
    for (const auto& entry : fs::directory_iterator(dir_->path() / "takes")) {
      if (entry.path().extension() == ".bvh") files_.push_back(entry.path().filename().string());
    }
    std::sort(files_.begin(), files_.end());
  }
  static void TearDownTestSuite() { delete dir_; }

  // A manifest labelling the first counts[m] takes of movement m (file
  // names sorted, 7 per movement) as "M<m>", in folder `sub` of the temp
  // folder, files as paths relative to it.
  static std::string manifest(const std::vector<int>& counts, const std::string& extra = "") {
    std::string text = "notes,file,label\n";
    for (std::size_t m = 0; m < counts.size(); ++m) {
      for (int t = 0; t < counts[m]; ++t)
        text += "x,../takes/" + files_[m * 7 + t] + ",M" + std::to_string(m) + "\n";
    }
    text += extra;
    fs::create_directories(dir_->path() / "sub");
    const std::string path = dir_->file("sub/labels.csv");
    testing::write_text_file(path, text);
    return path;
  }
  static std::string takes() { return "'" + dir_->file("takes") + "'"; }

  static testing::TempDir* dir_;
  static std::vector<std::string> files_;
};
testing::TempDir* EvaluateLibrary::dir_ = nullptr;
std::vector<std::string> EvaluateLibrary::files_;

TEST_F(EvaluateLibrary, ManifestUnevenMovementsEveryTakeUsedAndThreadIndependent) {
  ASSERT_EQ(files_.size(), 28u);
  const std::string labels = manifest({4, 5, 7, 3});
  const std::string common = "evaluate " + takes() + " --labels '" + labels +
                             "' --label-column label --ignore-unlabelled --metric angular "
                             "kendall-displacement --bootstrap 40 --json --no-timing --band 0.5";
  const testing::CliResult one = testing::run_cli(common + " --threads 1");
  const testing::CliResult two = testing::run_cli(common + " --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const nlohmann::json a = without_timing(one.out);
  EXPECT_EQ(a, without_timing(two.out));
  // Triplets: 4 -> 2, 5 -> 2, 7 -> 3, 3 -> 1 (8 in all).
  EXPECT_EQ(a["library"]["triplets"], 8);
  EXPECT_EQ(a["library"]["takes_used"], 19);
  EXPECT_EQ(a["pairs"]["aligned"], 6 * 8);
  EXPECT_EQ(a["pairs"]["non-aligned"], 9 * 8);
  EXPECT_EQ(a["pairs"]["similar"], 36 * 8);
  // Dissimilar: 4 max(k_p, k_q) over the 6 pairs of movements with k = 2, 2, 3, 1.
  EXPECT_EQ(a["pairs"]["dissimilar"], 4 * (2 + 3 + 2 + 3 + 2 + 3));
  ASSERT_EQ(a["movements"].size(), 4u);
  for (std::size_t m = 0; m < 4; ++m) {
    const int expected = std::vector<int>{4, 5, 7, 3}[m];
    EXPECT_EQ(a["movements"][m]["takes"].size(), static_cast<std::size_t>(expected));
    EXPECT_EQ(a["library"]["movements"][m]["takes_used"], expected);
    EXPECT_TRUE(a["library"]["movements"][m]["skipped"].empty());
  }
  // The 9 takes left out of the manifest: one grouped warning, every name in JSON.
  ASSERT_EQ(a["warnings"].size(), 1u);
  EXPECT_NE(a["warnings"][0].get<std::string>().find("9 inputs are not listed in the labels: "),
            std::string::npos);
  EXPECT_NE(a["warnings"][0].get<std::string>().find(" and 6 more"), std::string::npos);
  EXPECT_EQ(a["warning_details"][0]["names"].size(), 9u);
  // stderr: one line for the kind, not nine.
  std::size_t lines = 0;
  for (std::size_t p = one.err.find("warning:"); p != std::string::npos;
       p = one.err.find("warning:", p + 1))
    ++lines;
  EXPECT_EQ(lines, 1u) << one.err;
}

TEST_F(EvaluateLibrary, MaxTakesIsASeededChoice) {
  const std::string labels = manifest({7, 7, 7, 7});
  const std::string common = "evaluate " + takes() + " --labels '" + labels +
                             "' --label-column label --metric angular --bootstrap 0 --json "
                             "--no-timing --max-takes 4";
  const testing::CliResult a = testing::run_cli(common + " --seed 1");
  const testing::CliResult b = testing::run_cli(common + " --seed 2");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["library"]["takes_used"], 16);
  EXPECT_EQ(ja["library"]["movements"][0]["skipped"].size(), 3u);
  EXPECT_EQ(ja["library"]["movements"][0]["skipped"][0]["reason"],
            "beyond max_takes (seeded choice)");
  EXPECT_NE(ja["movements"], jb["movements"]);  // another seed, another choice
  EXPECT_NE(ja["warnings"][0].get<std::string>().find("12 takes left out by max_takes"),
            std::string::npos);
}

TEST_F(EvaluateLibrary, ManifestRefusals) {
  // Unlisted inputs are an error without --ignore-unlabelled, naming the
  // manifest, the count and the first names; so are rows matching nothing.
  const std::string labels = manifest({3, 3}, "x,../takes/Nope_01.bvh,M9\n");
  const testing::CliResult run =
      testing::run_cli("evaluate " + takes() + " --labels '" + labels + "' --label-column label");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("labels.csv"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("22 inputs are not listed in the labels"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("1 file listed in the labels matches no input: ../takes/Nope_01.bvh"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;  // one line
  // The library names the field (ignore_unlabelled); the CLI its flag.
  EXPECT_NE(run.err.find("motionsim: error: --ignore-unlabelled: "), std::string::npos) << run.err;
  // --labels with --group, a missing column, max_takes 2: usage errors.
  const testing::CliResult both =
      testing::run_cli("evaluate " + takes() + " --labels '" + labels + "' --group '(.*)'");
  EXPECT_EQ(both.exit_code, 1) << both.err;
  EXPECT_NE(both.err.find("group and labels"), std::string::npos) << both.err;
  const testing::CliResult column =
      testing::run_cli("evaluate " + takes() + " --labels '" + labels + "' --label-column nope");
  EXPECT_EQ(column.exit_code, 2) << column.err;
  EXPECT_NE(column.err.find("labels.csv:1: the header has no 'nope' column"), std::string::npos)
      << column.err;
  const testing::CliResult two = testing::run_cli("evaluate " + takes() + " --max-takes 2");
  EXPECT_EQ(two.exit_code, 1) << two.err;
  EXPECT_NE(two.err.find("max_takes"), std::string::npos) << two.err;
}

// The Bandai Namco Research Motion dataset subset (CC BY-NC 4.0), when present.
fs::path bandai_dir() {
  const fs::path dir = testing::source_dir().parent_path() / "shared/data/bandai-namco/dataset-2";
  std::error_code ec;
  return fs::is_directory(dir, ec) ? dir : fs::path();
}

TEST(EvaluateBandai, ManifestFromFileNamesOnTwoContents) {
  if (bandai_dir().empty()) {
    if (testing::running_under_ci()) FAIL() << "CI=true but ../shared/data/bandai-namco is missing";
    GTEST_SKIP() << "../shared/data/bandai-namco not found next to the project: skipped";
  }
  // Two contents (walk and run, both styles), every take, labelled by
  // content_style and by content from a manifest written here.
  testing::TempDir dir;
  const std::regex name("^dataset-2_([^_]+)_([^_]+)_[0-9]+\\.bvh$");
  std::string text = "file,content,style,content_style\n";
  std::string inputs;
  std::map<std::string, int> per_class;
  for (const auto& entry : fs::directory_iterator(bandai_dir())) {
    const std::string file = entry.path().filename().string();
    std::smatch m;
    if (!std::regex_match(file, m, name)) continue;
    if (m[1] != "walk" && m[1] != "run") continue;
    text += file + "," + m[1].str() + "," + m[2].str() + "," + m[1].str() + "_" + m[2].str() + "\n";
    inputs += " '" + entry.path().string() + "'";
    ++per_class[m[1].str() + "_" + m[2].str()];
  }
  ASSERT_EQ(per_class.size(), 4u);
  testing::write_text_file(dir.file("labels.csv"), text);
  const std::string common = "evaluate" + inputs + " --labels '" + dir.file("labels.csv") + "'" +
                             " --metric angular --bootstrap 20 --json --no-timing";
  const testing::CliResult styles = testing::run_cli(common + " --label-column content_style");
  ASSERT_EQ(styles.exit_code, 0) << styles.err;
  const nlohmann::json a = nlohmann::json::parse(styles.out);
  int triplets = 0, takes = 0;
  for (const auto& [cls, count] : per_class) {
    triplets += (count + 2) / 3;
    takes += count;
  }
  EXPECT_EQ(a["movements"].size(), 4u);
  EXPECT_EQ(a["library"]["takes_used"], takes);  // every take
  EXPECT_EQ(a["library"]["triplets"], triplets);
  EXPECT_EQ(a["pairs"]["similar"], 36 * triplets);
  const testing::CliResult contents = testing::run_cli(common + " --label-column content");
  ASSERT_EQ(contents.exit_code, 0) << contents.err;
  EXPECT_EQ(nlohmann::json::parse(contents.out)["movements"].size(), 2u);
}

}  // namespace
}  // namespace motionsim

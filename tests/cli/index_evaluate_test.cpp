// motionsim index evaluate: the flags reach the library's request, its JSON
// and table are printed, --report writes the page, and refusals exit with
// the right code. The numbers themselves are tested in
// tests/jobs/retrieval_job_test.cpp; the BCU run below only checks that
// the real takes go through (skipped without the data, failing under CI).

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/test_data.h"

namespace motionsim::testing {
namespace {

std::string sh(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

class IndexEvaluateCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const CliResult synth = run_cli("synth --out " + sh(dir_->path() / "takes") +
                                    " --movements 3 --takes 3 --frames 60");
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    const CliResult build =
        run_cli("index build " + sh(dir_->path() / "takes") + " -o " + sh(index()));
    ASSERT_EQ(build.exit_code, 0) << build.err;
    std::string manifest = "file,movement\n";
    for (const auto& entry : std::filesystem::directory_iterator(dir_->path() / "takes")) {
      if (entry.path().extension() != ".bvh") continue;
      const std::string stem = entry.path().stem().string();
      manifest += entry.path().filename().string() + "," + stem.substr(0, stem.rfind('_')) + "\n";
    }
    write_text_file(labels(), manifest);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::filesystem::path index() { return dir_->path() / "lib.msidx"; }
  static std::filesystem::path labels() { return dir_->path() / "labels.csv"; }
  static std::string evaluate(const std::string& flags) {
    return "index evaluate " + sh(index()) + " --labels " + sh(labels()) + " " + flags;
  }
  static TempDir* dir_;
};
TempDir* IndexEvaluateCli::dir_ = nullptr;

TEST_F(IndexEvaluateCli, JsonTableAndReport) {
  const CliResult json = run_cli(evaluate("-k 2 --bootstrap 50 --seed 3 --threads 2 --json"));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  EXPECT_EQ(doc["k"], 2);
  EXPECT_EQ(doc["queries"], 9);
  EXPECT_EQ(doc["classes"], 3);
  EXPECT_EQ(doc["bootstrap"], 50);
  EXPECT_EQ(doc["seed"], 3);
  EXPECT_EQ(doc["shortlist"], 10);
  ASSERT_EQ(doc["rankings"].size(), 17u);
  EXPECT_EQ(doc["rankings"][0]["name"], "angular");
  EXPECT_TRUE(doc["rankings"][0]["map"]["low"].is_number());

  const CliResult text =
      run_cli(evaluate("-k 2 --queries 3 --report " + sh(dir_->path() / "report")));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("3 sampled queries"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("rerank:spearman-quaternion"), std::string::npos) << text.out;
  EXPECT_TRUE(std::filesystem::exists(dir_->path() / "report" / "report.html"));
}

TEST_F(IndexEvaluateCli, Refusals) {
  const CliResult k = run_cli(evaluate("-k 0"));
  EXPECT_EQ(k.exit_code, 1);
  EXPECT_NE(k.err.find("-k: k must be at least 1"), std::string::npos) << k.err;
  const CliResult column = run_cli(evaluate("--label-column content"));
  EXPECT_EQ(column.exit_code, 2) << column.err;
  EXPECT_NE(column.err.find("content"), std::string::npos) << column.err;
  const CliResult no_labels = run_cli("index evaluate " + sh(index()));
  EXPECT_EQ(no_labels.exit_code, 1) << no_labels.err;
  const CliResult missing =
      run_cli("index evaluate " + sh(dir_->path() / "none.msidx") + " --labels " + sh(labels()));
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
}

TEST(IndexEvaluateBcu, TheRealTakesGoThrough) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  TempDir dir;
  const CliResult build =
      run_cli("index build " + sh(bcu_fbx_dir()) + " -o " + sh(dir.file("bcu.msidx")));
  ASSERT_EQ(build.exit_code, 0) << build.err;
  // Labels: the movement is the file name without its take number.
  std::string manifest = "file,movement\n";
  int files = 0;
  for (const std::filesystem::path& f : bcu_fbx_files()) {
    std::string stem = f.stem().string();
    if (!stem.empty() && stem.back() == '_') stem.pop_back();
    manifest += f.filename().string() + "," + stem.substr(0, stem.rfind('_')) + "\n";
    ++files;
  }
  write_text_file(dir.file("labels.csv"), manifest);
  const CliResult run = run_cli("index evaluate " + sh(dir.file("bcu.msidx")) + " --labels " +
                                sh(dir.file("labels.csv")) + " --queries 16 --bootstrap 0 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json doc = nlohmann::json::parse(run.out);
  EXPECT_EQ(doc["clips"], files);
  EXPECT_EQ(doc["queries"], 16);
  EXPECT_EQ(doc["classes"], 16);
  EXPECT_GE(doc["rankings"].size(), 14u);
}

}  // namespace
}  // namespace motionsim::testing

// motionsim view: the page is written atomically with a JSON summary; bad
// flags, missing files, unwritable outputs and an output naming an input
// fail with their documented exit codes and one line on stderr.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "bad_input_support.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

using cli::paper_rig_bvh;
using cli::quote;

struct ViewFiles {
  TempDir dir;
  std::string a = dir.file("a.bvh");
  std::string b = dir.file("b.bvh");
  std::string page = dir.file("view.html");
  ViewFiles(int frames_a, int frames_b) {
    write_text_file(a, paper_rig_bvh(frames_a));
    write_text_file(b, paper_rig_bvh(frames_b, "LeftForeArm", 0.5));
  }
};

TEST(ViewCommand, WritesOnePageAndASummary) {
  ViewFiles files(30, 45);
  const CliResult r = run_cli("view " + quote(files.a) + " " + quote(files.b) + " -o " +
                              quote(files.page) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["frames_a"], 30);
  EXPECT_EQ(json["frames_b"], 45);
  EXPECT_EQ(json["warp"], "dtw");
  EXPECT_EQ(json["scores"].size(), 19u);
  EXPECT_EQ(json["joints"].size(), 8u);
  const std::string html = read_text_file(files.page);
  EXPECT_EQ(json["bytes"], html.size());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("\"format\":\"motionsim-viewer\""), std::string::npos);
  // Only the page itself was written beside the inputs.
  int files_in_dir = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(files.dir.path()))
    ++files_in_dir;
  EXPECT_EQ(files_in_dir, 3);
}

TEST(ViewCommand, TheDtwCostIsAlignsCost) {
  // --cost position: the path and its total are align --cost position's.
  const ViewFiles files(30, 45);
  for (const std::string cost : {"angular", "position"}) {
    const CliResult view = run_cli("view " + quote(files.a) + " " + quote(files.b) + " -o " +
                                   quote(files.page) + " --cost " + cost + " --json");
    ASSERT_EQ(view.exit_code, 0) << view.err;
    const CliResult align =
        run_cli("align " + quote(files.a) + " " + quote(files.b) + " -o " +
                quote(files.dir.file("aligned.bvh")) + " --cost " + cost + " --json");
    ASSERT_EQ(align.exit_code, 0) << align.err;
    const nlohmann::json v = nlohmann::json::parse(view.out);
    const nlohmann::json a = nlohmann::json::parse(align.out);
    EXPECT_EQ(v["dtw_cost_kind"], cost);
    EXPECT_EQ(a["cost_kind"], cost);
    EXPECT_DOUBLE_EQ(v["dtw_cost"].get<double>(), a["cost"].get<double>());
    EXPECT_EQ(v["dtw_path_length"], a["path_length"]);
  }
  const CliResult bad = run_cli("view " + quote(files.a) + " " + quote(files.b) + " -o " +
                                quote(files.page) + " --cost euclid");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--cost"), std::string::npos) << bad.err;
}

TEST(ViewCommand, LockStepOfUnequalLengthsHasNoScores) {
  ViewFiles files(30, 45);
  const CliResult r = run_cli("view " + quote(files.a) + " " + quote(files.b) + " -o " +
                              quote(files.page) + " --warp none --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["scores"].is_null());
  const CliResult text = run_cli("view " + quote(files.a) + " " + quote(files.b) + " -o " +
                                 quote(files.page) + " --warp none");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("differ in length"), std::string::npos) << text.out;
}

TEST(ViewCommand, Errors) {
  ViewFiles files(20, 20);
  const std::string pair = quote(files.a) + " " + quote(files.b);
  // Usage: a bad flag value, a missing -o, an output that is an input.
  EXPECT_EQ(run_cli("view " + pair + " -o " + quote(files.page) + " --warp sideways").exit_code, 1);
  EXPECT_EQ(run_cli("view " + pair).exit_code, 1);
  const CliResult overwrite = run_cli("view " + pair + " -o " + quote(files.b));
  EXPECT_EQ(overwrite.exit_code, 1);
  EXPECT_NE(overwrite.err.find("motionsim: error:"), std::string::npos);
  EXPECT_EQ(read_text_file(files.b), paper_rig_bvh(20, "LeftForeArm", 0.5))
      << "the input was left alone";
  EXPECT_EQ(run_cli("view " + pair + " -o " + quote(files.page) + " --band 0").exit_code, 1);
  // Invalid input: a missing file, named.
  const CliResult missing = run_cli("view " + quote(files.dir.file("nope.bvh")) + " " +
                                    quote(files.b) + " -o " + quote(files.page));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.bvh"), std::string::npos);
  EXPECT_EQ(cli::split_lines(missing.err).size(), 1u);
  // Incompatible: a joint the rig lacks.
  EXPECT_EQ(
      run_cli("view " + pair + " -o " + quote(files.page) + " --joints NoSuchJoint").exit_code, 3);
  // Output: a folder that does not exist; nothing is left behind.
  const CliResult unwritable =
      run_cli("view " + pair + " -o " + quote(files.dir.file("no/such/dir/view.html")));
  EXPECT_EQ(unwritable.exit_code, 4);
  EXPECT_FALSE(std::filesystem::exists(files.page));
}

}  // namespace
}  // namespace motionsim::testing

// End-to-end runs of `motionsim measure`: on a small synthetic set (with
// ground truth, so the DTW recovery is reported), its text and JSON output,
// and its exit codes for bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_data.h"

namespace motionsim {
namespace {

using testing::run_cli;
using testing::TempDir;

std::string quote(const std::string& s) { return "'" + s + "'"; }

TEST(MeasureCli, SyntheticSetJsonAndText) {
  TempDir dir;
  ASSERT_EQ(
      run_cli("synth --out " + quote(dir.file("takes")) + " --movements 2 --frames 100").exit_code,
      0);
  const testing::CliResult json_run = run_cli("measure " + quote(dir.file("takes")) + " --json");
  ASSERT_EQ(json_run.exit_code, 0) << json_run.err;
  const nlohmann::json json = nlohmann::json::parse(json_run.out);
  EXPECT_EQ(json["takes"], 6);
  ASSERT_EQ(json["joints"].size(), 8u);
  EXPECT_EQ(json["joints"][1]["joint"], "lelbow");
  EXPECT_EQ(json["joints"][1]["rig_joint"], "LeftForeArm");
  EXPECT_EQ(json["joints"][1]["euler_order"], "XZY");
  EXPECT_EQ(json["joints"][1]["axes"]["z"]["locked_takes"], 6);  // the hinge's locked channel
  ASSERT_EQ(json["movements"].size(), 2u);
  EXPECT_EQ(json["movements"][0]["movement"], "Jog");  // name order, as evaluate groups them
  for (const auto& movement : json["movements"]) {
    ASSERT_TRUE(movement["warp_recovery"].is_number());
    EXPECT_GE(movement["warp_recovery"].get<double>(), 0.0);
    EXPECT_LE(movement["warp_recovery"].get<double>(), 1.0);
    EXPECT_GE(movement["length_ratio"].get<double>(), 1.0);
  }
  EXPECT_TRUE(json["summary"]["warp_recovery"].is_number());
  EXPECT_GT(json["summary"]["noise_deg"].get<double>(), 0.0);

  const testing::CliResult text = run_cli("measure " + quote(dir.file("takes")));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("2 movements, 6 takes"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("DTW recovery"), std::string::npos);
  EXPECT_NE(text.out.find("variance share per joint"), std::string::npos);
}

TEST(MeasureCli, ExitCodes) {
  TempDir dir;
  EXPECT_EQ(run_cli("measure " + quote(dir.file("missing"))).exit_code, 2);
  ASSERT_EQ(
      run_cli("synth --out " + quote(dir.file("takes")) + " --movements 1 --takes 2 --frames 40")
          .exit_code,
      0);
  // One movement of two takes: nothing to measure.
  const testing::CliResult too_few = run_cli("measure " + quote(dir.file("takes")));
  EXPECT_EQ(too_few.exit_code, 3) << too_few.err;
  EXPECT_NE(too_few.err.find("motionsim: error:"), std::string::npos) << too_few.err;
  EXPECT_EQ(run_cli("measure " + quote(dir.file("takes")) + " --band -1").exit_code, 1);
  EXPECT_EQ(run_cli("measure").exit_code, 1);
}

}  // namespace
}  // namespace motionsim

// One version everywhere: what `motionsim --version` prints, what an index's
// header records as its writer (created_by, read back by `motionsim index
// info --json`) and the exported CMake package's version
// (motionsimConfigVersion.cmake in the build tree) are all
// motionsim::kVersion, the header generated from project(VERSION). Python's
// __version__ is checked against the CLI in python/tests/test_version.py.

#include "motionsim/version.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "bad_input_support.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

const std::string kExpected = "motionsim " + std::string(kVersion);

TEST(Version, TheHeaderIsProjectVersion) {
  EXPECT_EQ(std::string(kVersion), std::to_string(kVersionMajor) + "." +
                                       std::to_string(kVersionMinor) + "." +
                                       std::to_string(kVersionPatch));
  EXPECT_NE(std::string(kVersion), "unknown");
}

TEST(Version, CliIndexHeaderAndCMakePackageAgree) {
  const CliResult version = run_cli("--version");
  ASSERT_EQ(version.exit_code, 0) << version.err;
  EXPECT_EQ(version.out, kExpected + "\n");

  TempDir dir;
  const std::string take = dir.file("Walk_01.bvh");
  write_text_file(take, cli::paper_rig_bvh(12, "LeftForeArm", 0.3));
  const std::string library = dir.file("lib.msidx");
  const CliResult built = run_cli("index build " + cli::quote(take) + " -o " + cli::quote(library));
  ASSERT_EQ(built.exit_code, 0) << built.err;
  const CliResult info = run_cli("index info " + cli::quote(library) + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["created_by"], kExpected);

  // The build tree's package version file (the CLI is built at the top of
  // the build tree), as find_package(motionsim CONFIG) reads it.
  const std::string package =
      read_text_file(cli_path().parent_path() / "motionsimConfigVersion.cmake");
  std::smatch match;
  ASSERT_TRUE(
      std::regex_search(package, match, std::regex("set\\(PACKAGE_VERSION \"([^\"]*)\"\\)")));
  EXPECT_EQ(match[1].str(), std::string(kVersion));
}

}  // namespace
}  // namespace motionsim::testing

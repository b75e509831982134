// The CLI's documented exit codes, one test per code (README / main.cpp):
// 0 success, 1 usage error, 2 unreadable or invalid input, 3 incompatible
// inputs, 4 output that cannot be written. Every failure prints exactly one
// stderr line beginning `motionsim: error:`.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "bad_input_support.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

using cli::expect_clean_failure;
using cli::quote;

// ---- 0: success ------------------------------------------------------------

TEST(ExitCodes, InfoOnAGoodBvhSucceeds) {
  TempDir dir;
  const std::string good = dir.file("good.bvh");
  write_text_file(good, cli::paper_rig_bvh(12));
  const CliResult result = run_cli("info " + quote(good));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_FALSE(result.out.empty()) << "info must describe the clip on stdout";
  EXPECT_EQ(result.err.find("motionsim: error:"), std::string::npos) << result.err;
}

// ---- 1: usage errors -------------------------------------------------------

TEST(ExitCodes, UnknownSubcommandIsAUsageError) {
  const CliResult result = run_cli("frobnicate");
  expect_clean_failure(result, "", 1);
}

TEST(ExitCodes, NoSubcommandIsAUsageError) {
  const CliResult result = run_cli("");
  expect_clean_failure(result, "", 1);
}

TEST(ExitCodes, UnknownFlagIsAUsageError) {
  TempDir dir;
  const std::string good = dir.file("good.bvh");
  write_text_file(good, cli::paper_rig_bvh(12));
  const CliResult result = run_cli("info " + quote(good) + " --no-such-flag");
  expect_clean_failure(result, "--no-such-flag", 1);
}

TEST(ExitCodes, MissingPositionalArgumentIsAUsageError) {
  const CliResult result = run_cli("info");
  expect_clean_failure(result, "", 1);
}

TEST(ExitCodes, UnknownParameterisationIsAUsageError) {
  TempDir dir;
  const std::string good = dir.file("good.bvh");
  write_text_file(good, cli::paper_rig_bvh(12));
  const CliResult result = run_cli("export " + quote(good) + " --param bogus");
  expect_clean_failure(result, "bogus", 1);
}

TEST(ExitCodes, UnknownWarpIsAUsageError) {
  TempDir dir;
  const std::string a = dir.file("a.bvh");
  const std::string b = dir.file("b.bvh");
  write_text_file(a, cli::paper_rig_bvh(12));
  write_text_file(b, cli::paper_rig_bvh(12, "LeftForeArm", 0.5));
  const CliResult result = run_cli("compare " + quote(a) + " " + quote(b) + " --warp bogus");
  expect_clean_failure(result, "bogus", 1);
}

// ---- 2: unreadable or invalid input ----------------------------------------

TEST(ExitCodes, MissingFileIsInvalidInputNamingTheFile) {
  TempDir dir;
  const std::string missing = dir.file("missing.bvh");
  const CliResult result = run_cli("info " + quote(missing));
  expect_clean_failure(result, missing, 2);
}

TEST(ExitCodes, BrokenBvhHeaderIsInvalidInputNamingFileAndLine) {
  TempDir dir;
  const std::string broken = dir.file("broken.bvh");
  // Line 5 names a channel that does not exist.
  write_text_file(broken,
                  "HIERARCHY\n"
                  "ROOT Hips\n"
                  "{\n"
                  "  OFFSET 0 0 0\n"
                  "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Wrotation\n"
                  "}\n"
                  "MOTION\n"
                  "Frames: 1\n"
                  "Frame Time: 0.01\n"
                  "0 0 0 0 0 0\n");
  const CliResult result = run_cli("info " + quote(broken));
  expect_clean_failure(result, broken + ":5:", 2);
}

TEST(ExitCodes, BrokenBvhMotionValueIsInvalidInputNamingFileAndLine) {
  TempDir dir;
  const std::string broken = dir.file("broken_value.bvh");
  std::string text = cli::paper_rig_bvh(3);
  // The last data line: replace its first value by a word. Its line number
  // is the count of newlines before it plus one.
  const std::size_t last_line_start = text.rfind('\n', text.size() - 2) + 1;
  const int line =
      static_cast<int>(std::count(text.begin(), text.begin() + last_line_start, '\n')) + 1;
  const std::size_t first_space = text.find(' ', last_line_start);
  text.replace(last_line_start, first_space - last_line_start, "twelve");
  write_text_file(broken, text);
  const CliResult result = run_cli("info " + quote(broken));
  expect_clean_failure(result, broken + ":" + std::to_string(line) + ":", 2);
}

// ---- 3: incompatible inputs ------------------------------------------------

TEST(ExitCodes, CompareWithARigLackingAPaperJointIsIncompatible) {
  TempDir dir;
  const std::string full = dir.file("full.bvh");
  const std::string lacking = dir.file("no_left_elbow.bvh");
  write_text_file(full, cli::paper_rig_bvh(12));
  write_text_file(lacking, cli::paper_rig_bvh(12, "LeftHand"));
  const CliResult result = run_cli("compare " + quote(full) + " " + quote(lacking));
  expect_clean_failure(result, "no_left_elbow.bvh", 3);
  EXPECT_NE(result.err.find("lelbow"), std::string::npos)
      << "must say which paper joint is missing: " << result.err;
  // The library's error names the field that resolves it (joint_map); the
  // CLI words it as its flag, first.
  EXPECT_NE(result.err.find("motionsim: error: --joint-map: "), std::string::npos) << result.err;
}

// ---- 4: output that cannot be written --------------------------------------

TEST(ExitCodes, ExportIntoAMissingDirectoryIsAnOutputError) {
  TempDir dir;
  const std::string good = dir.file("good.bvh");
  write_text_file(good, cli::paper_rig_bvh(12));
  const std::string out = dir.file("no_such_dir/out.csv");
  const CliResult result = run_cli("export " + quote(good) + " --param euler -o " + quote(out));
  expect_clean_failure(result, "out.csv", 4);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "no_such_dir"));
}

TEST(ExitCodes, AlignIntoAMissingDirectoryIsAnOutputError) {
  TempDir dir;
  const std::string a = dir.file("a.bvh");
  const std::string b = dir.file("b.bvh");
  write_text_file(a, cli::paper_rig_bvh(12));
  write_text_file(b, cli::paper_rig_bvh(14, "LeftForeArm", 0.5));
  const std::string out = dir.file("no_such_dir/aligned.bvh");
  const CliResult result = run_cli("align " + quote(a) + " " + quote(b) + " -o " + quote(out));
  expect_clean_failure(result, "aligned.bvh", 4);
}

// ---- The flag of the field at fault ----------------------------------------
// The library speaks of request fields (k, band, threads, movements); the CLI
// puts the field's flag first, from its one field-to-flag table.

TEST(ExitCodes, ALibraryErrorAboutAFieldIsPrefixedByItsFlag) {
  TempDir dir;
  const std::string a = dir.file("a.bvh");
  const std::string b = dir.file("b.bvh");
  write_text_file(a, cli::paper_rig_bvh(12));
  write_text_file(b, cli::paper_rig_bvh(40, "LeftForeArm", 0.5));
  // A band too narrow to connect 12 and 40 frames: the DTW's own refusal.
  const CliResult narrow = run_cli("align " + quote(a) + " " + quote(b) + " -o " +
                                   quote(dir.file("out.bvh")) + " --band 0.01");
  expect_clean_failure(narrow, "--band: DTW band ", 1);
  EXPECT_NE(narrow.err.find("use a band of"), std::string::npos) << narrow.err;
  // The thread limit's refusal, before any work.
  const CliResult threads = run_cli("evaluate " + quote(dir.path().string()) + " --threads -1");
  expect_clean_failure(threads, "--threads: threads must be 0 (all cores) or more, got -1", 1);
}

TEST(ExitCodes, RequestProblemsArePrefixedByTheirFlags) {
  TempDir dir;
  // The synth module's checks speak of fields; the CLI names the flags.
  const CliResult movements = run_cli("synth --out " + quote(dir.file("out")) + " --movements 0");
  expect_clean_failure(movements, "--movements: movements must be 1..", 1);
  const CliResult sequence = run_cli("synth --out " + quote(dir.file("out")) + " --sequence 5");
  expect_clean_failure(sequence, "--sequence: sequence_frames must be 10..", 1);
  // evaluate's own request: every problem with its flag.
  const CliResult takes = run_cli("evaluate " + quote(dir.path().string()) + " --max-takes 2");
  expect_clean_failure(takes, "--max-takes: max_takes must be 0 (every take) or at least 3", 1);
}

// `motionsim serve` runs motionsim-serve from motionsim's own folder; a
// motionsim without it beside says so in one line naming the missing file
// (2: not found), before touching the index.
TEST(ExitCodes, ServeWithoutItsServerExecutableNamesIt) {
  TempDir dir;
  const std::string lone = dir.file("motionsim");
  std::filesystem::copy_file(cli_path(), lone);
  ASSERT_TRUE(std::filesystem::exists(cli_path().parent_path() / "motionsim-serve"))
      << "the build puts motionsim-serve beside motionsim";
  const std::string err = dir.file("stderr");
  const int status = std::system(("'" + lone + "' serve " + quote(dir.file("library.msidx")) +
                                  " </dev/null >/dev/null 2>'" + err + "'")
                                     .c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.err = read_text_file(err);
  expect_clean_failure(result, dir.file("motionsim-serve") + ": not found", 2);
}

}  // namespace
}  // namespace motionsim::testing

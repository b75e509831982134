// Every command against bad inputs: empty, truncated, binary garbage, a
// directory instead of a file, absurd declared sizes, mismatched rigs, and
// outputs that would overwrite an input. Each run must fail with a documented
// code, print exactly one `motionsim: error:` line naming the file, print
// nothing on stdout and leave no (partial) output file behind.

#include <gtest/gtest.h>

#include <cctype>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <string>
#include <tuple>
#include <vector>

#include "bad_input_support.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

namespace fs = std::filesystem;
using cli::dir_entries;
using cli::expect_clean_failure;
using cli::quote;

// Deterministic binary junk with NULs, control bytes and high bytes (a
// linear congruential generator, so a failure reproduces).
std::string binary_garbage(std::size_t size, std::uint32_t seed) {
  std::string out(size, '\0');
  std::uint32_t state = seed;
  for (char& c : out) {
    state = state * 1664525u + 1013904223u;
    c = static_cast<char>(state >> 24);
  }
  return out;
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
}

// ---- the bad files -----------------------------------------------------------

struct BadFile {
  const char* name;  // file name, also what the error line must contain
  std::string (*make)();
};

std::string empty_text() { return {}; }
std::string whitespace_only() { return "  \n\t\r\n\n"; }
std::string truncated_in_hierarchy() {
  const std::string full = cli::paper_rig_bvh(12);
  return full.substr(0, full.find("JOINT RightArm") + 9);  // cut inside a joint name
}
std::string truncated_before_motion() {
  const std::string full = cli::paper_rig_bvh(12);
  return full.substr(0, full.find("MOTION"));
}
std::string truncated_in_frames() {
  // 12 frames declared, the file stops in the middle of the 7th.
  const std::string full = cli::paper_rig_bvh(12);
  std::size_t at = full.find("Frame Time:");
  for (int line = 0; line < 7; ++line) at = full.find('\n', at + 1);
  return full.substr(0, at + 20);
}
std::string garbage_bvh() { return binary_garbage(4096, 7); }
std::string garbage_fbx() { return binary_garbage(4096, 11); }
std::string fbx_header_then_garbage() {
  // The binary FBX magic and version 7500, then junk where the node records
  // belong.
  std::string text("Kaydara FBX Binary  \0\x1a\0", 23);
  text += std::string("\x4c\x1d\0\0", 4);
  return text + binary_garbage(2048, 13);
}
std::string bvh_text_named_fbx() { return cli::paper_rig_bvh(4); }
std::string nul_in_bvh() {
  std::string text = cli::paper_rig_bvh(4);
  text[text.find("OFFSET") + 3] = '\0';
  return text;
}

const BadFile kBadFiles[] = {
    {"empty.bvh", empty_text},
    {"empty.fbx", empty_text},
    {"whitespace.bvh", whitespace_only},
    {"cut_in_hierarchy.bvh", truncated_in_hierarchy},
    {"cut_before_motion.bvh", truncated_before_motion},
    {"cut_in_frames.bvh", truncated_in_frames},
    {"garbage.bvh", garbage_bvh},
    {"garbage.fbx", garbage_fbx},
    {"fbx_header_garbage.fbx", fbx_header_then_garbage},
    {"text_not_fbx.fbx", bvh_text_named_fbx},
    {"nul_byte.bvh", nul_in_bvh},
    {"take.bvh", nullptr},  // a directory
    {"unsupported.txt", bvh_text_named_fbx},
    {"missing.bvh", nullptr},  // never created
};

// ---- the commands --------------------------------------------------------------

// {bad}: the bad file; {good}, {good2}: valid clips of the same rig; {out}:
// an output file in a separate, initially empty folder {outdir}.
struct CommandForm {
  const char* label;
  const char* args;
};

const CommandForm kCommandForms[] = {
    {"info", "info {bad}"},
    {"info_json", "info {bad} --json"},
    {"export_file", "export {bad} --param euler -o {out}"},
    {"export_stdout", "export {bad} --param quaternion"},
    {"compare_first", "compare {bad} {good}"},
    {"compare_second", "compare {good} {bad} --json"},
    {"align_input", "align {bad} {good} -o {out}"},
    {"align_target", "align {good} {bad} -o {out} --path {outdir}/path.csv"},
    {"view_first", "view {bad} {good} -o {out}"},
    {"view_second", "view {good} {bad} -o {out} --json"},
    // evaluate needs two movements of three takes: the bad file is the third
    // take of the second movement (Run_03 with the bad file's extension).
    {"evaluate", "evaluate {takes} {bad} --report {outdir}/report"},
    // Nothing else to index: the build fails instead of skipping the file.
    {"index_build", "index build {bad} -o {out}"},
    // {lib}: a valid library of {good}; nothing new can be added.
    {"index_add", "index add {lib} {bad} -o {out}"},
};

class BadInput : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(BadInput, FailsCleanlyNamingTheFile) {
  const BadFile& bad = kBadFiles[std::get<0>(GetParam())];
  const CommandForm& form = kCommandForms[std::get<1>(GetParam())];
  TempDir inputs;
  TempDir outputs;
  const std::string good = inputs.file("Walk_01.bvh");
  const std::string good2 = inputs.file("Walk_02.bvh");
  write_text_file(good, cli::paper_rig_bvh(16));
  write_text_file(good2, cli::paper_rig_bvh(18, "LeftForeArm", 0.4));
  const bool evaluate = std::string(form.label) == "evaluate";
  std::string takes;
  if (evaluate) {
    const char* names[] = {"Walk_01.bvh", "Walk_02.bvh", "Walk_03.bvh", "Run_01.bvh", "Run_02.bvh"};
    for (int i = 0; i < 5; ++i) {
      write_text_file(inputs.file(names[i]),
                      cli::paper_rig_bvh(16 + i, "LeftForeArm", i < 3 ? 0.1 * i : 1.0 + 0.1 * i));
      takes += (i > 0 ? " " : "") + quote(inputs.file(names[i]));
    }
  }
  const std::string bad_name =
      evaluate ? "Run_03" + fs::path(bad.name).extension().string() : bad.name;
  const std::string bad_path = inputs.file(bad_name);
  if (bad.make != nullptr) {
    write_text_file(bad_path, bad.make());
  } else if (std::string(bad.name) != "missing.bvh") {
    fs::create_directory(bad_path);
  }

  std::string args = form.args;
  if (args.find("{lib}") != std::string::npos) {
    const std::string library = inputs.file("lib.msidx");
    ASSERT_EQ(run_cli("index build " + quote(good) + " -o " + quote(library)).exit_code, 0);
    replace_all(args, "{lib}", quote(library));
  }
  replace_all(args, "{bad}", quote(bad_path));
  replace_all(args, "{takes}", takes);
  replace_all(args, "{good2}", quote(good2));
  replace_all(args, "{good}", quote(good));
  replace_all(args, "{out}", quote(outputs.file("out.file")));
  replace_all(args, "{outdir}", outputs.path().string());
  const CliResult result = run_cli(args);
  SCOPED_TRACE("motionsim " + args);
  // evaluate also takes folders of takes, so a folder it finds empty may be
  // reported as a usage error rather than invalid input.
  const bool evaluate_of_folder = evaluate && bad.make == nullptr;
  expect_clean_failure(result, bad_name, evaluate_of_folder ? 0 : 2);
  EXPECT_TRUE(dir_entries(outputs.path()).empty()) << "a failed run left output behind";
}

std::string bad_input_name(const ::testing::TestParamInfo<std::tuple<int, int>>& param_info) {
  std::string name = std::string(kCommandForms[std::get<1>(param_info.param)].label) + "_" +
                     kBadFiles[std::get<0>(param_info.param)].name;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(
    AllCommands, BadInput,
    ::testing::Combine(::testing::Range(0, static_cast<int>(std::size(kBadFiles))),
                       ::testing::Range(0, static_cast<int>(std::size(kCommandForms)))),
    bad_input_name);

// ---- absurd declared sizes: refused before allocating ---------------------------

struct HugeCase {
  const char* name;
  std::string (*make)();
};

const HugeCase kHugeCases[] = {
    {"frames_1e12", [] { return cli::huge_frame_count_bvh("1000000000000"); }},
    {"frames_int_max", [] { return cli::huge_frame_count_bvh("2147483647"); }},
    {"frames_2e9", [] { return cli::huge_frame_count_bvh("2000000000"); }},
    {"frames_50e6", [] { return cli::huge_frame_count_bvh("50000000"); }},
    {"frames_negative", [] { return cli::huge_frame_count_bvh("-1"); }},
    {"frames_exponent", [] { return cli::huge_frame_count_bvh("1e15"); }},
    {"channels_2e9",
     [] {
       std::string text = cli::paper_rig_bvh(2);
       const std::size_t at = text.find("CHANNELS 3");
       text.replace(at, 10, "CHANNELS 2000000000");
       return text;
     }},
    {"frame_time_zero",
     [] {
       std::string text = cli::paper_rig_bvh(2);
       replace_all(text, "Frame Time: 0.0083333333", "Frame Time: 0");
       return text;
     }},
    {"frame_time_nan",
     [] {
       std::string text = cli::paper_rig_bvh(2);
       replace_all(text, "Frame Time: 0.0083333333", "Frame Time: nan");
       return text;
     }},
};

class HugeDeclaration : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(HugeDeclaration, IsRefusedWithinMemoryAndCpuLimits) {
  const HugeCase& huge = kHugeCases[std::get<0>(GetParam())];
  TempDir inputs;
  TempDir outputs;
  const std::string good = inputs.file("good.bvh");
  write_text_file(good, cli::paper_rig_bvh(16));
  const std::string bad = inputs.file(std::string(huge.name) + ".bvh");
  write_text_file(bad, huge.make());
  const char* forms[] = {"info {bad}", "export {bad} --param position -o {out}",
                         "compare {good} {bad}", "align {bad} {good} -o {out}"};
  std::string args = forms[std::get<1>(GetParam())];
  replace_all(args, "{bad}", quote(bad));
  replace_all(args, "{good}", quote(good));
  replace_all(args, "{out}", quote(outputs.file("out.file")));
  SCOPED_TRACE("motionsim " + args + "  (under ulimit)");
  const CliResult result = cli::run_cli_limited(args);
  expect_clean_failure(result, huge.name, 2);
  EXPECT_TRUE(dir_entries(outputs.path()).empty());
}

std::string huge_name(const ::testing::TestParamInfo<std::tuple<int, int>>& param_info) {
  return std::string(kHugeCases[std::get<0>(param_info.param)].name) + "_form" +
         std::to_string(std::get<1>(param_info.param));
}

INSTANTIATE_TEST_SUITE_P(
    Loaders, HugeDeclaration,
    ::testing::Combine(::testing::Range(0, static_cast<int>(std::size(kHugeCases))),
                       ::testing::Range(0, 4)),
    huge_name);

// A hierarchy nested 100,000 deep: a recursive parser would overflow its
// stack. Accepting it is allowed, crashing is not.
TEST(BadInputDeep, DeeplyNestedHierarchyDoesNotCrash) {
  TempDir dir;
  const std::string deep = dir.file("deep.bvh");
  constexpr int kDepth = 100000;
  std::string text =
      "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
  for (int i = 1; i < kDepth; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
  text += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int i = 1; i < kDepth; ++i) text += "}\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0\n";
  write_text_file(deep, text);
  const CliResult result = cli::run_cli_limited("info " + quote(deep));
  if (result.exit_code == 0) {
    EXPECT_FALSE(result.out.empty());
  } else {
    expect_clean_failure(result, "deep.bvh");
  }
}

// ---- mismatched inputs ------------------------------------------------------------

class Mismatched : public ::testing::Test {
 protected:
  void SetUp() override {
    write_text_file(full_, cli::paper_rig_bvh(16));
    write_text_file(full2_, cli::paper_rig_bvh(18, "LeftForeArm", 0.4));
    write_text_file(lacking_, cli::paper_rig_bvh(16, "LeftHand"));
    write_text_file(no_frames_, cli::paper_rig_bvh(0));
  }
  TempDir inputs_;
  TempDir outputs_;
  std::string full_ = inputs_.file("Walk_01.bvh");
  std::string full2_ = inputs_.file("Walk_02.bvh");
  std::string lacking_ = inputs_.file("Walk_03.bvh");
  std::string no_frames_ = inputs_.file("no_frames.bvh");
  std::string out_ = outputs_.file("out.bvh");
};

TEST_F(Mismatched, AlignWithARigLackingAPaperJointIsIncompatible) {
  const CliResult result =
      run_cli("align " + quote(full_) + " " + quote(lacking_) + " -o " + quote(out_));
  expect_clean_failure(result, "Walk_03.bvh", 3);
  EXPECT_TRUE(dir_entries(outputs_.path()).empty());
}

TEST_F(Mismatched, EvaluateWithARigLackingAPaperJointIsIncompatible) {
  std::string args = "evaluate " + quote(full_) + " " + quote(full2_) + " " + quote(lacking_);
  for (int i = 1; i <= 3; ++i) {
    const std::string run = inputs_.file("Run_0" + std::to_string(i) + ".bvh");
    write_text_file(run, cli::paper_rig_bvh(16 + i, "LeftForeArm", 1.0 + 0.1 * i));
    args += " " + quote(run);
  }
  const CliResult result = run_cli(args + " --report " + quote(outputs_.file("report")));
  expect_clean_failure(result, "Walk_03.bvh", 3);
  EXPECT_TRUE(dir_entries(outputs_.path()).empty());
}

TEST_F(Mismatched, ExportOfExplicitJointsMissingOnTheRigIsIncompatible) {
  const CliResult result =
      run_cli("export " + quote(full_) + " --param euler --joints NoSuchJoint -o " + quote(out_));
  expect_clean_failure(result, "NoSuchJoint", 3);
  EXPECT_TRUE(dir_entries(outputs_.path()).empty());
}

TEST_F(Mismatched, CompareWithAClipWithoutFramesFails) {
  const CliResult result = run_cli("compare " + quote(full_) + " " + quote(no_frames_));
  expect_clean_failure(result, "no_frames.bvh");
}

TEST_F(Mismatched, AlignToAClipWithoutFramesFails) {
  const CliResult result =
      run_cli("align " + quote(full_) + " " + quote(no_frames_) + " -o " + quote(out_));
  expect_clean_failure(result, "no_frames.bvh");
  EXPECT_TRUE(dir_entries(outputs_.path()).empty());
}

TEST_F(Mismatched, BrokenJointMapIsInvalidInputNamingFileAndLine) {
  const std::string map = inputs_.file("map.csv");
  write_text_file(map, "paper_joint,rig_joint\nlelbow,LeftForeArm\nelbow,LeftForeArm\n");
  const CliResult result =
      run_cli("compare " + quote(full_) + " " + quote(full2_) + " --joint-map " + quote(map));
  expect_clean_failure(result, map + ":3:", 2);
}

// ---- outputs that would overwrite an input ----------------------------------------

class OverwriteInput : public ::testing::Test {
 protected:
  void SetUp() override {
    write_text_file(input_, cli::paper_rig_bvh(16));
    write_text_file(target_, cli::paper_rig_bvh(20, "LeftForeArm", 0.4));
    input_bytes_ = read_text_file(input_);
    target_bytes_ = read_text_file(target_);
  }
  void expect_inputs_untouched() {
    EXPECT_EQ(read_text_file(input_), input_bytes_) << "the input was modified";
    EXPECT_EQ(read_text_file(target_), target_bytes_) << "the target was modified";
    EXPECT_EQ(dir_entries(dir_.path()), (std::vector<std::string>{"Walk_01.bvh", "Walk_02.bvh"}))
        << "a temporary or extra file was left behind";
  }
  TempDir dir_;
  std::string input_ = dir_.file("Walk_01.bvh");
  std::string target_ = dir_.file("Walk_02.bvh");
  std::string input_bytes_;
  std::string target_bytes_;
};

TEST_F(OverwriteInput, ExportOntoItsInputIsRefused) {
  const CliResult result =
      run_cli("export " + quote(input_) + " --param euler -o " + quote(input_));
  expect_clean_failure(result, "Walk_01.bvh");
  expect_inputs_untouched();
}

TEST_F(OverwriteInput, ExportOntoItsInputSpelledDifferentlyIsRefused) {
  const std::string other_spelling = (dir_.path() / "." / "Walk_01.bvh").string();
  const CliResult result =
      run_cli("export " + quote(input_) + " --param euler -o " + quote(other_spelling));
  expect_clean_failure(result, "Walk_01.bvh");
  expect_inputs_untouched();
}

TEST_F(OverwriteInput, AlignOntoItsInputIsRefused) {
  const CliResult result =
      run_cli("align " + quote(input_) + " " + quote(target_) + " -o " + quote(input_));
  expect_clean_failure(result, "Walk_01.bvh");
  expect_inputs_untouched();
}

TEST_F(OverwriteInput, AlignOntoItsTargetIsRefused) {
  const CliResult result =
      run_cli("align " + quote(input_) + " " + quote(target_) + " -o " + quote(target_));
  expect_clean_failure(result, "Walk_02.bvh");
  expect_inputs_untouched();
}

TEST_F(OverwriteInput, AlignPathOntoAnInputIsRefused) {
  const std::string out = dir_.file("aligned.bvh");
  const CliResult result = run_cli("align " + quote(input_) + " " + quote(target_) + " -o " +
                                   quote(out) + " --path " + quote(target_));
  expect_clean_failure(result, "Walk_02.bvh");
  expect_inputs_untouched();
}

TEST_F(OverwriteInput, EvaluateReportOntoAnInputFileIsRefused) {
  const CliResult result =
      run_cli("evaluate " + quote(input_) + " " + quote(target_) + " --report " + quote(input_));
  expect_clean_failure(result, "Walk_01.bvh");
  expect_inputs_untouched();
}

TEST(EvaluateReport, OntoAFileIsRefusedBeforeTheEvaluationRuns) {
  // A report folder that is a file: one error line naming it and exit 4,
  // and no evaluation first (its summary line would be on stderr too).
  TempDir dir;
  const std::string takes = dir.file("takes");
  ASSERT_EQ(
      run_cli("synth --out " + quote(takes) + " --movements 2 --takes 3 --frames 40").exit_code, 0);
  const std::string not_a_folder = dir.file("report.txt");
  write_text_file(not_a_folder, "keep me\n");
  const CliResult result =
      run_cli("evaluate " + quote(takes) + " --bootstrap 10 --report " + quote(not_a_folder));
  expect_clean_failure(result, "report.txt", 4);
  EXPECT_EQ(read_text_file(not_a_folder), "keep me\n");
}

// ---- synth: no input files, so its bad input is its flags and its output ----------

struct SynthCase {
  const char* label;
  const char* flags;  // appended after --out {out}
  const char* must_name;
};

const SynthCase kSynthCases[] = {
    {"negative_frames", "--frames -5", "frames"},
    {"zero_frames", "--frames 0", "frames"},
    {"huge_frames", "--frames 1000000000000", "frames"},
    {"absurd_frames", "--frames 2000000000", "frames"},
    {"zero_movements", "--movements 0", "movements"},
    {"negative_takes", "--takes -1", "takes"},
    {"nan_fps", "--fps nan", "fps"},
    {"zero_fps", "--fps 0", "fps"},
    {"inf_fps", "--fps inf", "fps"},
    {"word_seed", "--seed twelve", "seed"},
};

class SynthBadFlags : public ::testing::TestWithParam<int> {};

TEST_P(SynthBadFlags, AreRefusedBeforeWriting) {
  const SynthCase& c = kSynthCases[GetParam()];
  TempDir dir;
  const std::string out = dir.file("synth_out");
  SCOPED_TRACE(std::string("synth --out DIR ") + c.flags);
  const CliResult result = cli::run_cli_limited("synth --out " + quote(out) + " " + c.flags);
  expect_clean_failure(result, c.must_name);
  EXPECT_FALSE(fs::exists(out))
      << "synth created its output folder although its flags were refused";
}

std::string synth_name(const ::testing::TestParamInfo<int>& param_info) {
  return kSynthCases[param_info.param].label;
}

INSTANTIATE_TEST_SUITE_P(Flags, SynthBadFlags,
                         ::testing::Range(0, static_cast<int>(std::size(kSynthCases))), synth_name);

TEST(SynthBadOutput, MissingOutIsAUsageError) {
  const CliResult result = run_cli("synth --frames 30");
  expect_clean_failure(result, "out", 1);
}

TEST(SynthBadOutput, OutOntoARegularFileIsAnOutputError) {
  TempDir dir;
  const std::string file = dir.file("taken");
  write_text_file(file, "keep me\n");
  const CliResult result =
      run_cli("synth --out " + quote(file) + " --movements 1 --takes 1 --frames 30");
  expect_clean_failure(result, "taken", 4);
  EXPECT_EQ(read_text_file(file), "keep me\n");
}

TEST(SynthBadOutput, OutBelowARegularFileIsAnOutputError) {
  TempDir dir;
  const std::string file = dir.file("taken");
  write_text_file(file, "keep me\n");
  const CliResult result =
      run_cli("synth --out " + quote(file + "/sub") + " --movements 1 --takes 1 --frames 30");
  expect_clean_failure(result, "taken", 4);
  EXPECT_EQ(read_text_file(file), "keep me\n");
}

// ---- evaluate: paths that hold no takes ---------------------------------------------

TEST(EvaluateBadPaths, NoPathsIsAUsageError) {
  const CliResult result = run_cli("evaluate");
  expect_clean_failure(result, "", 1);
}

TEST(EvaluateBadPaths, EmptyDirectoryFailsNamingIt) {
  TempDir dir;
  const fs::path empty = dir.path() / "nothing_here";
  fs::create_directory(empty);
  const CliResult result = run_cli("evaluate " + quote(empty.string()));
  expect_clean_failure(result, "nothing_here");
}

TEST(EvaluateBadPaths, DirectoryWithABrokenTakeFailsNamingTheTake) {
  TempDir dir;
  write_text_file(dir.path() / "Walk_01.bvh", cli::paper_rig_bvh(16));
  write_text_file(dir.path() / "Walk_02.bvh", cli::paper_rig_bvh(18, "LeftForeArm", 0.4));
  write_text_file(dir.path() / "Walk_03.bvh", truncated_in_frames());
  for (int i = 1; i <= 3; ++i) {
    write_text_file(dir.path() / ("Run_0" + std::to_string(i) + ".bvh"),
                    cli::paper_rig_bvh(16 + i, "LeftForeArm", 1.0 + 0.1 * i));
  }
  const CliResult result = run_cli("evaluate " + quote(dir.path().string()));
  expect_clean_failure(result, "Walk_03.bvh", 2);
}

// ---- real FBX takes, truncated (read from the shared data, never copied in) -------

TEST(BadInputFbx, TruncatedRealTakesFailCleanly) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const std::vector<fs::path> takes = bcu_fbx_files();
  ASSERT_FALSE(takes.empty());
  const std::string bytes = read_text_file(takes.front());
  TempDir dir;
  // Cut points: inside the header, inside the first node records, mid-file,
  // and just before the footer.
  const std::size_t cuts[] = {10, 27, 200, 4096, bytes.size() / 2, bytes.size() - 200};
  for (std::size_t cut : cuts) {
    const std::string name = "cut_at_" + std::to_string(cut) + ".fbx";
    write_text_file(dir.path() / name, bytes.substr(0, cut));
    SCOPED_TRACE(name);
    const CliResult result = cli::run_cli_limited("info " + quote(dir.file(name)));
    expect_clean_failure(result, name, 2);
  }
}

TEST(BadInputFbx, RealTakeWithCorruptedBytesFailsCleanlyOrLoads) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const std::vector<fs::path> takes = bcu_fbx_files();
  ASSERT_FALSE(takes.empty());
  std::string bytes = read_text_file(takes.front());
  // Overwrite every 997th byte past the header with 0xff: counts, lengths
  // and offsets turn huge. A reader may still succeed if only payload was
  // hit; it may never crash or attempt a huge allocation.
  for (std::size_t i = 27; i < bytes.size(); i += 997) bytes[i] = static_cast<char>(0xff);
  TempDir dir;
  write_text_file(dir.path() / "corrupted.fbx", bytes);
  const CliResult result = cli::run_cli_limited("info " + quote(dir.file("corrupted.fbx")));
  if (result.exit_code != 0) expect_clean_failure(result, "corrupted.fbx", 2);
}

}  // namespace
}  // namespace motionsim::testing

namespace motionsim::testing {
namespace {

// Every input the fuzzers ever crashed on, through the CLI: a clean failure
// or a success, never a signal.
TEST(BadInputFuzzRegressions, InfoOnEveryRegressionFileFailsCleanlyOrLoads) {
  TempDir dir;
  int replayed = 0;
  for (const char* target : {"fuzz_bvh", "fuzz_fbx"}) {
    const fs::path folder = source_dir() / "fuzz" / "regressions" / target;
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) continue;
    for (const auto& entry : fs::directory_iterator(folder)) {
      const std::string name = entry.path().filename().string();
      if (!entry.is_regular_file() || name[0] == '.') continue;
      // The CLI picks the reader by extension.
      const std::string extension = std::string(target) == "fuzz_bvh" ? ".bvh" : ".fbx";
      const fs::path copy = dir.path() / (entry.path().stem().string() + extension);
      fs::copy_file(entry.path(), copy, fs::copy_options::overwrite_existing);
      SCOPED_TRACE(entry.path().string());
      const CliResult result = cli::run_cli_limited("info " + quote(copy.string()));
      if (result.exit_code != 0) expect_clean_failure(result, copy.filename().string(), 2);
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 0) << "fuzz/regressions holds no files";
}

}  // namespace
}  // namespace motionsim::testing

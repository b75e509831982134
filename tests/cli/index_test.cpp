// `motionsim index build|add|info` end to end: output, exit codes, skipped
// files, and every refusal (one `motionsim: error:` line naming the file,
// nothing on stdout, no output file left behind).

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "bad_input_support.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

namespace fs = std::filesystem;
using cli::dir_entries;
using cli::expect_clean_failure;
using cli::quote;

// A folder of valid takes (Walk_01..03) and an empty output folder.
class IndexCli : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int n = 1; n <= 3; ++n) {
      write_text_file(take(n), cli::paper_rig_bvh(12 + n, "LeftForeArm", 0.3 * n));
    }
  }
  std::string take(int n) const { return inputs_.file("Walk_0" + std::to_string(n) + ".bvh"); }
  std::string out(const std::string& name = "lib.msidx") const { return outputs_.file(name); }
  // Builds a library of the three takes; returns its path.
  std::string build_library() {
    const CliResult result =
        run_cli("index build " + quote(inputs_.path().string()) + " -o " + quote(out()));
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return out();
  }
  TempDir inputs_;
  TempDir outputs_;
};

TEST_F(IndexCli, BuildWritesTheIndexAndSaysSo) {
  const CliResult result =
      run_cli("index build " + quote(inputs_.path().string()) + " -o " + quote(out()));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("wrote " + out() + ": 3 clips"), std::string::npos) << result.out;
  EXPECT_TRUE(result.err.empty()) << result.err;
  EXPECT_EQ(dir_entries(outputs_.path()), std::vector<std::string>{"lib.msidx"});
}

TEST_F(IndexCli, BuildJson) {
  const CliResult result = run_cli("index build " + quote(take(1)) + " " + quote(take(2)) + " -o " +
                                   quote(out()) + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["index"], out());
  EXPECT_EQ(json["files"], 2);
  EXPECT_EQ(json["clips"], 2);
  EXPECT_EQ(json["clips_added"], 2);
  EXPECT_TRUE(json["skipped"].empty());
  EXPECT_EQ(json["bytes"], fs::file_size(out()));
}

TEST_F(IndexCli, SkippedFilesAreNamedTheIndexIsWrittenAndTheExitCodeIs2) {
  write_text_file(inputs_.file("Broken_01.bvh"), "HIERARCHY\nROOT Hips\n");
  write_text_file(inputs_.file("NoElbow_01.bvh"), cli::paper_rig_bvh(10, "LeftHand"));
  const CliResult result =
      run_cli("index build " + quote(inputs_.path().string()) + " -o " + quote(out()) + " --json");
  EXPECT_EQ(result.exit_code, 2) << result.err;
  const std::vector<std::string> lines = cli::split_lines(result.err);
  ASSERT_EQ(lines.size(), 3u) << result.err;
  EXPECT_EQ(lines[0].rfind("motionsim: warning: skipped " + inputs_.file("Broken_01.bvh"), 0), 0u)
      << lines[0];
  EXPECT_EQ(lines[1].rfind("motionsim: warning: skipped " + inputs_.file("NoElbow_01.bvh"), 0), 0u)
      << lines[1];
  EXPECT_EQ(lines[2],
            "motionsim: warning: 2 of 5 files skipped (see above); the index holds the others");
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["clips"], 3);
  ASSERT_EQ(json["skipped"].size(), 2u);
  EXPECT_EQ(json["skipped"][0]["path"], inputs_.file("Broken_01.bvh"));
  EXPECT_EQ(json["skipped"][0]["code"], 2);
  EXPECT_EQ(json["skipped"][1]["code"], 3);
  EXPECT_EQ(run_cli("index info " + quote(out())).exit_code, 0);
}

TEST_F(IndexCli, InfoDescribesTheLibrary) {
  const std::string library = build_library();
  const CliResult text = run_cli("index info " + quote(library) + " --clips");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("clips      3"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("frames     42 (13 to 15 per clip)"), std::string::npos) << text.out;
  EXPECT_NE(
      text.out.find("joints     8: lshoulder, lelbow, lhip, lknee, rshoulder, relbow, rhip, rknee"),
      std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find(take(2)), std::string::npos) << text.out;

  const CliResult result = run_cli("index info " + quote(library) + " --json --verify");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["index"], library);
  EXPECT_EQ(json["format_version"], 2);
  EXPECT_EQ(json["clip_count"], 3);
  EXPECT_EQ(json["frames"], 13 + 14 + 15);
  EXPECT_EQ(json["joint_count"], 8);
  EXPECT_EQ(json["joint_selection"], "paper");
  EXPECT_EQ(json["bytes"], fs::file_size(library));
  EXPECT_EQ(json["verified"], true);
  ASSERT_EQ(json["clips"].size(), 3u);
  EXPECT_EQ(json["clips"][0]["name"], "Walk_01");
  EXPECT_EQ(json["clips"][0]["path"], take(1));
  EXPECT_EQ(json["clips"][0]["frames"], 13);
  // Frame Time 0.0083333333: 12 frame intervals of that length.
  EXPECT_DOUBLE_EQ(json["clips"][0]["fps"].get<double>(), 1.0 / 0.0083333333);
  EXPECT_NEAR(json["clips"][0]["duration_s"].get<double>(), 12 * 0.0083333333, 1e-12);

  // The sections tile the file after the header: their bytes add up to less
  // than the file, each has a bytes-per-frame figure over the 42 frames, and
  // the clip data is the one checked per clip (the text says the same).
  ASSERT_FALSE(json["sections"].empty());
  std::uint64_t section_bytes = 0;
  bool per_clip = false;
  for (const nlohmann::json& section : json["sections"]) {
    const std::uint64_t bytes = section["bytes"].get<std::uint64_t>();
    section_bytes += bytes;
    EXPECT_DOUBLE_EQ(section["bytes_per_frame"].get<double>(), static_cast<double>(bytes) / 42.0);
    if (!section["checked_on_open"].get<bool>()) per_clip = true;
  }
  EXPECT_LE(section_bytes, fs::file_size(library));
  EXPECT_TRUE(per_clip);
  EXPECT_NE(text.out.find("clip data: "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("B/frame, checked per clip part on first use"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("B/frame, checked per array on first use"), std::string::npos)
      << text.out;
}

TEST_F(IndexCli, AddAppendsInPlaceAndReportsDuplicates) {
  const std::string library = build_library();
  write_text_file(inputs_.file("Run_01.bvh"), cli::paper_rig_bvh(20, "LeftForeArm", 2.0));
  const CliResult result =
      run_cli("index add " + quote(library) + " " + quote(inputs_.path().string()));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("4 clips (3 kept, 1 added)"), std::string::npos) << result.out;
  EXPECT_NE(result.err.find("3 of the files are already in the library"), std::string::npos)
      << result.err;
  EXPECT_EQ(dir_entries(outputs_.path()), std::vector<std::string>{"lib.msidx"});
  const nlohmann::json json =
      nlohmann::json::parse(run_cli("index info --json " + quote(library)).out);
  EXPECT_EQ(json["clip_count"], 4);
  EXPECT_EQ(json["clips"][3]["name"], "Run_01");  // the library's clips first, then the new ones
}

TEST_F(IndexCli, AddWithOutputLeavesTheLibraryAlone) {
  const std::string library = build_library();
  const std::string before = read_text_file(library);
  write_text_file(inputs_.file("Run_01.bvh"), cli::paper_rig_bvh(20, "LeftForeArm", 2.0));
  const CliResult result =
      run_cli("index add " + quote(library) + " " + quote(inputs_.file("Run_01.bvh")) + " -o " +
              quote(out("more.msidx")));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(read_text_file(library), before);
  EXPECT_EQ(nlohmann::json::parse(
                run_cli("index info --json " + quote(out("more.msidx"))).out)["clip_count"],
            4);
}

TEST_F(IndexCli, AddWithNothingNewLeavesTheLibraryUntouched) {
  const std::string library = build_library();
  const auto before = fs::last_write_time(library);
  const CliResult result = run_cli("index add " + quote(library) + " " + quote(take(1)));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(fs::last_write_time(library), before);
}

TEST_F(IndexCli, AddSkipsSomeFilesWithExitCode2) {
  const std::string library = build_library();
  write_text_file(inputs_.file("Run_01.bvh"), cli::paper_rig_bvh(20, "LeftForeArm", 2.0));
  write_text_file(inputs_.file("Run_02.bvh"), "garbage");
  const CliResult result =
      run_cli("index add " + quote(library) + " " + quote(inputs_.file("Run_01.bvh")) + " " +
              quote(inputs_.file("Run_02.bvh")));
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("motionsim: warning: skipped " + inputs_.file("Run_02.bvh")),
            std::string::npos)
      << result.err;
  EXPECT_EQ(nlohmann::json::parse(run_cli("index info --json " + quote(library)).out)["clip_count"],
            4);
}

// ---- refusals ----------------------------------------------------------------

TEST_F(IndexCli, BuildRefusals) {
  write_text_file(inputs_.file("bad.bvh"), "garbage");
  write_text_file(inputs_.file("map.csv"), "elbow,LeftForeArm\n");
  fs::create_directory(inputs_.file("empty_folder"));
  fs::create_directories(inputs_.file("nested/deeper"));
  write_text_file(inputs_.file("nested/deeper/Walk_09.bvh"), cli::paper_rig_bvh(12));
  const std::string folder = quote(inputs_.path().string());
  struct Case {
    std::string args;
    std::string must_name;
    int code;
  };
  const Case cases[] = {
      {"index build " + quote(inputs_.file("bad.bvh")) + " -o " + quote(out()), "bad.bvh", 2},
      {"index build " + quote(inputs_.file("missing.bvh")) + " -o " + quote(out()), "missing.bvh",
       2},
      {"index build " + quote(inputs_.file("empty_folder")) + " -o " + quote(out()), "empty_folder",
       2},
      {"index build " + quote(inputs_.file("nested")) + " -o " + quote(out()), "--recursive", 2},
      {"index build " + quote(inputs_.file("map.csv")) + " -o " + quote(out()), "map.csv", 2},
      {"index build " + folder + " -o " + quote(out()) + " --joint-map " +
           quote(inputs_.file("map.csv")),
       "map.csv", 2},
      {"index build " + folder + " -o " + quote(out()) + " --joint-map " +
           quote(inputs_.file("nope.csv")),
       "nope.csv", 2},
      {"index build " + folder + " -o " + quote(out()) + " --joints lshoulder,nosuchjoint",
       "nosuchjoint", 3},
      {"index build " + folder + " -o " + quote(outputs_.file("no/such/dir/lib.msidx")),
       "no/such/dir/lib.msidx", 4},
      {"index build " + folder + " -o " + quote(outputs_.path().string()), outputs_.path().string(),
       4},
      {"index build " + quote(take(1)) + " -o " + quote(take(1)), "Walk_01.bvh", 1},
      {"index build " + folder + " -o " + quote(out()) + " --threads -1", "--threads", 1},
      {"index build " + folder, "--output", 1},
      {"index build -o " + quote(out()), "paths", 1},
      {"index build " + folder + " -o " + quote(out()) + " --take Take1", "--take", 1},
      {"index frobnicate", "subcommand", 1},
      {"index", "", 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    expect_clean_failure(run_cli(c.args), c.must_name, c.code);
    EXPECT_TRUE(dir_entries(outputs_.path()).empty()) << "a failed run left output behind";
  }
  EXPECT_EQ(read_text_file(take(1)), cli::paper_rig_bvh(13, "LeftForeArm", 0.3));
}

// Bad library files, made from a valid one.
struct BadLibrary {
  const char* name;
  std::string (*make)(const std::string& valid);
  const char* reason;  // part of the error message
};

std::string set_u32(std::string bytes, std::size_t at, std::uint32_t value) {
  std::memcpy(bytes.data() + at, &value, 4);
  return bytes;
}

const BadLibrary kBadLibraries[] = {
    {"empty.msidx", [](const std::string&) { return std::string(); }, "empty file"},
    {"cut_in_header.msidx", [](const std::string& v) { return v.substr(0, 40); }, "truncated"},
    {"cut_in_table.msidx", [](const std::string& v) { return v.substr(0, 100); }, "truncated"},
    {"cut_in_data.msidx", [](const std::string& v) { return v.substr(0, v.size() / 2); },
     "truncated"},
    {"cut_at_end.msidx", [](const std::string& v) { return v.substr(0, v.size() - 1); },
     "truncated"},
    {"flipped_header.msidx",
     [](const std::string& v) {
       std::string b = v;
       b[33] ^= 4;
       return b;
     },
     "header checksum"},
    {"flipped_tail.msidx",
     [](const std::string& v) {
       std::string b = v;
       b[b.size() - 3] ^= 1;
       return b;
     },
     "checksum"},
    {"flipped_clip.msidx",
     [](const std::string& v) {
       std::string b = v;
       b[500] ^= 1;
       return b;
     },
     "clip 0 'Walk_01'"},
    {"future.msidx", [](const std::string& v) { return set_u32(v, 12, 7); },
     "format version 7; this build reads version 2"},
    {"version_1.msidx", [](const std::string& v) { return set_u32(v, 12, 1); },
     "format version 1, which this build no longer reads (it reads version 2); rebuild it from "
     "its source files with `motionsim index build`"},
    {"big_endian.msidx", [](const std::string& v) { return set_u32(v, 8, 0x04030201); },
     "big-endian"},
    {"foreign.msidx", [](const std::string&) { return cli::paper_rig_bvh(3); },
     "not a motionsim index"},
    {"zeros.msidx", [](const std::string& v) { return std::string(v.size(), '\0'); },
     "not a motionsim index"},
    {"folder.msidx", nullptr, "is a directory"},
    {"missing.msidx", nullptr, "no such file"},
};

class BadLibraryCli : public ::testing::TestWithParam<int> {};

TEST_P(BadLibraryCli, EveryCommandRefusesItNamingTheFile) {
  const BadLibrary& bad = kBadLibraries[GetParam()];
  TempDir inputs;
  TempDir outputs;
  write_text_file(inputs.file("Walk_01.bvh"), cli::paper_rig_bvh(16));
  write_text_file(inputs.file("Walk_02.bvh"), cli::paper_rig_bvh(17, "LeftForeArm", 0.5));
  const std::string valid = inputs.file("valid.msidx");
  ASSERT_EQ(
      run_cli("index build " + quote(inputs.file("Walk_01.bvh")) + " -o " + quote(valid)).exit_code,
      0);
  const std::string path = inputs.file(bad.name);
  if (bad.make != nullptr) {
    write_text_file(path, bad.make(read_text_file(valid)));
  } else if (std::string(bad.name) == "folder.msidx") {
    fs::create_directory(path);
  }
  const std::string before =
      fs::exists(path) && fs::is_regular_file(path) ? read_text_file(path) : "";
  const std::string forms[] = {
      "index info " + quote(path) + " --verify",
      "index info " + quote(path) + " --json --verify",
      "index add " + quote(path) + " " + quote(inputs.file("Walk_02.bvh")) + " -o " +
          quote(outputs.file("out.msidx")),
      "index add " + quote(path) + " " + quote(inputs.file("Walk_02.bvh")),
  };
  for (const std::string& args : forms) {
    SCOPED_TRACE("motionsim " + args);
    const CliResult result = run_cli(args);
    expect_clean_failure(result, bad.name, 2);
    EXPECT_NE(result.err.find(bad.reason), std::string::npos) << result.err;
    EXPECT_TRUE(dir_entries(outputs.path()).empty()) << "a failed run left output behind";
  }
  if (!before.empty()) {
    EXPECT_EQ(read_text_file(path), before) << "the bad library was modified";
  }
}

std::string bad_library_name(const ::testing::TestParamInfo<int>& info) {
  std::string name = kBadLibraries[info.param].name;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(AllKinds, BadLibraryCli,
                         ::testing::Range(0, static_cast<int>(std::size(kBadLibraries))),
                         bad_library_name);

TEST_F(IndexCli, InfoWithoutVerifyOpensALibraryWithACorruptedClip) {
  // Clip data is verified lazily: info reads the directory only, so a flip
  // in clip data is found by --verify (or by the first search that reads the
  // clip), not by a plain info.
  const std::string library = build_library();
  std::string bytes = read_text_file(library);
  bytes[500] = static_cast<char>(bytes[500] ^ 1);
  write_text_file(library, bytes);
  EXPECT_EQ(run_cli("index info " + quote(library)).exit_code, 0);
  expect_clean_failure(run_cli("index info --verify " + quote(library)), "clip 0 'Walk_01'", 2);
}

TEST_F(IndexCli, AddRefusesAnOutputThatIsAnInput) {
  const std::string library = build_library();
  expect_clean_failure(
      run_cli("index add " + quote(library) + " " + quote(take(1)) + " -o " + quote(take(1))),
      "Walk_01.bvh", 1);
  EXPECT_EQ(read_text_file(take(1)), cli::paper_rig_bvh(13, "LeftForeArm", 0.3));
}

TEST_F(IndexCli, AddRefusesWhenNoNewFileCanBeAdded) {
  const std::string library = build_library();
  const std::string before = read_text_file(library);
  write_text_file(inputs_.file("Bad_01.bvh"), "garbage");
  expect_clean_failure(
      run_cli("index add " + quote(library) + " " + quote(inputs_.file("Bad_01.bvh"))),
      "Bad_01.bvh", 2);
  EXPECT_EQ(read_text_file(library), before);
  EXPECT_EQ(dir_entries(outputs_.path()), std::vector<std::string>{"lib.msidx"});
}

}  // namespace
}  // namespace motionsim::testing

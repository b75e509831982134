#pragma once
// Shared by the CLI exit-code and bad-input tests: small hand-written BVH
// rigs, a resource-limited CLI runner, and the checks every failing run must
// pass (one `motionsim: error:` line naming the file, nothing on stdout).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_data.h"

namespace motionsim::testing::cli {

// Single-quotes `text` for /bin/sh.
inline std::string quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += "'";
  return out;
}

// A ten-joint rig carrying the paper's joints under their Vicon names
// (Hips, Left/RightUpLeg, Left/RightLeg, Spine, Left/RightArm,
// Left/RightForeArm). `left_elbow_name` renames LeftForeArm so a rig can
// lack a paper joint: "LeftHand" is no built-in alias of the left elbow.
inline std::string paper_rig_hierarchy(const std::string& left_elbow_name = "LeftForeArm") {
  return "HIERARCHY\n"
         "ROOT Hips\n{\n  OFFSET 0 100 0\n"
         "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
         "  JOINT LeftUpLeg\n  {\n    OFFSET 10 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "    JOINT LeftLeg\n    {\n      OFFSET 0 -45 0\n      CHANNELS 3 Zrotation Xrotation "
         "Yrotation\n"
         "      End Site\n      {\n        OFFSET 0 -45 0\n      }\n    }\n  }\n"
         "  JOINT RightUpLeg\n  {\n    OFFSET -10 0 0\n    CHANNELS 3 Zrotation Xrotation "
         "Yrotation\n"
         "    JOINT RightLeg\n    {\n      OFFSET 0 -45 0\n      CHANNELS 3 Zrotation Xrotation "
         "Yrotation\n"
         "      End Site\n      {\n        OFFSET 0 -45 0\n      }\n    }\n  }\n"
         "  JOINT Spine\n  {\n    OFFSET 0 20 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "    JOINT LeftArm\n    {\n      OFFSET 15 25 0\n      CHANNELS 3 Zrotation Xrotation "
         "Yrotation\n"
         "      JOINT " +
         left_elbow_name +
         "\n      {\n        OFFSET 28 0 0\n"
         "        CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "        End Site\n        {\n          OFFSET 25 0 0\n        }\n      }\n    }\n"
         "    JOINT RightArm\n    {\n      OFFSET -15 25 0\n      CHANNELS 3 Zrotation Xrotation "
         "Yrotation\n"
         "      JOINT RightForeArm\n      {\n        OFFSET -28 0 0\n"
         "        CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "        End Site\n        {\n          OFFSET -25 0 0\n        }\n      }\n    }\n  }\n"
         "}\n";
}
inline constexpr int kPaperRigChannels = 6 + 9 * 3;

// A valid clip of `frames` frames at 120 fps with every channel moving
// (sines of different phases, so no joint has zero variance).
inline std::string paper_rig_bvh(int frames, const std::string& left_elbow_name = "LeftForeArm",
                                 double phase = 0.0) {
  std::ostringstream out;
  out << paper_rig_hierarchy(left_elbow_name) << "MOTION\nFrames: " << frames
      << "\nFrame Time: 0.0083333333\n";
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < kPaperRigChannels; ++c) {
      const double value = (c == 1 ? 100.0 : 0.0) + 20.0 * std::sin(0.3 * f + 0.7 * c + phase);
      out << (c > 0 ? " " : "") << value;
    }
    out << "\n";
  }
  return out.str();
}

// The paper rig's header with a MOTION section claiming `frames_text`
// frames but holding one line of data.
inline std::string huge_frame_count_bvh(const std::string& frames_text) {
  std::string text =
      paper_rig_hierarchy() + "MOTION\nFrames: " + frames_text + "\nFrame Time: 0.0083333333\n";
  for (int c = 0; c < kPaperRigChannels; ++c) text += c > 0 ? " 0" : "0";
  return text + "\n";
}

// Runs the CLI like run_cli, with at most ~2 GB of address space and 30 s of
// CPU, so a loader that trusts a declared count fails (out of memory or
// SIGXCPU) instead of passing by luck. ASan reserves terabytes of shadow
// memory, so under ASan the address-space limit is replaced by ASan's
// own cap on single allocations (an attempt beyond it aborts the run).
inline CliResult run_cli_limited(const std::string& args) {
#if defined(__SANITIZE_ADDRESS__)
  const std::string limits =
      "ulimit -t 30; export "
      "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}max_allocation_size_mb=2000\"; ";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  const std::string limits =
      "ulimit -t 30; export "
      "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}max_allocation_size_mb=2000\"; ";
#else
  const std::string limits = "ulimit -v 2000000; ulimit -t 30; ";
#endif
#else
  const std::string limits = "ulimit -v 2000000; ulimit -t 30; ";
#endif
  return run_cli_under(limits, args);
}

inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The contract of every failing run: a non-zero documented code, exactly one
// stderr line `motionsim: error: ...` containing `must_name` (a file name),
// after at most some `motionsim: warning:` lines, and nothing on stdout. `expected_code` 0 means
// "any failure code 1..4".
inline void expect_clean_failure(const CliResult& result, const std::string& must_name,
                                 int expected_code = 0) {
  if (expected_code != 0) {
    EXPECT_EQ(result.exit_code, expected_code) << "stderr: " << result.err;
  } else {
    EXPECT_GE(result.exit_code, 1) << "stderr: " << result.err;
    EXPECT_LE(result.exit_code, 4)
        << "not a documented exit code (a crash is 128+signal); stderr: " << result.err;
  }
  // Warnings (`motionsim: warning:` lines) may come first; the error is
  // one line, the last.
  std::vector<std::string> lines = split_lines(result.err);
  while (!lines.empty() && lines.front().rfind("motionsim: warning:", 0) == 0)
    lines.erase(lines.begin());
  ASSERT_EQ(lines.size(), 1u)
      << "stderr must hold exactly one error line after any warnings, got:\n"
      << result.err;
  const std::string& line = lines[0];
  EXPECT_EQ(line.rfind("motionsim: error:", 0), 0u) << line;
  EXPECT_FALSE(result.err.empty() || result.err.back() != '\n')
      << "the error line must end with a newline";
  if (!must_name.empty()) {
    EXPECT_NE(line.find(must_name), std::string::npos)
        << "must name " << must_name << ", got: " << line;
  }
  EXPECT_EQ(line.find("out of memory"), std::string::npos)
      << "an allocation was attempted: " << line;
  EXPECT_EQ(line.find("filesystem error"), std::string::npos)
      << "a raw std::filesystem exception leaked: " << line;
  EXPECT_TRUE(result.out.empty()) << "stdout must stay empty on failure, got:\n"
                                  << result.out.substr(0, 500);
}

// Names of the entries of `dir`, sorted.
inline std::vector<std::string> dir_entries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace motionsim::testing::cli

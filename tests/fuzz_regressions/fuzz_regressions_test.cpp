// Replays every input the fuzzers ever crashed on (fuzz/regressions/<target>/)
// and the hand-written seeds (fuzz/corpus/<target>/) through the same entry
// points as the fuzz targets: each must load or throw motionsim::Error,
// never crash or throw anything else. Under scripts/sanitize.sh this also
// catches the memory errors the fuzzers found.

#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "fuzz_index_harness.h"
#include "fuzz_joint_resolver_harness.h"
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/io/fbx.h"
#include "motionsim/skeleton/joint_map.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

namespace fs = std::filesystem;

// Files of fuzz/regressions/<target> and fuzz/corpus/<target>, sorted.
std::vector<fs::path> replay_files(const std::string& target) {
  std::vector<fs::path> files;
  for (const char* kind : {"regressions", "corpus"}) {
    const fs::path dir = source_dir() / "fuzz" / kind / target;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.')
        files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Runs `load` and reports anything but success or a motionsim::Error.
template <typename Load>
void expect_success_or_error(const fs::path& file, Load load) {
  SCOPED_TRACE(file.string());
  try {
    load();
  } catch (const Error& e) {
    // Bad input: the expected outcome for most regression files. The
    // message must be a single line (the CLI prints it as one).
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw " << typeid(e).name() << " instead of motionsim::Error: " << e.what();
  } catch (...) {
    ADD_FAILURE() << "threw a non-std exception";
  }
}

TEST(FuzzRegressions, SeedFoldersArePresent) {
  // The replay below must not pass vacuously: the hand-written seeds are
  // part of the project.
  EXPECT_FALSE(replay_files("fuzz_bvh").empty());
  EXPECT_FALSE(replay_files("fuzz_joint_map").empty());
  EXPECT_FALSE(replay_files("fuzz_joint_resolver").empty());
  EXPECT_FALSE(replay_files("fuzz_fbx").empty());
  EXPECT_FALSE(replay_files("fuzz_index").empty());
}

TEST(FuzzRegressions, Bvh) {
  for (const fs::path& file : replay_files("fuzz_bvh")) {
    const std::string bytes = read_text_file(file);
    expect_success_or_error(file, [&] {
      const Motion motion = parse_bvh(bytes, file.string());
      // As in fuzz_bvh: what the reader accepts, the writer writes and the
      // reader reads back with the same shape.
      std::ostringstream written;
      write_bvh(motion, written);
      const Motion again = parse_bvh(written.str(), file.string() + " (rewritten)");
      EXPECT_EQ(again.joint_count(), motion.joint_count());
      EXPECT_EQ(again.frame_count(), motion.frame_count());
    });
  }
}

TEST(FuzzRegressions, JointResolver) {
  for (const fs::path& file : replay_files("fuzz_joint_resolver")) {
    const std::string bytes = read_text_file(file);
    expect_success_or_error(file, [&] {
      fuzzing::check_joint_resolution(bytes, [](const char* what) { ADD_FAILURE() << what; });
    });
  }
}

TEST(FuzzRegressions, JointMap) {
  for (const fs::path& file : replay_files("fuzz_joint_map")) {
    const std::string bytes = read_text_file(file);
    expect_success_or_error(file, [&] {
      const JointMapOverrides map = parse_joint_map_csv(bytes, file.string());
      for (const auto& [paper, rig] : map) {
        EXPECT_TRUE(parse_paper_joint(paper).has_value()) << paper;
        EXPECT_FALSE(rig.empty()) << paper;
      }
    });
  }
}

TEST(FuzzRegressions, Fbx) {
  // read_fbx_file is given the stored file itself (the fuzz target writes
  // its bytes to a temporary .fbx first; the regression files keep an .fbx
  // extension for the same reason, others are copied to one).
  TempDir dir;
  for (const fs::path& file : replay_files("fuzz_fbx")) {
    fs::path path = file;
    if (file.extension() != ".fbx") {
      path = dir.path() / (file.filename().string() + ".fbx");
      fs::copy_file(file, path, fs::copy_options::overwrite_existing);
    }
    expect_success_or_error(file, [&] { (void)read_fbx_file(path.string()); });
  }
}

TEST(FuzzRegressions, FbxAscii) {
  TempDir dir;
  const std::vector<fs::path> files = replay_files("fuzz_fbx_ascii");
  EXPECT_FALSE(files.empty());
  for (const fs::path& file : files) {
    const fs::path path = dir.path() / (file.filename().string() + ".fbx");
    fs::copy_file(file, path, fs::copy_options::overwrite_existing);
    expect_success_or_error(file, [&] { (void)read_fbx_file(path.string()); });
  }
}

TEST(FuzzRegressions, Index) {
  // As fuzz_index: each file as it is and with its checksums repaired.
  TempDir dir;
  const std::string path = dir.file("replay.msidx");
  for (const fs::path& file : replay_files("fuzz_index")) {
    std::string bytes = read_text_file(file);
    expect_success_or_error(file, [&] {
      write_text_file(path, bytes);
      fuzzing::exercise_index(path);
      fuzzing::repair_index_checksums(bytes);
      fs::remove(path);
      write_text_file(path, bytes);
      fuzzing::exercise_index(path);
    });
    fs::remove(path);
  }
}

TEST(FuzzRegressions, IndexSeedsAreValidIndexes) {
  // The seeds are what the fuzzer mutates: they must be accepted whole.
  for (const fs::path& file : replay_files("fuzz_index")) {
    if (file.parent_path().parent_path().filename() != "corpus") continue;
    SCOPED_TRACE(file.string());
    EXPECT_NO_THROW(MotionIndex::open(file.string()).verify());
  }
}

}  // namespace
}  // namespace motionsim::testing

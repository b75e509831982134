// Written data sets: files, manifest, ground truth, byte-for-byte
// determinism and the folder policy. Needs the BVH reader and writer.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;
using testing::read_text_file;
using testing::TempDir;

SynthOptions small_options() {
  SynthOptions options;
  options.movements = 3;
  options.takes = 2;
  options.frames = 60;
  options.fps = 60.0;
  return options;
}

std::set<std::string> file_names(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.insert(entry.path().filename().string());
  return names;
}

TEST(SyntheticDatasetWriter, WritesTakesWarpsAndManifest) {
  TempDir dir;
  const SynthOptions options = small_options();
  const SynthDatasetSummary summary = write_synthetic_dataset(options, dir.path().string());
  const std::set<std::string> expected = {"Walk_01.bvh",       "Walk_01.warp.json",
                                          "Walk_02.bvh",       "Walk_02.warp.json",
                                          "Jog_01.bvh",        "Jog_01.warp.json",
                                          "Jog_02.bvh",        "Jog_02.warp.json",
                                          "ThreeJumps_01.bvh", "ThreeJumps_01.warp.json",
                                          "ThreeJumps_02.bvh", "ThreeJumps_02.warp.json",
                                          "manifest.json"};
  EXPECT_EQ(file_names(dir.path()), expected);
  ASSERT_EQ(summary.takes.size(), 6u);

  const nlohmann::json manifest =
      nlohmann::json::parse(read_text_file(dir.path() / "manifest.json"));
  EXPECT_EQ(manifest["format"], "motionsim-synth-manifest");
  EXPECT_EQ(manifest["options"]["seed"], 1);
  ASSERT_EQ(manifest["takes"].size(), 6u);
  EXPECT_EQ(manifest["takes"][0]["bvh"], "Walk_01.bvh");
  EXPECT_EQ(manifest["movements"], nlohmann::json({"Walk", "Jog", "ThreeJumps"}));

  const std::vector<SynthTake> takes = generate_synthetic_takes(options);
  for (std::size_t i = 0; i < takes.size(); ++i) {
    const SynthTake& take = takes[i];
    const Motion loaded = read_bvh_file((dir.path() / (take.file_stem() + ".bvh")).string());
    EXPECT_EQ(loaded.frame_count(), take.motion.frame_count());
    EXPECT_EQ(manifest["takes"][i]["frame_count"], take.motion.frame_count());
    EXPECT_NEAR(loaded.fps(), 60.0, 1e-6);
    EXPECT_EQ(loaded.skeleton().joint_count(), kHumanJointCount);
    // The writer promises values that read back to 1e-9.
    for (int f = 0; f < loaded.frame_count(); f += 5) {
      for (int j = 0; j < kHumanJointCount; ++j) {
        ASSERT_NEAR((loaded.euler(f, j).xyz_deg - take.motion.euler(f, j).xyz_deg).norm(), 0.0,
                    1e-6);
      }
      ASSERT_NEAR((loaded.translation(f, 0) - take.motion.translation(f, 0)).norm(), 0.0, 1e-6);
    }

    const nlohmann::json warp =
        nlohmann::json::parse(read_text_file(dir.path() / (take.file_stem() + ".warp.json")));
    EXPECT_EQ(warp["frame_count"], take.motion.frame_count());
    EXPECT_EQ(warp["canonical_frame_count"], 60);
    const std::vector<double> u = warp["canonical_time"];
    const std::vector<double> frames = warp["canonical_frame"];
    const std::vector<double> seconds = warp["canonical_seconds"];
    ASSERT_EQ(u.size(), static_cast<std::size_t>(take.motion.frame_count()));
    EXPECT_EQ(u, take.canonical_time_of_frame);  // JSON numbers round-trip exactly
    EXPECT_EQ(frames.front(), 0.0);
    EXPECT_EQ(frames.back(), 59.0);  // canonical frames 0..frames-1
    EXPECT_DOUBLE_EQ(seconds.back(), 59.0 / 60.0);
    EXPECT_EQ(warp["parameters"]["gamma"], take.parameters.gamma);
    EXPECT_EQ(warp["parameters"]["joint_offsets_deg"].size(),
              static_cast<std::size_t>(kHumanJointCount));
  }
}

TEST(SyntheticDatasetWriter, SameSeedGivesByteIdenticalFiles) {
  TempDir a, b, c;
  SynthOptions options = small_options();
  write_synthetic_dataset(options, a.path().string());
  write_synthetic_dataset(options, b.path().string());
  options.seed = 7;
  write_synthetic_dataset(options, c.path().string());
  for (const std::string& name : file_names(a.path())) {
    EXPECT_EQ(read_text_file(a.path() / name), read_text_file(b.path() / name)) << name;
    if (name != "manifest.json") {
      EXPECT_NE(read_text_file(a.path() / name), read_text_file(c.path() / name)) << name;
    }
  }
}

TEST(SyntheticDatasetWriter, CreatesTheFolderAndLeavesOtherFilesAlone) {
  TempDir dir;
  const fs::path out = dir.path() / "nested" / "set";
  SynthOptions options = small_options();
  options.movements = 1;
  options.takes = 1;
  write_synthetic_dataset(options, out.string());
  EXPECT_TRUE(fs::exists(out / "Walk_01.bvh"));
  // A second run over the same folder: a foreign file survives, a generated
  // name is overwritten.
  testing::write_text_file(out / "notes.txt", "mine");
  testing::write_text_file(out / "Walk_01.warp.json", "stale");
  write_synthetic_dataset(options, out.string());
  EXPECT_EQ(read_text_file(out / "notes.txt"), "mine");
  EXPECT_NE(read_text_file(out / "Walk_01.warp.json"), "stale");
  EXPECT_EQ(file_names(out), (std::set<std::string>{"Walk_01.bvh", "Walk_01.warp.json",
                                                    "manifest.json", "notes.txt"}));
}

TEST(SyntheticDatasetWriter, AFileInPlaceOfTheFolderIsAnOutputError) {
  TempDir dir;
  testing::write_text_file(dir.path() / "file", "x");
  try {
    write_synthetic_dataset(small_options(), (dir.path() / "file").string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kOutputNotWritable);
  }
}

}  // namespace
}  // namespace motionsim

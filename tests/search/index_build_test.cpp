// build_index / append_to_index on BVH files written by the tests.

#include "motionsim/search/index_build.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <filesystem>

#include "index_test_support.h"
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/io/load.h"
#include "motionsim/search/motion_index.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

namespace fs = std::filesystem;

// A folder of walking clips: root/a/Walk_0N.bvh (N = 1..3), root/b/Run_01.bvh,
// root/b/deeper/Hop_01.bvh, plus a text file that is not a motion.
struct ClipFolder {
  TempDir dir;
  fs::path root;
  std::vector<std::string> top_files;  // a/ and b/ files, sorted by path
  ClipFolder() : root(dir.path() / "clips") {
    fs::create_directories(root / "a");
    fs::create_directories(root / "b" / "deeper");
    for (int n = 1; n <= 3; ++n) write("a/Walk_0" + std::to_string(n) + ".bvh", 20 + n, 0.3 * n);
    write("b/Run_01.bvh", 30, 2.0);
    write("b/deeper/Hop_01.bvh", 25, 3.0);
    write_text_file(root / "b" / "notes.txt", "not a motion");
  }
  std::string write(const std::string& relative, int frames, double phase) {
    const std::string path = (root / relative).string();
    write_bvh_file(walking_clip(frames, phase), path);
    return path;
  }
  std::string path(const std::string& relative) const { return (root / relative).string(); }
};

// Records what the progress interface was told.
struct RecordingProgress : IndexProgress {
  std::size_t total = 0;
  std::size_t done = 0;
  int ends = 0;
  std::vector<std::string> skipped_paths;
  void begin(std::size_t count) override { total = count; }
  void advance(std::size_t steps) override { done += steps; }
  void end() override { ++ends; }
  void skipped(const SkippedFile& file) override { skipped_paths.push_back(file.path); }
};

TEST(CollectMotionFiles, FoldersRecursionAndDuplicates) {
  ClipFolder folder;
  const std::vector<std::string> top = collect_motion_files({folder.path("a"), folder.path("b")});
  EXPECT_EQ(top,
            (std::vector<std::string>{folder.path("a/Walk_01.bvh"), folder.path("a/Walk_02.bvh"),
                                      folder.path("a/Walk_03.bvh"), folder.path("b/Run_01.bvh")}));
  const std::vector<std::string> all = collect_motion_files(
      {folder.root.string(), folder.path("a/Walk_02.bvh"), folder.path("a/../a/Walk_02.bvh")},
      true);
  EXPECT_EQ(all,
            (std::vector<std::string>{folder.path("a/Walk_01.bvh"), folder.path("a/Walk_02.bvh"),
                                      folder.path("a/Walk_03.bvh"), folder.path("b/Run_01.bvh"),
                                      folder.path("b/deeper/Hop_01.bvh")}));
  try {
    (void)collect_motion_files({folder.root.string()});
    ADD_FAILURE() << "a folder of folders was accepted without --recursive";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("read only when recursive"), std::string::npos)
        << e.what();
    EXPECT_EQ(e.field(), "recursive");  // the CLI names --recursive
  }
  EXPECT_THROW((void)collect_motion_files({folder.path("b/notes.txt")}), Error);
  EXPECT_THROW((void)collect_motion_files({folder.path("missing")}), Error);
}

TEST(BuildIndex, StoresExactlyWhatTheLoaderAndExtractorGive) {
  ClipFolder folder;
  const std::string output = folder.dir.file("lib.msidx");
  RecordingProgress progress;
  IndexBuildOptions options;
  options.recursive = true;
  options.progress = &progress;
  const IndexBuildReport report = build_index({folder.root.string()}, output, options);
  EXPECT_EQ(report.files, 5u);
  EXPECT_EQ(report.clips_added, 5u);
  EXPECT_EQ(report.clip_count, 5u);
  EXPECT_TRUE(report.skipped.empty());
  EXPECT_EQ(report.bytes, fs::file_size(output));
  EXPECT_EQ(progress.total, 5u);
  EXPECT_EQ(progress.done, 5u);
  EXPECT_EQ(progress.ends, 1);

  const MotionIndex index = MotionIndex::open(output);
  const std::vector<std::string> files = collect_motion_files({folder.root.string()}, true);
  ASSERT_EQ(index.clip_count(), files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    SCOPED_TRACE(files[i]);
    expect_view_equals(index.clip(i), extract_clip_features(load_motion(files[i]), files[i]));
  }
  EXPECT_EQ(index.metadata().joint_selection, "paper");
}

TEST(BuildIndex, SkipsBadFilesByNameAndIndexesTheRest) {
  ClipFolder folder;
  write_text_file(folder.root / "a" / "Broken_01.bvh", "HIERARCHY\nROOT Hips\n{\n");
  // A rig without the paper's left elbow.
  Motion no_elbow = walking_clip(10);
  write_text_file(folder.root / "a" / "NoElbow_01.bvh", [&] {
    std::ostringstream out;
    write_bvh(no_elbow, out);
    std::string text = out.str();
    text.replace(text.find("LeftForeArm"), 11, "LeftHandXYZ");
    return text;
  }());
  RecordingProgress progress;
  IndexBuildOptions options;
  options.progress = &progress;
  const std::string output = folder.dir.file("lib.msidx");
  const IndexBuildReport report = build_index({folder.path("a")}, output, options);
  EXPECT_EQ(report.files, 5u);
  EXPECT_EQ(report.clip_count, 3u);
  ASSERT_EQ(report.skipped.size(), 2u);
  EXPECT_EQ(report.skipped[0].path, folder.path("a/Broken_01.bvh"));
  EXPECT_EQ(report.skipped[0].kind, ErrorKind::kCorruptInput);
  EXPECT_NE(report.skipped[0].error.find("Broken_01.bvh"), std::string::npos)
      << report.skipped[0].error;
  EXPECT_EQ(report.skipped[1].path, folder.path("a/NoElbow_01.bvh"));
  EXPECT_EQ(report.skipped[1].kind, ErrorKind::kIncompatible);
  EXPECT_EQ(progress.skipped_paths,
            (std::vector<std::string>{report.skipped[0].path, report.skipped[1].path}));
  EXPECT_EQ(MotionIndex::open(output).clip_count(), 3u);
}

TEST(BuildIndex, NothingIndexableWritesNothing) {
  TempDir dir;
  write_text_file(dir.path() / "bad.bvh", "garbage");
  try {
    (void)build_index({dir.file("bad.bvh")}, dir.file("lib.msidx"));
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
    EXPECT_NE(std::string(e.what()).find("bad.bvh"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.file("lib.msidx")));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()),
            1);  // no temporary left
}

TEST(BuildIndex, RefusesToWriteOverAnInput) {
  ClipFolder folder;
  EXPECT_THROW((void)build_index({folder.path("a/Walk_01.bvh")}, folder.path("a/Walk_01.bvh")),
               Error);
  EXPECT_NO_THROW((void)load_motion(folder.path("a/Walk_01.bvh")));
}

TEST(BuildIndex, DoesNotDependOnTheThreadCount) {
  ClipFolder folder;
  for (int n = 4; n <= 12; ++n)
    folder.write("a/Walk_" + std::to_string(n) + ".bvh", 15 + n, 0.1 * n);
  ::setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    (void)build_index({folder.root.string()}, folder.dir.file("one.msidx"),
                      {{}, {}, true, nullptr});
  }
  (void)build_index({folder.root.string()}, folder.dir.file("all.msidx"), {{}, {}, true, nullptr});
  ::unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(read_text_file(folder.dir.file("one.msidx")),
            read_text_file(folder.dir.file("all.msidx")));
}

TEST(BuildIndex, IndexesRealFbxTakesExactly) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  // Three takes (FBX through load_motion) plus a BVH file in one library.
  std::vector<std::string> files;
  for (const fs::path& take : bcu_fbx_files()) {
    if (files.size() < 3) files.push_back(take.string());
  }
  ClipFolder folder;
  files.push_back(folder.path("a/Walk_01.bvh"));
  const std::string output = folder.dir.file("lib.msidx");
  const IndexBuildReport report = build_index(files, output);
  EXPECT_TRUE(report.skipped.empty());
  const MotionIndex index = MotionIndex::open(output);
  const std::vector<std::string> order = collect_motion_files(files);
  ASSERT_EQ(index.clip_count(), 4u);
  for (std::size_t i = 0; i < order.size(); ++i) {
    SCOPED_TRACE(order[i]);
    expect_view_equals(index.clip(i), extract_clip_features(load_motion(order[i]), order[i]));
  }
}

TEST(AppendToIndex, AddsNewFilesKeepsOldClipsAndReportsDuplicates) {
  ClipFolder folder;
  const std::string library = folder.dir.file("lib.msidx");
  (void)build_index({folder.path("a")}, library);
  const std::string before = read_text_file(library);
  const std::string output = folder.dir.file("more.msidx");

  const IndexBuildReport report =
      append_to_index(library, {folder.path("a/Walk_02.bvh"), folder.path("b")}, output);
  EXPECT_EQ(report.clips_kept, 3u);
  EXPECT_EQ(report.clips_added, 1u);
  EXPECT_EQ(report.clip_count, 4u);
  EXPECT_EQ(report.duplicates, std::vector<std::string>{folder.path("a/Walk_02.bvh")});
  EXPECT_EQ(read_text_file(library), before) << "-o OUT must leave the library alone";

  const MotionIndex old_index = MotionIndex::open(library);
  const MotionIndex index = MotionIndex::open(output);
  ASSERT_EQ(index.clip_count(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    const ClipView a = old_index.clip(i);
    const ClipView b = index.clip(i);
    EXPECT_EQ(a.source_path, b.source_path);
    EXPECT_TRUE(same_bits(a.rotations, b.rotations));
    EXPECT_TRUE(same_bits(a.euler_deg, b.euler_deg));
    EXPECT_TRUE(same_bits(a.positions, b.positions));
  }
  const std::string run = folder.path("b/Run_01.bvh");
  expect_view_equals(index.clip(3), extract_clip_features(load_motion(run), run));
}

TEST(AppendToIndex, InPlaceReplacesTheFileAtomically) {
  ClipFolder folder;
  const std::string library = folder.dir.file("lib.msidx");
  (void)build_index({folder.path("a")}, library);
  const MotionIndex held = MotionIndex::open(library);  // a reader of the old file
  const IndexBuildReport report = append_to_index(library, {folder.path("b")}, library);
  EXPECT_EQ(report.clip_count, 4u);
  EXPECT_EQ(MotionIndex::open(library).clip_count(), 4u);
  EXPECT_EQ(held.clip_count(), 3u);
  EXPECT_NO_THROW(held.verify());  // the old file was never modified
  EXPECT_EQ(std::distance(fs::directory_iterator(folder.dir.path()), fs::directory_iterator()),
            2);  // clips/, lib.msidx
}

TEST(AppendToIndex, UsesTheLibrarysJointSelection) {
  // A library of three named joints: added files get the same three, and a
  // rig that lacks one of them is skipped as incompatible.
  ClipFolder folder;
  const std::string library = folder.dir.file("lib.msidx");
  IndexBuildOptions options;
  options.joints.spec = "lshoulder,LeftForeArm,rknee";
  (void)build_index({folder.path("a")}, library, options);
  Motion motion = walking_clip(12);
  std::ostringstream out;
  write_bvh(motion, out);
  std::string text = out.str();
  text.replace(text.find("RightLeg"), 8, "RightFoo");
  write_text_file(folder.root / "b" / "Foo_01.bvh", text);

  const IndexBuildReport report = append_to_index(library, {folder.path("b")}, library);
  EXPECT_EQ(report.clips_added, 1u);
  ASSERT_EQ(report.skipped.size(), 1u);
  EXPECT_EQ(report.skipped[0].path, folder.path("b/Foo_01.bvh"));
  EXPECT_EQ(report.skipped[0].kind, ErrorKind::kIncompatible);
  const MotionIndex index = MotionIndex::open(library);
  EXPECT_EQ(index.metadata().joint_selection, "lshoulder,LeftForeArm,rknee");
  EXPECT_EQ(index.joint_count(), 3);
  const std::string run = folder.path("b/Run_01.bvh");
  expect_view_equals(index.clip(3), extract_clip_features(load_motion(run), run, options.joints));
}

TEST(AppendToIndex, RefusesACorruptedLibrary) {
  ClipFolder folder;
  const std::string library = folder.dir.file("lib.msidx");
  (void)build_index({folder.path("a")}, library);
  std::string bytes = read_text_file(library);
  bytes[500] = static_cast<char>(bytes[500] ^ 1);  // inside the first clip's data block
  write_text_file(library, bytes);
  try {
    (void)append_to_index(library, {folder.path("b")}, folder.dir.file("out.msidx"));
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.path(), library);
    EXPECT_NE(std::string(e.what()).find("clip 0"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(folder.dir.file("out.msidx")));
}

}  // namespace
}  // namespace motionsim::testing

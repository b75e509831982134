// IndexWriter: what it refuses, and that it never leaves a partial file.

#include "motionsim/search/index_writer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "index_test_support.h"
#include "motionsim/core/error.h"
#include "motionsim/search/motion_index.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

ErrorKind add_error(IndexWriter& writer, const ClipView& clip,
                    std::span<const NamedArray> arrays = {}) {
  try {
    writer.add(clip, arrays);
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.kind();
  }
  ADD_FAILURE() << "accepted";
  return ErrorKind::kInvalidArgument;
}

TEST(IndexWriter, AWriterNotCommittedLeavesNothing) {
  TempDir dir;
  {
    IndexWriter writer(dir.file("lib.msidx"), {});
    writer.add(walking_features(10, 0.0, "/x/a.bvh").view());
    EXPECT_EQ(entries(dir.path()).size(), 1u);  // the temporary file
  }
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(IndexWriter, CommitReplacesAnExistingFileAndLeavesNoTemporary) {
  TempDir dir;
  write_text_file(dir.file("lib.msidx"), "old contents");
  IndexWriter writer(dir.file("lib.msidx"), {});
  writer.add(walking_features(10, 0.0, "/x/a.bvh").view());
  const std::uint64_t size = writer.commit();
  EXPECT_EQ(size, fs::file_size(dir.file("lib.msidx")));
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"lib.msidx"});
  EXPECT_EQ(MotionIndex::open(dir.file("lib.msidx")).clip_count(), 1u);
}

TEST(IndexWriter, UnwritablePlacesAreOutputErrors) {
  TempDir dir;
  try {
    IndexWriter writer(dir.file("no/such/dir/lib.msidx"), {});
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kOutputNotWritable);
    EXPECT_EQ(e.path(), dir.file("no/such/dir/lib.msidx"));
  }
  try {
    IndexWriter writer(dir.path().string(), {});
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kOutputNotWritable);
  }
}

TEST(IndexWriter, RefusesClipsWithOtherJoints) {
  TempDir dir;
  IndexWriter writer(dir.file("lib.msidx"), {});
  writer.add(walking_features(10, 0.0, "/x/a.bvh").view());
  ClipFeatures other = walking_features(10, 0.0, "/x/b.bvh");
  other.joint_labels[3] = "spine";
  EXPECT_EQ(add_error(writer, other.view()), ErrorKind::kIncompatible);
  // The refused clip left no trace: the library still has one clip.
  EXPECT_EQ(writer.clip_count(), 1u);
  writer.add(walking_features(11, 0.2, "/x/c.bvh").view());
  writer.commit();
  const MotionIndex index = MotionIndex::open(dir.file("lib.msidx"));
  ASSERT_EQ(index.clip_count(), 2u);
  EXPECT_EQ(index.clip(1).name, "c");
}

TEST(IndexWriter, RefusesInconsistentSizes) {
  TempDir dir;
  IndexWriter writer(dir.file("lib.msidx"), {});
  const ClipFeatures good = walking_features(10, 0.0, "/x/a.bvh");
  {
    ClipFeatures bad = good;
    bad.rotations.pop_back();
    EXPECT_EQ(add_error(writer, bad.view()), ErrorKind::kCorruptInput);
  }
  {
    ClipFeatures bad = good;
    bad.euler_deg.resize(3);
    EXPECT_EQ(add_error(writer, bad.view()), ErrorKind::kCorruptInput);
  }
  {
    ClipFeatures bad = good;
    bad.fps = std::nan("");
    EXPECT_EQ(add_error(writer, bad.view()), ErrorKind::kCorruptInput);
  }
  {
    ClipFeatures bad = good;
    bad.frame_count = 0;
    bad.rotations.clear();
    bad.euler_deg.clear();
    bad.positions.clear();
    EXPECT_EQ(add_error(writer, bad.view()), ErrorKind::kCorruptInput);
  }
  {
    ClipFeatures bad = good;
    bad.rig_joint_names.pop_back();
    EXPECT_EQ(add_error(writer, bad.view()), ErrorKind::kCorruptInput);
  }
  const std::vector<NamedArray> unnamed = {{"", {1.0}, false}};
  EXPECT_EQ(add_error(writer, good.view(), unnamed), ErrorKind::kInvalidArgument);
  const std::vector<NamedArray> twice = {{"a", {1.0}, false}, {"a", {2.0}, false}};
  EXPECT_EQ(add_error(writer, good.view(), twice), ErrorKind::kInvalidArgument);
  const std::vector<NamedArray> summary = {{"a", {1.0}, true}};
  writer.add(good.view(), summary);
  const std::vector<NamedArray> not_summary = {{"a", {1.0}, false}};
  EXPECT_EQ(add_error(writer, good.view(), not_summary), ErrorKind::kInvalidArgument);
  EXPECT_EQ(writer.clip_count(), 1u);
}

TEST(IndexWriter, DeduplicatesRigsAndStrings) {
  // 50 clips of one rig and 50 of another: two rig records; each clip adds
  // only its block, its directory record and its two strings.
  TempDir dir;
  const ClipFeatures a = walking_features(10, 0.0, "/x/a.bvh");
  const ClipFeatures b = other_rig_features(10, "/x/b.bvh");
  IndexWriter writer(dir.file("lib.msidx"), {});
  for (int i = 0; i < 100; ++i) writer.add(i % 2 == 0 ? a.view() : b.view(), {});
  writer.commit();
  const MotionIndex index = MotionIndex::open(dir.file("lib.msidx"));
  ASSERT_EQ(index.clip_count(), 100u);
  for (std::size_t i = 0; i < 100; ++i) expect_view_equals(index.clip(i), i % 2 == 0 ? a : b);
  EXPECT_EQ(index.clip(0).rig_joint_names.data(), index.clip(98).rig_joint_names.data());
  EXPECT_NE(index.clip(0).rig_joint_names.data(), index.clip(1).rig_joint_names.data());
}

TEST(IndexWriter, RefusesAJointMapItCannotStore) {
  TempDir dir;
  for (const JointMapOverrides& map :
       {JointMapOverrides{{"lelbow", "Left,Elbow"}}, JointMapOverrides{{"lelbow", "a\nb"}},
        JointMapOverrides{{"lelbow", " padded"}}, JointMapOverrides{{"elbow", "x"}}}) {
    try {
      IndexMetadata metadata;
      metadata.joint_map = map;
      IndexWriter writer(dir.file("lib.msidx"), metadata);
      ADD_FAILURE() << "accepted " << map.begin()->second;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    }
  }
  EXPECT_TRUE(entries(dir.path()).empty());
}

}  // namespace
}  // namespace motionsim::testing

#include "motionsim/eval/takes.h"

#include <gtest/gtest.h>

#include "motionsim/core/error.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

TEST(MovementOf, StripsTrailingTakeNumber) {
  // Names from the BCU data set (its README: "the file name without the
  // trailing _NN take number").
  EXPECT_EQ(movement_of("Walk_01.fbx"), "Walk");
  EXPECT_EQ(movement_of("/data/fbx/3_Jumps_02_.fbx"), "3_Jumps");
  EXPECT_EQ(movement_of("1_Punch_1_Kick_03.fbx"), "1_Punch_1_Kick");
  EXPECT_EQ(movement_of("Twirls_04.bvh"), "Twirls");
  EXPECT_EQ(movement_of("Walk12.bvh"), "Walk");
  EXPECT_EQ(movement_of("Walk.bvh"), "Walk");  // no number: the whole name
  EXPECT_EQ(movement_of("01.bvh"), "01");      // nothing would be left
}

TEST(MovementOf, GroupRegexOverrides) {
  EXPECT_EQ(movement_of("subj1_walk_take2.bvh", "_([a-z]+)_take"), "walk");  // first capture group
  EXPECT_EQ(movement_of("subj1_walk_take2.bvh", "^subj[0-9]+"), "subj1");    // whole match
  EXPECT_THROW(movement_of("x.bvh", "("), Error);
  try {
    movement_of("dir/x.bvh", "^y");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidInput);
    EXPECT_EQ(e.path(), "dir/x.bvh");
  }
}

TEST(GroupTakes, SkipsShortAndTrimsLongMovements) {
  const std::vector<std::string> files = {"a/Jump_01.bvh", "a/Jump_02.bvh", "a/Run_01.bvh",
                                          "a/Run_02.bvh",  "a/Run_03.bvh",  "a/Run_04.bvh",
                                          "a/Sit_1.bvh",   "a/Sit_2.bvh",   "a/Sit_3.bvh"};
  const TakeGrouping grouping = group_takes(files);
  ASSERT_EQ(grouping.movements.size(), 2u);
  EXPECT_EQ(grouping.movements[0].name, "Run");
  EXPECT_EQ(grouping.movements[0].takes,
            (std::vector<std::string>{"a/Run_01.bvh", "a/Run_02.bvh", "a/Run_03.bvh"}));
  EXPECT_EQ(grouping.movements[1].name, "Sit");
  ASSERT_EQ(grouping.warnings.size(), 2u);
  EXPECT_NE(grouping.warnings[0].find("'Jump' has 2 takes"), std::string::npos);
  EXPECT_NE(grouping.warnings[1].find("leaving out Run_04.bvh"), std::string::npos);
}

TEST(CollectTakeFiles, ScansFoldersSortedByName) {
  testing::TempDir dir;
  std::filesystem::create_directory(dir.path() / "sub");
  for (const char* name : {"b_02.bvh", "a_01.FBX", "notes.txt", "sub/c_01.bvh"}) {
    testing::write_text_file(dir.path() / name, "x");
  }
  const std::string extra = dir.file("sub/c_01.bvh");
  const std::vector<std::string> files = collect_take_files({dir.path().string(), extra});
  ASSERT_EQ(files.size(), 3u);  // not recursive, but the named file is added
  EXPECT_EQ(std::filesystem::path(files[0]).filename(), "a_01.FBX");
  EXPECT_EQ(std::filesystem::path(files[1]).filename(), "b_02.bvh");
  EXPECT_EQ(std::filesystem::path(files[2]).filename(), "c_01.bvh");
  EXPECT_THROW(collect_take_files({dir.file("missing")}), Error);
  EXPECT_THROW(collect_take_files({dir.file("notes.txt")}), Error);
}

}  // namespace
}  // namespace motionsim

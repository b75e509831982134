#include "motionsim/eval/takes.h"

#include <gtest/gtest.h>

#include <algorithm>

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
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
    EXPECT_EQ(e.path(), "dir/x.bvh");
  }
}

TEST(GroupTakes, SkipsShortAndUsesEveryTakeOfLongMovements) {
  const std::vector<std::string> files = {"a/Jump_01.bvh", "a/Jump_02.bvh", "a/Run_01.bvh",
                                          "a/Run_02.bvh",  "a/Run_03.bvh",  "a/Run_04.bvh",
                                          "a/Sit_1.bvh",   "a/Sit_2.bvh",   "a/Sit_3.bvh"};
  const TakeGrouping grouping = group_takes(files);
  ASSERT_EQ(grouping.movements.size(), 2u);
  EXPECT_EQ(grouping.movements[0].name, "Run");
  // Every take, in a seeded order (a permutation of the four).
  std::vector<std::string> run = grouping.movements[0].takes;
  std::sort(run.begin(), run.end());
  EXPECT_EQ(run, (std::vector<std::string>{"a/Run_01.bvh", "a/Run_02.bvh", "a/Run_03.bvh",
                                           "a/Run_04.bvh"}));
  EXPECT_TRUE(grouping.movements[0].skipped.empty());
  // Exactly three: name order, the paper's.
  EXPECT_EQ(grouping.movements[1].name, "Sit");
  EXPECT_EQ(grouping.movements[1].takes,
            (std::vector<std::string>{"a/Sit_1.bvh", "a/Sit_2.bvh", "a/Sit_3.bvh"}));
  ASSERT_EQ(grouping.skipped_movements.size(), 1u);
  EXPECT_EQ(grouping.skipped_movements[0].name, "Jump");
  ASSERT_EQ(grouping.skipped_movements[0].skipped.size(), 2u);
  EXPECT_EQ(grouping.skipped_movements[0].skipped[0].reason, "movement has fewer than three takes");
  ASSERT_EQ(grouping.warnings.size(), 1u);
  EXPECT_EQ(grouping.warnings[0].kind, "short-movement");
  EXPECT_EQ(grouping.warnings[0].line(),
            "1 movement has fewer than three takes: skipped: Jump (2 takes)");
}

TEST(GroupTakes, DesignIsSeededAndMaxTakesKeepsASeededChoice) {
  std::vector<std::string> files;
  for (int i = 1; i <= 20; ++i) files.push_back("d/Walk_" + std::to_string(100 + i) + ".bvh");
  for (int i = 1; i <= 3; ++i) files.push_back("d/Zed_" + std::to_string(i) + ".bvh");
  const TakeGrouping one = group_takes(files, {}, {0, 1});
  const TakeGrouping again = group_takes(files, {}, {0, 1});
  const TakeGrouping other = group_takes(files, {}, {0, 2});
  EXPECT_EQ(one.movements[0].takes, again.movements[0].takes);  // deterministic
  EXPECT_NE(one.movements[0].takes, other.movements[0].takes);  // the seed matters
  const std::vector<std::string> name_order(files.begin(), files.begin() + 20);
  EXPECT_NE(one.movements[0].takes, name_order);  // not name order
  EXPECT_EQ(one.movements[1].takes, (std::vector<std::string>(files.begin() + 20, files.end())));

  const TakeGrouping capped = group_takes(files, {}, {5, 1});
  ASSERT_EQ(capped.movements[0].takes.size(), 5u);
  // The kept five are the design order's first five; the other 15 skipped.
  EXPECT_EQ(capped.movements[0].takes,
            (std::vector<std::string>(one.movements[0].takes.begin(),
                                      one.movements[0].takes.begin() + 5)));
  ASSERT_EQ(capped.movements[0].skipped.size(), 15u);
  EXPECT_EQ(capped.movements[0].skipped[0].reason, "beyond max_takes (seeded choice)");
  ASSERT_EQ(capped.warnings.size(), 1u);
  EXPECT_EQ(capped.warnings[0].names.size(), 15u);
  EXPECT_NE(capped.warnings[0].line().find("15 takes left out by max_takes"), std::string::npos);
  EXPECT_NE(capped.warnings[0].line().find(" and 12 more"), std::string::npos);
  // A movement of three is untouched by max_takes 3 and over.
  EXPECT_EQ(capped.movements[1].takes, one.movements[1].takes);
  EXPECT_THROW(group_takes(files, {}, {2, 1}), Error);
  EXPECT_THROW(group_takes(files, {}, {-1, 1}), Error);
}

TEST(EvaluationWarningLine, CountAndFirstThreeNames) {
  EvaluationWarning w{"k", "things went wrong", "thing went wrong", {"a", "b", "c", "d", "e"}};
  EXPECT_EQ(w.line(), "5 things went wrong: a, b, c and 2 more");
  w.names = {"a", "b", "c"};
  EXPECT_EQ(w.line(), "3 things went wrong: a, b, c");
  w.names = {"a"};
  EXPECT_EQ(w.line(), "1 thing went wrong: a");
  w.singular = "the {} went wrong";
  EXPECT_EQ(w.line(), "the a went wrong");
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

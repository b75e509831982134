// Columns for people: hand-written tables.

#include "motionsim/jobs/text_table.h"

#include <gtest/gtest.h>

namespace motionsim {
namespace {

TEST(TextTable, PadsToTheWidthAndLeavesLongerTextAlone) {
  EXPECT_EQ(pad("ab", 4), "ab  ");
  EXPECT_EQ(pad("abcdef", 4), "abcdef");
  EXPECT_EQ(pad("", 0), "");
}

TEST(TextTable, ColumnsAreAsWideAsTheirWidestCellPlusTheGap) {
  EXPECT_EQ(text_table({{"a", "bb", "c"}, {"long", "x", "last column unpadded"}}),
            "a     bb  c\n"
            "long  x   last column unpadded\n");
  EXPECT_EQ(text_table({{"a", "b"}, {"cc", "d"}}, 1), "a  b\ncc d\n");
}

TEST(TextTable, ShortRowsAndNoRows) {
  EXPECT_EQ(text_table({}), "");
  EXPECT_EQ(text_table({{"name", "value"}, {"n"}}), "name  value\nn\n");
}

}  // namespace
}  // namespace motionsim

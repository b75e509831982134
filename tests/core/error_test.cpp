#include "motionsim/core/error.h"

#include <gtest/gtest.h>

namespace motionsim {
namespace {

TEST(Error, FormatsPathLineAndMessage) {
  const Error error(ErrorCode::kInvalidInput, "bad channel count", "walk.bvh", 12);
  EXPECT_STREQ(error.what(), "walk.bvh:12: bad channel count");
  EXPECT_EQ(error.code(), ErrorCode::kInvalidInput);
  EXPECT_EQ(error.message(), "bad channel count");
}

TEST(Error, OmitsMissingLineAndPath) {
  EXPECT_STREQ(Error(ErrorCode::kInvalidInput, "truncated", "take.fbx").what(),
               "take.fbx: truncated");
  EXPECT_STREQ(Error(ErrorCode::kUsage, "no metric").what(), "no metric");
}

TEST(Error, CodesAreTheDocumentedExitCodes) {
  EXPECT_EQ(static_cast<int>(ErrorCode::kUsage), 1);
  EXPECT_EQ(static_cast<int>(ErrorCode::kInvalidInput), 2);
  EXPECT_EQ(static_cast<int>(ErrorCode::kIncompatible), 3);
  EXPECT_EQ(static_cast<int>(ErrorCode::kOutput), 4);
}

}  // namespace
}  // namespace motionsim

#include "motionsim/core/error.h"

#include <gtest/gtest.h>

namespace motionsim {
namespace {

TEST(Error, FormatsPathLineAndMessage) {
  const Error error(ErrorKind::kCorruptInput, "bad channel count", "walk.bvh", 12);
  EXPECT_STREQ(error.what(), "walk.bvh:12: bad channel count");
  EXPECT_EQ(error.kind(), ErrorKind::kCorruptInput);
  EXPECT_EQ(error.message(), "bad channel count");
}

TEST(Error, OmitsMissingLineAndPath) {
  EXPECT_STREQ(Error(ErrorKind::kCorruptInput, "truncated", "take.fbx").what(),
               "take.fbx: truncated");
  EXPECT_STREQ(Error(ErrorKind::kInvalidArgument, "no metric").what(), "no metric");
}

TEST(Error, KindsMapToTheDocumentedExitCodes) {
  // README.md's table: 1 usage, 2 unreadable or invalid input, 3
  // incompatible inputs, 4 output.
  EXPECT_EQ(exit_code(ErrorKind::kInvalidArgument), 1);
  EXPECT_EQ(exit_code(ErrorKind::kNotFound), 2);
  EXPECT_EQ(exit_code(ErrorKind::kUnsupported), 2);
  EXPECT_EQ(exit_code(ErrorKind::kCorruptInput), 2);
  EXPECT_EQ(exit_code(ErrorKind::kResourceLimit), 2);
  EXPECT_EQ(exit_code(ErrorKind::kInternal), 2);
  EXPECT_EQ(exit_code(ErrorKind::kIncompatible), 3);
  EXPECT_EQ(exit_code(ErrorKind::kOutputNotWritable), 4);
}

TEST(Error, KindNames) {
  EXPECT_EQ(error_kind_name(ErrorKind::kInvalidArgument), "invalid_argument");
  EXPECT_EQ(error_kind_name(ErrorKind::kNotFound), "not_found");
  EXPECT_EQ(error_kind_name(ErrorKind::kUnsupported), "unsupported");
  EXPECT_EQ(error_kind_name(ErrorKind::kCorruptInput), "corrupt_input");
  EXPECT_EQ(error_kind_name(ErrorKind::kResourceLimit), "resource_limit");
  EXPECT_EQ(error_kind_name(ErrorKind::kIncompatible), "incompatible");
  EXPECT_EQ(error_kind_name(ErrorKind::kOutputNotWritable), "output_not_writable");
  EXPECT_EQ(error_kind_name(ErrorKind::kInternal), "internal");
}

TEST(Error, ShorthandsCarryTheirKindAndField) {
  auto caught = [](auto&& thrower) -> Error {
    try {
      thrower();
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "no Error thrown";
    return Error(ErrorKind::kInternal, "none");
  };
  const Error field = caught([] { throw_invalid_field("k", "k must be at least 1, got 0"); });
  EXPECT_EQ(field.kind(), ErrorKind::kInvalidArgument);
  EXPECT_EQ(field.field(), "k");
  EXPECT_STREQ(field.what(), "k must be at least 1, got 0");
  const Error missing = caught([] { throw_not_found("a.bvh", "no such file"); });
  EXPECT_EQ(missing.kind(), ErrorKind::kNotFound);
  EXPECT_STREQ(missing.what(), "a.bvh: no such file");
  EXPECT_TRUE(missing.field().empty());
  EXPECT_EQ(caught([] { throw_unsupported("a.txt", "x"); }).kind(), ErrorKind::kUnsupported);
  EXPECT_EQ(caught([] { throw_corrupt_input("a.bvh", 3, "x"); }).line(), 3);
  EXPECT_EQ(caught([] { throw_resource_limit("a.fbx", "x"); }).kind(), ErrorKind::kResourceLimit);
  EXPECT_EQ(caught([] { throw_incompatible("x"); }).kind(), ErrorKind::kIncompatible);
  EXPECT_EQ(caught([] { throw_internal("x"); }).kind(), ErrorKind::kInternal);
  EXPECT_EQ(caught([] { throw_invalid_argument("x"); }).kind(), ErrorKind::kInvalidArgument);
}

}  // namespace
}  // namespace motionsim

#include "motionsim/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "motionsim/core/error.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;

int files_in(const fs::path& dir) {
  int count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++count;
  return count;
}

TEST(AtomicFile, WritesAndReplaces) {
  testing::TempDir dir;
  write_file_atomic(dir.file("out.txt"), "first");
  write_file_atomic(dir.file("out.txt"), "second");
  EXPECT_EQ(testing::read_text_file(dir.file("out.txt")), "second");
  EXPECT_EQ(files_in(dir.path()), 1);  // no temporary left behind
}

TEST(AtomicFile, FailureLeavesNoPartialFile) {
  testing::TempDir dir;
  write_file_atomic(dir.file("keep.txt"), "original");
  EXPECT_THROW(write_file_atomic(dir.file("keep.txt"),
                                 [](std::ostream& out) {
                                   out << "partial";
                                   throw std::runtime_error("boom");
                                 }),
               std::runtime_error);
  EXPECT_EQ(testing::read_text_file(dir.file("keep.txt")), "original");
  EXPECT_EQ(files_in(dir.path()), 1);
}

TEST(AtomicFile, MissingFolderIsAnOutputError) {
  testing::TempDir dir;
  try {
    write_file_atomic(dir.file("no/such/dir/out.txt"), "x");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kOutputNotWritable);
    EXPECT_NE(std::string(e.what()).find("out.txt"), std::string::npos);
  }
}

TEST(AtomicFile, RefusesToOverwriteAnInput) {
  testing::TempDir dir;
  write_file_atomic(dir.file("in.bvh"), "x");
  EXPECT_THROW(refuse_overwriting_inputs(dir.file("in.bvh"), {dir.file("in.bvh")}), Error);
  // The same file named another way.
  EXPECT_THROW(refuse_overwriting_inputs(dir.file("./in.bvh"), {dir.file("in.bvh")}), Error);
  EXPECT_NO_THROW(refuse_overwriting_inputs(dir.file("out.bvh"), {dir.file("in.bvh")}));
}

}  // namespace
}  // namespace motionsim

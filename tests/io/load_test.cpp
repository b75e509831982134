#include "motionsim/io/load.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

std::vector<std::uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Bitwise: the same parse of the same bytes.
void expect_same_motion(const Motion& a, const Motion& b) {
  ASSERT_EQ(a.frame_count(), b.frame_count());
  ASSERT_EQ(a.joint_count(), b.joint_count());
  EXPECT_EQ(a.fps(), b.fps());
  const auto names = [](const Motion& m) {
    return std::vector<std::string>(m.skeleton().names().begin(), m.skeleton().names().end());
  };
  const auto parents = [](const Motion& m) {
    return std::vector<int>(m.skeleton().parents().begin(), m.skeleton().parents().end());
  };
  EXPECT_EQ(names(a), names(b));
  EXPECT_EQ(parents(a), parents(b));
  for (int f = 0; f < a.frame_count(); ++f) {
    for (int j = 0; j < a.joint_count(); ++j) {
      EXPECT_EQ(a.rotation(f, j).coeffs(), b.rotation(f, j).coeffs()) << f << "," << j;
      EXPECT_EQ(a.translation(f, j), b.translation(f, j)) << f << "," << j;
    }
  }
}

std::string error_of(const std::function<void()>& load, ErrorKind kind = ErrorKind::kCorruptInput) {
  try {
    load();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

TEST(LoadFromBytes, BvhBytesGiveTheFilesMotion) {
  for (const char* name : {"two_bone_zxy.bvh", "mixed_orders.bvh"}) {
    const std::string path = testing::test_data(name);
    expect_same_motion(load_motion_from_bytes(file_bytes(path), path), load_motion(path));
  }
}

TEST(LoadFromBytes, BrokenBytesGiveTheFilesMessage) {
  for (const char* name :
       {"broken_channel_count.bvh", "broken_missing_brace.bvh", "broken_truncated.bvh"}) {
    const std::string path = testing::test_data(name);
    const std::string from_file = error_of([&] { load_motion(path); });
    EXPECT_EQ(error_of([&] { load_motion_from_bytes(file_bytes(path), path); }), from_file);
    EXPECT_NE(from_file.find(path), std::string::npos) << from_file;
  }
  // The name decides the format and names the file.
  const std::vector<std::uint8_t> bvh = file_bytes(testing::test_data("two_bone_zxy.bvh"));
  EXPECT_NE(error_of([&] { load_motion_from_bytes(bvh, "take.txt"); }, ErrorKind::kUnsupported)
                .find("take.txt"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              load_motion_from_bytes(bvh, "s3://bucket/take.fbx");
            }).find("s3://bucket/take.fbx"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_motion_from_bytes({}, "empty.bvh"); }).find("empty.bvh"),
            std::string::npos);
}

TEST(LoadFromBytes, FbxBytesGiveTheFilesMotion) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const std::string path = (testing::bcu_fbx_dir() / "Walk_01.fbx").string();
  expect_same_motion(load_motion_from_bytes(file_bytes(path), path), load_motion(path));
}

}  // namespace
}  // namespace motionsim

#include "motionsim/core/motion_arrays.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

// The arrays of a loaded motion, as a NumPy caller would hand them over.
struct Buffers {
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<double> offsets, rotations, root_positions, translations, euler;
  std::vector<EulerOrder> orders;
  int frames = 0;
  double fps = 0.0;

  explicit Buffers(const Motion& m) : frames(m.frame_count()), fps(m.fps()) {
    const Skeleton& s = m.skeleton();
    for (int j = 0; j < s.joint_count(); ++j) {
      names.push_back(s.name(j));
      parents.push_back(s.parent(j));
      orders.push_back(s.euler_orders()[j]);
      for (int k = 0; k < 3; ++k) offsets.push_back(s.rest_offsets()[j][k]);
    }
    for (int f = 0; f < m.frame_count(); ++f) {
      for (int k = 0; k < 3; ++k) root_positions.push_back(m.translation(f, 0)[k]);
      for (int j = 0; j < m.joint_count(); ++j) {
        const Eigen::Quaterniond& q = m.rotation(f, j);
        rotations.insert(rotations.end(), {q.w(), q.x(), q.y(), q.z()});
        for (int k = 0; k < 3; ++k) translations.push_back(m.translation(f, j)[k]);
        for (int k = 0; k < 3; ++k) euler.push_back(m.euler(f, j).xyz_deg[k]);
      }
    }
  }

  // Full translations and the Euler channels: everything the motion holds.
  MotionArrays arrays() const {
    MotionArrays a;
    a.joint_names = names;
    a.parents = parents;
    a.offsets = offsets;
    a.frame_count = frames;
    a.fps = fps;
    a.rotations_wxyz = rotations;
    a.translations = translations;
    a.euler_orders = orders;
    a.euler_deg = euler;
    return a;
  }
};

void expect_same_buffers(const Motion& a, const Motion& b) {
  ASSERT_EQ(a.frame_count(), b.frame_count());
  ASSERT_EQ(a.joint_count(), b.joint_count());
  EXPECT_EQ(a.fps(), b.fps());
  for (int f = 0; f < a.frame_count(); ++f) {
    for (int j = 0; j < a.joint_count(); ++j) {
      EXPECT_EQ(a.rotation(f, j).coeffs(), b.rotation(f, j).coeffs()) << f << "," << j;
      EXPECT_EQ(a.translation(f, j), b.translation(f, j)) << f << "," << j;
      EXPECT_EQ(a.euler(f, j).xyz_deg, b.euler(f, j).xyz_deg) << f << "," << j;
    }
  }
}

TEST(MotionFromArrays, ALoadedMotionsOwnArraysRebuildItExactly) {
  // mixed_orders.bvh animates a non-root translation (Head) and uses three
  // different rotation orders.
  const Motion loaded = read_bvh_file(testing::test_data("mixed_orders.bvh"));
  const Buffers buffers(loaded);
  const Motion rebuilt = motion_from_arrays(buffers.arrays());
  expect_same_buffers(loaded, rebuilt);
  for (int j = 0; j < loaded.joint_count(); ++j) {
    EXPECT_EQ(rebuilt.skeleton().name(j), loaded.skeleton().name(j));
    EXPECT_EQ(rebuilt.skeleton().parent(j), loaded.skeleton().parent(j));
    EXPECT_EQ(rebuilt.skeleton().euler_orders()[j], loaded.skeleton().euler_orders()[j]);
    EXPECT_EQ(rebuilt.skeleton().rest_offsets()[j], loaded.skeleton().rest_offsets()[j]);
  }
}

TEST(MotionFromArrays, RootPositionsLeaveOtherJointsAtTheirOffsets) {
  const Motion loaded = read_bvh_file(testing::test_data("two_bone_zxy.bvh"));
  const Buffers buffers(loaded);
  MotionArrays arrays = buffers.arrays();
  arrays.translations = {};
  arrays.root_positions = buffers.root_positions;
  const Motion rebuilt = motion_from_arrays(arrays);
  // two_bone_zxy.bvh animates only the root's position: nothing is lost.
  expect_same_buffers(loaded, rebuilt);
  EXPECT_EQ(rebuilt.translation(1, 1), Eigen::Vector3d(1, 0, 0));  // Elbow's OFFSET
}

TEST(MotionFromArrays, WithoutEulerTheChannelsAreDerivedFromTheRotations) {
  const Motion loaded = read_bvh_file(testing::test_data("mixed_orders.bvh"));
  const Buffers buffers(loaded);
  MotionArrays arrays = buffers.arrays();
  arrays.euler_deg = {};
  const Motion rebuilt = motion_from_arrays(arrays);
  ASSERT_TRUE(rebuilt.has_euler());
  for (int f = 0; f < rebuilt.frame_count(); ++f) {
    for (int j = 0; j < rebuilt.joint_count(); ++j) {
      const Eigen::Quaterniond q =
          euler_to_quaternion(rebuilt.euler(f, j), rebuilt.skeleton().euler_orders()[j]);
      EXPECT_NEAR(std::abs(q.dot(loaded.rotation(f, j))), 1.0, 1e-12) << f << "," << j;
    }
  }
  // The first frame of Hips (ZYX: z 10, y 20, x 30) comes back as authored:
  // away from gimbal lock the decomposition is unique.
  EXPECT_NEAR(rebuilt.euler(0, 0).xyz_deg.x(), 30.0, 1e-9);
  EXPECT_NEAR(rebuilt.euler(0, 0).xyz_deg.y(), 20.0, 1e-9);
  EXPECT_NEAR(rebuilt.euler(0, 0).xyz_deg.z(), 10.0, 1e-9);
}

TEST(MotionFromArrays, DefaultOrderIsZxy) {
  const Motion loaded = read_bvh_file(testing::test_data("two_bone_zxy.bvh"));
  const Buffers buffers(loaded);
  MotionArrays arrays = buffers.arrays();
  arrays.euler_orders = {};
  const Motion rebuilt = motion_from_arrays(arrays);
  for (int j = 0; j < rebuilt.joint_count(); ++j)
    EXPECT_EQ(rebuilt.skeleton().euler_orders()[j], EulerOrder::kZXY);
}

// One broken input per case: what to break and a phrase the message must hold.
struct BadCase {
  const char* name;
  std::function<void(MotionArrays&, std::vector<double>& scratch)> breakage;
  const char* expected;
};

class MotionFromArraysRefuses : public ::testing::TestWithParam<BadCase> {};

TEST_P(MotionFromArraysRefuses, WithAnErrorNamingTheSourceAndTheElement) {
  const Motion loaded = read_bvh_file(testing::test_data("mixed_orders.bvh"));
  const Buffers buffers(loaded);
  MotionArrays arrays = buffers.arrays();
  std::vector<double> scratch;
  GetParam().breakage(arrays, scratch);
  try {
    motion_from_arrays(arrays, "my arrays");
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
    EXPECT_EQ(e.path(), "my arrays");
    EXPECT_NE(std::string(e.what()).find(GetParam().expected), std::string::npos) << e.what();
  }
}

// mixed_orders.bvh: Hips(0) -> Spine(1) -> Head(2); LeftLeg(3) under Hips; 3 frames.
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const BadCase kBadCases[] = {
    {"NoJoints", [](MotionArrays& a, auto&) { a.joint_names.clear(); }, "at least one joint"},
    {"ParentCount", [](MotionArrays& a, auto&) { a.parents.pop_back(); },
     "parents must hold one per joint"},
    {"OffsetSize", [](MotionArrays& a, auto&) { a.offsets = a.offsets.first(6); },
     "offsets must hold joints x 3"},
    {"RotationSize", [](MotionArrays& a, auto&) { a.rotations_wxyz = a.rotations_wxyz.first(8); },
     "rotations must hold frames x joints x 4 = 48"},
    {"NoFrames", [](MotionArrays& a, auto&) { a.frame_count = 0; }, "no frames"},
    {"BothTranslations",
     [](MotionArrays& a, std::vector<double>& s) {
       s.assign(9, 0.0);
       a.root_positions = s;
     },
     "not both or neither"},
    {"NeitherTranslation", [](MotionArrays& a, auto&) { a.translations = {}; },
     "not both or neither"},
    {"ZeroFps", [](MotionArrays& a, auto&) { a.fps = 0.0; }, "fps must be positive"},
    {"NaNFps", [](MotionArrays& a, auto&) { a.fps = kNaN; }, "fps must be positive"},
    {"ParentOutOfRange", [](MotionArrays& a, auto&) { a.parents[2] = 7; },
     "parent of joint 2 'Head' is 7"},
    {"Cycle",
     [](MotionArrays& a, auto&) {
       a.parents[1] = 2;  // Spine <-> Head
     },
     "parents form a cycle: "},
    {"SelfParent", [](MotionArrays& a, auto&) { a.parents[3] = 3; },
     "cycle: 3 'LeftLeg' -> 3 'LeftLeg'"},
    {"RootNotFirst",
     [](MotionArrays& a, auto&) {
       a.parents[0] = 1;
       a.parents[1] = -1;
     },
     "joint 0 must be the root"},
    {"TwoRoots", [](MotionArrays& a, auto&) { a.parents[3] = -1; }, "both have no parent"},
    {"ChildBeforeParent",
     [](MotionArrays& a, auto&) {
       a.parents[1] = 3;  // Spine under LeftLeg, which comes later
       a.parents[3] = 0;
     },
     "joint 1 'Spine' is listed before its parent 3 'LeftLeg'"},
    {"DuplicateName", [](MotionArrays& a, auto&) { a.joint_names[3] = "Spine"; }, "Spine"},
    {"NonFiniteOffset",
     [](MotionArrays& a, std::vector<double>& s) {
       s.assign(a.offsets.begin(), a.offsets.end());
       s[4] = kNaN;
       a.offsets = s;
     },
     "offset"},
    {"NonFiniteRotation",
     [](MotionArrays& a, std::vector<double>& s) {
       s.assign(a.rotations_wxyz.begin(), a.rotations_wxyz.end());
       s[4 * (4 + 2) + 1] = std::numeric_limits<double>::infinity();  // frame 1, joint 2
       a.rotations_wxyz = s;
     },
     "rotations at frame 1, joint 2 'Head' is not finite"},
    {"NonUnitRotation",
     [](MotionArrays& a, std::vector<double>& s) {
       s.assign(a.rotations_wxyz.begin(), a.rotations_wxyz.end());
       for (int k = 0; k < 4; ++k) s[4 * (2 * 4 + 3) + k] *= 1.01;  // frame 2, joint 3
       a.rotations_wxyz = s;
     },
     "rotations at frame 2, joint 3 'LeftLeg' has length 1.01"},
    {"NonFiniteTranslation",
     [](MotionArrays& a, std::vector<double>& s) {
       s.assign(a.translations.begin(), a.translations.end());
       s[3 * 5] = kNaN;  // frame 1, joint 1
       a.translations = s;
     },
     "translations at frame 1, joint 1 'Spine' is not finite"},
    {"NonFiniteRootPosition",
     [](MotionArrays& a, std::vector<double>& s) {
       s.assign(9, 0.0);
       s[7] = kNaN;
       a.translations = {};
       a.root_positions = s;
     },
     "root_positions at frame 2 is not finite"},
    {"EulerDisagrees",
     [](MotionArrays& a, std::vector<double>& s) {
       s.assign(a.euler_deg.begin(), a.euler_deg.end());
       s[3 * 1 + 0] += 1.0;  // frame 0, joint 1, x
       a.euler_deg = s;
     },
     "euler at frame 0, joint 1 'Spine' gives a rotation 0.01745"},
    {"EulerSize", [](MotionArrays& a, auto&) { a.euler_deg = a.euler_deg.first(3); },
     "euler must hold"},
    {"OrderCount", [](MotionArrays& a, auto&) { a.euler_orders.pop_back(); },
     "euler_orders must hold"},
};

INSTANTIATE_TEST_SUITE_P(BadInput, MotionFromArraysRefuses, ::testing::ValuesIn(kBadCases),
                         [](const ::testing::TestParamInfo<BadCase>& case_info) {
                           return std::string(case_info.param.name);
                         });

}  // namespace
}  // namespace motionsim

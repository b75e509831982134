#include "motionsim/io/bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

using testing::test_data;

constexpr double kPi = std::numbers::pi;
double rad(double deg) { return deg * kPi / 180.0; }
double deg(double rad_value) { return rad_value * 180.0 / kPi; }

Eigen::Quaterniond rot(double angle_deg, int axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad(angle_deg), Eigen::Vector3d::Unit(axis)));
}
constexpr int kX = 0;
constexpr int kY = 1;
constexpr int kZ = 2;

std::vector<Eigen::Vector3d> global_positions(const Motion& motion, int frame) {
  std::vector<Eigen::Vector3d> positions(static_cast<std::size_t>(motion.joint_count()));
  compute_global_positions(motion, frame, positions);
  return positions;
}

std::string write_to_string(const Motion& motion) {
  std::ostringstream out;
  write_bvh(motion, out);
  return out.str();
}

void expect_vector_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected,
                        double tolerance) {
  EXPECT_LT((actual - expected).norm(), tolerance)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

void expect_same_rotation(const Eigen::Quaterniond& actual, const Eigen::Quaterniond& expected,
                          double tolerance) {
  EXPECT_LT(actual.angularDistance(expected), tolerance)
      << "actual " << actual.coeffs().transpose() << ", expected " << expected.coeffs().transpose();
}

// Parsing `text` must fail with kCorruptInput naming the file and `line`,
// with `reason` in the message.
void expect_parse_error(const std::string& text, int line, const std::string& reason) {
  try {
    parse_bvh(text, "case.bvh");
    ADD_FAILURE() << "parsed without error; expected: " << reason;
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kCorruptInput);
    EXPECT_EQ(error.path(), "case.bvh");
    EXPECT_EQ(error.line(), line) << error.what();
    EXPECT_NE(error.message().find(reason), std::string::npos) << "message: " << error.what();
    if (line > 0) {
      EXPECT_EQ(std::string(error.what()).rfind("case.bvh:" + std::to_string(line) + ": ", 0), 0u)
          << error.what();
    }
  }
}

// A one-joint hierarchy (lines 1-7, ending with MOTION); `motion_part`
// starts on line 8.
std::string one_joint(const std::string& motion_part) {
  return "HIERARCHY\n"                                   // 1
         "ROOT Hips\n"                                   // 2
         "{\n"                                           // 3
         "\tOFFSET 0 0 0\n"                              // 4
         "\tCHANNELS 3 Zrotation Xrotation Yrotation\n"  // 5
         "}\n"                                           // 6
         "MOTION\n" +                                    // 7
         motion_part;
}

// --- Reading ---------------------------------------------------------------

TEST(BvhRead, TwoBoneSkeletonAndFrameRate) {
  const Motion motion = read_bvh_file(test_data("two_bone_zxy.bvh"));
  const Skeleton& skeleton = motion.skeleton();
  ASSERT_EQ(skeleton.joint_count(), 3);
  EXPECT_EQ(skeleton.name(0), "Root");
  EXPECT_EQ(skeleton.name(1), "Elbow");
  EXPECT_EQ(skeleton.name(2), "Hand");
  EXPECT_EQ(skeleton.parent(0), -1);
  EXPECT_EQ(skeleton.parent(1), 0);
  EXPECT_EQ(skeleton.parent(2), 1);
  EXPECT_EQ(skeleton.rest_offsets()[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_FALSE(skeleton.end_sites()[1].has_value());
  ASSERT_TRUE(skeleton.end_sites()[2].has_value());
  EXPECT_EQ(*skeleton.end_sites()[2], Eigen::Vector3d(0.5, 0, 0));
  const std::vector<Channel> root_channels = {Channel::kXposition, Channel::kYposition,
                                              Channel::kZposition, Channel::kZrotation,
                                              Channel::kXrotation, Channel::kYrotation};
  EXPECT_EQ(std::vector<Channel>(skeleton.channels(0).begin(), skeleton.channels(0).end()),
            root_channels);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(skeleton.euler_orders()[j], EulerOrder::kZXY);
  EXPECT_EQ(motion.frame_count(), 2);
  // Frame Time 0.04 s -> 25 fps.
  EXPECT_NEAR(motion.fps(), 25.0, 1e-12);
  EXPECT_TRUE(motion.has_euler());
  EXPECT_EQ(motion.euler(1, 0).xyz_deg, Eigen::Vector3d(0, 0, 90));
}

TEST(BvhRead, TwoBoneChainHandComputedForwardKinematics) {
  const Motion motion = read_bvh_file(test_data("two_bone_zxy.bvh"));
  // Frame 0 is the rest pose: offsets (1,0,0) twice along X.
  const auto rest = global_positions(motion, 0);
  expect_vector_near(rest[1], {1, 0, 0}, 1e-12);
  expect_vector_near(rest[2], {2, 0, 0}, 1e-12);
  // Frame 1: Root and Elbow each turn 90 degrees about Z. By hand:
  // Elbow = Rz(90) (1,0,0) = (0,1,0); Hand = Elbow + Rz(180) (1,0,0) = (-1,1,0).
  const auto posed = global_positions(motion, 1);
  expect_vector_near(posed[0], {0, 0, 0}, 1e-12);
  expect_vector_near(posed[1], {0, 1, 0}, 1e-12);
  expect_vector_near(posed[2], {-1, 1, 0}, 1e-12);
}

TEST(BvhRead, MixedOrdersPerJointAndChannelSubsets) {
  const Motion motion = read_bvh_file(test_data("mixed_orders.bvh"));
  const Skeleton& skeleton = motion.skeleton();
  ASSERT_EQ(skeleton.joint_count(), 4);
  // Orders are the rotation channels' order; LeftLeg lists Z X, Y is appended.
  EXPECT_EQ(skeleton.euler_orders()[0], EulerOrder::kZYX);
  EXPECT_EQ(skeleton.euler_orders()[1], EulerOrder::kXYZ);
  EXPECT_EQ(skeleton.euler_orders()[2], EulerOrder::kYZX);
  EXPECT_EQ(skeleton.euler_orders()[3], EulerOrder::kZXY);
  EXPECT_EQ(skeleton.name(3), "LeftLeg");
  EXPECT_EQ(skeleton.parent(3), 0);
  EXPECT_EQ(skeleton.channels(3).size(), 2u);
  EXPECT_EQ(*skeleton.end_sites()[2], Eigen::Vector3d(0, 3, 0));
  EXPECT_EQ(*skeleton.end_sites()[3], Eigen::Vector3d(0, -8, 0));

  // Values of frame 0 as written in the file (Euler xyz in degrees).
  EXPECT_EQ(motion.euler(0, 0).xyz_deg, Eigen::Vector3d(30, 20, 10));
  EXPECT_EQ(motion.euler(0, 1).xyz_deg, Eigen::Vector3d(5, -15, 25));
  EXPECT_EQ(motion.euler(0, 2).xyz_deg, Eigen::Vector3d(60, -40, 50));
  EXPECT_EQ(motion.euler(0, 3).xyz_deg, Eigen::Vector3d(-30, 0, 15));  // missing Yrotation is 0
  // Rotations follow each joint's product order, built here axis by axis.
  expect_same_rotation(motion.rotation(0, 0), rot(10, kZ) * rot(20, kY) * rot(30, kX), 1e-12);
  expect_same_rotation(motion.rotation(0, 1), rot(5, kX) * rot(-15, kY) * rot(25, kZ), 1e-12);
  expect_same_rotation(motion.rotation(0, 2), rot(-40, kY) * rot(50, kZ) * rot(60, kX), 1e-12);
  expect_same_rotation(motion.rotation(0, 3), rot(15, kZ) * rot(-30, kX), 1e-12);

  // Position channels are absolute local translations; a joint without
  // them keeps its OFFSET.
  EXPECT_EQ(motion.translation(1, 0), Eigen::Vector3d(1.5, 2, 3.25));
  EXPECT_EQ(motion.translation(2, 2), Eigen::Vector3d(0.2, 5.5, 0));
  EXPECT_EQ(motion.translation(2, 1), Eigen::Vector3d(0, 10, 0));
  EXPECT_EQ(motion.translation(2, 3), Eigen::Vector3d(2, -1, 0));
}

TEST(BvhRead, EulerCurvesAreUnwrapped) {
  const Motion motion = read_bvh_file(test_data("mixed_orders.bvh"));
  // Hips Zrotation is 10, 170, -170 in the file: the step 170 -> -170 is a
  // 20 degree turn, stored as 190.
  EXPECT_DOUBLE_EQ(motion.euler(1, 0).xyz_deg.z(), 170.0);
  EXPECT_DOUBLE_EQ(motion.euler(2, 0).xyz_deg.z(), 190.0);
  // The rotation is the same either way.
  expect_same_rotation(motion.rotation(2, 0), rot(-170, kZ) * rot(20, kY) * rot(30, kX), 1e-12);
}

TEST(BvhRead, BlenderStyleRootPositionReplacesOffset) {
  // Blender writes the first frame's root position into the OFFSET as well;
  // adding both would double it.
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 1 2 3\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  JOINT Spine\n  {\n    OFFSET 0 1 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.5\n"
      "1 2 3 0 0 0 0 0 0\n"
      "4 5 6 0 0 0 0 0 0\n";
  const Motion motion = parse_bvh(text, "blender.bvh");
  EXPECT_EQ(motion.skeleton().rest_offsets()[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(motion.translation(0, 0), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(motion.translation(1, 0), Eigen::Vector3d(4, 5, 6));
  // Spine sits one unit above the root: (4,5,6) + (0,1,0).
  expect_vector_near(global_positions(motion, 1)[1], {4, 6, 6}, 1e-12);
  EXPECT_DOUBLE_EQ(motion.fps(), 2.0);
}

TEST(BvhRead, RootWithoutChannelsAndJointWithSixChannels) {
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 1 2 3\n  CHANNELS 0\n"
      "  JOINT Arm\n  {\n    OFFSET 0 1 0\n"
      "    CHANNELS 6 Zrotation Xposition Yrotation Yposition Xrotation Zposition\n"
      "    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n"
      "90 7 0 8 0 9\n";
  const Motion motion = parse_bvh(text, "zero.bvh");
  EXPECT_TRUE(motion.skeleton().channels(0).empty());
  EXPECT_EQ(motion.skeleton().euler_orders()[0],
            EulerOrder::kXYZ);  // no rotation channel: X, Y, Z appended
  EXPECT_EQ(motion.translation(0, 0), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(motion.translation(0, 1), Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(motion.skeleton().euler_orders()[1], EulerOrder::kZYX);
  // Root at (1,2,3); Arm at (1,2,3) + (7,8,9) with Rz(90).
  const auto positions = global_positions(motion, 0);
  expect_vector_near(positions[1], {8, 10, 12}, 1e-12);
}

TEST(BvhRead, RootWithPositionsOnlyAndMissingPositionAxes) {
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 1 2 3\n  CHANNELS 3 Xposition Yposition Zposition\n"
      "  JOINT Arm\n  {\n    OFFSET 4 5 6\n    CHANNELS 3 Zposition Xposition Yrotation\n"
      "  }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n"
      "10 20 30 -6 -4 45\n";
  const Motion motion = parse_bvh(text, "partial.bvh");
  EXPECT_EQ(motion.translation(0, 0), Eigen::Vector3d(10, 20, 30));
  expect_same_rotation(motion.rotation(0, 0), Eigen::Quaterniond::Identity(), 1e-15);
  // Z and X replaced, Y keeps the OFFSET's 5.
  EXPECT_EQ(motion.translation(0, 1), Eigen::Vector3d(-4, 5, -6));
  EXPECT_EQ(motion.skeleton().euler_orders()[1], EulerOrder::kYXZ);
  expect_same_rotation(motion.rotation(0, 1), rot(45, kY), 1e-12);
}

TEST(BvhRead, CrlfTabsExponentsAndLooseLayout) {
  const std::string plain =
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\n"
      "JOINT Left Arm\n{\nOFFSET 1 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.01\n"
      "15 -0.25 1000 30 0 0 0.001 0 0\n"
      "1 2 3 4 5 6 7 8 9\n";
  // Same content: UTF-8 BOM, CRLF, tabs, exponents, a leading '+', a brace
  // on the ROOT line, lower-case channel names, blank lines and spaces
  // before the colons.
  const std::string loose =
      "\xEF\xBB\xBFHIERARCHY\r\nROOT Hips {\r\n\tOFFSET\t0\t0\t0\r\n"
      "\tCHANNELS 6 xposition YPOSITION Zposition Zrotation Xrotation Yrotation\r\n"
      "\tJOINT Left Arm\r\n\t{\r\n\t\tOFFSET 1e0 0 0\r\n\t\tCHANNELS 3 Zrotation Xrotation "
      "Yrotation\r\n\t}\r\n}\r\n"
      "MOTION\r\n\r\nFrames :\t2\r\nFrame   Time:\t1E-2\r\n"
      "1.5e1\t-2.5E-1 1e+3 +3e1 0 0 1e-3 0 0  \r\n"
      "\r\n"
      "1 2 3 4 5 6 7 8 9\r\n\r\n";
  const Motion a = parse_bvh(plain, "plain.bvh");
  const Motion b = parse_bvh(loose, "loose.bvh");
  EXPECT_EQ(b.skeleton().name(1), "Left Arm");  // names may contain blanks
  EXPECT_EQ(a.fps(), b.fps());
  EXPECT_EQ(a.skeleton().rest_offsets()[1], b.skeleton().rest_offsets()[1]);
  ASSERT_EQ(b.frame_count(), 2);
  for (int f = 0; f < 2; ++f) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ(a.euler(f, j).xyz_deg, b.euler(f, j).xyz_deg);
      EXPECT_EQ(a.translation(f, j), b.translation(f, j));
    }
  }
  // 1.5e1 and 1e+3 are 15 and 1000 exactly.
  EXPECT_EQ(b.translation(0, 0), Eigen::Vector3d(15, -0.25, 1000));
  EXPECT_EQ(b.euler(0, 1).xyz_deg.z(), 0.001);
}

TEST(BvhRead, TinyUnderflowingValueIsZeroNotAnError) {
  const Motion motion =
      parse_bvh(one_joint("Frames: 1\nFrame Time: 0.5\n1e-400 0 0\n"), "tiny.bvh");
  EXPECT_EQ(motion.euler(0, 0).xyz_deg.z(), 0.0);
}

// --- Malformed input -------------------------------------------------------

TEST(BvhMalformed, EmptyAndBinaryFiles) {
  expect_parse_error("", 0, "empty");
  expect_parse_error(" \n\r\n\t\n", 0, "empty");
  const std::string binary(
      "\x7f"
      "ELF\x02\x01\x01\x00\x00\x00\xff\xfe",
      12);
  expect_parse_error(binary, 1, "not a BVH file");
  expect_parse_error("HIERARCHY\nJOINT Hips\n", 2, "expected ROOT");
}

TEST(BvhMalformed, Braces) {
  expect_parse_error("HIERARCHY\nROOT Hips\nOFFSET 0 0 0\n", 3, "expected '{' after joint 'Hips'");
  expect_parse_error(
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\nJOINT A\n{\nOFFSET 0 0 0\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 1\n0\n",
      10, "MOTION inside joint 'Hips' (missing '}')");
  expect_parse_error("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n", 4,
                     "file ends inside joint 'Hips' (missing '}')");
  expect_parse_error("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n}\n}\nMOTION\n", 6, "expected MOTION");
  expect_parse_error("HIERARCHY\nROOT Hips\n{\n{\n", 4, "unexpected '{'");
  expect_parse_error("HIERARCHY\nROOT Hips\n{\nEnd Site\nOFFSET 0 0 0\n", 5,
                     "expected '{' after End Site");
}

TEST(BvhMalformed, BrokenFilesOnDisk) {
  const struct {
    const char* name;
    int line;
    const char* reason;
  } cases[] = {
      {"broken_missing_brace.bvh", 7, "expected '{' after joint 'Spine'"},
      {"broken_channel_count.bvh", 15, "frame 2 has 5 values, expected 6"},
      {"broken_truncated.bvh", 11, "file ends after 2 of the 4 frames"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = test_data(c.name);
    try {
      read_bvh_file(path);
      ADD_FAILURE() << "no error";
    } catch (const Error& error) {
      EXPECT_EQ(error.kind(), ErrorKind::kCorruptInput);
      EXPECT_EQ(error.path(), path);
      EXPECT_EQ(error.line(), c.line) << error.what();
      EXPECT_NE(error.message().find(c.reason), std::string::npos) << error.what();
    }
  }
}

TEST(BvhMalformed, KeywordsOffsetsAndChannels) {
  const std::string head = "HIERARCHY\nROOT Hips\n{\n";  // lines 1-3
  expect_parse_error(head + "ROTATION 1 2 3\n", 4, "unknown keyword 'ROTATION'");
  expect_parse_error(head + "OFFSET 1 2\n", 4, "OFFSET needs 3 numbers");
  expect_parse_error(head + "OFFSET 1 2 3 4\n", 4, "more than 3 numbers");
  expect_parse_error(head + "OFFSET 1 x 3\n", 4, "'x' is not a number");
  expect_parse_error(head + "OFFSET 1 2 nan\n", 4, "'nan' is not finite");
  expect_parse_error(head + "OFFSET 1 2 -2e12\n", 4, "'-2e12' is out of range");
  expect_parse_error(head + "OFFSET 0 0 0\nOFFSET 0 0 0\n", 5, "a second OFFSET");
  expect_parse_error(head + "CHANNELS 7 Xrotation\n", 4, "CHANNELS count must be 0 to 6");
  expect_parse_error(head + "CHANNELS three\n", 4, "CHANNELS count must be 0 to 6");
  expect_parse_error(head + "CHANNELS 3 Xrotation Yrotation\n", 4,
                     "announces 3 channels but lists 2");
  expect_parse_error(head + "CHANNELS 1 Xrotation Yrotation\n", 4, "but lists more");
  expect_parse_error(head + "CHANNELS 2 Xrotation Wrotation\n", 4, "unknown channel 'Wrotation'");
  expect_parse_error(head + "CHANNELS 2 Xrotation xrotation\n", 4, "listed twice");
  expect_parse_error(head + "CHANNELS 0\n}\n", 5, "joint 'Hips' has no OFFSET");
  expect_parse_error(head + "OFFSET 0 0 0\nEnd Site\n{\nCHANNELS 1 Xrotation\n", 7,
                     "End Site cannot have CHANNELS");
  expect_parse_error(head + "OFFSET 0 0 0\nEnd Site\n{\nJOINT A\n", 7,
                     "End Site cannot contain a JOINT");
  expect_parse_error(head + "OFFSET 0 0 0\nEnd Site\n{\nOFFSET 0 0 0\n}\nEnd Site\n", 9,
                     "second End Site");
  expect_parse_error(head + "OFFSET 0 0 0\nJOINT\n", 5, "JOINT without a name");
  expect_parse_error(head + "OFFSET 0 0 0\nJOINT Hips\n", 5, "'Hips' is used twice");
  expect_parse_error(head +
                         "OFFSET 0 0 0\nJOINT A\x01"
                         "B\n",
                     5, "'A?B' contains a control character");
  expect_parse_error(head + "OFFSET 0 0 0\nROOT Other\n", 5, "ROOT inside a joint");
  expect_parse_error(head + "OFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nROOT Other\n", 7,
                     "a second ROOT");
  expect_parse_error(head + "OFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n\n", 6,
                     "declares no channels");
}

TEST(BvhMalformed, MotionHeader) {
  expect_parse_error(one_joint(""), 7, "file ends before 'Frames:' (truncated MOTION block)");
  expect_parse_error(one_joint("\n\n"), 9, "file ends before 'Frames:'");
  expect_parse_error(one_joint("Frames: 2\n"), 8, "file ends before 'Frame Time:'");
  expect_parse_error(one_joint("Frames 2\n"), 8, "expected 'Frames: <count>'");
  expect_parse_error(one_joint("Frames: 0\nFrame Time: 0.5\n"), 8, "zero frames");
  expect_parse_error(one_joint("Frames: -3\nFrame Time: 0.5\n"), 8, "must be positive");
  expect_parse_error(one_joint("Frames: 2.5\nFrame Time: 0.5\n"), 8, "not an integer");
  expect_parse_error(one_joint("Frames: 99999999999999999999999\n"), 8, "out of range");
  expect_parse_error(one_joint("Frames: 2\nFrameTime: 0.5\n"), 9,
                     "expected 'Frame Time: <seconds>'");
  expect_parse_error(one_joint("Frames: 2\nFrame Time: 0\n"), 9, "Frame Time must be positive");
  expect_parse_error(one_joint("Frames: 2\nFrame Time: -0.5\n"), 9, "Frame Time must be positive");
  expect_parse_error(one_joint("Frames: 2\nFrame Time: nan\n"), 9, "not finite");
  expect_parse_error(one_joint("Frames: 2\nFrame Time: 1e-320\n"), 9, "too small");
  expect_parse_error(one_joint("Frames: 2\nFrame Time: 1e7\n"), 9, "out of range");
}

TEST(BvhMalformed, AbsurdCountsRefusedBeforeAllocation) {
  // 10^12 frames x 1 joint is over kMaxMotionSamples.
  expect_parse_error(one_joint("Frames: 1000000000000\nFrame Time: 0.5\n0 0 0\n"), 8,
                     "exceeds the limit");
  // 10^6 frames of 3 values need at least 6 bytes each; 6 bytes follow.
  expect_parse_error(one_joint("Frames: 1000000\nFrame Time: 0.5\n0 0 0\n"), 8,
                     "too few to hold them");
}

TEST(BvhMalformed, CheapFrameLinesForManyJointsAreRefused) {
  // 5,000 joints of which only the root has a channel: each frame line is
  // "0\n", yet every frame costs 5,000 samples. 10,000 frames (20 KB of
  // text) claim 5e7 samples (4 GB), under kMaxMotionSamples but absurd for
  // the bytes; refused before allocation.
  std::string text = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int k = 1; k < 5'000; ++k) text += "JOINT J" + std::to_string(k) + "\n{\nOFFSET 0 0 0\n}\n";
  text += "}\nMOTION\n";
  const int frames_line = 6 + 4 * 4'999 + 1 + 1;  // after the root's '}' and MOTION
  text += "Frames: 10000\nFrame Time: 1\n";
  for (int f = 0; f < 10'000; ++f) text += "0\n";
  expect_parse_error(text, frames_line, "can plausibly describe");
}

TEST(BvhMalformed, FrameLines) {
  // Lines 8-9; frames from line 10. Each case holds enough bytes for two
  // frames, so that the size check before allocation does not answer first.
  const std::string header = "Frames: 2\nFrame Time: 0.5\n";
  expect_parse_error(one_joint(header + "1 2 3\n4.0 5.0\n"), 11,
                     "frame 2 has 2 values, expected 3");
  expect_parse_error(one_joint(header + "1 2 3 4\n1 2 3\n"), 10,
                     "frame 1 has 4 values, expected 3");
  expect_parse_error(one_joint(header + "1 abc 3\n1 2 3\n"), 10, "frame 1: 'abc' is not a number");
  expect_parse_error(one_joint(header + "1 2,5 3\n1 2 3\n"), 10, "'2,5' is not a number");
  expect_parse_error(one_joint(header + "1 2 3\n1 nan 3\n"), 11, "frame 2: 'nan' is not finite");
  expect_parse_error(one_joint(header + "1 -inf 3\n1 2 3\n"), 10, "'-inf' is not finite");
  expect_parse_error(one_joint(header + "1 1e999 3\n1 2 3\n"), 10, "'1e999' is not finite");
  expect_parse_error(one_joint(header + "1 2 3\n1 1e300 3\n"), 11, "'1e300' is out of range");
  // Long enough to pass the size check, short of one line.
  expect_parse_error(one_joint(header + "1.00 2.00 3.00\n"), 10,
                     "file ends after 1 of the 2 frames announced by 'Frames:' on line 8");
  expect_parse_error(one_joint(header + "1 2 3\n4 5 6\n7 8 9\n"), 12,
                     "more frame lines than the 2 announced");
}

TEST(BvhMalformed, TooManyJoints) {
  // A root with 10,000 children is 10,001 joints; child k's JOINT line is 6 + 4k.
  std::string text = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int k = 0; k < 10'000; ++k) text += "JOINT J" + std::to_string(k) + "\n{\nOFFSET 0 0 0\n}\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 1\n0\n";
  expect_parse_error(text, 6 + 4 * 9'999, "more than 10000 joints");
}

TEST(BvhMalformed, NestingTooDeepIsAnErrorNotACrash) {
  // One joint per line: the joint on line 2 + k opens nesting level k + 1.
  // 100,000 levels would overflow a recursive parser.
  std::string text = "HIERARCHY\nROOT J0 {\n";
  for (int k = 1; k < 100'000; ++k) text += "JOINT J" + std::to_string(k) + " {\n";
  expect_parse_error(text, 1'002, "nested deeper than 1000 levels");
}

TEST(BvhMalformed, NestingOfExactlyTheLimitIsAccepted) {
  std::string text = "HIERARCHY\nROOT J0 {\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n";
  for (int k = 1; k < 1'000; ++k) text += "JOINT J" + std::to_string(k) + " {\nOFFSET 0 1 0\n";
  text += "End Site {\nOFFSET 0 1 0\n}\n";
  for (int k = 0; k < 1'000; ++k) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 1\n90\n";
  const Motion motion = parse_bvh(text, "deep.bvh");
  ASSERT_EQ(motion.joint_count(), 1'000);
  // Root turned 90 about Z: the chain of 999 unit offsets along Y points along -X.
  expect_vector_near(global_positions(motion, 0)[999], {-999, 0, 0}, 1e-9);
  // Written back and read again (the writer is iterative too).
  const Motion again = parse_bvh(write_to_string(motion), "deep2.bvh");
  EXPECT_EQ(again.joint_count(), 1'000);
  EXPECT_TRUE(again.skeleton().end_sites()[999].has_value());
}

TEST(BvhReadFile, MissingDirectoryAndOversizedFiles) {
  const testing::TempDir dir;
  try {
    read_bvh_file(dir.file("absent.bvh"));
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kNotFound);
    EXPECT_EQ(error.path(), dir.file("absent.bvh"));
    EXPECT_NE(error.message().find("no such file"), std::string::npos) << error.what();
  }
  try {
    read_bvh_file(dir.path().string());
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kUnsupported);
    EXPECT_NE(error.message().find("is a directory"), std::string::npos) << error.what();
  }
  // A sparse file just over 2 GiB: refused from its size, without reading it.
  const std::string huge = dir.file("huge.bvh");
  testing::write_text_file(huge, "HIERARCHY\n");
  std::filesystem::resize_file(huge, (std::uintmax_t{2} << 30) + 1);
  try {
    read_bvh_file(huge);
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kResourceLimit);
    EXPECT_NE(error.message().find("larger than the 2 GiB limit"), std::string::npos)
        << error.what();
  }
}

// --- Writing and round trips -----------------------------------------------

void expect_same_skeleton(const Skeleton& a, const Skeleton& b) {
  ASSERT_EQ(a.joint_count(), b.joint_count());
  for (int j = 0; j < a.joint_count(); ++j) {
    SCOPED_TRACE(a.name(j));
    EXPECT_EQ(a.name(j), b.name(j));
    EXPECT_EQ(a.parent(j), b.parent(j));
    EXPECT_EQ(a.rest_offsets()[j], b.rest_offsets()[j]);
    EXPECT_EQ(a.euler_orders()[j], b.euler_orders()[j]);
    EXPECT_EQ(a.end_sites()[j], b.end_sites()[j]);
    EXPECT_EQ(std::vector<Channel>(a.channels(j).begin(), a.channels(j).end()),
              std::vector<Channel>(b.channels(j).begin(), b.channels(j).end()));
  }
}

void expect_same_values(const Motion& a, const Motion& b, double tolerance) {
  ASSERT_EQ(a.frame_count(), b.frame_count());
  ASSERT_EQ(a.joint_count(), b.joint_count());
  ASSERT_TRUE(b.has_euler());
  for (int f = 0; f < a.frame_count(); ++f) {
    for (int j = 0; j < a.joint_count(); ++j) {
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_NEAR(a.euler(f, j).xyz_deg[axis], b.euler(f, j).xyz_deg[axis], tolerance)
            << "frame " << f << " joint " << j << " axis " << axis;
        EXPECT_NEAR(a.translation(f, j)[axis], b.translation(f, j)[axis], tolerance)
            << "frame " << f << " joint " << j << " axis " << axis;
      }
    }
  }
}

TEST(BvhRoundTrip, ReadWriteReadReproducesSkeletonAndEveryValue) {
  for (const char* name : {"mixed_orders.bvh", "two_bone_zxy.bvh"}) {
    SCOPED_TRACE(name);
    const Motion first = read_bvh_file(test_data(name));
    const std::string text = write_to_string(first);
    const Motion second = parse_bvh(text, "written.bvh");
    expect_same_skeleton(first.skeleton(), second.skeleton());
    expect_same_values(first, second, 1e-6);
    EXPECT_NEAR(second.fps(), first.fps(), 1e-9 * first.fps());
    // Shortest exact number formatting: writing again gives the same text.
    EXPECT_EQ(write_to_string(second), text);
  }
}

TEST(BvhRoundTrip, ThroughFilesAtomically) {
  const testing::TempDir dir;
  const Motion first = read_bvh_file(test_data("mixed_orders.bvh"));
  const std::string path = dir.file("out.bvh");
  write_bvh_file(first, path);
  const Motion second = read_bvh_file(path);
  expect_same_skeleton(first.skeleton(), second.skeleton());
  expect_same_values(first, second, 1e-6);
  // Only the output is left in the folder (no temporary file).
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path()))
    ++files;
  EXPECT_EQ(files, 1);
}

TEST(BvhRoundTrip, UnwrappedCurvesWithExactHalfTurnStepsSurvive) {
  // Steps of exactly 180 degrees are where unwrapping is not idempotent
  // (a -180 step turns into +180 when unwrapped again); the writer must
  // still make the read-back values equal the stored ones.
  const std::string text = one_joint(
      "Frames: 7\nFrame Time: 0.5\n"
      "0 0 0\n180 180 -180\n0 0 0\n-180 170 180\n90 -170 0\n-90 10 180\n370 -350 720\n");
  const Motion first = parse_bvh(text, "halfturn.bvh");
  const double raw_z[7] = {0, 180, 0, -180, 90, -90, 370};
  for (int f = 0; f < 7; ++f) {
    const double z = first.euler(f, 0).xyz_deg.z();
    // Stored values equal the file's modulo 360 and never step more than 180.
    EXPECT_NEAR(std::remainder(z - raw_z[f], 360.0), 0.0, 1e-9) << "frame " << f;
    if (f > 0) {
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_LE(std::abs(first.euler(f, 0).xyz_deg[axis] - first.euler(f - 1, 0).xyz_deg[axis]),
                  180.0 + 1e-9);
      }
    }
  }
  const Motion second = parse_bvh(write_to_string(first), "again.bvh");
  expect_same_values(first, second, 1e-6);
  const Motion third = parse_bvh(write_to_string(second), "third.bvh");
  expect_same_values(first, third, 1e-6);
}

// The same pose written with three channel orders. The ZXY angles are
// chosen; the XYZ and ZYX ones are derived from the rotation matrix
// R = Rz(30) Rx(45) Ry(60) with the closed-form inverses:
//   XYZ, R = Rx(a) Ry(b) Rz(c): b = asin(R02), a = atan2(-R12, R22), c = atan2(-R01, R00)
//   ZYX, R = Rz(a) Ry(b) Rx(c): b = -asin(R20), a = atan2(R10, R00), c = atan2(R21, R22)
std::string chain_text(const std::string& rotation_channels,
                       const Eigen::Vector3d& angles_in_channel_order) {
  std::ostringstream frame;
  frame.precision(17);
  frame << "0.5 -1 2";
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < 3; ++i) frame << ' ' << angles_in_channel_order[i];
  }
  frame << " 0 0 0";
  return "HIERARCHY\nROOT Root\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition " +
         rotation_channels + "\n JOINT Mid\n {\n  OFFSET 0 2 0\n  CHANNELS 3 " + rotation_channels +
         "\n  JOINT Tip\n  {\n   OFFSET 1 0 0\n   CHANNELS 3 " + rotation_channels +
         "\n   End Site\n   {\n    OFFSET 1 0 0\n   }\n  }\n }\n}\n"
         "MOTION\nFrames: 1\nFrame Time: 0.0333333333333\n" +
         frame.str() + "\n";
}

TEST(BvhForwardKinematics, SamePoseInThreeChannelOrders) {
  const Eigen::Matrix3d r = (rot(30, kZ) * rot(45, kX) * rot(60, kY)).toRotationMatrix();
  const Eigen::Vector3d xyz(deg(std::atan2(-r(1, 2), r(2, 2))), deg(std::asin(r(0, 2))),
                            deg(std::atan2(-r(0, 1), r(0, 0))));  // a, b, c for X, Y, Z
  const Eigen::Vector3d zyx(deg(std::atan2(r(1, 0), r(0, 0))), deg(-std::asin(r(2, 0))),
                            deg(std::atan2(r(2, 1), r(2, 2))));  // a, b, c for Z, Y, X
  const Motion zxy_motion =
      parse_bvh(chain_text("Zrotation Xrotation Yrotation", {30, 45, 60}), "zxy.bvh");
  const Motion xyz_motion = parse_bvh(chain_text("Xrotation Yrotation Zrotation", xyz), "xyz.bvh");
  const Motion zyx_motion = parse_bvh(chain_text("Zrotation Yrotation Xrotation", zyx), "zyx.bvh");
  EXPECT_EQ(xyz_motion.skeleton().euler_orders()[1], EulerOrder::kXYZ);
  EXPECT_EQ(zyx_motion.skeleton().euler_orders()[1], EulerOrder::kZYX);

  // Expected: root at p, Mid = p + R (0,2,0), Tip = Mid + R R (1,0,0).
  const Eigen::Vector3d p(0.5, -1, 2);
  const Eigen::Vector3d mid = p + r * Eigen::Vector3d(0, 2, 0);
  const Eigen::Vector3d tip = mid + r * r * Eigen::Vector3d(1, 0, 0);
  for (const Motion* motion : {&zxy_motion, &xyz_motion, &zyx_motion}) {
    const auto positions = global_positions(*motion, 0);
    expect_vector_near(positions[0], p, 1e-12);
    expect_vector_near(positions[1], mid, 1e-12);
    expect_vector_near(positions[2], tip, 1e-12);
  }
}

// A skeleton without channel lists (as FBX or the generator build them).
std::shared_ptr<const Skeleton> built_skeleton(const Eigen::Quaterniond& arm_pre_rotation) {
  std::vector<JointDesc> joints(4);
  joints[0].name = "Root";
  joints[0].euler_order = EulerOrder::kYXZ;
  joints[0].rest_offset = {0, 1, 0};
  joints[1].name = "Arm";
  joints[1].parent = 0;
  joints[1].rest_offset = {1, 0, 0};
  joints[1].euler_order = EulerOrder::kXZY;
  joints[1].pre_rotation = arm_pre_rotation;
  joints[2].name = "Leg";
  joints[2].parent = 0;
  joints[2].rest_offset = {0, -1, 0};
  joints[2].euler_order = EulerOrder::kZYX;
  joints[3].name = "Hand";
  joints[3].parent = 1;
  joints[3].rest_offset = {0.5, 0, 0};
  joints[3].end_site = Eigen::Vector3d(0.25, 0, 0);
  return std::make_shared<const Skeleton>(std::move(joints));
}

// A few frames of arbitrary rotations and translations.
void pose(Motion& motion) {
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (int j = 0; j < motion.joint_count(); ++j) {
      const double t = 0.3 * f + 0.7 * j;
      const Eigen::Quaterniond animated =
          rot(40 * std::sin(t), kX) * rot(25 * f - 60, kY) * rot(15 + 10 * j, kZ);
      motion.rotation(f, j) = motion.skeleton().pre_rotations()[j] * animated;
    }
    motion.translation(f, 0) = Eigen::Vector3d(0.1 * f, 1 + 0.01 * f, -0.2 * f);
  }
  motion.translation(2, 2) = Eigen::Vector3d(0, -1.5, 0);  // one animated non-root translation
}

void expect_same_forward_kinematics(const Motion& a, const Motion& b, double tolerance) {
  ASSERT_EQ(a.frame_count(), b.frame_count());
  for (int f = 0; f < a.frame_count(); ++f) {
    const auto pa = global_positions(a, f);
    const auto pb = global_positions(b, f);
    for (int j = 0; j < a.joint_count(); ++j) {
      SCOPED_TRACE("frame " + std::to_string(f) + " joint " + a.skeleton().name(j));
      const int k = *b.skeleton().find(a.skeleton().name(j));
      expect_vector_near(pb[k], pa[j], tolerance);
    }
  }
}

TEST(BvhWrite, DefaultLayoutAndDecomposedRotations) {
  Motion motion(built_skeleton(Eigen::Quaterniond::Identity()), 30.0, 5, false);
  pose(motion);
  const Motion back = parse_bvh(write_to_string(motion), "default.bvh");
  const Skeleton& skeleton = back.skeleton();
  // Written depth first: Root, Arm, Hand, Leg.
  ASSERT_EQ(skeleton.joint_count(), 4);
  EXPECT_EQ(skeleton.name(2), "Hand");
  EXPECT_EQ(skeleton.name(3), "Leg");
  // Root: positions + rotations in its order (YXZ); Arm: rotations in XZY;
  // Leg: its translation is animated at frame 2, so positions are added.
  const std::vector<Channel> root = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                     Channel::kYrotation, Channel::kXrotation, Channel::kZrotation};
  const std::vector<Channel> arm = {Channel::kXrotation, Channel::kZrotation, Channel::kYrotation};
  EXPECT_EQ(std::vector<Channel>(skeleton.channels(0).begin(), skeleton.channels(0).end()), root);
  EXPECT_EQ(std::vector<Channel>(skeleton.channels(1).begin(), skeleton.channels(1).end()), arm);
  EXPECT_EQ(skeleton.channels(3).size(), 6u);
  EXPECT_EQ(skeleton.euler_orders()[1], EulerOrder::kXZY);
  EXPECT_EQ(*skeleton.end_sites()[2], Eigen::Vector3d(0.25, 0, 0));
  EXPECT_NEAR(back.fps(), 30.0, 1e-9);
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (const char* name : {"Root", "Arm", "Leg", "Hand"}) {
      const int a = *motion.skeleton().find(name);
      const int b = *skeleton.find(name);
      expect_same_rotation(back.rotation(f, b), motion.rotation(f, a), 1e-9);
      expect_vector_near(back.translation(f, b), motion.translation(f, a), 1e-12);
    }
  }
  expect_same_forward_kinematics(motion, back, 1e-9);
}

TEST(BvhWrite, PreRotationsAreBakedIntoTheAngles) {
  // Arm has a 90 degree pre-rotation about X, which BVH cannot express.
  Motion motion(built_skeleton(rot(90, kX)), 24.0, 4, true);
  for (int f = 0; f < 4; ++f) {
    for (int j = 0; j < 4; ++j)
      motion.set_euler(f, j, EulerAngles{Eigen::Vector3d(10.0 * f, -20.0 + j, 5.0 * j)});
  }
  const Motion back = parse_bvh(write_to_string(motion), "baked.bvh");
  const int arm = *back.skeleton().find("Arm");
  expect_same_rotation(back.skeleton().pre_rotations()[arm], Eigen::Quaterniond::Identity(), 1e-15);
  for (int f = 0; f < 4; ++f) {
    // Full local rotation = pre_rotation * animated, set above.
    expect_same_rotation(back.rotation(f, arm), motion.rotation(f, 1), 1e-9);
  }
  expect_same_forward_kinematics(motion, back, 1e-9);
  // Joints without pre-rotation keep their stored Euler values exactly.
  const int leg = *back.skeleton().find("Leg");
  EXPECT_EQ(back.euler(3, leg).xyz_deg, motion.euler(3, 2).xyz_deg);
}

TEST(BvhWrite, PostRotationsAreBakedIntoTheAngles) {
  // Arm: pre 90 about X and post -30 about Z (FBX PostRotation), neither
  // expressible in BVH: the written angles are the full local rotation.
  std::vector<JointDesc> joints = built_skeleton(rot(90, kX))->descs();
  joints[1].post_rotation = rot(-30, kZ);
  Motion motion(std::make_shared<const Skeleton>(std::move(joints)), 24.0, 4, true);
  for (int f = 0; f < 4; ++f) {
    for (int j = 0; j < 4; ++j)
      motion.set_euler(f, j, EulerAngles{Eigen::Vector3d(10.0 * f, -20.0 + j, 5.0 * j)});
  }
  const Motion back = parse_bvh(write_to_string(motion), "post.bvh");
  const int arm = *back.skeleton().find("Arm");
  expect_same_rotation(back.skeleton().post_rotations()[arm], Eigen::Quaterniond::Identity(),
                       1e-15);
  for (int f = 0; f < 4; ++f) {
    // Set above: pre * R * post^-1.
    expect_same_rotation(back.rotation(f, arm),
                         rot(90, kX) * euler_to_quaternion(motion.euler(f, 1), EulerOrder::kXZY) *
                             rot(-30, kZ).conjugate(),
                         1e-9);
  }
  expect_same_forward_kinematics(motion, back, 1e-9);
}

TEST(BvhWrite, AuthoredLayoutIsWidenedRatherThanDroppingValues) {
  Motion motion = read_bvh_file(test_data("mixed_orders.bvh"));
  // LeftLeg has no Yrotation channel; give it a Y angle anyway.
  const int leg = *motion.skeleton().find("LeftLeg");
  motion.set_euler(1, leg, EulerAngles{Eigen::Vector3d(1, 2, 3)});
  const Motion back = parse_bvh(write_to_string(motion), "widened.bvh");
  // Yrotation appended after Z X: the implied order stays ZXY.
  const std::vector<Channel> expected = {Channel::kZrotation, Channel::kXrotation,
                                         Channel::kYrotation};
  EXPECT_EQ(std::vector<Channel>(back.skeleton().channels(leg).begin(),
                                 back.skeleton().channels(leg).end()),
            expected);
  EXPECT_EQ(back.skeleton().euler_orders()[leg], EulerOrder::kZXY);
  EXPECT_EQ(back.euler(1, leg).xyz_deg, Eigen::Vector3d(1, 2, 3));
}

TEST(BvhWrite, NonFiniteValueIsAnOutputErrorAndLeavesNoFile) {
  Motion motion = read_bvh_file(test_data("two_bone_zxy.bvh"));
  motion.translation(1, 0) = Eigen::Vector3d(std::nan(""), 0, 0);
  const testing::TempDir dir;
  const std::string path = dir.file("bad.bvh");
  try {
    write_bvh_file(motion, path);
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kOutputNotWritable);
    EXPECT_EQ(error.path(), path);
    EXPECT_NE(error.message().find("non-finite value for joint 'Root' at frame 1"),
              std::string::npos)
        << error.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace motionsim

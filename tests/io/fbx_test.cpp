#include "motionsim/io/fbx.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include "fbx_reference.h"
#include "io/fbx_validate.h"
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "motionsim/skeleton/joint_map.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;
using testing::bcu_fbx_dir;
using testing::bcu_fbx_files;
using testing::TempDir;
namespace fbxref = testing::fbxref;

// FBX time of one frame at 120 fps (46,186,158,000 ticks per second / 120).
constexpr std::int64_t kFbxTicksPerFrame120 = 384884650;

// Each take is loaded once per test binary.
const Motion& cached_motion(const fs::path& path) {
  static std::map<std::string, std::unique_ptr<Motion>> cache;
  auto& slot = cache[path.string()];
  if (!slot) slot = std::make_unique<Motion>(read_fbx_file(path.string()));
  return *slot;
}

const fbxref::Take& cached_take(const fs::path& path) {
  static std::map<std::string, std::unique_ptr<fbxref::Take>> cache;
  auto& slot = cache[path.string()];
  if (!slot) slot = std::make_unique<fbxref::Take>(fbxref::load_take(path.string()));
  return *slot;
}

fs::path bcu_take(const std::string& name) { return bcu_fbx_dir() / name; }

std::vector<std::uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// --- The 48 real takes -------------------------------------------------------

TEST(FbxRead, AllTakesLoadAt120FpsWithTheTakeSpanAsFrames) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const auto files = bcu_fbx_files();
  ASSERT_EQ(files.size(), 48u);  // README: 48 takes
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const Motion& motion = cached_motion(file);
    const fbxref::Take& take = cached_take(file);
    // fps: GlobalSettings TimeMode 1 is eFrames120 in the FBX SDK's enum.
    EXPECT_EQ(take.time_mode, 1);
    EXPECT_DOUBLE_EQ(motion.fps(), 120.0);
    // Frame count from the file's own take LocalTime: its span in frames, both ends included.
    const std::int64_t span = take.local_stop - take.local_start;
    ASSERT_EQ(span % kFbxTicksPerFrame120, 0);
    EXPECT_EQ(motion.frame_count(), span / kFbxTicksPerFrame120 + 1);
    // Keys at every frame plus key 0 before the span (README): one key more than frames.
    EXPECT_EQ(take.key_count_max, motion.frame_count() + 1);
    // README: "300 to 1,200 frames" (rounded: Two_Handed_Pickup_03 declares 1,202).
    EXPECT_GE(motion.frame_count(), 300);
    EXPECT_LE(motion.frame_count(), 1210);
    // 33 joints below and including Hips; char1 and Solving (FBX Null nodes) are not joints.
    EXPECT_EQ(motion.joint_count(), 33);
    EXPECT_EQ(motion.skeleton().name(0), "Hips");
    EXPECT_TRUE(motion.has_euler());
  }
}

TEST(FbxRead, BoneLengthsAreConstantOverEveryTake) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  for (const fs::path& file : bcu_fbx_files()) {
    SCOPED_TRACE(file.filename().string());
    const Motion& motion = cached_motion(file);
    const int joints = motion.joint_count();
    std::vector<Eigen::Vector3d> positions(joints);
    std::vector<double> first(joints, 0.0);
    double worst = 0.0;
    for (int f = 0; f < motion.frame_count(); ++f) {
      compute_global_positions(motion, f, positions);
      for (int j = 1; j < joints; ++j) {
        const double length = (positions[j] - positions[motion.skeleton().parent(j)]).norm();
        if (f == 0) first[j] = length;
        worst = std::max(worst, std::abs(length - first[j]));
      }
    }
    EXPECT_LE(worst, 1e-6);  // translations are constant over a take (README)
  }
}

TEST(FbxRead, PaperJointsResolveOnTheRig) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const Skeleton& skeleton = cached_motion(bcu_take("Walk_01.fbx")).skeleton();
  const JointMap map = resolve_joint_map(skeleton);
  // Expected names: the README's table.
  EXPECT_EQ(skeleton.name(map.root()), "Hips");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kRShoulder)), "RightArm");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kRElbow)), "RightForeArm");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kRHip)), "RightUpLeg");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kRKnee)), "RightLeg");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kLShoulder)), "LeftArm");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kLElbow)), "LeftForeArm");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kLHip)), "LeftUpLeg");
  EXPECT_EQ(skeleton.name(map.at(PaperJoint::kLKnee)), "LeftLeg");
}

TEST(FbxRead, PreRotationsAndRotationOrdersMatchTheRig) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const Skeleton& skeleton = cached_motion(bcu_take("Walk_01.fbx")).skeleton();
  auto pre = [&](const char* name) { return skeleton.pre_rotations()[*skeleton.find(name)]; };
  auto order = [&](const char* name) { return skeleton.euler_orders()[*skeleton.find(name)]; };
  const char* paper[] = {"Hips",    "RightArm",    "RightForeArm", "RightUpLeg", "RightLeg",
                         "LeftArm", "LeftForeArm", "LeftUpLeg",    "LeftLeg"};
  for (const char* name : paper) {
    SCOPED_TRACE(name);
    // README: the paper joints have no pre-rotation.
    EXPECT_NEAR(pre(name).angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-9);
  }
  // README: spine, neck, head and clavicle nodes carry pre-rotations (Spine3
  // has none in the file: its PreRotation property is absent).
  for (const char* name :
       {"Spine", "Spine1", "Spine2", "Neck", "Neck1", "Head", "RightShoulder", "LeftShoulder"}) {
    SCOPED_TRACE(name);
    EXPECT_GT(pre(name).angularDistance(Eigen::Quaterniond::Identity()), 0.05);
  }
  // Spine's PreRotation is (-10, 0, 0) degrees in the file: a -10 degree turn about X.
  EXPECT_TRUE(
      pre("Spine").isApprox(Eigen::Quaterniond(Eigen::AngleAxisd(-10.0 * std::numbers::pi / 180.0,
                                                                 Eigen::Vector3d::UnitX())),
                            1e-6));
  // README: the forearms use FBX eEulerYZX (Y acts first: Rx * Rz * Ry, kXZY here), the other paper
  // joints eEulerXYZ (kZYX).
  EXPECT_EQ(order("RightForeArm"), EulerOrder::kXZY);
  EXPECT_EQ(order("LeftForeArm"), EulerOrder::kXZY);
  for (const char* name :
       {"Hips", "RightArm", "RightUpLeg", "RightLeg", "LeftArm", "LeftUpLeg", "LeftLeg"}) {
    EXPECT_EQ(order(name), EulerOrder::kZYX) << name;
  }
  // Every joint's order against the file's own RotationOrder property.
  const fbxref::Take& take = cached_take(bcu_take("Walk_01.fbx"));
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    EXPECT_EQ(skeleton.euler_orders()[j],
              euler_order_from_fbx(take.models[take.by_name.at(skeleton.name(j))].rotation_order))
        << skeleton.name(j);
  }
}

TEST(FbxRead, HipJointOffsetIsOneOfTheTwoCalibrations) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  int narrow = 0;
  int wide = 0;
  std::map<std::string, std::set<int>> per_movement;
  for (const fs::path& file : bcu_fbx_files()) {
    const Skeleton& skeleton = cached_motion(file).skeleton();
    const double offset = skeleton.rest_offsets()[*skeleton.find("RightUpLeg")].norm();
    SCOPED_TRACE(file.filename().string() + " hip offset " + std::to_string(offset));
    const bool is_narrow = std::abs(offset - 9.63) < 0.005;
    const bool is_wide = std::abs(offset - 9.70) < 0.005;
    EXPECT_TRUE(is_narrow || is_wide);
    narrow += is_narrow;
    wide += is_wide;
    // A take's movement is its name without the trailing _NN (README); 3_Jumps_02_ has an extra
    // '_'.
    std::string movement = file.stem().string();
    if (movement.back() == '_') movement.pop_back();
    movement = movement.substr(0, movement.rfind('_'));
    per_movement[movement].insert(is_narrow ? 0 : 1);
  }
  // README: 9.63 cm in 27 takes, 9.70 cm in 21, always the same within a movement.
  EXPECT_EQ(narrow, 27);
  EXPECT_EQ(wide, 21);
  EXPECT_EQ(per_movement.size(), 16u);
  for (const auto& [movement, kinds] : per_movement) EXPECT_EQ(kinds.size(), 1u) << movement;
}

TEST(FbxRead, Walk01FirstFrameIsAStandingPerson) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const Motion& motion = cached_motion(bcu_take("Walk_01.fbx"));
  std::vector<Eigen::Vector3d> positions(motion.joint_count());
  compute_global_positions(motion, 0, positions);
  const Skeleton& skeleton = motion.skeleton();
  // Y is up (GlobalSettings UpAxis 1), units cm: hips of an adult at 80-110 cm,
  // feet near the floor, head above the hips.
  const Eigen::Vector3d hips = positions[0];
  EXPECT_GT(hips.y(), 80.0);
  EXPECT_LT(hips.y(), 110.0);
  for (const char* foot : {"RightFoot", "LeftFoot"}) {
    const double y = positions[*skeleton.find(foot)].y();
    EXPECT_GT(y, -5.0) << foot;
    EXPECT_LT(y, 20.0) << foot;
  }
  EXPECT_GT(positions[*skeleton.find("Head")].y(), hips.y() + 40.0);
}

// --- ASCII FBX, hand-written with a hand-computed answer ------------------------

// Group (Null, translated by 100 in X) > Root > Child (PreRotation 90 about Z,
// order eEulerYZX, X rotation keyed 0 then 45) > Tip. Keys at 0, 1/120 and
// 2/120 s; the take spans 1/120 .. 2/120 s, so two frames (keys 1 and 2).
constexpr const char* kAsciiFbx = R"(; FBX 7.4.0 project file
FBXHeaderExtension:  {
	FBXHeaderVersion: 1003
	FBXVersion: 7400
}
GlobalSettings:  {
	Version: 1000
	Properties70:  {
		P: "UnitScaleFactor", "double", "Number", "",1
		P: "TimeMode", "enum", "", "",1
	}
}
Objects:  {
	NodeAttribute: 10, "NodeAttribute::", "Null" {
		TypeFlags: "Null"
	}
	Model: 3, "Model::Group", "Null" {
		Version: 232
		Properties70:  {
			P: "Lcl Translation", "Lcl Translation", "", "A",100,0,0
		}
	}
	Model: 1, "Model::Root", "LimbNode" {
		Version: 232
		Properties70:  {
			P: "Lcl Translation", "Lcl Translation", "", "A",1,2,3
		}
	}
	Model: 2, "Model::Child", "LimbNode" {
		Version: 232
		Properties70:  {
			P: "RotationOrder", "enum", "", "",2
			P: "PreRotation", "Vector3D", "Vector", "",0,0,90
			P: "Lcl Translation", "Lcl Translation", "", "A",0,10,0
		}
	}
	Model: 4, "Model::Tip", "LimbNode" {
		Version: 232
		Properties70:  {
			P: "Lcl Translation", "Lcl Translation", "", "A",0,10,0
		}
	}
	AnimationStack: 100, "AnimStack::Take", "" {
		Properties70:  {
			P: "LocalStart", "KTime", "Time", "",384884650
			P: "LocalStop", "KTime", "Time", "",769769300
		}
	}
	AnimationLayer: 101, "AnimLayer::Base", "" {
	}
	AnimationCurveNode: 200, "AnimCurveNode::R", "" {
		Properties70:  {
			P: "d|X", "Number", "", "A",0
			P: "d|Y", "Number", "", "A",0
			P: "d|Z", "Number", "", "A",0
		}
	}
	AnimationCurveNode: 201, "AnimCurveNode::T", "" {
		Properties70:  {
			P: "d|X", "Number", "", "A",1
			P: "d|Y", "Number", "", "A",2
			P: "d|Z", "Number", "", "A",3
		}
	}
	AnimationCurveNode: 202, "AnimCurveNode::T", "" {
		Properties70:  {
			P: "d|X", "Number", "", "A",100
			P: "d|Y", "Number", "", "A",0
			P: "d|Z", "Number", "", "A",0
		}
	}
	AnimationCurveNode: 203, "AnimCurveNode::T", "" {
		Properties70:  {
			P: "d|X", "Number", "", "A",0
			P: "d|Y", "Number", "", "A",10
			P: "d|Z", "Number", "", "A",0
		}
	}
	AnimationCurve: 300, "AnimCurve::", "" {
		Default: 0
		KeyVer: 4009
		KeyTime: *3 {
			a: 0,384884650,769769300
		}
		KeyValueFloat: *3 {
			a: 0,0,45
		}
	}
	AnimationCurve: 301, "AnimCurve::", "" {
		Default: 0
		KeyVer: 4009
		KeyTime: *3 {
			a: 0,384884650,769769300
		}
		KeyValueFloat: *3 {
			a: 5,1,7
		}
	}
	AnimationCurve: 302, "AnimCurve::", "" {
		Default: 0
		KeyVer: 4009
		KeyTime: *3 {
			a: 0,384884650,769769300
		}
		KeyValueFloat: *3 {
			a: 100,100,100
		}
	}
	AnimationCurve: 303, "AnimCurve::", "" {
		Default: 0
		KeyVer: 4009
		KeyTime: *3 {
			a: 0,384884650,769769300
		}
		KeyValueFloat: *3 {
			a: 10,10,10
		}
	}
}
Connections:  {
	C: "OO",3,0
	C: "OO",10,3
	C: "OO",1,3
	C: "OO",2,1
	C: "OO",4,2
	C: "OO",101,100
	C: "OO",200,101
	C: "OO",201,101
	C: "OO",202,101
	C: "OO",203,101
	C: "OP",200,2, "Lcl Rotation"
	C: "OP",300,200, "d|X"
	C: "OP",201,1, "Lcl Translation"
	C: "OP",301,201, "d|X"
	C: "OP",202,3, "Lcl Translation"
	C: "OP",302,202, "d|X"
	C: "OP",203,4, "Lcl Translation"
	C: "OP",303,203, "d|Y"
}
Takes:  {
	Current: "Take"
	Take: "Take" {
		LocalTime: 384884650,769769300
		ReferenceTime: 384884650,769769300
	}
}
)";

TEST(FbxRead, HandWrittenAsciiFileGivesTheHandComputedMotion) {
  TempDir dir;
  const std::string path = dir.file("chain.fbx");
  testing::write_text_file(path, kAsciiFbx);
  const Motion motion = read_fbx_file(path);
  // Joints: the animated non-Null nodes; Group is a Null, baked into Root.
  ASSERT_EQ(motion.joint_count(), 3);
  const Skeleton& skeleton = motion.skeleton();
  EXPECT_EQ(skeleton.name(0), "Root");
  EXPECT_EQ(skeleton.name(1), "Child");
  EXPECT_EQ(skeleton.name(2), "Tip");
  EXPECT_EQ(skeleton.parent(2), 1);
  EXPECT_DOUBLE_EQ(motion.fps(), 120.0);  // TimeMode 1
  // LocalTime spans keys 1 and 2: two frames; key 0 (Root X = 5) is before the span.
  ASSERT_EQ(motion.frame_count(), 2);
  EXPECT_EQ(skeleton.euler_orders()[1], EulerOrder::kXZY);  // FBX eEulerYZX
  EXPECT_TRUE(skeleton.pre_rotations()[1].isApprox(
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ())), 1e-6));
  // Rest offset of Root: Group's (100, 0, 0) plus Root's keyed (1, 2, 3) at frame 0.
  EXPECT_TRUE(skeleton.rest_offsets()[0].isApprox(Eigen::Vector3d(101, 2, 3), 1e-6));

  // By hand: Child = Root + (0, 10, 0); Tip = Child + Rz(90) * Rx(x) * (0, 10, 0):
  // frame 0 (x = 0): Rz(90) (0, 10, 0) = (-10, 0, 0);
  // frame 1 (x = 45): Rx(45) (0, 10, 0) = (0, 5 sqrt 2, 5 sqrt 2), then Rz(90) gives (-5 sqrt 2, 0,
  // 5 sqrt 2).
  const double h = 5.0 * std::sqrt(2.0);
  const Eigen::Vector3d expected[2][3] = {{{101, 2, 3}, {101, 12, 3}, {91, 12, 3}},
                                          {{107, 2, 3}, {107, 12, 3}, {107 - h, 12, 3 + h}}};
  std::vector<Eigen::Vector3d> positions(3);
  for (int f = 0; f < 2; ++f) {
    compute_global_positions(motion, f, positions);
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE((positions[j] - expected[f][j]).norm(), 1e-4) << "frame " << f << " joint " << j;
    }
  }
  // Authored Euler angles of Child, exactly: X keyed 0 then 45.
  EXPECT_EQ(motion.euler(0, 1).xyz_deg, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(motion.euler(1, 1).xyz_deg, Eigen::Vector3d(45, 0, 0));
}

// --- Independent check of positions and Euler curves -------------------------

// Compares every joint's global position at every frame with forward
// kinematics computed from the file's own properties and curves (fbx_reference),
// frame i being FBX time LocalStart + i / 120 s, and every joint's Euler
// channels with the authored Lcl Rotation values: equal, not close.
void expect_matches_reference(const std::string& name) {
  SCOPED_TRACE(name);
  const Motion& motion = cached_motion(bcu_take(name));
  const fbxref::Take& take = cached_take(bcu_take(name));
  ASSERT_FALSE(take.has_pivots());
  const Skeleton& skeleton = motion.skeleton();
  std::vector<int> model(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j) model[j] = take.by_name.at(skeleton.name(j));
  std::vector<Eigen::Vector3d> positions(skeleton.joint_count());
  double worst_position = 0.0;
  int euler_mismatches = 0;
  for (int f = 0; f < motion.frame_count(); ++f) {
    const std::int64_t time = take.local_start + f * kFbxTicksPerFrame120;
    compute_global_positions(motion, f, positions);
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      worst_position = std::max(worst_position,
                                (positions[j] - take.global(model[j], time).translation()).norm());
      // Keys at every frame: the channel is the stored float, widened.
      if (motion.euler(f, j).xyz_deg != take.rotation_deg(model[j], time)) ++euler_mismatches;
    }
  }
  EXPECT_LE(worst_position, 1e-4);  // cm
  EXPECT_EQ(euler_mismatches, 0);
}

TEST(FbxRead, PositionsAndEulerMatchAnIndependentFbxEvaluationOnAllTakes) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  for (const fs::path& file : bcu_fbx_files()) expect_matches_reference(file.filename().string());
}

TEST(FbxRead, ElbowLockedAxesKeepTheirAuthoredRange) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  // README: the elbows' third Euler channel is locked in the authored curves
  // (about 1e-14 degrees, range below 1e-13); the knees' second and third are 0.
  double worst_elbow = 0.0;
  for (const fs::path& file : bcu_fbx_files()) {
    const Motion& motion = cached_motion(file);
    for (const char* elbow : {"RightForeArm", "LeftForeArm"}) {
      const int j = *motion.skeleton().find(elbow);
      // eEulerYZX: Y acts first, then Z, then X; the locked axis is the file's third one.
      const fbxref::Take& take = cached_take(file);
      const int m = take.by_name.at(elbow);
      double lo = 1e300, hi = -1e300, ref_lo = 1e300, ref_hi = -1e300;
      for (int f = 0; f < motion.frame_count(); ++f) {
        const double z = motion.euler(f, j).xyz_deg.z();
        const double ref = take.rotation_deg(m, take.local_start + f * kFbxTicksPerFrame120).z();
        lo = std::min(lo, z), hi = std::max(hi, z), ref_lo = std::min(ref_lo, ref),
        ref_hi = std::max(ref_hi, ref);
      }
      EXPECT_EQ(hi - lo, ref_hi - ref_lo) << file.filename().string() << " " << elbow;
      worst_elbow = std::max(worst_elbow, hi - lo);
    }
  }
  EXPECT_LT(worst_elbow, 1e-12);
}

TEST(FbxRead, ElbowLockedAxesSurviveABvhRoundTripAndTheEulerExport) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const Motion& motion = cached_motion(bcu_take("1_Punch_1_Kick_02.fbx"));
  std::ostringstream text;
  write_bvh(motion, text);
  const Motion back = parse_bvh(text.str(), "roundtrip.bvh");
  std::vector<Eigen::Vector3d> a(motion.joint_count()), b(back.joint_count());
  double worst_position = 0.0;
  for (int f = 0; f < motion.frame_count(); ++f) {
    compute_global_positions(motion, f, a);
    compute_global_positions(back, f, b);
    for (int j = 0; j < motion.joint_count(); ++j) {
      worst_position = std::max(
          worst_position, (a[j] - b[*back.skeleton().find(motion.skeleton().name(j))]).norm());
    }
  }
  EXPECT_LE(worst_position, 1e-9);  // cm: BVH bakes the pre-rotations, FK unchanged
  for (const char* elbow : {"RightForeArm", "LeftForeArm"}) {
    const int j = *motion.skeleton().find(elbow);
    const int k = *back.skeleton().find(elbow);
    double lo = 1e300, hi = -1e300;
    for (int f = 0; f < back.frame_count(); ++f) {
      // No pre-rotation on the elbows: the authored values are written as they are.
      EXPECT_EQ(back.euler(f, k).xyz_deg, motion.euler(f, j).xyz_deg) << elbow << " frame " << f;
      lo = std::min(lo, back.euler(f, k).xyz_deg.z());
      hi = std::max(hi, back.euler(f, k).xyz_deg.z());
    }
    EXPECT_LT(hi - lo, 1e-12) << elbow;
  }
  // export --param euler writes the same channels (shortest round-trip text).
  TempDir dir;
  const std::string csv = dir.file("euler.csv");
  const testing::CliResult result =
      testing::run_cli("export " + bcu_take("1_Punch_1_Kick_02.fbx").string() +
                       " --param euler --joints all -o " + csv);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::istringstream lines(testing::read_text_file(csv));
  std::string header;
  std::getline(lines, header);
  std::vector<std::string> columns;
  for (std::size_t at = 0, next; at <= header.size(); at = next + 1) {
    next = header.find(',', at);
    if (next == std::string::npos) next = header.size();
    columns.push_back(header.substr(at, next - at));
  }
  const auto column = std::find(columns.begin(), columns.end(), "LeftForeArm:z");
  ASSERT_NE(column, columns.end()) << header;
  const auto index = static_cast<std::size_t>(column - columns.begin());
  const int j = *motion.skeleton().find("LeftForeArm");
  std::string line;
  for (int f = 0; std::getline(lines, line); ++f) {
    std::vector<std::string> cells;
    for (std::size_t at = 0, next; at <= line.size(); at = next + 1) {
      next = line.find(',', at);
      if (next == std::string::npos) next = line.size();
      cells.push_back(line.substr(at, next - at));
    }
    ASSERT_LT(index, cells.size());
    EXPECT_EQ(std::stod(cells[index]), motion.euler(f, j).xyz_deg.z()) << "frame " << f;
  }
}

TEST(FbxRead, AnimatedTranslationIsUsedWhereItDiffersFromTheDefault) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  // README: in 21 takes the animated translations differ from the static
  // Lcl Translation by up to 0.3 cm. Find them independently and check one.
  int differing = 0;
  std::string first;
  for (const fs::path& file : bcu_fbx_files()) {
    const fbxref::Take& take = cached_take(file);
    double gap = 0.0;
    for (std::size_t m = 0; m < take.models.size(); ++m) {
      if (take.models[m].name == "Hips") continue;  // the root moves
      gap = std::max(gap, (take.translation(static_cast<int>(m), take.local_start) -
                           take.models[m].lcl_translation)
                              .norm());
    }
    if (gap > 1e-3) {
      ++differing;
      if (first.empty()) first = file.filename().string();
    }
  }
  EXPECT_EQ(differing, 21);
  ASSERT_FALSE(first.empty());
  expect_matches_reference(first);
}

// --- Errors and corrupted files -------------------------------------------------

// Expects read_fbx_file to throw Error(kind) whose text names the file and
// contains `fragment`.
void expect_rejected(const std::string& path, const std::string& fragment,
                     ErrorKind kind = ErrorKind::kCorruptInput) {
  try {
    read_fbx_file(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// A binary FBX 7500 file built by hand.
class BinaryFbxBuilder {
 public:
  BinaryFbxBuilder() {
    const char magic[] = "Kaydara FBX Binary  ";
    bytes_.assign(magic, magic + 21);  // includes the terminating NUL
    bytes_.push_back(0x1A);
    bytes_.push_back(0x00);
    put<std::uint32_t>(7500);
  }
  template <typename T>
  void put(T value) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  // A record named `name` with the given raw property bytes and no children.
  void record(const std::string& name, const std::vector<std::uint8_t>& properties,
              std::uint32_t property_count) {
    const std::uint64_t end = bytes_.size() + 25 + name.size() + properties.size();
    put<std::uint64_t>(end);
    put<std::uint64_t>(property_count);
    put<std::uint64_t>(properties.size());
    bytes_.push_back(static_cast<std::uint8_t>(name.size()));
    bytes_.insert(bytes_.end(), name.begin(), name.end());
    bytes_.insert(bytes_.end(), properties.begin(), properties.end());
  }
  void null_record() { bytes_.insert(bytes_.end(), 25, 0); }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

std::vector<std::uint8_t> int_property(std::int32_t value) {
  std::vector<std::uint8_t> out = {'I'};
  out.resize(5);
  std::memcpy(out.data() + 1, &value, 4);
  return out;
}

std::vector<std::uint8_t> array_property(char type, std::uint32_t length, std::uint32_t encoding,
                                         std::uint32_t stored) {
  std::vector<std::uint8_t> out = {static_cast<std::uint8_t>(type)};
  for (std::uint32_t v : {length, encoding, stored}) {
    out.resize(out.size() + 4);
    std::memcpy(out.data() + out.size() - 4, &v, 4);
  }
  out.resize(out.size() + stored, 0);
  return out;
}

TEST(FbxValidate, WellFormedRecordTreeParses) {
  BinaryFbxBuilder fbx;
  fbx.record("Answer", int_property(42), 1);
  fbx.null_record();
  const detail::FbxDocument doc = detail::parse_binary_fbx(fbx.bytes(), "hand.fbx");
  ASSERT_EQ(doc.top_level.size(), 1u);
  EXPECT_EQ(doc.version, 7500u);
  EXPECT_EQ(doc.records[0].name, "Answer");
  EXPECT_EQ(doc.records[0].offset, 27);  // right after the 27-byte header
  ASSERT_EQ(doc.records[0].properties.size(), 1u);
  EXPECT_EQ(doc.records[0].properties[0].integer, 42);
}

TEST(FbxValidate, StructurallyBrokenFilesAreRejectedWithTheirOffset) {
  TempDir dir;
  auto check = [&](const std::string& name, std::vector<std::uint8_t> bytes,
                   const std::string& fragment, ErrorKind kind = ErrorKind::kCorruptInput) {
    const std::string path = dir.file(name);
    write_bytes(path, bytes);
    expect_rejected(path, fragment, kind);
  };
  {  // version out of range: the version field is at byte 23
    BinaryFbxBuilder fbx;
    fbx.bytes()[23] = 0x58;  // 7000 = 0x1B58
    fbx.bytes()[24] = 0x1B;
    fbx.null_record();
    // A well-formed file of a version the reader does not read: unsupported.
    check("version.fbx", fbx.bytes(), "unsupported FBX version 7000 (expected 7100 to 7700)",
          ErrorKind::kUnsupported);
  }
  {  // record end offset past the end of the file (record at byte 27)
    BinaryFbxBuilder fbx;
    fbx.record("A", int_property(1), 1);
    fbx.bytes()[27] = 0xFF;
    fbx.bytes()[28] = 0xFF;
    fbx.null_record();
    check("end.fbx", fbx.bytes(), "byte 27: record end offset");
  }
  {  // unknown property type code 'Z' (90) right after the 25-byte header and 1-byte name: byte 53
    BinaryFbxBuilder fbx;
    std::vector<std::uint8_t> property = int_property(1);
    property[0] = 'Z';
    fbx.record("A", property, 1);
    fbx.null_record();
    check("type.fbx", fbx.bytes(), "byte 53: unknown property type code 90");
  }
  {  // raw array of 4 doubles stored in 8 bytes
    BinaryFbxBuilder fbx;
    fbx.record("A", array_property('d', 4, 0, 8), 1);
    fbx.null_record();
    check("raw.fbx", fbx.bytes(), "byte 53: raw array of 4 elements stored in 8 bytes");
  }
  {  // zlib array claiming 100 M doubles from 16 bytes: beyond any deflate ratio
    BinaryFbxBuilder fbx;
    fbx.record("A", array_property('d', 100'000'000, 1, 16), 1);
    fbx.null_record();
    check("ratio.fbx", fbx.bytes(), "compressed array claims 800000000 bytes");
  }
  {  // unknown array encoding
    BinaryFbxBuilder fbx;
    fbx.record("A", array_property('i', 1, 7, 4), 1);
    fbx.null_record();
    check("encoding.fbx", fbx.bytes(), "unknown array encoding 7");
  }
  {  // property count larger than the property list can hold
    BinaryFbxBuilder fbx;
    fbx.record("A", int_property(1), 1000);
    fbx.null_record();
    check("count.fbx", fbx.bytes(), "property count 1000");
  }
  {  // no closing null record (a truncated file)
    BinaryFbxBuilder fbx;
    fbx.record("A", int_property(1), 1);
    check("truncated.fbx", fbx.bytes(), "file ends before the closing null record");
  }
  {  // a well-formed record tree without any scene
    BinaryFbxBuilder fbx;
    fbx.record("A", int_property(1), 1);
    fbx.null_record();
    check("empty_scene.fbx", fbx.bytes(), "no animation (no AnimationStack)");
  }
  // Neither binary header nor text.
  check("garbage.fbx", {'x', 0x00, 0x01, 0x02}, "not an FBX file");
  check("empty.fbx", {}, "empty FBX file");
  {  // ASCII with unbalanced braces
    const std::string text =
        "; FBX 7.4.0 project file\nObjects:  {\n  Model: 1, \"Model::A\", \"Null\" {\n}\n";
    check("ascii.fbx", std::vector<std::uint8_t>(text.begin(), text.end()), "missing '}'");
  }
}

TEST(FbxValidate, ArraysOfUnknownElementTypesAreSkipped) {
  // An array of element type 'c' (bytes) and one of a type no reader knows
  // ('q'): well formed, so the record tree parses and keeps them.
  BinaryFbxBuilder fbx;
  std::vector<std::uint8_t> properties = array_property('c', 3, 0, 3);
  const std::vector<std::uint8_t> unknown = array_property('q', 2, 0, 5);
  properties.insert(properties.end(), unknown.begin(), unknown.end());
  fbx.record("Blob", properties, 2);
  fbx.record("Answer", int_property(42), 1);
  fbx.null_record();
  const detail::FbxDocument doc = detail::parse_binary_fbx(fbx.bytes(), "arrays.fbx");
  ASSERT_EQ(doc.top_level.size(), 2u);
  ASSERT_EQ(doc.records[0].properties.size(), 2u);
  EXPECT_EQ(doc.records[0].properties[0].type, 'c');
  EXPECT_EQ(doc.records[0].properties[0].array_length, 3u);
  EXPECT_EQ(doc.records[0].properties[1].type, 'q');
  EXPECT_EQ(doc.records[1].properties[0].integer, 42);
}

TEST(FbxValidate, MissingFileIsAnError) {
  TempDir dir;
  expect_rejected(dir.file("absent.fbx"), "cannot open file", ErrorKind::kNotFound);
}

// Loads `bytes` from a temporary file: it must succeed or throw motionsim::Error.
// Returns true when it loaded.
bool loads_or_throws_error(const TempDir& dir, const std::vector<std::uint8_t>& bytes,
                           const std::string& label) {
  const std::string path = dir.file("variant.fbx");
  write_bytes(path, bytes);
  try {
    const Motion motion = read_fbx_file(path);
    EXPECT_GT(motion.frame_count(), 0) << label;
    return true;
  } catch (const Error& e) {
    // A byte-flipped file may also declare a version or a rotation order the
    // reader does not read, or a size over its limits.
    EXPECT_TRUE(e.kind() == ErrorKind::kCorruptInput || e.kind() == ErrorKind::kUnsupported ||
                e.kind() == ErrorKind::kResourceLimit)
        << label << ": " << e.what();
    return false;
  } catch (const std::exception& e) {
    ADD_FAILURE() << label << ": non-motionsim exception " << e.what();
    return false;
  }
}

// The deterministic subset of scripts/fbx_corruption.sh (which runs each
// variant in its own process with a timeout): 10 truncations and 20 random
// byte-flip variants of one take, each of which must load or throw Error.
TEST(FbxValidate, TruncatedAndByteFlippedTakeLoadsOrThrowsError) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const std::vector<std::uint8_t> original = read_bytes(bcu_take("1_Punch_1_Kick_02.fbx"));
  ASSERT_GT(original.size(), 1000u);
  TempDir dir;
  int loaded = 0;
  for (int k = 1; k <= 10; ++k) {
    const std::size_t length = original.size() * k / 11;
    const std::vector<std::uint8_t> truncated(
        original.begin(), original.begin() + static_cast<std::ptrdiff_t>(length));
    // A truncated binary FBX lacks its closing records: always rejected.
    EXPECT_FALSE(loads_or_throws_error(dir, truncated, "truncated at " + std::to_string(length)));
  }
  std::mt19937_64 random(20240607);
  for (int v = 0; v < 20; ++v) {
    std::vector<std::uint8_t> flipped = original;
    const int flips = 1 + static_cast<int>(random() % 8);
    for (int i = 0; i < flips; ++i) {
      flipped[random() % flipped.size()] ^= static_cast<std::uint8_t>(1 + random() % 255);
    }
    loaded += loads_or_throws_error(dir, flipped, "flip variant " + std::to_string(v));
  }
  std::cout << "byte-flip variants loaded: " << loaded << " of 20\n";
}

// Harness for scripts/fbx_corruption.sh: loads the file named by
// MOTIONSIM_FBX_PROBE and prints one line "PROBE ok|rejected|other <seconds>".
// A crash or hang shows up as the process's exit status. Skipped otherwise.
TEST(FbxCorruptionProbe, LoadFileFromEnvironment) {
  const char* path = std::getenv("MOTIONSIM_FBX_PROBE");
  if (path == nullptr)
    GTEST_SKIP() << "set MOTIONSIM_FBX_PROBE=<file> (used by scripts/fbx_corruption.sh)";
  const auto start = std::chrono::steady_clock::now();
  std::string outcome = "ok";
  try {
    read_fbx_file(path);
  } catch (const Error& e) {
    outcome = "rejected";
    std::cout << "PROBE-MESSAGE " << e.what() << "\n";
  } catch (const std::exception& e) {
    outcome = "other";
    ADD_FAILURE() << "non-motionsim exception: " << e.what();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "PROBE " << outcome << " " << seconds << "\n";
}

}  // namespace
}  // namespace motionsim

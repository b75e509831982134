// Hand-written ASCII FBX files for what the real takes do not contain. Every
// expected value is computed here from the FBX SDK's documented formulas
// (node transform, curve interpolation), written out with explicit matrices
// and closed forms, not with the reader's code.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "fbx_reference.h"
#include "motionsim/core/error.h"
#include "motionsim/io/fbx.h"
#include "motionsim/io/load.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

using testing::TempDir;
constexpr std::int64_t kTicksPerSecond = 46186158000;
constexpr std::int64_t kTicks120 = 384884650;  // one frame at 120 fps
constexpr double kDeg = std::numbers::pi / 180.0;

struct Vec {
  double x = 0, y = 0, z = 0;
};

// Writes an ASCII FBX 7.4 file from a few calls.
class AsciiFbx {
 public:
  int time_mode = 1;
  double custom_frame_rate = -1.0;
  double unit_scale = 1.0;

  // Properties: "P: ..." lines without the "P: " (e.g. "\"PreRotation\", \"Vector3D\", \"Vector\",
  // \"\",0,0,90").
  void model(int id, const std::string& name, const std::string& type, int parent,
             const std::vector<std::string>& props) {
    objects_ << "\tModel: " << id << ", \"Model::" << name << "\", \"" << type
             << "\" {\n\t\tVersion: 232\n\t\tProperties70:  {\n";
    for (const std::string& p : props) objects_ << "\t\t\tP: " << p << "\n";
    objects_ << "\t\t}\n\t}\n";
    connections_ << "\tC: \"OO\"," << id << "," << parent << "\n";
  }
  void stack(int id, const std::string& name, std::int64_t start, std::int64_t stop, int layer_id) {
    objects_ << "\tAnimationStack: " << id << ", \"AnimStack::" << name
             << "\", \"\" {\n\t\tProperties70:  {\n"
             << "\t\t\tP: \"LocalStart\", \"KTime\", \"Time\", \"\"," << start << "\n"
             << "\t\t\tP: \"LocalStop\", \"KTime\", \"Time\", \"\"," << stop << "\n\t\t}\n\t}\n"
             << "\tAnimationLayer: " << layer_id << ", \"AnimLayer::Base\", \"\" {\n\t}\n";
    connections_ << "\tC: \"OO\"," << layer_id << "," << id << "\n";
  }
  // A curve node on `property` ("Lcl Rotation", ...) of `model` in `layer`.
  void curve_node(int id, int layer, int model, const std::string& property, Vec defaults) {
    objects_ << "\tAnimationCurveNode: " << id
             << ", \"AnimCurveNode::X\", \"\" {\n\t\tProperties70:  {\n"
             << "\t\t\tP: \"d|X\", \"Number\", \"\", \"A\"," << defaults.x << "\n"
             << "\t\t\tP: \"d|Y\", \"Number\", \"\", \"A\"," << defaults.y << "\n"
             << "\t\t\tP: \"d|Z\", \"Number\", \"\", \"A\"," << defaults.z << "\n\t\t}\n\t}\n";
    connections_ << "\tC: \"OO\"," << id << "," << layer << "\n\tC: \"OP\"," << id << "," << model
                 << ", \"" << property << "\"\n";
  }
  // Keys with one attribute per key: flags, then four data values each.
  void curve(int id, int node, char axis, const std::vector<std::int64_t>& times,
             const std::vector<double>& values, const std::vector<std::uint32_t>& flags = {},
             const std::vector<double>& data = {}) {
    objects_ << "\tAnimationCurve: " << id
             << ", \"AnimCurve::\", \"\" {\n\t\tDefault: 0\n\t\tKeyVer: 4009\n";
    array("KeyTime", times);
    array("KeyValueFloat", values);
    if (!flags.empty()) {
      array("KeyAttrFlags", flags);
      array("KeyAttrDataFloat", data);
      array("KeyAttrRefCount", std::vector<int>(flags.size(), 1));
    }
    objects_ << "\t}\n";
    connections_ << "\tC: \"OP\"," << id << "," << node << ", \"d|" << axis << "\"\n";
  }
  std::string text() const {
    std::ostringstream out;
    out.precision(17);
    out << "; FBX 7.4.0 project file\nFBXHeaderExtension:  {\n\tFBXHeaderVersion: "
           "1003\n\tFBXVersion: 7400\n}\n"
        << "GlobalSettings:  {\n\tVersion: 1000\n\tProperties70:  {\n"
        << "\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\"," << unit_scale << "\n"
        << "\t\tP: \"TimeMode\", \"enum\", \"\", \"\"," << time_mode << "\n"
        << "\t\tP: \"CustomFrameRate\", \"double\", \"Number\", \"\"," << custom_frame_rate
        << "\n\t}\n}\n"
        << "Objects:  {\n"
        << objects_.str() << "}\nConnections:  {\n"
        << connections_.str() << "}\n";
    return out.str();
  }
  std::string write(TempDir& dir, const std::string& name) const {
    const std::string path = dir.file(name);
    testing::write_text_file(path, text());
    return path;
  }

 private:
  template <typename T>
  void array(const char* name, const std::vector<T>& values) {
    objects_ << "\t\t" << name << ": *" << values.size() << " {\n\t\t\ta: ";
    for (std::size_t i = 0; i < values.size(); ++i) objects_ << (i ? "," : "") << values[i];
    objects_ << "\n\t\t}\n";
  }
  std::ostringstream objects_ = precise();
  std::ostringstream connections_;
  static std::ostringstream precise() {
    std::ostringstream out;
    out.precision(17);
    return out;
  }
};

std::string vec_prop(const std::string& name, Vec v) {
  std::ostringstream out;
  out.precision(17);
  out << "\"" << name << "\", \"Vector3D\", \"Vector\", \"\"," << v.x << "," << v.y << "," << v.z;
  return out.str();
}
std::string lcl_prop(const std::string& name, Vec v) {
  std::ostringstream out;
  out.precision(17);
  out << "\"" << name << "\", \"" << name << "\", \"\", \"A\"," << v.x << "," << v.y << "," << v.z;
  return out.str();
}
std::string enum_prop(const std::string& name, int value) {
  return "\"" + name + "\", \"enum\", \"\", \"\"," + std::to_string(value);
}

// Rotation about one axis, and FBX Euler rotation by FBX order (the order
// the rotations act: eEulerXYZ = Rz Ry Rx), written out here.
Eigen::Matrix3d axis_rotation(int axis, double deg) {
  return Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}
Eigen::Matrix3d fbx_rotation(Vec a, int fbx_order) {
  const Eigen::Matrix3d x = axis_rotation(0, a.x), y = axis_rotation(1, a.y),
                        z = axis_rotation(2, a.z);
  const Eigen::Matrix3d by_order[6] = {z * y * x, y * z * x, x * z * y,
                                       z * x * y, y * x * z, x * y * z};
  return by_order[fbx_order];
}
Eigen::Matrix4d translation4(Vec v) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 3) = Eigen::Vector3d(v.x, v.y, v.z);
  return m;
}
Eigen::Matrix4d linear4(const Eigen::Matrix3d& r) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = r;
  return m;
}
Eigen::Matrix4d inverse_translation4(Vec v) { return translation4({-v.x, -v.y, -v.z}); }

Eigen::Vector3d position_of(const Motion& motion, int frame, const std::string& joint) {
  std::vector<Eigen::Vector3d> positions(motion.joint_count());
  compute_global_positions(motion, frame, positions);
  return positions[*motion.skeleton().find(joint)];
}

// --- The node transform with every term --------------------------------------

TEST(FbxAsciiRead, PivotsOffsetsPrePostRotationAndScaleFollowTheFbxTransform) {
  // Root (scale 2, 1.5, 0.5; rotation 10, 20, 30 in eEulerZXY) > Arm with
  // every transform property > Tip at (1, 2, 3) below Arm.
  const Vec root_t{5, -3, 2}, root_r{10, 20, 30}, root_s{2, 1.5, 0.5};
  const Vec arm_t{1, 4, -2}, arm_r{-35, 50, 15}, arm_s{1.25, 0.75, 2.0};
  const Vec roff{0.5, -1, 2}, rpiv{1, 2, 3}, soff{-0.25, 0.5, 1}, spiv{2, -1, 0.5},
      pre{15, -25, 40}, post{-10, 30, 5};
  const Vec tip_t{1, 2, 3};
  AsciiFbx fbx;
  fbx.model(1, "Root", "LimbNode", 0,
            {lcl_prop("Lcl Translation", root_t), lcl_prop("Lcl Rotation", root_r),
             lcl_prop("Lcl Scaling", root_s), enum_prop("RotationOrder", 4)});
  fbx.model(2, "Arm", "LimbNode", 1,
            {lcl_prop("Lcl Translation", arm_t), lcl_prop("Lcl Rotation", arm_r),
             lcl_prop("Lcl Scaling", arm_s), vec_prop("RotationOffset", roff),
             vec_prop("RotationPivot", rpiv), vec_prop("ScalingOffset", soff),
             vec_prop("ScalingPivot", spiv), vec_prop("PreRotation", pre),
             vec_prop("PostRotation", post), enum_prop("RotationOrder", 2)});
  fbx.model(3, "Tip", "LimbNode", 2, {lcl_prop("Lcl Translation", tip_t)});
  fbx.stack(100, "Take", 0, kTicks120, 101);
  TempDir dir;
  const Motion motion = read_fbx_file(fbx.write(dir, "pivots.fbx"));
  ASSERT_EQ(motion.joint_count(), 3);
  ASSERT_EQ(motion.frame_count(), 2);

  // FBX SDK: L = T Roff Rp Rpre R Rpost^-1 Rp^-1 Soff Sp S Sp^-1; global = parent global * L
  // (InheritType RrSs).
  const Eigen::Matrix4d root = translation4(root_t) * linear4(fbx_rotation(root_r, 4)) *
                               linear4(Eigen::Vector3d(root_s.x, root_s.y, root_s.z).asDiagonal());
  const Eigen::Matrix4d arm_local =
      translation4(arm_t) * translation4(roff) * translation4(rpiv) *
      linear4(fbx_rotation(pre, 0)) * linear4(fbx_rotation(arm_r, 2)) *
      linear4(fbx_rotation(post, 0).transpose()) * inverse_translation4(rpiv) * translation4(soff) *
      translation4(spiv) * linear4(Eigen::Vector3d(arm_s.x, arm_s.y, arm_s.z).asDiagonal()) *
      inverse_translation4(spiv);
  const Eigen::Matrix4d arm = root * arm_local;
  const Eigen::Matrix4d tip = arm * translation4(tip_t);
  for (int f = 0; f < 2; ++f) {
    EXPECT_LE((position_of(motion, f, "Root") - root.block<3, 1>(0, 3)).norm(), 1e-9);
    EXPECT_LE((position_of(motion, f, "Arm") - arm.block<3, 1>(0, 3)).norm(), 1e-9);
    EXPECT_LE((position_of(motion, f, "Tip") - tip.block<3, 1>(0, 3)).norm(), 1e-9);
  }
  // The Euler channels are the authored values, and the rotation is
  // PreRotation * R * PostRotation^-1.
  const int arm_joint = *motion.skeleton().find("Arm");
  EXPECT_EQ(motion.euler(0, arm_joint).xyz_deg, Eigen::Vector3d(arm_r.x, arm_r.y, arm_r.z));
  const Eigen::Matrix3d expected_rotation =
      fbx_rotation(pre, 0) * fbx_rotation(arm_r, 2) * fbx_rotation(post, 0).transpose();
  EXPECT_LE((motion.rotation(0, arm_joint).toRotationMatrix() - expected_rotation).norm(), 1e-12);
}

TEST(FbxAsciiRead, EveryRotationOrderRotatesAsFbxSays) {
  const Vec angles{30, -45, 60};
  AsciiFbx fbx;
  fbx.model(1, "Root", "LimbNode", 0, {});
  for (int order = 0; order < 6; ++order) {
    const int id = 10 + order;
    fbx.model(id, "Joint" + std::to_string(order), "LimbNode", 1,
              {lcl_prop("Lcl Rotation", angles), enum_prop("RotationOrder", order)});
    fbx.model(20 + order, "End" + std::to_string(order), "LimbNode", id,
              {lcl_prop("Lcl Translation", {0, 10, 2})});
  }
  fbx.stack(100, "Take", 0, 0, 101);
  TempDir dir;
  const Motion motion = read_fbx_file(fbx.write(dir, "orders.fbx"));
  ASSERT_EQ(motion.frame_count(), 1);
  for (int order = 0; order < 6; ++order) {
    SCOPED_TRACE(order);
    const Eigen::Vector3d expected = fbx_rotation(angles, order) * Eigen::Vector3d(0, 10, 2);
    EXPECT_LE((position_of(motion, 0, "End" + std::to_string(order)) - expected).norm(), 1e-12);
    EXPECT_EQ(motion.euler(0, *motion.skeleton().find("Joint" + std::to_string(order))).xyz_deg,
              Eigen::Vector3d(30, -45, 60));
  }
}

// --- Curves --------------------------------------------------------------------

constexpr std::uint32_t kConstant = 0x2, kLinear = 0x4, kCubic = 0x8, kConstantNext = 0x100;
constexpr std::uint32_t kWeightedRight = 0x01000000, kWeightedNextLeft = 0x02000000;

// One joint whose X rotation is keyed at frames 0 and 4 (value 10 then 50),
// sampled at frames 0..4; the attribute of key 0 decides the segment.
Motion keyed_segment(TempDir& dir, const std::string& name, std::uint32_t flags,
                     std::vector<double> data) {
  AsciiFbx fbx;
  fbx.model(1, "Root", "LimbNode", 0, {});
  fbx.stack(100, "Take", 0, 4 * kTicks120, 101);
  fbx.curve_node(200, 101, 1, "Lcl Rotation", {});
  data.resize(8, 0.0);
  fbx.curve(300, 200, 'X', {0, 4 * kTicks120}, {10, 50}, {flags, kLinear}, data);
  return read_fbx_file(fbx.write(dir, name));
}

double x_at(const Motion& motion, int frame) { return motion.euler(frame, 0).xyz_deg.x(); }

TEST(FbxAsciiRead, ConstantAndLinearSegments) {
  TempDir dir;
  const Motion constant = keyed_segment(dir, "constant.fbx", kConstant, {});
  const Motion next = keyed_segment(dir, "next.fbx", kConstant | kConstantNext, {});
  const Motion linear = keyed_segment(dir, "linear.fbx", kLinear, {});
  for (int f = 0; f < 5; ++f) {
    EXPECT_EQ(x_at(constant, f), f < 4 ? 10.0 : 50.0);
    EXPECT_EQ(x_at(next, f), f == 0 ? 10.0 : 50.0);
    EXPECT_NEAR(x_at(linear, f), 10.0 + 10.0 * f, 1e-12);  // 10 + 40 f / 4
  }
}

TEST(FbxAsciiRead, CubicSegmentIsTheHermiteOfItsSlopes) {
  // Unweighted (weights 1/3): Hermite with slopes s0 = 300, s1 = -120 deg/s
  // over d = 4/120 s. At u: h00 v0 + h10 d s0 + h01 v1 + h11 d s1.
  TempDir dir;
  const double s0 = 300, s1 = -120, d = 4.0 / 120.0;
  const Motion cubic = keyed_segment(dir, "cubic.fbx", kCubic, {s0, s1, 0, 0});
  for (int f = 0; f < 5; ++f) {
    const double u = f / 4.0;
    const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
    const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
    EXPECT_NEAR(x_at(cubic, f), h00 * 10 + h10 * d * s0 + h01 * 50 + h11 * d * s1, 1e-9) << f;
  }
  // Weighted, both weights 0.5 (4999.5 of 9999: stored 5000 -> 0.50005; use
  // 9999/2 rounded down = 4999 -> w = 0.49995). By symmetry of the time
  // polynomial with equal weights, u = 1/2 at the middle frame, where the
  // Bezier value is (v0 + 3 (v0 + s0 w d) + 3 (v1 - s1 w d) + v1) / 8.
  const double w = 4999.0 / 9999.0;
  const std::uint32_t packed = 4999u | (4999u << 16);
  const Motion weighted =
      keyed_segment(dir, "weighted.fbx", kCubic | kWeightedRight | kWeightedNextLeft,
                    {s0, s1, static_cast<double>(packed), 0});
  EXPECT_NEAR(x_at(weighted, 2), (10 + 3 * (10 + s0 * w * d) + 3 * (50 - s1 * w * d) + 50) / 8.0,
              1e-9);
  EXPECT_EQ(x_at(weighted, 0), 10.0);
  EXPECT_EQ(x_at(weighted, 4), 50.0);
}

TEST(FbxAsciiRead, A270DegreeTurnBetweenTwoKeysTurns270Degrees) {
  // Z rotation keyed 0 then 270 over two frames, linear: 135 at the middle
  // frame. A rotation round trip would give the short way (-45 at the middle).
  AsciiFbx fbx;
  fbx.model(1, "Root", "LimbNode", 0, {});
  fbx.model(2, "End", "LimbNode", 1, {lcl_prop("Lcl Translation", {10, 0, 0})});
  fbx.stack(100, "Take", 0, 2 * kTicks120, 101);
  fbx.curve_node(200, 101, 1, "Lcl Rotation", {});
  fbx.curve(300, 200, 'Z', {0, 2 * kTicks120}, {0, 270}, {kLinear}, {0, 0, 0, 0});
  TempDir dir;
  const Motion motion = read_fbx_file(fbx.write(dir, "turn.fbx"));
  ASSERT_EQ(motion.frame_count(), 3);
  EXPECT_EQ(motion.euler(1, 0).xyz_deg.z(), 135.0);
  EXPECT_EQ(motion.euler(2, 0).xyz_deg.z(), 270.0);
  // End = Rz(135) (10, 0, 0) = 10 (cos 135, sin 135, 0).
  EXPECT_LE(
      (position_of(motion, 1, "End") - 10.0 * Eigen::Vector3d(-std::sqrt(0.5), std::sqrt(0.5), 0))
          .norm(),
      1e-12);
}

// --- Skeletons of animated nulls ------------------------------------------------

// A hierarchy of animated Null nodes and no LimbNode (hand-keyed files and
// exporters that write none, as the public Assimp test file
// 2013_BINARY_anims_with_full_rotations_between_keys.fbx): Root turns a full
// turn about Z in four frames, Mid (10 cm along Root's X) a full turn back
// about X, End sits 5 cm along Mid's Y.
AsciiFbx animated_nulls(const std::string& type) {
  AsciiFbx fbx;
  fbx.model(1, "Root", type, 0, {});
  fbx.model(2, "Mid", type, 1, {lcl_prop("Lcl Translation", {10, 0, 0})});
  fbx.model(3, "End", type, 2, {lcl_prop("Lcl Translation", {0, 5, 0})});
  fbx.stack(100, "Take", 0, 4 * kTicks120, 101);
  fbx.curve_node(200, 101, 1, "Lcl Rotation", {});
  fbx.curve(300, 200, 'Z', {0, 4 * kTicks120}, {0, 360}, {kLinear}, {0, 0, 0, 0});
  fbx.curve_node(210, 101, 2, "Lcl Rotation", {});
  fbx.curve(310, 210, 'X', {0, 4 * kTicks120}, {0, -360}, {kLinear}, {0, 0, 0, 0});
  fbx.curve_node(220, 101, 3, "Lcl Translation", {0, 5, 0});
  fbx.curve(320, 220, 'Y', {0, 4 * kTicks120}, {5, 5}, {kLinear}, {0, 0, 0, 0});
  return fbx;
}

TEST(FbxAsciiRead, AHierarchyOfAnimatedNullsIsASkeletonWithTheFullTurnsBetweenKeys) {
  for (const std::string type : {"Null", ""}) {
    SCOPED_TRACE("node type '" + type + "'");
    TempDir dir;
    const Motion motion = read_fbx_file(animated_nulls(type).write(dir, "nulls.fbx"));
    ASSERT_EQ(motion.joint_count(), 3);
    ASSERT_EQ(motion.frame_count(), 5);
    EXPECT_EQ(motion.skeleton().name(0), "Root");
    EXPECT_EQ(motion.skeleton().parent(2), 1);
    for (int f = 0; f < 5; ++f) {
      // The authored values, 90 degrees a frame (never the short way round).
      EXPECT_EQ(motion.euler(f, 0).xyz_deg.z(), 90.0 * f);
      EXPECT_EQ(motion.euler(f, 1).xyz_deg.x(), -90.0 * f);
      // End = Rz(t) ((10, 0, 0) + Rx(-t) (0, 5, 0)), t = 90 f degrees:
      // Rx(-t) (0, 5, 0) = (0, 5 cos t, -5 sin t).
      const double t = 90.0 * f * kDeg;
      const Eigen::Vector3d in_root(10, 5 * std::cos(t), -5 * std::sin(t));
      const Eigen::Vector3d expected(std::cos(t) * in_root.x() - std::sin(t) * in_root.y(),
                                     std::sin(t) * in_root.x() + std::cos(t) * in_root.y(),
                                     in_root.z());
      EXPECT_LE((position_of(motion, f, "End") - expected).norm(), 1e-12) << f;
    }
  }
}

TEST(FbxAsciiRead, NullsBesideALimbNodeSkeletonStayHelpers) {
  // The rule for files with LimbNodes is unchanged: an animated Null next to
  // them (a reference, a marker) is not a joint.
  AsciiFbx fbx = animated_nulls("LimbNode");
  fbx.model(4, "Marker", "Null", 0, {});
  fbx.curve_node(230, 101, 4, "Lcl Translation", {});
  fbx.curve(330, 230, 'X', {0, 4 * kTicks120}, {0, 8}, {kLinear}, {0, 0, 0, 0});
  TempDir dir;
  const Motion motion = read_fbx_file(fbx.write(dir, "limbs.fbx"));
  EXPECT_EQ(motion.joint_count(), 3);
  EXPECT_FALSE(motion.skeleton().find("Marker"));
}

TEST(FbxAsciiRead, AFileWithNoAnimatedTransformIsStillRefused) {
  AsciiFbx fbx;
  fbx.model(1, "Root", "Null", 0, {});
  fbx.model(2, "Child", "Null", 1, {lcl_prop("Lcl Translation", {10, 0, 0})});
  fbx.stack(100, "Take", 0, 4 * kTicks120, 101);
  TempDir dir;
  const std::string path = fbx.write(dir, "still.fbx");
  try {
    read_fbx_file(path);
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
    EXPECT_NE(std::string(e.what()).find("still.fbx"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no LimbNode and no animated node"), std::string::npos);
  }
}

// --- Takes, frame rate, units -------------------------------------------------------

AsciiFbx two_takes() {
  AsciiFbx fbx;
  fbx.model(1, "Root", "LimbNode", 0, {});
  fbx.stack(100, "Walk", 0, 2 * kTicks120, 101);
  fbx.curve_node(200, 101, 1, "Lcl Translation", {});
  fbx.curve(300, 200, 'X', {0, 2 * kTicks120}, {0, 2}, {kLinear}, {0, 0, 0, 0});
  fbx.stack(110, "Run", kTicks120, 5 * kTicks120, 111);
  fbx.curve_node(210, 111, 1, "Lcl Translation", {});
  fbx.curve(310, 210, 'Y', {kTicks120, 5 * kTicks120}, {10, 50}, {kLinear}, {0, 0, 0, 0});
  return fbx;
}

TEST(FbxAsciiRead, TwoTakesAreListedAndEachLoadsByName) {
  TempDir dir;
  const std::string path = two_takes().write(dir, "takes.fbx");
  const std::vector<TakeInfo> takes = read_fbx_takes(path);
  ASSERT_EQ(takes.size(), 2u);
  EXPECT_EQ(takes[0].name, "Walk");
  EXPECT_EQ(takes[0].frames, 3);
  EXPECT_DOUBLE_EQ(takes[0].stop_s, 2.0 / 120.0);
  EXPECT_EQ(takes[1].name, "Run");
  EXPECT_DOUBLE_EQ(takes[1].start_s, 1.0 / 120.0);
  EXPECT_EQ(takes[1].frames, 5);
  // Default: the first take.
  const Motion walk = load_motion(path);
  ASSERT_EQ(walk.frame_count(), 3);
  EXPECT_NEAR(walk.translation(2, 0).x(), 2.0, 1e-12);
  EXPECT_EQ(walk.translation(2, 0).y(), 0.0);
  const Motion run = load_motion(path, LoadOptions{"Run"});
  ASSERT_EQ(run.frame_count(), 5);
  EXPECT_NEAR(run.translation(1, 0).y(), 20.0, 1e-12);  // frame 1 = key time 2/120: 10 + 40 / 4
  EXPECT_EQ(run.translation(1, 0).x(), 0.0);
  try {
    load_motion(path, LoadOptions{"Swim"});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("no take named 'Swim' (takes: 'Walk', 'Run')"),
              std::string::npos)
        << e.what();
  }
}

TEST(FbxAsciiRead, CustomFrameRateAndUnitScale) {
  AsciiFbx fbx = two_takes();
  fbx.time_mode = 14;  // eCustom
  fbx.custom_frame_rate = 50;
  fbx.unit_scale = 2.54;  // inches: cm per unit
  TempDir dir;
  const Motion motion = read_fbx_file(fbx.write(dir, "custom.fbx"));
  EXPECT_DOUBLE_EQ(motion.fps(), 50.0);
  // Span 2/120 s at 50 fps: floor(0.8333) + 1 = 1 frame.
  EXPECT_EQ(motion.frame_count(), 1);
  AsciiFbx thirty = two_takes();
  thirty.time_mode = 6;  // eFrames30
  thirty.unit_scale = 2.54;
  const Motion m30 = read_fbx_file(thirty.write(dir, "thirty.fbx"), FbxReadOptions{"Run"});
  EXPECT_DOUBLE_EQ(m30.fps(), 30.0);
  ASSERT_EQ(m30.frame_count(), 2);  // 4/120 s = 1/30 s: frames at 1/120 and 5/120 s
  EXPECT_NEAR(m30.translation(1, 0).y(), 2.54 * 50.0, 1e-12);
}

TEST(FbxAsciiRead, BlenderArmatureScaleAndRotationMoveTheBones) {
  // Blender writes the armature as a Null with scale 100 and -90 degrees
  // about X; bones are in metres below it. Hips at (0, 0, 1) m, Spine 0.2 m
  // above Hips along the bone's Y.
  AsciiFbx fbx;
  fbx.model(1, "Armature", "Null", 0,
            {lcl_prop("Lcl Rotation", {-90, 0, 0}), lcl_prop("Lcl Scaling", {100, 100, 100}),
             enum_prop("InheritType", 1)});
  fbx.model(2, "Hips", "LimbNode", 1,
            {lcl_prop("Lcl Translation", {0, 0, 1}), enum_prop("InheritType", 1)});
  fbx.model(3, "Spine", "LimbNode", 2,
            {lcl_prop("Lcl Translation", {0, 0.2, 0}), enum_prop("InheritType", 1)});
  fbx.stack(100, "Take", 0, 0, 101);
  TempDir dir;
  const Motion motion = read_fbx_file(fbx.write(dir, "blender.fbx"));
  ASSERT_EQ(motion.joint_count(), 2);
  // Rx(-90) maps (x, y, z) to (x, z, -y); times 100.
  EXPECT_LE((position_of(motion, 0, "Hips") - Eigen::Vector3d(0, 100, 0)).norm(), 1e-12);
  EXPECT_LE((position_of(motion, 0, "Spine") - Eigen::Vector3d(0, 100, -20)).norm(), 1e-12);
  // 20 cm bone, not 0.2.
  EXPECT_NEAR(motion.skeleton().rest_offsets()[1].norm(), 20.0, 1e-12);
}

TEST(FbxAsciiRead, MalformedTextIsOneLineErrorWithItsLine) {
  TempDir dir;
  const std::string path = dir.file("bad.fbx");
  testing::write_text_file(path,
                           "FBXHeaderExtension:  {\n\tFBXVersion: 7400\n}\nObjects:  {\n\tModel: "
                           "1, \"Model::A\" \"x\"\n}\n");
  try {
    read_fbx_file(path);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(std::string(e.what()).find("expected ','"), std::string::npos) << e.what();
  }
  testing::write_text_file(path, "FBXHeaderExtension:  {\n\tFBXVersion: 6100\n}\n");
  EXPECT_THROW(read_fbx_file(path), Error);
  testing::write_text_file(path, "Objects:  {\n\tKeyTime: *3 {\n\t\ta: 1,2\n\t}\n}\n");
  try {
    read_fbx_file(path);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("declares 3 values but holds 2"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace motionsim

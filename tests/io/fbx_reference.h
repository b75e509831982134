#pragma once
// An independent reading of a binary FBX take, for checking read_fbx_file.
//
// It shares only the record walker (fbx_validate.h) with the library: model
// properties (Lcl Translation, Lcl Rotation, PreRotation, RotationOrder), the
// connection graph, animation curves (inflated here with zlib) and the take's
// LocalTime are interpreted here, and forward kinematics follows the FBX SDK's
// documented transform T * PreRotation * R(order) directly, with rotation
// matrices written out per order (not through motionsim's euler.cpp). Pivots
// and offsets are not modelled: the BCU takes have none (checked by
// has_pivots()).

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace motionsim::testing::fbxref {

inline constexpr std::int64_t kTicksPerSecond = 46186158000;  // FBX time unit

struct Curve {
  std::vector<std::int64_t> times;
  std::vector<double> values;
  double at(std::int64_t time) const;  // exact key, else linear, clamped
};

struct Model {
  std::string name;
  std::string type;  // "LimbNode", "Null", ...
  int parent = -1;   // index into Take::models, -1 under the scene root
  Eigen::Vector3d lcl_translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d lcl_rotation_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d pre_rotation_deg = Eigen::Vector3d::Zero();
  int rotation_order = 0;  // FBX enum
  bool pivots = false;     // any non-zero pivot/offset/post-rotation property
  const Curve* translation[3] = {nullptr, nullptr, nullptr};
  const Curve* rotation[3] = {nullptr, nullptr, nullptr};
};

struct Take {
  std::vector<Model> models;
  std::map<std::string, int> by_name;
  std::vector<Curve> curves;  // storage, referenced by Model
  std::int64_t local_start = 0;
  std::int64_t local_stop = 0;
  int time_mode = 0;  // GlobalSettings TimeMode enum (1 = 120 fps)
  int key_count_max = 0;

  // Animated or static local values at FBX time `time`.
  Eigen::Vector3d translation(int model, std::int64_t time) const;
  Eigen::Vector3d rotation_deg(int model, std::int64_t time) const;
  Eigen::Isometry3d global(int model, std::int64_t time) const;
  bool has_pivots() const;
};

// Throws std::runtime_error on anything unexpected.
Take load_take(const std::string& path);

// R for FBX Euler angles (degrees) in FBX order `fbx_order` (0 = eEulerXYZ:
// X acts first, R = Rz * Ry * Rx).
Eigen::Matrix3d fbx_euler_matrix(const Eigen::Vector3d& angles_deg, int fbx_order);

}  // namespace motionsim::testing::fbxref

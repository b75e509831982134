#include "fbx_reference.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <iterator>
#include <numbers>
#include <stdexcept>

#include "io/fbx_validate.h"

namespace motionsim::testing::fbxref {
namespace {

using detail::FbxDocument;
using detail::FbxProperty;
using detail::FbxRecord;

std::vector<double> array_values(const std::vector<std::uint8_t>& bytes,
                                 const FbxProperty& property) {
  std::vector<double> values;
  if (property.encoding == 0) {
    detail::decode_raw_array(bytes, property, values);
    return values;
  }
  std::vector<std::uint8_t> inflated(static_cast<std::size_t>(property.array_length) *
                                     detail::fbx_array_element_size(property.type));
  uLongf inflated_size = static_cast<uLongf>(inflated.size());
  if (uncompress(inflated.data(), &inflated_size, bytes.data() + property.data_offset,
                 property.stored_bytes) != Z_OK ||
      inflated_size != inflated.size()) {
    throw std::runtime_error("cannot inflate array");
  }
  detail::decode_array_elements(inflated, property.type, values);
  return values;
}

std::string object_name(const std::string& raw) {
  return raw.substr(0, raw.find(std::string("\0\1", 2)));
}

Eigen::Matrix3d axis_matrix(int axis, double angle_deg) {
  return Eigen::AngleAxisd(angle_deg * std::numbers::pi / 180.0, Eigen::Vector3d::Unit(axis))
      .toRotationMatrix();
}

}  // namespace

double Curve::at(std::int64_t time) const {
  const auto it = std::lower_bound(times.begin(), times.end(), time);
  if (it == times.end()) return values.back();
  const auto i = static_cast<std::size_t>(it - times.begin());
  if (*it == time || i == 0) return values[i];
  const double w =
      static_cast<double>(time - times[i - 1]) / static_cast<double>(times[i] - times[i - 1]);
  return (1.0 - w) * values[i - 1] + w * values[i];
}

Eigen::Matrix3d fbx_euler_matrix(const Eigen::Vector3d& a, int fbx_order) {
  // FBX names the axes in the order they act on a vector (first = rightmost).
  const Eigen::Matrix3d x = axis_matrix(0, a.x());
  const Eigen::Matrix3d y = axis_matrix(1, a.y());
  const Eigen::Matrix3d z = axis_matrix(2, a.z());
  switch (fbx_order) {
    case 0:
      return z * y * x;  // eEulerXYZ
    case 1:
      return y * z * x;  // eEulerXZY
    case 2:
      return x * z * y;  // eEulerYZX
    case 3:
      return z * x * y;  // eEulerYXZ
    case 4:
      return y * x * z;  // eEulerZXY
    case 5:
      return x * y * z;  // eEulerZYX
    default:
      throw std::runtime_error("unsupported rotation order");
  }
}

Eigen::Vector3d Take::translation(int model, std::int64_t time) const {
  const Model& m = models[model];
  Eigen::Vector3d out = m.lcl_translation;
  for (int axis = 0; axis < 3; ++axis) {
    if (m.translation[axis] != nullptr) out[axis] = m.translation[axis]->at(time);
  }
  return out;
}

Eigen::Vector3d Take::rotation_deg(int model, std::int64_t time) const {
  const Model& m = models[model];
  Eigen::Vector3d out = m.lcl_rotation_deg;
  for (int axis = 0; axis < 3; ++axis) {
    if (m.rotation[axis] != nullptr) out[axis] = m.rotation[axis]->at(time);
  }
  return out;
}

Eigen::Isometry3d Take::global(int model, std::int64_t time) const {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int i = model; i >= 0; i = models[i].parent) {
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translation() = translation(i, time);
    // PreRotation is always applied in XYZ order (FBX SDK documentation).
    local.linear() = fbx_euler_matrix(models[i].pre_rotation_deg, 0) *
                     fbx_euler_matrix(rotation_deg(i, time), models[i].rotation_order);
    out = local * out;
  }
  return out;
}

bool Take::has_pivots() const {
  return std::any_of(models.begin(), models.end(), [](const Model& m) { return m.pivots; });
}

Take load_take(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  const FbxDocument doc = detail::parse_binary_fbx(bytes, path);
  Take take;

  const int settings = doc.child(doc.child(-1, "GlobalSettings"), "Properties70");
  for (int p : doc.records.at(settings).children) {
    const FbxRecord& r = doc.records[p];
    if (r.properties.size() >= 5 && r.properties[0].text == "TimeMode")
      take.time_mode = static_cast<int>(r.properties[4].integer);
  }
  const int local_time = doc.child(doc.child(doc.child(-1, "Takes"), "Take"), "LocalTime");
  take.local_start = doc.records.at(local_time).properties.at(0).integer;
  take.local_stop = doc.records.at(local_time).properties.at(1).integer;

  // Objects by id.
  std::map<std::int64_t, int> model_of_id;
  std::map<std::int64_t, std::vector<double>> curve_node_defaults;
  std::map<std::int64_t, int> curve_of_id;
  std::vector<std::pair<std::vector<std::int64_t>, std::vector<double>>> raw_curves;
  const int objects = doc.child(-1, "Objects");
  for (int index : doc.records.at(objects).children) {
    const FbxRecord& object = doc.records[index];
    const std::int64_t id = object.properties.at(0).integer;
    if (object.name == "Model") {
      Model model;
      model.name = object_name(object.properties.at(1).text);
      model.type = object.properties.at(2).text;
      for (int p : doc.records.at(doc.child(index, "Properties70")).children) {
        const FbxRecord& r = doc.records[p];
        const std::string& key = r.properties.at(0).text;
        auto vec = [&] {
          return Eigen::Vector3d(r.properties.at(4).real, r.properties.at(5).real,
                                 r.properties.at(6).real);
        };
        if (key == "Lcl Translation") model.lcl_translation = vec();
        if (key == "Lcl Rotation") model.lcl_rotation_deg = vec();
        if (key == "PreRotation") model.pre_rotation_deg = vec();
        if (key == "RotationOrder")
          model.rotation_order = static_cast<int>(r.properties.at(4).integer);
        if ((key == "PostRotation" || key == "RotationOffset" || key == "RotationPivot" ||
             key == "ScalingOffset" || key == "ScalingPivot" || key == "GeometricTranslation" ||
             key == "GeometricRotation") &&
            vec().norm() != 0.0) {
          model.pivots = true;
        }
      }
      model_of_id[id] = static_cast<int>(take.models.size());
      take.by_name[model.name] = static_cast<int>(take.models.size());
      take.models.push_back(model);
    } else if (object.name == "AnimationCurve") {
      std::vector<double> times =
          array_values(bytes, doc.records.at(doc.child(index, "KeyTime")).properties.at(0));
      std::vector<double> values =
          array_values(bytes, doc.records.at(doc.child(index, "KeyValueFloat")).properties.at(0));
      if (times.size() != values.size() || times.empty())
        throw std::runtime_error("curve key counts differ");
      std::vector<std::int64_t> ticks(times.begin(), times.end());  // exact: below 2^53
      curve_of_id[id] = static_cast<int>(raw_curves.size());
      raw_curves.emplace_back(std::move(ticks), std::move(values));
    } else if (object.name == "AnimationCurveNode") {
      curve_node_defaults[id] = {};
    }
  }
  take.curves.resize(raw_curves.size());
  for (std::size_t i = 0; i < raw_curves.size(); ++i) {
    take.curves[i].times = std::move(raw_curves[i].first);
    take.curves[i].values = std::move(raw_curves[i].second);
    take.key_count_max =
        std::max(take.key_count_max, static_cast<int>(take.curves[i].times.size()));
  }

  // Connections: model -> parent model; curve -> curve node (axis); curve node -> model property.
  std::map<std::int64_t, std::array<int, 3>> node_curves;
  std::vector<std::pair<std::int64_t, std::pair<int, std::string>>> node_targets;
  for (int index : doc.records.at(doc.child(-1, "Connections")).children) {
    const FbxRecord& c = doc.records[index];
    const std::string& kind = c.properties.at(0).text;
    const std::int64_t child = c.properties.at(1).integer;
    const std::int64_t parent = c.properties.at(2).integer;
    if (kind == "OO" && model_of_id.count(child) && model_of_id.count(parent)) {
      take.models[model_of_id[child]].parent = model_of_id[parent];
    } else if (kind == "OP" && curve_of_id.count(child) && curve_node_defaults.count(parent)) {
      const std::string& axis = c.properties.at(3).text;
      auto& slots = node_curves.try_emplace(parent, std::array<int, 3>{-1, -1, -1}).first->second;
      if (axis == "d|X") slots[0] = curve_of_id[child];
      if (axis == "d|Y") slots[1] = curve_of_id[child];
      if (axis == "d|Z") slots[2] = curve_of_id[child];
    } else if (kind == "OP" && curve_node_defaults.count(child) && model_of_id.count(parent)) {
      node_targets.push_back({child, {model_of_id[parent], c.properties.at(3).text}});
    }
  }
  for (const auto& [node, target] : node_targets) {
    const auto slots = node_curves.find(node);
    if (slots == node_curves.end()) continue;
    Model& model = take.models[target.first];
    for (int axis = 0; axis < 3; ++axis) {
      const Curve* curve = slots->second[axis] >= 0 ? &take.curves[slots->second[axis]] : nullptr;
      if (target.second == "Lcl Translation") model.translation[axis] = curve;
      if (target.second == "Lcl Rotation") model.rotation[axis] = curve;
    }
  }
  return take;
}

}  // namespace motionsim::testing::fbxref

#pragma once
// The FBX object graph read from a record tree (binary or ASCII): models and
// their hierarchy, global settings, animation stacks, layers, curve nodes and
// curves, with every id resolved to an index.
//
// What is read (FBX 7.x layout):
//  - GlobalSettings/Properties70: TimeMode, CustomFrameRate, UnitScaleFactor,
//    UpAxis/FrontAxis/CoordAxis and their signs.
//  - Objects/Model: name, class ("LimbNode", "Null", ...) and Properties70:
//    Lcl Translation/Rotation/Scaling, RotationOrder, PreRotation,
//    PostRotation, RotationOffset, RotationPivot, ScalingOffset,
//    ScalingPivot, InheritType.
//  - Objects/AnimationStack (LocalStart/LocalStop), AnimationLayer (Weight,
//    BlendMode, Mute), AnimationCurveNode (d|X, d|Y, d|Z defaults),
//    AnimationCurve (KeyTime, KeyValueFloat, KeyAttrFlags,
//    KeyAttrDataFloat, KeyAttrRefCount).
//  - Connections: OO model -> parent model, layer -> stack, curve node ->
//    layer; OP curve -> curve node axis, curve node -> model property.
//  - Takes/Take LocalTime, for a stack without LocalStart/LocalStop.
// Everything else (geometry, materials, deformers, unknown objects and
// properties) is skipped. A connection to an id that no object has is
// ignored; a model with several parents keeps the first.
//
// Bounds: arrays are decoded only for curves, each checked against the size
// the validator accepted (zlib output is never larger than claimed); key
// counts are bounded by the file.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "io/fbx_validate.h"

namespace motionsim::detail {

struct FbxKeySegment {
  // Interpolation from this key to the next (FbxAnimCurveDef).
  enum class Interpolation : unsigned char { kConstant, kLinear, kCubic };
  Interpolation interpolation = Interpolation::kLinear;
  bool constant_next = false;       // constant: hold the next key's value
  bool tcb = false;                 // cubic with TCB tangents (slopes computed, not stored)
  double right_slope = 0.0;         // value units per second, leaving this key
  double next_left_slope = 0.0;     // value units per second, arriving at the next key
  double right_weight = 1.0 / 3.0;  // fraction of the segment's duration
  double next_left_weight = 1.0 / 3.0;
};

// Decoded on first use (load_fbx_curve): a take reads only the curves of
// the nodes it needs, and the key attributes only where a frame falls
// between two keys.
struct FbxCurve {
  int record = -1;                      // in FbxScene::document
  bool loaded = false;                  // times and values
  bool attributes_loaded = false;       // segments
  std::vector<std::int64_t> times;      // FBX ticks, non-decreasing
  std::vector<double> values;           // the stored floats, widened
  std::vector<FbxKeySegment> segments;  // one per key (empty until loaded: linear)
};

// A model's static transform properties (Properties70 or the FBX defaults).
struct FbxModel {
  std::int64_t id = 0;
  std::string name;
  std::string type;           // class: "LimbNode", "Null", "Mesh", "Root", ...
  int parent = -1;            // model index, -1 under the scene root
  std::vector<int> children;  // model indices, in connection order
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // Lcl Translation
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();  // Lcl Rotation
  Eigen::Vector3d scaling = Eigen::Vector3d::Ones();       // Lcl Scaling
  Eigen::Vector3d pre_rotation_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d post_rotation_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_pivot = Eigen::Vector3d::Zero();
  Eigen::Vector3d scaling_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d scaling_pivot = Eigen::Vector3d::Zero();
  int rotation_order = 0;  // FBX enum (eEulerXYZ = 0)
  int inherit_type = 0;    // 0 RrSs, 1 RSrs, 2 Rrs
};

// The animated transform properties of a model.
enum class FbxChannel : unsigned char { kTranslation, kRotation, kScaling };

struct FbxCurveNode {
  std::array<double, 3> defaults = {0.0, 0.0, 0.0};  // d|X, d|Y, d|Z
  std::array<int, 3> curves = {-1, -1, -1};          // curve index per axis
};

struct FbxBinding {
  int model = -1;
  FbxChannel channel = FbxChannel::kRotation;
  int curve_node = -1;
};

struct FbxLayer {
  std::string name;
  double weight = 100.0;  // percent
  int blend_mode = 0;     // 0 additive, 1 override, 2 override passthrough
  bool mute = false;
  std::vector<FbxBinding> bindings;
};

struct FbxStack {
  std::string name;
  std::int64_t start = 0;  // ticks
  std::int64_t stop = 0;
  bool has_span = false;
  std::vector<int> layers;  // in connection order; the first is the base layer
};

struct FbxSettings {
  int time_mode = 0;
  double custom_frame_rate = -1.0;
  double unit_scale_cm = 1.0;  // UnitScaleFactor: centimetres per file unit
  int up_axis = 1, up_sign = 1, front_axis = 2, front_sign = 1, coord_axis = 0, coord_sign = 1;
};

struct FbxScene {
  FbxDocument document;                 // the record tree, for curves decoded later
  std::span<const std::uint8_t> bytes;  // the binary file (must outlive the scene)
  std::vector<double> scratch;          // decoding buffer
  FbxSettings settings;
  std::vector<FbxModel> models;
  std::vector<FbxCurve> curves;
  std::vector<FbxCurveNode> curve_nodes;
  std::vector<FbxLayer> layers;
  std::vector<FbxStack> stacks;  // in file order
};

// Builds the graph. `bytes` is the binary file the document was walked
// from (unused for ASCII); it must outlive the scene, which keeps the
// document. Throws Error(kCorruptInput) naming `path`.
FbxScene read_fbx_scene(FbxDocument document, std::span<const std::uint8_t> bytes,
                        const std::string& path);

// Decodes curve `index` (keys; key attributes too when `with_attributes`)
// unless done already. Throws Error(kCorruptInput) naming `path` for a
// malformed curve.
void load_fbx_curve(FbxScene& scene, int index, bool with_attributes, const std::string& path);

// Frame rate of a GlobalSettings TimeMode (FBX FbxTime::EMode), using
// `custom_frame_rate` for eCustom; 0 when the mode gives none (eDefaultMode,
// unknown values).
double fbx_time_mode_fps(int time_mode, double custom_frame_rate);

// Decodes any numeric array property (raw, zlib or ASCII inline) to doubles.
// Throws Error(kCorruptInput) naming `path` when it cannot.
void fbx_array_values(const FbxDocument& document, std::span<const std::uint8_t> bytes,
                      const FbxProperty& property, const std::string& path,
                      std::vector<double>& out_values);

// The object name in a Model/AnimStack name property: "Hips\0\1Model"
// (binary) or "Model::Hips" (ASCII) -> "Hips".
std::string fbx_object_name(const std::string& raw);

}  // namespace motionsim::detail

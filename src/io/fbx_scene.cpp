#include "io/fbx_scene.h"

#if MOTIONSIM_HAVE_LIBDEFLATE
#include <libdeflate.h>
#else
#include <zlib.h>
#endif

#include <bit>
#include <cmath>
#include <limits>
#include <new>
#include <unordered_map>

#include "motionsim/core/error.h"

namespace motionsim::detail {
namespace {

constexpr std::uint32_t kInterpolationConstant = 0x00000002;
constexpr std::uint32_t kInterpolationLinear = 0x00000004;
constexpr std::uint32_t kInterpolationCubic = 0x00000008;
constexpr std::uint32_t kConstantNext = 0x00000100;
constexpr std::uint32_t kTangentTcb = 0x00000200;
constexpr std::uint32_t kWeightedRight = 0x01000000;
constexpr std::uint32_t kWeightedNextLeft = 0x02000000;
constexpr double kWeightScale = 9999.0;  // weights are stored as 16-bit fractions of 9999

enum class Kind : unsigned char { kModel, kCurve, kCurveNode, kLayer, kStack };
struct ObjectRef {
  Kind kind;
  int index;
};

const FbxProperty* property_at(const FbxRecord& record, std::size_t i) {
  return i < record.properties.size() ? &record.properties[i] : nullptr;
}

// The P records of `record`'s Properties70 child, visited as (name, record).
template <typename Visit>
void for_each_p(const FbxDocument& doc, int record, Visit&& visit) {
  const int properties = doc.child(record, "Properties70");
  if (properties < 0) return;
  for (int p : doc.records[properties].children) {
    const FbxRecord& r = doc.records[p];
    if (r.name != "P" || r.properties.empty()) continue;
    visit(r.properties[0].text, r);
  }
}

bool is_numeric(const FbxProperty& p) {
  return p.type == 'Y' || p.type == 'C' || p.type == 'I' || p.type == 'L' || p.type == 'F' ||
         p.type == 'D';
}

// Value i of a P record (after its four name/type/label/flags strings).
bool p_number(const FbxRecord& r, std::size_t i, double& out) {
  const FbxProperty* p = property_at(r, 4 + i);
  if (p == nullptr || !is_numeric(*p) || !std::isfinite(p->real)) return false;
  out = p->real;
  return true;
}

void p_vector(const FbxRecord& r, Eigen::Vector3d& out) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!p_number(r, static_cast<std::size_t>(i), v[i])) return;  // malformed: keep the default
  }
  out = v;
}

void p_int(const FbxRecord& r, int& out) {
  double v = 0.0;
  if (p_number(r, 0, v) && std::abs(v) < 1e9) out = static_cast<int>(v);
}

void p_int64(const FbxRecord& r, std::int64_t& out, bool& found) {
  const FbxProperty* p = property_at(r, 4);
  if (p == nullptr || !is_numeric(*p)) return;
  out = p->integer;
  found = true;
}

std::int64_t object_id(const FbxRecord& record) {
  const FbxProperty* p = property_at(record, 0);
  return p != nullptr && is_numeric(*p) ? p->integer : std::numeric_limits<std::int64_t>::min();
}

std::string text_at(const FbxRecord& record, std::size_t i) {
  const FbxProperty* p = property_at(record, i);
  return p != nullptr && (p->type == 'S' || p->type == 'R') ? p->text : std::string();
}

const FbxProperty* array_of(const FbxDocument& doc_, int record, const char* name) {
  const int child = doc_.child(record, name);
  if (child < 0) return nullptr;
  const FbxProperty* p = property_at(doc_.records[child], 0);
  return p != nullptr && p->is_array() ? p : nullptr;
}

[[noreturn]] void fail_curve(const std::string& path_, const FbxRecord& record,
                             const std::string& reason) {
  throw_corrupt_input(path_, 0,
                      "FBX AnimationCurve " + std::to_string(object_id(record)) + ": " + reason);
}

struct CurveReader {
  const FbxDocument& doc_;
  std::span<const std::uint8_t> bytes_;
  const std::string& path_;
  std::vector<double>& scratch_;

  const FbxProperty* array_of(int record, const char* name) const {
    return detail::array_of(doc_, record, name);
  }

  void read_keys(int index, FbxCurve& curve) {
    const FbxRecord& record = doc_.records[index];
    const FbxProperty* times = array_of(index, "KeyTime");
    const FbxProperty* values = array_of(index, "KeyValueFloat");
    if (times == nullptr || values == nullptr) {
      // A curve without keys holds its Default value.
      const int def = doc_.child(index, "Default");
      double value = 0.0;
      if (def >= 0 && !doc_.records[def].properties.empty() &&
          is_numeric(doc_.records[def].properties[0])) {
        value = doc_.records[def].properties[0].real;
      }
      if (!std::isfinite(value)) fail_curve(path_, record, "non-finite default value");
      curve.times = {0};
      curve.values = {value};
      curve.segments.resize(1);
      curve.attributes_loaded = true;
      return;
    }
    fbx_array_values(doc_, bytes_, *times, path_, scratch_);
    curve.times.reserve(scratch_.size());
    for (const double t : scratch_) {
      if (!(std::abs(t) < 9.0e18)) fail_curve(path_, record, "key time out of range");
      if (!curve.times.empty() && static_cast<std::int64_t>(t) < curve.times.back()) {
        fail_curve(path_, record, "keys are not in time order");
      }
      curve.times.push_back(static_cast<std::int64_t>(t));
    }
    fbx_array_values(doc_, bytes_, *values, path_, curve.values);
    if (curve.values.size() != curve.times.size()) {
      fail_curve(path_, record,
                 std::to_string(curve.times.size()) + " key times but " +
                     std::to_string(curve.values.size()) + " key values");
    }
    if (curve.times.empty()) fail_curve(path_, record, "no keys");
    for (const double v : curve.values) {
      if (!std::isfinite(v)) fail_curve(path_, record, "non-finite key value");
    }
  }

  void read_key_attributes(int index, FbxCurve& curve) {
    const std::size_t keys = curve.times.size();
    curve.segments.assign(keys, FbxKeySegment{});
    const FbxProperty* flags_p = array_of(index, "KeyAttrFlags");
    const FbxProperty* data_p = array_of(index, "KeyAttrDataFloat");
    const FbxProperty* counts_p = array_of(index, "KeyAttrRefCount");
    if (flags_p == nullptr) return;  // no attributes: linear
    std::vector<double> flags;
    std::vector<double> data;
    std::vector<double> counts;
    fbx_array_values(doc_, bytes_, *flags_p, path_, flags);
    if (data_p != nullptr) fbx_array_values(doc_, bytes_, *data_p, path_, data);
    if (counts_p != nullptr) fbx_array_values(doc_, bytes_, *counts_p, path_, counts);
    std::size_t key = 0;
    for (std::size_t a = 0; a < flags.size() && key < keys; ++a) {
      FbxKeySegment segment;
      const auto bits = static_cast<std::uint32_t>(
          static_cast<std::int64_t>(std::isfinite(flags[a]) ? flags[a] : 0.0));
      if (bits & kInterpolationConstant) {
        segment.interpolation = FbxKeySegment::Interpolation::kConstant;
        segment.constant_next = (bits & kConstantNext) != 0;
      } else if (bits & kInterpolationCubic) {
        segment.interpolation = FbxKeySegment::Interpolation::kCubic;
        segment.tcb = (bits & kTangentTcb) != 0;
      } else if (bits & kInterpolationLinear) {
        segment.interpolation = FbxKeySegment::Interpolation::kLinear;
      }
      if (4 * a + 3 < data.size()) {
        const double right = data[4 * a];
        const double next_left = data[4 * a + 1];
        segment.right_slope = std::isfinite(right) ? right : 0.0;
        segment.next_left_slope = std::isfinite(next_left) ? next_left : 0.0;
        // Two 16-bit weights packed into the third value: the bits of a float
        // in binary files, the same 32-bit integer written out in ASCII ones.
        const double packed = data[4 * a + 2];
        std::uint32_t weight_bits = 0;
        if (doc_.ascii) {
          weight_bits = std::isfinite(packed) && packed >= 0 && packed < 4294967296.0
                            ? static_cast<std::uint32_t>(packed)
                            : 0;
        } else {
          weight_bits = std::bit_cast<std::uint32_t>(static_cast<float>(packed));
        }
        if (bits & kWeightedRight)
          segment.right_weight = std::min(1.0, (weight_bits & 0xFFFFu) / kWeightScale);
        if (bits & kWeightedNextLeft)
          segment.next_left_weight = std::min(1.0, (weight_bits >> 16) / kWeightScale);
      }
      // How many consecutive keys share this attribute (1 when not given).
      double count = a < counts.size() ? counts[a] : 1.0;
      if (!(count >= 1.0)) count = 1.0;
      const std::size_t n =
          count > static_cast<double>(keys) ? keys : static_cast<std::size_t>(count);
      for (std::size_t i = 0; i < n && key < keys; ++i) curve.segments[key++] = segment;
    }
    // Keys past the last attribute keep the last one.
    for (; key < keys && key > 0; ++key) curve.segments[key] = curve.segments[key - 1];
  }
};

class SceneReader {
 public:
  SceneReader(const FbxDocument& doc, std::span<const std::uint8_t> bytes, const std::string& path)
      : doc_(doc), bytes_(bytes), path_(path) {}

  FbxScene run() {
    scene_.bytes = bytes_;
    read_settings();
    const int objects = doc_.child(-1, "Objects");
    if (objects >= 0) {
      for (int index : doc_.records[objects].children) read_object(index);
    }
    const int connections = doc_.child(-1, "Connections");
    if (connections >= 0) {
      for (int index : doc_.records[connections].children) read_connection(doc_.records[index]);
    }
    read_take_spans();
    return std::move(scene_);
  }

 private:
  void read_settings() {
    const int settings = doc_.child(-1, "GlobalSettings");
    if (settings < 0) return;
    FbxSettings& s = scene_.settings;
    for_each_p(doc_, settings, [&](const std::string& name, const FbxRecord& r) {
      double v = 0.0;
      if (name == "TimeMode") p_int(r, s.time_mode);
      if (name == "CustomFrameRate" && p_number(r, 0, v)) s.custom_frame_rate = v;
      if (name == "UnitScaleFactor" && p_number(r, 0, v)) s.unit_scale_cm = v;
      if (name == "UpAxis") p_int(r, s.up_axis);
      if (name == "UpAxisSign") p_int(r, s.up_sign);
      if (name == "FrontAxis") p_int(r, s.front_axis);
      if (name == "FrontAxisSign") p_int(r, s.front_sign);
      if (name == "CoordAxis") p_int(r, s.coord_axis);
      if (name == "CoordAxisSign") p_int(r, s.coord_sign);
    });
  }

  void read_object(int index) {
    const FbxRecord& record = doc_.records[index];
    const std::int64_t id = object_id(record);
    if (record.name == "Model") {
      FbxModel model;
      model.id = id;
      model.name = fbx_object_name(text_at(record, 1));
      model.type = text_at(record, 2);
      for_each_p(doc_, index, [&](const std::string& name, const FbxRecord& r) {
        if (name == "Lcl Translation")
          p_vector(r, model.translation);
        else if (name == "Lcl Rotation")
          p_vector(r, model.rotation_deg);
        else if (name == "Lcl Scaling")
          p_vector(r, model.scaling);
        else if (name == "PreRotation")
          p_vector(r, model.pre_rotation_deg);
        else if (name == "PostRotation")
          p_vector(r, model.post_rotation_deg);
        else if (name == "RotationOffset")
          p_vector(r, model.rotation_offset);
        else if (name == "RotationPivot")
          p_vector(r, model.rotation_pivot);
        else if (name == "ScalingOffset")
          p_vector(r, model.scaling_offset);
        else if (name == "ScalingPivot")
          p_vector(r, model.scaling_pivot);
        else if (name == "RotationOrder")
          p_int(r, model.rotation_order);
        else if (name == "InheritType")
          p_int(r, model.inherit_type);
      });
      add(id, Kind::kModel, static_cast<int>(scene_.models.size()));
      scene_.models.push_back(std::move(model));
    } else if (record.name == "AnimationCurve") {
      add(id, Kind::kCurve, static_cast<int>(scene_.curves.size()));
      FbxCurve curve;
      curve.record = index;  // keys decoded on first use (load_fbx_curve)
      scene_.curves.push_back(std::move(curve));
    } else if (record.name == "AnimationCurveNode") {
      FbxCurveNode node;
      for_each_p(doc_, index, [&](const std::string& name, const FbxRecord& r) {
        double v = 0.0;
        if (name.size() == 3 && name[0] == 'd' && name[1] == '|' && name[2] >= 'X' &&
            name[2] <= 'Z' && p_number(r, 0, v)) {
          node.defaults[static_cast<std::size_t>(name[2] - 'X')] = v;
        }
      });
      add(id, Kind::kCurveNode, static_cast<int>(scene_.curve_nodes.size()));
      scene_.curve_nodes.push_back(node);
    } else if (record.name == "AnimationLayer") {
      FbxLayer layer;
      layer.name = fbx_object_name(text_at(record, 1));
      for_each_p(doc_, index, [&](const std::string& name, const FbxRecord& r) {
        double v = 0.0;
        if (name == "Weight" && p_number(r, 0, v)) layer.weight = v;
        if (name == "BlendMode") p_int(r, layer.blend_mode);
        if (name == "Mute" && p_number(r, 0, v)) layer.mute = v != 0.0;
      });
      add(id, Kind::kLayer, static_cast<int>(scene_.layers.size()));
      scene_.layers.push_back(std::move(layer));
    } else if (record.name == "AnimationStack") {
      FbxStack stack;
      stack.name = fbx_object_name(text_at(record, 1));
      bool has_start = false;
      bool has_stop = false;
      for_each_p(doc_, index, [&](const std::string& name, const FbxRecord& r) {
        if (name == "LocalStart") p_int64(r, stack.start, has_start);
        if (name == "LocalStop") p_int64(r, stack.stop, has_stop);
      });
      stack.has_span = has_start && has_stop;
      add(id, Kind::kStack, static_cast<int>(scene_.stacks.size()));
      scene_.stacks.push_back(std::move(stack));
    }
  }

  void add(std::int64_t id, Kind kind, int index) { ids_.try_emplace(id, ObjectRef{kind, index}); }

  const ObjectRef* find(std::int64_t id) const {
    const auto it = ids_.find(id);
    return it == ids_.end() ? nullptr : &it->second;
  }

  void read_connection(const FbxRecord& c) {
    const std::string kind = text_at(c, 0);
    const FbxProperty* child_p = property_at(c, 1);
    const FbxProperty* parent_p = property_at(c, 2);
    if (child_p == nullptr || parent_p == nullptr || !is_numeric(*child_p) ||
        !is_numeric(*parent_p))
      return;
    const ObjectRef* child = find(child_p->integer);
    if (child == nullptr) return;
    const ObjectRef* parent = find(parent_p->integer);
    if (kind == "OO") {
      if (parent == nullptr) return;  // e.g. the scene root, id 0
      if (child->kind == Kind::kModel && parent->kind == Kind::kModel) {
        FbxModel& model = scene_.models[child->index];
        if (model.parent < 0 && child->index != parent->index) {
          model.parent = parent->index;
          scene_.models[parent->index].children.push_back(child->index);
        }
      } else if (child->kind == Kind::kLayer && parent->kind == Kind::kStack) {
        scene_.stacks[parent->index].layers.push_back(child->index);
      } else if (child->kind == Kind::kCurveNode && parent->kind == Kind::kLayer) {
        node_layer_.emplace(child->index, parent->index);
      }
    } else if (kind == "OP" && parent != nullptr) {
      const std::string target = text_at(c, 3);
      if (child->kind == Kind::kCurve && parent->kind == Kind::kCurveNode) {
        if (target.size() == 3 && target[0] == 'd' && target[1] == '|' && target[2] >= 'X' &&
            target[2] <= 'Z') {
          scene_.curve_nodes[parent->index].curves[static_cast<std::size_t>(target[2] - 'X')] =
              child->index;
        }
      } else if (child->kind == Kind::kCurveNode && parent->kind == Kind::kModel) {
        FbxBinding binding{parent->index, FbxChannel::kRotation, child->index};
        if (target == "Lcl Translation") {
          binding.channel = FbxChannel::kTranslation;
        } else if (target == "Lcl Scaling") {
          binding.channel = FbxChannel::kScaling;
        } else if (target != "Lcl Rotation") {
          return;
        }
        bindings_.push_back(binding);
      }
    }
  }

  // Curve nodes into their layers; stack spans from the Takes section where
  // the stack does not give one.
  void read_take_spans() {
    for (const FbxBinding& binding : bindings_) {
      const auto layer = node_layer_.find(binding.curve_node);
      if (layer != node_layer_.end()) scene_.layers[layer->second].bindings.push_back(binding);
    }
    const int takes = doc_.child(-1, "Takes");
    if (takes < 0) return;
    for (FbxStack& stack : scene_.stacks) {
      if (stack.has_span) continue;
      for (int t : doc_.records[takes].children) {
        const FbxRecord& take = doc_.records[t];
        if (take.name != "Take" || fbx_object_name(text_at(take, 0)) != stack.name) continue;
        const int local = doc_.child(t, "LocalTime");
        if (local < 0) continue;
        const FbxRecord& span = doc_.records[local];
        const FbxProperty* a = property_at(span, 0);
        const FbxProperty* b = property_at(span, 1);
        if (a != nullptr && b != nullptr && is_numeric(*a) && is_numeric(*b)) {
          stack.start = a->integer;
          stack.stop = b->integer;
          stack.has_span = true;
        }
      }
    }
  }

  const FbxDocument& doc_;
  std::span<const std::uint8_t> bytes_;
  const std::string& path_;
  FbxScene scene_;
  std::unordered_map<std::int64_t, ObjectRef> ids_;
  std::unordered_map<int, int> node_layer_;  // curve node -> its (first) layer
  std::vector<FbxBinding> bindings_;
};

}  // namespace

std::string fbx_object_name(const std::string& raw) {
  const std::size_t binary_separator = raw.find(std::string_view("\0\1", 2));
  if (binary_separator != std::string::npos) return raw.substr(0, binary_separator);
  const std::size_t ascii_separator = raw.find("::");
  if (ascii_separator != std::string::npos) return raw.substr(ascii_separator + 2);
  return raw;
}

double fbx_time_mode_fps(int time_mode, double custom_frame_rate) {
  switch (time_mode) {
    case 1:
      return 120.0;
    case 2:
      return 100.0;
    case 3:
      return 60.0;
    case 4:
      return 50.0;
    case 5:
      return 48.0;
    case 6:
      return 30.0;
    case 7:
      return 30.0;  // eFrames30Drop
    case 8:
      return 30000.0 / 1001.0;  // eNTSCDropFrame
    case 9:
      return 30000.0 / 1001.0;  // eNTSCFullFrame
    case 10:
      return 25.0;  // ePAL
    case 11:
      return 24.0;
    case 12:
      return 1000.0;
    case 13:
      return 24000.0 / 1001.0;  // eFilmFullFrame
    case 14:
      return std::isfinite(custom_frame_rate) && custom_frame_rate > 0.0 ? custom_frame_rate : 0.0;
    case 15:
      return 96.0;
    case 16:
      return 72.0;
    case 17:
      return 60000.0 / 1001.0;  // eFrames59dot94
    case 18:
      return 120000.0 / 1001.0;  // eFrames119dot88
    default:
      return 0.0;
  }
}

void fbx_array_values(const FbxDocument& document, std::span<const std::uint8_t> bytes,
                      const FbxProperty& property, const std::string& path,
                      std::vector<double>& out_values) {
  if (property.encoding == kInlineArray) {
    if (property.data_offset < 0 ||
        property.data_offset >= static_cast<std::int64_t>(document.inline_arrays.size())) {
      throw_corrupt_input(path, 0, "FBX array reference out of range");
    }
    out_values = document.inline_arrays[static_cast<std::size_t>(property.data_offset)];
    return;
  }
  const int element_size = fbx_array_element_size(property.type);
  if (element_size == 0) {
    throw_corrupt_input(path, 0,
                        std::string("FBX array of element type '") + property.type +
                            "' where numbers are expected");
  }
  if (property.encoding == 0) {
    decode_raw_array(bytes, property, out_values);
    return;
  }
  if (property.array_length == 0) {
    out_values.clear();
    return;
  }
  // zlib: the validator bounded the claimed size (kMaxFbxArrayBytes and the
  // deflate ratio); inflate writes at most that much.
  // One buffer per thread, reused: no allocation per array.
  static thread_local std::vector<std::uint8_t> inflated;
  inflated.resize(static_cast<std::size_t>(property.array_length) * element_size);
#if MOTIONSIM_HAVE_LIBDEFLATE
  // libdeflate inflates a whole zlib stream in one call, about twice as fast
  // as zlib, and checks the Adler-32 as zlib does. One decompressor per thread.
  struct Decompressor {
    libdeflate_decompressor* d = libdeflate_alloc_decompressor();
    ~Decompressor() { libdeflate_free_decompressor(d); }
  };
  static thread_local Decompressor decompressor;
  if (!decompressor.d) throw std::bad_alloc();
  std::size_t inflated_size = 0;
  const bool ok =
      libdeflate_zlib_decompress(decompressor.d, bytes.data() + property.data_offset,
                                 static_cast<std::size_t>(property.stored_bytes), inflated.data(),
                                 inflated.size(), &inflated_size) == LIBDEFLATE_SUCCESS;
#else
  uLongf inflated_size = static_cast<uLongf>(inflated.size());
  const bool ok = uncompress(inflated.data(), &inflated_size, bytes.data() + property.data_offset,
                             static_cast<uLong>(property.stored_bytes)) == Z_OK;
#endif
  if (!ok || inflated_size != inflated.size()) {
    throw_corrupt_input(path, 0,
                        "corrupted binary FBX at byte " + std::to_string(property.offset) +
                            ": compressed array does not inflate to its " +
                            std::to_string(property.array_length) + " elements");
  }
  decode_array_elements(inflated, property.type, out_values);
}

FbxScene read_fbx_scene(FbxDocument document, std::span<const std::uint8_t> bytes,
                        const std::string& path) {
  FbxScene scene = SceneReader(document, bytes, path).run();
  scene.document = std::move(document);
  return scene;
}

void load_fbx_curve(FbxScene& scene, int index, bool with_attributes, const std::string& path) {
  FbxCurve& curve = scene.curves[static_cast<std::size_t>(index)];
  if (curve.loaded && (curve.attributes_loaded || !with_attributes)) return;
  CurveReader reader{scene.document, scene.bytes, path, scene.scratch};
  if (!curve.loaded) {
    reader.read_keys(curve.record, curve);
    curve.loaded = true;
  }
  if (with_attributes && !curve.attributes_loaded) {
    reader.read_key_attributes(curve.record, curve);
    curve.attributes_loaded = true;
  }
}

}  // namespace motionsim::detail

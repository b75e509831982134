#include "io/fbx_model_facts.h"

#include <charconv>
#include <string_view>
#include <vector>

namespace motionsim::detail {
namespace {

// Binary model names are "Name\0\1Model"; ASCII ones "Model::Name".
std::string binary_object_name(const std::string& raw) {
  const std::size_t separator = raw.find(std::string_view("\0\1", 2));
  return separator == std::string::npos ? raw : raw.substr(0, separator);
}

std::optional<std::int64_t> parse_integer(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t' || text.front() == ',')) text.remove_prefix(1);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end == text.data()) return std::nullopt;
  return value;
}

// Three comma-separated reals.
std::optional<std::array<double, 3>> parse_reals(std::string_view text) {
  std::array<double, 3> out{};
  for (double& value : out) {
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t' || text.front() == ',')) text.remove_prefix(1);
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end == text.data()) return std::nullopt;
    text.remove_prefix(static_cast<std::size_t>(end - text.data()));
  }
  return out;
}

// The quoted strings of one ASCII line, in order.
std::vector<std::string_view> quoted(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = line.find('"', at);
    if (open == std::string_view::npos) break;
    const std::size_t close = line.find('"', open + 1);
    if (close == std::string_view::npos) break;
    out.push_back(line.substr(open + 1, close - open - 1));
    at = close + 1;
  }
  return out;
}

}  // namespace

FbxFileFacts binary_fbx_facts(const FbxDocument& document) {
  FbxFileFacts facts;
  const int objects = document.child(-1, "Objects");
  if (objects >= 0) {
    for (int index : document.records[objects].children) {
      const FbxRecord& model = document.records[index];
      if (model.name != "Model" || model.properties.size() < 3 || model.properties[1].type != 'S') continue;
      FbxModelFacts model_facts;
      model_facts.type = model.properties[2].text;
      const int properties = document.child(index, "Properties70");
      if (properties >= 0) {
        for (int p : document.records[properties].children) {
          const FbxRecord& property = document.records[p];
          if (property.properties.size() >= 5 && property.properties[0].text == "RotationOrder") {
            model_facts.rotation_order = static_cast<int>(property.properties[4].integer);
          }
          if (property.properties.size() >= 7 && property.properties[0].text == "Lcl Rotation") {
            model_facts.lcl_rotation_deg = std::array<double, 3>{
                property.properties[4].real, property.properties[5].real, property.properties[6].real};
          }
        }
      }
      facts.models.emplace(binary_object_name(model.properties[1].text), model_facts);
    }
  }
  const int takes = document.child(-1, "Takes");
  if (takes >= 0) {
    const int current = document.child(takes, "Current");
    std::string current_name;
    if (current >= 0 && !document.records[current].properties.empty()) {
      current_name = document.records[current].properties[0].text;
    }
    for (int take : document.records[takes].children) {
      const FbxRecord& record = document.records[take];
      if (record.name != "Take") continue;
      if (!current_name.empty() && (record.properties.empty() || record.properties[0].text != current_name)) continue;
      const int local_time = document.child(take, "LocalTime");
      if (local_time >= 0 && document.records[local_time].properties.size() >= 2) {
        facts.take_start = document.records[local_time].properties[0].integer;
        facts.take_stop = document.records[local_time].properties[1].integer;
      }
      break;
    }
  }
  return facts;
}

FbxFileFacts ascii_fbx_facts(std::span<const std::uint8_t> text) {
  FbxFileFacts facts;
  const std::string_view all(reinterpret_cast<const char*>(text.data()), text.size());
  std::string current_model;
  bool in_takes = false;
  std::size_t at = 0;
  while (at < all.size()) {
    std::size_t end = all.find('\n', at);
    if (end == std::string_view::npos) end = all.size();
    std::string_view line = all.substr(at, end - at);
    at = end + 1;
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.starts_with("Model:")) {
      const std::vector<std::string_view> strings = quoted(line);
      if (!strings.empty() && strings[0].starts_with("Model::")) {
        current_model = std::string(strings[0].substr(7));
        facts.models[current_model].type = strings.size() > 1 ? std::string(strings[1]) : std::string();
      }
    } else if (line.starts_with("P:") && !current_model.empty()) {
      const std::vector<std::string_view> strings = quoted(line);
      if (!strings.empty() && strings[0] == "RotationOrder") {
        const std::size_t last_quote = line.rfind('"');
        if (const auto value = parse_integer(line.substr(last_quote + 1))) {
          facts.models[current_model].rotation_order = static_cast<int>(*value);
        }
      } else if (strings.size() >= 4 && strings[0] == "Lcl Rotation") {
        if (const auto angles = parse_reals(line.substr(line.rfind('"') + 1))) {
          facts.models[current_model].lcl_rotation_deg = *angles;
        }
      }
    } else if (line.starts_with("Takes:")) {
      in_takes = true;
      current_model.clear();
    } else if (in_takes && line.starts_with("LocalTime:") && !facts.take_start) {
      std::string_view values = line.substr(10);
      const auto start = parse_integer(values);
      const std::size_t comma = values.find(',');
      const auto stop = comma == std::string_view::npos ? std::nullopt : parse_integer(values.substr(comma + 1));
      if (start && stop) {
        facts.take_start = start;
        facts.take_stop = stop;
      }
    }
  }
  return facts;
}

}  // namespace motionsim::detail

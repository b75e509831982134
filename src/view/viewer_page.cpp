#include "motionsim/view/viewer_page.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "motionsim/view/html_text.h"
#include "view/web_assets.h"

namespace motionsim {

namespace detail {

std::string_view web_asset(std::string_view name) {
  for (const WebAsset& asset : web_assets()) {
    if (asset.name == name) return asset.content;
  }
  throw std::logic_error("viewer asset " + std::string(name) + " is not compiled in");
}

}  // namespace detail

namespace {

// Little-endian bytes of 32-bit values, whatever the host's order.
template <typename T>
std::string le_bytes(const std::vector<T>& values) {
  static_assert(sizeof(T) == 4);
  std::string out;
  out.resize(values.size() * 4);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto bits = std::bit_cast<std::uint32_t>(values[i]);
    for (int b = 0; b < 4; ++b) out[4 * i + b] = static_cast<char>((bits >> (8 * b)) & 0xffu);
  }
  return out;
}

std::string b64_f32(const std::vector<float>& values) { return base64_encode(le_bytes(values)); }
std::string b64_i32(const std::vector<std::int32_t>& values) {
  return base64_encode(le_bytes(values));
}

nlohmann::json clip_json(const ViewerClip& clip) {
  return {{"name", clip.name},
          {"fps", clip.fps},
          {"fpsLabel", clip.fps_label},
          {"frames", clip.frame_count},
          {"joints", clip.joint_names},
          {"parents", clip.parents},
          {"measured", clip.measured},
          {"root", clip.root},
          {"staticRoots", clip.static_roots},
          {"bounds", {{"min", clip.bounds_min}, {"max", clip.bounds_max}}},
          {"positions", b64_f32(clip.positions)}};
}

// Cost image cells as bytes, 0 at the image's minimum and 255 at its maximum.
std::string cost_bytes(const CostImage& image) {
  std::string bytes(image.values.size(), '\0');
  const double range = image.max - image.min;
  for (std::size_t i = 0; i < image.values.size(); ++i) {
    const double t = range > 0.0 ? (image.values[i] - image.min) / range : 0.0;
    bytes[i] =
        static_cast<char>(static_cast<unsigned char>(std::clamp(std::lround(t * 255.0), 0L, 255L)));
  }
  return bytes;
}

// The JSON text made safe inside <script>: "</" cannot close the element
// once written as "<\/" (the same string in JSON).
std::string script_safe(std::string text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += text[i];
    }
  }
  return out;
}

// Substitutes each placeholder, found once in the template itself, so a
// value (a file name in the title, say) is never searched for placeholders.
std::string fill_template(std::string_view text,
                          std::vector<std::pair<std::string_view, std::string_view>> fills) {
  std::vector<std::pair<std::size_t, std::size_t>> order;  // position in text, index in fills
  for (std::size_t k = 0; k < fills.size(); ++k) {
    const std::size_t at = text.find(fills[k].first);
    if (at == std::string_view::npos)
      throw std::logic_error("viewer.html lacks " + std::string(fills[k].first));
    order.emplace_back(at, k);
  }
  std::sort(order.begin(), order.end());
  std::string out;
  std::size_t from = 0;
  for (const auto& [at, k] : order) {
    out.append(text.substr(from, at - from));
    out.append(fills[k].second);
    from = at + fills[k].first.size();
  }
  out.append(text.substr(from));
  return out;
}

// The modules other than main.js, as an import map of data: URLs under the
// bare specifier "motionsim/<file>".
std::string import_map() {
  nlohmann::json imports = nlohmann::json::object();
  for (const detail::WebAsset& asset : detail::web_assets()) {
    if (!asset.name.ends_with(".js") || asset.name == "main.js") continue;
    imports["motionsim/" + std::string(asset.name)] =
        "data:text/javascript;base64," + base64_encode(asset.content);
  }
  return script_safe(nlohmann::json{{"imports", imports}}.dump());
}

}  // namespace

std::string base64_encode(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{static_cast<unsigned char>(bytes[i])} << 16) |
                            (std::uint32_t{static_cast<unsigned char>(bytes[i + 1])} << 8) |
                            std::uint32_t{static_cast<unsigned char>(bytes[i + 2])};
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    std::uint32_t v = std::uint32_t{static_cast<unsigned char>(bytes[i])} << 16;
    if (rest == 2) v |= std::uint32_t{static_cast<unsigned char>(bytes[i + 1])} << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string viewer_clip_json(const ViewerClip& clip) { return clip_json(clip).dump(); }

std::string viewer_data_json(const ViewerData& data) {
  nlohmann::json out;
  out["format"] = "motionsim-viewer";
  out["version"] = 1;
  out["a"] = clip_json(data.a);
  out["b"] = clip_json(data.b);
  out["jointLabels"] = data.joint_labels;
  out["initial"] = view_warp_name(data.initial);
  out["utw"] = utw_mode_name(data.utw);
  nlohmann::json metrics = nlohmann::json::array();
  for (const Metric& metric : data.metrics) metrics.push_back(metric.name());
  out["metrics"] = metrics;
  nlohmann::json alignments = nlohmann::json::object();
  for (const ViewerAlignment& alignment : data.alignments) {
    const std::vector<std::int32_t> map(alignment.input_frame_of_target.begin(),
                                        alignment.input_frame_of_target.end());
    nlohmann::json scores = nullptr;
    if (!alignment.scores.empty()) {
      scores = nlohmann::json::array();
      for (double s : alignment.scores)
        scores.push_back(std::isfinite(s) ? nlohmann::json(s) : nlohmann::json(nullptr));
    }
    alignments[std::string(view_warp_name(alignment.warp))] = {
        {"map", b64_i32(map)},
        {"distance", b64_f32(alignment.joint_distance)},
        {"scores", scores},
        {"note", alignment.note}};
  }
  out["alignments"] = alignments;
  std::vector<std::int32_t> path;
  path.reserve(data.dtw_path.size() * 2);
  for (const auto& [i, j] : data.dtw_path) {
    path.push_back(i);
    path.push_back(j);
  }
  out["dtw"] = {{"path", b64_i32(path)}, {"totalCost", data.dtw_total_cost}};
  out["cost"] = {{"rows", data.cost.rows},
                 {"cols", data.cost.cols},
                 {"inputFrames", data.cost.input_frames},
                 {"targetFrames", data.cost.target_frames},
                 {"min", data.cost.min},
                 {"max", data.cost.max},
                 {"cells", base64_encode(cost_bytes(data.cost))}};
  return out.dump();
}

std::string viewer_html(const ViewerData& data, std::string_view title) {
  const std::string page_title =
      title.empty() ? data.a.name + " vs " + data.b.name : std::string(title);
  const std::string_view main = detail::web_asset("main.js");
  if (main.find("</script") != std::string_view::npos)
    throw std::logic_error("main.js contains </script");
  const std::string escaped_title = html_escape(page_title);
  const std::string map = import_map();
  const std::string json = script_safe(viewer_data_json(data));
  std::string html = fill_template(detail::web_asset("viewer.html"),
                                   {{"{{TITLE}}", escaped_title},
                                    {"/*{{STYLE}}*/", detail::web_asset("viewer.css")},
                                    {"{{IMPORT_MAP}}", map},
                                    {"{{DATA}}", json},
                                    {"/*{{MAIN}}*/", main}});
  return html;
}

}  // namespace motionsim

// The viewer page: base64 against RFC 4648's test vectors, the embedded data
// decoding back to the computed values, nothing referenced outside the
// file, and names that cannot break out of the page's markup.

#include "motionsim/view/viewer_page.h"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <regex>

#include "warp/warp_test_motions.h"

namespace motionsim::testing {
namespace {

// A wavy motion with Euler channels (the Euler metrics need them).
Motion wavy(int frames, int joints) {
  Motion motion = make_wavy_motion(frames, joints);
  motion.derive_euler_from_rotations();
  return motion;
}

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64_encode(std::string("\xff\xfe\x00", 3)), "//4A");
}

std::string base64_decode(const std::string& text) {
  static const std::string alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned value = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    value = (value << 6) | static_cast<unsigned>(alphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((value >> bits) & 0xffu);
    }
  }
  return out;
}

std::vector<float> floats_of(const std::string& text) {
  const std::string bytes = base64_decode(text);
  std::vector<float> out(bytes.size() / 4);
  std::memcpy(out.data(), bytes.data(),
              out.size() * 4);  // the test host is little-endian like the page's format
  return out;
}

std::vector<std::int32_t> ints_of(const std::string& text) {
  const std::string bytes = base64_decode(text);
  std::vector<std::int32_t> out(bytes.size() / 4);
  std::memcpy(out.data(), bytes.data(), out.size() * 4);
  return out;
}

ViewerData sample_data(std::string name_a = "a.bvh", std::string name_b = "b.bvh") {
  const Motion a = wavy(12, 3);
  const Motion b = wavy(15, 3);
  return build_viewer_data(a, b, pair_all(a.skeleton()), {}, std::move(name_a), std::move(name_b));
}

TEST(ViewerDataJson, DecodesToTheComputedValues) {
  const ViewerData data = sample_data();
  const nlohmann::json json = nlohmann::json::parse(viewer_data_json(data));
  EXPECT_EQ(json["format"], "motionsim-viewer");
  EXPECT_EQ(json["a"]["frames"], 12);
  EXPECT_EQ(json["b"]["joints"].size(), 3u);
  EXPECT_EQ(floats_of(json["a"]["positions"]), data.a.positions);
  EXPECT_EQ(floats_of(json["b"]["positions"]), data.b.positions);
  // The exact rate and the rounded one shown; no static root in this rig.
  EXPECT_EQ(json["a"]["fps"].get<double>(), data.a.fps);
  EXPECT_EQ(json["a"]["fpsLabel"], frame_rate_label(data.a.fps));
  EXPECT_TRUE(json["a"]["staticRoots"].empty());
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(json["b"]["bounds"]["min"][c].get<float>(), data.b.bounds_min[c]);
    EXPECT_EQ(json["b"]["bounds"]["max"][c].get<float>(), data.b.bounds_max[c]);
  }
  const std::vector<std::int32_t> map = ints_of(json["alignments"]["dtw"]["map"]);
  EXPECT_EQ(std::vector<int>(map.begin(), map.end()),
            data.alignment(ViewWarp::kDtw).input_frame_of_target);
  EXPECT_EQ(floats_of(json["alignments"]["utw"]["distance"]),
            data.alignment(ViewWarp::kUtw).joint_distance);
  EXPECT_TRUE(json["alignments"]["none"]["scores"].is_null());  // unequal lengths
  EXPECT_EQ(json["alignments"]["dtw"]["scores"].size(), 19u);
  const std::vector<std::int32_t> path = ints_of(json["dtw"]["path"]);
  ASSERT_EQ(path.size(), data.dtw_path.size() * 2);
  EXPECT_EQ(path[path.size() - 2], 11);
  EXPECT_EQ(path.back(), 14);
  // Cost cells: 0 at the minimum, 255 at the maximum.
  const std::string cells = base64_decode(json["cost"]["cells"]);
  ASSERT_EQ(cells.size(), static_cast<std::size_t>(12 * 15));
  unsigned char lo = 255, hi = 0;
  for (char c : cells) {
    lo = std::min(lo, static_cast<unsigned char>(c));
    hi = std::max(hi, static_cast<unsigned char>(c));
  }
  EXPECT_EQ(lo, 0);
  EXPECT_EQ(hi, 255);
}

TEST(ViewerHtml, SelfContained) {
  const std::string html = viewer_html(sample_data());
  EXPECT_EQ(html.find("{{"), std::string::npos) << "a placeholder was left in the page";
  // Nothing is loaded from elsewhere: no src/href attributes, no URLs but data: ones.
  EXPECT_FALSE(std::regex_search(html, std::regex(R"((src|href)\s*=)", std::regex::icase)));
  EXPECT_FALSE(std::regex_search(
      html, std::regex(R"(https?://|//[a-z0-9.-]+\.[a-z]{2,}/)", std::regex::icase)));
  EXPECT_EQ(html.find("@import"), std::string::npos);
  // The import map holds every module but main.js, which is inline.
  for (const char* module :
       {"decode.js", "pose.js", "camera.js", "scene.js", "plots.js", "controls.js"}) {
    EXPECT_NE(html.find(std::string("\"motionsim/") + module + "\":\"data:text/javascript;base64,"),
              std::string::npos)
        << module;
  }
  EXPECT_NE(html.find("window.motionsimViewer"), std::string::npos);
}

TEST(ViewerHtml, NamesCannotCloseTheScriptOrInjectMarkup) {
  const std::string html =
      viewer_html(sample_data("</script><b>x</b>.bvh", "{{DATA}} /*{{MAIN}}*/.bvh"));
  // Three script elements (import map, data, main), so three closing tags.
  std::size_t count = 0;
  for (std::size_t at = html.find("</script"); at != std::string::npos;
       at = html.find("</script", at + 1))
    ++count;
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(html.find("<b>x</b>"), std::string::npos);
  EXPECT_NE(html.find("&lt;/script&gt;&lt;b&gt;x&lt;/b&gt;.bvh vs {{DATA}} /*{{MAIN}}*/.bvh"),
            std::string::npos);
  // The data block still parses, with the names intact.
  const std::size_t begin = html.find("<script type=\"application/json\" id=\"motionsim-data\">");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t start = html.find('>', begin) + 1;
  const std::string block = html.substr(start, html.find("</script>", start) - start);
  const nlohmann::json json = nlohmann::json::parse(block);
  EXPECT_EQ(json["a"]["name"], "</script><b>x</b>.bvh");
  EXPECT_EQ(json["b"]["name"], "{{DATA}} /*{{MAIN}}*/.bvh");
}

}  // namespace
}  // namespace motionsim::testing

#include "serve/served_library.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <iostream>
#include <sstream>

#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "serve/http_error.h"

namespace motionsim::cli::serve {
namespace {

std::string folded(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace

ServedLibrary::ServedLibrary(const std::string& path) : search_(path) {
  folded_names_.reserve(size());
  for (const ClipView& clip : search_.clips()) folded_names_.push_back(folded(clip.name));
}

std::size_t ServedLibrary::clip_id(std::string_view text) const {
  std::size_t id = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || id >= size()) {
    throw HttpError(404, "no clip with id '" + std::string(text.substr(0, 40)) +
                             "' (ids are 0 to " + std::to_string(size() == 0 ? 0 : size() - 1) +
                             ")");
  }
  return id;
}

nlohmann::json ServedLibrary::clip_json(std::size_t id, bool details) const {
  // Directory fields only: checked when the index was opened.
  const ClipView clip = index().clip_unverified(id);
  nlohmann::json out;
  out["id"] = id;
  out["name"] = std::string(clip.name);
  out["frames"] = clip.frame_count;
  out["fps"] = clip.fps;
  out["seconds"] = clip.frame_count > 1 ? (clip.frame_count - 1) / clip.fps : 0.0;
  if (details) {
    out["joints"] = std::vector<std::string>(clip.joint_labels.begin(), clip.joint_labels.end());
    out["rig_joints"] =
        std::vector<std::string>(clip.rig_joint_names.begin(), clip.rig_joint_names.end());
    out["euler"] = clip.has_euler();
  }
  return out;
}

std::vector<std::size_t> ServedLibrary::matching(std::string_view q) const {
  std::vector<std::string> terms;
  std::istringstream words{folded(q)};
  for (std::string word; words >> word;) terms.push_back(word);
  std::vector<std::size_t> ids;
  for (std::size_t i = 0; i < folded_names_.size(); ++i) {
    const std::string& name = folded_names_[i];
    if (std::all_of(terms.begin(), terms.end(),
                    [&](const std::string& t) { return name.find(t) != std::string::npos; }))
      ids.push_back(i);
  }
  return ids;
}

Motion ServedLibrary::source_motion(std::size_t id) const {
  const ClipView clip = index().clip_unverified(id);
  try {
    return load_motion(std::string(clip.source_path), LoadOptions{index().metadata().take});
  } catch (const Error& e) {
    // The path is the server's: logged, not sent.
    std::cerr << "motionsim serve: clip " << id << ": " << e.what() << "\n";
    throw HttpError(410, "the source file of clip " + std::to_string(id) + " (" +
                             std::string(clip.name) + ") cannot be read on the server any more");
  }
}

void ServedLibrary::check_query_length(const Motion& query) const {
  if (query.frame_count() > kMaxQueryFrames) {
    throw HttpError(413, "the query has " + std::to_string(query.frame_count()) +
                             " frames; this server searches queries of at most " +
                             std::to_string(kMaxQueryFrames));
  }
}

JointPairing ServedLibrary::pair(const Motion& a, const Motion& b, const std::string& name_a,
                                 const std::string& name_b) const {
  const IndexMetadata& metadata = index().metadata();
  return pair_joints(a.skeleton(), b.skeleton(), metadata.selection(), metadata.joint_map, name_a,
                     name_b);
}

ViewReport ServedLibrary::view(std::size_t clip, const Motion& query, const std::string& query_name,
                               ViewRequest request) const {
  const IndexMetadata& metadata = index().metadata();
  request.joints = metadata.selection();
  const Motion result = source_motion(clip);
  return run_view(result, query, request, std::string(index().clip_unverified(clip).name),
                  query_name, metadata.joint_map);
}

}  // namespace motionsim::cli::serve

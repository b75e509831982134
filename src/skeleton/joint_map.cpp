#include "motionsim/skeleton/joint_map.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <sstream>

#include "motionsim/core/error.h"
#include "skeleton/joint_resolver.h"

namespace motionsim {
namespace {

constexpr std::array<std::string_view, kPaperJointCount> kPaperNames = {
    "root", "lshoulder", "lelbow", "lhip", "lknee", "rshoulder", "relbow", "rhip", "rknee"};

std::string lowercase(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Drops namespace prefixes ("mixamorig:", "Character1:") and SMPL's "m_avg_",
// then lowercases.
std::string normalize(std::string_view name) {
  const std::size_t colon = name.rfind(':');
  if (colon != std::string_view::npos) name.remove_prefix(colon + 1);
  std::string out = lowercase(name);
  if (out.rfind("m_avg_", 0) == 0) out.erase(0, 6);
  return out;
}

std::string trim(std::string_view text) {
  std::size_t begin = 0, end = text.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(text[begin]))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  return std::string(text.substr(begin, end - begin));
}

std::vector<std::string> split_list(std::string_view spec) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = spec.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? spec.size() : comma;
    std::string item = trim(spec.substr(start, end - start));
    if (!item.empty()) out.push_back(std::move(item));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

int root_or_first(const Skeleton& skeleton, const JointMapOverrides& overrides) {
  const int root = resolve_joints(skeleton, overrides).joints[0].index;
  return root >= 0 ? root : 0;
}

}  // namespace

namespace detail {

// Exact name first, then the normalized name.
std::optional<int> find_rig_joint(const Skeleton& skeleton, std::string_view name) {
  if (auto exact = skeleton.find(name)) return exact;
  const std::string wanted = normalize(name);
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (normalize(skeleton.name(j)) == wanted) return j;
  }
  return std::nullopt;
}

std::string list_joint_names(const Skeleton& skeleton) {
  std::string out;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (j > 0) out += ", ";
    out += skeleton.name(j);
  }
  return out;
}

}  // namespace detail

using detail::find_rig_joint;
using detail::list_joint_names;

std::string_view paper_joint_name(PaperJoint joint) { return kPaperNames[static_cast<int>(joint)]; }

std::optional<PaperJoint> parse_paper_joint(std::string_view name) {
  const std::string wanted = lowercase(name);
  for (int i = 0; i < kPaperJointCount; ++i) {
    if (kPaperNames[i] == wanted) return static_cast<PaperJoint>(i);
  }
  return std::nullopt;
}

std::vector<int> JointMap::measured() const {
  return std::vector<int>(index.begin() + 1, index.end());
}

JointMapOverrides parse_joint_map_csv(std::string_view text, const std::string& path) {
  JointMapOverrides out;
  int line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string line = trim(text.substr(start, end - start));
    start = end + 1;
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    const std::size_t comma = line.find(',');
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos) {
      throw_corrupt_input(path, line_number,
                          "expected 'paper_joint,rig_joint', got '" + line + "'");
    }
    const std::string paper = lowercase(trim(line.substr(0, comma)));
    const std::string rig = trim(line.substr(comma + 1));
    if (line_number == 1 && paper == "paper_joint") continue;  // header
    if (!parse_paper_joint(paper)) {
      throw_corrupt_input(
          path, line_number,
          "unknown paper joint '" + paper +
              "' (expected root, lshoulder, lelbow, lhip, lknee, rshoulder, relbow, rhip, rknee)");
    }
    if (rig.empty())
      throw_corrupt_input(path, line_number, "empty rig joint name for '" + paper + "'");
    if (!out.emplace(paper, rig).second) {
      throw_corrupt_input(path, line_number, "paper joint '" + paper + "' is mapped twice");
    }
  }
  return out;
}

JointMapOverrides load_joint_map_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_not_found(path, "cannot open joint map file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.size() > (1u << 20)) throw_resource_limit(path, "joint map file is larger than 1 MiB");
  if (text.find('\0') != std::string::npos)
    throw_corrupt_input(path, 0, "joint map file is not text");
  return parse_joint_map_csv(text, path);
}

JointMap resolve_joint_map(const Skeleton& skeleton, const JointMapOverrides& overrides,
                           const std::string& source) {
  return resolve_joints(skeleton, overrides).map(source);
}

JointSubset select_joints(const Skeleton& skeleton, const JointSelection& selection,
                          const JointMapOverrides& overrides, const std::string& source) {
  JointSubset out;
  const std::string spec = lowercase(trim(selection.spec));
  if (spec.empty()) throw_invalid_argument("empty joint selection");
  if (spec == "paper") {
    const JointMap map = resolve_joint_map(skeleton, overrides, source);
    out.root = map.root();
    for (int i = 1; i < kPaperJointCount; ++i) {
      out.names.emplace_back(kPaperNames[i]);
      out.index.push_back(map.index[i]);
    }
    return out;
  }
  const JointResolution resolution = resolve_joints(skeleton, overrides);
  out.root = std::max(resolution.joints[0].index, 0);
  if (spec == "all") {
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      if (j == out.root) continue;
      out.names.push_back(skeleton.name(j));
      out.index.push_back(j);
    }
    return out;
  }
  for (const std::string& item : split_list(selection.spec)) {
    std::optional<int> joint;
    if (auto paper = parse_paper_joint(item)) {
      const int found = resolution.joints[static_cast<int>(*paper)].index;
      if (found < 0) resolution.map(source);  // throws, saying what is missing and why
      joint = found;
    } else {
      joint = find_rig_joint(skeleton, item);
    }
    if (!joint) {
      throw Error(ErrorKind::kIncompatible,
                  "no joint '" + item + "' on this rig; it has: " + list_joint_names(skeleton),
                  source);
    }
    out.names.push_back(item);
    out.index.push_back(*joint);
  }
  if (out.index.empty()) throw_invalid_argument("empty joint selection '" + selection.spec + "'");
  return out;
}

JointPairing pair_joints(const Skeleton& a, const Skeleton& b, const JointSelection& selection,
                         const JointMapOverrides& overrides, const std::string& source_a,
                         const std::string& source_b) {
  return pair_joints(a, b, selection, overrides, overrides, source_a, source_b);
}

bool selects_every_joint(const JointSelection& selection) {
  return lowercase(trim(selection.spec)) == "all";
}

JointPairing pair_joints(const Skeleton& a, const Skeleton& b, const JointSelection& selection,
                         const JointMapOverrides& overrides_a, const JointMapOverrides& overrides_b,
                         const std::string& source_a, const std::string& source_b) {
  JointPairing out;
  if (selects_every_joint(selection)) {
    // Every non-root joint of `a` that `b` has too, matched by name.
    out.root_a = root_or_first(a, overrides_a);
    out.root_b = root_or_first(b, overrides_b);
    for (int j = 0; j < a.joint_count(); ++j) {
      if (j == out.root_a) continue;
      const std::optional<int> other = find_rig_joint(b, a.name(j));
      if (!other || *other == out.root_b) continue;
      out.names.push_back(a.name(j));
      out.a.push_back(j);
      out.b.push_back(*other);
    }
    if (out.a.empty()) throw_incompatible(source_a + " and " + source_b + " share no joint names");
    return out;
  }
  const JointSubset in_a = select_joints(a, selection, overrides_a, source_a);
  const JointSubset in_b = select_joints(b, selection, overrides_b, source_b);
  out.names = in_a.names;
  out.a = in_a.index;
  out.b = in_b.index;
  out.root_a = in_a.root;
  out.root_b = in_b.root;
  return out;
}

}  // namespace motionsim

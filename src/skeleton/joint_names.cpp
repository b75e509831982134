#include "motionsim/skeleton/joint_names.h"

#include <algorithm>
#include <array>
#include <cctype>

namespace motionsim {
namespace {

bool is_alnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }
bool is_upper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool is_lower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

std::string lowercase(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Splits one alphanumeric run at camelCase and letter/digit boundaries:
// "LeftUpLeg" -> Left Up Leg, "LThigh" -> L Thigh, "Bip01" -> Bip 01.
void split_camel(std::string_view run, std::vector<std::string>& out) {
  std::size_t start = 0;
  for (std::size_t i = 1; i < run.size(); ++i) {
    const char prev = run[i - 1], c = run[i];
    const bool lower_to_upper = is_lower(prev) && is_upper(c);
    const bool acronym_end =
        is_upper(prev) && is_upper(c) && i + 1 < run.size() && is_lower(run[i + 1]);
    const bool digit_edge = is_digit(prev) != is_digit(c);
    if (lower_to_upper || acronym_end || digit_edge) {
      out.push_back(lowercase(run.substr(start, i - start)));
      start = i;
    }
  }
  if (start < run.size()) out.push_back(lowercase(run.substr(start)));
}

// Tokens that name a rig, a layer or a kind of node, never a body part.
constexpr std::array<std::string_view, 17> kFiller = {
    "def", "org", "mch",  "bip",      "joint", "jnt", "jt",     "bone",     "bn",
    "m",   "avg", "skel", "skeleton", "rig",   "drv", "deform", "mixamorig"};

bool is_filler(const std::string& token) {
  if (std::all_of(token.begin(), token.end(), is_digit)) return true;
  if (token.rfind("mixamorig", 0) == 0) return true;
  return std::find(kFiller.begin(), kFiller.end(), token) != kFiller.end();
}

JointSide side_of(const std::string& token) {
  if (token == "l" || token == "left" || token == "lt") return JointSide::kLeft;
  if (token == "r" || token == "right" || token == "rt") return JointSide::kRight;
  return JointSide::kNone;
}

struct Word {
  std::string_view phrase;
  JointPart part;
  int rank;
  std::string_view conventions;
};

constexpr std::string_view kVicon = "Vicon/MotionBuilder/CMU, Mixamo, Rokoko";
constexpr std::string_view kSmpl = "SMPL/SMPL-X";

// Every convention's word for each paper joint. Rank 0: specific; rank 1:
// generic (used when no rank-0 word is on that side); rank 2: `shoulder`,
// the clavicle on most rigs.
constexpr std::array<Word, 26> kWords = {{
    {"hips", JointPart::kRoot, 0,
     "Vicon/MotionBuilder/CMU, Mixamo, Unity Humanoid, Rokoko, Bandai"},
    {"pelvis", JointPart::kRoot, 0, "SMPL/SMPL-X, Unreal, 3ds Max Biped"},
    {"hip", JointPart::kRoot, 1, "generic"},
    {"upperarm", JointPart::kShoulder, 0, "Unity Humanoid, Unreal, 3ds Max Biped, Rigify, Bandai"},
    {"uparm", JointPart::kShoulder, 0, "generic"},
    {"shldr", JointPart::kShoulder, 0, "Daz/Poser"},
    {"humerus", JointPart::kShoulder, 0, "anatomical"},
    {"arm", JointPart::kShoulder, 1, kVicon},
    {"shoulder", JointPart::kShoulder, 2, kSmpl},
    {"forearm", JointPart::kElbow, 0,
     "Vicon/MotionBuilder/CMU, Mixamo, Rokoko, 3ds Max Biped, Rigify"},
    {"lowerarm", JointPart::kElbow, 0, "Unity Humanoid, Unreal, Bandai"},
    {"loarm", JointPart::kElbow, 0, "generic"},
    {"elbow", JointPart::kElbow, 0, kSmpl},
    {"upleg", JointPart::kHip, 0, kVicon},
    {"upperleg", JointPart::kHip, 0, "Unity Humanoid, Bandai"},
    {"thigh", JointPart::kHip, 0, "Unreal, 3ds Max Biped, Rigify, Daz/Poser"},
    {"femur", JointPart::kHip, 0, "anatomical"},
    {"hip", JointPart::kHip, 1, kSmpl},
    {"lowerleg", JointPart::kKnee, 0, "Unity Humanoid, Bandai"},
    {"loleg", JointPart::kKnee, 0, "generic"},
    {"calf", JointPart::kKnee, 0, "Unreal, 3ds Max Biped"},
    {"shin", JointPart::kKnee, 0, "Rigify, Daz/Poser"},
    {"knee", JointPart::kKnee, 0, kSmpl},
    {"tibia", JointPart::kKnee, 0, "anatomical"},
    {"leg", JointPart::kKnee, 1, kVicon},
    {"lowleg", JointPart::kKnee, 0, "generic"},
}};

}  // namespace

std::vector<std::string> tokenize_joint_name(std::string_view name) {
  // A namespace or a DAG path: only the last component names the joint.
  const std::size_t cut = name.find_last_of(":|");
  if (cut != std::string_view::npos) name.remove_prefix(cut + 1);
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < name.size()) {
    if (!is_alnum(name[i])) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < name.size() && is_alnum(name[end])) ++end;
    split_camel(name.substr(i, end - i), out);
    i = end;
  }
  return out;
}

JointNameParse parse_joint_name(std::string_view name) {
  JointNameParse out;
  out.tokens = tokenize_joint_name(name);
  std::vector<std::string> rest;
  int sides = 0;
  for (const std::string& token : out.tokens) {
    std::string word = token;
    JointSide side = side_of(word);
    // An all-caps or all-lowercase "LEFTARM"/"rightupleg": peel the side.
    if (side == JointSide::kNone) {
      for (const auto& [prefix, s] :
           {std::pair<std::string_view, JointSide>{"left", JointSide::kLeft},
            std::pair<std::string_view, JointSide>{"right", JointSide::kRight}}) {
        if (word.size() > prefix.size() && word.rfind(prefix, 0) == 0) {
          side = s;
          word.erase(0, prefix.size());
          rest.push_back(word);
          break;
        }
      }
      if (side != JointSide::kNone) {
        if (sides++ == 0) out.side = side;
        continue;
      }
    } else {
      if (sides++ == 0) out.side = side;
      continue;
    }
    if (!is_filler(word)) rest.push_back(word);
  }
  if (sides > 1) out.side = JointSide::kNone;  // "L_..._R": says nothing
  for (const std::string& word : rest) out.phrase += word;
  return out;
}

std::optional<JointNameMatch> match_joint_name(const JointNameParse& name) {
  for (const Word& word : kWords) {
    if (word.phrase != name.phrase) continue;
    const bool sided = word.part != JointPart::kRoot;
    if (sided != (name.side != JointSide::kNone)) continue;
    return JointNameMatch{word.part, word.rank, word.phrase, word.conventions};
  }
  return std::nullopt;
}

}  // namespace motionsim

#pragma once
// What a joint's name says about the paper's joints, understood rather than
// listed: a name is split into tokens, a side token and a body-part phrase
// are read from them, and the phrase is matched against each naming
// convention's words for the shoulder (glenohumeral), elbow, hip and knee
// and for the pelvis.
//
// Tokens: split at `_`, `.`, `-`, spaces and every other non-alphanumeric
// character, at camelCase and letter/digit boundaries, lowercased; a
// namespace (`mixamorig:`, `Character1:`, a Maya `a|b` path) is dropped, as
// are prefix and filler tokens (`DEF`, `ORG`, `MCH`, `Bip01`, `joint`,
// `jnt`, `bone`, SMPL's `m_avg`) and numbers (Rigify's `.001` segments).
// Side: `L`/`R`, `Left`/`Right`, `l`/`r`, `Lt`/`Rt` anywhere in the name
// (`LeftArm`, `UpperArm_L`, `DEF-thigh.L`, `Bip01 L Thigh`, `thigh_l`,
// `lShldr`). The part phrase is what is left, joined (`upperarm`, `forearm`,
// `upleg`).
//
// Traps the words handle: `shoulder` is the last choice for the shoulder
// (Vicon, Mixamo, Unity, Rigify and Bandai `Shoulder` is the clavicle, next
// to an `Arm`/`UpperArm`; only SMPL's `L_Shoulder`, with `L_Collar` as its
// clavicle, has nothing better), a sided `hip` is the last choice for the
// hip (CMU's `LHipJoint` is a pelvis bone above `LeftUpLeg`), and a
// sideless `Hips`/`Pelvis` is the root, never a ground node such as
// Bandai's static `joint_Root`.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motionsim {

enum class JointSide { kNone, kLeft, kRight };

// The limb joints and root a name can denote (side apart).
enum class JointPart { kRoot, kShoulder, kElbow, kHip, kKnee };

struct JointNameParse {
  std::vector<std::string> tokens;  // every token, lowercased, filler included
  JointSide side = JointSide::kNone;
  std::string phrase;  // the tokens left after side, filler and numbers, joined
};

std::vector<std::string> tokenize_joint_name(std::string_view name);
JointNameParse parse_joint_name(std::string_view name);

// A part a parsed name denotes, how strongly (rank 0 is a specific word such
// as `upperarm`, higher ranks are generic words used only when nothing more
// specific is on that side), and the conventions that use the word.
struct JointNameMatch {
  JointPart part = JointPart::kRoot;
  int rank = 0;
  std::string_view word;         // the matched phrase, e.g. "upperarm"
  std::string_view conventions;  // e.g. "Unity Humanoid, Unreal, 3ds Max Biped, Rigify, Bandai"
};

// Limb parts need a side and the root needs none; std::nullopt otherwise.
std::optional<JointNameMatch> match_joint_name(const JointNameParse& name);

}  // namespace motionsim

#include "rig_fixtures.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "motionsim/io/bvh.h"
#include "motionsim/synth/synthetic_dataset.h"

namespace motionsim::testing {
namespace {

std::string substitute(const std::string& pattern, const std::string& side) {
  std::string out;
  for (char c : pattern) {
    if (c == '%')
      out += side;
    else
      out += c;
  }
  return out;
}

}  // namespace

const std::vector<Convention>& conventions() {
  // ground, hips, spine, chest, neck, head, clavicle, upper arm, forearm,
  // hand, thigh, calf, foot, toe
  static const std::vector<Convention> kAll = {
      {"Vicon/MotionBuilder",
       "Left",
       "Right",
       {"Reference", "Hips", "Spine", "Spine1", "Neck", "Head", "%Shoulder", "%Arm", "%ForeArm",
        "%Hand", "%UpLeg", "%Leg", "%Foot", "%ToeBase"}},
      {"MotionBuilder HumanIK namespace",
       "Left",
       "Right",
       {"Character1:Reference", "Character1:Hips", "Character1:Spine", "Character1:Spine1",
        "Character1:Neck", "Character1:Head", "Character1:%Shoulder", "Character1:%Arm",
        "Character1:%ForeArm", "Character1:%Hand", "Character1:%UpLeg", "Character1:%Leg",
        "Character1:%Foot", "Character1:%ToeBase"}},
      {"CMU",
       "Left",
       "Right",
       {"Root", "Hips", "LowerBack", "Spine1", "Neck1", "Head", "%Shoulder", "%Arm", "%ForeArm",
        "%Hand", "%UpLeg", "%Leg", "%Foot", "%ToeBase"}},
      {"Mixamo",
       "Left",
       "Right",
       {"mixamorig:Root", "mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine2", "mixamorig:Neck",
        "mixamorig:Head", "mixamorig:%Shoulder", "mixamorig:%Arm", "mixamorig:%ForeArm",
        "mixamorig:%Hand", "mixamorig:%UpLeg", "mixamorig:%Leg", "mixamorig:%Foot",
        "mixamorig:%ToeBase"}},
      {"SMPL",
       "L",
       "R",
       {"root", "Pelvis", "Spine1", "Spine3", "Neck", "Head", "%_Collar", "%_Shoulder", "%_Elbow",
        "%_Wrist", "%_Hip", "%_Knee", "%_Ankle", "%_Foot"}},
      {"SMPL m_avg",
       "L",
       "R",
       {"m_avg_root", "m_avg_Pelvis", "m_avg_Spine1", "m_avg_Spine3", "m_avg_Neck", "m_avg_Head",
        "m_avg_%_Collar", "m_avg_%_Shoulder", "m_avg_%_Elbow", "m_avg_%_Wrist", "m_avg_%_Hip",
        "m_avg_%_Knee", "m_avg_%_Ankle", "m_avg_%_Foot"}},
      {"SMPL-X",
       "left",
       "right",
       {"root", "pelvis", "spine1", "spine3", "neck", "head", "%_collar", "%_shoulder", "%_elbow",
        "%_wrist", "%_hip", "%_knee", "%_ankle", "%_foot"}},
      {"UE4 mannequin",
       "l",
       "r",
       {"root", "pelvis", "spine_01", "spine_03", "neck_01", "head", "clavicle_%", "upperarm_%",
        "lowerarm_%", "hand_%", "thigh_%", "calf_%", "foot_%", "ball_%"}},
      {"UE5 mannequin",
       "l",
       "r",
       {"root", "pelvis", "spine_01", "spine_05", "neck_02", "head", "clavicle_%", "upperarm_%",
        "lowerarm_%", "hand_%", "thigh_%", "calf_%", "foot_%", "ball_%"}},
      {"Unity Humanoid",
       "Left",
       "Right",
       {"Root", "Hips", "Spine", "Chest", "Neck", "Head", "%Shoulder", "%UpperArm", "%LowerArm",
        "%Hand", "%UpperLeg", "%LowerLeg", "%Foot", "%Toes"}},
      {"Rigify DEF",
       "L",
       "R",
       {"root", "DEF-spine", "DEF-spine.001", "DEF-spine.003", "DEF-spine.004", "DEF-spine.006",
        "DEF-shoulder.%", "DEF-upper_arm.%", "DEF-forearm.%", "DEF-hand.%", "DEF-thigh.%",
        "DEF-shin.%", "DEF-foot.%", "DEF-toe.%"}},
      {"Rigify ORG",
       "L",
       "R",
       {"root", "ORG-spine", "ORG-spine.001", "ORG-spine.003", "ORG-spine.004", "ORG-spine.006",
        "ORG-shoulder.%", "ORG-upper_arm.%", "ORG-forearm.%", "ORG-hand.%", "ORG-thigh.%",
        "ORG-shin.%", "ORG-foot.%", "ORG-toe.%"}},
      {"3ds Max Biped",
       "L",
       "R",
       {"Bip01", "Bip01 Pelvis", "Bip01 Spine", "Bip01 Spine1", "Bip01 Neck", "Bip01 Head",
        "Bip01 % Clavicle", "Bip01 % UpperArm", "Bip01 % Forearm", "Bip01 % Hand", "Bip01 % Thigh",
        "Bip01 % Calf", "Bip01 % Foot", "Bip01 % Toe0"}},
      {"3ds Max Biped underscores",
       "L",
       "R",
       {"Bip001", "Bip001_Pelvis", "Bip001_Spine", "Bip001_Spine1", "Bip001_Neck", "Bip001_Head",
        "Bip001_%_Clavicle", "Bip001_%_UpperArm", "Bip001_%_Forearm", "Bip001_%_Hand",
        "Bip001_%_Thigh", "Bip001_%_Calf", "Bip001_%_Foot", "Bip001_%_Toe0"}},
      {"Rokoko",
       "Left",
       "Right",
       {"Reference", "Hips", "Spine1", "Spine4", "Neck", "Head", "%Shoulder", "%Arm", "%ForeArm",
        "%Hand", "%Thigh", "%Shin", "%Foot", "%Toe"}},
      {"Bandai",
       "L",
       "R",
       {"joint_Root", "Hips", "Spine", "Chest", "Neck", "Head", "Shoulder_%", "UpperArm_%",
        "LowerArm_%", "Hand_%", "UpperLeg_%", "LowerLeg_%", "Foot_%", "Toes_%"}},
      {"Daz/Poser",
       "l",
       "r",
       {"Figure", "hip", "abdomen", "chest", "neck", "head", "%Collar", "%Shldr", "%ForeArm",
        "%Hand", "%Thigh", "%Shin", "%Foot", "%Toe"}},
  };
  return kAll;
}

namespace {

const Convention& convention_named(const std::string& name) {
  for (const Convention& c : conventions()) {
    if (c.name == name) return c;
  }
  throw std::logic_error("no convention " + name);
}

// The roles of a rig named by `convention`: each pattern's name(s) with the
// role of its position.
RoleTable roles_of(const Convention& convention) {
  RoleTable out;
  for (int r = 0; r < static_cast<int>(Role::kCount); ++r) {
    const std::string& pattern = convention.patterns[r];
    if (pattern.find('%') == std::string::npos) {
      out[pattern] = {static_cast<Role>(r), 0};
    } else {
      out[substitute(pattern, convention.left)] = {static_cast<Role>(r), 1};
      out[substitute(pattern, convention.right)] = {static_cast<Role>(r), 2};
    }
  }
  return out;
}

}  // namespace

// The synthetic human and the BCU takes (the README's table of the paper
// joints) use the Vicon names; the Bandai rig is in
// ../shared/data/bandai-namco/README.md.
const RoleTable& synthetic_human_roles() {
  static const RoleTable kTable = roles_of(convention_named("Vicon/MotionBuilder"));
  return kTable;
}

const RoleTable& bandai_roles() {
  static const RoleTable kTable = roles_of(convention_named("Bandai"));
  return kTable;
}

const RoleTable& bcu_roles() { return synthetic_human_roles(); }

std::array<int, kPaperJointCount> expected_joints(const Skeleton& base, const RoleTable& roles) {
  std::array<int, kPaperJointCount> out;
  out.fill(-1);
  for (int j = 0; j < base.joint_count(); ++j) {
    const auto it = roles.find(base.name(j));
    if (it == roles.end()) continue;
    const SidedRole r = it->second;
    const int side_offset = r.side == 2 ? 4 : 0;
    switch (r.role) {
      case Role::kHips:
        out[0] = j;
        break;
      case Role::kUpperArm:
        out[1 + side_offset] = j;
        break;
      case Role::kForeArm:
        out[2 + side_offset] = j;
        break;
      case Role::kThigh:
        out[3 + side_offset] = j;
        break;
      case Role::kCalf:
        out[4 + side_offset] = j;
        break;
      default:
        break;
    }
  }
  return out;
}

Motion renamed_motion(const Motion& base, const std::vector<std::string>& names, int max_frames) {
  std::vector<JointDesc> descs = base.skeleton().descs();
  for (std::size_t j = 0; j < descs.size(); ++j) descs[j].name = names[j];
  const int frames = std::min(base.frame_count(), max_frames);
  Motion out(std::make_shared<const Skeleton>(std::move(descs)), base.fps(), frames,
             base.has_euler());
  for (int k = 0; k < frames; ++k) {
    const int f =
        frames == 1
            ? 0
            : static_cast<int>(static_cast<long long>(k) * (base.frame_count() - 1) / (frames - 1));
    for (int j = 0; j < base.joint_count(); ++j) {
      out.rotation(k, j) = base.rotation(f, j);
      out.translation(k, j) = base.translation(f, j);
      if (base.has_euler()) out.euler(k, j) = base.euler(f, j);
    }
  }
  return out;
}

Motion renamed_motion(const Motion& base, const RoleTable& roles, const Convention& convention,
                      int max_frames) {
  std::vector<std::string> names;
  for (int j = 0; j < base.joint_count(); ++j) {
    const auto it = roles.find(base.skeleton().name(j));
    if (it == roles.end()) {
      names.push_back("x_" + std::to_string(j));
      continue;
    }
    const SidedRole r = it->second;
    names.push_back(
        substitute(convention.patterns[static_cast<int>(r.role)], r.side == 1   ? convention.left
                                                                  : r.side == 2 ? convention.right
                                                                                : std::string()));
  }
  return renamed_motion(base, names, max_frames);
}

std::vector<std::string> numbered_names(int count) {
  std::vector<std::string> out;
  for (int j = 0; j < count; ++j) {
    out.push_back((j < 10 ? "joint_0" : "joint_") + std::to_string(j));
  }
  return out;
}

Motion synthetic_human_motion() {
  SynthOptions options;
  options.frames = 64;
  return generate_synthetic_take(options, 0, 1).motion.clone();
}

Motion through_bvh(const Motion& motion, const std::string& name) {
  std::ostringstream text;
  write_bvh(motion, text);
  return parse_bvh(text.str(), name);
}

}  // namespace motionsim::testing

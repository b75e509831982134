// `motionsim info FILE [--json]`: what a motion file holds and how the
// paper's joints map onto its rig.

#include <iostream>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/io/load.h"

namespace motionsim::cli {
namespace {

struct InfoOptions {
  std::string take;
  std::string file;
  std::string joint_map_path;
  bool json = false;
};

void run_info(const InfoOptions& options) {
  const MotionFormat format = motion_format_of(options.file);
  const Motion motion = load_motion(options.file, LoadOptions{options.take});
  const Skeleton& skeleton = motion.skeleton();
  const std::vector<TakeInfo> takes = list_takes(options.file);
  const JointMapOverrides overrides = options.joint_map_path.empty()
                                          ? JointMapOverrides{}
                                          : load_joint_map_csv(options.joint_map_path);

  // Which joint each rule found, and why the rig cannot be read when it cannot.
  const JointResolution resolution = resolve_joints(skeleton, overrides);
  nlohmann::json mapped = nlohmann::json::object();
  nlohmann::json resolved = nlohmann::json::object();
  for (int i = 0; i < kPaperJointCount; ++i) {
    const std::string paper(paper_joint_name(static_cast<PaperJoint>(i)));
    const ResolvedJoint& joint = resolution.joints[i];
    if (joint.index >= 0 && resolution.complete()) mapped[paper] = skeleton.name(joint.index);
    resolved[paper] = {{"joint", joint.index >= 0 ? nlohmann::json(skeleton.name(joint.index))
                                                  : nlohmann::json(nullptr)},
                       {"rule", std::string(joint_rule_name(joint.rule))},
                       {"detail", joint.detail}};
  }
  const std::string& mapping_problem = resolution.problem;
  if (options.json) {
    nlohmann::json out;
    out["file"] = options.file;
    out["format"] = std::string(motion_format_name(format));
    out["fps"] = motion.fps();
    out["frames"] = motion.frame_count();
    out["duration_s"] = motion.duration_s();
    out["has_euler"] = motion.has_euler();
    nlohmann::json take_list = nlohmann::json::array();
    for (const TakeInfo& take : takes) {
      take_list.push_back({{"name", take.name},
                           {"start_s", take.start_s},
                           {"stop_s", take.stop_s},
                           {"frames", take.frames}});
    }
    out["takes"] = take_list;
    nlohmann::json joints = nlohmann::json::array();
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      const int parent = skeleton.parent(j);
      joints.push_back(
          {{"name", skeleton.name(j)},
           {"parent", parent < 0 ? nlohmann::json(nullptr) : nlohmann::json(skeleton.name(parent))},
           {"euler_order", std::string(euler_order_name(skeleton.euler_orders()[j]))}});
    }
    out["joints"] = joints;
    out["mapped"] = mapped;
    out["resolution"] = resolved;
    out["resolution_warnings"] = resolution.warnings;
    if (!mapping_problem.empty()) out["mapping_error"] = mapping_problem;
    print_json(out);
    return;
  }

  std::cout << options.file << "\n"
            << "  format    " << motion_format_name(format) << "\n"
            << "  fps       " << format_number(motion.fps()) << "\n"
            << "  frames    " << motion.frame_count() << "\n"
            << "  duration  " << format_number(motion.duration_s()) << " s\n"
            << "  joints    " << skeleton.joint_count() << "\n";
  if (!takes.empty()) {
    std::cout << "  takes     " << takes.size() << "\n";
    for (const TakeInfo& take : takes) {
      std::cout << "    " << (take.name.empty() ? "(unnamed)" : take.name) << "  "
                << format_number(take.start_s) << " .. " << format_number(take.stop_s) << " s, "
                << take.frames << " frames\n";
    }
  }
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    int depth = 0;
    for (int p = skeleton.parent(j); p >= 0; p = skeleton.parent(p)) ++depth;
    std::cout << "    " << std::string(static_cast<std::size_t>(depth) * 2, ' ') << skeleton.name(j)
              << "  (" << euler_order_name(skeleton.euler_orders()[j]) << ")\n";
  }
  if (mapping_problem.empty()) {
    std::cout << "  paper joints\n";
    for (int i = 0; i < kPaperJointCount; ++i) {
      const std::string paper(paper_joint_name(static_cast<PaperJoint>(i)));
      const ResolvedJoint& joint = resolution.joints[i];
      const std::string& rig = skeleton.name(joint.index);
      std::cout << "    " << paper << std::string(11 - paper.size(), ' ') << rig
                << std::string(rig.size() < 16 ? 16 - rig.size() : 1, ' ')
                << joint_rule_name(joint.rule)
                << (joint.detail.empty() ? std::string() : " (" + joint.detail + ")") << "\n";
    }
  } else {
    std::cout << "  paper joints: not all found: " << mapping_problem << "\n";
  }
  if (!resolution.warnings.empty()) {
    // Grouped: the count and the first three (all of them in --json).
    std::cerr << "motionsim: warning: " << options.file << ": names and topology disagree on "
              << resolution.warnings.size() << " paper joint(s): ";
    for (std::size_t w = 0; w < resolution.warnings.size() && w < 3; ++w)
      std::cerr << (w ? "; " : "") << resolution.warnings[w];
    std::cerr << (resolution.warnings.size() > 3 ? "; ..." : "") << "\n";
  }
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* command = app.add_subcommand(
      "info", "Show format, frame rate, frames, joints and the paper-joint mapping");
  command->add_option("file", options->file, "BVH or FBX motion file")->required();
  command->add_option("--joint-map", options->joint_map_path, "CSV of paper_joint,rig_joint lines");
  add_take_option(*command, options->take);
  command->add_flag("--json", options->json, "Print JSON");
  command->callback([options] { run_info(*options); });
}

}  // namespace motionsim::cli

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

  nlohmann::json mapped = nlohmann::json::object();
  std::string mapping_problem;
  try {
    const JointMap map = resolve_joint_map(skeleton, overrides, options.file);
    for (int i = 0; i < kPaperJointCount; ++i) {
      mapped[std::string(paper_joint_name(static_cast<PaperJoint>(i)))] =
          skeleton.name(map.index[i]);
    }
  } catch (const Error& e) {
    if (e.code() != ErrorCode::kIncompatible) throw;
    mapping_problem = e.message();
  }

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
    for (const auto& [paper, rig] : mapped.items()) {
      std::cout << "    " << paper << std::string(11 - paper.size(), ' ') << rig.get<std::string>()
                << "\n";
    }
  } else {
    std::cout << "  paper joints: not all found: " << mapping_problem << "\n";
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

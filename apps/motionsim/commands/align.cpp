// `motionsim align INPUT TARGET -o OUT.bvh [--path PATH.csv] [--band F]
// [--cost angular|position] [--joints ...] [--joint-map FILE] [--json]`:
// dynamic time warping of INPUT onto TARGET (eqs. 6 and 7 of the paper),
// writing the aligned clip as BVH and, optionally, the path as CSV.

#include <cmath>
#include <iostream>
#include <optional>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/io/load.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim::cli {
namespace {

struct AlignOptions {
  std::string take;
  std::string input;
  std::string target;
  std::string output;
  std::string path;
  std::optional<double> band;
  std::string cost = "angular";
  JointOptions joints;
  bool json = false;
};

void run_align(const AlignOptions& options) {
  const std::optional<DtwCost> cost = parse_dtw_cost(options.cost);
  if (!cost) throw_usage("unknown --cost '" + options.cost + "' (expected angular or position)");
  if (options.band && !(*options.band > 0.0 && std::isfinite(*options.band))) {
    throw_usage("--band must be a positive fraction of the longer clip, got " +
                std::to_string(*options.band));
  }
  std::vector<std::string> inputs = {options.input, options.target};
  if (!options.joints.joint_map_path.empty()) inputs.push_back(options.joints.joint_map_path);
  refuse_overwriting_inputs(options.output, inputs);
  if (!options.path.empty()) {
    refuse_overwriting_inputs(options.path, inputs);
    refuse_overwriting_inputs(options.path, {options.output});
  }

  const Motion input = load_motion(options.input, LoadOptions{options.take});
  const Motion target = load_motion(options.target, LoadOptions{options.take});
  const JointPairing joints =
      pair_joints(input.skeleton(), target.skeleton(), options.joints.selection(),
                  options.joints.overrides(), options.input, options.target);
  DtwOptions dtw;
  dtw.cost = *cost;
  dtw.band = options.band;
  const DtwResult warp = dynamic_time_warp(input, target, joints, dtw);
  const Motion aligned = apply_time_warp(input, warp, target.fps());

  // Eq. 1 per joint and frame, against the target: after stretching the
  // input uniformly (what compare does without DTW) and after alignment.
  // Both are linear in the frame count.
  const double before =
      mean_lockstep_cost(resample_uniform(input, target.frame_count()), target, joints);
  const double after = mean_lockstep_cost(aligned, target, joints);

  write_bvh_file(aligned, options.output);
  if (!options.path.empty()) {
    write_file_atomic(options.path, [&warp](std::ostream& out) { write_warp_path_csv(warp, out); });
  }

  if (options.json) {
    nlohmann::json out;
    out["input"] = options.input;
    out["target"] = options.target;
    out["frames"] = target.frame_count();
    out["input_frames"] = input.frame_count();
    out["cost"] = warp.total_cost;
    out["path_length"] = warp.path.size();
    out["band"] = options.band ? nlohmann::json(*options.band) : nlohmann::json(nullptr);
    out["band_half_width"] =
        warp.band_half_width >= 0 ? nlohmann::json(warp.band_half_width) : nlohmann::json(nullptr);
    out["cost_kind"] = dtw_cost_name(*cost);
    out["joints"] = joints.names;
    out["mean_angular_before"] = before;
    out["mean_angular_after"] = after;
    out["output"] = options.output;
    out["path"] = options.path.empty() ? nlohmann::json(nullptr) : nlohmann::json(options.path);
    print_json(out);
    return;
  }
  std::cout << "aligned " << options.input << " (" << input.frame_count() << " frames) onto "
            << options.target << " (" << target.frame_count() << " frames)\n"
            << "  cost:        " << dtw_cost_name(*cost) << " over " << joints.size() << " joints"
            << (options.band ? ", band " + format_number(*options.band) + " (" +
                                   std::to_string(warp.band_half_width) + " frames)"
                             : std::string(", no band"))
            << "\n"
            << "  path length: " << warp.path.size() << " cells\n"
            << "  total cost:  " << format_number(warp.total_cost) << "\n"
            << "  mean angular distance per joint and frame: " << format_number(before)
            << " stretched uniformly, " << format_number(after) << " aligned\n"
            << "  wrote " << options.output << " (" << aligned.frame_count() << " frames at "
            << format_number(aligned.fps()) << " fps)\n";
  if (!options.path.empty())
    std::cout << "  wrote " << options.path << " (target_frame,input_frame)\n";
}

}  // namespace

void add_align_command(CLI::App& app) {
  auto options = std::make_shared<AlignOptions>();
  CLI::App* command = app.add_subcommand(
      "align", "Align INPUT to TARGET in time by dynamic time warping; write the result as BVH");
  command->add_option("input", options->input, "Motion to warp (BVH or FBX)")->required();
  command->add_option("target", options->target, "Motion whose timing to follow (BVH or FBX)")
      ->required();
  command->add_option("-o,--output", options->output, "Aligned clip (BVH, target's frame count)")
      ->required();
  command->add_option("--path", options->path,
                      "Also write the warping path as CSV: target_frame,input_frame");
  command->add_option(
      "--band", options->band,
      "Sakoe-Chiba band half-width as a fraction of the longer clip (default: none)");
  command
      ->add_option("--cost", options->cost,
                   "Frame cost: angular (eq. 1) or position (root-relative)")
      ->capture_default_str();
  add_joint_options(*command, options->joints);
  add_take_option(*command, options->take);
  command->add_flag("--json", options->json, "Print the result as JSON");
  command->callback([options] { run_align(*options); });
}

}  // namespace motionsim::cli

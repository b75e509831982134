// `motionsim align INPUT TARGET -o OUT.bvh [--path PATH.csv] [--band F]
// [--cost angular|position] [--joints ...] [--joint-map FILE] [--json]`:
// dynamic time warping of INPUT onto TARGET (eqs. 6 and 7 of the paper),
// writing the aligned clip as BVH and, optionally, the path as CSV.

#include <iostream>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/io/load.h"
#include "motionsim/jobs/align_job.h"

namespace motionsim::cli {
namespace {

struct AlignOptions {
  std::string take;
  std::string input;
  std::string target;
  std::string output;
  std::string path;
  AlignRequest request;
  JointOptions joints;
  bool json = false;
};

void run_align_command(AlignOptions& options) {
  AlignRequest& request = options.request;
  request.joints = options.joints.selection();
  refuse_problems("align", request.validate());
  std::vector<std::string> inputs = {options.input, options.target};
  if (!options.joints.joint_map_path.empty()) inputs.push_back(options.joints.joint_map_path);
  refuse_overwriting_inputs(options.output, inputs);
  if (!options.path.empty()) {
    refuse_overwriting_inputs(options.path, inputs);
    refuse_overwriting_inputs(options.path, {options.output});
  }

  const Motion input = load_motion(options.input, LoadOptions{options.take});
  const Motion target = load_motion(options.target, LoadOptions{options.take});
  const JointMapOverrides joint_map = options.joints.overrides();
  const AlignResult result =
      run_align(input, target, request, options.input, options.target, joint_map, joint_map);
  write_bvh_file(result.aligned, options.output);
  if (!options.path.empty()) {
    write_file_atomic(options.path,
                      [&result](std::ostream& out) { write_warp_path_csv(result.warp, out); });
  }
  const AlignReport report = align_report(input, target, request, result, options.input,
                                          options.target, options.output, options.path);
  std::cout << (options.json ? align_report_json(report) + "\n" : align_report_text(report));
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
      "--band", options->request.band,
      "Sakoe-Chiba band half-width as a fraction of the longer clip (default: none)");
  command
      ->add_option("--cost", options->request.cost,
                   "Frame cost: angular (eq. 1) or position (root-relative)")
      ->capture_default_str();
  add_joint_options(*command, options->joints);
  add_take_option(*command, options->take);
  command->add_flag("--json", options->json, "Print the result as JSON");
  command->callback([options] { run_align_command(*options); });
}

}  // namespace motionsim::cli

// `motionsim view A B -o VIEW.html [--warp dtw|utw|none] [--utw slerp|euler]
// [--band F] [--joints ...] [--joint-map FILE] [--json]`: one self-contained
// HTML page showing the two clips in 3-D, driven by the alignment, with the
// per-joint distance curves, the DTW cost matrix and the metrics' scores.

#include <iostream>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/jobs/view_job.h"

namespace motionsim::cli {
namespace {

struct ViewOptions {
  std::string path_a, path_b;
  std::string output;
  ViewRequest request;
  JointOptions joints;
  bool json = false;
  std::string take;
};

void run_view_command(ViewOptions& options) {
  ViewRequest& request = options.request;
  request.joints = options.joints.selection();
  refuse_problems("view", request.validate());
  std::vector<std::string> inputs = {options.path_a, options.path_b};
  if (!options.joints.joint_map_path.empty()) inputs.push_back(options.joints.joint_map_path);
  refuse_overwriting_inputs(options.output, inputs);

  const Motion a = load_motion(options.path_a, LoadOptions{options.take});
  const Motion b = load_motion(options.path_b, LoadOptions{options.take});
  const ViewReport report =
      run_view(a, b, request, options.path_a, options.path_b, options.joints.overrides());
  write_file_atomic(options.output, report.html);
  std::cout << (options.json ? view_report_json(report, options.output) + "\n"
                             : view_report_text(report, options.output));
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* command = app.add_subcommand("view",
                                         "Write one self-contained HTML page showing A and B in "
                                         "3-D, aligned, with distances and scores");
  command->add_option("A", options->path_a, "Input clip (BVH or FBX), shown aligned onto B")
      ->required();
  command->add_option("B", options->path_b, "Target clip (BVH or FBX): the page's timeline")
      ->required();
  command->add_option("-o,--output", options->output, "The HTML page to write")->required();
  command
      ->add_option(
          "--warp", options->request.warp,
          "Alignment shown first (the page switches between all three): dtw (the DTW path), utw "
          "(uniform stretch) or none (lock-step)")
      ->check(CLI::IsMember({"dtw", "utw", "none"}))
      ->capture_default_str();
  command
      ->add_option("--utw", options->request.utw,
                   "Resampling behind the UTW scores: slerp or euler")
      ->check(CLI::IsMember({"slerp", "euler"}))
      ->capture_default_str();
  command->add_option(
      "--band", options->request.band,
      "Sakoe-Chiba band of the DTW path, as a fraction of the longer clip (default: none)");
  command
      ->add_option("--cost", options->request.cost,
                   "Frame cost of the DTW path: angular (eq. 1) or position (root-relative)")
      ->capture_default_str();
  add_joint_options(*command, options->joints);
  command->add_flag("--json", options->json,
                    "Print a JSON summary (page size, frames, scores shown first)");
  add_take_option(*command, options->take);
  command->callback([options] { run_view_command(*options); });
}

}  // namespace motionsim::cli

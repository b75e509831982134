// motionsim compare A B: score one pair of clips with any of the 19 metrics.
//
// The clips are brought to a common length first (compare_motions in
// metrics/compare.h): by default A is resampled to B's frame count (uniform
// time warping); --warp dtw aligns A to B by dynamic time warping; --warp
// none refuses clips of different lengths. Without --metric, all 19 metrics
// are reported.

#include <iostream>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/jobs/compare_job.h"

namespace motionsim::cli {
namespace {

struct CompareFlags {
  std::string take;
  std::string path_a, path_b;
  bool all = false;
  CompareRequest request;
  JointOptions joints;
  bool json = false;
};

void run_compare_command(CompareFlags& options) {
  // Flags are checked before any file is read.
  CompareRequest& request = options.request;
  if (options.all) request.metrics.clear();
  request.joints = options.joints.selection();
  // The metric names are the message's own (as Python words it).
  refuse_problems("compare", request.validate());
  const JointMapOverrides joint_map = options.joints.overrides();
  const Motion a = load_motion(options.path_a, LoadOptions{options.take});
  const Motion b = load_motion(options.path_b, LoadOptions{options.take});
  const CompareReport report =
      run_compare(a, b, request, options.path_a, options.path_b, joint_map, joint_map);
  std::cout << (options.json ? compare_report_json(report) + "\n" : compare_report_text(report));
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto options = std::make_shared<CompareFlags>();
  CLI::App* command = app.add_subcommand("compare",
                                         "Score the similarity of two clips with the paper's "
                                         "metrics (all 19 unless --metric is given)");
  command->add_option("A", options->path_a, "Input clip (BVH or FBX); warped onto B")->required();
  command->add_option("B", options->path_b, "Target clip (BVH or FBX)")->required();
  command->add_option(
      "--metric", options->request.metrics,
      "Metric to report (repeatable): pearson-euler ... kendall-logmap, angular, position, "
      "velocity, pointcloud. Default: all 19");
  command->add_flag("--all", options->all, "Report all 19 metrics");
  command
      ->add_option("--warp", options->request.warp,
                   "How to bring A to B's length: utw, none or dtw")
      ->check(CLI::IsMember({"utw", "none", "dtw"}))
      ->capture_default_str();
  command->add_option("--utw", options->request.utw, "Uniform time warping mode: slerp or euler")
      ->check(CLI::IsMember({"slerp", "euler"}))
      ->capture_default_str();
  add_joint_options(*command, options->joints);
  add_take_option(*command, options->take);
  command->add_flag("--json", options->json, "Print JSON (full precision) instead of a table");
  command->callback([options] { run_compare_command(*options); });
}

}  // namespace motionsim::cli

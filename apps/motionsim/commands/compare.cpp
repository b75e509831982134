// motionsim compare A B: score one pair of clips with any of the 19 metrics.
//
// The clips are brought to a common length first (compare_motions in
// metrics/compare.h): by default A is resampled to B's frame count (uniform
// time warping); --warp dtw aligns A to B by dynamic time warping; --warp
// none refuses clips of different lengths. Without --metric, all 19 metrics
// are reported.

#include "motionsim/metrics/compare.h"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim::cli {
namespace {

struct CompareFlags {
  std::string take;
  std::string path_a, path_b;
  std::vector<std::string> metric_names;
  bool all = false;
  std::string warp = "utw";
  std::string utw = "slerp";
  JointOptions joints;
  bool json = false;
};

std::string pad(const std::string& text, std::size_t width) {
  return text.size() >= width ? text : text + std::string(width - text.size(), ' ');
}

void print_table(const CompareFlags& options, int frames, const JointPairing& joints,
                 const std::vector<Metric>& metrics, const std::vector<MetricScore>& scores) {
  std::cout << "A: " << options.path_a << "\nB: " << options.path_b << "\n";
  std::cout << "frames: " << frames << "  warp: " << options.warp;
  if (options.warp == "utw") std::cout << " (" << options.utw << ")";
  std::cout << "  joints: " << joints.size() << "\n";
  std::cout << "correlations: 1 = identical (higher is more similar); distances: 0 = identical\n\n";

  // Per-joint columns only while the table stays readable; --json has all.
  constexpr int kMaxJointColumns = 10;
  const bool joint_columns = joints.size() <= kMaxJointColumns;
  std::size_t metric_width = 6;
  for (const Metric& metric : metrics) metric_width = std::max(metric_width, metric.name().size());
  std::vector<std::size_t> widths;
  std::ostringstream header;
  header << pad("metric", metric_width + 2) << pad("score", 12);
  if (joint_columns) {
    for (const std::string& name : joints.names) {
      widths.push_back(std::max<std::size_t>(name.size(), 10) + 2);
      header << pad(name, widths.back());
    }
  }
  std::cout << header.str() << "\n";
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    std::ostringstream row;
    row << pad(metrics[i].name(), metric_width + 2) << pad(format_number(scores[i].score), 12);
    if (joint_columns) {
      for (std::size_t j = 0; j < scores[i].per_joint.size(); ++j) {
        row << pad(format_number(scores[i].per_joint[j]), widths[j]);
      }
    }
    std::cout << row.str() << "\n";
  }
  if (!joint_columns)
    std::cout << "\n(" << joints.size() << " joints: per-joint values with --json)\n";
}

void print_json_scores(const CompareFlags& options, int frames, const JointPairing& joints,
                       const std::vector<Metric>& metrics, const std::vector<MetricScore>& scores) {
  nlohmann::json out;
  out["a"] = options.path_a;
  out["b"] = options.path_b;
  out["frames"] = frames;
  out["warp"] = options.warp;
  out["utw"] = options.utw;
  out["joints"] = joints.names;
  nlohmann::json score_object = nlohmann::json::object();
  nlohmann::json per_joint = nlohmann::json::object();
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const std::string name = metrics[i].name();
    score_object[name] = scores[i].score;
    nlohmann::json joint_values = nlohmann::json::object();
    for (int j = 0; j < joints.size(); ++j) joint_values[joints.names[j]] = scores[i].per_joint[j];
    per_joint[name] = joint_values;
  }
  out["scores"] = score_object;
  out["per_joint"] = per_joint;
  print_json(out);
}

void run_compare(const CompareFlags& options) {
  // Flags are checked before any file is read.
  motionsim::CompareOptions compare;
  compare.metrics = select_metrics(options.all ? std::vector<std::string>{} : options.metric_names);
  const std::optional<WarpMode> warp = parse_warp_mode(options.warp);
  if (!warp) throw_usage("unknown --warp mode '" + options.warp + "' (expected utw, none or dtw)");
  compare.warp = *warp;
  const std::optional<UtwMode> utw = parse_utw_mode(options.utw);
  if (!utw) throw_usage("unknown --utw mode '" + options.utw + "' (expected slerp or euler)");
  compare.utw = *utw;
  compare.joints = options.joints.selection();
  compare.joint_map_a = options.joints.overrides();
  compare.joint_map_b = compare.joint_map_a;

  const Motion a = load_motion(options.path_a, LoadOptions{options.take});
  const Motion b = load_motion(options.path_b, LoadOptions{options.take});
  const CompareResult result = compare_motions(a, b, compare, options.path_a, options.path_b);
  if (options.json) {
    print_json_scores(options, result.frames, result.joints, result.metrics, result.scores);
  } else {
    print_table(options, result.frames, result.joints, result.metrics, result.scores);
  }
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
      "--metric", options->metric_names,
      "Metric to report (repeatable): pearson-euler ... kendall-logmap, angular, position, "
      "velocity, pointcloud. Default: all 19");
  command->add_flag("--all", options->all, "Report all 19 metrics");
  command->add_option("--warp", options->warp, "How to bring A to B's length: utw, none or dtw")
      ->check(CLI::IsMember({"utw", "none", "dtw"}))
      ->capture_default_str();
  command->add_option("--utw", options->utw, "Uniform time warping mode: slerp or euler")
      ->check(CLI::IsMember({"slerp", "euler"}))
      ->capture_default_str();
  add_joint_options(*command, options->joints);
  add_take_option(*command, options->take);
  command->add_flag("--json", options->json, "Print JSON (full precision) instead of a table");
  command->callback([options] { run_compare(*options); });
}

}  // namespace motionsim::cli

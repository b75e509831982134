// `motionsim view A B -o VIEW.html [--warp dtw|utw|none] [--utw slerp|euler]
// [--band F] [--joints ...] [--joint-map FILE] [--json]`: one self-contained
// HTML page showing the two clips in 3-D, driven by the alignment, with the
// per-joint distance curves, the DTW cost matrix and the metrics' scores.

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/view/viewer_data.h"
#include "motionsim/view/viewer_page.h"

namespace motionsim::cli {
namespace {

struct ViewOptions {
  std::string path_a, path_b;
  std::string output;
  std::string warp = "dtw";
  std::string utw = "slerp";
  std::optional<double> band;
  JointOptions joints;
  bool json = false;
  std::string take;
};

void run_view(const ViewOptions& options) {
  const std::optional<ViewWarp> warp = parse_view_warp(options.warp);
  if (!warp) throw_usage("unknown --warp '" + options.warp + "' (expected dtw, utw or none)");
  const std::optional<UtwMode> utw = parse_utw_mode(options.utw);
  if (!utw) throw_usage("unknown --utw mode '" + options.utw + "' (expected slerp or euler)");
  if (options.band && !(*options.band > 0.0 && std::isfinite(*options.band))) {
    throw_usage("--band must be a positive fraction of the longer clip, got " +
                std::to_string(*options.band));
  }
  std::vector<std::string> inputs = {options.path_a, options.path_b};
  if (!options.joints.joint_map_path.empty()) inputs.push_back(options.joints.joint_map_path);
  refuse_overwriting_inputs(options.output, inputs);

  const Motion a = load_motion(options.path_a, LoadOptions{options.take});
  const Motion b = load_motion(options.path_b, LoadOptions{options.take});
  const JointPairing joints =
      pair_joints(a.skeleton(), b.skeleton(), options.joints.selection(),
                  options.joints.overrides(), options.path_a, options.path_b);
  ViewerOptions viewer;
  viewer.initial = *warp;
  viewer.utw = *utw;
  viewer.dtw.band = options.band;
  const ViewerData data = build_viewer_data(
      a, b, joints, viewer, std::filesystem::path(options.path_a).filename().string(),
      std::filesystem::path(options.path_b).filename().string());
  const std::string html = viewer_html(data);
  write_file_atomic(options.output, html);

  const ViewerAlignment& shown = data.alignment(*warp);
  if (options.json) {
    nlohmann::json out;
    out["a"] = options.path_a;
    out["b"] = options.path_b;
    out["output"] = options.output;
    out["bytes"] = html.size();
    out["frames_a"] = a.frame_count();
    out["frames_b"] = b.frame_count();
    out["fps_b"] = b.fps();
    out["warp"] = options.warp;
    out["utw"] = options.utw;
    out["joints"] = joints.names;
    out["dtw_cost"] = data.dtw_total_cost;
    out["dtw_path_length"] = data.dtw_path.size();
    nlohmann::json scores = nullptr;
    if (!shown.scores.empty()) {
      scores = nlohmann::json::object();
      for (std::size_t i = 0; i < data.metrics.size(); ++i)
        scores[data.metrics[i].name()] = shown.scores[i];
    }
    out["scores"] = scores;
    print_json(out);
    return;
  }
  std::cout << "wrote " << options.output << " ("
            << format_number(static_cast<double>(html.size()) / 1e6, 3) << " MB): A "
            << options.path_a << " (" << a.frame_count() << " frames) vs B " << options.path_b
            << " (" << b.frame_count() << " frames, " << format_number(b.fps()) << " fps), "
            << joints.size() << " joints, shown by " << options.warp << "\n";
  if (!shown.note.empty()) std::cout << "  note: " << shown.note << "\n";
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
          "--warp", options->warp,
          "Alignment shown first (the page switches between all three): dtw (the DTW path), utw "
          "(uniform stretch) or none (lock-step)")
      ->check(CLI::IsMember({"dtw", "utw", "none"}))
      ->capture_default_str();
  command->add_option("--utw", options->utw, "Resampling behind the UTW scores: slerp or euler")
      ->check(CLI::IsMember({"slerp", "euler"}))
      ->capture_default_str();
  command->add_option(
      "--band", options->band,
      "Sakoe-Chiba band of the DTW path, as a fraction of the longer clip (default: none)");
  add_joint_options(*command, options->joints);
  command->add_flag("--json", options->json,
                    "Print a JSON summary (page size, frames, scores shown first)");
  add_take_option(*command, options->take);
  command->callback([options] { run_view(*options); });
}

}  // namespace motionsim::cli

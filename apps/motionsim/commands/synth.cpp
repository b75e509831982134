// `motionsim synth --out DIR [--movements N] [--takes K] [--frames F]
// [--fps FPS] [--seed S] [--json]`: writes the built-in synthetic data set
// (BVH takes, ground-truth warps, manifest) into DIR.

#include <iostream>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/synth/synthetic_dataset.h"

namespace motionsim::cli {
namespace {

struct SynthCommandOptions {
  std::string out_dir;
  SynthOptions synth;
  bool json = false;
};

void run_synth(const SynthCommandOptions& options) {
  const SynthDatasetSummary summary = write_synthetic_dataset(options.synth, options.out_dir);
  if (options.json) {
    nlohmann::json takes = nlohmann::json::array();
    for (const SynthWrittenTake& take : summary.takes) {
      takes.push_back({{"movement", take.movement_name},
                       {"take", take.take},
                       {"bvh", take.bvh_path},
                       {"warp", take.warp_path},
                       {"frames", take.frame_count}});
    }
    print_json({{"out_dir", summary.out_dir},
                {"manifest", summary.manifest_path},
                {"movements", options.synth.movements},
                {"takes_per_movement", options.synth.takes},
                {"fps", options.synth.fps},
                {"seed", options.synth.seed},
                {"takes", takes}});
    return;
  }
  std::cout << "wrote " << summary.takes.size() << " takes (" << options.synth.movements << " movements x "
            << options.synth.takes << ") at " << format_number(options.synth.fps) << " fps, seed "
            << options.synth.seed << ", to " << summary.out_dir << '\n';
  for (const SynthWrittenTake& take : summary.takes) {
    std::cout << "  " << take.bvh_path << "  " << take.frame_count << " frames  (+ " << take.warp_path << ")\n";
  }
  std::cout << "  " << summary.manifest_path << '\n';
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto options = std::make_shared<SynthCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "synth", "Write the synthetic data set: takes of standard movements with ground-truth time warps");
  command->add_option("--out", options->out_dir, "Output folder (created if missing; only generated names are overwritten)")
      ->required();
  command->add_option("--movements", options->synth.movements, "Number of movements, 1..32 (8 base + variants)")
      ->capture_default_str();
  command->add_option("--takes", options->synth.takes, "Takes per movement, 1..99")->capture_default_str();
  command->add_option("--frames", options->synth.frames, "Canonical frames per take (each take varies +/-15%), 10..100000")
      ->capture_default_str();
  command->add_option("--fps", options->synth.fps, "Frame rate, (0, 1000]")->capture_default_str();
  command->add_option("--seed", options->synth.seed, "Random seed; the same seed gives identical files")
      ->capture_default_str();
  command->add_flag("--json", options->json, "Print a JSON summary instead of text");
  command->callback([options] {
    validate_synth_options(options->synth);
    run_synth(*options);
  });
}

}  // namespace motionsim::cli

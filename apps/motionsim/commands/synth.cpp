// `motionsim synth --out DIR [--movements N] [--takes K] [--frames F]
// [--fps FPS] [--seed S] [--exact-length] [--threads N] [--json]`: writes the
// built-in synthetic data set (BVH takes, ground-truth warps, manifest) into
// DIR. With `--sequence FRAMES [--sequences N] [--transition SECONDS]`: long
// takes made of many movements in a row instead (BVH, ground-truth segments,
// sequences.json).

#include <iostream>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/jobs/synth_job.h"

namespace motionsim::cli {
namespace {

struct SynthCommandOptions {
  SynthRequest request;
  // The flags that fit only one mode, read into the request when given.
  int takes = SynthOptions{}.takes;
  int sequence_frames = SynthSequenceOptions{}.frames;
  int sequences = 1;
  double transition_s = SynthSequenceOptions{}.transition_s;
  bool json = false;
};

void run_synth_command(SynthCommandOptions& options) {
  refuse_problems("synth", options.request.validate());
  const SynthReport report = run_synth(options.request);
  std::cout << (options.json ? synth_report_json(report) + "\n" : synth_report_text(report));
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto options = std::make_shared<SynthCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "synth",
      "Write the synthetic data set: takes of standard movements with ground-truth time warps");
  command
      ->add_option("--out", options->request.out_dir,
                   "Output folder (created if missing; only generated names are overwritten)")
      ->required();
  command
      ->add_option(
          "--movements", options->request.synth.movements,
          "Number of movements, 1..32 (8 base + variants; default: the 8 base and WaveLow)")
      ->capture_default_str();
  CLI::Option* takes =
      command->add_option("--takes", options->takes, "Takes per movement, 1..10000")
          ->capture_default_str();
  command
      ->add_option("--frames", options->request.synth.frames,
                   "Canonical frames per take (each take varies +/-15%), 10..100000")
      ->capture_default_str();
  command->add_option("--fps", options->request.synth.fps, "Frame rate, (0, 1000]")
      ->capture_default_str();
  command
      ->add_option("--seed", options->request.synth.seed,
                   "Random seed; the same seed gives identical files")
      ->capture_default_str();
  command->add_flag("--exact-length", options->request.exact_length,
                    "Every take exactly --frames frames long (fixed-length clips)");
  CLI::Option* sequence = command->add_option(
      "--sequence", options->sequence_frames,
      "Instead of takes, write long takes of this many frames made of movements in a row, "
      "10..3000000 (an hour at 120 fps: 432000)");
  CLI::Option* sequences =
      command->add_option("--sequences", options->sequences, "With --sequence: how many, 1..99")
          ->capture_default_str();
  CLI::Option* transition =
      command
          ->add_option("--transition", options->transition_s,
                       "With --sequence: seconds between two movements, [0, 10]")
          ->capture_default_str();
  command
      ->add_option("--threads", options->request.threads,
                   "Worker threads (0: all cores); the files do not depend on it")
      ->capture_default_str();
  command->add_flag("--json", options->json, "Print a JSON summary instead of text");
  command->callback([options, sequence, takes, sequences, transition] {
    SynthRequest& request = options->request;
    if (takes->count() > 0) request.takes = options->takes;
    if (sequence->count() > 0) request.sequence_frames = options->sequence_frames;
    if (sequences->count() > 0) request.sequences = options->sequences;
    if (transition->count() > 0) request.transition_s = options->transition_s;
    run_synth_command(*options);
  });
}

}  // namespace motionsim::cli

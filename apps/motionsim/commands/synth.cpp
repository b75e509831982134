// `motionsim synth --out DIR [--movements N] [--takes K] [--frames F]
// [--fps FPS] [--seed S] [--exact-length] [--threads N] [--json]`: writes the
// built-in synthetic data set (BVH takes, ground-truth warps, manifest) into
// DIR. With `--sequence FRAMES [--sequences N] [--transition SECONDS]`: long
// takes made of many movements in a row instead (BVH, ground-truth segments,
// sequences.json).

#include <tbb/global_control.h>

#include <iostream>
#include <optional>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "motionsim/synth/synthetic_sequence.h"

namespace motionsim::cli {
namespace {

struct SynthCommandOptions {
  std::string out_dir;
  SynthOptions synth;
  bool exact_length = false;
  int sequence_frames = 0;  // with --sequence: sequences of this many frames instead of takes
  int sequences = 1;
  double transition_s = 0.5;
  int threads = 0;
  bool json = false;
  // Given on the command line (for flags that only fit one of the two modes).
  bool sequence_given = false;
  bool takes_given = false;
  bool sequences_given = false;
  bool transition_given = false;
};

void run_takes(const SynthCommandOptions& options) {
  SynthOptions synth = options.synth;
  // Every take exactly --frames long: the length factor is still drawn (so
  // everything else about a take is as without the flag) but is 1.
  if (options.exact_length) synth.variation.length_jitter = 0.0;
  const SynthDatasetSummary summary = write_synthetic_dataset(synth, options.out_dir);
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
                {"movements", synth.movements},
                {"takes_per_movement", synth.takes},
                {"fps", synth.fps},
                {"seed", synth.seed},
                {"takes", takes}});
    return;
  }
  std::cout << "wrote " << summary.takes.size() << " takes (" << synth.movements << " movements x "
            << synth.takes << ") at " << format_number(synth.fps) << " fps, seed " << synth.seed
            << ", to " << summary.out_dir << '\n';
  for (const SynthWrittenTake& take : summary.takes) {
    std::cout << "  " << take.bvh_path << "  " << take.frame_count << " frames  (+ "
              << take.warp_path << ")\n";
  }
  std::cout << "  " << summary.manifest_path << '\n';
}

void run_sequences(const SynthCommandOptions& options) {
  SynthSequenceOptions sequence;
  sequence.takes = options.synth;
  sequence.frames = options.sequence_frames;
  sequence.transition_s = options.transition_s;
  const SynthSequenceSummary summary =
      write_synthetic_sequences(sequence, options.sequences, options.out_dir);
  if (options.json) {
    nlohmann::json sequences = nlohmann::json::array();
    for (const SynthWrittenSequence& s : summary.sequences) {
      sequences.push_back({{"sequence", s.index},
                           {"bvh", s.bvh_path},
                           {"segments", s.segments_path},
                           {"frames", s.frame_count},
                           {"segment_count", s.segment_count}});
    }
    print_json({{"out_dir", summary.out_dir},
                {"manifest", summary.manifest_path},
                {"movements", sequence.takes.movements},
                {"fps", sequence.takes.fps},
                {"seed", sequence.takes.seed},
                {"sequence_frames", sequence.frames},
                {"transition_s", sequence.transition_s},
                {"sequences", sequences}});
    return;
  }
  std::cout << "wrote " << summary.sequences.size() << " sequence"
            << (summary.sequences.size() == 1 ? "" : "s") << " of " << sequence.frames
            << " frames (" << sequence.takes.movements << " movements, "
            << format_number(sequence.transition_s) << " s transitions) at "
            << format_number(sequence.takes.fps) << " fps, seed " << sequence.takes.seed << ", to "
            << summary.out_dir << '\n';
  for (const SynthWrittenSequence& s : summary.sequences) {
    std::cout << "  " << s.bvh_path << "  " << s.frame_count << " frames, " << s.segment_count
              << " movements  (+ " << s.segments_path << ")\n";
  }
  std::cout << "  " << summary.manifest_path << '\n';
}

void run_synth(const SynthCommandOptions& options) {
  if (options.threads < 0) throw_usage("--threads must be 0 (all cores) or more");
  std::optional<tbb::global_control> thread_limit;
  if (options.threads > 0) {
    thread_limit.emplace(tbb::global_control::max_allowed_parallelism,
                         static_cast<std::size_t>(options.threads));
  }
  if (options.sequence_given) {
    if (options.takes_given)
      throw_usage("--takes does not apply to --sequence (a sequence draws its own performances)");
    if (options.exact_length)
      throw_usage("--exact-length does not apply to --sequence (use --sequence FRAMES)");
    run_sequences(options);
    return;
  }
  if (options.sequences_given) throw_usage("--sequences needs --sequence FRAMES");
  if (options.transition_given) throw_usage("--transition needs --sequence FRAMES");
  validate_synth_options(options.synth);
  run_takes(options);
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto options = std::make_shared<SynthCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "synth",
      "Write the synthetic data set: takes of standard movements with ground-truth time warps");
  command
      ->add_option("--out", options->out_dir,
                   "Output folder (created if missing; only generated names are overwritten)")
      ->required();
  command
      ->add_option(
          "--movements", options->synth.movements,
          "Number of movements, 1..32 (8 base + variants; default: the 8 base and WaveLow)")
      ->capture_default_str();
  CLI::Option* takes =
      command->add_option("--takes", options->synth.takes, "Takes per movement, 1..10000")
          ->capture_default_str();
  command
      ->add_option("--frames", options->synth.frames,
                   "Canonical frames per take (each take varies +/-15%), 10..100000")
      ->capture_default_str();
  command->add_option("--fps", options->synth.fps, "Frame rate, (0, 1000]")->capture_default_str();
  command
      ->add_option("--seed", options->synth.seed,
                   "Random seed; the same seed gives identical files")
      ->capture_default_str();
  command->add_flag("--exact-length", options->exact_length,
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
      ->add_option("--threads", options->threads,
                   "Worker threads (0: all cores); the files do not depend on it")
      ->capture_default_str();
  command->add_flag("--json", options->json, "Print a JSON summary instead of text");
  command->callback([options, sequence, takes, sequences, transition] {
    options->sequence_given = sequence->count() > 0;
    options->takes_given = takes->count() > 0;
    options->sequences_given = sequences->count() > 0;
    options->transition_given = transition->count() > 0;
    run_synth(*options);
  });
}

}  // namespace motionsim::cli

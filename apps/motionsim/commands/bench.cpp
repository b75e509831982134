// motionsim bench A B: time per frame of each of the 19 metrics on one pair,
// laid out like Tables 2 and 3 of the paper.
//
// Every metric is timed from the raw clips (a fresh PairScorer per
// measurement, so parameterisation and forward kinematics are included, as in
// the paper), on one thread. Clips of different lengths are first resampled
// (A to B's frame count, slerp UTW); that resampling is not timed.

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
#include "motionsim/jobs/text_table.h"
#include "motionsim/metrics/timing.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim::cli {
namespace {

struct BenchOptions {
  std::string take;
  std::string path_a, path_b;
  int repeat = 10;
  JointOptions joints;
  bool json = false;
};

// "0.4123 (36)": measured, then the paper's value.
std::string cell(const MetricTiming& timing) {
  std::ostringstream out;
  out << format_number(timing.mean_us_per_frame) << " (" << paper_us_per_frame(timing.metric)
      << ")";
  return out.str();
}

void print_tables(const BenchOptions& options, int frames,
                  const std::vector<MetricTiming>& timings) {
  std::cout << "A: " << options.path_a << "\nB: " << options.path_b << "\n";
  std::cout << "frames: " << frames << "  repeat: " << options.repeat << "  single thread\n";
  std::cout
      << "microseconds per frame, mean of the repetitions (paper's Tables 2 and 3 in brackets)\n\n";
  constexpr std::size_t kWidth = 20;
  std::cout << pad("Table 2", 16) << pad("Pearson", kWidth) << pad("Spearman", kWidth)
            << "Kendall\n";
  // time_metrics is given Metric::all(): 5 rows of 3 correlations, then the 4 distances.
  for (std::size_t row = 0; row < 5; ++row) {
    std::string line =
        pad(std::string(parameterisation_name(timings[row * 3].metric.parameterisation())), 16);
    for (std::size_t column = 0; column < 3; ++column)
      line += pad(cell(timings[row * 3 + column]), kWidth);
    std::cout << line << "\n";
  }
  std::cout << "\n" << pad("Table 3", 16) << "time\n";
  for (std::size_t i = 15; i < timings.size(); ++i) {
    std::cout << pad(timings[i].metric.name(), 16) << cell(timings[i]) << "\n";
  }
}

void run_bench(const BenchOptions& options) {
  if (!(options.repeat >= 1)) throw_invalid_argument("--repeat must be at least 1");
  const Motion a = load_motion(options.path_a, LoadOptions{options.take});
  const Motion b = load_motion(options.path_b, LoadOptions{options.take});
  const JointPairing joints =
      pair_joints(a.skeleton(), b.skeleton(), options.joints.selection(),
                  options.joints.overrides(), options.path_a, options.path_b);
  std::optional<Motion> resampled;
  if (a.frame_count() != b.frame_count()) resampled = resample_uniform(a, b.frame_count());
  const Motion& a_used = resampled ? *resampled : a;

  const std::vector<MetricTiming> timings =
      time_metrics(a_used, b, joints, Metric::all(), options.repeat);
  if (options.json) {
    nlohmann::json out = nlohmann::json::object();
    for (const MetricTiming& timing : timings) out[timing.metric.name()] = timing.mean_us_per_frame;
    print_json(out);
  } else {
    print_tables(options, b.frame_count(), timings);
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* command = app.add_subcommand(
      "bench", "Time each of the 19 metrics per frame on one pair (the paper's Tables 2 and 3)");
  command
      ->add_option("A", options->path_a,
                   "Input clip (BVH or FBX); resampled to B's length if needed")
      ->required();
  command->add_option("B", options->path_b, "Target clip (BVH or FBX)")->required();
  command
      ->add_option("--repeat", options->repeat, "Timed repetitions per metric (after one warm-up)")
      ->capture_default_str();
  add_joint_options(*command, options->joints);
  add_take_option(*command, options->take);
  command->add_flag("--json", options->json, "Print JSON: metric name -> microseconds per frame");
  command->callback([options] { run_bench(*options); });
}

}  // namespace motionsim::cli

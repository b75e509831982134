// `motionsim evaluate PATH... [--group REGEX] [--metric NAME...]
//  [--utw slerp|euler|both] [--bootstrap N] [--seed S] [--threads N] [--json]
//  [--report DIR] [--no-timing]`: the paper's evaluation (Table 1, Tables 2
// and 3) on folders or files of takes, three per movement.
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/eval/evaluation.h"
#include "motionsim/report/html_report.h"
#include "motionsim/report/table1.h"
#include "motionsim/report/viewer_pages.h"
#include "progress.h"

namespace motionsim::cli {

namespace {

struct EvaluateOptions {
  std::vector<std::string> paths;
  std::optional<std::string> group;
  std::vector<std::string> metrics;
  std::string utw = "slerp";
  JointOptions joints;
  std::optional<double> band;
  int bootstrap = 1000;
  std::uint64_t seed = 1;
  int threads = 0;
  bool json = false;
  bool no_timing = false;
  std::string report_dir;
  std::string take;
};

// A fresh progress bar per stage (drawn only on a terminal).
class BarProgress : public EvaluationProgress {
 public:
  void begin(std::string_view stage, long total) override {
    bar_ = std::make_unique<ProgressBar>(std::string(stage), total);
  }
  void advance(long steps) override {
    if (bar_) bar_->advance(steps);
  }
  void end() override { bar_.reset(); }

 private:
  std::unique_ptr<ProgressBar> bar_;
};

void run_evaluate(const EvaluateOptions& options) {
  std::optional<tbb::global_control> thread_limit;
  if (options.threads < 0) throw_usage("--threads must be 0 (all cores) or more");
  if (options.threads > 0) {
    thread_limit.emplace(tbb::global_control::max_allowed_parallelism,
                         static_cast<std::size_t>(options.threads));
  }
  EvaluationOptions eval;
  for (const std::string& name : options.metrics) {
    const std::optional<Metric> metric = Metric::parse(name);
    if (!metric)
      throw_usage("--metric: unknown metric '" + name + "' (see motionsim evaluate --help)");
    eval.metrics.push_back(*metric);
  }
  std::vector<UtwMode> modes;
  if (options.utw == "both") {
    modes = {UtwMode::kSlerp, UtwMode::kEuler};
  } else {
    const std::optional<UtwMode> utw = parse_utw_mode(options.utw);
    if (!utw) throw_usage("--utw must be slerp, euler or both, got '" + options.utw + "'");
    modes = {*utw};
  }
  eval.utw = modes.front();
  if (options.bootstrap < 0) throw_usage("--bootstrap must be 0 or more");
  if (options.band && !(*options.band > 0.0 && std::isfinite(*options.band))) {
    throw_usage("--band must be a positive fraction of the longer clip");
  }
  eval.dtw.band = options.band;
  eval.bootstrap = options.bootstrap;
  eval.seed = options.seed;
  eval.measure_timing = !options.no_timing;
  eval.take = options.take;
  eval.joints = options.joints.selection();
  eval.joint_overrides = options.joints.overrides();

  const std::vector<std::string> files = collect_take_files(options.paths);
  const TakeGrouping grouping = group_takes(files, options.group);
  if (!options.report_dir.empty()) {
    // Refuse before the long run, not after it.
    for (const std::string& path : options.paths) {
      std::error_code ec;
      if (std::filesystem::equivalent(path, options.report_dir, ec)) {
        throw_usage("--report: refusing to write the report into input " + path);
      }
    }
    std::error_code ec;
    if (std::filesystem::exists(options.report_dir, ec) &&
        !std::filesystem::is_directory(options.report_dir, ec)) {
      throw Error(ErrorCode::kOutput, "--report: not a folder", options.report_dir);
    }
  }
  for (const std::string& warning : grouping.warnings)
    std::cerr << "motionsim: warning: " << warning << '\n';

  BarProgress progress;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<EvaluationResult> runs =
      evaluate_takes_each_utw(grouping, eval, modes, &progress);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const EvaluationResult& result = runs.front();
  for (std::size_t i = grouping.warnings.size(); i < result.warnings.size(); ++i) {
    std::cerr << "motionsim: warning: " << result.warnings[i] << '\n';
  }
  std::cerr << "motionsim: " << result.movements.size() << " movements; pairs: aligned "
            << result.sets.of(PairSet::kAligned).size() << ", non-aligned "
            << result.sets.of(PairSet::kNonAligned).size() << ", similar "
            << result.sets.of(PairSet::kSimilar).size() << ", dissimilar "
            << result.sets.of(PairSet::kDissimilar).size() << "; " << format_number(seconds, 3)
            << " s\n";

  if (!options.report_dir.empty()) {
    const std::vector<ViewerPageLink> viewers =
        write_viewer_pages(result, eval, options.report_dir, options.paths);
    write_report_dir(runs, options.report_dir, options.paths, viewers);
    std::cerr << "motionsim: wrote " << options.report_dir << "/{table1.md,table1.json,"
              << (runs.size() == 1 ? "scores.csv" : "scores-slerp.csv,scores-euler.csv")
              << ",report.html} and " << viewers.size() << " viewer pages in " << options.report_dir
              << "/viewers/\n";
  }
  std::cout << (options.json ? evaluation_json(runs) : evaluation_markdown(runs));
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto options = std::make_shared<EvaluateOptions>();
  CLI::App* command = app.add_subcommand(
      "evaluate",
      "Reproduce the paper's evaluation (Table 1, Tables 2-3) on takes grouped three per movement");
  command
      ->add_option("paths", options->paths,
                   "BVH/FBX files and folders of them (folders: not recursive)")
      ->required();
  command->add_option(
      "--group", options->group,
      "Regex on the file name (no extension) giving the movement: first capture group or whole "
      "match (default: the name without its trailing take number)");
  command->add_option(
      "--metric", options->metrics,
      "Metrics to evaluate (default all 19): pearson-euler .. kendall-logmap, angular, position, "
      "velocity, pointcloud");
  command
      ->add_option("--utw", options->utw,
                   "Resampling of unequal-length pairs: slerp, euler, or both (each mode "
                   "evaluated, claims side "
                   "by side)")
      ->capture_default_str();
  add_joint_options(*command, options->joints);
  command->add_option("--band", options->band,
                      "Sakoe-Chiba band for the DTW alignments (fraction); none by default");
  command
      ->add_option("--bootstrap", options->bootstrap,
                   "Bootstrap resamples of movements for the 95% intervals (0: none)")
      ->capture_default_str();
  command->add_option("--seed", options->seed, "Seed of the bootstrap")->capture_default_str();
  command
      ->add_option("--threads", options->threads,
                   "Worker threads (0: all cores); results do not depend on it")
      ->capture_default_str();
  command->add_flag("--json", options->json, "Print the results as JSON");
  add_take_option(*command, options->take);
  command->add_flag("--no-timing", options->no_timing,
                    "Skip the per-frame timing of Tables 2 and 3");
  command->add_option("--report", options->report_dir,
                      "Write table1.md, table1.json, scores.csv and report.html into this folder");
  command->callback([options] { run_evaluate(*options); });
}

}  // namespace motionsim::cli

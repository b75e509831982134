// `motionsim evaluate PATH... [--group REGEX | --labels FILE.csv [--label-column NAME]
//  [--ignore-unlabelled]] [--max-takes N] [--metric NAME...] [--utw slerp|euler|both]
//  [--bootstrap N] [--seed S] [--threads N] [--json] [--report DIR] [--no-timing]`:
// the paper's evaluation (Table 1, Tables 2 and 3) on a library of takes.
// The flags fill an EvaluateRequest (motionsim/eval/evaluate_request.h):
// its checks, defaults and JSON are the library's.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/core/thread_limit.h"
#include "motionsim/eval/evaluate_request.h"
#include "motionsim/metrics/compare.h"
#include "motionsim/report/html_report.h"
#include "motionsim/report/table1.h"
#include "motionsim/report/viewer_pages.h"
#include "progress.h"

namespace motionsim::cli {

namespace {

struct EvaluateFlags {
  EvaluateRequest request;
  std::vector<std::string> metrics;
  std::string utw = std::string(utw_mode_name(EvaluateRequest{}.utw_modes.front()));
  JointOptions joints;
  std::optional<double> band;
  int threads = 0;
  bool json = false;
  bool no_timing = false;
  std::string report_dir;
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

void run_evaluate(EvaluateFlags& flags) {
  const ThreadLimit thread_limit(flags.threads);
  EvaluateRequest& request = flags.request;
  request.options.metrics = parse_metrics(flags.metrics);
  set_utw_modes(request, flags.utw);
  request.options.dtw.band = flags.band;
  request.options.measure_timing = !flags.no_timing;
  request.options.joints = flags.joints.selection();
  request.options.joint_overrides = flags.joints.overrides();
  refuse_problems("evaluate", request.validate());

  const TakeGrouping grouping = select_takes(request.takes, request.options.seed);
  if (!flags.report_dir.empty()) {
    // Refuse before the long run, not after it.
    for (const std::string& path : request.takes.paths) {
      std::error_code ec;
      if (std::filesystem::equivalent(path, flags.report_dir, ec)) {
        throw_invalid_argument("--report: refusing to write the report into input " + path);
      }
    }
    std::error_code ec;
    if (std::filesystem::exists(flags.report_dir, ec) &&
        !std::filesystem::is_directory(flags.report_dir, ec)) {
      throw Error(ErrorKind::kOutputNotWritable, "--report: not a folder", flags.report_dir);
    }
  }
  for (const EvaluationWarning& warning : grouping.warnings)
    std::cerr << "motionsim: warning: " << warning.line() << '\n';

  BarProgress progress;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<EvaluationResult> runs =
      evaluate_takes_each_utw(grouping, request.options, request.utw_modes, &progress);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const EvaluationResult& result = runs.front();
  for (std::size_t i = grouping.warnings.size(); i < result.warnings.size(); ++i) {
    std::cerr << "motionsim: warning: " << result.warnings[i] << '\n';
  }
  std::cerr << "motionsim: " << result.movements.size() << " movements";
  if (result.triplets.size() != result.movements.size()) {
    std::cerr << " (" << result.take_paths.size() << " takes in " << result.triplets.size()
              << " triplets)";
  }
  std::cerr << "; pairs: aligned " << result.sets.of(PairSet::kAligned).size() << ", non-aligned "
            << result.sets.of(PairSet::kNonAligned).size() << ", similar "
            << result.sets.of(PairSet::kSimilar).size() << ", dissimilar "
            << result.sets.of(PairSet::kDissimilar).size() << "; " << format_number(seconds, 3)
            << " s\n";

  if (!flags.report_dir.empty()) {
    const std::vector<ViewerPageLink> viewers =
        write_viewer_pages(result, request.options, flags.report_dir, request.takes.paths);
    write_report_dir(runs, flags.report_dir, request.takes.paths, viewers);
    std::cerr << "motionsim: wrote " << flags.report_dir << "/{table1.md,table1.json,"
              << (runs.size() == 1 ? "scores.csv" : "scores-slerp.csv,scores-euler.csv")
              << ",report.html} and " << viewers.size() << " viewer pages in " << flags.report_dir
              << "/viewers/\n";
  }
  std::cout << (flags.json ? evaluation_json(runs) : evaluation_markdown(runs));
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto flags = std::make_shared<EvaluateFlags>();
  EvaluateRequest& request = flags->request;
  CLI::App* command = app.add_subcommand(
      "evaluate",
      "Reproduce the paper's evaluation (Table 1, Tables 2-3) on a library of takes, three or "
      "more per movement");
  command
      ->add_option("paths", request.takes.paths,
                   "BVH/FBX files and folders of them (folders: not recursive)")
      ->required();
  command->add_option(
      "--group", request.takes.group,
      "Regex on the file name (no extension) giving the movement: first capture group or whole "
      "match (default: the name without its trailing take number)");
  command->add_option("--labels", request.takes.labels,
                      "CSV manifest with a header row, a 'file' column (path relative to the "
                      "manifest, or a file name) and a label column giving the movement");
  command
      ->add_option("--label-column", request.takes.label_column,
                   "The manifest's column that names the movement")
      ->capture_default_str();
  command->add_flag("--ignore-unlabelled", request.takes.ignore_unlabelled,
                    "Manifest mismatches (unlisted inputs, listed files not found, duplicate "
                    "rows) as warnings: unlisted inputs are left out");
  command
      ->add_option("--max-takes", request.takes.max_takes,
                   "Takes kept per movement, a seeded choice (0: every take)")
      ->capture_default_str();
  command->add_option(
      "--metric", flags->metrics,
      "Metrics to evaluate (default all 19): pearson-euler .. kendall-logmap, angular, position, "
      "velocity, pointcloud");
  command
      ->add_option("--utw", flags->utw,
                   "Resampling of unequal-length pairs: slerp, euler, or both (each mode "
                   "evaluated, claims side by side)")
      ->capture_default_str();
  add_joint_options(*command, flags->joints);
  command->add_option("--band", flags->band,
                      "Sakoe-Chiba band for the DTW alignments (fraction); none by default");
  command
      ->add_option("--bootstrap", request.options.bootstrap,
                   "Bootstrap resamples of movements for the 95% intervals (0: none)")
      ->capture_default_str();
  command
      ->add_option("--seed", request.options.seed,
                   "Seed of the bootstrap and of the take design (movements of more than three "
                   "takes)")
      ->capture_default_str();
  command
      ->add_option("--threads", flags->threads,
                   "Worker threads (0: all cores); results do not depend on it")
      ->capture_default_str();
  command->add_flag("--json", flags->json, "Print the results as JSON");
  add_take_option(*command, request.options.take);
  command->add_flag("--no-timing", flags->no_timing, "Skip the per-frame timing of Tables 2 and 3");
  command->add_option("--report", flags->report_dir,
                      "Write table1.md, table1.json, scores.csv and report.html into this folder");
  command->callback([flags] { run_evaluate(*flags); });
}

}  // namespace motionsim::cli

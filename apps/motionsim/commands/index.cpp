// `motionsim index build|add|info`: motion library indexes (.msidx) for
// `motionsim search`.
//
//   index build PATH... -o LIBRARY.msidx [--joints ...] [--joint-map FILE]
//               [--recursive] [--threads N] [--json]
//   index add LIBRARY.msidx PATH... [-o OUT.msidx] [--recursive] [--threads N] [--json]
//   index info LIBRARY.msidx [--clips] [--verify] [--json]
//   index evaluate LIBRARY.msidx --labels FILE.csv ... (commands/index_evaluate.cpp)
//
// build and add exit 0 when every file was indexed and 2 when some were
// skipped (each named in a warning, then a summary line; the index is still
// written with the others). Files already in the library are not an error.

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/jobs/index_jobs.h"
#include "progress.h"

namespace motionsim::cli {
namespace {

// The progress bar, and a warning per skipped file as it happens.
class IndexBarProgress : public IndexProgress {
 public:
  explicit IndexBarProgress(std::string label) : label_(std::move(label)) {}
  void begin(std::size_t total) override {
    bar_ = std::make_unique<ProgressBar>(label_, static_cast<long>(total));
  }
  void advance(std::size_t steps) override {
    if (bar_) bar_->advance(static_cast<long>(steps));
  }
  void end() override { bar_.reset(); }
  void skipped(const SkippedFile& file) override {
    // Clear a progress line being drawn before writing a line of our own.
    std::cerr << (bar_ && stderr_is_terminal() ? "\r\033[K" : "") << "motionsim: warning: skipped "
              << file.error << '\n';
  }

 private:
  std::string label_;
  std::unique_ptr<ProgressBar> bar_;
};

// What build and add print; throws ExitStatus{2} when files were skipped.
void finish_report(const IndexBuildReport& report, bool json) {
  if (!report.duplicates.empty()) {
    std::cerr << "motionsim: " << report.duplicates.size()
              << " of the files are already in the library and were left as indexed"
              << (report.duplicates.size() <= 3 ? ":" : " (first 3):");
    for (std::size_t d = 0; d < std::min<std::size_t>(3, report.duplicates.size()); ++d)
      std::cerr << ' ' << report.duplicates[d];
    std::cerr << '\n';
  }
  std::cout << (json ? index_build_report_json(report) + "\n" : index_build_report_text(report));
  if (!report.skipped.empty()) {
    std::cerr << "motionsim: warning: " << report.skipped.size() << " of " << report.files
              << " files skipped (see above); the index holds the others\n";
    throw ExitStatus{exit_code(ErrorKind::kCorruptInput)};
  }
}

// ---- build ----

struct BuildOptions {
  IndexBuildRequest request;
  JointOptions joints;
  bool json = false;
};

void run_build(BuildOptions& options) {
  IndexBuildRequest& request = options.request;
  refuse_problems("index build", request.validate());
  IndexBarProgress progress("indexing");
  request.joints = options.joints.selection();
  request.joint_map = options.joints.overrides();
  request.progress = &progress;
  finish_report(run_index_build(request), options.json);
}

// ---- add ----

struct AddOptions {
  IndexAddRequest request;
  bool json = false;
};

void run_add(AddOptions& options) {
  IndexBarProgress progress("indexing");
  options.request.progress = &progress;
  refuse_problems("index add", options.request.validate());
  finish_report(run_index_add(options.request), options.json);
}

// ---- info ----

struct InfoOptions {
  IndexInfoRequest request;
  bool clips = false;
  bool json = false;
};

void run_info(const InfoOptions& options) {
  refuse_problems("index info", options.request.validate());
  const IndexInfo info = run_index_info(options.request);
  std::cout << (options.json ? index_info_json(info) + "\n" : index_info_text(info, options.clips));
}

}  // namespace

void add_index_command(CLI::App& app) {
  CLI::App* index = app.add_subcommand(
      "index", "Build, extend and describe motion library indexes (.msidx) for search");
  index->require_subcommand(1);

  auto build = std::make_shared<BuildOptions>();
  CLI::App* build_command = index->add_subcommand(
      "build",
      "Index BVH/FBX files and folders into a library (exit 2 when some files were skipped)");
  build_command->add_option("paths", build->request.paths, "BVH/FBX files and folders of them")
      ->required();
  build_command
      ->add_option("-o,--output", build->request.output, "The index file to write (atomically)")
      ->required();
  add_joint_options(*build_command, build->joints);
  build_command->add_flag("--recursive", build->request.recursive,
                          "Also index the files in subfolders of the folders given");
  build_command
      ->add_option("--threads", build->request.threads,
                   "Worker threads (0: all cores); the index does not depend on it")
      ->capture_default_str();
  build_command->add_flag("--json", build->json, "Print a JSON summary");
  build_command->callback([build] { run_build(*build); });

  auto add = std::make_shared<AddOptions>();
  CLI::App* add_command =
      index->add_subcommand("add",
                            "Add files to a library with its joint selection: rewrites LIBRARY "
                            "atomically, or writes -o OUT and leaves "
                            "LIBRARY alone (exit 2 when some files were skipped)");
  add_command->add_option("library", add->request.library, "The library index (.msidx)")
      ->required();
  add_command->add_option("paths", add->request.paths, "BVH/FBX files and folders to add")
      ->required();
  add_command->add_option("-o,--output", add->request.output,
                          "Write the extended library here instead of replacing LIBRARY");
  add_command->add_flag("--recursive", add->request.recursive,
                        "Also add the files in subfolders of the folders given");
  add_command->add_option("--threads", add->request.threads, "Worker threads (0: all cores)")
      ->capture_default_str();
  add_command->add_flag("--json", add->json, "Print a JSON summary");
  add_command->callback([add] { run_add(*add); });

  auto info = std::make_shared<InfoOptions>();
  CLI::App* info_command = index->add_subcommand("info", "Describe a library index");
  info_command->add_option("library", info->request.index, "The library index (.msidx)")
      ->required();
  info_command->add_flag("--clips", info->clips, "List every clip");
  info_command->add_flag("--verify", info->request.verify,
                         "Check every clip's data checksum (reads the whole file)");
  info_command->add_flag("--json", info->json, "Print JSON (clips always listed)");
  info_command->callback([info] { run_info(*info); });

  add_index_evaluate_command(*index);
}

}  // namespace motionsim::cli

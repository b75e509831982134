// `motionsim index build|add|info`: motion library indexes (.msidx) for
// `motionsim search`.
//
//   index build PATH... -o LIBRARY.msidx [--joints ...] [--joint-map FILE]
//               [--recursive] [--threads N] [--json]
//   index add LIBRARY.msidx PATH... [-o OUT.msidx] [--recursive] [--threads N] [--json]
//   index info LIBRARY.msidx [--clips] [--verify] [--json]
//
// build and add exit 0 when every file was indexed and 2 when some were
// skipped (each named in a warning, then a summary line; the index is still
// written with the others). Files already in the library are not an error.

#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <set>

#include "cli_common.h"
#include "commands.h"
#include "motionsim/core/error.h"
#include "motionsim/search/index_build.h"
#include "motionsim/search/motion_index.h"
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

std::optional<tbb::global_control> limit_threads(int threads) {
  if (threads < 0) throw_usage("--threads must be 0 (all cores) or more");
  if (threads == 0) return std::nullopt;
  return std::optional<tbb::global_control>(std::in_place,
                                            tbb::global_control::max_allowed_parallelism,
                                            static_cast<std::size_t>(threads));
}

std::string format_bytes(std::uint64_t bytes) {
  const double value = static_cast<double>(bytes);
  if (bytes >= 1000ULL * 1000 * 1000) return format_number(value / 1e9, 3) + " GB";
  if (bytes >= 1000ULL * 1000) return format_number(value / 1e6, 3) + " MB";
  if (bytes >= 1000ULL) return format_number(value / 1e3, 3) + " kB";
  return std::to_string(bytes) + " bytes";
}

nlohmann::json report_json(const IndexBuildReport& report) {
  nlohmann::json skipped = nlohmann::json::array();
  for (const SkippedFile& file : report.skipped) {
    skipped.push_back(
        {{"path", file.path}, {"code", static_cast<int>(file.code)}, {"error", file.error}});
  }
  return {{"index", report.output},          {"files", report.files},
          {"clips", report.clip_count},      {"clips_added", report.clips_added},
          {"clips_kept", report.clips_kept}, {"skipped", skipped},
          {"duplicates", report.duplicates}, {"bytes", report.bytes},
          {"seconds", report.seconds}};
}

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
  if (json) {
    print_json(report_json(report));
  } else {
    const double rate =
        report.seconds > 0.0 ? static_cast<double>(report.clips_added) / report.seconds : 0.0;
    std::cout << "wrote " << report.output << ": " << report.clip_count << " clips";
    if (report.clips_kept > 0)
      std::cout << " (" << report.clips_kept << " kept, " << report.clips_added << " added)";
    std::cout << ", " << format_bytes(report.bytes) << ", " << format_number(report.seconds, 3)
              << " s (" << format_number(rate, 3) << " clips/s)\n";
  }
  if (!report.skipped.empty()) {
    std::cerr << "motionsim: warning: " << report.skipped.size() << " of " << report.files
              << " files skipped (see above); the index holds the others\n";
    throw ExitStatus{static_cast<int>(ErrorCode::kInvalidInput)};
  }
}

// ---- build ----

struct BuildOptions {
  std::vector<std::string> paths;
  std::string output;
  JointOptions joints;
  bool recursive = false;
  int threads = 0;
  bool json = false;
};

void run_build(const BuildOptions& options) {
  const std::optional<tbb::global_control> thread_limit = limit_threads(options.threads);
  IndexBarProgress progress("indexing");
  IndexBuildOptions build;
  build.joints = options.joints.selection();
  build.joint_map = options.joints.overrides();
  build.recursive = options.recursive;
  build.progress = &progress;
  finish_report(build_index(options.paths, options.output, build), options.json);
}

// ---- add ----

struct AddOptions {
  std::string library;
  std::vector<std::string> paths;
  std::string output;
  bool recursive = false;
  int threads = 0;
  bool json = false;
};

void run_add(const AddOptions& options) {
  const std::optional<tbb::global_control> thread_limit = limit_threads(options.threads);
  IndexBarProgress progress("indexing");
  IndexAppendOptions append;
  append.recursive = options.recursive;
  append.progress = &progress;
  const std::string output = options.output.empty() ? options.library : options.output;
  finish_report(append_to_index(options.library, options.paths, output, append), options.json);
}

// ---- info ----

struct InfoOptions {
  std::string library;
  bool clips = false;
  bool verify = false;
  bool json = false;
};

std::string joined(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

double clip_duration_s(const ClipView& clip) {
  return clip.frame_count > 1 ? (clip.frame_count - 1) / clip.fps : 0.0;
}

double per_frame(std::uint64_t bytes, long long frames) {
  return frames > 0 ? static_cast<double>(bytes) / static_cast<double>(frames) : 0.0;
}

std::string fixed_1(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

nlohmann::json sections_json(const MotionIndex& index, long long frames) {
  nlohmann::json out = nlohmann::json::array();
  for (const IndexSectionInfo& section : index.sections()) {
    out.push_back({{"name", section.name},
                   {"offset", section.offset},
                   {"bytes", section.size},
                   {"bytes_per_frame", per_frame(section.size, frames)},
                   {"checked_on_open", section.checked_on_open}});
  }
  return out;
}

void run_info(const InfoOptions& options) {
  const MotionIndex index = MotionIndex::open(options.library);
  if (options.verify) index.verify();
  const IndexMetadata& metadata = index.metadata();
  const std::vector<ClipView> clips = index.clips_unverified();  // directory fields only
  long long frames = 0;
  double duration = 0.0;
  int shortest = 0;
  int longest = 0;
  std::set<double> rates;
  std::set<const std::string*> rigs;
  for (const ClipView& clip : clips) {
    frames += clip.frame_count;
    duration += clip_duration_s(clip);
    shortest = shortest == 0 ? clip.frame_count : std::min(shortest, clip.frame_count);
    longest = std::max(longest, clip.frame_count);
    rates.insert(clip.fps);
    rigs.insert(clip.rig_joint_names.data());
  }

  if (options.json) {
    nlohmann::json map = nlohmann::json::object();
    for (const auto& [paper, rig] : metadata.joint_map) map[paper] = rig;
    nlohmann::json arrays = nlohmann::json::array();
    for (const IndexArrayInfo& array : index.arrays()) {
      arrays.push_back({{"name", array.name},
                        {"summary", array.summary},
                        {"contiguous", array.contiguous},
                        {"width", array.width}});
    }
    nlohmann::json listing = nlohmann::json::array();
    for (const ClipView& clip : clips) {
      listing.push_back({{"name", clip.name},
                         {"path", clip.source_path},
                         {"frames", clip.frame_count},
                         {"fps", clip.fps},
                         {"duration_s", clip_duration_s(clip)},
                         {"has_euler", clip.has_euler()},
                         {"rig_joints", std::vector<std::string>(clip.rig_joint_names.begin(),
                                                                 clip.rig_joint_names.end())}});
    }
    nlohmann::json out = {
        {"index", options.library},
        {"format_version", metadata.format_version},
        {"created_by", metadata.created_by},
        {"created_at", metadata.created_at},
        {"bytes", index.file_size()},
        {"clip_count", clips.size()},
        {"frames", frames},
        {"duration_s", duration},
        {"joint_count", index.joint_count()},
        {"joints", metadata.joint_labels},
        {"joint_selection", metadata.joint_selection},
        {"joint_map", map},
        {"take", metadata.take.empty() ? nlohmann::json(nullptr) : nlohmann::json(metadata.take)},
        {"rig_count", rigs.size()},
        {"summaries_version", metadata.summaries_version},
        {"arrays", arrays},
        {"sections", sections_json(index, frames)},
        {"clips", listing}};
    if (options.verify) out["verified"] = true;
    print_json(out);
    return;
  }

  std::vector<std::string> map_lines;
  for (const auto& [paper, rig] : metadata.joint_map) map_lines.push_back(paper + "=" + rig);
  std::vector<std::string> rate_lines;
  for (double fps : rates) rate_lines.push_back(format_number(fps));
  std::vector<std::string> array_lines;
  for (const IndexArrayInfo& array : index.arrays()) {
    array_lines.push_back(
        array.name + (array.contiguous ? " (summary, " + std::to_string(array.width) + " per clip)"
                      : array.summary  ? " (summary)"
                                       : ""));
  }
  std::cout << options.library << "\n"
            << "  format     motionsim index version " << metadata.format_version << ", written by "
            << metadata.created_by << " at " << metadata.created_at << "\n"
            << "  size       " << format_bytes(index.file_size()) << " (" << index.file_size()
            << " bytes)\n"
            << "  clips      " << clips.size() << "\n"
            << "  frames     " << frames;
  if (!clips.empty()) std::cout << " (" << shortest << " to " << longest << " per clip)";
  std::cout << "\n"
            << "  duration   " << format_number(duration) << " s\n"
            << "  fps        " << (rate_lines.empty() ? "-" : joined(rate_lines)) << "\n"
            << "  joints     " << index.joint_count() << ": " << joined(metadata.joint_labels)
            << "\n"
            << "  selection  --joints " << metadata.joint_selection << "\n"
            << "  joint map  " << (map_lines.empty() ? "built-in names" : joined(map_lines)) << "\n"
            << "  take       " << (metadata.take.empty() ? "first of each file" : metadata.take)
            << "\n"
            << "  rigs       " << rigs.size() << "\n"
            << "  arrays     " << (array_lines.empty() ? "none" : joined(array_lines))
            << " (summaries " << metadata.summaries_version << ")\n";
  for (const IndexSectionInfo& section : index.sections()) {
    std::cout << "  section    " << section.name << ": " << format_bytes(section.size) << ", "
              << fixed_1(per_frame(section.size, frames)) << " B/frame, "
              << (section.checked_on_open ? "checked on open" : "checked per clip on first use")
              << "\n";
  }
  if (options.verify) std::cout << "  verified   every clip's checksum matches\n";
  if (options.clips) {
    // Aligned columns: index, name, frames, fps, duration, path.
    std::vector<std::array<std::string, 6>> rows;
    rows.push_back({"#", "name", "frames", "fps", "duration_s", "path"});
    for (std::size_t i = 0; i < clips.size(); ++i) {
      const ClipView& clip = clips[i];
      rows.push_back({std::to_string(i), std::string(clip.name), std::to_string(clip.frame_count),
                      format_number(clip.fps), format_number(clip_duration_s(clip)),
                      std::string(clip.source_path)});
    }
    std::array<std::size_t, 6> width{};
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
    }
    std::cout << "\n";
    for (const auto& row : rows) {
      std::cout << "  " << std::string(width[0] - row[0].size(), ' ') << row[0];
      std::cout << "  " << row[1] << std::string(width[1] - row[1].size(), ' ');
      for (std::size_t c = 2; c < 5; ++c)
        std::cout << "  " << std::string(width[c] - row[c].size(), ' ') << row[c];
      std::cout << "  " << row[5] << "\n";
    }
  }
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
  build_command->add_option("paths", build->paths, "BVH/FBX files and folders of them")->required();
  build_command->add_option("-o,--output", build->output, "The index file to write (atomically)")
      ->required();
  add_joint_options(*build_command, build->joints);
  build_command->add_flag("--recursive", build->recursive,
                          "Also index the files in subfolders of the folders given");
  build_command
      ->add_option("--threads", build->threads,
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
  add_command->add_option("library", add->library, "The library index (.msidx)")->required();
  add_command->add_option("paths", add->paths, "BVH/FBX files and folders to add")->required();
  add_command->add_option("-o,--output", add->output,
                          "Write the extended library here instead of replacing LIBRARY");
  add_command->add_flag("--recursive", add->recursive,
                        "Also add the files in subfolders of the folders given");
  add_command->add_option("--threads", add->threads, "Worker threads (0: all cores)")
      ->capture_default_str();
  add_command->add_flag("--json", add->json, "Print a JSON summary");
  add_command->callback([add] { run_add(*add); });

  auto info = std::make_shared<InfoOptions>();
  CLI::App* info_command = index->add_subcommand("info", "Describe a library index");
  info_command->add_option("library", info->library, "The library index (.msidx)")->required();
  info_command->add_flag("--clips", info->clips, "List every clip");
  info_command->add_flag("--verify", info->verify,
                         "Check every clip's data checksum (reads the whole file)");
  info_command->add_flag("--json", info->json, "Print JSON (clips always listed)");
  info_command->callback([info] { run_info(*info); });
}

}  // namespace motionsim::cli

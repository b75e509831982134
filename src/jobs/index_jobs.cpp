// The index jobs: requests checked, thread limits applied, reports written
// as documents and text (one place for `index info`'s text and JSON).

#include "motionsim/jobs/index_jobs.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "motionsim/core/thread_limit.h"
#include "motionsim/jobs/number_text.h"

namespace motionsim {
namespace {

std::string joined(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

}  // namespace

std::vector<RequestProblem> IndexBuildRequest::validate() const {
  std::vector<RequestProblem> problems;
  if (paths.empty()) problems.push_back({"paths", "no motion file or folder given"});
  if (output.empty()) problems.push_back({"output", "no index file to write given"});
  check_threads(threads, problems);
  return problems;
}

IndexBuildReport run_index_build(const IndexBuildRequest& request) {
  throw_if_invalid(request.validate());
  const ThreadLimit limit(request.threads);
  IndexBuildOptions options;
  options.joints = request.joints;
  options.joint_map = request.joint_map;
  options.recursive = request.recursive;
  options.progress = request.progress;
  return build_index(request.paths, request.output, options);
}

std::vector<RequestProblem> IndexAddRequest::validate() const {
  std::vector<RequestProblem> problems;
  if (library.empty()) problems.push_back({"library", "no library index given"});
  if (paths.empty()) problems.push_back({"paths", "no motion file or folder given"});
  check_threads(threads, problems);
  return problems;
}

IndexBuildReport run_index_add(const IndexAddRequest& request) {
  throw_if_invalid(request.validate());
  const ThreadLimit limit(request.threads);
  IndexAppendOptions options;
  options.recursive = request.recursive;
  options.progress = request.progress;
  return append_to_index(request.library, request.paths,
                         request.output.empty() ? request.library : request.output, options);
}

std::string index_build_report_json(const IndexBuildReport& report, int indent) {
  nlohmann::json skipped = nlohmann::json::array();
  for (const SkippedFile& file : report.skipped) {
    skipped.push_back({{"path", file.path}, {"code", exit_code(file.kind)}, {"error", file.error}});
  }
  const nlohmann::json out = {
      {"index", report.output},          {"files", report.files},
      {"clips", report.clip_count},      {"clips_added", report.clips_added},
      {"clips_kept", report.clips_kept}, {"skipped", skipped},
      {"duplicates", report.duplicates}, {"bytes", report.bytes},
      {"seconds", report.seconds}};
  return out.dump(indent);
}

std::string index_build_report_text(const IndexBuildReport& report) {
  const double rate =
      report.seconds > 0.0 ? static_cast<double>(report.clips_added) / report.seconds : 0.0;
  std::ostringstream out;
  out << "wrote " << report.output << ": " << report.clip_count << " clips";
  if (report.clips_kept > 0)
    out << " (" << report.clips_kept << " kept, " << report.clips_added << " added)";
  out << ", " << format_byte_size(report.bytes) << ", " << format_number(report.seconds, 3)
      << " s (" << format_number(rate, 3) << " clips/s)\n";
  return out.str();
}

// ---- info

std::vector<RequestProblem> IndexInfoRequest::validate() const {
  std::vector<RequestProblem> problems;
  if (index.empty()) problems.push_back({"index", "no index given"});
  return problems;
}

IndexInfo run_index_info(const IndexInfoRequest& request) {
  throw_if_invalid(request.validate());
  const MotionIndex index = MotionIndex::open(request.index);
  if (request.verify) index.verify();
  IndexInfo info;
  info.index = request.index;
  info.verified = request.verify;
  info.metadata = index.metadata();
  info.bytes = index.file_size();
  info.joint_count = index.joint_count();
  info.arrays = index.arrays();
  info.sections = index.sections();
  std::set<double> rates;
  std::set<const std::string*> rigs;
  for (const ClipView& clip : index.clips_unverified()) {  // directory fields only
    const double duration = clip.frame_count > 1 ? (clip.frame_count - 1) / clip.fps : 0.0;
    info.clips.push_back(
        {std::string(clip.name), std::string(clip.source_path), clip.frame_count, clip.fps,
         duration, clip.has_euler(),
         std::vector<std::string>(clip.rig_joint_names.begin(), clip.rig_joint_names.end())});
    info.frames += clip.frame_count;
    info.duration_s += duration;
    info.shortest =
        info.shortest == 0 ? clip.frame_count : std::min(info.shortest, clip.frame_count);
    info.longest = std::max(info.longest, clip.frame_count);
    rates.insert(clip.fps);
    rigs.insert(clip.rig_joint_names.data());
  }
  info.rates.assign(rates.begin(), rates.end());
  info.rig_count = rigs.size();
  return info;
}

namespace {

double bytes_per_frame(std::uint64_t bytes, long long frames) {
  return frames > 0 ? static_cast<double>(bytes) / static_cast<double>(frames) : 0.0;
}

}  // namespace

std::string index_info_json(const IndexInfo& info, int indent) {
  const IndexMetadata& metadata = info.metadata;
  nlohmann::json map = nlohmann::json::object();
  for (const auto& [paper, rig] : metadata.joint_map) map[paper] = rig;
  nlohmann::json arrays = nlohmann::json::array();
  for (const IndexArrayInfo& array : info.arrays) {
    arrays.push_back({{"name", array.name},
                      {"summary", array.summary},
                      {"contiguous", array.contiguous},
                      {"width", array.width}});
  }
  nlohmann::json sections = nlohmann::json::array();
  for (const IndexSectionInfo& section : info.sections) {
    sections.push_back({{"name", section.name},
                        {"offset", section.offset},
                        {"bytes", section.size},
                        {"bytes_per_frame", bytes_per_frame(section.size, info.frames)},
                        {"checked_on_open", section.checked_on_open},
                        {"checked", section.checked}});
  }
  nlohmann::json listing = nlohmann::json::array();
  for (const IndexClipInfo& clip : info.clips) {
    listing.push_back({{"name", clip.name},
                       {"path", clip.path},
                       {"frames", clip.frames},
                       {"fps", clip.fps},
                       {"duration_s", clip.duration_s},
                       {"has_euler", clip.has_euler},
                       {"rig_joints", clip.rig_joints}});
  }
  nlohmann::json out = {
      {"index", info.index},
      {"format_version", metadata.format_version},
      {"created_by", metadata.created_by},
      {"created_at", metadata.created_at},
      {"bytes", info.bytes},
      {"clip_count", info.clips.size()},
      {"frames", info.frames},
      {"duration_s", info.duration_s},
      {"joint_count", info.joint_count},
      {"joints", metadata.joint_labels},
      {"joint_selection", metadata.joint_selection},
      {"joint_map", map},
      {"take", metadata.take.empty() ? nlohmann::json(nullptr) : nlohmann::json(metadata.take)},
      {"rig_count", info.rig_count},
      {"summaries_version", metadata.summaries_version},
      {"arrays", arrays},
      {"sections", sections},
      {"clips", listing}};
  if (info.verified) out["verified"] = true;
  return out.dump(indent);
}

std::string index_info_text(const IndexInfo& info, bool clips) {
  const IndexMetadata& metadata = info.metadata;
  std::vector<std::string> map_lines;
  for (const auto& [paper, rig] : metadata.joint_map) map_lines.push_back(paper + "=" + rig);
  std::vector<std::string> rate_lines;
  for (double fps : info.rates) rate_lines.push_back(format_number(fps));
  std::vector<std::string> array_lines;
  for (const IndexArrayInfo& array : info.arrays) {
    array_lines.push_back(
        array.name + (array.contiguous ? " (summary, " + std::to_string(array.width) + " per clip)"
                      : array.summary  ? " (summary)"
                                       : ""));
  }
  std::ostringstream out;
  out << info.index << "\n"
      << "  format     motionsim index version " << metadata.format_version << ", written by "
      << metadata.created_by << " at " << metadata.created_at << "\n"
      << "  size       " << format_byte_size(info.bytes) << " (" << info.bytes << " bytes)\n"
      << "  clips      " << info.clips.size() << "\n"
      << "  frames     " << info.frames;
  if (!info.clips.empty()) out << " (" << info.shortest << " to " << info.longest << " per clip)";
  out << "\n"
      << "  duration   " << format_number(info.duration_s) << " s\n"
      << "  fps        " << (rate_lines.empty() ? "-" : joined(rate_lines)) << "\n"
      << "  joints     " << info.joint_count << ": " << joined(metadata.joint_labels) << "\n"
      << "  selection  " << metadata.joint_selection << "\n"
      << "  joint map  " << (map_lines.empty() ? "built-in names" : joined(map_lines)) << "\n"
      << "  take       " << (metadata.take.empty() ? "first of each file" : metadata.take) << "\n"
      << "  rigs       " << info.rig_count << "\n"
      << "  arrays     " << (array_lines.empty() ? "none" : joined(array_lines)) << " (summaries "
      << metadata.summaries_version << ")\n";
  for (const IndexSectionInfo& section : info.sections) {
    char per_frame[32];
    std::snprintf(per_frame, sizeof per_frame, "%.1f", bytes_per_frame(section.size, info.frames));
    out << "  section    " << section.name << ": " << format_byte_size(section.size) << ", "
        << per_frame << " B/frame, "
        << "checked " << section.checked << "\n";
  }
  if (info.verified) out << "  verified   every clip's checksum matches\n";
  if (clips) {
    // Aligned columns: index, name, frames, fps, duration, path.
    std::vector<std::array<std::string, 6>> rows;
    rows.push_back({"#", "name", "frames", "fps", "duration_s", "path"});
    for (std::size_t i = 0; i < info.clips.size(); ++i) {
      const IndexClipInfo& clip = info.clips[i];
      rows.push_back({std::to_string(i), clip.name, std::to_string(clip.frames),
                      format_number(clip.fps), format_number(clip.duration_s), clip.path});
    }
    std::array<std::size_t, 6> width{};
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
    }
    out << "\n";
    for (const auto& row : rows) {
      out << "  " << std::string(width[0] - row[0].size(), ' ') << row[0];
      out << "  " << row[1] << std::string(width[1] - row[1].size(), ' ');
      for (std::size_t c = 2; c < 5; ++c)
        out << "  " << std::string(width[c] - row[c].size(), ' ') << row[c];
      out << "  " << row[5] << "\n";
    }
  }
  return out.str();
}

}  // namespace motionsim

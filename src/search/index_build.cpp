// build_index / append_to_index: load motion files in parallel, extract
// their features, write them in file order.

#include "motionsim/search/index_build.h"

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <new>
#include <optional>

#include "motionsim/core/atomic_file.h"
#include "motionsim/io/load.h"
#include "motionsim/search/clip_features.h"
#include "motionsim/search/index_writer.h"
#include "motionsim/search/search_summaries.h"

namespace motionsim {

namespace fs = std::filesystem;

namespace {

bool is_motion_file(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".bvh" || ext == ".fbx";
}

std::string absolute_normal(const std::string& path) {
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  if (ec) absolute = path;
  return absolute.lexically_normal().string();
}

IndexedFile load_one(const std::string& path, const JointSelection& selection,
                     const JointMapOverrides& overrides) {
  return index_file(path, selection, overrides);
}

// The FBX loader forks a sandbox child per file, which is only safe while no
// other thread of the process is busy (io/fbx.h): FBX files are loaded on
// this thread before the parallel stage starts.
bool must_load_serially(const std::string& path) {
  return motion_format_of(path) == MotionFormat::kFbx;
}

// Loads `files` and adds them to `writer` in order; skipped files go to
// `report` and `progress`.
void index_files(IndexWriter& writer, const std::vector<std::string>& files,
                 const JointSelection& selection, const JointMapOverrides& overrides,
                 IndexProgress* progress, IndexBuildReport& report) {
  std::vector<std::optional<IndexedFile>> preloaded(files.size());
  for (std::size_t f = 0; f < files.size(); ++f) {
    if (must_load_serially(files[f])) preloaded[f] = load_one(files[f], selection, overrides);
  }

  const auto consume = [&](IndexedFile& loaded) {
    add_indexed_file(writer, loaded, report, progress);
  };

  std::size_t next = 0;
  const auto tokens =
      static_cast<std::size_t>(std::max(2, 2 * tbb::this_task_arena::max_concurrency()));
  tbb::parallel_pipeline(
      tokens, tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order,
                                                  [&](tbb::flow_control& control) -> std::size_t {
                                                    if (next == files.size()) {
                                                      control.stop();
                                                      return 0;
                                                    }
                                                    return next++;
                                                  }) &
                  tbb::make_filter<std::size_t, std::pair<std::size_t, IndexedFile>>(
                      tbb::filter_mode::parallel,
                      [&](std::size_t f) {
                        if (preloaded[f])
                          return std::pair<std::size_t, IndexedFile>(f, std::move(*preloaded[f]));
                        return std::pair<std::size_t, IndexedFile>(
                            f, load_one(files[f], selection, overrides));
                      }) &
                  tbb::make_filter<std::pair<std::size_t, IndexedFile>, void>(
                      tbb::filter_mode::serial_in_order,
                      [&](std::pair<std::size_t, IndexedFile> item) { consume(item.second); }));
}

[[noreturn]] void throw_nothing_indexed(const IndexBuildReport& report) {
  const SkippedFile& first = report.skipped.front();
  throw Error(first.kind, "no clip could be indexed: all " + std::to_string(report.skipped.size()) +
                              " files were skipped (first: " + first.error + ")");
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

IndexedFile index_motion(const Motion& motion, const std::string& path,
                         const JointSelection& selection, const JointMapOverrides& overrides) {
  IndexedFile out;
  try {
    out.features = extract_clip_features(motion, path, selection, overrides);
    out.arrays = search_summaries(out.features->view());
  } catch (const Error& e) {
    out.features.reset();
    out.failure = SkippedFile{path, e.kind(), e.what()};
  } catch (const std::bad_alloc&) {
    out.features.reset();
    out.failure =
        SkippedFile{path, ErrorKind::kResourceLimit, path + ": out of memory while loading"};
  } catch (const std::exception& e) {
    out.features.reset();
    out.failure = SkippedFile{path, ErrorKind::kInternal, path + ": " + e.what()};
  }
  return out;
}

IndexedFile index_file(const std::string& path, const JointSelection& selection,
                       const JointMapOverrides& overrides) {
  try {
    return index_motion(load_motion(path), path, selection, overrides);
  } catch (const Error& e) {
    return {std::nullopt, {}, SkippedFile{path, e.kind(), e.what()}};
  } catch (const std::bad_alloc&) {
    return {std::nullopt,
            {},
            SkippedFile{path, ErrorKind::kResourceLimit, path + ": out of memory while loading"}};
  } catch (const std::exception& e) {
    return {std::nullopt, {}, SkippedFile{path, ErrorKind::kInternal, path + ": " + e.what()}};
  }
}

void add_indexed_file(IndexWriter& writer, IndexedFile& loaded, IndexBuildReport& report,
                      IndexProgress* progress) {
  if (!loaded.failure) {
    try {
      writer.add(loaded.features->view(), loaded.arrays);
      ++report.clips_added;
    } catch (const Error& e) {
      // A clip that cannot join this library (other joints, bad sizes);
      // write errors end the build.
      if (e.kind() != ErrorKind::kIncompatible && e.kind() != ErrorKind::kCorruptInput) throw;
      loaded.failure = SkippedFile{std::string(loaded.features->source_path), e.kind(), e.what()};
    }
  }
  if (loaded.failure) {
    if (progress != nullptr) progress->skipped(*loaded.failure);
    report.skipped.push_back(std::move(*loaded.failure));
  }
  if (progress != nullptr) progress->advance(1);
}

IndexMetadata index_metadata(const IndexBuildOptions& options) {
  IndexMetadata metadata;
  metadata.joint_selection = options.joints.spec;
  metadata.joint_map = options.joint_map;
  return metadata;
}

std::vector<std::string> collect_motion_files(const std::vector<std::string>& paths,
                                              bool recursive) {
  std::vector<std::pair<std::string, std::string>> files;  // (absolute normal, as spelled)
  for (const std::string& path : paths) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) throw_not_found(path, "no such file or folder");
    if (fs::is_directory(status)) {
      const std::size_t before = files.size();
      bool has_subfolders = false;
      const auto visit = [&](const fs::directory_entry& entry) {
        std::error_code entry_ec;
        if (entry.is_directory(entry_ec)) has_subfolders = true;
        if (entry.is_regular_file(entry_ec) && is_motion_file(entry.path())) {
          files.emplace_back(absolute_normal(entry.path().string()), entry.path().string());
        }
      };
      if (recursive) {
        for (fs::recursive_directory_iterator
                 it(path, fs::directory_options::skip_permission_denied, ec),
             end;
             !ec && it != end; it.increment(ec)) {
          visit(*it);
        }
      } else {
        for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec))
          visit(*it);
      }
      if (ec) throw_not_found(path, "cannot list folder: " + ec.message());
      if (files.size() == before) {
        // Subfolders to read: `recursive` is what resolves it, for a
        // front end to name.
        const bool hint = !recursive && has_subfolders;
        throw Error(ErrorKind::kNotFound,
                    std::string("folder holds no .bvh or .fbx files") +
                        (hint ? " (its subfolders are read only when recursive)" : ""),
                    path, 0, hint ? "recursive" : "");
      }
    } else if (fs::is_regular_file(status)) {
      if (!is_motion_file(path)) throw_unsupported(path, "not a .bvh or .fbx file");
      files.emplace_back(absolute_normal(path), path);
    } else {
      throw_unsupported(path, "neither a file nor a folder");
    }
  }
  // By path; of two spellings of one file, the first given is kept.
  std::stable_sort(files.begin(), files.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  files.erase(std::unique(files.begin(), files.end(),
                          [](const auto& a, const auto& b) { return a.first == b.first; }),
              files.end());
  std::vector<std::string> result;
  result.reserve(files.size());
  for (auto& file : files) result.push_back(std::move(file.second));
  return result;
}

IndexBuildReport build_index(const std::vector<std::string>& paths, const std::string& output,
                             const IndexBuildOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> files = collect_motion_files(paths, options.recursive);
  refuse_overwriting_inputs(output, files);

  IndexBuildReport report;
  report.output = output;
  report.files = files.size();
  IndexWriter writer(output, index_metadata(options));
  if (options.progress != nullptr) options.progress->begin(files.size());
  index_files(writer, files, options.joints, options.joint_map, options.progress, report);
  if (options.progress != nullptr) options.progress->end();
  commit_index(writer, report);
  report.seconds = seconds_since(start);
  return report;
}

void commit_index(IndexWriter& writer, IndexBuildReport& report) {
  if (report.clips_added == 0 && !report.skipped.empty()) throw_nothing_indexed(report);
  report.clip_count = writer.clip_count();
  report.bytes = writer.commit();
}

IndexBuildReport append_to_index(const std::string& library, const std::vector<std::string>& paths,
                                 const std::string& output, const IndexAppendOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const MotionIndex index = MotionIndex::open(library);
  const std::vector<std::string> candidates = collect_motion_files(paths, options.recursive);
  refuse_overwriting_inputs(output, candidates);

  IndexBuildReport report;
  report.output = output;
  report.files = candidates.size();
  std::vector<std::string> files;
  for (const std::string& file : candidates) {
    if (index.find_source(file)) {
      report.duplicates.push_back(file);
    } else {
      files.push_back(file);
    }
  }

  std::error_code same_ec;
  if (files.empty() && fs::equivalent(output, library, same_ec)) {
    // Nothing new: the library stays as it is (not rewritten).
    report.clip_count = index.clip_count();
    report.clips_kept = index.clip_count();
    report.bytes = index.file_size();
    report.seconds = seconds_since(start);
    return report;
  }

  const IndexMetadata& kept = index.metadata();
  IndexMetadata metadata;
  metadata.joint_selection = kept.joint_selection;
  metadata.joint_map = kept.joint_map;
  metadata.joint_labels = kept.joint_labels;
  metadata.take = kept.take;
  metadata.extra = kept.extra;
  IndexWriter writer(output, std::move(metadata));
  if (options.progress != nullptr) options.progress->begin(index.clip_count() + files.size());
  for (std::size_t i = 0; i < index.clip_count(); ++i) {
    writer.add(index.clip(i));  // verified on the way: a corrupted library is refused, not copied
    if (options.progress != nullptr) options.progress->advance(1);
  }
  report.clips_kept = index.clip_count();
  index_files(writer, files, kept.selection(), kept.joint_map, options.progress, report);
  if (options.progress != nullptr) options.progress->end();
  // Files to add of which none could be: an error, and nothing is written.
  if (!files.empty() && report.clips_added == 0) throw_nothing_indexed(report);
  report.clip_count = writer.clip_count();
  report.bytes = writer.commit();
  report.seconds = seconds_since(start);
  return report;
}

}  // namespace motionsim

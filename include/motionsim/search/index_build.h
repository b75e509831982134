#pragma once
// Building a motion library index from BVH and FBX files, and adding files to
// an existing one (`motionsim index build`, `motionsim index add`).
//
// Files are loaded and their features extracted in parallel (oneTBB; the
// thread count is the caller's tbb::global_control), and written in the
// order of collect_motion_files, so the index does not depend on the thread
// count. A file that fails to load, or lacks a selected joint, is skipped
// and reported by name; the others are indexed.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/search/index_writer.h"
#include "motionsim/search/motion_index.h"
#include "motionsim/search/search_summaries.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim {

// Expands files and folders into the motion files to index: a folder
// contributes its .bvh and .fbx files (case-insensitive), and with
// `recursive` those of its subfolders too. Sorted by path, duplicates (same
// absolute, lexically normal path) removed. Throws Error(kNotFound) for a
// path that does not exist or a folder holding no motion file, and
// Error(kUnsupported) for a named file that is not .bvh/.fbx.
std::vector<std::string> collect_motion_files(const std::vector<std::string>& paths,
                                              bool recursive = false);

struct SkippedFile {
  std::string path;
  ErrorKind kind = ErrorKind::kCorruptInput;
  std::string error;  // the one-line error (Error::what(): names the file, and the line for text)
};

// Told how far a build is, and of each file skipped as it happens (so a
// caller can report them even when the build then fails). Called from one
// thread at a time, in file order.
class IndexProgress {
 public:
  virtual ~IndexProgress() = default;
  virtual void begin(std::size_t total) = 0;  // clips to copy + files to index
  virtual void advance(std::size_t steps) = 0;
  virtual void end() = 0;
  virtual void skipped(const SkippedFile& /*file*/) {}
};

struct IndexBuildOptions {
  JointSelection joints;        // --joints
  JointMapOverrides joint_map;  // --joint-map
  bool recursive = false;       // --recursive
  IndexProgress* progress = nullptr;
};

struct IndexBuildReport {
  std::string output;
  std::size_t files = 0;                // motion files considered
  std::size_t clips_kept = 0;           // add: clips carried over from the library
  std::size_t clips_added = 0;          // clips indexed from the files
  std::size_t clip_count = 0;           // clips in the written index
  std::vector<SkippedFile> skipped;     // files that could not be indexed
  std::vector<std::string> duplicates;  // add: files already in the library, left as indexed
  std::uint64_t bytes = 0;              // size of the written index
  double seconds = 0.0;                 // wall time of the whole build
};

// Indexes `paths` (files and folders, see collect_motion_files) into
// `output`, written atomically. Throws Error(kInvalidArgument) when `output` is one of
// the inputs, and an Error when no file could be indexed (the code of the
// first failure; nothing is written).
IndexBuildReport build_index(const std::vector<std::string>& paths, const std::string& output,
                             const IndexBuildOptions& options = {});

// The steps of build_index, for loading the files elsewhere
// (motionsim.distributed loads them on cluster workers): build_index is
// collect_motion_files, index_file for each file (anywhere, in any order),
// then add_indexed_file for each in collect order, then commit_index.
struct IndexedFile {
  std::optional<ClipFeatures> features;  // with the arrays to store, when the file could be indexed
  std::vector<NamedArray> arrays;
  std::optional<SkippedFile> failure;  // otherwise why not (never thrown)
};

// Loads `path` and extracts its features and search summaries.
IndexedFile index_file(const std::string& path, const JointSelection& joints,
                       const JointMapOverrides& joint_map);
// The same for a motion already loaded from `path` (its source path).
IndexedFile index_motion(const Motion& motion, const std::string& path,
                         const JointSelection& joints, const JointMapOverrides& joint_map);
// Appends the file's clip to `writer`, or records it in report.skipped (also
// a clip the writer refuses: other joints than the library's, bad sizes),
// counting it in report.clips_added, as build_index does. Throws what the
// writer throws for a failed write.
void add_indexed_file(IndexWriter& writer, IndexedFile& file, IndexBuildReport& report,
                      IndexProgress* progress = nullptr);
// The last step: throws (writing nothing) when files were given and none
// could be indexed (the code of the first failure), else commits `writer`,
// setting report.clip_count and report.bytes.
void commit_index(IndexWriter& writer, IndexBuildReport& report);
// The metadata build_index starts an index with.
IndexMetadata index_metadata(const IndexBuildOptions& options);

struct IndexAppendOptions {
  bool recursive = false;
  IndexProgress* progress = nullptr;
};

// Writes `output` (which may be `library` itself: the new file is written
// beside it and renamed over it, the old file is never modified) with the
// clips of `library` followed by those of `paths`, indexed with the
// library's joint selection and joint map. Files whose path is already in
// the library are not re-indexed and are listed in `duplicates`. Every
// clip's auxiliary arrays are recomputed by this build's search_summaries.
// When there is nothing new and `output` is `library`, the library is left
// as it is. Throws, writing nothing, when there were files to add and none
// could be (the code of the first failure), when the library cannot be read
// or one of its clips is corrupted, and Error(kInvalidArgument) when `output` is one
// of the motion files.
IndexBuildReport append_to_index(const std::string& library, const std::vector<std::string>& paths,
                                 const std::string& output, const IndexAppendOptions& options = {});

}  // namespace motionsim

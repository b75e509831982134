#pragma once
// The index jobs (`motionsim index build|add|info`, Python's build_index,
// add_to_index and index_info, motionsim.distributed.build_index): their
// requests and checks, runs, reports, JSON documents and text. The index
// itself: motionsim/search/index_build.h and motion_index.h.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "motionsim/jobs/request.h"
#include "motionsim/search/index_build.h"
#include "motionsim/search/motion_index.h"

namespace motionsim {

// ---- index build

struct IndexBuildRequest {
  std::vector<std::string> paths;  // motion files and folders of them
  std::string output;              // the index to write (atomically)
  JointSelection joints;           // default: the paper's eight
  JointMapOverrides joint_map;     // default: built-in names
  bool recursive = false;          // folders' subfolders too
  int threads = 0;                 // 0: all cores; the index does not depend on it
  IndexProgress* progress = nullptr;

  std::vector<RequestProblem> validate() const;
};
// Throws Error(kInvalidArgument) listing the request's problems, else as build_index.
IndexBuildReport run_index_build(const IndexBuildRequest& request);

// ---- index add

struct IndexAddRequest {
  std::string library;             // the index to extend
  std::vector<std::string> paths;  // motion files and folders to add
  std::string output;              // empty: the library is rewritten in place
  bool recursive = false;
  int threads = 0;
  IndexProgress* progress = nullptr;

  std::vector<RequestProblem> validate() const;
};
// Throws Error(kInvalidArgument) listing the request's problems, else as append_to_index.
IndexBuildReport run_index_add(const IndexAddRequest& request);

// `index build|add --json`'s document, indented by `indent` spaces.
std::string index_build_report_json(const IndexBuildReport& report, int indent = 2);
// The summary line for people ("wrote OUT: N clips, ... (R clips/s)").
std::string index_build_report_text(const IndexBuildReport& report);

// ---- index info

struct IndexInfoRequest {
  std::string index;
  bool verify = false;  // check every clip's checksum (reads the whole file)

  std::vector<RequestProblem> validate() const;
};

struct IndexClipInfo {
  std::string name;
  std::string path;
  int frames = 0;
  double fps = 0.0;
  double duration_s = 0.0;  // (frames - 1) / fps
  bool has_euler = false;
  std::vector<std::string> rig_joints;
};

struct IndexInfo {
  std::string index;  // the path as given
  bool verified = false;
  IndexMetadata metadata;
  std::uint64_t bytes = 0;
  int joint_count = 0;
  std::vector<IndexArrayInfo> arrays;
  std::vector<IndexSectionInfo> sections;  // what opening checks, what is checked per clip
  std::vector<IndexClipInfo> clips;
  long long frames = 0;
  double duration_s = 0.0;
  int shortest = 0;  // frames of the shortest and longest clip (0 without clips)
  int longest = 0;
  std::vector<double> rates;  // distinct frame rates, ascending
  std::size_t rig_count = 0;  // distinct rigs
};

IndexInfo run_index_info(const IndexInfoRequest& request);
// `index info --json`'s document (clips always listed).
std::string index_info_json(const IndexInfo& info, int indent = 2);
// `index info`'s text; with `clips`, the table of every clip.
std::string index_info_text(const IndexInfo& info, bool clips);

}  // namespace motionsim

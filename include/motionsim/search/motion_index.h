#pragma once
// Reading a motion library index (`.msidx`, docs/index-format.md): the
// features of many clips in one file, opened by memory mapping.
//
// Opening checks the header (magic, byte order, format version, declared
// size) and the checksums of the small sections (metadata, rigs, array
// table, clip directory, strings, auxiliary directory), and validates every
// directory entry against the file, so nothing a clip view points to can lie
// outside the mapping. Each summary array is verified (all clips' values at
// once) when first read. A clip's data is verified part by
// part (rotations, Euler angles, positions, per-clip auxiliary arrays: each
// has its own checksum) on first access, once: opening a library of 10,000
// clips reads a few megabytes, not the whole file, a search that prunes a
// clip never reads its data, and an angular search hashes the rotations of
// the clips it reads, not their positions or Euler angles.
//
// Every failure is an Error(kCorruptInput) whose path is the index file and
// whose message is one line (for a bad clip: which clip).

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/search/clip_features.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim {

// The format version this build writes and the newest it reads.
// (Version 2: a checksum per part of each clip's data; version 1 files are
// refused with a line saying to rebuild them.)
inline constexpr std::uint32_t kIndexFormatVersion = 2;

// The parts of a clip's data, each verified on its own: a set of these bits.
using ClipParts = unsigned;
inline constexpr ClipParts kClipRotations = 1u << 0;
inline constexpr ClipParts kClipEuler = 1u << 1;
inline constexpr ClipParts kClipPositions = 1u << 2;
inline constexpr ClipParts kClipArrays = 1u << 3;  // the clip's non-summary auxiliary arrays
inline constexpr ClipParts kAllClipParts = 0xfu;

// What a library was built with, stored once per index.
struct IndexMetadata {
  std::uint32_t format_version = kIndexFormatVersion;  // of the file read; set by the writer
  std::string joint_selection = "paper";               // the --joints spec (JointSelection::spec)
  JointMapOverrides joint_map;            // the --joint-map overrides; empty: built-in names
  std::vector<std::string> joint_labels;  // display name per selected joint, in order
  std::string take;                       // --take name; empty: each file's first take
  std::string created_by;                 // e.g. "motionsim 0.1.0"; set by the writer
  std::string created_at;                 // UTC, ISO 8601; set by the writer
  std::string summaries_version;          // search_summaries_version() of the writing build
  // Metadata keys this build does not know, kept so that `index add` carries
  // them over.
  std::map<std::string, std::string> extra;

  JointSelection selection() const { return JointSelection{joint_selection}; }
};

// Where an auxiliary array name is stored.
struct IndexArrayInfo {
  std::string name;
  bool summary = false;     // in the summaries section (verified per array on first read)
  bool contiguous = false;  // summary held by every clip with the same width,
                            // laid out clip after clip (MotionIndex::summary)
  std::size_t width = 0;    // values per clip when contiguous, else 0
};

// One section of the file (docs/index-format.md), in table order.
struct IndexSectionInfo {
  std::string name;  // "metadata", "summaries", "clip data", ...
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
  bool checked_on_open = true;      // false: checked piece by piece when first read
  std::string checked = "on open";  // or "per clip part on first use", "per array on first use"
};

class MotionIndex {
 public:
  // Maps and checks `path`. Throws Error(kCorruptInput) naming `path` for a
  // missing, empty, truncated, corrupted, foreign or future-version file.
  static MotionIndex open(const std::string& path);

  MotionIndex(MotionIndex&&) noexcept;
  MotionIndex& operator=(MotionIndex&&) noexcept;
  ~MotionIndex();

  const std::string& path() const;
  std::uint64_t file_size() const;
  const IndexMetadata& metadata() const;
  std::size_t clip_count() const;
  int joint_count() const;  // selected joints, the same for every clip

  // Clip `i` (< clip_count()), its spans pointing into the mapping and valid
  // while this index lives. Verifies the clip's data checksum on the first
  // access to this clip (thread-safe; later calls do not re-hash); throws
  // Error(kCorruptInput) naming the file and the clip when it does not match.
  ClipView clip(std::size_t i) const;

  // The same view without verifying the clip's data: the directory fields
  // (name, path, fps, frames, joints) are checked on open and safe to read;
  // the feature spans are in bounds but their values are not yet verified.
  // For engines that take all views at once: call verify_clip(i) before
  // reading a clip's arrays.
  ClipView clip_unverified(std::size_t i) const;
  std::vector<ClipView> clips_unverified() const;

  // Verifies the given parts of clip i's data, each once (no-op for a part
  // already verified). Throws as clip(), naming the part.
  void verify_clip(std::size_t i, ClipParts parts = kAllClipParts) const;
  // Verifies every clip (in parallel); throws for the lowest-numbered bad one.
  void verify() const;

  // Auxiliary arrays (search_summaries): the names the index holds, and
  // clip i's array of that name, empty when clip i has none. An array kept
  // beside the clip's features is verified with the clip's other such
  // arrays (the kClipArrays part).
  const std::vector<IndexArrayInfo>& arrays() const;
  // The file's sections: what opening reads and hashes, and what it leaves
  // for first use (`index info` prints them).
  const std::vector<IndexSectionInfo>& sections() const;
  std::optional<std::size_t> array_id(std::string_view name) const;
  std::span<const double> clip_array(std::size_t i, std::size_t array_id) const;
  // Verifies a summary array (all clips' values) once; no-op for other
  // arrays. Throws Error(kCorruptInput) naming the file and the array.
  void verify_summary(std::size_t array_id) const;
  std::span<const double> clip_array(std::size_t i, std::string_view name) const;
  // The same span without verifying it (in bounds, values not yet checked):
  // SearchLibrary verifies before it reads.
  std::span<const double> clip_array_unverified(std::size_t i, std::size_t array_id) const;
  // A contiguous summary: clip_count() * width values, clip i's at
  // [i * width, (i + 1) * width). Empty when `name` is not contiguous.
  std::span<const double> summary(std::string_view name) const;

  // The clip whose stored source path equals `source_path` after making it
  // absolute and lexically normal (as extract_clip_features stores it).
  std::optional<std::size_t> find_source(const std::string& source_path) const;

 private:
  struct Impl;
  explicit MotionIndex(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionsim

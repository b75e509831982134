#pragma once
// Writing a motion library index (docs/index-format.md), clip by clip.
//
// The writer streams: each clip's data goes to a temporary file beside the
// output as it is added, only the small per-clip records stay in memory, and
// commit() writes the directory, the header and renames the file into place.
// A writer destroyed without commit() removes its temporary file, so a failed
// build never leaves a partial index and never touches an existing one.

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "motionsim/search/clip_features.h"
#include "motionsim/search/motion_index.h"
#include "motionsim/search/search_summaries.h"

namespace motionsim {

class IndexWriter {
 public:
  // Starts an index at `path` with `metadata` (format_version, created_by,
  // created_at and summaries_version are filled in by the writer; when
  // joint_labels is empty the first clip's labels are taken). Throws
  // Error(kOutputNotWritable) naming `path` when the temporary file cannot be created.
  IndexWriter(std::string path, IndexMetadata metadata);
  IndexWriter(IndexWriter&&) noexcept;
  IndexWriter& operator=(IndexWriter&&) noexcept;
  ~IndexWriter();

  // Appends a clip with the arrays search_summaries(clip) returns.
  void add(const ClipView& clip);
  // Appends a clip with the given auxiliary arrays. Throws
  // Error(kIncompatible) naming the clip's source path when its joint labels
  // differ from the library's, Error(kCorruptInput) when its arrays do not
  // have the sizes its frame and joint counts imply (or it has no frames, or
  // a non-positive frame rate), Error(kInvalidArgument) for an empty, overlong or
  // repeated array name, and Error(kOutputNotWritable) when writing fails.
  void add(const ClipView& clip, std::span<const NamedArray> arrays);

  std::size_t clip_count() const;
  const IndexMetadata& metadata() const;

  // Finishes the file and renames it to `path`. Returns the file size in
  // bytes. The writer cannot be used afterwards.
  std::uint64_t commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionsim

#pragma once
// The state of an open motionsim index (MotionIndex::Impl) and the small
// types of its reading, shared by the reader's files: index_open.cpp (the
// file, header and section table), index_contents.cpp (the small sections
// and the clip directory), index_verify.cpp (the checksums checked when a
// part is first read) and index_reader.cpp (MotionIndex itself).

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <unordered_map>
#include <unordered_set>

#include "motionsim/core/error.h"
#include "motionsim/core/motion.h"
#include "motionsim/search/motion_index.h"
#include "search/index_format.h"
#include "search/index_hash.h"

namespace motionsim {
namespace detail::index_file {

inline std::string hex64(std::uint64_t value) {
  static const char* digits = "0123456789abcdef";
  std::string out = "0x";
  for (int shift = 60; shift >= 0; shift -= 4) out += digits[(value >> shift) & 0xf];
  return out;
}

inline std::string section_name(std::uint32_t kind) {
  switch (static_cast<SectionKind>(kind)) {
    case SectionKind::kMeta:
      return "metadata";
    case SectionKind::kRigs:
      return "rigs";
    case SectionKind::kArrays:
      return "array table";
    case SectionKind::kClips:
      return "clip directory";
    case SectionKind::kStrings:
      return "strings";
    case SectionKind::kAux:
      return "auxiliary directory";
    case SectionKind::kSummaries:
      return "summaries";
    case SectionKind::kData:
      return "clip data";
  }
  return "section kind " + std::to_string(kind);
}

// The read-only mapping of a whole file.
class Mapping {
 public:
  Mapping() = default;
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
  ~Mapping() {
    if (data_ != nullptr) ::munmap(const_cast<unsigned char*>(data_), size_);
  }
  void map(int fd, std::size_t size) {
    void* address = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (address == MAP_FAILED) throw std::system_error(errno, std::generic_category());
      // Advisory: pages not yet cached are read into the page cache 2 MiB at a
      // time (large folios), which this and every later reader then map 2 MiB
      // at a time, as the writer's 2 MiB pieces are (index_writer_impl.h).
      // Mapped 4 kB page by page, clip data costs about 0.5 ms per MB touched on
      // this project's VM (docs/index-format.md, "Reading cost").
#ifdef MADV_HUGEPAGE
    (void)::madvise(address, size, MADV_HUGEPAGE);
#endif
    data_ = static_cast<const unsigned char*>(address);
    size_ = size;
  }
  const unsigned char* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  const unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
};

struct Range {
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
  bool contains(std::uint64_t offset_in, std::uint64_t size_in) const {
    return offset_in >= offset && size_in <= size && offset_in - offset <= size - size_in;
  }
};

struct Rig {
  std::vector<std::string> names;
  std::vector<EulerOrder> orders;
};

// A validated clip directory entry.
struct ClipEntry {
  std::string_view name;
  std::string_view source_path;
  double fps = 0.0;
  std::uint32_t frame_count = 0;
  std::uint32_t rig = 0;
  bool has_euler = false;
  std::uint64_t data_offset = 0;
  std::uint64_t data_size = 0;
  std::uint64_t part_checksums[kClipParts] = {};
  ClipPartRange parts[kClipParts];     // relative to data_offset
  std::uint64_t euler_offset = 0;      // absolute
  std::uint64_t positions_offset = 0;  // absolute
};

inline const char* const kClipPartNames[kClipParts] = {"rotations", "Euler angles", "positions",
                                                       "auxiliary arrays"};

}  // namespace detail::index_file

struct MotionIndex::Impl {
  std::string path;
  detail::index_file::Mapping mapping;
  std::uint64_t file_size = 0;
  IndexMetadata metadata;
  std::uint64_t clip_count = 0;
  std::uint32_t joint_count = 0;
  detail::index_file::Range strings;
  detail::index_file::Range summaries;
  detail::index_file::Range data;
  detail::index_file::Range aux;
  std::vector<detail::index_file::Rig> rigs;
  std::vector<IndexArrayInfo> arrays;
  std::vector<IndexSectionInfo> sections;
  std::vector<detail::index_file::ClipEntry> clips;
  // Per clip, bit p: part p verified; bit 4 + p: part p's checksum mismatches.
  std::unique_ptr<std::atomic<std::uint8_t>[]> clip_state;
  // Per summary array: where its values lie in SUMMARIES (from its first to
  // the end of its last clip's), their checksum, and 0 unverified / 1
  // verified / 2 mismatch.
  std::vector<detail::index_file::Range> array_extents;
  std::vector<std::uint64_t> array_checksums;
  std::unique_ptr<std::atomic<std::uint8_t>[]> array_state;
  // One hash per array: the threads of a search all ask for the same arrays
  // at once, and the later ones wait for the first one's answer.
  std::unique_ptr<std::once_flag[]> array_once;
  mutable std::once_flag sources_once;
  mutable std::unordered_map<std::string_view, std::size_t> sources;

  const unsigned char* at(std::uint64_t offset) const { return mapping.data() + offset; }

  // Maps the pages of [offset, offset + size) in one call before they are
  // read: faulting a 200 kB clip block in page by page costs several times
  // what hashing it does. Advisory: without MADV_POPULATE_READ (Linux < 5.14)
  // the pages fault in as they are read.
  void prefault(std::uint64_t offset, std::uint64_t size) const {
#ifdef MADV_POPULATE_READ
    const std::uint64_t page = static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
    const std::uint64_t first = offset / page * page;
    if (size == 0) return;
    (void)::madvise(const_cast<unsigned char*>(mapping.data()) + first,
                    static_cast<std::size_t>(offset + size - first), MADV_POPULATE_READ);
#else
    (void)offset;
    (void)size;
#endif
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw Error(ErrorKind::kCorruptInput, message, path);
  }
  [[noreturn]] void corrupted(const std::string& what) const {
    fail("corrupted motionsim index: " + what);
  }

  // `what` names the reference in the error ("a joint label", or with
  // `clip`: "clip 7 name").
  std::string_view string_at(const unsigned char* ref, const char* what,
                             std::uint64_t clip = std::numeric_limits<std::uint64_t>::max()) const {
    const auto offset = detail::load_le<std::uint32_t>(ref);
    const auto length = detail::load_le<std::uint32_t>(ref + 4);
    if (!detail::index_file::Range{0, strings.size}.contains(offset, length)) {
      const std::string owner = clip == std::numeric_limits<std::uint64_t>::max()
                                    ? ""
                                    : "clip " + std::to_string(clip) + " ";
      corrupted(owner + what + " points outside the string table");
    }
    return {reinterpret_cast<const char*>(at(strings.offset + offset)), length};
  }

  void open_file();
  void check_header_and_sections();
  void read_metadata(detail::index_file::Range section);
  void read_rigs(detail::index_file::Range section);
  void read_arrays(detail::index_file::Range section);
  void read_clips(detail::index_file::Range section);
  void check_aux();
  // Hashes the parts of clip i not yet hashed (of `parts`) and records the
  // answers; returns the parts known to mismatch.
  ClipParts check_parts(std::size_t i, ClipParts parts) const;
  void verify_clip(std::size_t i, ClipParts parts) const;
  bool array_matches(std::size_t a) const;
  void verify_array(std::size_t a) const;
  std::string clip_label(std::size_t i) const {
    return "clip " + std::to_string(i) + " '" + std::string(clips[i].name) + "'";
  }
};

}  // namespace motionsim

#pragma once
// The state of an index being written (IndexWriter::Impl) and the small
// types of its writing, shared by the writer's files: index_add.cpp (each
// clip checked and its block streamed), index_commit.cpp (the small sections,
// the header and the rename into place) and index_writer.cpp (IndexWriter).
// The file order is in index_writer.cpp.

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <random>
#include <unordered_map>

#include "motionsim/core/error.h"
#include "motionsim/core/motion.h"
#include "motionsim/search/index_writer.h"
#include "motionsim/version.h"
#include "search/index_format.h"
#include "search/index_hash.h"

namespace motionsim {
namespace detail::index_file_writing {

namespace fs = std::filesystem;

inline constexpr std::uint32_t kWrittenSections = 8;
inline constexpr std::uint64_t kDataStart =
    align_up(kHeaderSize + kWrittenSections * kSectionEntrySize);

// "2024-05-01T12:00:00Z" for now, or for SOURCE_DATE_EPOCH when set (builds
// that must be byte-reproducible).
inline std::string creation_time() {
  std::time_t when = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"); epoch != nullptr && *epoch != '\0') {
    char* end = nullptr;
    const long long seconds = std::strtoll(epoch, &end, 10);
    if (end != nullptr && *end == '\0' && seconds >= 0) when = static_cast<std::time_t>(seconds);
  }
  std::tm utc{};
  gmtime_r(&when, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// The joint map as the META value: `paper_joint,rig_joint` lines.
inline std::string joint_map_csv(const JointMapOverrides& map) {
  std::string csv;
  for (const auto& [paper, rig] : map) csv += paper + "," + rig + "\n";
  return csv;
}

inline bool is_known_meta_key(std::string_view key) {
  return key == kMetaJointSelection || key == kMetaJointMap || key == kMetaTake ||
         key == kMetaCreatedBy || key == kMetaCreatedAt || key == kMetaSummariesVersion;
}

// Interned strings of the STRINGS section.
class StringTable {
 public:
  // Returns the 8-byte reference (offset, length).
  std::pair<std::uint32_t, std::uint32_t> add(std::string_view text, const std::string& path) {
    if (text.size() > 0xffffffffULL || bytes_.size() + text.size() > 0xffffffffULL) {
      throw Error(ErrorKind::kOutputNotWritable,
                  "cannot write output: the string table would exceed 4 GiB", path);
    }
    const auto found = offsets_.find(std::string(text));
    if (found != offsets_.end()) return {found->second, static_cast<std::uint32_t>(text.size())};
    const auto offset = static_cast<std::uint32_t>(bytes_.size());
    bytes_.append(text);
    offsets_.emplace(std::string(text), offset);
    return {offset, static_cast<std::uint32_t>(text.size())};
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  std::unordered_map<std::string, std::uint32_t> offsets_;
};

inline void put_ref(std::vector<unsigned char>& out, std::size_t at,
                    std::pair<std::uint32_t, std::uint32_t> ref) {
  store_le<std::uint32_t>(out.data() + at, ref.first);
  store_le<std::uint32_t>(out.data() + at + 4, ref.second);
}

struct ClipRecord {
  std::pair<std::uint32_t, std::uint32_t> name;
  std::pair<std::uint32_t, std::uint32_t> source_path;
  double fps = 0.0;
  std::uint32_t frame_count = 0;
  std::uint32_t rig = 0;
  std::uint32_t flags = 0;
  std::uint64_t data_offset = 0;
  std::uint64_t data_size = 0;
  std::uint64_t part_checksums[kClipParts] = {};
};

struct ArrayState {
  std::string name;
  bool summary = false;
  // Summary arrays: values per clip (empty: the clip has none), written on
  // commit. Clip arrays: (offset, count) per clip, written with the clip.
  std::vector<std::vector<double>> summary_values;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> clip_entries;
};

}  // namespace detail::index_file_writing

struct IndexWriter::Impl {
  std::string path;
  std::filesystem::path temporary;
  int fd = -1;
  bool finished = false;
  IndexMetadata metadata;
  std::uint64_t position = 0;  // bytes written so far (some held back: write_all)
  detail::index_file_writing::StringTable strings;
  std::map<std::string, std::uint32_t> rig_ids;  // serialized rig -> id
  std::vector<std::vector<unsigned char>> rig_records;
  std::vector<detail::index_file_writing::ClipRecord> clips;
  std::vector<detail::index_file_writing::ArrayState> arrays;
  std::unordered_map<std::string, std::size_t> array_ids;
  std::vector<unsigned char> block;  // reused per clip

  ~Impl() { abandon(); }

  void abandon() {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (!finished && !temporary.empty()) {
      std::error_code ec;
      std::filesystem::remove(temporary, ec);
    }
  }

  [[noreturn]] void output_error(const std::string& reason) const {
    throw Error(ErrorKind::kOutputNotWritable, "cannot write output: " + reason, path);
  }

  // The file is written in pieces that start and end on 2 MiB of the file
  // (the last one excepted): the page cache then holds it in large folios,
  // which a reader's mapping maps 2 MiB at a time. Written a clip block (a
  // few hundred kB) at a time, it sits in 4 kB pages, and a reader pays for
  // each page it touches: on this project's VM about 0.5 ms per MB, most of
  // the clip-reading cost of a one-shot search (docs/index-format.md).
  static constexpr std::uint64_t kWritePiece = std::uint64_t{2} << 20;
  std::vector<unsigned char> pending;  // bytes [flushed, position), under one piece
  std::uint64_t flushed = 0;

  void write_all(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    const std::uint64_t end = position + size;
    const std::uint64_t boundary = end / kWritePiece * kWritePiece;
    if (boundary > flushed) {
      // Up to the first boundary through `pending`, whole pieces straight from
      // `data` (a large section is not copied), the rest held back.
      const std::uint64_t first = (flushed / kWritePiece + 1) * kWritePiece;
      const auto head = static_cast<std::size_t>(first - position);
      pending.insert(pending.end(), p, p + head);
      write_bytes(pending.data(), pending.size());
      pending.clear();
      write_bytes(p + head, static_cast<std::size_t>(boundary - first));
      flushed = boundary;
      p += head + static_cast<std::size_t>(boundary - first);
      size -= head + static_cast<std::size_t>(boundary - first);
    }
    pending.insert(pending.end(), p, p + size);
    position = end;
  }

  // Writes what write_all holds back (before the header is written in place).
  void flush() {
    write_bytes(pending.data(), pending.size());
    flushed += pending.size();
    pending.clear();
  }

  void write_bytes(const unsigned char* p, std::size_t size) {
    while (size > 0) {
      const ssize_t n = ::write(fd, p, size);
      if (n < 0) {
        if (errno == EINTR) continue;
        output_error(std::strerror(errno));
      }
      p += n;
      size -= static_cast<std::size_t>(n);
    }
  }

  void pad_to(std::uint64_t offset) {
    static const unsigned char zeros[detail::kAlignment] = {};
    while (position < offset)
      write_all(zeros, static_cast<std::size_t>(
                           std::min<std::uint64_t>(offset - position, detail::kAlignment)));
  }

  // Writes one small section at the next aligned position; returns its table entry values.
  struct SectionEntry {
    detail::SectionKind kind;
    std::uint64_t offset = 0;
    std::uint64_t size = 0;
    std::uint64_t checksum = 0;
  };
  SectionEntry write_section(detail::SectionKind kind, const void* data, std::size_t size) {
    pad_to(detail::align_up(position));
    SectionEntry entry{kind, position, size, detail::xxhash64(data, size)};
    write_all(data, size);
    return entry;
  }

  std::uint32_t rig_of(const ClipView& clip) {
    std::string key;
    for (std::size_t j = 0; j < clip.rig_joint_names.size(); ++j) {
      key += clip.rig_joint_names[j];
      key += '\0';
      key += static_cast<char>(clip.euler_orders[j]);
    }
    const auto found = rig_ids.find(key);
    if (found != rig_ids.end()) return found->second;
    const std::size_t joints = clip.rig_joint_names.size();
    std::vector<unsigned char> record(joints * detail::kStringRefSize + detail::align_up(joints, 8),
                                      0);
    for (std::size_t j = 0; j < joints; ++j) {
      detail::index_file_writing::put_ref(record, j * detail::kStringRefSize,
                                          strings.add(clip.rig_joint_names[j], path));
      record[joints * detail::kStringRefSize + j] =
          static_cast<unsigned char>(clip.euler_orders[j]);
    }
    const auto id = static_cast<std::uint32_t>(rig_records.size());
    rig_records.push_back(std::move(record));
    rig_ids.emplace(std::move(key), id);
    return id;
  }

  void validate(const ClipView& clip, std::span<const NamedArray> named) const;
  void add(const ClipView& clip, std::span<const NamedArray> named);
  std::uint64_t commit();
};

}  // namespace motionsim

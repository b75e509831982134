// MotionIndex: maps a .msidx file and checks it (docs/index-format.md).
//
// Order of the checks on open, so that each kind of bad file gets the error
// that helps most: existence and size, magic, byte order, format version (a
// future version is named even when the rest would not parse), declared size
// (truncation), header checksum, section table, section checksums, then the
// contents of every small section and every directory entry. Nothing is read
// through a count or offset before it has been checked against the file.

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

using namespace detail;

namespace {

std::string hex64(std::uint64_t value) {
  static const char* digits = "0123456789abcdef";
  std::string out = "0x";
  for (int shift = 60; shift >= 0; shift -= 4) out += digits[(value >> shift) & 0xf];
  return out;
}

std::string section_name(std::uint32_t kind) {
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

const char* const kClipPartNames[kClipParts] = {"rotations", "Euler angles", "positions",
                                                "auxiliary arrays"};

}  // namespace

struct MotionIndex::Impl {
  std::string path;
  Mapping mapping;
  std::uint64_t file_size = 0;
  IndexMetadata metadata;
  std::uint64_t clip_count = 0;
  std::uint32_t joint_count = 0;
  Range strings;
  Range summaries;
  Range data;
  Range aux;
  std::vector<Rig> rigs;
  std::vector<IndexArrayInfo> arrays;
  std::vector<IndexSectionInfo> sections;
  std::vector<ClipEntry> clips;
  // Per clip, bit p: part p verified; bit 4 + p: part p's checksum mismatches.
  std::unique_ptr<std::atomic<std::uint8_t>[]> clip_state;
  // Per summary array: where its values lie in SUMMARIES (from its first to
  // the end of its last clip's), their checksum, and 0 unverified / 1
  // verified / 2 mismatch.
  std::vector<Range> array_extents;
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
    const auto offset = load_le<std::uint32_t>(ref);
    const auto length = load_le<std::uint32_t>(ref + 4);
    if (!Range{0, strings.size}.contains(offset, length)) {
      const std::string owner = clip == std::numeric_limits<std::uint64_t>::max()
                                    ? ""
                                    : "clip " + std::to_string(clip) + " ";
      corrupted(owner + what + " points outside the string table");
    }
    return {reinterpret_cast<const char*>(at(strings.offset + offset)), length};
  }

  void open_file();
  void check_header_and_sections();
  void read_metadata(Range section);
  void read_rigs(Range section);
  void read_arrays(Range section);
  void read_clips(Range section);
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

void MotionIndex::Impl::open_file() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw_not_found(path, "no such file");
  if (fs::is_directory(status)) fail("is a directory, not a motionsim index");
  // Before opening: opening a FIFO would block until someone writes to it.
  if (!fs::is_regular_file(status)) fail("not a regular file, not a motionsim index");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(std::string("cannot open: ") + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    fail("not a regular file, not a motionsim index");
  }
  file_size = static_cast<std::uint64_t>(info.st_size);
  if (file_size == 0) {
    ::close(fd);
    fail("empty file (0 bytes), not a motionsim index");
  }
  try {
    mapping.map(fd, static_cast<std::size_t>(file_size));
  } catch (const std::system_error& e) {
    ::close(fd);
    fail(std::string("cannot map file: ") + e.what());
  }
  ::close(fd);  // the mapping keeps the file
}

void MotionIndex::Impl::check_header_and_sections() {
  if constexpr (!kHostIsLittleEndian) {
    fail(
        "this build runs on a big-endian machine; motionsim indexes are little-endian and read by "
        "mapping");
  }
  const unsigned char* bytes = mapping.data();
  const std::size_t magic_seen = std::min<std::uint64_t>(file_size, sizeof kIndexMagic);
  if (std::memcmp(bytes, kIndexMagic, magic_seen) != 0)
    fail("not a motionsim index (no .msidx signature)");
  if (file_size < kHeaderSize) {
    fail("truncated motionsim index: " + std::to_string(file_size) +
         " bytes, the header alone needs " + std::to_string(kHeaderSize));
  }
  const auto byte_order = load_le<std::uint32_t>(bytes + kHeaderByteOrder);
  if (byte_order == 0x04030201u) {
    throw_unsupported(
        path,
        "motionsim index in big-endian byte order; this build reads little-endian indexes only");
  }
  if (byte_order != kByteOrderMark)
    corrupted("byte-order mark is " + hex64(byte_order) + ", not 0x01020304");
  const auto version = load_le<std::uint32_t>(bytes + kHeaderVersion);
  if (version > kIndexFormatVersion) {
    throw_unsupported(path, "motionsim index format version " + std::to_string(version) +
                                "; this build reads version " +
                                std::to_string(kIndexFormatVersion) +
                                " (a newer motionsim wrote it)");
  }
  if (version == 0) corrupted("format version 0");
  if (version < kIndexFormatVersion) {
    fail("motionsim index format version " + std::to_string(version) +
         ", which this build no longer reads (it reads version " +
         std::to_string(kIndexFormatVersion) +
         "); rebuild it from its source files with `motionsim index build`");
  }
  metadata.format_version = version;
  const auto declared_size = load_le<std::uint64_t>(bytes + kHeaderFileSize);
  const auto truncated = [&] {
    fail("truncated motionsim index: " + std::to_string(file_size) + " bytes of the " +
         std::to_string(declared_size) + " its header declares");
  };
  const auto header_size = load_le<std::uint32_t>(bytes + kHeaderHeaderSize);
  const auto section_count = load_le<std::uint32_t>(bytes + kHeaderSectionCount);
  if (header_size != kHeaderSize)
    corrupted("header size " + std::to_string(header_size) + ", expected 64");
  if (section_count == 0 || section_count > kMaxSections) {
    corrupted("section count " + std::to_string(section_count) + " (1 to 64 allowed)");
  }
  const std::uint64_t table_end = kHeaderSize + std::uint64_t{section_count} * kSectionEntrySize;
  if (table_end > file_size) {
    if (declared_size > file_size) truncated();
    corrupted("section table runs past the end of the file");
  }
  {
    // The header checksum covers header and section table, its own field
    // read as zero.
    std::vector<unsigned char> preamble(bytes, bytes + table_end);
    std::memset(preamble.data() + kHeaderChecksum, 0, 8);
    const std::uint64_t expected = load_le<std::uint64_t>(bytes + kHeaderChecksum);
    if (xxhash64(preamble.data(), preamble.size()) != expected)
      corrupted("header checksum mismatch");
  }
  if (declared_size > file_size) truncated();
  if (declared_size < file_size) {
    corrupted(std::to_string(file_size) + " bytes, but its header declares " +
              std::to_string(declared_size));
  }
  if (load_le<std::uint32_t>(bytes + kHeaderFlags) != 0 ||
      load_le<std::uint64_t>(bytes + kHeaderReserved) != 0) {
    corrupted("reserved header fields are not zero");
  }
  clip_count = load_le<std::uint64_t>(bytes + kHeaderClipCount);
  joint_count = load_le<std::uint32_t>(bytes + kHeaderJointCount);
  if (joint_count == 0 || joint_count > kMaxJointCount)
    corrupted("joint count " + std::to_string(joint_count));

  Range known[kKnownSectionKinds + 1];
  bool seen[kKnownSectionKinds + 1] = {};
  std::vector<Range> all;
  for (std::uint32_t s = 0; s < section_count; ++s) {
    const unsigned char* entry = bytes + kHeaderSize + std::size_t{s} * kSectionEntrySize;
    const auto kind = load_le<std::uint32_t>(entry + kSectionKind);
    const Range range{load_le<std::uint64_t>(entry + kSectionOffset),
                      load_le<std::uint64_t>(entry + kSectionSize)};
    const auto checksum = load_le<std::uint64_t>(entry + kSectionChecksum);
    const std::string name = section_name(kind);
    if (kind == 0) corrupted("section kind 0");
    if (load_le<std::uint32_t>(entry + kSectionFlags) != 0)
      corrupted(name + " section has non-zero flags");
    if (range.offset % kAlignment != 0) corrupted(name + " section is not 64-byte aligned");
    if (range.offset < table_end || !Range{0, file_size}.contains(range.offset, range.size)) {
      corrupted(name + " section lies outside the file");
    }
    if (kind <= kKnownSectionKinds) {
      if (seen[kind]) corrupted("two " + name + " sections");
      seen[kind] = true;
      known[kind] = range;
    }
    all.push_back(range);
    const bool lazy = static_cast<SectionKind>(kind) == SectionKind::kData ||
                      static_cast<SectionKind>(kind) == SectionKind::kSummaries;
    sections.push_back({name, range.offset, range.size, !lazy,
                        static_cast<SectionKind>(kind) == SectionKind::kData
                            ? "per clip part on first use"
                            : (lazy ? "per array on first use" : "on open")});
    if (lazy) {
      // Clip blocks carry their own checksums in the clip directory, summary
      // arrays theirs in the array table (verified on first access).
      if (checksum != 0) corrupted(name + " section checksum field is not zero");
    } else {
      prefault(range.offset, range.size);  // one call, not a fault per page
      if (xxhash64(at(range.offset), range.size) != checksum)
        corrupted(name + " section checksum mismatch");
    }
  }
  std::sort(all.begin(), all.end(),
            [](const Range& a, const Range& b) { return a.offset < b.offset; });
  // Sections must not overlap, and the bytes between them (alignment
  // padding) must be zero: then every byte of the file is covered by a
  // checksum or by this check.
  std::uint64_t covered_to = table_end;
  const auto check_gap = [&](std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t b = from; b < to; ++b) {
      if (bytes[b] != 0)
        corrupted("non-zero byte at offset " + std::to_string(b) + " between sections");
    }
  };
  for (const Range& range : all) {
    if (range.offset < covered_to) corrupted("sections overlap");
    check_gap(covered_to, range.offset);
    covered_to = range.offset + range.size;
  }
  check_gap(covered_to, file_size);
  for (std::uint32_t kind = 1; kind <= kKnownSectionKinds; ++kind) {
    if (!seen[kind]) corrupted("no " + section_name(kind) + " section");
  }
  strings = known[static_cast<int>(SectionKind::kStrings)];
  if (strings.size > 0xffffffffULL) corrupted("string table larger than 4 GiB");
  summaries = known[static_cast<int>(SectionKind::kSummaries)];
  data = known[static_cast<int>(SectionKind::kData)];
  aux = known[static_cast<int>(SectionKind::kAux)];
  read_metadata(known[static_cast<int>(SectionKind::kMeta)]);
  read_rigs(known[static_cast<int>(SectionKind::kRigs)]);
  read_arrays(known[static_cast<int>(SectionKind::kArrays)]);
  read_clips(known[static_cast<int>(SectionKind::kClips)]);
  check_aux();
}

void MotionIndex::Impl::read_metadata(Range section) {
  if (section.size < 8) corrupted("metadata section too short");
  const unsigned char* p = at(section.offset);
  const auto count = load_le<std::uint64_t>(p);
  if (count > (section.size - 8) / (2 * kStringRefSize))
    corrupted("metadata entry count exceeds its section");
  if (section.size != 8 + count * 2 * kStringRefSize)
    corrupted("metadata section size does not match its entries");
  std::unordered_set<std::string_view> keys;
  bool has_selection = false;
  for (std::uint64_t e = 0; e < count; ++e) {
    const unsigned char* entry = p + 8 + e * 2 * kStringRefSize;
    const std::string_view key = string_at(entry, "a metadata key");
    const std::string_view value = string_at(entry + kStringRefSize, "a metadata value");
    if (!keys.insert(key).second)
      corrupted("metadata key '" + std::string(key) + "' appears twice");
    if (key == kMetaJointSelection) {
      metadata.joint_selection = value;
      has_selection = !value.empty();
    } else if (key == kMetaJointMap) {
      try {
        metadata.joint_map = parse_joint_map_csv(value, "joint_map");
      } catch (const Error& error) {
        corrupted("metadata joint_map does not parse (" + std::string(error.what()) + ")");
      }
    } else if (key == kMetaTake) {
      metadata.take = value;
    } else if (key == kMetaCreatedBy) {
      metadata.created_by = value;
    } else if (key == kMetaCreatedAt) {
      metadata.created_at = value;
    } else if (key == kMetaSummariesVersion) {
      metadata.summaries_version = value;
    } else {
      metadata.extra.emplace(std::string(key), std::string(value));
    }
  }
  if (!has_selection) corrupted("metadata has no joint_selection");
}

void MotionIndex::Impl::read_rigs(Range section) {
  const std::uint64_t labels_bytes = std::uint64_t{joint_count} * kStringRefSize;
  if (section.size < labels_bytes + 8)
    corrupted("rigs section too short for " + std::to_string(joint_count) + " joints");
  const unsigned char* p = at(section.offset);
  for (std::uint32_t j = 0; j < joint_count; ++j) {
    metadata.joint_labels.emplace_back(
        string_at(p + std::size_t{j} * kStringRefSize, "a joint label"));
  }
  const auto rig_count = load_le<std::uint64_t>(p + labels_bytes);
  const std::uint64_t record = labels_bytes + align_up(joint_count, 8);
  const std::uint64_t room = section.size - labels_bytes - 8;
  if (rig_count > room / record || room != rig_count * record)
    corrupted("rigs section size does not match its rigs");
  rigs.resize(static_cast<std::size_t>(rig_count));
  for (std::uint64_t r = 0; r < rig_count; ++r) {
    const unsigned char* rig = p + labels_bytes + 8 + r * record;
    Rig& out = rigs[static_cast<std::size_t>(r)];
    out.names.reserve(joint_count);
    out.orders.reserve(joint_count);
    for (std::uint32_t j = 0; j < joint_count; ++j) {
      out.names.emplace_back(string_at(rig + std::size_t{j} * kStringRefSize, "a rig joint name"));
      const std::uint8_t code = rig[labels_bytes + j];
      if (code >= kEulerOrderCodes)
        corrupted("rig " + std::to_string(r) + " has Euler order code " + std::to_string(code));
      out.orders.push_back(static_cast<EulerOrder>(code));
    }
  }
}

void MotionIndex::Impl::read_arrays(Range section) {
  if (section.size < 8) corrupted("array table too short");
  const unsigned char* p = at(section.offset);
  const auto count = load_le<std::uint64_t>(p);
  if (count > (section.size - 8) / kArrayRecordSize ||
      section.size != 8 + count * kArrayRecordSize) {
    corrupted("array table size does not match its entries");
  }
  std::unordered_set<std::string_view> names;
  for (std::uint64_t a = 0; a < count; ++a) {
    const unsigned char* record = p + 8 + a * kArrayRecordSize;
    const std::string_view name = string_at(record + kArrayName, "an array name");
    const auto flags = load_le<std::uint32_t>(record + kArrayFlags);
    const auto width = load_le<std::uint64_t>(record + kArrayWidth);
    if (name.empty() || name.size() > kMaxArrayNameBytes)
      corrupted("array name of " + std::to_string(name.size()) + " bytes");
    if (!names.insert(name).second) corrupted("array '" + std::string(name) + "' listed twice");
    if ((flags & ~(kArraySummary | kArrayContiguous)) != 0 ||
        load_le<std::uint32_t>(record + kArrayReserved) != 0) {
      corrupted("array '" + std::string(name) + "' has unknown flags");
    }
    IndexArrayInfo info;
    info.name = name;
    info.summary = (flags & kArraySummary) != 0;
    info.contiguous = (flags & kArrayContiguous) != 0;
    if (info.contiguous && !info.summary)
      corrupted("array '" + info.name + "' is contiguous but not a summary");
    if (info.contiguous != (width != 0))
      corrupted("array '" + info.name + "' has a width that does not match its flags");
    if (width > summaries.size / sizeof(double))
      corrupted("array '" + info.name + "' is wider than the summaries");
    info.width = static_cast<std::size_t>(width);
    const auto checksum = load_le<std::uint64_t>(record + kArrayChecksum);
    if (!info.summary && checksum != 0)
      corrupted("array '" + info.name + "' is not a summary but has a checksum");
    array_checksums.push_back(checksum);
    arrays.push_back(std::move(info));
  }
}

void MotionIndex::Impl::read_clips(Range section) {
  if (clip_count > section.size / kClipRecordSize || section.size != clip_count * kClipRecordSize) {
    corrupted("clip directory size does not match the clip count " + std::to_string(clip_count));
  }
  clips.resize(static_cast<std::size_t>(clip_count));
  for (std::uint64_t i = 0; i < clip_count; ++i) {
    const unsigned char* record = at(section.offset + i * kClipRecordSize);
    ClipEntry& clip = clips[static_cast<std::size_t>(i)];
    // Messages are built only on failure: this loop runs once per clip on every open.
    const auto which = [i] { return "clip " + std::to_string(i); };
    clip.name = string_at(record + kClipName, "name", i);
    clip.source_path = string_at(record + kClipSourcePath, "path", i);
    clip.fps = load_le<double>(record + kClipFps);
    clip.frame_count = load_le<std::uint32_t>(record + kClipFrameCount);
    clip.rig = load_le<std::uint32_t>(record + kClipRig);
    const auto flags = load_le<std::uint32_t>(record + kClipFlags);
    clip.data_offset = load_le<std::uint64_t>(record + kClipDataOffset);
    clip.data_size = load_le<std::uint64_t>(record + kClipDataSize);
    for (int p = 0; p < kClipParts; ++p) {
      clip.part_checksums[p] = load_le<std::uint64_t>(record + kClipPartChecksums + 8 * p);
    }
    if (!(std::isfinite(clip.fps) && clip.fps > 0.0))
      corrupted(which() + " frame rate is not a positive number");
    if (clip.frame_count == 0 || clip.frame_count > kMaxFrameCount) {
      corrupted(which() + " frame count " + std::to_string(clip.frame_count));
    }
    const std::uint64_t samples = std::uint64_t{clip.frame_count} * joint_count;
    if (samples > static_cast<std::uint64_t>(kMaxMotionSamples))
      corrupted(which() + " is too large (frames x joints)");
    if (clip.rig >= rigs.size())
      corrupted(which() + " names rig " + std::to_string(clip.rig) + " of " +
                std::to_string(rigs.size()));
    if ((flags & ~kClipHasEuler) != 0 || load_le<std::uint32_t>(record + kClipReserved) != 0 ||
        load_le<std::uint64_t>(record + kClipReserved2) != 0) {
      corrupted(which() + " has unknown flags");
    }
    clip.has_euler = (flags & kClipHasEuler) != 0;
    if (clip.data_offset % kAlignment != 0) corrupted(which() + " data is not 64-byte aligned");
    if (!data.contains(clip.data_offset, clip.data_size))
      corrupted(which() + " data lies outside the clip data section");
    const ClipBlockLayout layout = clip_block_layout(samples, clip.has_euler);
    if (clip.data_size < layout.end)
      corrupted(which() + " data block is smaller than its features");
    if (clip.data_size % kAlignment != 0)
      corrupted(which() + " data block size is not a multiple of 64");
    for (int p = 0; p < kClipParts; ++p) clip.parts[p] = clip_part_range(layout, clip.data_size, p);
    clip.euler_offset = clip.data_offset + layout.euler_at;
    clip.positions_offset = clip.data_offset + layout.positions_at;
  }
}

void MotionIndex::Impl::check_aux() {
  const std::uint64_t array_count = arrays.size();
  if (array_count != 0 && clip_count > aux.size / (array_count * kAuxEntrySize)) {
    corrupted("auxiliary directory smaller than clips x arrays");
  }
  if (aux.size != clip_count * array_count * kAuxEntrySize)
    corrupted("auxiliary directory size does not match clips x arrays");
  std::vector<std::uint64_t> base(arrays.size(), 0);
  array_extents.assign(arrays.size(), Range{});
  std::vector<std::uint64_t> extent_end(arrays.size(), 0);
  for (std::uint64_t i = 0; i < clip_count; ++i) {
    const ClipEntry& clip = clips[static_cast<std::size_t>(i)];
    for (std::uint64_t a = 0; a < array_count; ++a) {
      const unsigned char* entry = at(aux.offset + (i * array_count + a) * kAuxEntrySize);
      const auto offset = load_le<std::uint64_t>(entry);
      const auto count = load_le<std::uint64_t>(entry + 8);
      const IndexArrayInfo& info = arrays[static_cast<std::size_t>(a)];
      const auto which = [&] { return "clip " + std::to_string(i) + " array '" + info.name + "'"; };
      if (count == 0) {
        if (offset != 0) corrupted(which() + " is empty but has an offset");
        if (info.contiguous) corrupted(which() + " is missing from a contiguous summary");
        continue;
      }
      if (offset % sizeof(double) != 0) corrupted(which() + " is not 8-byte aligned");
      if (count > file_size / sizeof(double)) corrupted(which() + " is larger than the file");
      // A per-clip array lies in the block's arrays part, whose checksum covers it.
      const ClipPartRange& part = clip.parts[3];
      const Range home = info.summary ? summaries : Range{clip.data_offset + part.at, part.size};
      if (!home.contains(offset, count * sizeof(double))) {
        corrupted(which() + " lies outside " +
                  (info.summary ? "the summaries section" : "the clip's auxiliary arrays"));
      }
      if (info.summary) {
        Range& extent = array_extents[static_cast<std::size_t>(a)];
        std::uint64_t& end = extent_end[static_cast<std::size_t>(a)];
        if (end == 0 || offset < extent.offset) extent.offset = offset;
        end = std::max(end, offset + count * sizeof(double));
        extent.size = end - extent.offset;
      }
      if (info.contiguous) {
        if (i == 0) base[a] = offset;
        if (count != info.width || offset != base[a] + i * info.width * sizeof(double)) {
          corrupted(which() + " breaks the contiguous layout of its summary");
        }
      }
    }
  }
  // Summary arrays do not overlap, and every byte of SUMMARIES outside them
  // (alignment padding) is zero: then each byte is covered by an array's
  // checksum or by this check.
  std::vector<Range> extents;
  for (std::size_t a = 0; a < arrays.size(); ++a) {
    if (arrays[a].summary && array_extents[a].size > 0) extents.push_back(array_extents[a]);
  }
  std::sort(extents.begin(), extents.end(),
            [](const Range& x, const Range& y) { return x.offset < y.offset; });
  std::uint64_t covered = summaries.offset;
  const auto check_zero = [&](std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t b = from; b < to; ++b) {
      if (*at(b) != 0)
        corrupted("non-zero byte at offset " + std::to_string(b) + " between summary arrays");
    }
  };
  for (const Range& extent : extents) {
    if (extent.offset < covered) corrupted("summary arrays overlap");
    check_zero(covered, extent.offset);
    covered = extent.offset + extent.size;
  }
  check_zero(covered, summaries.offset + summaries.size);
  array_state = std::make_unique<std::atomic<std::uint8_t>[]>(arrays.size());
  for (std::size_t a = 0; a < arrays.size(); ++a)
    array_state[a].store(0, std::memory_order_relaxed);
  array_once = std::make_unique<std::once_flag[]>(arrays.size());
}

bool MotionIndex::Impl::array_matches(std::size_t a) const {
  const Range& extent = array_extents[a];
  prefault(extent.offset, extent.size);
  return xxhash64(at(extent.offset), static_cast<std::size_t>(extent.size)) == array_checksums[a];
}

void MotionIndex::Impl::verify_array(std::size_t a) const {
  std::atomic<std::uint8_t>& state = array_state[a];
  std::uint8_t known = state.load(std::memory_order_acquire);
  if (known == 0) {
    std::call_once(array_once[a],
                   [&] { state.store(array_matches(a) ? 1 : 2, std::memory_order_release); });
    known = state.load(std::memory_order_acquire);
  }
  if (known == 2) corrupted("summary array '" + arrays[a].name + "' checksum mismatch");
}

ClipParts MotionIndex::Impl::check_parts(std::size_t i, ClipParts parts) const {
  const ClipEntry& clip = clips[i];
  std::atomic<std::uint8_t>& state = clip_state[i];
  std::uint8_t known = state.load(std::memory_order_acquire);
  const ClipParts todo = parts & ~(known | (known >> 4)) & kAllClipParts;
  if (todo != 0) {
    // Adjacent parts are mapped in one call (prefault), then hashed one by one.
    std::uint64_t first = clip.data_size, last = 0;
    for (int p = 0; p < kClipParts; ++p) {
      if ((todo & (1u << p)) == 0 || clip.parts[p].size == 0) continue;
      first = std::min(first, clip.parts[p].at);
      last = std::max(last, clip.parts[p].at + clip.parts[p].size);
    }
    if (first < last) prefault(clip.data_offset + first, last - first);
    std::uint8_t answers = 0;
    for (int p = 0; p < kClipParts; ++p) {
      if ((todo & (1u << p)) == 0) continue;
      const ClipPartRange& part = clip.parts[p];
      const bool matches = xxhash64(at(clip.data_offset + part.at),
                                    static_cast<std::size_t>(part.size)) == clip.part_checksums[p];
      answers |= static_cast<std::uint8_t>(matches ? 1u << p : 1u << (4 + p));
    }
    // Two threads may hash the same part at once; both record the same answer.
    known = state.fetch_or(answers, std::memory_order_acq_rel) | answers;
  }
  return (known >> 4) & parts;
}

void MotionIndex::Impl::verify_clip(std::size_t i, ClipParts parts) const {
  const ClipParts bad = check_parts(i, parts);
  if (bad == 0) return;
  std::string which;
  for (int p = 0; p < kClipParts; ++p) {
    if ((bad & (1u << p)) != 0)
      which += (which.empty() ? "" : ", ") + std::string(kClipPartNames[p]);
  }
  corrupted(clip_label(i) + " data checksum mismatch (" + which + ")");
}

// ---- MotionIndex ----------------------------------------------------------------

MotionIndex::MotionIndex(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MotionIndex::MotionIndex(MotionIndex&&) noexcept = default;
MotionIndex& MotionIndex::operator=(MotionIndex&&) noexcept = default;
MotionIndex::~MotionIndex() = default;

MotionIndex MotionIndex::open(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->open_file();
  impl->check_header_and_sections();
  impl->clip_state = std::make_unique<std::atomic<std::uint8_t>[]>(impl->clips.size());
  for (std::size_t i = 0; i < impl->clips.size(); ++i)
    impl->clip_state[i].store(0, std::memory_order_relaxed);
  return MotionIndex(std::move(impl));
}

const std::string& MotionIndex::path() const { return impl_->path; }
std::uint64_t MotionIndex::file_size() const { return impl_->file_size; }
const IndexMetadata& MotionIndex::metadata() const { return impl_->metadata; }
std::size_t MotionIndex::clip_count() const { return impl_->clips.size(); }
int MotionIndex::joint_count() const { return static_cast<int>(impl_->joint_count); }

ClipView MotionIndex::clip_unverified(std::size_t i) const {
  const Impl& impl = *impl_;
  const ClipEntry& clip = impl.clips.at(i);
  const Rig& rig = impl.rigs[clip.rig];
  const std::size_t samples = std::size_t{clip.frame_count} * impl.joint_count;
  auto doubles = [&](std::uint64_t offset) {
    return reinterpret_cast<const double*>(impl.at(offset));
  };
  ClipView view;
  view.name = clip.name;
  view.source_path = clip.source_path;
  view.fps = clip.fps;
  view.frame_count = static_cast<int>(clip.frame_count);
  view.joint_count = static_cast<int>(impl.joint_count);
  view.joint_labels = impl.metadata.joint_labels;
  view.rig_joint_names = rig.names;
  view.euler_orders = rig.orders;
  view.rotations = {doubles(clip.data_offset), samples * 4};
  if (clip.has_euler) view.euler_deg = {doubles(clip.euler_offset), samples * 3};
  view.positions = {doubles(clip.positions_offset), samples * 3};
  return view;
}

std::vector<ClipView> MotionIndex::clips_unverified() const {
  std::vector<ClipView> views;
  views.reserve(clip_count());
  for (std::size_t i = 0; i < clip_count(); ++i) views.push_back(clip_unverified(i));
  return views;
}

ClipView MotionIndex::clip(std::size_t i) const {
  ClipView view = clip_unverified(i);  // bounds-checks i
  impl_->verify_clip(i, kAllClipParts);
  return view;
}

void MotionIndex::verify_clip(std::size_t i, ClipParts parts) const {
  (void)impl_->clips.at(i);
  impl_->verify_clip(i, parts);
}

void MotionIndex::verify() const {
  for (std::size_t a = 0; a < impl_->arrays.size(); ++a) {
    if (impl_->arrays[a].summary) impl_->verify_array(a);
  }
  const std::size_t count = clip_count();
  std::atomic<std::size_t> first_bad{count};
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t i) {
    if (impl_->check_parts(i, kAllClipParts) != 0) {
      std::size_t seen = first_bad.load();
      while (i < seen && !first_bad.compare_exchange_weak(seen, i)) {
      }
    }
  });
  if (first_bad.load() < count) impl_->verify_clip(first_bad.load(), kAllClipParts);
}

const std::vector<IndexArrayInfo>& MotionIndex::arrays() const { return impl_->arrays; }

const std::vector<IndexSectionInfo>& MotionIndex::sections() const { return impl_->sections; }

std::optional<std::size_t> MotionIndex::array_id(std::string_view name) const {
  for (std::size_t a = 0; a < impl_->arrays.size(); ++a) {
    if (impl_->arrays[a].name == name) return a;
  }
  return std::nullopt;
}

std::span<const double> MotionIndex::clip_array(std::size_t i, std::size_t array_id) const {
  const std::span<const double> values = clip_array_unverified(i, array_id);
  if (values.empty()) return values;
  if (impl_->arrays[array_id].summary) {
    impl_->verify_array(array_id);
  } else {
    impl_->verify_clip(i, kClipArrays);
  }
  return values;
}

void MotionIndex::verify_summary(std::size_t array_id) const {
  if (impl_->arrays.at(array_id).summary) impl_->verify_array(array_id);
}

std::span<const double> MotionIndex::clip_array_unverified(std::size_t i,
                                                           std::size_t array_id) const {
  const Impl& impl = *impl_;
  (void)impl.clips.at(i);
  (void)impl.arrays.at(array_id);
  const unsigned char* entry =
      impl.at(impl.aux.offset + (i * impl.arrays.size() + array_id) * kAuxEntrySize);
  const auto offset = load_le<std::uint64_t>(entry);
  const auto count = load_le<std::uint64_t>(entry + 8);
  if (count == 0) return {};
  return {reinterpret_cast<const double*>(impl.at(offset)), static_cast<std::size_t>(count)};
}

std::span<const double> MotionIndex::clip_array(std::size_t i, std::string_view name) const {
  const std::optional<std::size_t> id = array_id(name);
  if (!id) {
    (void)impl_->clips.at(i);
    return {};
  }
  return clip_array(i, *id);
}

std::span<const double> MotionIndex::summary(std::string_view name) const {
  const std::optional<std::size_t> id = array_id(name);
  if (!id || !impl_->arrays[*id].contiguous || clip_count() == 0) return {};
  const std::span<const double> first = clip_array(0, *id);
  return {first.data(), clip_count() * impl_->arrays[*id].width};
}

std::optional<std::size_t> MotionIndex::find_source(const std::string& source_path) const {
  std::call_once(impl_->sources_once, [this] {
    impl_->sources.reserve(impl_->clips.size());
    for (std::size_t i = 0; i < impl_->clips.size(); ++i)
      impl_->sources.emplace(impl_->clips[i].source_path, i);
  });
  std::error_code ec;
  std::filesystem::path absolute = std::filesystem::absolute(source_path, ec);
  if (ec) absolute = source_path;
  const std::string key = absolute.lexically_normal().string();
  const auto found = impl_->sources.find(key);
  if (found == impl_->sources.end()) return std::nullopt;
  return found->second;
}

}  // namespace motionsim

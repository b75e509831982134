// MotionIndex: maps a .msidx file and checks it (docs/index-format.md).
//
// Order of the checks on open, so that each kind of bad file gets the error
// that helps most: existence and size, magic, byte order, format version (a
// future version is named even when the rest would not parse), declared size
// (truncation), header checksum, section table, section checksums, then the
// contents of every small section and every directory entry. Nothing is read
// through a count or offset before it has been checked against the file.

#include "search/index_reader_impl.h"

namespace motionsim {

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
  if constexpr (!detail::kHostIsLittleEndian) {
    fail(
        "this build runs on a big-endian machine; motionsim indexes are little-endian and read by "
        "mapping");
  }
  const unsigned char* bytes = mapping.data();
  const std::size_t magic_seen = std::min<std::uint64_t>(file_size, sizeof detail::kIndexMagic);
  if (std::memcmp(bytes, detail::kIndexMagic, magic_seen) != 0)
    fail("not a motionsim index (no .msidx signature)");
  if (file_size < detail::kHeaderSize) {
    fail("truncated motionsim index: " + std::to_string(file_size) +
         " bytes, the header alone needs " + std::to_string(detail::kHeaderSize));
  }
  const auto byte_order = detail::load_le<std::uint32_t>(bytes + detail::kHeaderByteOrder);
  if (byte_order == 0x04030201u) {
    throw_unsupported(
        path,
        "motionsim index in big-endian byte order; this build reads little-endian indexes only");
  }
  if (byte_order != detail::kByteOrderMark)
    corrupted("byte-order mark is " + detail::index_file::hex64(byte_order) + ", not 0x01020304");
  const auto version = detail::load_le<std::uint32_t>(bytes + detail::kHeaderVersion);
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
  const auto declared_size = detail::load_le<std::uint64_t>(bytes + detail::kHeaderFileSize);
  const auto truncated = [&] {
    fail("truncated motionsim index: " + std::to_string(file_size) + " bytes of the " +
         std::to_string(declared_size) + " its header declares");
  };
  const auto header_size = detail::load_le<std::uint32_t>(bytes + detail::kHeaderHeaderSize);
  const auto section_count = detail::load_le<std::uint32_t>(bytes + detail::kHeaderSectionCount);
  if (header_size != detail::kHeaderSize)
    corrupted("header size " + std::to_string(header_size) + ", expected 64");
  if (section_count == 0 || section_count > detail::kMaxSections) {
    corrupted("section count " + std::to_string(section_count) + " (1 to 64 allowed)");
  }
  const std::uint64_t table_end =
      detail::kHeaderSize + std::uint64_t{section_count} * detail::kSectionEntrySize;
  if (table_end > file_size) {
    if (declared_size > file_size) truncated();
    corrupted("section table runs past the end of the file");
  }
  {
    // The header checksum covers header and section table, its own field
    // read as zero.
    std::vector<unsigned char> preamble(bytes, bytes + table_end);
    std::memset(preamble.data() + detail::kHeaderChecksum, 0, 8);
    const std::uint64_t expected = detail::load_le<std::uint64_t>(bytes + detail::kHeaderChecksum);
    if (detail::xxhash64(preamble.data(), preamble.size()) != expected)
      corrupted("header checksum mismatch");
  }
  if (declared_size > file_size) truncated();
  if (declared_size < file_size) {
    corrupted(std::to_string(file_size) + " bytes, but its header declares " +
              std::to_string(declared_size));
  }
  if (detail::load_le<std::uint32_t>(bytes + detail::kHeaderFlags) != 0 ||
      detail::load_le<std::uint64_t>(bytes + detail::kHeaderReserved) != 0) {
    corrupted("reserved header fields are not zero");
  }
  clip_count = detail::load_le<std::uint64_t>(bytes + detail::kHeaderClipCount);
  joint_count = detail::load_le<std::uint32_t>(bytes + detail::kHeaderJointCount);
  if (joint_count == 0 || joint_count > detail::kMaxJointCount)
    corrupted("joint count " + std::to_string(joint_count));

  detail::index_file::Range known[detail::kKnownSectionKinds + 1];
  bool seen[detail::kKnownSectionKinds + 1] = {};
  std::vector<detail::index_file::Range> all;
  for (std::uint32_t s = 0; s < section_count; ++s) {
    const unsigned char* entry =
        bytes + detail::kHeaderSize + std::size_t{s} * detail::kSectionEntrySize;
    const auto kind = detail::load_le<std::uint32_t>(entry + detail::kSectionKind);
    const detail::index_file::Range range{
        detail::load_le<std::uint64_t>(entry + detail::kSectionOffset),
        detail::load_le<std::uint64_t>(entry + detail::kSectionSize)};
    const auto checksum = detail::load_le<std::uint64_t>(entry + detail::kSectionChecksum);
    const std::string name = detail::index_file::section_name(kind);
    if (kind == 0) corrupted("section kind 0");
    if (detail::load_le<std::uint32_t>(entry + detail::kSectionFlags) != 0)
      corrupted(name + " section has non-zero flags");
    if (range.offset % detail::kAlignment != 0) corrupted(name + " section is not 64-byte aligned");
    if (range.offset < table_end ||
        !detail::index_file::Range{0, file_size}.contains(range.offset, range.size)) {
      corrupted(name + " section lies outside the file");
    }
    if (kind <= detail::kKnownSectionKinds) {
      if (seen[kind]) corrupted("two " + name + " sections");
      seen[kind] = true;
      known[kind] = range;
    }
    all.push_back(range);
    const bool lazy = static_cast<detail::SectionKind>(kind) == detail::SectionKind::kData ||
                      static_cast<detail::SectionKind>(kind) == detail::SectionKind::kSummaries;
    sections.push_back({name, range.offset, range.size, !lazy,
                        static_cast<detail::SectionKind>(kind) == detail::SectionKind::kData
                            ? "per clip part on first use"
                            : (lazy ? "per array on first use" : "on open")});
    if (lazy) {
      // Clip blocks carry their own checksums in the clip directory, summary
      // arrays theirs in the array table (verified on first access).
      if (checksum != 0) corrupted(name + " section checksum field is not zero");
    } else {
      prefault(range.offset, range.size);  // one call, not a fault per page
      if (detail::xxhash64(at(range.offset), range.size) != checksum)
        corrupted(name + " section checksum mismatch");
    }
  }
  std::sort(all.begin(), all.end(),
            [](const detail::index_file::Range& a, const detail::index_file::Range& b) {
              return a.offset < b.offset;
            });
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
  for (const detail::index_file::Range& range : all) {
    if (range.offset < covered_to) corrupted("sections overlap");
    check_gap(covered_to, range.offset);
    covered_to = range.offset + range.size;
  }
  check_gap(covered_to, file_size);
  for (std::uint32_t kind = 1; kind <= detail::kKnownSectionKinds; ++kind) {
    if (!seen[kind]) corrupted("no " + detail::index_file::section_name(kind) + " section");
  }
  strings = known[static_cast<int>(detail::SectionKind::kStrings)];
  if (strings.size > 0xffffffffULL) corrupted("string table larger than 4 GiB");
  summaries = known[static_cast<int>(detail::SectionKind::kSummaries)];
  data = known[static_cast<int>(detail::SectionKind::kData)];
  aux = known[static_cast<int>(detail::SectionKind::kAux)];
  read_metadata(known[static_cast<int>(detail::SectionKind::kMeta)]);
  read_rigs(known[static_cast<int>(detail::SectionKind::kRigs)]);
  read_arrays(known[static_cast<int>(detail::SectionKind::kArrays)]);
  read_clips(known[static_cast<int>(detail::SectionKind::kClips)]);
  check_aux();
}

}  // namespace motionsim

#pragma once
// The byte layout of a `.msidx` file, version 2 (docs/index-format.md is the
// specification; this header is its transcription). Every integer and double
// is little-endian; every offset is from the start of the file.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

namespace motionsim::detail {

static_assert(std::numeric_limits<double>::is_iec559, "the index stores IEEE 754 binary64 doubles");

// "\x89MSIDX\r\n": a high byte (not text), the name, CR LF (catches text-mode
// line-ending conversion).
inline constexpr unsigned char kIndexMagic[8] = {0x89, 'M', 'S', 'I', 'D', 'X', '\r', '\n'};
inline constexpr std::uint32_t kByteOrderMark = 0x01020304;  // stored as 04 03 02 01

inline constexpr std::size_t kHeaderSize = 64;
inline constexpr std::size_t kSectionEntrySize = 32;
inline constexpr std::size_t kAlignment = 64;  // sections, clip blocks and feature arrays
inline constexpr std::uint32_t kMaxSections = 64;

// Header fields (byte offsets).
inline constexpr std::size_t kHeaderMagic = 0;
inline constexpr std::size_t kHeaderByteOrder = 8;
inline constexpr std::size_t kHeaderVersion = 12;
inline constexpr std::size_t kHeaderHeaderSize = 16;
inline constexpr std::size_t kHeaderSectionCount = 20;
inline constexpr std::size_t kHeaderFileSize = 24;
inline constexpr std::size_t kHeaderClipCount = 32;
inline constexpr std::size_t kHeaderJointCount = 40;
inline constexpr std::size_t kHeaderFlags = 44;
inline constexpr std::size_t kHeaderReserved = 48;
inline constexpr std::size_t kHeaderChecksum = 56;

enum class SectionKind : std::uint32_t {
  kMeta = 1,
  kRigs = 2,
  kArrays = 3,
  kClips = 4,
  kStrings = 5,
  kAux = 6,
  kSummaries = 7,
  kData = 8,
};
inline constexpr std::uint32_t kKnownSectionKinds = 8;

// Section table entry fields.
inline constexpr std::size_t kSectionKind = 0;
inline constexpr std::size_t kSectionFlags = 4;
inline constexpr std::size_t kSectionOffset = 8;
inline constexpr std::size_t kSectionSize = 16;
inline constexpr std::size_t kSectionChecksum = 24;

// A string reference: u32 offset into the STRINGS section, u32 length.
inline constexpr std::size_t kStringRefSize = 8;

// Clip directory record (version 2: one checksum per part of the clip's
// data block, so that a reader hashes only the parts it reads).
inline constexpr std::size_t kClipRecordSize = 96;
inline constexpr std::size_t kClipName = 0;
inline constexpr std::size_t kClipSourcePath = 8;
inline constexpr std::size_t kClipFps = 16;
inline constexpr std::size_t kClipFrameCount = 24;
inline constexpr std::size_t kClipRig = 28;
inline constexpr std::size_t kClipFlags = 32;
inline constexpr std::size_t kClipReserved = 36;
inline constexpr std::size_t kClipDataOffset = 40;
inline constexpr std::size_t kClipDataSize = 48;
inline constexpr std::size_t kClipPartChecksums = 56;  // kClipParts u64, in ClipPart order
inline constexpr std::size_t kClipReserved2 = 88;      // u64, 0
inline constexpr std::uint32_t kClipHasEuler = 1;

// Array table record (version 2: with the checksum of a summary array's
// values, so that each summary is hashed when first read, not on open).
inline constexpr std::size_t kArrayRecordSize = 32;
inline constexpr std::size_t kArrayName = 0;
inline constexpr std::size_t kArrayFlags = 8;
inline constexpr std::size_t kArrayReserved = 12;
inline constexpr std::size_t kArrayWidth = 16;
inline constexpr std::size_t kArrayChecksum = 24;  // summary: XXH64 of its extent; else 0
inline constexpr std::uint32_t kArraySummary = 1;
inline constexpr std::uint32_t kArrayContiguous = 2;
inline constexpr std::size_t kMaxArrayNameBytes = 255;

// Auxiliary directory entry: u64 offset, u64 count of doubles.
inline constexpr std::size_t kAuxEntrySize = 16;

// Limits a reader enforces before trusting a count.
inline constexpr std::uint32_t kMaxJointCount = 1u << 16;
inline constexpr std::uint32_t kMaxFrameCount = 0x7fffffffu;

// Euler order codes: EulerOrder's enumerators in declaration order (XYZ,
// XZY, YXZ, YZX, ZXY, ZYX), the project's left-to-right product convention.
inline constexpr std::uint8_t kEulerOrderCodes = 6;

// Metadata keys.
inline constexpr std::string_view kMetaJointSelection = "joint_selection";
inline constexpr std::string_view kMetaJointMap = "joint_map";
inline constexpr std::string_view kMetaTake = "take";
inline constexpr std::string_view kMetaCreatedBy = "created_by";
inline constexpr std::string_view kMetaCreatedAt = "created_at";
inline constexpr std::string_view kMetaSummariesVersion = "summaries_version";

constexpr std::uint64_t align_up(std::uint64_t value, std::uint64_t alignment = kAlignment) {
  return (value + alignment - 1) / alignment * alignment;
}

// Where a clip's features lie in its data block (offsets from the block
// start): rotations (samples x 4 doubles), then, when the clip has them, Euler
// angles (samples x 3), then positions (samples x 3), each starting at a
// multiple of 64 bytes. `samples` is frames x joints.
struct ClipBlockLayout {
  std::uint64_t rotations_bytes = 0;
  std::uint64_t euler_at = 0;
  std::uint64_t euler_bytes = 0;
  std::uint64_t positions_at = 0;
  std::uint64_t positions_bytes = 0;
  std::uint64_t end = 0;  // end of the positions
};

constexpr ClipBlockLayout clip_block_layout(std::uint64_t samples, bool has_euler) {
  ClipBlockLayout layout;
  layout.rotations_bytes = samples * 4 * sizeof(double);
  layout.euler_at = align_up(layout.rotations_bytes);
  layout.euler_bytes = has_euler ? samples * 3 * sizeof(double) : 0;
  layout.positions_at = align_up(layout.euler_at + layout.euler_bytes);
  layout.positions_bytes = samples * 3 * sizeof(double);
  layout.end = layout.positions_at + layout.positions_bytes;
  return layout;
}

// The parts of a clip block, each with its own checksum in the clip record
// (offsets from the block start, each part's alignment padding included):
// rotations [0, euler_at), Euler [euler_at, positions_at), positions
// [positions_at, align_up(end)), arrays [align_up(end), data_size): the
// clip's per-clip auxiliary arrays and the block's final padding. A part may
// be empty (Euler without Euler angles, arrays without per-clip arrays).
inline constexpr int kClipParts = 4;
struct ClipPartRange {
  std::uint64_t at = 0;
  std::uint64_t size = 0;
};
constexpr ClipPartRange clip_part_range(const ClipBlockLayout& layout, std::uint64_t data_size,
                                        int part) {
  const std::uint64_t bounds[kClipParts + 1] = {0, layout.euler_at, layout.positions_at,
                                                align_up(layout.end), data_size};
  return {bounds[part], bounds[part + 1] - bounds[part]};
}

// Little-endian loads and stores at a byte position (the reader refuses
// big-endian hosts, so these are plain copies).
static_assert(std::endian::native == std::endian::little ||
              std::endian::native == std::endian::big);
inline constexpr bool kHostIsLittleEndian = std::endian::native == std::endian::little;

template <typename T>
T load_le(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}
template <typename T>
void store_le(unsigned char* p, T value) {
  std::memcpy(p, &value, sizeof value);
}

}  // namespace motionsim::detail

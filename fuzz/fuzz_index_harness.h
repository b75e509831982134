#pragma once
// What fuzz_index does with one input, shared with the regression replay
// (tests/fuzz_regressions): open the bytes as an index and read everything
// an index hands out.
//
// Checksums would stop almost every mutated input at the header, so each
// input is tried twice: as it is, and with every checksum it holds repaired
// (header, sections, clip blocks, as far as its own table can be followed),
// so that the structural checks behind the checksums get fuzzed too.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/search/motion_index.h"
#include "search/index_format.h"
#include "search/index_hash.h"

namespace motionsim::fuzzing {

// Recomputes every checksum of `bytes` that its section table and clip
// directory locate inside the buffer; leaves anything else as it is.
inline void repair_index_checksums(std::string& bytes) {
  using namespace detail;
  auto* p = reinterpret_cast<unsigned char*>(bytes.data());
  const std::uint64_t size = bytes.size();
  if (size < kHeaderSize) return;
  const auto sections = load_le<std::uint32_t>(p + kHeaderSectionCount);
  if (sections == 0 || sections > kMaxSections ||
      kHeaderSize + std::uint64_t{sections} * kSectionEntrySize > size)
    return;
  const auto inside = [&](std::uint64_t offset, std::uint64_t length) {
    return offset <= size && length <= size - offset;
  };
  // Clip blocks first: the clip directory holds their checksums.
  for (std::uint32_t s = 0; s < sections; ++s) {
    unsigned char* entry = p + kHeaderSize + s * kSectionEntrySize;
    if (load_le<std::uint32_t>(entry + kSectionKind) !=
        static_cast<std::uint32_t>(SectionKind::kClips))
      continue;
    const auto offset = load_le<std::uint64_t>(entry + kSectionOffset);
    const auto length = load_le<std::uint64_t>(entry + kSectionSize);
    if (!inside(offset, length)) continue;
    const auto joints = load_le<std::uint32_t>(p + kHeaderJointCount);
    for (std::uint64_t r = 0; r + kClipRecordSize <= length; r += kClipRecordSize) {
      unsigned char* record = p + offset + r;
      const auto data_offset = load_le<std::uint64_t>(record + kClipDataOffset);
      const auto data_size = load_le<std::uint64_t>(record + kClipDataSize);
      const auto frames = load_le<std::uint32_t>(record + kClipFrameCount);
      const bool euler = (load_le<std::uint32_t>(record + kClipFlags) & kClipHasEuler) != 0;
      if (joints > kMaxJointCount || frames > kMaxFrameCount || !inside(data_offset, data_size))
        continue;
      const ClipBlockLayout layout = clip_block_layout(std::uint64_t{frames} * joints, euler);
      if (align_up(layout.end) > data_size) continue;
      for (int part = 0; part < kClipParts; ++part) {
        const ClipPartRange range = clip_part_range(layout, data_size, part);
        store_le<std::uint64_t>(record + kClipPartChecksums + 8 * part,
                                xxhash64(p + data_offset + range.at, range.size));
      }
    }
  }
  // Summary arrays: the array table holds the checksum of each one's extent
  // (from its clips' auxiliary entries).
  const auto section_of = [&](SectionKind kind, std::uint64_t& offset, std::uint64_t& length) {
    for (std::uint32_t s = 0; s < sections; ++s) {
      const unsigned char* entry = p + kHeaderSize + s * kSectionEntrySize;
      if (load_le<std::uint32_t>(entry + kSectionKind) != static_cast<std::uint32_t>(kind))
        continue;
      offset = load_le<std::uint64_t>(entry + kSectionOffset);
      length = load_le<std::uint64_t>(entry + kSectionSize);
      return inside(offset, length);
    }
    return false;
  };
  std::uint64_t arrays_at = 0, arrays_size = 0, aux_at = 0, aux_size = 0;
  if (section_of(SectionKind::kArrays, arrays_at, arrays_size) && arrays_size >= 8 &&
      section_of(SectionKind::kAux, aux_at, aux_size)) {
    const auto count = load_le<std::uint64_t>(p + arrays_at);
    const auto clip_count = load_le<std::uint64_t>(p + kHeaderClipCount);
    if (count <= (arrays_size - 8) / kArrayRecordSize && count > 0 &&
        clip_count <= aux_size / kAuxEntrySize / count) {
      for (std::uint64_t a = 0; a < count; ++a) {
        unsigned char* record = p + arrays_at + 8 + a * kArrayRecordSize;
        if ((load_le<std::uint32_t>(record + kArrayFlags) & kArraySummary) == 0) continue;
        std::uint64_t lo = 0, hi = 0;
        for (std::uint64_t i = 0; i < clip_count; ++i) {
          const unsigned char* entry = p + aux_at + (i * count + a) * kAuxEntrySize;
          const auto at = load_le<std::uint64_t>(entry);
          const auto values = load_le<std::uint64_t>(entry + 8);
          if (values == 0 || values > size / 8 || !inside(at, values * 8)) continue;
          if (hi == 0 || at < lo) lo = at;
          hi = std::max(hi, at + values * 8);
        }
        store_le<std::uint64_t>(record + kArrayChecksum, xxhash64(p + lo, hi - lo));
      }
    }
  }
  for (std::uint32_t s = 0; s < sections; ++s) {
    unsigned char* entry = p + kHeaderSize + s * kSectionEntrySize;
    const auto offset = load_le<std::uint64_t>(entry + kSectionOffset);
    const auto length = load_le<std::uint64_t>(entry + kSectionSize);
    const auto kind = load_le<std::uint32_t>(entry + kSectionKind);
    if (kind == static_cast<std::uint32_t>(SectionKind::kData) ||
        kind == static_cast<std::uint32_t>(SectionKind::kSummaries)) {
      store_le<std::uint64_t>(entry + kSectionChecksum, 0);
    } else if (inside(offset, length)) {
      store_le<std::uint64_t>(entry + kSectionChecksum, xxhash64(p + offset, length));
    }
  }
  store_le<std::uint64_t>(p + kHeaderChecksum, 0);
  store_le<std::uint64_t>(p + kHeaderChecksum,
                          xxhash64(p, kHeaderSize + std::uint64_t{sections} * kSectionEntrySize));
}

[[noreturn]] inline void index_fuzz_failure(const char* what) {
  std::fprintf(stderr, "fuzz_index: %s\n", what);
  std::abort();
}

// Opens `path` and touches everything: metadata, every clip (verified),
// every value of every span, every auxiliary array, summaries, lookups.
// Returns normally when the index opens or is refused with an Error; any
// other outcome (another exception, a sanitizer report) is a finding.
inline void exercise_index(const std::string& path) {
  try {
    const MotionIndex index = MotionIndex::open(path);
    double sum = 0.0;
    std::size_t length =
        index.metadata().joint_selection.size() + index.metadata().created_by.size();
    for (const std::string& label : index.metadata().joint_labels) length += label.size();
    for (std::size_t i = 0; i < index.clip_count(); ++i) {
      const ClipView unverified = index.clip_unverified(i);
      length += unverified.name.size() + unverified.source_path.size();
      if (unverified.joint_count != index.joint_count())
        index_fuzz_failure("clip joint count differs from the index's");
      if (unverified.rig_joint_names.size() != static_cast<std::size_t>(index.joint_count())) {
        index_fuzz_failure("rig joint names do not match the joint count");
      }
      for (const std::string& name : unverified.rig_joint_names) length += name.size();
      try {
        const ClipView clip = index.clip(i);
        const std::size_t samples = static_cast<std::size_t>(clip.frame_count) * clip.joint_count;
        if (clip.rotations.size() != samples * 4 || clip.positions.size() != samples * 3) {
          index_fuzz_failure("feature spans do not match frames x joints");
        }
        for (double v : clip.rotations) sum += v;
        for (double v : clip.euler_deg) sum += v;
        for (double v : clip.positions) sum += v;
        for (std::size_t a = 0; a < index.arrays().size(); ++a) {
          for (double v : index.clip_array(i, a)) sum += v;
        }
      } catch (const Error&) {
        // A clip whose data does not match its checksum.
      }
      (void)index.find_source(std::string(unverified.source_path));
    }
    for (const IndexArrayInfo& array : index.arrays()) {
      const std::span<const double> summary = index.summary(array.name);
      if (array.contiguous && summary.size() != array.width * index.clip_count())
        index_fuzz_failure("summary size");
      for (double v : summary) sum += v;
    }
    try {
      index.verify();
    } catch (const Error&) {
    }
    // Keep the reads from being optimised away.
    if (sum == 12345.678 && length == 1) std::fprintf(stderr, "unlikely\n");
  } catch (const Error& e) {
    if (e.path() != path) index_fuzz_failure("an index error that does not name the file");
  }
}

}  // namespace motionsim::fuzzing

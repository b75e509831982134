#pragma once
// What fuzz_index does with one input, shared with the regression replay
// (tests/fuzz_regressions): open the bytes as an index and read everything
// an index hands out.
//
// Checksums would stop almost every mutated input at the header, so each
// input is tried twice: as it is, and with every checksum it holds repaired
// (header, sections, clip blocks, as far as its own table can be followed),
// so that the structural checks behind the checksums get fuzzed too.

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
    for (std::uint64_t r = 0; r + kClipRecordSize <= length; r += kClipRecordSize) {
      unsigned char* record = p + offset + r;
      const auto data_offset = load_le<std::uint64_t>(record + kClipDataOffset);
      const auto data_size = load_le<std::uint64_t>(record + kClipDataSize);
      if (inside(data_offset, data_size)) {
        store_le<std::uint64_t>(record + kClipDataChecksum, xxhash64(p + data_offset, data_size));
      }
    }
  }
  for (std::uint32_t s = 0; s < sections; ++s) {
    unsigned char* entry = p + kHeaderSize + s * kSectionEntrySize;
    const auto offset = load_le<std::uint64_t>(entry + kSectionOffset);
    const auto length = load_le<std::uint64_t>(entry + kSectionSize);
    if (load_le<std::uint32_t>(entry + kSectionKind) ==
        static_cast<std::uint32_t>(SectionKind::kData)) {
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

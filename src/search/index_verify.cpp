// The checksums an index leaves to first use: each clip's parts and each
// summary array, hashed once when first read (docs/index-format.md).

#include "search/index_reader_impl.h"

namespace motionsim {

bool MotionIndex::Impl::array_matches(std::size_t a) const {
  const detail::index_file::Range& extent = array_extents[a];
  prefault(extent.offset, extent.size);
  return detail::xxhash64(at(extent.offset), static_cast<std::size_t>(extent.size)) ==
         array_checksums[a];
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
  const detail::index_file::ClipEntry& clip = clips[i];
  std::atomic<std::uint8_t>& state = clip_state[i];
  std::uint8_t known = state.load(std::memory_order_acquire);
  const ClipParts todo = parts & ~(known | (known >> 4)) & kAllClipParts;
  if (todo != 0) {
    // Adjacent parts are mapped in one call (prefault), then hashed one by one.
    std::uint64_t first = clip.data_size, last = 0;
    for (int p = 0; p < detail::kClipParts; ++p) {
      if ((todo & (1u << p)) == 0 || clip.parts[p].size == 0) continue;
      first = std::min(first, clip.parts[p].at);
      last = std::max(last, clip.parts[p].at + clip.parts[p].size);
    }
    if (first < last) prefault(clip.data_offset + first, last - first);
    std::uint8_t answers = 0;
    for (int p = 0; p < detail::kClipParts; ++p) {
      if ((todo & (1u << p)) == 0) continue;
      const detail::ClipPartRange& part = clip.parts[p];
      const bool matches =
          detail::xxhash64(at(clip.data_offset + part.at), static_cast<std::size_t>(part.size)) ==
          clip.part_checksums[p];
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
  for (int p = 0; p < detail::kClipParts; ++p) {
    if ((bad & (1u << p)) != 0)
      which += (which.empty() ? "" : ", ") + std::string(detail::index_file::kClipPartNames[p]);
  }
  corrupted(clip_label(i) + " data checksum mismatch (" + which + ")");
}

}  // namespace motionsim

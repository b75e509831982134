// The contents of an index checked on open: metadata, rigs, the array
// table, the clip directory and the auxiliary arrays (docs/index-format.md).

#include "search/index_reader_impl.h"

namespace motionsim {

void MotionIndex::Impl::read_metadata(detail::index_file::Range section) {
  if (section.size < 8) corrupted("metadata section too short");
  const unsigned char* p = at(section.offset);
  const auto count = detail::load_le<std::uint64_t>(p);
  if (count > (section.size - 8) / (2 * detail::kStringRefSize))
    corrupted("metadata entry count exceeds its section");
  if (section.size != 8 + count * 2 * detail::kStringRefSize)
    corrupted("metadata section size does not match its entries");
  std::unordered_set<std::string_view> keys;
  bool has_selection = false;
  for (std::uint64_t e = 0; e < count; ++e) {
    const unsigned char* entry = p + 8 + e * 2 * detail::kStringRefSize;
    const std::string_view key = string_at(entry, "a metadata key");
    const std::string_view value = string_at(entry + detail::kStringRefSize, "a metadata value");
    if (!keys.insert(key).second)
      corrupted("metadata key '" + std::string(key) + "' appears twice");
    if (key == detail::kMetaJointSelection) {
      metadata.joint_selection = value;
      has_selection = !value.empty();
    } else if (key == detail::kMetaJointMap) {
      try {
        metadata.joint_map = parse_joint_map_csv(value, "joint_map");
      } catch (const Error& error) {
        corrupted("metadata joint_map does not parse (" + std::string(error.what()) + ")");
      }
    } else if (key == detail::kMetaTake) {
      metadata.take = value;
    } else if (key == detail::kMetaCreatedBy) {
      metadata.created_by = value;
    } else if (key == detail::kMetaCreatedAt) {
      metadata.created_at = value;
    } else if (key == detail::kMetaSummariesVersion) {
      metadata.summaries_version = value;
    } else {
      metadata.extra.emplace(std::string(key), std::string(value));
    }
  }
  if (!has_selection) corrupted("metadata has no joint_selection");
}

void MotionIndex::Impl::read_rigs(detail::index_file::Range section) {
  const std::uint64_t labels_bytes = std::uint64_t{joint_count} * detail::kStringRefSize;
  if (section.size < labels_bytes + 8)
    corrupted("rigs section too short for " + std::to_string(joint_count) + " joints");
  const unsigned char* p = at(section.offset);
  for (std::uint32_t j = 0; j < joint_count; ++j) {
    metadata.joint_labels.emplace_back(
        string_at(p + std::size_t{j} * detail::kStringRefSize, "a joint label"));
  }
  const auto rig_count = detail::load_le<std::uint64_t>(p + labels_bytes);
  const std::uint64_t record = labels_bytes + detail::align_up(joint_count, 8);
  const std::uint64_t room = section.size - labels_bytes - 8;
  if (rig_count > room / record || room != rig_count * record)
    corrupted("rigs section size does not match its rigs");
  rigs.resize(static_cast<std::size_t>(rig_count));
  for (std::uint64_t r = 0; r < rig_count; ++r) {
    const unsigned char* rig = p + labels_bytes + 8 + r * record;
    detail::index_file::Rig& out = rigs[static_cast<std::size_t>(r)];
    out.names.reserve(joint_count);
    out.orders.reserve(joint_count);
    for (std::uint32_t j = 0; j < joint_count; ++j) {
      out.names.emplace_back(
          string_at(rig + std::size_t{j} * detail::kStringRefSize, "a rig joint name"));
      const std::uint8_t code = rig[labels_bytes + j];
      if (code >= detail::kEulerOrderCodes)
        corrupted("rig " + std::to_string(r) + " has Euler order code " + std::to_string(code));
      out.orders.push_back(static_cast<EulerOrder>(code));
    }
  }
}

void MotionIndex::Impl::read_arrays(detail::index_file::Range section) {
  if (section.size < 8) corrupted("array table too short");
  const unsigned char* p = at(section.offset);
  const auto count = detail::load_le<std::uint64_t>(p);
  if (count > (section.size - 8) / detail::kArrayRecordSize ||
      section.size != 8 + count * detail::kArrayRecordSize) {
    corrupted("array table size does not match its entries");
  }
  std::unordered_set<std::string_view> names;
  for (std::uint64_t a = 0; a < count; ++a) {
    const unsigned char* record = p + 8 + a * detail::kArrayRecordSize;
    const std::string_view name = string_at(record + detail::kArrayName, "an array name");
    const auto flags = detail::load_le<std::uint32_t>(record + detail::kArrayFlags);
    const auto width = detail::load_le<std::uint64_t>(record + detail::kArrayWidth);
    if (name.empty() || name.size() > detail::kMaxArrayNameBytes)
      corrupted("array name of " + std::to_string(name.size()) + " bytes");
    if (!names.insert(name).second) corrupted("array '" + std::string(name) + "' listed twice");
    if ((flags & ~(detail::kArraySummary | detail::kArrayContiguous)) != 0 ||
        detail::load_le<std::uint32_t>(record + detail::kArrayReserved) != 0) {
      corrupted("array '" + std::string(name) + "' has unknown flags");
    }
    IndexArrayInfo info;
    info.name = name;
    info.summary = (flags & detail::kArraySummary) != 0;
    info.contiguous = (flags & detail::kArrayContiguous) != 0;
    if (info.contiguous && !info.summary)
      corrupted("array '" + info.name + "' is contiguous but not a summary");
    if (info.contiguous != (width != 0))
      corrupted("array '" + info.name + "' has a width that does not match its flags");
    if (width > summaries.size / sizeof(double))
      corrupted("array '" + info.name + "' is wider than the summaries");
    info.width = static_cast<std::size_t>(width);
    const auto checksum = detail::load_le<std::uint64_t>(record + detail::kArrayChecksum);
    if (!info.summary && checksum != 0)
      corrupted("array '" + info.name + "' is not a summary but has a checksum");
    array_checksums.push_back(checksum);
    arrays.push_back(std::move(info));
  }
}

void MotionIndex::Impl::read_clips(detail::index_file::Range section) {
  if (clip_count > section.size / detail::kClipRecordSize ||
      section.size != clip_count * detail::kClipRecordSize) {
    corrupted("clip directory size does not match the clip count " + std::to_string(clip_count));
  }
  clips.resize(static_cast<std::size_t>(clip_count));
  for (std::uint64_t i = 0; i < clip_count; ++i) {
    const unsigned char* record = at(section.offset + i * detail::kClipRecordSize);
    detail::index_file::ClipEntry& clip = clips[static_cast<std::size_t>(i)];
    // Messages are built only on failure: this loop runs once per clip on every open.
    const auto which = [i] { return "clip " + std::to_string(i); };
    clip.name = string_at(record + detail::kClipName, "name", i);
    clip.source_path = string_at(record + detail::kClipSourcePath, "path", i);
    clip.fps = detail::load_le<double>(record + detail::kClipFps);
    clip.frame_count = detail::load_le<std::uint32_t>(record + detail::kClipFrameCount);
    clip.rig = detail::load_le<std::uint32_t>(record + detail::kClipRig);
    const auto flags = detail::load_le<std::uint32_t>(record + detail::kClipFlags);
    clip.data_offset = detail::load_le<std::uint64_t>(record + detail::kClipDataOffset);
    clip.data_size = detail::load_le<std::uint64_t>(record + detail::kClipDataSize);
    for (int p = 0; p < detail::kClipParts; ++p) {
      clip.part_checksums[p] =
          detail::load_le<std::uint64_t>(record + detail::kClipPartChecksums + 8 * p);
    }
    if (!(std::isfinite(clip.fps) && clip.fps > 0.0))
      corrupted(which() + " frame rate is not a positive number");
    if (clip.frame_count == 0 || clip.frame_count > detail::kMaxFrameCount) {
      corrupted(which() + " frame count " + std::to_string(clip.frame_count));
    }
    const std::uint64_t samples = std::uint64_t{clip.frame_count} * joint_count;
    if (samples > static_cast<std::uint64_t>(kMaxMotionSamples))
      corrupted(which() + " is too large (frames x joints)");
    if (clip.rig >= rigs.size())
      corrupted(which() + " names rig " + std::to_string(clip.rig) + " of " +
                std::to_string(rigs.size()));
    if ((flags & ~detail::kClipHasEuler) != 0 ||
        detail::load_le<std::uint32_t>(record + detail::kClipReserved) != 0 ||
        detail::load_le<std::uint64_t>(record + detail::kClipReserved2) != 0) {
      corrupted(which() + " has unknown flags");
    }
    clip.has_euler = (flags & detail::kClipHasEuler) != 0;
    if (clip.data_offset % detail::kAlignment != 0)
      corrupted(which() + " data is not 64-byte aligned");
    if (!data.contains(clip.data_offset, clip.data_size))
      corrupted(which() + " data lies outside the clip data section");
    const detail::ClipBlockLayout layout = detail::clip_block_layout(samples, clip.has_euler);
    if (clip.data_size < layout.end)
      corrupted(which() + " data block is smaller than its features");
    if (clip.data_size % detail::kAlignment != 0)
      corrupted(which() + " data block size is not a multiple of 64");
    for (int p = 0; p < detail::kClipParts; ++p)
      clip.parts[p] = detail::clip_part_range(layout, clip.data_size, p);
    clip.euler_offset = clip.data_offset + layout.euler_at;
    clip.positions_offset = clip.data_offset + layout.positions_at;
  }
}

void MotionIndex::Impl::check_aux() {
  const std::uint64_t array_count = arrays.size();
  if (array_count != 0 && clip_count > aux.size / (array_count * detail::kAuxEntrySize)) {
    corrupted("auxiliary directory smaller than clips x arrays");
  }
  if (aux.size != clip_count * array_count * detail::kAuxEntrySize)
    corrupted("auxiliary directory size does not match clips x arrays");
  std::vector<std::uint64_t> base(arrays.size(), 0);
  array_extents.assign(arrays.size(), detail::index_file::Range{});
  std::vector<std::uint64_t> extent_end(arrays.size(), 0);
  for (std::uint64_t i = 0; i < clip_count; ++i) {
    const detail::index_file::ClipEntry& clip = clips[static_cast<std::size_t>(i)];
    for (std::uint64_t a = 0; a < array_count; ++a) {
      const unsigned char* entry = at(aux.offset + (i * array_count + a) * detail::kAuxEntrySize);
      const auto offset = detail::load_le<std::uint64_t>(entry);
      const auto count = detail::load_le<std::uint64_t>(entry + 8);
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
      const detail::ClipPartRange& part = clip.parts[3];
      const detail::index_file::Range home =
          info.summary ? summaries
                       : detail::index_file::Range{clip.data_offset + part.at, part.size};
      if (!home.contains(offset, count * sizeof(double))) {
        corrupted(which() + " lies outside " +
                  (info.summary ? "the summaries section" : "the clip's auxiliary arrays"));
      }
      if (info.summary) {
        detail::index_file::Range& extent = array_extents[static_cast<std::size_t>(a)];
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
  std::vector<detail::index_file::Range> extents;
  for (std::size_t a = 0; a < arrays.size(); ++a) {
    if (arrays[a].summary && array_extents[a].size > 0) extents.push_back(array_extents[a]);
  }
  std::sort(extents.begin(), extents.end(),
            [](const detail::index_file::Range& x, const detail::index_file::Range& y) {
              return x.offset < y.offset;
            });
  std::uint64_t covered = summaries.offset;
  const auto check_zero = [&](std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t b = from; b < to; ++b) {
      if (*at(b) != 0)
        corrupted("non-zero byte at offset " + std::to_string(b) + " between summary arrays");
    }
  };
  for (const detail::index_file::Range& extent : extents) {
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

}  // namespace motionsim

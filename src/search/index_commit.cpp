// Committing an index: the summaries, auxiliary directory, metadata, rigs,
// array table, clip directory and strings after the clip blocks, then the
// header, and the rename into place (docs/index-format.md).

#include "search/index_writer_impl.h"

namespace motionsim {

std::uint64_t IndexWriter::Impl::commit() {
  if (finished || fd < 0) throw std::logic_error("IndexWriter::commit twice");
  if (metadata.joint_labels.empty())
    output_error("an index needs its joint labels (no clip was added)");
  const std::uint64_t clip_count = clips.size();
  const std::uint64_t array_count = arrays.size();
  const auto joints = static_cast<std::uint32_t>(metadata.joint_labels.size());
  std::vector<SectionEntry> sections;
  sections.push_back({detail::SectionKind::kData, detail::index_file_writing::kDataStart,
                      position - detail::index_file_writing::kDataStart, 0});

  // Summaries, and every clip's (offset, count) per array.
  std::vector<std::uint64_t> aux_entries(static_cast<std::size_t>(clip_count * array_count * 2), 0);
  std::vector<std::uint32_t> array_flags(arrays.size(), 0);
  std::vector<std::uint64_t> array_widths(arrays.size(), 0);
  std::vector<std::uint64_t> array_checksums(arrays.size(), 0);
  {
    std::vector<unsigned char> summary_bytes;
    const std::uint64_t summaries_at = detail::align_up(position);
    for (std::size_t a = 0; a < arrays.size(); ++a) {
      detail::index_file_writing::ArrayState& state = arrays[a];
      if (!state.summary) {
        state.clip_entries.resize(static_cast<std::size_t>(clip_count), {0, 0});
        for (std::uint64_t i = 0; i < clip_count; ++i) {
          aux_entries[(i * array_count + a) * 2] = state.clip_entries[i].first;
          aux_entries[(i * array_count + a) * 2 + 1] = state.clip_entries[i].second;
        }
        continue;
      }
      state.summary_values.resize(static_cast<std::size_t>(clip_count));
      const std::size_t width = state.summary_values.empty() ? 0 : state.summary_values[0].size();
      bool contiguous = width > 0;
      for (const std::vector<double>& values : state.summary_values)
        contiguous = contiguous && values.size() == width;
      array_flags[a] = detail::kArraySummary | (contiguous ? detail::kArrayContiguous : 0);
      array_widths[a] = contiguous ? width : 0;
      summary_bytes.resize(static_cast<std::size_t>(detail::align_up(summary_bytes.size())), 0);
      const std::size_t extent_at = summary_bytes.size();  // the array's values, clip after clip
      for (std::uint64_t i = 0; i < clip_count; ++i) {
        const std::vector<double>& values = state.summary_values[i];
        if (values.empty()) continue;
        const std::size_t at = summary_bytes.size();
        summary_bytes.resize(at + values.size() * sizeof(double));
        std::memcpy(summary_bytes.data() + at, values.data(), values.size() * sizeof(double));
        aux_entries[(i * array_count + a) * 2] = summaries_at + at;
        aux_entries[(i * array_count + a) * 2 + 1] = values.size();
      }
      array_checksums[a] =
          detail::xxhash64(summary_bytes.data() + extent_at, summary_bytes.size() - extent_at);
      std::vector<std::vector<double>>().swap(state.summary_values);
    }
    // Checked array by array (the array table holds the checksums).
    sections.push_back(
        write_section(detail::SectionKind::kSummaries, summary_bytes.data(), summary_bytes.size()));
    sections.back().checksum = 0;
  }
  sections.push_back(write_section(detail::SectionKind::kAux, aux_entries.data(),
                                   aux_entries.size() * sizeof(std::uint64_t)));

  // Metadata: known keys first, then the extra ones, sorted.
  {
    std::vector<std::pair<std::string, std::string>> entries;
    entries.emplace_back(detail::kMetaJointSelection, metadata.joint_selection);
    if (!metadata.joint_map.empty())
      entries.emplace_back(detail::kMetaJointMap,
                           detail::index_file_writing::joint_map_csv(metadata.joint_map));
    if (!metadata.take.empty()) entries.emplace_back(detail::kMetaTake, metadata.take);
    entries.emplace_back(detail::kMetaCreatedBy, metadata.created_by);
    entries.emplace_back(detail::kMetaCreatedAt, metadata.created_at);
    entries.emplace_back(detail::kMetaSummariesVersion, metadata.summaries_version);
    for (const auto& [key, value] : metadata.extra) {
      if (!detail::index_file_writing::is_known_meta_key(key)) entries.emplace_back(key, value);
    }
    std::vector<unsigned char> bytes(8 + entries.size() * 2 * detail::kStringRefSize, 0);
    detail::store_le<std::uint64_t>(bytes.data(), entries.size());
    for (std::size_t e = 0; e < entries.size(); ++e) {
      detail::index_file_writing::put_ref(bytes, 8 + e * 2 * detail::kStringRefSize,
                                          strings.add(entries[e].first, path));
      detail::index_file_writing::put_ref(
          bytes, 8 + e * 2 * detail::kStringRefSize + detail::kStringRefSize,
          strings.add(entries[e].second, path));
    }
    sections.push_back(write_section(detail::SectionKind::kMeta, bytes.data(), bytes.size()));
  }
  // Rigs: the joint labels, then each distinct rig.
  {
    std::vector<unsigned char> bytes(std::size_t{joints} * detail::kStringRefSize + 8, 0);
    for (std::uint32_t j = 0; j < joints; ++j)
      detail::index_file_writing::put_ref(bytes, j * detail::kStringRefSize,
                                          strings.add(metadata.joint_labels[j], path));
    detail::store_le<std::uint64_t>(bytes.data() + std::size_t{joints} * detail::kStringRefSize,
                                    rig_records.size());
    for (const std::vector<unsigned char>& record : rig_records)
      bytes.insert(bytes.end(), record.begin(), record.end());
    sections.push_back(write_section(detail::SectionKind::kRigs, bytes.data(), bytes.size()));
  }
  {
    std::vector<unsigned char> bytes(8 + arrays.size() * detail::kArrayRecordSize, 0);
    detail::store_le<std::uint64_t>(bytes.data(), arrays.size());
    for (std::size_t a = 0; a < arrays.size(); ++a) {
      unsigned char* record = bytes.data() + 8 + a * detail::kArrayRecordSize;
      const auto ref = strings.add(arrays[a].name, path);
      detail::store_le<std::uint32_t>(record + detail::kArrayName, ref.first);
      detail::store_le<std::uint32_t>(record + detail::kArrayName + 4, ref.second);
      detail::store_le<std::uint32_t>(record + detail::kArrayFlags, array_flags[a]);
      detail::store_le<std::uint64_t>(record + detail::kArrayWidth, array_widths[a]);
      detail::store_le<std::uint64_t>(record + detail::kArrayChecksum, array_checksums[a]);
    }
    sections.push_back(write_section(detail::SectionKind::kArrays, bytes.data(), bytes.size()));
  }
  {
    std::vector<unsigned char> bytes(static_cast<std::size_t>(clip_count * detail::kClipRecordSize),
                                     0);
    for (std::size_t i = 0; i < clips.size(); ++i) {
      unsigned char* record = bytes.data() + i * detail::kClipRecordSize;
      const detail::index_file_writing::ClipRecord& clip = clips[i];
      detail::store_le<std::uint32_t>(record + detail::kClipName, clip.name.first);
      detail::store_le<std::uint32_t>(record + detail::kClipName + 4, clip.name.second);
      detail::store_le<std::uint32_t>(record + detail::kClipSourcePath, clip.source_path.first);
      detail::store_le<std::uint32_t>(record + detail::kClipSourcePath + 4,
                                      clip.source_path.second);
      detail::store_le<double>(record + detail::kClipFps, clip.fps);
      detail::store_le<std::uint32_t>(record + detail::kClipFrameCount, clip.frame_count);
      detail::store_le<std::uint32_t>(record + detail::kClipRig, clip.rig);
      detail::store_le<std::uint32_t>(record + detail::kClipFlags, clip.flags);
      detail::store_le<std::uint64_t>(record + detail::kClipDataOffset, clip.data_offset);
      detail::store_le<std::uint64_t>(record + detail::kClipDataSize, clip.data_size);
      for (int p = 0; p < detail::kClipParts; ++p)
        detail::store_le<std::uint64_t>(record + detail::kClipPartChecksums + 8 * p,
                                        clip.part_checksums[p]);
    }
    sections.push_back(write_section(detail::SectionKind::kClips, bytes.data(), bytes.size()));
  }
  sections.push_back(
      write_section(detail::SectionKind::kStrings, strings.bytes().data(), strings.bytes().size()));
  const std::uint64_t file_size = position;

  // The header and section table, written last at offset 0.
  std::vector<unsigned char> preamble(
      detail::kHeaderSize + sections.size() * detail::kSectionEntrySize, 0);
  std::memcpy(preamble.data() + detail::kHeaderMagic, detail::kIndexMagic,
              sizeof detail::kIndexMagic);
  detail::store_le<std::uint32_t>(preamble.data() + detail::kHeaderByteOrder,
                                  detail::kByteOrderMark);
  detail::store_le<std::uint32_t>(preamble.data() + detail::kHeaderVersion, kIndexFormatVersion);
  detail::store_le<std::uint32_t>(preamble.data() + detail::kHeaderHeaderSize, detail::kHeaderSize);
  detail::store_le<std::uint32_t>(preamble.data() + detail::kHeaderSectionCount,
                                  static_cast<std::uint32_t>(sections.size()));
  detail::store_le<std::uint64_t>(preamble.data() + detail::kHeaderFileSize, file_size);
  detail::store_le<std::uint64_t>(preamble.data() + detail::kHeaderClipCount, clip_count);
  detail::store_le<std::uint32_t>(preamble.data() + detail::kHeaderJointCount, joints);
  for (std::size_t s = 0; s < sections.size(); ++s) {
    unsigned char* entry = preamble.data() + detail::kHeaderSize + s * detail::kSectionEntrySize;
    detail::store_le<std::uint32_t>(entry + detail::kSectionKind,
                                    static_cast<std::uint32_t>(sections[s].kind));
    detail::store_le<std::uint64_t>(entry + detail::kSectionOffset, sections[s].offset);
    detail::store_le<std::uint64_t>(entry + detail::kSectionSize, sections[s].size);
    detail::store_le<std::uint64_t>(entry + detail::kSectionChecksum, sections[s].checksum);
  }
  detail::store_le<std::uint64_t>(preamble.data() + detail::kHeaderChecksum,
                                  detail::xxhash64(preamble.data(), preamble.size()));
  flush();
  std::size_t done = 0;
  while (done < preamble.size()) {
    const ssize_t written =
        ::pwrite(fd, preamble.data() + done, preamble.size() - done, static_cast<off_t>(done));
    if (written < 0) {
      if (errno == EINTR) continue;
      output_error(std::strerror(errno));
    }
    done += static_cast<std::size_t>(written);
  }
  if (::close(fd) != 0) {
    fd = -1;
    output_error(std::strerror(errno));
  }
  fd = -1;
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) output_error(ec.message());
  finished = true;
  return file_size;
}

}  // namespace motionsim

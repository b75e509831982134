// Adding a clip to an index being written: its arrays checked against the
// index's first clip, then its data block streamed to the temporary file.

#include "search/index_writer_impl.h"

namespace motionsim {

void IndexWriter::Impl::validate(const ClipView& clip, std::span<const NamedArray> named) const {
  const std::string source(clip.source_path);
  const auto invalid = [&](const std::string& why) {
    throw Error(ErrorKind::kCorruptInput, why, source);
  };
  const std::size_t joints = static_cast<std::size_t>(std::max(clip.joint_count, 0));
  if (clip.joint_count <= 0 || joints > detail::kMaxJointCount)
    invalid("cannot index a clip of " + std::to_string(clip.joint_count) + " joints");
  if (clip.joint_labels.size() != joints || clip.rig_joint_names.size() != joints ||
      clip.euler_orders.size() != joints) {
    invalid("joint labels, rig joint names and Euler orders do not match the joint count");
  }
  const std::vector<std::string>& labels = metadata.joint_labels;
  if (!labels.empty() && !std::equal(labels.begin(), labels.end(), clip.joint_labels.begin(),
                                     clip.joint_labels.end())) {
    std::string have, want;
    for (const std::string& label : clip.joint_labels) have += (have.empty() ? "" : ",") + label;
    for (const std::string& label : labels) want += (want.empty() ? "" : ",") + label;
    throw Error(ErrorKind::kIncompatible,
                "its joints (" + have + ") differ from the library's (" + want + ")", source);
  }
  if (clip.frame_count <= 0) invalid("cannot index a clip without frames");
  if (static_cast<std::int64_t>(clip.frame_count) * clip.joint_count > kMaxMotionSamples)
    invalid("clip too large to index");
  if (!(std::isfinite(clip.fps) && clip.fps > 0.0))
    invalid("cannot index a clip whose frame rate is not positive");
  const std::size_t samples = static_cast<std::size_t>(clip.frame_count) * joints;
  if (clip.rotations.size() != samples * 4 || clip.positions.size() != samples * 3 ||
      (!clip.euler_deg.empty() && clip.euler_deg.size() != samples * 3)) {
    invalid("feature arrays do not match " + std::to_string(clip.frame_count) + " frames x " +
            std::to_string(joints) + " joints");
  }
  for (std::size_t a = 0; a < named.size(); ++a) {
    const std::string& name = named[a].name;
    if (name.empty() || name.size() > detail::kMaxArrayNameBytes) {
      throw Error(ErrorKind::kInvalidArgument,
                  "auxiliary array names must have 1 to 255 bytes, got '" + name + "'", source);
    }
    for (std::size_t b = 0; b < a; ++b) {
      if (named[b].name == name)
        throw Error(ErrorKind::kInvalidArgument, "auxiliary array '" + name + "' given twice",
                    source);
    }
    const auto found = array_ids.find(name);
    if (found != array_ids.end() && arrays[found->second].summary != named[a].summary) {
      throw Error(ErrorKind::kInvalidArgument,
                  "auxiliary array '" + name + "' is a summary for some clips and not for others",
                  source);
    }
  }
}

void IndexWriter::Impl::add(const ClipView& clip, std::span<const NamedArray> named) {
  if (finished || fd < 0) throw std::logic_error("IndexWriter::add after commit");
  validate(clip, named);
  if (metadata.joint_labels.empty())
    metadata.joint_labels.assign(clip.joint_labels.begin(), clip.joint_labels.end());

  const std::size_t samples =
      static_cast<std::size_t>(clip.frame_count) * static_cast<std::size_t>(clip.joint_count);
  const bool has_euler = !clip.euler_deg.empty();
  const detail::ClipBlockLayout layout = detail::clip_block_layout(samples, has_euler);

  // The block: features, then the clip's non-summary arrays, each 64-byte aligned.
  std::uint64_t size = layout.end;
  std::vector<std::pair<std::size_t, std::uint64_t>> placed;  // (named index, block offset)
  for (std::size_t a = 0; a < named.size(); ++a) {
    if (named[a].summary || named[a].values.empty()) continue;
    size = detail::align_up(size);
    placed.emplace_back(a, size);
    size += named[a].values.size() * sizeof(double);
  }
  size = detail::align_up(size);
  block.assign(static_cast<std::size_t>(size), 0);
  std::memcpy(block.data(), clip.rotations.data(), layout.rotations_bytes);
  if (has_euler)
    std::memcpy(block.data() + layout.euler_at, clip.euler_deg.data(), layout.euler_bytes);
  std::memcpy(block.data() + layout.positions_at, clip.positions.data(), layout.positions_bytes);
  for (const auto& [a, at] : placed) {
    std::memcpy(block.data() + at, named[a].values.data(), named[a].values.size() * sizeof(double));
  }

  detail::index_file_writing::ClipRecord record;
  record.name = strings.add(clip.name, path);
  record.source_path = strings.add(clip.source_path, path);
  record.fps = clip.fps;
  record.frame_count = static_cast<std::uint32_t>(clip.frame_count);
  record.rig = rig_of(clip);
  record.flags = has_euler ? detail::kClipHasEuler : 0;
  record.data_offset = position;
  record.data_size = size;
  for (int p = 0; p < detail::kClipParts; ++p) {
    const detail::ClipPartRange part = detail::clip_part_range(layout, size, p);
    record.part_checksums[p] =
        detail::xxhash64(block.data() + part.at, static_cast<std::size_t>(part.size));
  }
  try {
    write_all(block.data(), block.size());
  } catch (...) {
    abandon();  // a partly written block: the file is unusable
    throw;
  }

  const std::size_t clip_index = clips.size();
  for (std::size_t a = 0; a < named.size(); ++a) {
    auto [found, inserted] = array_ids.emplace(named[a].name, arrays.size());
    if (inserted)
      arrays.push_back(
          detail::index_file_writing::ArrayState{named[a].name, named[a].summary, {}, {}});
    detail::index_file_writing::ArrayState& state = arrays[found->second];
    if (state.summary) {
      state.summary_values.resize(clip_index + 1);
      state.summary_values[clip_index] = named[a].values;
    } else if (!named[a].values.empty()) {
      state.clip_entries.resize(clip_index + 1, {0, 0});
      for (const auto& [placed_index, at] : placed) {
        if (placed_index == a)
          state.clip_entries[clip_index] = {record.data_offset + at, named[a].values.size()};
      }
    }
  }
  clips.push_back(record);
}

}  // namespace motionsim

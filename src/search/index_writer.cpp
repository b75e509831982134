// IndexWriter: streams clips into a temporary file beside the output, then
// writes the small sections and the header and renames the file into place
// (docs/index-format.md).
//
// File order as written here (readers must use the section table, not this
// order): header and section table, padding to 384 bytes, the clip data
// blocks as clips are added, then summaries, auxiliary directory, metadata,
// rigs, array table, clip directory and strings.

#include "motionsim/search/index_writer.h"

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
#include "motionsim/version.h"
#include "search/index_format.h"
#include "search/index_hash.h"

namespace motionsim {

using namespace detail;
namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kWrittenSections = 8;
constexpr std::uint64_t kDataStart = align_up(kHeaderSize + kWrittenSections * kSectionEntrySize);

// "2024-05-01T12:00:00Z" for now, or for SOURCE_DATE_EPOCH when set (builds
// that must be byte-reproducible).
std::string creation_time() {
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
std::string joint_map_csv(const JointMapOverrides& map) {
  std::string csv;
  for (const auto& [paper, rig] : map) csv += paper + "," + rig + "\n";
  return csv;
}

bool is_known_meta_key(std::string_view key) {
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

void put_ref(std::vector<unsigned char>& out, std::size_t at,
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

}  // namespace

struct IndexWriter::Impl {
  std::string path;
  fs::path temporary;
  int fd = -1;
  bool finished = false;
  IndexMetadata metadata;
  std::uint64_t position = 0;  // bytes written so far
  StringTable strings;
  std::map<std::string, std::uint32_t> rig_ids;  // serialized rig -> id
  std::vector<std::vector<unsigned char>> rig_records;
  std::vector<ClipRecord> clips;
  std::vector<ArrayState> arrays;
  std::unordered_map<std::string, std::size_t> array_ids;
  std::vector<unsigned char> block;  // reused per clip

  ~Impl() { abandon(); }

  void abandon() {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (!finished && !temporary.empty()) {
      std::error_code ec;
      fs::remove(temporary, ec);
    }
  }

  [[noreturn]] void output_error(const std::string& reason) const {
    throw Error(ErrorKind::kOutputNotWritable, "cannot write output: " + reason, path);
  }

  void write_all(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    while (size > 0) {
      const ssize_t written = ::write(fd, p, size);
      if (written < 0) {
        if (errno == EINTR) continue;
        output_error(std::strerror(errno));
      }
      p += written;
      size -= static_cast<std::size_t>(written);
      position += static_cast<std::uint64_t>(written);
    }
  }

  void pad_to(std::uint64_t offset) {
    static const unsigned char zeros[kAlignment] = {};
    while (position < offset)
      write_all(zeros,
                static_cast<std::size_t>(std::min<std::uint64_t>(offset - position, kAlignment)));
  }

  // Writes one small section at the next aligned position; returns its table entry values.
  struct SectionEntry {
    SectionKind kind;
    std::uint64_t offset = 0;
    std::uint64_t size = 0;
    std::uint64_t checksum = 0;
  };
  SectionEntry write_section(SectionKind kind, const void* data, std::size_t size) {
    pad_to(align_up(position));
    SectionEntry entry{kind, position, size, xxhash64(data, size)};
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
    std::vector<unsigned char> record(joints * kStringRefSize + align_up(joints, 8), 0);
    for (std::size_t j = 0; j < joints; ++j) {
      put_ref(record, j * kStringRefSize, strings.add(clip.rig_joint_names[j], path));
      record[joints * kStringRefSize + j] = static_cast<unsigned char>(clip.euler_orders[j]);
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

void IndexWriter::Impl::validate(const ClipView& clip, std::span<const NamedArray> named) const {
  const std::string source(clip.source_path);
  const auto invalid = [&](const std::string& why) {
    throw Error(ErrorKind::kCorruptInput, why, source);
  };
  const std::size_t joints = static_cast<std::size_t>(std::max(clip.joint_count, 0));
  if (clip.joint_count <= 0 || joints > kMaxJointCount)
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
    if (name.empty() || name.size() > kMaxArrayNameBytes) {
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
  const ClipBlockLayout layout = clip_block_layout(samples, has_euler);

  // The block: features, then the clip's non-summary arrays, each 64-byte aligned.
  std::uint64_t size = layout.end;
  std::vector<std::pair<std::size_t, std::uint64_t>> placed;  // (named index, block offset)
  for (std::size_t a = 0; a < named.size(); ++a) {
    if (named[a].summary || named[a].values.empty()) continue;
    size = align_up(size);
    placed.emplace_back(a, size);
    size += named[a].values.size() * sizeof(double);
  }
  size = align_up(size);
  block.assign(static_cast<std::size_t>(size), 0);
  std::memcpy(block.data(), clip.rotations.data(), layout.rotations_bytes);
  if (has_euler)
    std::memcpy(block.data() + layout.euler_at, clip.euler_deg.data(), layout.euler_bytes);
  std::memcpy(block.data() + layout.positions_at, clip.positions.data(), layout.positions_bytes);
  for (const auto& [a, at] : placed) {
    std::memcpy(block.data() + at, named[a].values.data(), named[a].values.size() * sizeof(double));
  }

  ClipRecord record;
  record.name = strings.add(clip.name, path);
  record.source_path = strings.add(clip.source_path, path);
  record.fps = clip.fps;
  record.frame_count = static_cast<std::uint32_t>(clip.frame_count);
  record.rig = rig_of(clip);
  record.flags = has_euler ? kClipHasEuler : 0;
  record.data_offset = position;
  record.data_size = size;
  for (int p = 0; p < kClipParts; ++p) {
    const ClipPartRange part = clip_part_range(layout, size, p);
    record.part_checksums[p] =
        xxhash64(block.data() + part.at, static_cast<std::size_t>(part.size));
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
    if (inserted) arrays.push_back(ArrayState{named[a].name, named[a].summary, {}, {}});
    ArrayState& state = arrays[found->second];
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

std::uint64_t IndexWriter::Impl::commit() {
  if (finished || fd < 0) throw std::logic_error("IndexWriter::commit twice");
  if (metadata.joint_labels.empty())
    output_error("an index needs its joint labels (no clip was added)");
  const std::uint64_t clip_count = clips.size();
  const std::uint64_t array_count = arrays.size();
  const auto joints = static_cast<std::uint32_t>(metadata.joint_labels.size());
  std::vector<SectionEntry> sections;
  sections.push_back({SectionKind::kData, kDataStart, position - kDataStart, 0});

  // Summaries, and every clip's (offset, count) per array.
  std::vector<std::uint64_t> aux_entries(static_cast<std::size_t>(clip_count * array_count * 2), 0);
  std::vector<std::uint32_t> array_flags(arrays.size(), 0);
  std::vector<std::uint64_t> array_widths(arrays.size(), 0);
  std::vector<std::uint64_t> array_checksums(arrays.size(), 0);
  {
    std::vector<unsigned char> summary_bytes;
    const std::uint64_t summaries_at = align_up(position);
    for (std::size_t a = 0; a < arrays.size(); ++a) {
      ArrayState& state = arrays[a];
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
      array_flags[a] = kArraySummary | (contiguous ? kArrayContiguous : 0);
      array_widths[a] = contiguous ? width : 0;
      summary_bytes.resize(static_cast<std::size_t>(align_up(summary_bytes.size())), 0);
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
          xxhash64(summary_bytes.data() + extent_at, summary_bytes.size() - extent_at);
      std::vector<std::vector<double>>().swap(state.summary_values);
    }
    // Checked array by array (the array table holds the checksums).
    sections.push_back(
        write_section(SectionKind::kSummaries, summary_bytes.data(), summary_bytes.size()));
    sections.back().checksum = 0;
  }
  sections.push_back(write_section(SectionKind::kAux, aux_entries.data(),
                                   aux_entries.size() * sizeof(std::uint64_t)));

  // Metadata: known keys first, then the extra ones, sorted.
  {
    std::vector<std::pair<std::string, std::string>> entries;
    entries.emplace_back(kMetaJointSelection, metadata.joint_selection);
    if (!metadata.joint_map.empty())
      entries.emplace_back(kMetaJointMap, joint_map_csv(metadata.joint_map));
    if (!metadata.take.empty()) entries.emplace_back(kMetaTake, metadata.take);
    entries.emplace_back(kMetaCreatedBy, metadata.created_by);
    entries.emplace_back(kMetaCreatedAt, metadata.created_at);
    entries.emplace_back(kMetaSummariesVersion, metadata.summaries_version);
    for (const auto& [key, value] : metadata.extra) {
      if (!is_known_meta_key(key)) entries.emplace_back(key, value);
    }
    std::vector<unsigned char> bytes(8 + entries.size() * 2 * kStringRefSize, 0);
    store_le<std::uint64_t>(bytes.data(), entries.size());
    for (std::size_t e = 0; e < entries.size(); ++e) {
      put_ref(bytes, 8 + e * 2 * kStringRefSize, strings.add(entries[e].first, path));
      put_ref(bytes, 8 + e * 2 * kStringRefSize + kStringRefSize,
              strings.add(entries[e].second, path));
    }
    sections.push_back(write_section(SectionKind::kMeta, bytes.data(), bytes.size()));
  }
  // Rigs: the joint labels, then each distinct rig.
  {
    std::vector<unsigned char> bytes(std::size_t{joints} * kStringRefSize + 8, 0);
    for (std::uint32_t j = 0; j < joints; ++j)
      put_ref(bytes, j * kStringRefSize, strings.add(metadata.joint_labels[j], path));
    store_le<std::uint64_t>(bytes.data() + std::size_t{joints} * kStringRefSize,
                            rig_records.size());
    for (const std::vector<unsigned char>& record : rig_records)
      bytes.insert(bytes.end(), record.begin(), record.end());
    sections.push_back(write_section(SectionKind::kRigs, bytes.data(), bytes.size()));
  }
  {
    std::vector<unsigned char> bytes(8 + arrays.size() * kArrayRecordSize, 0);
    store_le<std::uint64_t>(bytes.data(), arrays.size());
    for (std::size_t a = 0; a < arrays.size(); ++a) {
      unsigned char* record = bytes.data() + 8 + a * kArrayRecordSize;
      const auto ref = strings.add(arrays[a].name, path);
      store_le<std::uint32_t>(record + kArrayName, ref.first);
      store_le<std::uint32_t>(record + kArrayName + 4, ref.second);
      store_le<std::uint32_t>(record + kArrayFlags, array_flags[a]);
      store_le<std::uint64_t>(record + kArrayWidth, array_widths[a]);
      store_le<std::uint64_t>(record + kArrayChecksum, array_checksums[a]);
    }
    sections.push_back(write_section(SectionKind::kArrays, bytes.data(), bytes.size()));
  }
  {
    std::vector<unsigned char> bytes(static_cast<std::size_t>(clip_count * kClipRecordSize), 0);
    for (std::size_t i = 0; i < clips.size(); ++i) {
      unsigned char* record = bytes.data() + i * kClipRecordSize;
      const ClipRecord& clip = clips[i];
      store_le<std::uint32_t>(record + kClipName, clip.name.first);
      store_le<std::uint32_t>(record + kClipName + 4, clip.name.second);
      store_le<std::uint32_t>(record + kClipSourcePath, clip.source_path.first);
      store_le<std::uint32_t>(record + kClipSourcePath + 4, clip.source_path.second);
      store_le<double>(record + kClipFps, clip.fps);
      store_le<std::uint32_t>(record + kClipFrameCount, clip.frame_count);
      store_le<std::uint32_t>(record + kClipRig, clip.rig);
      store_le<std::uint32_t>(record + kClipFlags, clip.flags);
      store_le<std::uint64_t>(record + kClipDataOffset, clip.data_offset);
      store_le<std::uint64_t>(record + kClipDataSize, clip.data_size);
      for (int p = 0; p < kClipParts; ++p)
        store_le<std::uint64_t>(record + kClipPartChecksums + 8 * p, clip.part_checksums[p]);
    }
    sections.push_back(write_section(SectionKind::kClips, bytes.data(), bytes.size()));
  }
  sections.push_back(
      write_section(SectionKind::kStrings, strings.bytes().data(), strings.bytes().size()));
  const std::uint64_t file_size = position;

  // The header and section table, written last at offset 0.
  std::vector<unsigned char> preamble(kHeaderSize + sections.size() * kSectionEntrySize, 0);
  std::memcpy(preamble.data() + kHeaderMagic, kIndexMagic, sizeof kIndexMagic);
  store_le<std::uint32_t>(preamble.data() + kHeaderByteOrder, kByteOrderMark);
  store_le<std::uint32_t>(preamble.data() + kHeaderVersion, kIndexFormatVersion);
  store_le<std::uint32_t>(preamble.data() + kHeaderHeaderSize, kHeaderSize);
  store_le<std::uint32_t>(preamble.data() + kHeaderSectionCount,
                          static_cast<std::uint32_t>(sections.size()));
  store_le<std::uint64_t>(preamble.data() + kHeaderFileSize, file_size);
  store_le<std::uint64_t>(preamble.data() + kHeaderClipCount, clip_count);
  store_le<std::uint32_t>(preamble.data() + kHeaderJointCount, joints);
  for (std::size_t s = 0; s < sections.size(); ++s) {
    unsigned char* entry = preamble.data() + kHeaderSize + s * kSectionEntrySize;
    store_le<std::uint32_t>(entry + kSectionKind, static_cast<std::uint32_t>(sections[s].kind));
    store_le<std::uint64_t>(entry + kSectionOffset, sections[s].offset);
    store_le<std::uint64_t>(entry + kSectionSize, sections[s].size);
    store_le<std::uint64_t>(entry + kSectionChecksum, sections[s].checksum);
  }
  store_le<std::uint64_t>(preamble.data() + kHeaderChecksum,
                          xxhash64(preamble.data(), preamble.size()));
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
  fs::rename(temporary, path, ec);
  if (ec) output_error(ec.message());
  finished = true;
  return file_size;
}

// ---- IndexWriter ----------------------------------------------------------------

IndexWriter::IndexWriter(std::string path, IndexMetadata metadata)
    : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.path = std::move(path);
  impl.metadata = std::move(metadata);
  impl.metadata.format_version = kIndexFormatVersion;
  impl.metadata.created_by = "motionsim " + std::string(kVersion);
  impl.metadata.created_at = creation_time();
  impl.metadata.summaries_version = std::string(search_summaries_version());
  if (impl.metadata.joint_selection.empty()) impl.metadata.joint_selection = "paper";
  if (!impl.metadata.joint_map.empty()) {
    // Stored as CSV (docs/index-format.md): refuse a map the reader would
    // read back differently (a name with a comma or a line break, spaces at
    // either end, an unknown paper joint).
    bool round_trips = false;
    try {
      round_trips = parse_joint_map_csv(joint_map_csv(impl.metadata.joint_map), "joint map") ==
                    impl.metadata.joint_map;
    } catch (const Error&) {
    }
    if (!round_trips)
      throw Error(ErrorKind::kInvalidArgument,
                  "the joint map cannot be stored in an index (names must be CSV-safe)", impl.path);
  }

  const fs::path target(impl.path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) impl.output_error("it is a directory");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::random_device device;
  impl.temporary = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                          "-" + std::to_string(device()));
  impl.fd = ::open(impl.temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (impl.fd < 0) {
    const std::string reason = std::strerror(errno);
    impl.temporary.clear();
    impl.output_error(reason);
  }
  impl.pad_to(kDataStart);  // the header is written on commit
}

IndexWriter::IndexWriter(IndexWriter&&) noexcept = default;
IndexWriter& IndexWriter::operator=(IndexWriter&&) noexcept = default;
IndexWriter::~IndexWriter() = default;

void IndexWriter::add(const ClipView& clip) {
  const std::vector<NamedArray> arrays = search_summaries(clip);
  impl_->add(clip, arrays);
}

void IndexWriter::add(const ClipView& clip, std::span<const NamedArray> arrays) {
  impl_->add(clip, arrays);
}

std::size_t IndexWriter::clip_count() const { return impl_->clips.size(); }
const IndexMetadata& IndexWriter::metadata() const { return impl_->metadata; }

std::uint64_t IndexWriter::commit() {
  try {
    return impl_->commit();
  } catch (...) {
    impl_->abandon();
    throw;
  }
}

}  // namespace motionsim

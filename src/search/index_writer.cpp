// IndexWriter: streams clips into a temporary file beside the output, then
// writes the small sections and the header and renames the file into place
// (docs/index-format.md).
//
// File order as written here (readers must use the section table, not this
// order): header and section table, padding to 384 bytes, the clip data
// blocks as clips are added, then summaries, auxiliary directory, metadata,
// rigs, array table, clip directory and strings.

#include "search/index_writer_impl.h"

namespace motionsim {

// ---- IndexWriter ----------------------------------------------------------------

IndexWriter::IndexWriter(std::string path, IndexMetadata metadata)
    : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.path = std::move(path);
  impl.metadata = std::move(metadata);
  impl.metadata.format_version = kIndexFormatVersion;
  impl.metadata.created_by = "motionsim " + std::string(kVersion);
  impl.metadata.created_at = detail::index_file_writing::creation_time();
  impl.metadata.summaries_version = std::string(search_summaries_version());
  if (impl.metadata.joint_selection.empty()) impl.metadata.joint_selection = "paper";
  if (!impl.metadata.joint_map.empty()) {
    // Stored as CSV (docs/index-format.md): refuse a map the reader would
    // read back differently (a name with a comma or a line break, spaces at
    // either end, an unknown paper joint).
    bool round_trips = false;
    try {
      round_trips =
          parse_joint_map_csv(detail::index_file_writing::joint_map_csv(impl.metadata.joint_map),
                              "joint map") == impl.metadata.joint_map;
    } catch (const Error&) {
    }
    if (!round_trips)
      throw Error(ErrorKind::kInvalidArgument,
                  "the joint map cannot be stored in an index (names must be CSV-safe)", impl.path);
  }

  namespace fs = std::filesystem;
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
  impl.pad_to(detail::index_file_writing::kDataStart);  // the header is written on commit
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

// MotionIndex, the open index: its metadata, clips and arrays, each checked
// before it is handed out (index_reader_impl.h; the checks on open are in
// index_open.cpp and index_contents.cpp).

#include "search/index_reader_impl.h"

namespace motionsim {

// ---- MotionIndex ----------------------------------------------------------------

MotionIndex::MotionIndex(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MotionIndex::MotionIndex(MotionIndex&&) noexcept = default;
MotionIndex& MotionIndex::operator=(MotionIndex&&) noexcept = default;
MotionIndex::~MotionIndex() = default;

MotionIndex MotionIndex::open(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->open_file();
  impl->check_header_and_sections();
  impl->clip_state = std::make_unique<std::atomic<std::uint8_t>[]>(impl->clips.size());
  for (std::size_t i = 0; i < impl->clips.size(); ++i)
    impl->clip_state[i].store(0, std::memory_order_relaxed);
  return MotionIndex(std::move(impl));
}

const std::string& MotionIndex::path() const { return impl_->path; }
std::uint64_t MotionIndex::file_size() const { return impl_->file_size; }
const IndexMetadata& MotionIndex::metadata() const { return impl_->metadata; }
std::size_t MotionIndex::clip_count() const { return impl_->clips.size(); }
int MotionIndex::joint_count() const { return static_cast<int>(impl_->joint_count); }

ClipView MotionIndex::clip_unverified(std::size_t i) const {
  const Impl& impl = *impl_;
  const detail::index_file::ClipEntry& clip = impl.clips.at(i);
  const detail::index_file::Rig& rig = impl.rigs[clip.rig];
  const std::size_t samples = std::size_t{clip.frame_count} * impl.joint_count;
  auto doubles = [&](std::uint64_t offset) {
    return reinterpret_cast<const double*>(impl.at(offset));
  };
  ClipView view;
  view.name = clip.name;
  view.source_path = clip.source_path;
  view.fps = clip.fps;
  view.frame_count = static_cast<int>(clip.frame_count);
  view.joint_count = static_cast<int>(impl.joint_count);
  view.joint_labels = impl.metadata.joint_labels;
  view.rig_joint_names = rig.names;
  view.euler_orders = rig.orders;
  view.rotations = {doubles(clip.data_offset), samples * 4};
  if (clip.has_euler) view.euler_deg = {doubles(clip.euler_offset), samples * 3};
  view.positions = {doubles(clip.positions_offset), samples * 3};
  return view;
}

std::vector<ClipView> MotionIndex::clips_unverified() const {
  std::vector<ClipView> views;
  views.reserve(clip_count());
  for (std::size_t i = 0; i < clip_count(); ++i) views.push_back(clip_unverified(i));
  return views;
}

ClipView MotionIndex::clip(std::size_t i) const {
  ClipView view = clip_unverified(i);  // bounds-checks i
  impl_->verify_clip(i, kAllClipParts);
  return view;
}

void MotionIndex::verify_clip(std::size_t i, ClipParts parts) const {
  (void)impl_->clips.at(i);
  impl_->verify_clip(i, parts);
}

void MotionIndex::verify() const {
  for (std::size_t a = 0; a < impl_->arrays.size(); ++a) {
    if (impl_->arrays[a].summary) impl_->verify_array(a);
  }
  const std::size_t count = clip_count();
  std::atomic<std::size_t> first_bad{count};
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t i) {
    if (impl_->check_parts(i, kAllClipParts) != 0) {
      std::size_t seen = first_bad.load();
      while (i < seen && !first_bad.compare_exchange_weak(seen, i)) {
      }
    }
  });
  if (first_bad.load() < count) impl_->verify_clip(first_bad.load(), kAllClipParts);
}

const std::vector<IndexArrayInfo>& MotionIndex::arrays() const { return impl_->arrays; }

const std::vector<IndexSectionInfo>& MotionIndex::sections() const { return impl_->sections; }

std::optional<std::size_t> MotionIndex::array_id(std::string_view name) const {
  for (std::size_t a = 0; a < impl_->arrays.size(); ++a) {
    if (impl_->arrays[a].name == name) return a;
  }
  return std::nullopt;
}

std::span<const double> MotionIndex::clip_array(std::size_t i, std::size_t array_id) const {
  const std::span<const double> values = clip_array_unverified(i, array_id);
  if (values.empty()) return values;
  if (impl_->arrays[array_id].summary) {
    impl_->verify_array(array_id);
  } else {
    impl_->verify_clip(i, kClipArrays);
  }
  return values;
}

void MotionIndex::verify_summary(std::size_t array_id) const {
  if (impl_->arrays.at(array_id).summary) impl_->verify_array(array_id);
}

std::span<const double> MotionIndex::clip_array_unverified(std::size_t i,
                                                           std::size_t array_id) const {
  const Impl& impl = *impl_;
  (void)impl.clips.at(i);
  (void)impl.arrays.at(array_id);
  const unsigned char* entry =
      impl.at(impl.aux.offset + (i * impl.arrays.size() + array_id) * detail::kAuxEntrySize);
  const auto offset = detail::load_le<std::uint64_t>(entry);
  const auto count = detail::load_le<std::uint64_t>(entry + 8);
  if (count == 0) return {};
  return {reinterpret_cast<const double*>(impl.at(offset)), static_cast<std::size_t>(count)};
}

std::span<const double> MotionIndex::clip_array(std::size_t i, std::string_view name) const {
  const std::optional<std::size_t> id = array_id(name);
  if (!id) {
    (void)impl_->clips.at(i);
    return {};
  }
  return clip_array(i, *id);
}

std::span<const double> MotionIndex::summary(std::string_view name) const {
  const std::optional<std::size_t> id = array_id(name);
  if (!id || !impl_->arrays[*id].contiguous || clip_count() == 0) return {};
  const std::span<const double> first = clip_array(0, *id);
  return {first.data(), clip_count() * impl_->arrays[*id].width};
}

std::optional<std::size_t> MotionIndex::find_source(const std::string& source_path) const {
  std::call_once(impl_->sources_once, [this] {
    impl_->sources.reserve(impl_->clips.size());
    for (std::size_t i = 0; i < impl_->clips.size(); ++i)
      impl_->sources.emplace(impl_->clips[i].source_path, i);
  });
  std::error_code ec;
  std::filesystem::path absolute = std::filesystem::absolute(source_path, ec);
  if (ec) absolute = source_path;
  const std::string key = absolute.lexically_normal().string();
  const auto found = impl_->sources.find(key);
  if (found == impl_->sources.end()) return std::nullopt;
  return found->second;
}

}  // namespace motionsim

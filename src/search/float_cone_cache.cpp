// The library's cones as floats (float_cone_cache.h).

#include "search/float_cone_cache.h"

#include <algorithm>

#include "search/search_bounds.h"

namespace motionsim::detail {

FloatConeCache::FloatConeCache(std::span<const ClipView> clips) {
  offsets_.reserve(clips.size() + 1);
  offsets_.push_back(0);
  for (const ClipView& clip : clips) {
    const std::size_t cones =
        clip.frame_count > 0 ? cone_count(clip.frame_count, cone_frames(clip.fps)) : 0;
    offsets_.push_back(offsets_.back() +
                       cones * static_cast<std::size_t>(std::max(0, clip.joint_count)) *
                           kConeWidth);
  }
  states_ = std::make_unique<std::atomic<unsigned char>[]>(clips.size());
  for (std::size_t i = 0; i < clips.size(); ++i) states_[i].store(kEmpty);
}

std::span<const float> FloatConeCache::get(std::size_t i, std::span<const double> cones) {
  const std::size_t size = offsets_[i + 1] - offsets_[i];
  if (cones.size() != size || size == 0) return {};
  unsigned char state = states_[i].load(std::memory_order_acquire);
  if (state == kEmpty) {
    if (!states_[i].compare_exchange_strong(state, kConverting, std::memory_order_acquire))
      return state == kReady ? std::span<const float>(values_.get() + offsets_[i], size)
                             : std::span<const float>();
    // Not value-initialized: a page is touched only when a clip's cones are.
    std::call_once(allocated_,
                   [&] { values_ = std::make_unique_for_overwrite<float[]>(offsets_.back()); });
    float* out = values_.get() + offsets_[i];
    for (std::size_t k = 0; k < size; ++k) out[k] = static_cast<float>(cones[k]);
    states_[i].store(kReady, std::memory_order_release);
    return {out, size};
  }
  if (state == kConverting) return {};
  return {values_.get() + offsets_[i], size};
}

std::size_t FloatConeCache::bytes() const { return values_ ? offsets_.back() * sizeof(float) : 0; }

}  // namespace motionsim::detail

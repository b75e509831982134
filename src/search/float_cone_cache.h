#pragma once
// A library's stored joint cones as floats, converted the first time a
// search reads a clip's cones and kept while the library lives. The index
// stores each cone value as a double although it is a float (append_cones
// rounds them so), and the cone stage reads them in single precision: a
// persistent index (the server, a Python Index, many queries per command)
// then reads half the bytes and converts nothing after the first query.

#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "motionsim/search/clip_features.h"

namespace motionsim::detail {

class FloatConeCache {
 public:
  // Room for the cones of `clips` (their count from each clip's frames,
  // rate and joints), allocated on first use.
  explicit FloatConeCache(std::span<const ClipView> clips);

  // Counts a search of the library and says whether an earlier one was
  // counted: only then is the float copy made (get), so that a single
  // query, whose process ends after it, does not fault in pages for a copy
  // it would never read again.
  bool count_search() { return searches_.fetch_add(1, std::memory_order_relaxed) > 0; }

  // Clip i's cones as floats, converted from `cones` (its stored cones,
  // verified) the first time. Empty when `cones` is not the size the clip's
  // cones have, or when another thread is converting them at this moment
  // (the caller then converts its own copy).
  std::span<const float> get(std::size_t i, std::span<const double> cones);

  // Bytes held (0 until first use; not to be called while searching).
  std::size_t bytes() const;

 private:
  enum State : unsigned char { kEmpty, kConverting, kReady };
  std::atomic<long> searches_{0};
  std::vector<std::size_t> offsets_;  // clip i's floats: [offsets_[i], offsets_[i + 1])
  std::unique_ptr<std::atomic<unsigned char>[]> states_;
  std::once_flag allocated_;
  std::unique_ptr<float[]> values_;
};

}  // namespace motionsim::detail

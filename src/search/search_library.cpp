// The typed library view of search (search_library.h).

#include "motionsim/search/search_library.h"

#include <optional>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/search/motion_index.h"
#include "search/float_cone_cache.h"
#include "search/search_bounds.h"

namespace motionsim {
namespace {

const ClipSummaries kNoSummaries{};

struct IndexViews {
  std::vector<ClipView> clips;
  std::vector<ClipSummaries> summaries;
};

}  // namespace

SearchLibrary::SearchLibrary(std::span<const ClipView> clips,
                             std::span<const ClipSummaries> summaries)
    : clips_(clips), summaries_(summaries) {
  if (!summaries.empty() && summaries.size() != clips.size()) {
    throw_invalid_argument("a search library needs one summaries entry per clip, got " +
                           std::to_string(summaries.size()) + " for " +
                           std::to_string(clips.size()));
  }
  cone_cache_ = std::make_shared<detail::FloatConeCache>(clips_);
}

SearchLibrary::SearchLibrary(const MotionIndex& index) : index_(&index) {
  auto views = std::make_shared<IndexViews>();
  views->clips = index.clips_unverified();
  const char* names[] = {detail::kRotBoxName, detail::kPosBoxName, detail::kRotSegName,
                         detail::kPosSegName, detail::kRotConeName};
  std::optional<std::size_t> ids[kSummaryArrays];
  for (int a = 0; a < kSummaryArrays; ++a) {
    ids[a] = index.array_id(names[a]);
    // Arrays kept beside a clip's features are verified with them.
    if (ids[a] && !index.arrays()[*ids[a]].summary) summaries_need_verify_ = true;
    if (ids[a]) array_ids_[a] = static_cast<long>(*ids[a]);
  }
  views->summaries.resize(views->clips.size());
  for (std::size_t i = 0; i < views->clips.size(); ++i) {
    ClipSummaries& s = views->summaries[i];
    std::span<const double>* fields[] = {&s.rot_box, &s.pos_box, &s.rot_seg, &s.pos_seg,
                                         &s.rot_cone};
    for (int a = 0; a < kSummaryArrays; ++a) {
      if (ids[a]) *fields[a] = index.clip_array_unverified(i, *ids[a]);
    }
  }
  clips_ = views->clips;
  summaries_ = views->summaries;
  owned_ = std::move(views);
  cone_cache_ = std::make_shared<detail::FloatConeCache>(clips_);
}

const ClipSummaries& SearchLibrary::summaries(std::size_t i) const {
  if (summaries_.empty()) return kNoSummaries;
  if (index_) {
    for (long id : array_ids_) {
      if (id >= 0) index_->verify_summary(static_cast<std::size_t>(id));
    }
  }
  if (summaries_need_verify_) verify(i, kClipArrays);
  return summaries_[i];
}

const ClipSummaries& SearchLibrary::summaries(std::size_t i, DtwCost cost) const {
  if (summaries_.empty()) return kNoSummaries;
  if (index_) {
    // rot_box and rot_seg, or pos_box and pos_seg (the order of array_ids_).
    const int first = cost == DtwCost::kAngular ? 0 : 1;
    bool computed = false;  // a box the engine computes from the clip's features
    for (int a : {first, first + 2}) {
      if (array_ids_[a] >= 0) {
        index_->verify_summary(static_cast<std::size_t>(array_ids_[a]));
      } else {
        computed = true;
      }
    }
    // The cones (angular) are optional: an index without them skips their stage.
    if (cost == DtwCost::kAngular && array_ids_[4] >= 0)
      index_->verify_summary(static_cast<std::size_t>(array_ids_[4]));
    if (computed) verify(i, cost == DtwCost::kAngular ? kClipRotations : kClipPositions);
  }
  if (summaries_need_verify_) verify(i, kClipArrays);
  return summaries_[i];
}

const ClipView& SearchLibrary::features(std::size_t i) const {
  verify(i, kAllClipParts);
  return clips_[i];
}

const ClipView& SearchLibrary::features(std::size_t i, DtwCost cost) const {
  verify(i, cost == DtwCost::kAngular ? kClipRotations : kClipPositions);
  return clips_[i];
}

void SearchLibrary::verify(std::size_t i, unsigned parts) const {
  if (index_) index_->verify_clip(offset_ + i, parts);
}

std::span<const float> SearchLibrary::cones_as_floats(std::size_t i) const {
  const std::span<const double> cones = summaries(i, DtwCost::kAngular).rot_cone;
  if (cones.empty()) return {};
  return cone_cache_->get(offset_ + i, cones);
}

bool SearchLibrary::count_search() const { return cone_cache_->count_search(); }

SearchLibrary SearchLibrary::slice(std::size_t begin, std::size_t end) const {
  if (begin > end || end > size()) {
    throw_invalid_argument("shard [" + std::to_string(begin) + ", " + std::to_string(end) +
                           ") is not within the library's " + std::to_string(size()) + " clips");
  }
  SearchLibrary out;
  out.owned_ = owned_;
  out.cone_cache_ = cone_cache_;
  out.clips_ = clips_.subspan(begin, end - begin);
  if (!summaries_.empty()) out.summaries_ = summaries_.subspan(begin, end - begin);
  out.index_ = index_;
  out.offset_ = offset_ + begin;
  out.summaries_need_verify_ = summaries_need_verify_;
  return out;
}

}  // namespace motionsim

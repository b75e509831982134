#include "motionsim/eval/pair_sets.h"

#include <algorithm>
#include <cassert>

namespace motionsim {

namespace {

constexpr AlignedClipSpec kAlignedSpecs[kAlignedPerTriplet] = {{0, 1}, {0, 2}, {1, 0},
                                                               {1, 2}, {2, 0}, {2, 1}};

}  // namespace

std::string_view pair_set_name(PairSet set) {
  switch (set) {
    case PairSet::kAligned:
      return "aligned";
    case PairSet::kNonAligned:
      return "non-aligned";
    case PairSet::kSimilar:
      return "similar";
    case PairSet::kDissimilar:
      return "dissimilar";
  }
  return "?";
}

AlignedClipSpec aligned_clip_spec(int k) {
  assert(k >= 0 && k < kAlignedPerTriplet);
  return kAlignedSpecs[k];
}

bool is_take_clip(int clip) { return clip >= kAlignedPerTriplet && clip < kClipsPerTriplet; }

PairSets build_pair_sets(int movement_count) {
  std::vector<int> one_each(static_cast<std::size_t>(std::max(movement_count, 0)));
  for (int m = 0; m < movement_count; ++m) one_each[m] = m;
  return build_pair_sets(one_each);
}

PairSets build_pair_sets(std::span<const int> triplet_movement) {
  PairSets sets;
  sets.triplet_movement.assign(triplet_movement.begin(), triplet_movement.end());
  auto& aligned = sets.members[static_cast<int>(PairSet::kAligned)];
  auto& non_aligned = sets.members[static_cast<int>(PairSet::kNonAligned)];
  auto& similar = sets.members[static_cast<int>(PairSet::kSimilar)];
  auto& dissimilar = sets.members[static_cast<int>(PairSet::kDissimilar)];
  const int triplet_count = static_cast<int>(triplet_movement.size());

  for (int m = 0; m < triplet_count; ++m) {
    // Similar: all 36 unordered clip pairs; remember where each landed.
    int index_of[kClipsPerTriplet][kClipsPerTriplet];
    for (int x = 0; x < kClipsPerTriplet; ++x) {
      for (int y = x + 1; y < kClipsPerTriplet; ++y) {
        index_of[x][y] = static_cast<int>(sets.pairs.size());
        similar.push_back(index_of[x][y]);
        sets.pairs.push_back({{m, x}, {m, y}});
      }
    }
    // Aligned: each aligned clip with its target (6).
    for (int k = 0; k < kAlignedPerTriplet; ++k) {
      aligned.push_back(index_of[k][take_clip(kAlignedSpecs[k].target_take)]);
    }
    // Non-aligned: the three take pairs, then each aligned clip with the
    // take that was neither its input nor its target (3 + 6).
    for (int i = 0; i < kTakesPerTriplet; ++i) {
      for (int j = i + 1; j < kTakesPerTriplet; ++j)
        non_aligned.push_back(index_of[take_clip(i)][take_clip(j)]);
    }
    for (int k = 0; k < kAlignedPerTriplet; ++k) {
      const int other = 3 - kAlignedSpecs[k].input_take - kAlignedSpecs[k].target_take;
      non_aligned.push_back(index_of[k][take_clip(other)]);
    }
  }
  // Dissimilar. The triplets of each movement, in order.
  int movement_count = 0;
  for (int movement : triplet_movement) movement_count = std::max(movement_count, movement + 1);
  std::vector<std::vector<int>> triplets_of(static_cast<std::size_t>(movement_count));
  for (int t = 0; t < triplet_count; ++t) triplets_of[triplet_movement[t]].push_back(t);
  // Each pair of movements p < q meets max(k_p, k_q) times (k: triplet
  // counts), meeting r pairing triplet r mod k_p of p with r mod k_q of q:
  // every triplet meets every other movement, and with one triplet per
  // movement this is the paper's design. A meeting gives the first two takes
  // of one triplet against the first two of the other (4 pairs).
  for (int p = 0; p < movement_count; ++p) {
    for (int q = p + 1; q < movement_count; ++q) {
      const auto& tp = triplets_of[p];
      const auto& tq = triplets_of[q];
      if (tp.empty() || tq.empty()) continue;
      const std::size_t meetings = std::max(tp.size(), tq.size());
      for (std::size_t r = 0; r < meetings; ++r) {
        const int a = tp[r % tp.size()], b = tq[r % tq.size()];
        for (int i = 0; i < 2; ++i) {
          for (int j = 0; j < 2; ++j) {
            dissimilar.push_back(static_cast<int>(sets.pairs.size()));
            sets.pairs.push_back({{a, take_clip(i)}, {b, take_clip(j)}});
          }
        }
      }
    }
  }
  return sets;
}

}  // namespace motionsim

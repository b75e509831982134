#include "motionsim/eval/pair_sets.h"

#include <cassert>

namespace motionsim {

namespace {

constexpr AlignedClipSpec kAlignedSpecs[kAlignedPerMovement] = {{0, 1}, {0, 2}, {1, 0},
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
  assert(k >= 0 && k < kAlignedPerMovement);
  return kAlignedSpecs[k];
}

bool is_take_clip(int clip) { return clip >= kAlignedPerMovement && clip < kClipsPerMovement; }

PairSets build_pair_sets(int movement_count) {
  PairSets sets;
  auto& aligned = sets.members[static_cast<int>(PairSet::kAligned)];
  auto& non_aligned = sets.members[static_cast<int>(PairSet::kNonAligned)];
  auto& similar = sets.members[static_cast<int>(PairSet::kSimilar)];
  auto& dissimilar = sets.members[static_cast<int>(PairSet::kDissimilar)];

  for (int m = 0; m < movement_count; ++m) {
    // Similar: all 36 unordered clip pairs; remember where each landed.
    int index_of[kClipsPerMovement][kClipsPerMovement];
    for (int x = 0; x < kClipsPerMovement; ++x) {
      for (int y = x + 1; y < kClipsPerMovement; ++y) {
        index_of[x][y] = static_cast<int>(sets.pairs.size());
        similar.push_back(index_of[x][y]);
        sets.pairs.push_back({{m, x}, {m, y}});
      }
    }
    // Aligned: each aligned clip with its target (6).
    for (int k = 0; k < kAlignedPerMovement; ++k) {
      aligned.push_back(index_of[k][take_clip(kAlignedSpecs[k].target_take)]);
    }
    // Non-aligned: the three take pairs, then each aligned clip with the
    // take that was neither its input nor its target (3 + 6).
    for (int i = 0; i < kTakesPerMovement; ++i) {
      for (int j = i + 1; j < kTakesPerMovement; ++j)
        non_aligned.push_back(index_of[take_clip(i)][take_clip(j)]);
    }
    for (int k = 0; k < kAlignedPerMovement; ++k) {
      const int other = 3 - kAlignedSpecs[k].input_take - kAlignedSpecs[k].target_take;
      non_aligned.push_back(index_of[k][take_clip(other)]);
    }
  }
  // Dissimilar: the first two takes of each movement against the first two
  // of every later movement (4 per unordered pair of movements).
  for (int p = 0; p < movement_count; ++p) {
    for (int q = p + 1; q < movement_count; ++q) {
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
          dissimilar.push_back(static_cast<int>(sets.pairs.size()));
          sets.pairs.push_back({{p, take_clip(i)}, {q, take_clip(j)}});
        }
      }
    }
  }
  return sets;
}

}  // namespace motionsim

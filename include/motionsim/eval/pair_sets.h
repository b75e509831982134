#pragma once
// The four data sets of motion pairs of section 4.2 of the paper, as indices
// into the clips of each triplet.
//
// The paper records each movement three times. A library records a movement
// any number of times: its takes are split into triplets (takes.h,
// movement_triplets), and each triplet is what the paper calls a movement.
// A triplet with takes t0, t1, t2 has nine clips: six aligned clips (each
// ordered pair (input i, target j), input DTW-aligned onto target) followed by
// its three takes. Clip indices within a triplet:
//   0: a(0->1)  1: a(0->2)  2: a(1->0)  3: a(1->2)  4: a(2->0)  5: a(2->1)
//   6: t0       7: t1       8: t2
// Listing the aligned clips first makes every Aligned and Non-aligned pair
// appear in the Similar set with the same orientation (aligned clip first),
// so each distinct pair is scored once.

#include <array>
#include <span>
#include <string_view>
#include <vector>

namespace motionsim {

enum class PairSet : unsigned char { kAligned, kNonAligned, kSimilar, kDissimilar };
inline constexpr std::array<PairSet, 4> kAllPairSets = {PairSet::kAligned, PairSet::kNonAligned,
                                                        PairSet::kSimilar, PairSet::kDissimilar};
// "aligned", "non-aligned", "similar", "dissimilar".
std::string_view pair_set_name(PairSet set);

inline constexpr int kTakesPerTriplet = 3;
inline constexpr int kAlignedPerTriplet = 6;
inline constexpr int kClipsPerTriplet = kAlignedPerTriplet + kTakesPerTriplet;

struct AlignedClipSpec {
  int input_take;
  int target_take;
};
// The ordered (input, target) take pair of aligned clip k in 0..5.
AlignedClipSpec aligned_clip_spec(int k);
inline constexpr int take_clip(int take) { return kAlignedPerTriplet + take; }
bool is_take_clip(int clip);

struct ClipRef {
  int triplet = 0;
  int clip = 0;  // 0..8 as above
  friend bool operator==(const ClipRef&, const ClipRef&) = default;
};

// Ordered: when lengths differ, `a` is resampled (UTW) onto `b`'s length.
struct ClipPair {
  ClipRef a, b;
  friend bool operator==(const ClipPair&, const ClipPair&) = default;
};

struct PairSets {
  // All distinct pairs to score: every Similar pair, then every Dissimilar pair.
  std::vector<ClipPair> pairs;
  // Per data set, indices into `pairs`, in a fixed order.
  std::array<std::vector<int>, 4> members;
  // The movement of each triplet (the bootstrap resamples movements).
  std::vector<int> triplet_movement;
  int movement_of(const ClipRef& clip) const { return triplet_movement[clip.triplet]; }
  const std::vector<int>& of(PairSet set) const { return members[static_cast<int>(set)]; }
};

// The pair sets of triplets whose movements are `triplet_movement` (0-based,
// each movement's triplets in order). Per triplet: Aligned 6, Non-aligned 9,
// Similar 36 pairs. Aligned: (a(i->j), t_j). Non-aligned: (t_i, t_j) for
// i < j and (a(i->j), t_k) with k neither i nor j. Similar: every unordered
// pair of the nine clips, lower clip index first. Dissimilar: each pair of
// movements p < q with k_p and k_q triplets meets max(k_p, k_q) times,
// meeting r pairing triplet r mod k_p of p with triplet r mod k_q of q, 4
// pairs (t_i of the one, t_j of the other, i, j in {0, 1}) per meeting. So
// every triplet meets every other movement, and the pairs grow linearly with
// the takes of a given set of movements.
PairSets build_pair_sets(std::span<const int> triplet_movement);
// One triplet per movement, m movements: the paper's design, Aligned 6m,
// Non-aligned 9m, Similar 36m, Dissimilar 4 C(m, 2).
PairSets build_pair_sets(int movement_count);

}  // namespace motionsim
